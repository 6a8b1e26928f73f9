// Fuzz (supplement eq. 1). Mirrors src/style/fuzz.rs.
fn fuzz(w: f32, xi_amplitude: f32, xi_angle: f32) -> vec3<f32> {
    let phi = 6.283185307179586 * xi_angle;
    let magnitude = params.fuzz_amplitude
        * pow_safe(w, params.fuzz_amplitude_exponent)
        * pow_safe(xi_amplitude, params.fuzz_distribution_exponent);
    return vec3<f32>(cos(phi), sin(phi), 0.0) * magnitude;
}
