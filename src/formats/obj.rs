//! Hair meshes as Wavefront OBJ, the format every modeller writes.
//!
//! The convention (also in the README):
//!
//! ```text
//! # name my-style                    optional: the hair mesh's name
//! # tie cx cy cz ax ay az radius     optional: a hair tie (hairmesh's own)
//! o layer_00                         one object per layer, root to tip
//! # w 0                              optional: w of the layer (one value,
//! v x y z                              or one per vertex)
//! vt u v                             on the root layer: the scalp uv
//! f 1/1 2/2 3/3 4/4                  triangles and quads
//! o layer_01
//! # w 0.5
//! v ...                              the same vertex count, in the same order
//! f 5 6 7 8                          the same faces (or none: the root's)
//! ```
//!
//! * Layer k's vertex i is the copy of root vertex i: the order of the `v`
//!   lines is what joins the layers into columns.
//! * Face indices are the file's (1-based, global, or negative: relative);
//!   each layer's faces, taken relative to its own first vertex, must be the
//!   root layer's faces.
//! * `vt` gives every root vertex one uv: a vertex with two different uvs
//!   (a uv seam) is refused, since strands blend uv across faces.
//! * Without `# w`, w steps uniformly with the layer index, as in the JSON
//!   format.
//! * Units are centimetres (export from Blender with a scale of 100).
//! * `vn`, `s`, `g`, `usemtl` and `mtllib` are ignored; any other statement
//!   is an error naming its line.
//!
//! The writer emits exactly this, with every number in Rust's shortest
//! round-trip form, so that a mesh written and read back is bit for bit the
//! same (and generates the same strands).

use crate::hairmesh::file::FileError;
use crate::hairmesh::{face_corners, Face, HairMesh, Layer, Tie, NO_CORNER};
use glam::{Vec2, Vec3};
use std::fmt::Write as _;

/// Writes `mesh` as OBJ text in the convention above.
pub fn to_obj(mesh: &HairMesh) -> String {
    let mut out = String::new();
    let layers = mesh.layers.len();
    let _ = writeln!(
        out,
        "# hair mesh: {layers} layers (one object each, root to tip), {} vertices and {} faces per layer, cm",
        mesh.vertices_per_layer(),
        mesh.faces.len()
    );
    // One line: a name with line breaks in it (JSON allows them) must not
    // write lines of its own into the file.
    let name: String = mesh
        .name
        .chars()
        .map(|c| if c.is_control() { ' ' } else { c })
        .collect();
    let _ = writeln!(out, "# name {name}");
    for tie in &mesh.ties {
        let _ = writeln!(
            out,
            "# tie {} {} {} {} {} {} {}",
            tie.centre.x,
            tie.centre.y,
            tie.centre.z,
            tie.axis.x,
            tie.axis.y,
            tie.axis.z,
            tie.radius
        );
    }
    let per_layer = mesh.vertices_per_layer();
    // Zero-padded so that tools that sort objects by name keep the order.
    let digits = (layers - 1).to_string().len().max(2);
    for (index, layer) in mesh.layers.iter().enumerate() {
        let _ = writeln!(out, "o layer_{index:0digits$}");
        let first_w = layer.w[0];
        if layer.w.iter().all(|&w| w == first_w) {
            let _ = writeln!(out, "# w {first_w}");
        } else {
            out.push_str("# w");
            for w in &layer.w {
                let _ = write!(out, " {w}");
            }
            out.push('\n');
        }
        for p in &layer.positions {
            let _ = writeln!(out, "v {} {} {}", p.x, p.y, p.z);
        }
        if index == 0 {
            for uv in &mesh.uv {
                let _ = writeln!(out, "vt {} {}", uv.x, uv.y);
            }
        }
        let base = index * per_layer + 1;
        for face in &mesh.faces {
            out.push('f');
            for &corner in face_corners(face) {
                let v = base + corner as usize;
                if index == 0 {
                    let _ = write!(out, " {v}/{}", corner + 1);
                } else {
                    let _ = write!(out, " {v}");
                }
            }
            out.push('\n');
        }
    }
    out
}

/// A face as read: its line, and per corner the file's vertex index and
/// texture coordinate index (0-based, global).
type ObjFace = (usize, Vec<(usize, Option<usize>)>);

/// One `o` block as read.
struct ObjectBlock {
    name: String,
    /// Index of its first vertex among the file's `v` lines.
    first_vertex: usize,
    positions: Vec<Vec3>,
    w: Option<Vec<f32>>,
    /// Faces as file vertex indices (0-based, global) and uv indices.
    faces: Vec<ObjFace>,
}

