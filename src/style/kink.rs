//! Kink (supplement eq. 3): like frizz, but the noise is sampled per vertex,
//! with separate frequencies across the scalp (uv) and along the hair (w).
//!
//! `d = a (w)^b Psi([u f_uv, v f_uv, w f_w])`.
//! Mirrors `shaders/styling/kink.wgsl`.

use crate::math::pow_safe;
use crate::noise::noise_gradient;
use glam::{Vec2, Vec3};
use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Kink {
    /// `a_kink`: offset scale in cm.
    pub amplitude: f32,
    /// `b_kink`: how the offset grows along the strand (`w^b`).
    pub amplitude_exponent: f32,
    /// `f_kink^uv`: noise frequency across the scalp.
    pub frequency_uv: f32,
    /// `f_kink^w`: noise frequency along the strand (kinks per strand, roughly).
    pub frequency_w: f32,
}

impl Default for Kink {
    fn default() -> Self {
        Kink {
            amplitude: 0.0,
            amplitude_exponent: 1.0,
            frequency_uv: 20.0,
            frequency_w: 8.0,
        }
    }
}

/// Kink perturbation in the styling frame at (uv, w).
#[inline]
pub fn kink(params: &Kink, uv: Vec2, w: f32) -> Vec3 {
    let p = (uv * params.frequency_uv).extend(w * params.frequency_w);
    noise_gradient(p) * (params.amplitude * pow_safe(w, params.amplitude_exponent))
}
