//! The hair mesh: a root layer of faces over the scalp and `L >= 2` further
//! layers of the same topology, extruded outward/downward. One root face
//! together with its copies in every layer is a *bundle*; all strands grown
//! from that face stay inside it.
//!
//! ```text
//!   layer L (tip, w = 1)    o-----o-----o
//!        ...                |     |     |        one column = one root vertex
//!   layer 1                 o-----o-----o        and its copies, joined by a
//!   layer 0 (root, w = 0)   o=====o=====o        smooth curve through the layers
//!                            scalp
//! ```
//!
//! * `faces` index the vertices of one layer; every layer uses the same
//!   indices. A face is a triangle or a quad; a triangle stores
//!   [`NO_CORNER`] in its fourth slot, which keeps faces fixed-size for the GPU.
//! * `uv` is the 2D parametrization of the scalp, one per root vertex: every
//!   layer vertex inherits the uv of the root vertex it was extruded from.
//! * `w` runs along the extrusion, per layer vertex: 0 on the root layer, 1 on
//!   the tip layer, strictly increasing in between.
//!
//! Units are centimetres throughout (the built-in head is about 15 cm wide),
//! and styling amplitudes are lengths in the same unit. The JSON file format
//! is in [`file`] and documented in the README.

pub mod builtin;
pub mod column;
pub mod evaluate;
pub mod file;

use glam::{Vec2, Vec3};
use thiserror::Error;

/// Marks the unused fourth corner of a triangular face.
pub const NO_CORNER: u32 = u32::MAX;

/// A face of the root layer: three or four vertex indices.
pub type Face = [u32; 4];

/// Corners of a face that are in use (3 for a triangle, 4 for a quad).
pub fn face_corners(face: &Face) -> &[u32] {
    if face[3] == NO_CORNER {
        &face[..3]
    } else {
        &face[..]
    }
}

/// One layer of the hair mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct Layer {
    pub positions: Vec<Vec3>,
    pub w: Vec<f32>,
}

/// A validated-on-construction volumetric hair mesh (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct HairMesh {
    pub name: String,
    pub faces: Vec<Face>,
    pub uv: Vec<Vec2>,
    pub layers: Vec<Layer>,
    /// Bands that gather the hair (a ponytail's elastic), drawn with the head.
    pub ties: Vec<Tie>,
}

/// An elastic band around gathered hair: a flat ring around `centre`, in
/// the plane normal to `axis` (the direction the hair runs through it),
/// hugging hair that fills a disc of `radius`. The hair mesh's layers must
/// gather the hair inside it themselves; the dynamics then hold what it
/// gathers where the head carries it (`crate::dynamics::held_by_ties`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tie {
    pub centre: Vec3,
    pub axis: Vec3,
    /// Radius of the gathered hair inside the band, cm.
    pub radius: f32,
}

/// The largest tie radius accepted, cm (a band around a whole head).
pub const MAX_TIE_RADIUS: f32 = 30.0;
/// Largest coordinate magnitude of a hair mesh vertex or tie, cm (100 m).
/// Past it f32 positions are coarser than a hair's width (1e-3 cm steps
/// at 1e4), and a typo'd exponent is caught here rather than drawn.
pub const MAX_COORDINATE: f32 = 1e4;
/// Largest uv magnitude: uv is a scalp parametrization over [0, 1]^2;
/// beyond this bound the clump grid and noise lose their precision.
pub const MAX_UV: f32 = 1e3;
/// Smallest step of w from one layer to the next. The column spline's
/// tangents divide by w steps and scale by their ratio: a step of 1e-7
/// next to one of 0.5 throws a vertex 10^6 times its layer's offset away,
/// and steps below f32's resolution give NaN.
pub const MIN_W_STEP: f32 = 1e-3;
/// How far a column's curve may stray from the segment between two
/// layers, in the column's longest layer-to-layer segments. The
/// non-uniform Catmull-Rom tangent at a layer weighs its neighbours by the
/// ratio of the w steps around it, so a tiny step beside a long one (0.001
/// next to 1) sent strands 890 cm away. With this bound every strand point
/// lies within one longest segment of the hair mesh's bounding box.
pub const MAX_COLUMN_OVERSHOOT: f32 = 1.0;

