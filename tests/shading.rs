//! The fibre shading model (src/shading.rs, twin of shaders/shading/fibre.wgsl):
//! white-furnace energy bounds per lobe, and the melanin colour laws.

use glam::Vec3;
use hairmesh::shading::{
    colour_from_sigma_a, fibre_lobes, multiple_scattering_lobe, multiple_scattering_transmittance,
    sigma_a_from_colour, sigma_a_from_melanin, Fibre, Lobes,
};
use std::f32::consts::PI;

/// Directions on the unit sphere around a fibre along +Y, as (longitudinal
/// angle θ from the normal plane, azimuth φ): the fibre frame of Marschner.
fn direction(theta: f32, phi: f32) -> Vec3 {
    Vec3::new(
        theta.cos() * phi.sin(),
        theta.sin(),
        theta.cos() * phi.cos(),
    )
}

/// ∫ lobe(ωi, ωo) dωo over the sphere (dω = cos θ dθ dφ), midpoint rule.
/// With the cylinder's cosine inside the lobe (pbrt's convention), this is
/// the fraction of the light arriving from ωi that the lobe sends out.
fn integrate(lobe: impl Fn(Vec3) -> Vec3) -> Vec3 {
    // 720 x 720 cells: the narrowest lobe (TT at the lowest roughness tested,
    // β = 0.0125 in sin θ) spans several cells of 0.25 degrees.
    let (n_theta, n_phi) = (720, 720);
    let mut sum = Vec3::ZERO;
    for i in 0..n_theta {
        let theta = -PI / 2.0 + (i as f32 + 0.5) * PI / n_theta as f32;
        let d_theta = PI / n_theta as f32;
        for j in 0..n_phi {
            let phi = -PI + (j as f32 + 0.5) * 2.0 * PI / n_phi as f32;
            let d_phi = 2.0 * PI / n_phi as f32;
            sum += lobe(direction(theta, phi)) * theta.cos() * d_theta * d_phi;
        }
    }
    sum
}

fn white(roughness: f32) -> Fibre {
    Fibre {
        sigma_a: Vec3::ZERO,
        roughness,
        cuticle_tilt: 2f32.to_radians(),
    }
}

const TANGENT: Vec3 = Vec3::Y;

#[test]
fn no_lobe_returns_more_energy_than_it_receives() {
    let mut worst = [0.0f32; 5];
    for roughness in [0.15, 0.35, 0.7] {
        let fibre = white(roughness);
        for theta_i_degrees in [-70.0f32, -30.0, 0.0, 20.0, 60.0] {
            let to_light = direction(theta_i_degrees.to_radians(), 0.0);
            let pick = |f: fn(&Lobes) -> Vec3| {
                integrate(|to_viewer| f(&fibre_lobes(&fibre, TANGENT, to_light, to_viewer))).x
            };
            let r = pick(|l| l.r);
            let tt = pick(|l| l.tt);
            let trt = pick(|l| l.trt);
            let ms = integrate(|to_viewer| {
                Vec3::splat(multiple_scattering_lobe(TANGENT, to_light, to_viewer))
            })
            .x;
            let single = r + tt + trt;
            for (slot, value) in [r, tt, trt, ms, single].into_iter().enumerate() {
                worst[slot] = worst[slot].max(value);
            }
            // Each lobe returns something (the test could fail the other way
            // if a lobe were accidentally zero).
            assert!(
                r > 0.01 && tt > 0.05 && trt > 0.001 && ms > 0.1,
                "roughness {roughness}, θi {theta_i_degrees}: R {r} TT {tt} TRT {trt} MS {ms}"
            );
        }
    }
    eprintln!(
        "largest returned energy: R {:.3} TT {:.3} TRT {:.3} MS {:.3} R+TT+TRT {:.3}",
        worst[0], worst[1], worst[2], worst[3], worst[4]
    );
    // 1% above 1 allowed for the midpoint rule on the narrowest lobes.
    for (name, value) in ["R", "TT", "TRT", "multiple scattering"].iter().zip(worst) {
        assert!(
            value <= 1.01,
            "{name} returns {value} of the energy it receives"
        );
    }
    // Together, the three lobes return up to 1.9% more than they receive
    // (measured: 1.019), because each takes its Fresnel factor at its own
    // angle where Marschner's share one exit offset h: R the half angle's
    // (the offset that mirrors the light to the viewer), TT what the
    // average across the fibre leaves times Karis's exit Fresnel, TRT
    // Karis's at h = √3/2. With R's Fresnel averaged across the fibre
    // once more, as it was, they reached 1.106 toward the pole. Bounded
    // here so that a change that makes it worse fails.
    assert!(
        worst[4] <= 1.03,
        "R+TT+TRT returns {} of the energy it receives",
        worst[4]
    );
}