/// Reads a hair mesh from OBJ text (the convention in the module docs);
/// `fallback_name` names it when the file has no `# name` line.
pub fn from_obj(text: &str, fallback_name: &str) -> Result<HairMesh, FileError> {
    let error = |line: usize, message: String| FileError::Obj { line, message };
    let mut name = fallback_name.to_string();
    let mut ties = Vec::new();
    let mut objects: Vec<ObjectBlock> = Vec::new();
    let mut uvs: Vec<Vec2> = Vec::new();
    let mut vertex_total = 0usize;
    for (index, raw) in text.lines().enumerate() {
        let line_number = index + 1;
        let line = raw.trim();
        if line.is_empty() {
            continue;
        }
        let mut words = line.split_whitespace();
        let keyword = words.next().unwrap_or_default();
        let rest: Vec<&str> = words.collect();
        let numbers = |count: std::ops::RangeInclusive<usize>, what: &str| {
            parse_numbers(&rest, count, what).map_err(|m| error(line_number, m.0))
        };
        match keyword {
            "#" => comment(&rest, &mut name, &mut ties, objects.last_mut())
                .map_err(|m| error(line_number, m.0))?,
            _ if keyword.starts_with('#') => {}
            "o" => objects.push(ObjectBlock {
                name: rest.join(" "),
                first_vertex: vertex_total,
                positions: Vec::new(),
                w: None,
                faces: Vec::new(),
            }),
            "v" => {
                let object = objects.last_mut().ok_or_else(|| {
                    error(
                        line_number,
                        "a vertex before the first \"o\" (one object per layer)".into(),
                    )
                })?;
                // x y z, then an optional weight or vertex colour (ignored).
                let p = numbers(3..=7, "a vertex (x y z)")?;
                object.positions.push(Vec3::new(p[0], p[1], p[2]));
                vertex_total += 1;
            }
            "vt" => {
                let t = numbers(1..=3, "a texture coordinate (u v)")?;
                uvs.push(Vec2::new(t[0], t.get(1).copied().unwrap_or(0.0)));
            }
            "f" => {
                let object = objects
                    .last_mut()
                    .ok_or_else(|| error(line_number, "a face before the first \"o\"".into()))?;
                let corners = parse_face(&rest, vertex_total, uvs.len())
                    .map_err(|m| error(line_number, m.0))?;
                object.faces.push((line_number, corners));
            }
            "vn" | "s" | "g" | "usemtl" | "mtllib" => {}
            other => {
                return Err(error(
                    line_number,
                    format!("unknown OBJ statement {other:?} (a hair mesh has o, v, vt and f)"),
                ))
            }
        }
    }
    assemble(name, objects, &uvs, ties)
}

/// One face's corners: (vertex, texture coordinate) indices, 0-based.
type Corners = Vec<(usize, Option<usize>)>;

/// A `#` line: `# name`, `# tie` and `# w` carry the hair mesh's own data;
/// other comments are skipped.
fn comment(
    rest: &[&str],
    name: &mut String,
    ties: &mut Vec<Tie>,
    object: Option<&mut ObjectBlock>,
) -> Result<(), LineProblem> {
    match rest.first().copied() {
        Some("name") => *name = rest[1..].join(" "),
        Some("tie") => {
            let t = parse_numbers(&rest[1..], 7..=7, "a tie (centre, axis, radius)")?;
            ties.push(Tie {
                centre: Vec3::new(t[0], t[1], t[2]),
                axis: Vec3::new(t[3], t[4], t[5]),
                radius: t[6],
            });
        }
        Some("w") => {
            let object = object.ok_or("a \"# w\" line before the first \"o\"")?;
            if object.w.is_some() {
                return Err(format!(
                    "a second \"# w\" line in object {}",
                    crate::preset::echoed(&format!("{:?}", object.name))
                )
                .into());
            }
            object.w = Some(parse_numbers(&rest[1..], 1..=usize::MAX, "w values")?);
        }
        _ => {}
    }
    Ok(())
}

/// The corners of an `f` line (`v`, `v/vt`, `v/vt/vn`, `v//vn`), given the
/// vertices and texture coordinates defined so far.
fn parse_face(rest: &[&str], vertices: usize, uvs: usize) -> Result<Corners, LineProblem> {
    if !(3..=4).contains(&rest.len()) {
        return Err(format!(
            "a face has {} corners; faces must be triangles or quads",
            rest.len()
        )
        .into());
    }
    let mut corners = Vec::with_capacity(4);
    for corner in rest {
        if corner.split('/').count() > 3 {
            return Err(format!(
                "a face corner {} has more than v/vt/vn",
                crate::preset::echoed(&format!("{corner:?}"))
            )
            .into());
        }
        let mut parts = corner.split('/');
        let v = resolve_index(parts.next().unwrap_or(""), vertices, "vertex")?;
        let t = match parts.next() {
            Some(t) if !t.is_empty() => Some(resolve_index(t, uvs, "texture coordinate")?),
            _ => None,
        };
        if corners.iter().any(|&(seen, _)| seen == v) {
            return Err(format!(
                "a face names vertex {} twice ({}): a face's corners are distinct vertices",
                v + 1,
                rest.join(" ")
            )
            .into());
        }
        corners.push((v, t));
    }
    Ok(corners)
}