/// Everything that can be wrong with a hair mesh, each naming the culprit.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum MeshError {
    #[error("hair mesh has {found} layer(s); it needs the root layer and at least 2 more")]
    TooFewLayers { found: usize },
    #[error("hair mesh has no faces")]
    NoFaces,
    #[error("layer {layer} has {found} vertices, but the root layer has {expected}")]
    LayerSize {
        layer: usize,
        found: usize,
        expected: usize,
    },
    #[error("layer {layer} has {found} w values for {expected} vertices")]
    WCount {
        layer: usize,
        found: usize,
        expected: usize,
    },
    #[error("uv has {found} entries, but the root layer has {expected} vertices: it takes one uv per root vertex")]
    UvCount { found: usize, expected: usize },
    #[error("face {face} has {found} corners; faces must be triangles or quads")]
    FaceArity { face: usize, found: usize },
    #[error("face {face} refers to vertex {index}, but layers have only {vertex_count} vertices")]
    IndexOutOfRange {
        face: usize,
        index: u32,
        vertex_count: usize,
    },
    #[error("face {face} uses vertex {index} twice")]
    RepeatedCorner { face: usize, index: u32 },
    #[error("face {face} is degenerate in layer {layer}: its corners coincide or lie on one line (area {area:e} cm² for edges up to {edge:e} cm)")]
    DegenerateFace {
        face: usize,
        layer: usize,
        area: f32,
        edge: f32,
    },
    #[error("{what} of vertex {vertex} in layer {layer} is {value:?}: coordinates must lie within ±{MAX_COORDINATE} cm")]
    OutOfBounds {
        what: &'static str,
        layer: usize,
        vertex: usize,
        value: [f32; 3],
    },
    #[error("uv of vertex {vertex} is {value:?}: uv must lie within ±{MAX_UV} (the scalp is parametrized over [0, 1]²)")]
    UvOutOfBounds { vertex: usize, value: [f32; 2] },
    #[error("w of vertex {vertex} steps by {step:e} from layer {} to layer {layer}: each step must be at least {MIN_W_STEP} to interpolate", layer - 1)]
    WStepTooSmall {
        vertex: usize,
        layer: usize,
        step: f32,
    },
    #[error("column {vertex} between layers {} and {layer} can stray {overshoot:.3} cm from its layers, more than its longest segment ({longest:.3} cm): its w steps there differ too much (w {w_before} to {w_after})", layer - 1)]
    ColumnOvershoot {
        vertex: usize,
        layer: usize,
        overshoot: f32,
        longest: f32,
        w_before: f32,
        w_after: f32,
    },
    #[error(
        "face {face} is degenerate in uv (zero uv area): the scalp parametrization must be 2D"
    )]
    DegenerateUv { face: usize },
    #[error("face {face} crosses itself in uv (its corners are not in order around it)")]
    TwistedFace { face: usize },
    #[error("face {face} has the corners of face {first}: each face once")]
    DuplicateFace { face: usize, first: usize },
    #[error("{what} of vertex {vertex} in layer {layer} is not finite")]
    NonFinite {
        what: &'static str,
        layer: usize,
        vertex: usize,
    },
    #[error("tie {tie}: {problem}")]
    BadTie { tie: usize, problem: String },
    #[error("uv of vertex {vertex} is not finite")]
    NonFiniteUv { vertex: usize },
    #[error("w of vertex {vertex} is {found} in layer {layer}: w must be 0 on the root layer, 1 on the tip layer and increase strictly in between")]
    WOrder {
        vertex: usize,
        layer: usize,
        found: f32,
    },
}

impl HairMesh {
    /// Builds and validates a hair mesh.
    pub fn new(
        name: impl Into<String>,
        faces: Vec<Face>,
        uv: Vec<Vec2>,
        layers: Vec<Layer>,
    ) -> Result<Self, MeshError> {
        let mesh = HairMesh {
            name: name.into(),
            faces,
            uv,
            layers,
            ties: Vec::new(),
        };
        mesh.validate()?;
        Ok(mesh)
    }

    /// The same hair mesh with `ties` drawn around it.
    pub fn with_ties(mut self, ties: Vec<Tie>) -> Result<Self, MeshError> {
        self.ties = ties;
        self.validate()?;
        Ok(self)
    }

    /// Vertices per layer.
    pub fn vertices_per_layer(&self) -> usize {
        self.uv.len()
    }

    /// Number of layers, the root layer included (`L + 1`).
    pub fn layer_count(&self) -> usize {
        self.layers.len()
    }

    /// All vertices of all layers.
    pub fn vertex_count(&self) -> usize {
        self.vertices_per_layer() * self.layer_count()
    }

    /// Bytes the hair mesh occupies as the generator reads it: per layer vertex
    /// a position and w (4 x f32), per root vertex a uv (2 x f32), per face
    /// four u32 corner indices.
    pub fn byte_size(&self) -> usize {
        self.vertex_count() * 16 + self.uv.len() * 8 + self.faces.len() * 16
    }

