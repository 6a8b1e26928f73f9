// Frizz (supplement eq. 2). Mirrors src/style/frizz.rs.
fn frizz(uv: vec2<f32>, w: f32) -> vec3<f32> {
    let direction = noise_gradient(vec3<f32>(uv * params.frizz_frequency, 0.0));
    return direction * (params.frizz_amplitude * pow_safe(w, params.frizz_amplitude_exponent));
}