/// Joins the objects into layers, checking the convention.
fn assemble(
    name: String,
    objects: Vec<ObjectBlock>,
    uvs: &[Vec2],
    ties: Vec<Tie>,
) -> Result<HairMesh, FileError> {
    let root = objects.first().ok_or_else(|| FileError::Obj {
        line: 0,
        message: "no objects: a hair mesh is one \"o\" per layer, root to tip".into(),
    })?;
    let per_layer = root.positions.len();
    let (faces, uv) = root_faces(root, uvs)?;
    let last = objects.len().saturating_sub(1).max(1) as f32;
    let mut layers = Vec::with_capacity(objects.len());
    for (index, object) in objects.iter().enumerate() {
        layers.push(layer(index, object, &faces, per_layer, last)?);
    }
    Ok(HairMesh::new(name, faces, uv, layers)?.with_ties(ties)?)
}

/// The message of an error about `object`, at its first face's line.
fn object_error(object: &ObjectBlock, message: String) -> FileError {
    FileError::Obj {
        line: object.faces.first().map_or(0, |f| f.0),
        message: format!(
            "object {}: {message}",
            crate::preset::echoed(&format!("{:?}", object.name))
        ),
    }
}

/// The root layer's faces, as indices into one layer, and its uv.
fn root_faces(root: &ObjectBlock, uvs: &[Vec2]) -> Result<(Vec<Face>, Vec<Vec2>), FileError> {
    let per_layer = root.positions.len();
    let mut faces: Vec<Face> = Vec::with_capacity(root.faces.len());
    let mut uv: Vec<Option<Vec2>> = vec![None; per_layer];
    for (line, corners) in &root.faces {
        let mut face = [NO_CORNER; 4];
        for (slot, &(v, t)) in corners.iter().enumerate() {
            let local = v
                .checked_sub(root.first_vertex)
                .filter(|&l| l < per_layer)
                .ok_or_else(|| FileError::Obj {
                    line: *line,
                    message: format!(
                        "a face of the root layer uses vertex {} of another object",
                        v + 1
                    ),
                })?;
            face[slot] = local as u32;
            if let Some(t) = t {
                let value = uvs[t];
                match uv[local] {
                    Some(previous) if previous != value => {
                        return Err(FileError::Obj {
                            line: *line,
                            message: format!(
                                "vertex {} has two uvs, {:?} and {:?} (a uv seam): the root layer needs one uv per vertex",
                                v + 1,
                                previous.to_array(),
                                value.to_array()
                            ),
                        })
                    }
                    _ => uv[local] = Some(value),
                }
            }
        }
        faces.push(face);
    }
    let uv: Vec<Vec2> = match uv.iter().position(Option::is_none) {
        None => uv.into_iter().flatten().collect(),
        Some(vertex) if !faces.is_empty() => {
            return Err(object_error(
                root,
                format!(
                "vertex {} of the root layer has no uv: give its faces texture coordinates (v/vt)",
                vertex + 1
            ),
            ))
        }
        Some(_) => Vec::new(),
    };
    Ok((faces, uv))
}

/// Layer `index` of the hair mesh from its object: the root layer's vertex
/// count and faces, and its w (given, or spread evenly over `last` steps).
fn layer(
    index: usize,
    object: &ObjectBlock,
    faces: &[Face],
    per_layer: usize,
    last: f32,
) -> Result<Layer, FileError> {
    if object.positions.len() != per_layer {
        return Err(object_error(
            object,
            format!(
                "layer {index} has {} vertices, but the root layer has {per_layer}",
                object.positions.len()
            ),
        ));
    }
    if index > 0 && !object.faces.is_empty() {
        let own: Vec<Face> = object
            .faces
            .iter()
            .map(|(_, corners)| {
                let mut face = [NO_CORNER; 4];
                for (slot, &(v, _)) in corners.iter().enumerate() {
                    face[slot] = v.wrapping_sub(object.first_vertex) as u32;
                }
                face
            })
            .collect();
        if own != *faces {
            return Err(object_error(
                object,
                format!("layer {index}'s faces differ from the root layer's: every layer has the same faces, in the same order"),
            ));
        }
    }
    let w = match &object.w {
        None => vec![index as f32 / last; per_layer],
        Some(values) if values.len() == 1 => vec![values[0]; per_layer],
        Some(values) if values.len() == per_layer => values.clone(),
        Some(values) => {
            return Err(object_error(
                object,
                format!(
                    "\"# w\" has {} values: give one for the layer or one per vertex ({per_layer})",
                    values.len()
                ),
            ))
        }
    };
    Ok(Layer {
        positions: object.positions.clone(),
        w,
    })
}

