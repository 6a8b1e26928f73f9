// Curl (supplement eqs. 4-5). Mirrors src/style/curl.rs.
fn curl_turns(uv: vec2<f32>, w: f32) -> f32 {
    let phase = noise(vec3<f32>(uv * params.curl_frequency, 0.0));
    return params.curl_rotations * (phase + pow_safe(w, params.curl_distribution_exponent));
}

fn curl(uv: vec2<f32>, w: f32) -> vec3<f32> {
    // Reduced to one turn before the trigonometry, as on the CPU.
    let turns = curl_turns(uv, w);
    let theta = 6.283185307179586 * (turns - floor(turns));
    let radius = params.curl_amplitude * pow_safe(w, params.curl_amplitude_exponent);
    return vec3<f32>(cos(theta), sin(theta), 0.0) * radius;
}