    /// Checks every invariant listed in the module docs.
    pub fn validate(&self) -> Result<(), MeshError> {
        for (index, tie) in self.ties.iter().enumerate() {
            let problem =
                if !tie.centre.is_finite() || !tie.axis.is_finite() || !tie.radius.is_finite() {
                    Some("centre, axis and radius must be finite numbers".to_string())
                } else if tie.centre.abs().max_element() > MAX_COORDINATE {
                    Some(format!(
                        "centre {:?} is beyond ±{MAX_COORDINATE} cm",
                        tie.centre.to_array()
                    ))
                } else if tie.axis.length() < 1e-6 {
                    Some("axis must not be zero".to_string())
                } else if !(tie.radius > 0.0 && tie.radius <= MAX_TIE_RADIUS) {
                    Some(format!(
                        "radius is {}, it must be in (0, {MAX_TIE_RADIUS}] cm",
                        tie.radius
                    ))
                } else {
                    None
                };
            if let Some(problem) = problem {
                return Err(MeshError::BadTie {
                    tie: index,
                    problem,
                });
            }
        }
        if self.layers.len() < 3 {
            return Err(MeshError::TooFewLayers {
                found: self.layers.len(),
            });
        }
        if self.faces.is_empty() {
            return Err(MeshError::NoFaces);
        }
        let vertex_count = self.layers[0].positions.len();
        for (layer_index, layer) in self.layers.iter().enumerate() {
            if layer.positions.len() != vertex_count {
                return Err(MeshError::LayerSize {
                    layer: layer_index,
                    found: layer.positions.len(),
                    expected: vertex_count,
                });
            }
            if layer.w.len() != vertex_count {
                return Err(MeshError::WCount {
                    layer: layer_index,
                    found: layer.w.len(),
                    expected: vertex_count,
                });
            }
            for (vertex, (p, w)) in layer.positions.iter().zip(&layer.w).enumerate() {
                if !p.is_finite() {
                    return Err(MeshError::NonFinite {
                        what: "position",
                        layer: layer_index,
                        vertex,
                    });
                }
                if !w.is_finite() {
                    return Err(MeshError::NonFinite {
                        what: "w",
                        layer: layer_index,
                        vertex,
                    });
                }
                if p.abs().max_element() > MAX_COORDINATE {
                    return Err(MeshError::OutOfBounds {
                        what: "position",
                        layer: layer_index,
                        vertex,
                        value: p.to_array(),
                    });
                }
            }
        }
        if self.uv.len() != vertex_count {
            return Err(MeshError::UvCount {
                found: self.uv.len(),
                expected: vertex_count,
            });
        }
        if let Some(vertex) = self.uv.iter().position(|uv| !uv.is_finite()) {
            return Err(MeshError::NonFiniteUv { vertex });
        }
        if let Some(vertex) = self
            .uv
            .iter()
            .position(|uv| uv.abs().max_element() > MAX_UV)
        {
            return Err(MeshError::UvOutOfBounds {
                vertex,
                value: self.uv[vertex].to_array(),
            });
        }
        self.validate_w()?;
        self.validate_overshoot()?;
        self.validate_faces(vertex_count)
    }

    /// Every column's curve within [`MAX_COLUMN_OVERSHOOT`] of its layers
    /// (w already increasing, positions finite).
    fn validate_overshoot(&self) -> Result<(), MeshError> {
        let layers = self.layers.len();
        for vertex in 0..self.vertices_per_layer() {
            let point = |layer: u32| {
                let l = &self.layers[layer as usize];
                (l.positions[vertex], l.w[vertex])
            };
            let longest = (1..layers as u32)
                .map(|k| point(k).0.distance(point(k - 1).0))
                .fold(0.0f32, f32::max);
            for layer in 1..layers as u32 {
                let w = (point(layer - 1).1 + point(layer).1) / 2.0;
                let (_, span) = column::column_span(layers as u32, w, point);
                let overshoot = column::span_overshoot(&span);
                if overshoot > MAX_COLUMN_OVERSHOOT * longest {
                    return Err(MeshError::ColumnOvershoot {
                        vertex,
                        layer: layer as usize,
                        overshoot,
                        longest,
                        w_before: point(layer - 1).1,
                        w_after: point(layer).1,
                    });
                }
            }
        }
        Ok(())
    }

    fn validate_w(&self) -> Result<(), MeshError> {
        let last = self.layers.len() - 1;
        for vertex in 0..self.vertices_per_layer() {
            let mut previous = f32::NEG_INFINITY;
            for (layer_index, layer) in self.layers.iter().enumerate() {
                let w = layer.w[vertex];
                let ok = match layer_index {
                    0 => w == 0.0,
                    i if i == last => w == 1.0 && w > previous,
                    _ => w > previous && w < 1.0,
                };
                if !ok {
                    return Err(MeshError::WOrder {
                        vertex,
                        layer: layer_index,
                        found: w,
                    });
                }
                if layer_index > 0 && w - previous < MIN_W_STEP {
                    return Err(MeshError::WStepTooSmall {
                        vertex,
                        layer: layer_index,
                        step: w - previous,
                    });
                }
                previous = w;
            }
        }
        Ok(())
    }

