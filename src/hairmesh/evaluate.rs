//! The hair mesh's own geometry, evaluated: the flat arrays the kernel binds
//! ([`HairMeshArrays`], with each layer vertex's styling-frame axes), the
//! smooth curve of each corner column through its layers (non-uniform
//! Catmull-Rom with w as the knots), and a point inside a bundle as the blend
//! of its face's corner curves ([`evaluate_point`]).
//!
//! This is what strands are grown along (`crate::generate`), what the built-in
//! meshes are fitted with (`builtin`) and what clumping reads the root uv from
//! (`crate::style::clump`): data flows hairmesh -> strands -> style, one way.

pub use super::column::{catmull_rom_span, column_span, span_overshoot, span_tangents, CurveSpan};
use super::{face_corners, HairMesh, NO_CORNER};
pub use crate::layout::MeshVertex;
use glam::{Vec2, Vec3};

/// The hair mesh flattened into the arrays the kernel binds.
#[derive(Clone, Debug, Default)]
pub struct HairMeshArrays {
    pub layer_count: u32,
    pub vertices_per_layer: u32,
    /// Every layer vertex, index `layer * vertices_per_layer + vertex`.
    pub vertices: Vec<MeshVertex>,
    /// Corner indices; a triangle has [`NO_CORNER`] last.
    pub faces: Vec<[u32; 4]>,
}

impl HairMeshArrays {
    pub fn new(mesh: &HairMesh) -> Self {
        let mut vertices = Vec::with_capacity(mesh.vertex_count());
        for layer in &mesh.layers {
            let (frame_u, frame_v) = layer_frames(mesh, &layer.positions);
            for vertex in 0..layer.positions.len() {
                let uv = mesh.uv[vertex];
                vertices.push(MeshVertex {
                    point: layer.positions[vertex].extend(layer.w[vertex]).to_array(),
                    frame_u: frame_u[vertex].extend(uv.x).to_array(),
                    frame_v: frame_v[vertex].extend(uv.y).to_array(),
                });
            }
        }
        HairMeshArrays {
            layer_count: mesh.layer_count() as u32,
            vertices_per_layer: mesh.vertices_per_layer() as u32,
            vertices,
            faces: mesh.faces.clone(),
        }
    }

    #[inline]
    fn vertex(&self, layer: u32, vertex: u32) -> &MeshVertex {
        &self.vertices[(layer * self.vertices_per_layer + vertex) as usize]
    }

    /// Position and w of a layer vertex.
    #[inline]
    pub fn point(&self, layer: u32, vertex: u32) -> (Vec3, f32) {
        let p = self.vertex(layer, vertex).point;
        (Vec3::new(p[0], p[1], p[2]), p[3])
    }

    #[inline]
    fn frame(&self, layer: u32, vertex: u32) -> (Vec3, Vec3) {
        let v = self.vertex(layer, vertex);
        (
            Vec3::new(v.frame_u[0], v.frame_u[1], v.frame_u[2]),
            Vec3::new(v.frame_v[0], v.frame_v[1], v.frame_v[2]),
        )
    }

    /// uv of a root vertex.
    #[inline]
    pub fn uv(&self, vertex: u32) -> Vec2 {
        let v = self.vertex(0, vertex);
        Vec2::new(v.frame_u[3], v.frame_v[3])
    }
}

/// Per-vertex d(position)/du and d(position)/dv of one layer: each triangle
/// (a quad as two) gives its linear map from uv to object space, weighted by
/// its uv area when averaged onto its corners.
fn layer_frames(mesh: &HairMesh, positions: &[Vec3]) -> (Vec<Vec3>, Vec<Vec3>) {
    let mut frame_u = vec![Vec3::ZERO; positions.len()];
    let mut frame_v = vec![Vec3::ZERO; positions.len()];
    for face in &mesh.faces {
        let corners = face_corners(face);
        for k in 1..corners.len() - 1 {
            let tri = [corners[0], corners[k], corners[k + 1]].map(|i| i as usize);
            let (p0, p1, p2) = (positions[tri[0]], positions[tri[1]], positions[tri[2]]);
            let (t0, t1, t2) = (mesh.uv[tri[0]], mesh.uv[tri[1]], mesh.uv[tri[2]]);
            let (e1, e2) = (p1 - p0, p2 - p0);
            let (d1, d2) = (t1 - t0, t2 - t0);
            let det = d1.x * d2.y - d2.x * d1.y;
            if det == 0.0 {
                continue;
            }
            let dp_du = (e1 * d2.y - e2 * d1.y) / det;
            let dp_dv = (e2 * d1.x - e1 * d2.x) / det;
            let weight = 0.5 * det.abs();
            for &i in &tri {
                frame_u[i] += dp_du * weight;
                frame_v[i] += dp_dv * weight;
            }
        }
    }
    (frame_u, frame_v)
}

/// Corner weights of a face at face-local coordinates `local` in [0, 1]^2.
#[inline]
pub fn face_corner_weights(face: &[u32; 4], local: Vec2) -> [f32; 4] {
    if face[3] == NO_CORNER {
        // Area-preserving square-to-triangle warp (Shirley).
        let r = local.x.sqrt();
        [1.0 - r, r * (1.0 - local.y), r * local.y, 0.0]
    } else {
        let (x, y) = (local.x, local.y);
        [(1.0 - x) * (1.0 - y), x * (1.0 - y), x * y, (1.0 - x) * y]
    }
}

/// A point of the unstyled hair inside a bundle.
#[derive(Clone, Copy, Debug)]
pub struct MeshPoint {
    pub position: Vec3,
    /// d position / d w: the direction of the unstyled hair.
    pub along: Vec3,
    pub frame_u: Vec3,
    pub frame_v: Vec3,
}

/// Evaluates the blended corner curves of `face` at `w`.
pub fn evaluate_point(
    mesh: &HairMeshArrays,
    face: &[u32; 4],
    weights: [f32; 4],
    w: f32,
) -> MeshPoint {
    let mut out = MeshPoint {
        position: Vec3::ZERO,
        along: Vec3::ZERO,
        frame_u: Vec3::ZERO,
        frame_v: Vec3::ZERO,
    };
    for corner in 0..4 {
        let vertex = face[corner];
        if vertex == NO_CORNER {
            continue;
        }
        let (span, curve) = column_span(mesh.layer_count, w, |layer| mesh.point(layer, vertex));
        let (position, derivative) = catmull_rom_span(&curve, w);
        let t = ((w - curve.knots[1]) / (curve.knots[2] - curve.knots[1])).clamp(0.0, 1.0);
        let (u1, v1) = mesh.frame(span, vertex);
        let (u2, v2) = mesh.frame(span + 1, vertex);
        let weight = weights[corner];
        out.position += position * weight;
        out.along += derivative * weight;
        out.frame_u += u1.lerp(u2, t) * weight;
        out.frame_v += v1.lerp(v2, t) * weight;
    }
    out
}

/// Blends per-corner uvs of `face` with `weights`.
#[inline]
pub fn blend_uv(mesh: &HairMeshArrays, face: &[u32; 4], weights: [f32; 4]) -> Vec2 {
    let mut uv = Vec2::ZERO;
    for corner in 0..4 {
        if face[corner] != NO_CORNER {
            uv += mesh.uv(face[corner]) * weights[corner];
        }
    }
    uv
}
