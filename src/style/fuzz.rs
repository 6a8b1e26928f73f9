//! Fuzz (supplement eq. 1): a random offset per strand, the same direction
//! for all its vertices, growing from root to tip.
//!
//! `d = a (w)^b [cos phi, sin phi, 0] (xi_a)^c`, `phi = 2 pi xi_phi`.
//! Mirrors `shaders/styling/fuzz.wgsl`.

use crate::math::pow_safe;
use glam::Vec3;
use serde::{Deserialize, Serialize};
use std::f32::consts::TAU;

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Fuzz {
    /// `a_fuzz`: largest offset at the tip, in cm.
    pub amplitude: f32,
    /// `b_fuzz`: how the offset grows along the strand (`w^b`).
    pub amplitude_exponent: f32,
    /// `c_fuzz`: shapes the distribution of magnitudes over strands
    /// (`xi^c`: larger values make most strands fuzz less).
    pub distribution_exponent: f32,
}

impl Default for Fuzz {
    fn default() -> Self {
        Fuzz {
            amplitude: 0.0,
            amplitude_exponent: 1.0,
            distribution_exponent: 1.0,
        }
    }
}

/// Fuzz perturbation in the styling frame at `w`, for a strand with random
/// numbers `xi_amplitude` and `xi_angle` in [0, 1).
#[inline]
pub fn fuzz(params: &Fuzz, w: f32, xi_amplitude: f32, xi_angle: f32) -> Vec3 {
    let phi = TAU * xi_angle;
    let magnitude = params.amplitude
        * pow_safe(w, params.amplitude_exponent)
        * pow_safe(xi_amplitude, params.distribution_exponent);
    Vec3::new(phi.cos(), phi.sin(), 0.0) * magnitude
}
