// Small helpers with the exact conventions of their Rust twins.

// Mirrors `pow_safe` in src/math.rs: x^0 = 1 (also 0^0), 0^e = 0.
// WGSL's pow is undefined for a base of 0, so the cases are spelled out.
fn pow_safe(base: f32, exponent: f32) -> f32 {
    if (exponent == 0.0) {
        return 1.0;
    }
    if (base <= 0.0) {
        return 0.0;
    }
    return pow(base, exponent);
}

// Mirrors glam's `normalize_or`.
fn normalize_or(v: vec3<f32>, fallback: vec3<f32>) -> vec3<f32> {
    let len = length(v);
    if (len > 0.0 && len < 3.0e38) {
        return v * (1.0 / len);
    }
    return fallback;
}

// Mirrors glam's `any_orthonormal_vector` (Frisvad's construction).
fn any_orthonormal_vector(n: vec3<f32>) -> vec3<f32> {
    let sign = select(-1.0, 1.0, n.z >= 0.0);
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    return vec3<f32>(b, sign + n.y * n.y * a, -n.y);
}

// `t` reflected about the direction of `segment` (end tangents of strands).
fn reflect_about(t: vec3<f32>, segment: vec3<f32>) -> vec3<f32> {
    let e = normalize_or(segment, vec3<f32>(0.0));
    return normalize_or(e * (2.0 * dot(t, e)) - t, e);
}