#[test]
fn absorption_only_removes_energy() {
    let to_light = direction(0.3, 0.4);
    let clear = white(0.35);
    let brown = Fibre {
        sigma_a: sigma_a_from_melanin(0.6, 0.2),
        ..clear
    };
    for to_viewer in [
        direction(0.1, 2.9),
        direction(-0.4, 1.0),
        direction(0.0, -3.0),
    ] {
        let a = fibre_lobes(&clear, TANGENT, to_light, to_viewer);
        let b = fibre_lobes(&brown, TANGENT, to_light, to_viewer);
        assert_eq!(a.r, b.r, "R is a surface reflection, white");
        assert!(b.tt.cmple(a.tt).all() && b.trt.cmple(a.trt).all());
        assert!(b.tt.x > b.tt.z, "melanin absorbs blue more than red");
    }
}

#[test]
fn backlit_hair_transmits_forward() {
    // Light behind the fibre, viewer in front: TT dominates R there.
    let fibre = Fibre {
        sigma_a: sigma_a_from_melanin(0.2, 0.2),
        ..white(0.35)
    };
    let to_light = direction(0.05, PI);
    let to_viewer = direction(0.0, 0.0);
    let lobes = fibre_lobes(&fibre, TANGENT, to_light, to_viewer);
    assert!(
        lobes.tt.x > 5.0 * lobes.r.x,
        "TT {} vs R {}",
        lobes.tt.x,
        lobes.r.x
    );
}

/// Light through a fibre travels along the refracted ray: Beer's law over
/// the chord 2 cos γt / cos θt, θt from Snell's law (pbrt-v4, Cycles'
/// Chiang model), not over the angle outside the fibre, which made the path
/// of hair lit from behind and seen along its length 4-5 times too long
/// (θ near 80°: backlit `ponytail` 0.35x of Cycles' light, 0.50x with the
/// refracted path).
#[test]
fn light_crosses_a_fibre_along_the_refracted_ray() {
    let clear = white(0.35);
    let brown = Fibre {
        sigma_a: sigma_a_from_melanin(0.4, 0.5),
        ..clear
    };
    for theta_degrees in [0.0f32, 40.0, 80.0] {
        // The viewer looks straight at the light through the fibre
        // (φ = π, θo = -θi): the ray crosses the fibre's axis, h = 0.
        let theta = theta_degrees.to_radians();
        let to_light = direction(theta, PI);
        let to_viewer = direction(-theta, 0.0);
        let through = |fibre: &Fibre| fibre_lobes(fibre, TANGENT, to_light, to_viewer).tt;
        let kept = through(&brown) / through(&clear);
        let sin_theta_t = theta.sin() / hairmesh::shading::ETA;
        let path = 2.0 / (1.0 - sin_theta_t * sin_theta_t).sqrt();
        for c in 0..3 {
            let expected = (-brown.sigma_a[c] * path).exp();
            assert!(
                (kept[c] / expected - 1.0).abs() < 0.01,
                "at {theta_degrees} degrees channel {c} keeps {} of the light, Beer's law on the refracted path {expected}",
                kept[c]
            );
        }
    }
}

#[test]
fn melanin_darkens_and_redness_reddens() {
    let mut previous = Vec3::splat(f32::INFINITY);
    for step in 0..=10 {
        let colour = colour_from_sigma_a(sigma_a_from_melanin(step as f32 / 10.0, 0.3));
        assert!(
            colour.cmplt(previous).all() || step == 0,
            "melanin {step}/10: {colour} not darker than {previous}"
        );
        previous = colour;
    }
    let mut previous_ratio = 0.0;
    for step in 0..=10 {
        let colour = colour_from_sigma_a(sigma_a_from_melanin(0.4, step as f32 / 10.0));
        let ratio = colour.x / colour.z;
        assert!(
            ratio > previous_ratio,
            "redness {step}/10: red/blue {ratio}"
        );
        previous_ratio = ratio;
    }
}

