//! Improved Noise against the reference values computed in double precision
//! from Perlin's Java reference (shared/testdata/perlin-improved-noise.json).

use glam::Vec3;
use hairmesh::noise::{noise_gradient, noise_with_gradient};

fn reference_points() -> Vec<(Vec3, f32, Vec3)> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/perlin-improved-noise.json"
    );
    let text = std::fs::read_to_string(path).expect("reference noise values");
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    let vec3 = |v: &serde_json::Value| {
        let a: Vec<f32> = v
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap() as f32)
            .collect();
        Vec3::new(a[0], a[1], a[2])
    };
    json["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            (
                vec3(&p["p"]),
                p["noise"].as_f64().unwrap() as f32,
                vec3(&p["gradient"]),
            )
        })
        .collect()
}

#[test]
fn matches_the_reference_values() {
    let points = reference_points();
    assert!(points.len() >= 10);
    for (p, value, gradient) in points {
        let (v, g) = noise_with_gradient(p);
        // f32 against double: the fractional part of p keeps about 24 - log2|p|
        // bits, so for |p| < 300 the error stays well under 1e-5 in the value
        // and, after the derivative of fade (up to 1.875 per unit), under 1e-4
        // in the gradient.
        assert!((v - value).abs() < 1e-5, "noise{p} = {v}, expected {value}");
        assert!(
            (g - gradient).abs().max_element() < 1e-4,
            "gradient{p} = {g}, expected {gradient}"
        );
    }
}

#[test]
fn gradient_is_the_derivative_of_the_value() {
    // Central differences of the value agree with the analytic gradient.
    let h = 1e-3;
    for i in 0..50 {
        let p = Vec3::new(
            0.37 * i as f32,
            1.3 + 0.71 * i as f32,
            -2.1 + 0.29 * i as f32,
        );
        let numeric = Vec3::new(
            hairmesh::noise::noise(p + Vec3::X * h) - hairmesh::noise::noise(p - Vec3::X * h),
            hairmesh::noise::noise(p + Vec3::Y * h) - hairmesh::noise::noise(p - Vec3::Y * h),
            hairmesh::noise::noise(p + Vec3::Z * h) - hairmesh::noise::noise(p - Vec3::Z * h),
        ) / (2.0 * h);
        let analytic = noise_gradient(p);
        assert!(
            (numeric - analytic).length() < 2e-3,
            "at {p}: {numeric} vs {analytic}"
        );
    }
}

#[test]
fn any_coordinate_is_finite_and_the_lattice_repeats_every_256_cells() {
    // Styling frequencies times uv outside [0, 1] reach 2^31 and beyond:
    // no overflow (the test build checks), a finite result, and the same
    // value as the same point 256 cells over, since the table wraps.
    for p in [
        Vec3::new(2f32.powi(31), 3.25, -7.5),
        Vec3::new(-2f32.powi(31), 2f32.powi(40), 1e30),
        Vec3::splat(f32::MAX),
        Vec3::splat(f32::MIN),
    ] {
        let (value, gradient) = noise_with_gradient(p);
        assert!(
            value.is_finite() && gradient.is_finite(),
            "{p}: {value} {gradient}"
        );
    }
    for p in [Vec3::new(0.25, 1.5, 2.75), Vec3::new(-3.125, 0.5, 7.0625)] {
        let shifted = p + Vec3::new(256.0, -512.0, 256.0 * 40.0);
        assert_eq!(noise_with_gradient(p), noise_with_gradient(shifted), "{p}");
    }
}
