//! Frizz (supplement eq. 2): a noise direction sampled at the strand's root
//! uv, applied to the whole strand and growing toward the tip.
//!
//! `d = a (w)^b Psi([u f, v f, 0])`, with Psi the gradient of Improved Noise.
//! Mirrors `shaders/styling/frizz.wgsl`.

use crate::math::pow_safe;
use crate::noise::noise_gradient;
use glam::{Vec2, Vec3};
use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Frizz {
    /// `a_frizz`: offset scale in cm (the noise gradient has magnitude up to about 2).
    pub amplitude: f32,
    /// `b_frizz`: how the offset grows along the strand (`w^b`).
    pub amplitude_exponent: f32,
    /// `f_frizz`: noise frequency over uv (cells per unit of uv).
    pub frequency: f32,
}

impl Default for Frizz {
    fn default() -> Self {
        Frizz {
            amplitude: 0.0,
            amplitude_exponent: 1.0,
            frequency: 20.0,
        }
    }
}

/// Frizz perturbation in the styling frame at `w` for a strand whose
/// (possibly clump-blended) root uv is `uv`.
#[inline]
pub fn frizz(params: &Frizz, uv: Vec2, w: f32) -> Vec3 {
    let direction = noise_gradient((uv * params.frequency).extend(0.0));
    direction * (params.amplitude * pow_safe(w, params.amplitude_exponent))
}