#[test]
fn an_rgb_colour_maps_to_absorption_and_back() {
    for colour in [
        Vec3::new(0.047, 0.019, 0.0087),
        Vec3::new(0.6, 0.45, 0.25),
        Vec3::splat(0.9),
    ] {
        let back = colour_from_sigma_a(sigma_a_from_colour(colour));
        assert!(
            (back - colour).abs().max_element() < 1e-4 * colour.max_element().max(1.0),
            "{colour} -> {back}"
        );
    }
}

#[test]
fn thick_light_hair_lets_more_light_through_than_dark() {
    let depth = 6.0;
    let blond = multiple_scattering_transmittance(sigma_a_from_melanin(0.2, 0.2), depth);
    let black = multiple_scattering_transmittance(sigma_a_from_melanin(0.95, 0.1), depth);
    assert!(
        blond.x > 10.0 * black.x && blond.x > (-depth).exp() * 10.0,
        "{blond} {black}"
    );
    assert!(
        black.x >= (-depth).exp(),
        "never less than the single-scattering shadow"
    );
}

/// What Cycles' Principled Hair returns under a uniform white sky (the
/// `furnace` rig's scene, rebuilt by `tests/cycles_reference.py`: the
/// wavy and curly looks, three-quarter camera, head held out, 128 px, 32
/// samples a pixel), normalised by what hair of no absorption returns once
/// the white floor of the cuticle's reflection (what is left at σa = 4) is
/// taken off: (σa per unit radius, wavy, curly). Measured 2026-12-18 with
/// bpy 5.0.1.
const CYCLES_FURNACE: [(f32, f32, f32); 13] = [
    (0.01, 0.9146, 0.9003),
    (0.03, 0.7772, 0.7456),
    (0.06, 0.6278, 0.5889),
    (0.1, 0.4895, 0.448),
    (0.15, 0.3743, 0.3348),
    (0.22, 0.2703, 0.231),
    (0.3, 0.1961, 0.1648),
    (0.4, 0.1382, 0.1142),
    (0.55, 0.0886, 0.0736),
    (0.75, 0.0527, 0.0426),
    (1.0, 0.0297, 0.0234),
    (1.4, 0.013, 0.0099),
    (2.0, 0.004, 0.0031),
];

#[test]
fn the_volume_albedo_is_what_cycles_renders() {
    for (sigma_a, wavy, curly) in CYCLES_FURNACE {
        let fitted = hairmesh::shading::volume_albedo(Vec3::splat(sigma_a)).x;
        let measured = 0.5 * (wavy + curly);
        // Relative, with 0.01 of slack where both are nearly black.
        let error = (fitted - measured).abs() / (measured + 0.01);
        assert!(
            error <= 0.085,
            "σa {sigma_a}: fitted {fitted:.4}, Cycles {measured:.4} ({:.0}% off)",
            error * 100.0
        );
        // Chiang's colour fit, which the volume albedo was before, is far off.
        assert!(colour_from_sigma_a(Vec3::splat(sigma_a)).x < measured);
    }
}

/// Exact unpolarised Fresnel reflectance of a dielectric of index `eta`.
fn dielectric_fresnel(cos_i: f64, eta: f64) -> f64 {
    let sin_t2 = (1.0 - cos_i * cos_i) / (eta * eta);
    let cos_t = (1.0 - sin_t2).max(0.0).sqrt();
    let rs = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
    let rp = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
    0.5 * (rs * rs + rp * rp)
}

#[test]
fn the_fresnel_across_the_fibre_is_the_average_over_its_width() {
    for step in 1..=20 {
        let cos_theta = step as f64 / 20.0;
        let samples = 20_000;
        let average = (0..samples)
            .map(|i| {
                let h = (i as f64 + 0.5) / samples as f64;
                dielectric_fresnel(
                    cos_theta * (1.0 - h * h).sqrt(),
                    hairmesh::shading::ETA as f64,
                )
            })
            .sum::<f64>()
            / samples as f64;
        let fitted = hairmesh::shading::fresnel_across_fibre(cos_theta as f32) as f64;
        assert!(
            (fitted - average).abs() <= 0.14 * average,
            "cos θ {cos_theta}: fit {fitted:.4}, average over the width {average:.4}"
        );
    }
}

