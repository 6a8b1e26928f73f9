//! What the groom writers ([`super::cyhair`], [`super::usd`]) need of a
//! generated look: the points (root first, at uniform steps of w, so linear
//! curves through them are exact), a width per point that tapers from
//! `strands.width` at the root to [`TIP_WIDTH_FRACTION`] of it at the tip
//! (as the renderer draws it), a linear RGB colour per point from the
//! look's pigment and each strand's variation (the shader's formula), and
//! each strand's root uv. Lengths are centimetres, +Y is up.

use crate::generate::GeneratorInputs;
use crate::layout::{StrandVertex, TIP_WIDTH_FRACTION};
use crate::preset::Preset;
use glam::Vec3;

/// What the writers need of a generated look.
pub struct StrandExport<'a> {
    /// Every strand's `segments + 1` vertices, strand by strand.
    pub vertices: &'a [StrandVertex],
    pub strand_count: u32,
    pub segments: u32,
    /// Root width (diameter), cm.
    pub root_width: f32,
    /// The look's absorption and per-strand pigment variation.
    sigma_a: Vec3,
    variation: f32,
    /// Each strand's root uv on the scalp.
    pub root_uv: Vec<[f32; 2]>,
    /// One line on what made these strands.
    pub info: String,
}

impl<'a> StrandExport<'a> {
    /// The export of `vertices`, generated from `inputs` for `preset`.
    pub fn new(preset: &Preset, inputs: &GeneratorInputs, vertices: &'a [StrandVertex]) -> Self {
        StrandExport {
            vertices,
            strand_count: preset.strands.count,
            segments: preset.strands.segments,
            root_width: preset.strands.width,
            sigma_a: preset.shading.sigma_a(),
            variation: preset.shading.variation,
            root_uv: (0..preset.strands.count)
                .map(|strand| crate::generate::strand_root_uv(inputs, strand).to_array())
                .collect(),
            info: format!(
                "hairmesh {} on {}",
                env!("CARGO_PKG_VERSION"),
                preset.hair_mesh
            ),
        }
    }

    /// Points per strand.
    pub fn points_per_strand(&self) -> usize {
        self.segments as usize + 1
    }

    /// Width (diameter, cm) at `vertex`.
    pub fn width(&self, vertex: &StrandVertex) -> f32 {
        self.root_width * (1.0 + (TIP_WIDTH_FRACTION - 1.0) * vertex.w)
    }

    /// Linear RGB colour at `vertex`: the shader's pigment, varied per
    /// strand and a little lighter toward the tip.
    pub fn colour(&self, vertex: &StrandVertex) -> [f32; 3] {
        use crate::shading::{colour_from_sigma_a, strand_sigma_a};
        colour_from_sigma_a(strand_sigma_a(
            self.sigma_a,
            vertex.shade,
            self.variation,
            vertex.w,
        ))
        .to_array()
    }

    /// The strands' bounds, widened by half the widest width (the extent
    /// USD computes for curves).
    pub fn extent(&self) -> (Vec3, Vec3) {
        let mut min = Vec3::splat(f32::INFINITY);
        let mut max = Vec3::splat(f32::NEG_INFINITY);
        for v in self.vertices {
            let p = Vec3::from(v.position);
            min = min.min(p);
            max = max.max(p);
        }
        let half = Vec3::splat(self.root_width * 0.5);
        (min - half, max + half)
    }
}
