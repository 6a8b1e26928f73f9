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
//!     { "w": [0.0, 0.0, ...], "positions": [[x, y, z], ...] },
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

use super::{HairMesh, Layer, MeshError, Tie, NO_CORNER};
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

/// Writes `mesh` in the version-1 format, compactly: one face, uv or
/// vertex a line, numbers in their shortest form that reads back to the
/// same f32 (so the file loads bit for bit), and `w` left out of a layer
/// whose steps are the uniform default it reads back as.
pub fn to_json(mesh: &HairMesh) -> String {
    use std::fmt::Write;
    fn json(value: impl Serialize) -> String {
        serde_json::to_string(&value).expect("hair mesh serialization cannot fail")
    }
    /// `[`, one item a line (not indented: a hair mesh has thousands of
    /// them), `]`.
    fn rows(out: &mut String, items: impl Iterator<Item = String>) {
        let items: Vec<String> = items.collect();
        let _ = write!(out, "[\n{}\n]", items.join(",\n"));
    }
    let mut out = String::from("{\n");
    let _ = writeln!(out, "  \"format\": {},", json(FORMAT));
    let _ = writeln!(out, "  \"version\": {VERSION},");
    let _ = writeln!(out, "  \"name\": {},", json(&mesh.name));
    let _ = writeln!(out, "  \"unit\": {},", json(default_unit()));
    out.push_str("  \"faces\": ");
    rows(
        &mut out,
        mesh.faces.iter().map(|f| json(super::face_corners(f))),
    );
    out.push_str(",\n  \"uv\": ");
    rows(&mut out, mesh.uv.iter().map(|uv| json(uv.to_array())));
    out.push_str(",\n  \"layers\": [\n");
    let last = (mesh.layers.len() - 1) as f32;
    for (index, layer) in mesh.layers.iter().enumerate() {
        let uniform = layer.w.iter().all(|&w| w == index as f32 / last);
        out.push_str("    {");
        if !uniform {
            let _ = write!(out, "\"w\": {}, ", json(&layer.w));
        }
        out.push_str("\"positions\": ");
        rows(&mut out, layer.positions.iter().map(|p| json(p.to_array())));
        out.push('}');
        out.push_str(if index + 1 < mesh.layers.len() {
            ",\n"
        } else {
            "\n"
        });
    }
    out.push_str("  ]");
    if !mesh.ties.is_empty() {
        let ties = mesh.ties.iter().map(|tie| {
            json(TieFile {
                centre: tie.centre.to_array(),
                axis: tie.axis.to_array(),
                radius: tie.radius,
            })
        });
        out.push_str(",\n  \"ties\": ");
        rows(&mut out, ties);
    }
    out.push_str("\n}\n");
    out
}