/// Chiang et al. 2016's R lobe (pbrt-v3's `HairBSDF`, p = 0, no cuticle
/// tilt) as a pixel covering the fibre sees it, averaged over the offsets
/// h in (-1, 1): d'Eon's M of variance `v`, the exact Fresnel at
/// cos θo cos γo, and the trimmed logistic of Cycles' default radial
/// roughness (βn = 0.3) about Φ = -2γo; `phi` is the azimuth between the
/// light and the viewer.
fn chiang_r(theta_i: f64, theta_o: f64, phi: f64, v: f64) -> f64 {
    use std::f64::consts::PI;
    let m = d_eon_closed_form(theta_i, theta_o, v);
    let beta_n = 0.3f64;
    let s = (PI / 8.0).sqrt() * (0.265 * beta_n + 1.194 * beta_n.powi(2) + 5.372 * beta_n.powi(22));
    let logistic = |x: f64| {
        let e = (-x.abs() / s).exp();
        e / (s * (1.0 + e) * (1.0 + e))
    };
    let cdf = |x: f64| 1.0 / (1.0 + (-x / s).exp());
    let samples = 20_000;
    let sum: f64 = (0..samples)
        .map(|k| {
            let h = -1.0 + 2.0 * (k as f64 + 0.5) / samples as f64;
            let gamma_o = h.asin();
            let attenuation =
                dielectric_fresnel(theta_o.cos() * gamma_o.cos(), hairmesh::shading::ETA as f64);
            let offset = (phi + 2.0 * gamma_o + PI).rem_euclid(2.0 * PI) - PI;
            attenuation * logistic(offset) / (cdf(PI) - cdf(-PI))
        })
        .sum();
    m * sum / samples as f64
}

/// The R lobe is Chiang's (what Cycles renders), all along the specular
/// cone, within 10%: the mirror geometry picks the one offset across the
/// fibre whose normal is the half vector, so R takes the Fresnel of the
/// half angle and the azimuthal `cos(φ/2) / 4` does the averaging over
/// the width. (With the Fresnel averaged across the width on top, as it
/// was, R was 1.7-2x Chiang's: dark hair's highlights white and too
/// bright beside Cycles'.)
#[test]
fn the_r_lobe_is_chiangs_averaged_over_the_fibre() {
    let roughness = 0.4f32;
    let fibre = Fibre {
        sigma_a: Vec3::ZERO,
        roughness,
        cuticle_tilt: 0.0,
    };
    let v = (roughness as f64).powi(4);
    for theta_degrees in [0.0f32, 20.0, 40.0, 60.0] {
        for phi_degrees in [0.0f32, 45.0, 90.0, 120.0, 150.0] {
            let (theta, phi) = (theta_degrees.to_radians(), phi_degrees.to_radians());
            let to_light = direction(theta, phi);
            let to_viewer = direction(-theta, 0.0);
            let ours = fibre_lobes(&fibre, TANGENT, to_light, to_viewer).r.x as f64;
            let reference = chiang_r(theta as f64, -theta as f64, phi as f64, v);
            assert!(
                (ours / reference - 1.0).abs() < 0.10,
                "θ ±{theta_degrees}°, φ {phi_degrees}°: R {ours:.5}, Chiang's {reference:.5}"
            );
        }
    }
}