    fn validate_faces(&self, vertex_count: usize) -> Result<(), MeshError> {
        for (face_index, face) in self.faces.iter().enumerate() {
            let corners = face_corners(face);
            for (i, &index) in corners.iter().enumerate() {
                if index as usize >= vertex_count {
                    return Err(MeshError::IndexOutOfRange {
                        face: face_index,
                        index,
                        vertex_count,
                    });
                }
                if corners[..i].contains(&index) {
                    return Err(MeshError::RepeatedCorner {
                        face: face_index,
                        index,
                    });
                }
            }
            // A face is degenerate when its area is negligible against its
            // own longest edge squared (a sliver or a point), whatever its
            // size: a small face in a large mesh is not degenerate.
            for (layer_index, layer) in self.layers.iter().enumerate() {
                let points: Vec<Vec3> = corners
                    .iter()
                    .map(|&i| layer.positions[i as usize])
                    .collect();
                let edge = (0..points.len())
                    .map(|i| points[i].distance(points[(i + 1) % points.len()]))
                    .fold(0.0f32, f32::max);
                let area = polygon_area(points.iter().copied());
                if area.is_nan() || edge == 0.0 || area <= 1e-6 * edge * edge {
                    return Err(MeshError::DegenerateFace {
                        face: face_index,
                        layer: layer_index,
                        area,
                        edge,
                    });
                }
            }
            let uv_area = polygon_area(corners.iter().map(|&i| self.uv[i as usize].extend(0.0)));
            if uv_area.is_nan() || uv_area <= 1e-12 {
                return Err(MeshError::DegenerateUv { face: face_index });
            }
            // A quad whose corners are out of order (a bow tie) crosses
            // itself in uv: its two halves turn opposite ways.
            if let &[a, b, c, d] = corners {
                let [a, b, c, d] = [a, b, c, d].map(|i| self.uv[i as usize]);
                let turn = |p: Vec2, q: Vec2, r: Vec2| (q - p).perp_dot(r - p);
                if turn(a, b, c) * turn(a, c, d) < 0.0 {
                    return Err(MeshError::TwistedFace { face: face_index });
                }
            }
        }
        // The same corners twice (in any order) generate the same strands twice.
        let mut seen = std::collections::HashMap::new();
        for (face_index, face) in self.faces.iter().enumerate() {
            let mut corners = face_corners(face).to_vec();
            corners.sort_unstable();
            if let Some(&first) = seen.get(&corners) {
                return Err(MeshError::DuplicateFace {
                    face: face_index,
                    first,
                });
            }
            seen.insert(corners, face_index);
        }
        Ok(())
    }

    /// Length of the diagonal of the axis-aligned box around all layers.
    pub fn bounding_box_diagonal(&self) -> f32 {
        let (min, max) = self.bounds();
        (max - min).length()
    }

    /// Axis-aligned bounds of all layer vertices.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        let mut min = Vec3::splat(f32::INFINITY);
        let mut max = Vec3::splat(f32::NEG_INFINITY);
        for p in self.layers.iter().flat_map(|l| &l.positions) {
            min = min.min(*p);
            max = max.max(*p);
        }
        (min, max)
    }

    /// Area of root face `face` in layer `layer` (a quad as two triangles).
    pub fn face_area(&self, face: usize, layer: usize) -> f32 {
        let positions = &self.layers[layer].positions;
        polygon_area(
            face_corners(&self.faces[face])
                .iter()
                .map(|&i| positions[i as usize]),
        )
    }

    /// Applies `transform` to every vertex of every layer (uv and w unchanged).
    pub fn transformed(&self, transform: glam::Affine3A) -> HairMesh {
        let mut out = self.clone();
        for layer in &mut out.layers {
            for p in &mut layer.positions {
                *p = transform.transform_point3(*p);
            }
        }
        out
    }
}

/// Area of a polygon given as a fan of triangles from its first corner
/// (exact for planar polygons, a close estimate for slightly bent quads).
pub fn polygon_area(points: impl IntoIterator<Item = Vec3>) -> f32 {
    let mut points = points.into_iter();
    let (Some(first), Some(mut previous)) = (points.next(), points.next()) else {
        return 0.0;
    };
    let mut area = 0.0;
    for point in points {
        area += 0.5 * (previous - first).cross(point - first).length();
        previous = point;
    }
    area
}
