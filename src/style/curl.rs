//! Curl (supplement eqs. 4-5): a spiral around the strand.
//!
//! `d = a (w)^b [cos theta, sin theta, 0]`,
//! `theta = 2 pi r (Psi_w([u f, v f, 0]) + (w)^c)`, with Psi_w the scalar
//! Improved Noise that shifts each strand's phase. Over a strand theta turns
//! exactly `r` times (w^c runs from 0 to 1); `c` moves the turns toward the
//! tip (c > 1) or the root (c < 1). Mirrors `shaders/styling/curl.wgsl`.

use crate::math::{fract, pow_safe};
use crate::noise::noise;
use glam::{Vec2, Vec3};
use serde::{Deserialize, Serialize};
use std::f32::consts::TAU;

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Curl {
    /// `a_curl`: spiral radius at the tip, in cm.
    pub amplitude: f32,
    /// `b_curl`: how the radius grows along the strand (`w^b`).
    pub amplitude_exponent: f32,
    /// `c_curl`: shifts the rotations toward the tip (> 1) or the root (< 1).
    pub distribution_exponent: f32,
    /// `f_curl`: frequency of the phase noise over uv.
    pub frequency: f32,
    /// `r_curl`: number of spiral rotations from root to tip.
    pub rotations: f32,
}

impl Default for Curl {
    fn default() -> Self {
        Curl {
            amplitude: 0.0,
            amplitude_exponent: 1.0,
            distribution_exponent: 1.0,
            frequency: 10.0,
            rotations: 4.0,
        }
    }
}

/// The spiral's angle in turns (theta / 2 pi) at (uv, w).
#[inline]
pub fn curl_turns(params: &Curl, uv: Vec2, w: f32) -> f32 {
    let phase = noise((uv * params.frequency).extend(0.0));
    params.rotations * (phase + pow_safe(w, params.distribution_exponent))
}

/// Curl perturbation in the styling frame at (uv, w); `uv` is the clump
/// centre's for clumped strands.
#[inline]
pub fn curl(params: &Curl, uv: Vec2, w: f32) -> Vec3 {
    // Reduce to one turn before the trigonometry: f32 sin/cos of hundreds of
    // radians lose digits, differently on CPU and GPU.
    let theta = TAU * fract(curl_turns(params, uv, w));
    let radius = params.amplitude * pow_safe(w, params.amplitude_exponent);
    Vec3::new(theta.cos(), theta.sin(), 0.0) * radius
}
