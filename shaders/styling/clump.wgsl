// Clumping (supplement eq. 6). Mirrors src/style/clump.rs; the tip texture
// is built on the CPU (build_tip_texture) and bound as `tip_texture`.

fn clump_offset_uv(uv: vec2<f32>) -> vec2<f32> {
    let gradient = noise_gradient(vec3<f32>(uv * params.clump_noise_frequency, 0.0));
    return uv + gradient.xy * params.clump_noise_amount;
}

fn clump_cell(offset_uv: vec2<f32>) -> vec2<u32> {
    let m = f32(params.clump_grid);
    let cell = clamp(floor(offset_uv * m), vec2<f32>(0.0), vec2<f32>(m - 1.0));
    return vec2<u32>(cell);
}

fn clump_distance(offset_uv: vec2<f32>, cell: vec2<u32>) -> f32 {
    let m = f32(params.clump_grid);
    let centre = (vec2<f32>(cell) + 0.5) / m;
    return min(distance(offset_uv, centre) * 2.0 * m, 1.0);
}

fn clump_fraction(separation: f32, h: f32, w: f32) -> f32 {
    if (separation <= 0.0) {
        return 0.0;
    }
    return (1.0 - h * params.clump_thickness / separation) * pow_safe(w, params.clump_exponent);
}
