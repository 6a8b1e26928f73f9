//! The hair mesh JSON file format, version 1.
//!
//! ```json
//! {
//!   "format": "hairmesh/hair-mesh",
//!   "version": 1,
//!   "name": "my-style",
//!   "unit": "cm",
//!   "faces": [[0, 1, 5, 4], [1, 2, 5]],
//!   "uv": [[0.0, 0.0], [0.5, 0.0], ...],
//!   "layers": [
//!     { "positions": [[x, y, z], ...], "w": [0.0, 0.0, ...] },
//!     ...
//!   ]
//! }
//! ```
//!
//! `faces` are the root layer's triangles and quads (indices into one layer,
//! counter-clockwise seen from outside); `uv` has one entry per root vertex;
//! `layers[0]` is the root layer and the last one the tip layer, all with the
//! same vertex count. `w` may be left out of a layer: it then defaults to the
//! layer's index divided by the last index (uniform steps). Unknown fields are
//! rejected by name, and the loaded mesh is validated ([`super::HairMesh::validate`]).

use super::{Face, HairMesh, Layer, MeshError, Tie, NO_CORNER};
use glam::{Vec2, Vec3};
use serde::{Deserialize, Serialize};
use std::path::Path;
use thiserror::Error;

/// The value of the `format` field.
pub const FORMAT: &str = "hairmesh/hair-mesh";
/// The newest version this code reads and the one it writes.
pub const VERSION: u32 = 1;

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct HairMeshFile {
    format: String,
    version: u32,
    #[serde(default)]
    name: String,
    #[serde(default = "default_unit")]
    unit: String,
    faces: Vec<Vec<u32>>,
    uv: Vec<[f32; 2]>,
    layers: Vec<LayerFile>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    ties: Vec<TieFile>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct TieFile {
    centre: [f32; 3],
    axis: [f32; 3],
    radius: f32,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct LayerFile {
    positions: Vec<[f32; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    w: Option<Vec<f32>>,
}

fn default_unit() -> String {
    "cm".into()
}

/// Why a hair mesh file could not be read.
#[derive(Debug, Error)]
pub enum FileError {
    #[error("cannot read hair mesh file {path}: {message}")]
    Io { path: String, message: String },
    #[error("hair mesh JSON is malformed: {0}")]
    Json(#[from] serde_json::Error),
    #[error("not a hair mesh file: \"format\" is {0:?}, expected \"{FORMAT}\"")]
    Format(String),
    #[error("hair mesh file version {0} is not supported: this hairmesh reads version {VERSION}..={VERSION}")]
    Version(u32),
    #[error("hair mesh unit {0:?} is not supported (only \"cm\")")]
    Unit(String),
    #[error("invalid hair mesh: {0}")]
    Invalid(#[from] MeshError),
    /// A line of an OBJ hair mesh (`crate::formats::obj`); line 0: the file as a whole.
    #[error("{}", if *line == 0 { format!("hair mesh OBJ: {message}") } else { format!("hair mesh OBJ line {line}: {message}") })]
    Obj { line: usize, message: String },
}

/// Parses and validates a hair mesh from JSON text.
pub fn from_json(text: &str) -> Result<HairMesh, FileError> {
    let file: HairMeshFile = serde_json::from_str(text)?;
    if file.format != FORMAT {
        return Err(FileError::Format(file.format));
    }
    if file.version != VERSION {
        return Err(FileError::Version(file.version));
    }
    if file.unit != "cm" {
        return Err(FileError::Unit(file.unit));
    }
    let mut faces = Vec::with_capacity(file.faces.len());
    for (index, corners) in file.faces.iter().enumerate() {
        faces.push(match corners.as_slice() {
            &[a, b, c] => [a, b, c, NO_CORNER],
            // The fourth slot's "no corner" marker is not a vertex index:
            // written as one, it is out of range, not a triangle.
            &[_, _, _, NO_CORNER] => {
                return Err(MeshError::IndexOutOfRange {
                    face: index,
                    index: NO_CORNER,
                    vertex_count: file.layers.first().map_or(0, |l| l.positions.len()),
                }
                .into())
            }
            &[a, b, c, d] => [a, b, c, d],
            other => {
                return Err(MeshError::FaceArity {
                    face: index,
                    found: other.len(),
                }
                .into())
            }
        });
    }
    let last = file.layers.len().saturating_sub(1).max(1) as f32;
    let layers = file
        .layers
        .into_iter()
        .enumerate()
        .map(|(index, layer)| {
            let count = layer.positions.len();
            Layer {
                positions: layer.positions.into_iter().map(Vec3::from).collect(),
                w: layer.w.unwrap_or_else(|| vec![index as f32 / last; count]),
            }
        })
        .collect();
    let uv = file.uv.into_iter().map(Vec2::from).collect();
    let ties = file
        .ties
        .iter()
        .map(|tie| Tie {
            centre: Vec3::from(tie.centre),
            axis: Vec3::from(tie.axis),
            radius: tie.radius,
        })
        .collect();
    Ok(HairMesh::new(file.name, faces, uv, layers)?.with_ties(ties)?)
}

/// Reads and validates a hair mesh file.
pub fn load(path: &Path) -> Result<HairMesh, FileError> {
    let text = crate::files::read_text(path).map_err(|e| FileError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    from_json(&text)
}

/// Writes `mesh` in the version-1 format (w always written out).
pub fn to_json(mesh: &HairMesh) -> String {
    let file = HairMeshFile {
        format: FORMAT.into(),
        version: VERSION,
        name: mesh.name.clone(),
        unit: default_unit(),
        faces: mesh
            .faces
            .iter()
            .map(|face: &Face| super::face_corners(face).to_vec())
            .collect(),
        uv: mesh.uv.iter().map(|uv| uv.to_array()).collect(),
        layers: mesh
            .layers
            .iter()
            .map(|layer| LayerFile {
                positions: layer.positions.iter().map(|p| p.to_array()).collect(),
                w: Some(layer.w.clone()),
            })
            .collect(),
        ties: mesh
            .ties
            .iter()
            .map(|tie| TieFile {
                centre: tie.centre.to_array(),
                axis: tie.axis.to_array(),
                radius: tie.radius,
            })
            .collect(),
    };
    serde_json::to_string_pretty(&file).expect("hair mesh serialization cannot fail")
}
