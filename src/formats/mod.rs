//! File formats other than the project's own JSON:
//!
//! * grooms (explicit strands) out and in: cyHair `.hair` ([`cyhair`]) and
//!   a text USD layer of `BasisCurves` ([`usd`]); read into a [`groom::Groom`];
//! * hair meshes in and out as Wavefront OBJ ([`obj`]), beside the JSON of
//!   [`crate::hairmesh::file`]: [`load_hair_mesh`] picks by extension.
//!
//! The export:
//! Both formats carry the same strands ([`StrandExport`]): the generated
//! points (root first, at uniform steps of w, so linear curves through them
//! are exact), a width per point that tapers from `strands.width` at the
//! root to [`TIP_WIDTH_FRACTION`] of it at the tip (as the renderer draws
//! it), a linear RGB colour per point from the look's pigment and each
//! strand's variation (the shader's formula), and each strand's root uv.
//! Lengths are centimetres, +Y is up.

pub mod cyhair;
pub mod groom;
pub mod obj;
pub mod usd;

use crate::hairmesh::file::FileError;
use crate::hairmesh::HairMesh;
use std::path::Path;

use crate::layout::StrandVertex;
use crate::preset::Preset;
use crate::strands::GeneratorInputs;
use glam::Vec3;

/// A strand's width at the tip, as a fraction of its root width (the
/// renderer's taper).
pub const TIP_WIDTH_FRACTION: f32 = crate::gpu::renderer::TIP_WIDTH_FRACTION;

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
                .map(|strand| crate::strands::strand_root_uv(inputs, strand).to_array())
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

/// Reads and validates a hair mesh file: OBJ when the name ends in `.obj`,
/// else the JSON format.
pub fn load_hair_mesh(path: &Path) -> Result<HairMesh, FileError> {
    let text = crate::files::read_text(path).map_err(|message| FileError::Io {
        path: path.display().to_string(),
        message,
    })?;
    if has_extension(path, "obj") {
        let stem = path
            .file_stem()
            .map_or_else(String::new, |s| s.to_string_lossy().into_owned());
        obj::from_obj(&text, &stem)
    } else {
        crate::hairmesh::file::from_json(&text)
    }
}

/// `mesh` as the text of a file named `path`: OBJ when the name ends in
/// `.obj`, else the JSON format (the counterpart of [`load_hair_mesh`]).
pub fn hair_mesh_text(mesh: &HairMesh, path: &Path) -> String {
    if has_extension(path, "obj") {
        obj::to_obj(mesh)
    } else {
        crate::hairmesh::file::to_json(mesh)
    }
}

/// Whether `path`'s extension is `extension` (ASCII case ignored).
pub fn has_extension(path: &Path, extension: &str) -> bool {
    path.extension()
        .is_some_and(|e| e.to_string_lossy().eq_ignore_ascii_case(extension))
}