/// The shader's copies of the fitted constants are the Rust ones.
#[test]
fn the_shaders_carry_the_same_fitted_constants() {
    use hairmesh::shading::*;
    let fibre = include_str!("../shaders/shading/fibre.wgsl");
    let value = |name: &str| -> f32 {
        let line = fibre
            .lines()
            .find(|l| l.starts_with(&format!("const {name}: f32 = ")))
            .unwrap_or_else(|| panic!("fibre.wgsl has no const {name}"));
        line.rsplit("= ")
            .next()
            .unwrap()
            .trim_end_matches(';')
            .parse()
            .unwrap()
    };
    assert_eq!(value("VOLUME_ALBEDO_SCALE"), VOLUME_ALBEDO_SCALE);
    assert_eq!(value("VOLUME_ALBEDO_POWER"), VOLUME_ALBEDO_POWER);
    assert_eq!(
        value("MULTIPLE_SCATTERING_SCALE"),
        MULTIPLE_SCATTERING_SCALE
    );
    assert_eq!(value("MULTIPLE_SCATTERING_LEAK"), MULTIPLE_SCATTERING_LEAK);
    assert_eq!(value("DIRECT_LIGHT_DEPTH_SCALE"), DIRECT_LIGHT_DEPTH_SCALE);
    assert_eq!(value("PIGMENT_VARIATION_SCALE"), PIGMENT_VARIATION_SCALE);
    assert_eq!(value("TIP_ABSORPTION"), TIP_ABSORPTION);
    assert!(fibre.contains("return 0.0845 + 0.747 * pow(clamp(1.0 - cos_theta, 0.0, 1.0), 3.08);"));
    // environment_reflection's fit.
    assert!(fibre.contains("let across = 0.073 - 0.005 * roughness * roughness;"));
    assert!(fibre.contains("let grazing = max(0.56 - 0.5 * roughness, 0.02);"));
}

/// The shaders' copies of the lighting contract's numbers are
/// `hairmesh::lighting`'s (the docs and `render --describe` give those).
#[test]
fn the_shaders_carry_the_lighting_contracts_numbers() {
    use hairmesh::lighting::{STUDIO_RIM_RADIANCE, STUDIO_SKY_DOWN};
    let rig = include_str!("../shaders/shading/rig.wgsl");
    let camera = include_str!("../shaders/shared/camera.wgsl");
    assert!(
        rig.contains(&format!(
            "const STUDIO_RIM_RADIANCE: f32 = {STUDIO_RIM_RADIANCE:?};"
        )),
        "rig.wgsl's rim is not {STUDIO_RIM_RADIANCE}"
    );
    let line = camera
        .lines()
        .find(|l| l.starts_with("const STUDIO_SKY_DOWN: vec3<f32> = vec3<f32>("))
        .expect("camera.wgsl has no const STUDIO_SKY_DOWN");
    let inside = line.split('(').nth(1).unwrap().split(')').next().unwrap();
    let down: Vec<f32> = inside
        .split(',')
        .map(|c| c.trim().parse().unwrap())
        .collect();
    assert_eq!(
        down,
        STUDIO_SKY_DOWN.to_array(),
        "camera.wgsl's studio sky below"
    );
}

/// The environment's sheen (`environment_reflection`) is the R lobe
/// integrated over every incoming direction: within 6% across the view and
/// 30% at 45°, 75° and 85° toward the tip and toward the root, roughness
/// 0.15 to 1, cuticle tilt 0 and 5°.
#[test]
fn the_environment_sheen_is_the_r_lobe_over_the_sphere() {
    use hairmesh::shading::environment_reflection;
    let mut worst = (1.0f32, 0.0, 0.0, 0.0);
    for roughness in [0.15f32, 0.35, 0.7, 1.0] {
        for tilt in [0.0f32, 5.0] {
            let fibre = Fibre {
                sigma_a: Vec3::ZERO,
                roughness,
                cuticle_tilt: tilt.to_radians(),
            };
            for degrees in [0.0f32, 45.0, 75.0, 85.0, -45.0, -75.0, -85.0] {
                let to_viewer = direction(degrees.to_radians(), 0.0);
                let integral =
                    integrate(|to_light| fibre_lobes(&fibre, TANGENT, to_light, to_viewer).r).x;
                let fit = environment_reflection(roughness, tilt.to_radians(), TANGENT, to_viewer);
                let ratio = fit / integral;
                let bound = if degrees == 0.0 { 1.06 } else { 1.30 };
                assert!(
                    ratio < bound && ratio > 1.0 / bound,
                    "roughness {roughness}, tilt {tilt}°, view {degrees}° from across: \
                     fit {fit:.4}, integral {integral:.4}"
                );
                if (ratio.ln()).abs() > worst.0.ln().abs() {
                    worst = (ratio, roughness, tilt, degrees);
                }
            }
        }
    }
    println!(
        "worst fit/integral {:.3} (roughness {}, tilt {}°, {}°)",
        worst.0, worst.1, worst.2, worst.3
    );
}