crate::message_error!(
    /// What is wrong with one line (the caller adds its number).
    LineProblem
);

/// `count` finite numbers.
fn parse_numbers(
    words: &[&str],
    count: std::ops::RangeInclusive<usize>,
    what: &str,
) -> Result<Vec<f32>, LineProblem> {
    if !count.contains(&words.len()) {
        return Err(format!(
            "expected {what}, got {}",
            crate::preset::echoed(&format!("{:?}", words.join(" ")))
        )
        .into());
    }
    words
        .iter()
        .map(|word| match word.parse::<f32>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(format!(
                "{} is not a finite number (in {what})",
                crate::preset::echoed(&format!("{word:?}"))
            )
            .into()),
        })
        .collect()
}

/// An OBJ index (1-based, or negative: counted back from the last defined)
/// as a 0-based index below `defined`.
fn resolve_index(text: &str, defined: usize, what: &str) -> Result<usize, LineProblem> {
    let value: i64 = text.parse().map_err(|_| {
        format!(
            "{} is not a {what} index",
            crate::preset::echoed(&format!("{text:?}"))
        )
    })?;
    let index = match value {
        v if v > 0 => v - 1,
        v if v < 0 => defined as i64 + v,
        _ => -1,
    };
    if index < 0 || index >= defined as i64 {
        return Err(
            format!("{what} index {value} is out of range ({defined} defined so far)").into(),
        );
    }
    Ok(index as usize)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hairmesh::builtin;

    #[test]
    fn every_builtin_hair_mesh_round_trips_bit_for_bit() {
        for name in builtin::NAMES {
            let mesh = builtin::builtin(name).unwrap();
            let back = from_obj(&to_obj(&mesh), "unnamed").unwrap();
            assert_eq!(back, mesh, "{name}");
        }
    }

    fn quad_layers(w_lines: [&str; 3]) -> String {
        let mut text = String::new();
        for (layer, w) in w_lines.iter().enumerate() {
            let y = -2 * layer as i32;
            text += &format!("o layer{layer}\n{w}\nv 0 {y} 0\nv 1 {y} 0\nv 1 {y} 1\nv 0 {y} 1\n");
            if layer == 0 {
                text += "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 2/2 3/3 4/4\n";
            }
        }
        text
    }

    #[test]
    fn w_defaults_to_uniform_steps_and_reads_one_value_or_one_per_vertex() {
        let mesh = from_obj(&quad_layers(["", "", ""]), "q").unwrap();
        assert_eq!(mesh.layers[1].w, vec![0.5; 4]);
        assert_eq!(mesh.name, "q");
        let mesh = from_obj(&quad_layers(["# w 0", "# w 0.3 0.3 0.4 0.4", "# w 1"]), "q").unwrap();
        assert_eq!(mesh.layers[1].w, vec![0.3, 0.3, 0.4, 0.4]);
    }

    #[test]
    fn broken_files_are_refused_with_the_line_and_what_is_wrong() {
        let good = quad_layers(["", "", ""]);
        let cases = [
            (good.replace("v 1 -2 0\n", ""), "layer 1 has 3 vertices"),
            (
                good.replace("f 1/1 2/2 3/3 4/4", "f 1/1 2/2 3/3 9/4"),
                "vertex index 9 is out of range",
            ),
            (
                good.replace("vt 0 1\n", "vt 0 1\nvt 5 5\n")
                    .replace("4/4", "4/5")
                    .replace("f 1/1", "f 4/4 3/3 2/2\nf 1/1"),
                "two uvs",
            ),
            (good.replace("f 1/1 2/2 3/3 4/4", "f 1 2 3 4"), "has no uv"),
            (
                good.replace("v 0 0 0", "v 0 nan 0"),
                "line 3: \"nan\" is not a finite number",
            ),
            (
                good.replace("o layer1\n", "o layer1\ncurv 1 2\n"),
                "unknown OBJ statement \"curv\"",
            ),
            (
                format!("{good}f 5 6 7\n"),
                "faces differ from the root layer's",
            ),
            (
                good.replace("o layer2\n", "o layer2\n# w 1 2\n"),
                "\"# w\" has 2 values",
            ),
            (String::new(), "no objects"),
            (
                good.replace("o layer1", "o layer1\n# w 0")
                    .replace("o layer2", "o layer2\n# w 0"),
                "w of vertex",
            ),
        ];
        for (text, expected) in cases {
            let message = from_obj(&text, "q").unwrap_err().to_string();
            assert!(
                message.contains(expected),
                "{message:?} should say {expected:?}"
            );
            assert!(!message.contains('\n'), "one line: {message:?}");
        }
    }
}
