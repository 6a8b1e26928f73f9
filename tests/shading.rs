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
    // Together, Karis's three fits return up to 1.8% more than they receive
    // (measured: 1.018 at θi = -30 degrees), because each lobe takes its
    // Fresnel factor at its own angle where Marschner's share one exit
    // offset h. Bounded here so that a change that makes it worse fails.
    assert!(
        worst[4] <= 1.02,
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