/// I0(x) by its series in f64, summed until the terms fall away (pbrt-v3
/// sums ten, enough below 12; x of hundreds needs a few times x), for
/// checking the scaled f32 one.
fn bessel_i0_series(x: f64) -> f64 {
    let (mut sum, mut term) = (0.0, 1.0);
    for k in 1..=2000 {
        sum += term;
        term *= (x / 2.0) * (x / 2.0) / (k * k) as f64;
    }
    sum
}

/// d'Eon et al.'s longitudinal lobe of variance `v` by pbrt-v3's closed
/// form in f64, `e^(-sin θi sin θo / v) I0(cos θi cos θo / v) / (2 v
/// sinh(1/v))`: finite while its arguments stay under a few hundred.
fn d_eon_closed_form(theta_i: f64, theta_o: f64, v: f64) -> f64 {
    (-theta_i.sin() * theta_o.sin() / v).exp() * bessel_i0_series(theta_i.cos() * theta_o.cos() / v)
        / (2.0 * v * (1.0 / v).sinh())
}

/// d'Eon's longitudinal lobe (`longitudinal`) is the one pbrt-v3 and
/// Cycles evaluate (their closed form, in f64, within 0.2% where both are
/// finite), integrates to one over the incoming angle (`∫ M cos θi dθi`)
/// at every outgoing angle and width the renderer uses, and, unlike a
/// Gaussian in sin θ, keeps its angular width toward the poles.
#[test]
fn the_longitudinal_lobe_is_d_eons() {
    use hairmesh::shading::longitudinal;
    for v in [0.0004f32, 0.004, 0.015, 0.06, 0.3] {
        for theta_o_degrees in [0.0f32, 30.0, 60.0, 80.0, 88.0] {
            let theta_o = theta_o_degrees.to_radians();
            let (sin_o, cos_o) = theta_o.sin_cos();
            let lobe = |theta_i: f32| {
                let (sin_i, cos_i) = theta_i.sin_cos();
                longitudinal(cos_i, sin_i, cos_o, sin_o, v)
            };
            let n = 20_000;
            let step = PI / n as f32;
            let integral: f32 = (0..n)
                .map(|i| {
                    let theta_i = -PI / 2.0 + (i as f32 + 0.5) * step;
                    lobe(theta_i) * theta_i.cos() * step
                })
                .sum();
            assert!(
                (integral - 1.0).abs() < 0.01,
                "v {v}, θo {theta_o_degrees}°: ∫ M cos θi = {integral}"
            );
            // Against pbrt's closed form where its terms stay finite in f64.
            for theta_i_degrees in [-85.0f64, -60.0, -30.0, -10.0, 0.0, 20.0] {
                let (ti, to, vv) = (theta_i_degrees.to_radians(), theta_o as f64, v as f64);
                let a = ti.cos() * to.cos() / vv;
                if a > 600.0 || 1.0 / vv > 600.0 {
                    continue;
                }
                let exact = d_eon_closed_form(ti, to, vv);
                let ours = lobe(ti as f32) as f64;
                if exact > 1e-6 {
                    assert!(
                        (ours / exact - 1.0).abs() < 2e-3,
                        "v {v}, θo {theta_o_degrees}°, θi {theta_i_degrees}°: {ours} against {exact}"
                    );
                }
            }
        }
    }
    // Its half-width in angle at θo = 80° is about as at 0° (measured: 0.87x,
    // toward the normal plane), where a Gaussian in sin θ of the same width
    // is 1/cos 80° = 5.8x as wide there.
    let half_width = |theta_o: f32| {
        let (sin_o, cos_o) = theta_o.sin_cos();
        let peak = longitudinal(cos_o, -sin_o, cos_o, sin_o, 0.004);
        let mut off = 0.0f32;
        while longitudinal(
            (off - theta_o).cos(),
            (off - theta_o).sin(),
            cos_o,
            sin_o,
            0.004,
        ) > 0.5 * peak
        {
            off += 1e-4;
        }
        off
    };
    let (across, grazing) = (half_width(0.0), half_width(80f32.to_radians()));
    assert!(
        (grazing / across - 1.0).abs() < 0.2,
        "half width {across} across, {grazing} at 80°"
    );
}
