//! The built-in head: an analytic, star-shaped surface (a radius per
//! direction from the head's centre) plus a tilted cylinder for the neck.
//!
//! Coordinates: centimetres, y up, the face looking down +z, the origin at the
//! centre of the skull about ear height. Being analytic gives two things for
//! free: an exact inside test (hair meshes are fitted against it and tests
//! check that no hair is inside the head) and a render mesh at any resolution.

use glam::Vec3;

/// Where the neck's axis starts (inside the head) and ends (at the shoulders).
const NECK_TOP: Vec3 = Vec3::new(0.0, -4.0, -1.6);
const NECK_BOTTOM: Vec3 = Vec3::new(0.0, -27.0, -2.8);
const NECK_RADIUS: f32 = 5.4;

/// A smooth bump on the head surface around the direction `centre`.
fn bump(direction: Vec3, centre: Vec3, width: f32, height: f32) -> f32 {
    // 2 (1 - cos angle) ~ angle^2 for small angles, and stays cheap.
    let angle_sq = 2.0 * (1.0 - direction.dot(centre.normalize()));
    height * (-angle_sq / (width * width)).exp()
}

/// Distance from the head's centre to its surface along unit vector `d`.
pub fn head_radius(d: Vec3) -> f32 {
    let below = (-d.y).max(0.0);
    // Skull ellipsoid; the lower half narrows into jaw and chin.
    let ax = 7.6 * (1.0 - 0.3 * below * below);
    let ay = if d.y > 0.0 { 11.6 } else { 11.2 };
    let az = if d.z > 0.0 {
        9.4 * (1.0 - 0.08 * below)
    } else {
        10.2
    };
    let skull = 1.0 / ((d.x / ax).powi(2) + (d.y / ay).powi(2) + (d.z / az).powi(2)).sqrt();
    skull
        + bump(d, Vec3::new(0.0, -0.16, 1.0), 0.17, 2.2) // nose
        + bump(d, Vec3::new(0.0, -0.36, 1.0), 0.12, 0.5) // lips
        + bump(d, Vec3::new(0.0, 0.16, 1.0), 0.45, 0.55) // brow
        + bump(d, Vec3::new(0.32, 0.06, 0.94), 0.13, -0.9) // eye sockets
        + bump(d, Vec3::new(-0.32, 0.06, 0.94), 0.13, -0.9)
        + bump(d, Vec3::new(0.0, -0.75, 0.66), 0.25, 0.9) // chin
        + bump(d, Vec3::new(1.0, -0.02, -0.08), 0.15, 1.5) // ears
        + bump(d, Vec3::new(-1.0, -0.02, -0.08), 0.15, 1.5)
        + bump(d, Vec3::new(0.55, -0.35, 0.75), 0.35, 0.5) // cheeks
        + bump(d, Vec3::new(-0.55, -0.35, 0.75), 0.35, 0.5)
}

/// Signed distance-like measure of how far `p` is outside the head and neck
/// (negative inside). Radial for the head and true distance for the neck: it
/// is exact in sign, which is what the fitting and the tests need.
pub fn outside_distance(p: Vec3) -> f32 {
    let length = p.length();
    let head = if length > 0.0 {
        length - head_radius(p / length)
    } else {
        -head_radius(Vec3::Y)
    };
    head.min(neck_outside_distance(p))
}

fn neck_outside_distance(p: Vec3) -> f32 {
    let axis = NECK_BOTTOM - NECK_TOP;
    let t = ((p - NECK_TOP).dot(axis) / axis.length_squared()).clamp(0.0, 1.0);
    let radial = (p - (NECK_TOP + axis * t)).length() - NECK_RADIUS;
    // Past the ends of the neck nothing is inside.
    let along = (p - NECK_TOP).dot(axis) / axis.length();
    if along < 0.0 || along > axis.length() {
        radial.max(0.01)
    } else {
        radial
    }
}

/// Whether `p` is inside the head or the neck.
pub fn is_inside(p: Vec3) -> bool {
    outside_distance(p) < 0.0
}

/// An indexed triangle mesh with per-vertex normals, for drawing.
#[derive(Clone, Debug, Default)]
pub struct TriangleMesh {
    pub positions: Vec<Vec3>,
    pub normals: Vec<Vec3>,
    pub indices: Vec<u32>,
}

impl TriangleMesh {
    /// Appends a (rows + 1) x (columns + 1) vertex grid, triangulated so that
    /// with rows running down and columns around, faces point outward.
    fn add_grid(
        &mut self,
        rows: usize,
        columns: usize,
        point: impl Fn(usize, usize) -> Vec3,
        normal: impl Fn(Vec3) -> Vec3,
    ) {
        let base = self.positions.len() as u32;
        for r in 0..=rows {
            for c in 0..=columns {
                let p = point(r, c);
                self.positions.push(p);
                self.normals.push(normal(p));
            }
        }
        let stride = columns as u32 + 1;
        for r in 0..rows as u32 {
            for c in 0..columns as u32 {
                let (a, b) = (base + r * stride + c, base + r * stride + c + 1);
                let (d, e) = (a + stride, b + stride);
                self.indices.extend_from_slice(&[a, d, b, b, d, e]);
            }
        }
    }
}

/// Unit direction for polar angle `theta` (from +y) and azimuth `phi` (from +z).
fn direction(theta: f32, phi: f32) -> Vec3 {
    Vec3::new(
        theta.sin() * phi.sin(),
        theta.cos(),
        theta.sin() * phi.cos(),
    )
}

/// Outward normal of the head surface at `p`: the normalized gradient of
/// `|p| - head_radius(p / |p|)` by central differences (the surface is
/// smooth, so this is seamless where an averaged mesh normal would not be).
fn head_normal(p: Vec3) -> Vec3 {
    let f = |q: Vec3| q.length() - head_radius(q.normalize_or(Vec3::Y));
    let h = 1e-2;
    Vec3::new(
        f(p + Vec3::X * h) - f(p - Vec3::X * h),
        f(p + Vec3::Y * h) - f(p - Vec3::Y * h),
        f(p + Vec3::Z * h) - f(p - Vec3::Z * h),
    )
    .normalize_or(Vec3::Y)
}

/// The head and neck as a triangle mesh (about 3 700 vertices).
pub fn head_mesh() -> TriangleMesh {
    use std::f32::consts::{PI, TAU};
    let mut mesh = TriangleMesh::default();
    let (rings, segments) = (48, 64);
    // The azimuth starts at the back of the head, so the seam is never in view
    // from the front.
    mesh.add_grid(
        rings,
        segments,
        |r, c| {
            let d = direction(
                PI * r as f32 / rings as f32,
                PI + TAU * c as f32 / segments as f32,
            );
            d * head_radius(d)
        },
        head_normal,
    );
    let axis = NECK_BOTTOM - NECK_TOP;
    let side = Vec3::X;
    let front = axis.normalize().cross(side).normalize();
    let (neck_rings, neck_segments) = (12, 40);
    mesh.add_grid(
        neck_rings,
        neck_segments,
        |r, c| {
            // From just under the jaw down to the shoulders.
            let t = 0.12 + 0.88 * r as f32 / neck_rings as f32;
            let phi = PI + TAU * c as f32 / neck_segments as f32;
            NECK_TOP + axis * t + (side * phi.sin() + front * phi.cos()) * NECK_RADIUS
        },
        |p| {
            let t = (p - NECK_TOP).dot(axis) / axis.length_squared();
            (p - (NECK_TOP + axis * t)).normalize_or(Vec3::Z)
        },
    );
    mesh
}
