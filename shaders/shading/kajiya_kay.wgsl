// Kajiya-Kay (1989) hair shading with Scheuermann's (2004) shifted
// highlights: `shading.model = "kajiya_kay"`, the older empirical model
// kept for comparison with the physical one (fibre.wgsl). One function for
// both hair pipelines, the main renderer's (strands.wgsl) and the WebGL2
// fallback's (fallback.wgsl): they differ only in the `KajiyaKay` they
// pass (the fallback's is the cheaper look it has always drawn: pure
// Kajiya-Kay diffuse, one unshifted highlight), and each lights the result
// its own way (through the shadow maps, or an optical depth that grows
// toward the roots).

// What the two pipelines' looks differ in.
struct KajiyaKay {
    // How far the diffuse leans from Kajiya-Kay's sin(t, l) toward a
    // half-Lambert of the ribbon's normal (0: Kajiya-Kay alone).
    diffuse_wrap: f32,
    // How much the highlights' shift varies with the strand's random
    // `shade` (Scheuermann's shift texture).
    shift_jitter: f32,
    // The primary highlight, white: the tangent's shift along the normal,
    // the exponent, the strength (times the look's `specular`).
    primary_shift: f32,
    primary_exponent: f32,
    primary_strength: f32,
    // The secondary highlight, tinted by the albedo (strength 0: none).
    secondary_shift: f32,
    secondary_exponent: f32,
    secondary_strength: f32,
    // Highlights fade out as the half vector turns behind the tangent.
    back_fade: bool,
}

// A highlight about `tangent`: sin(tangent, half vector) to `exponent`.
fn kajiya_kay_highlight(tangent: vec3<f32>, half_vector: vec3<f32>, exponent: f32, back_fade: bool) -> f32 {
    let t_dot_h = dot(tangent, half_vector);
    let sin_th = sqrt(max(1.0 - t_dot_h * t_dot_h, 0.0));
    return select(1.0, smoothstep(-1.0, 0.0, t_dot_h), back_fade) * pow(sin_th, exponent);
}

// Radiance of unit light from `l` seen from `v` (t the tangent, n the
// ribbon's normal): diffuse and the two highlights. `specular` scales the
// highlights, `shade` is the strand's random number in [0, 1).
fn kajiya_kay(look: KajiyaKay, t: vec3<f32>, n: vec3<f32>, v: vec3<f32>, l: vec3<f32>, albedo: vec3<f32>, specular: f32, shade: f32) -> vec3<f32> {
    let t_dot_l = dot(t, l);
    let kajiya = sqrt(max(1.0 - t_dot_l * t_dot_l, 0.0));
    let diffuse = mix(kajiya, max(dot(n, l) * 0.5 + 0.5, 0.0), look.diffuse_wrap);
    let h = normalize(l + v);
    let jitter = (shade - 0.5) * look.shift_jitter;
    let primary = kajiya_kay_highlight(normalize(t + n * (look.primary_shift + jitter)), h, look.primary_exponent, look.back_fade);
    let secondary = kajiya_kay_highlight(normalize(t + n * (look.secondary_shift + jitter)), h, look.secondary_exponent, look.back_fade);
    return albedo * diffuse + specular * (vec3<f32>(look.primary_strength) * primary + albedo * look.secondary_strength * secondary);
}
