// Kink (supplement eq. 3). Mirrors src/style/kink.rs.
fn kink(uv: vec2<f32>, w: f32) -> vec3<f32> {
    let p = vec3<f32>(uv * params.kink_frequency_uv, w * params.kink_frequency_w);
    return noise_gradient(p) * (params.kink_amplitude * pow_safe(w, params.kink_amplitude_exponent));
}
