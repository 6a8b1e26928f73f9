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

/// A direction's angles from an axis: yaw (atan2 of x over the axis's
/// component) and pitch (asin of y), radians. Computed once per direction
/// and shared by every feature on that axis: the collisions of the
/// dynamics ask for the head's radius every substep of every particle.
#[derive(Clone, Copy)]
struct Angles {
    yaw: f32,
    pitch: f32,
}

impl Angles {
    /// The angles of `d` about +z (yaw toward +x).
    fn of(d: Vec3) -> Angles {
        Angles {
            yaw: d.x.atan2(d.z),
            pitch: d.y.clamp(-1.0, 1.0).asin(),
        }
    }
}

/// A face feature: an elliptical bump at (`yaw`, `pitch`) radians from the
/// face's axis (+z; yaw toward +x), `width` across and `tall` high (both
/// angular radii), tilted by `roll`; `d` is the direction's [`Angles`].
fn feature(d: Angles, yaw: f32, pitch: f32, width: f32, tall: f32, roll: f32, height: f32) -> f32 {
    let (dyaw, dpitch) = (d.yaw - yaw, d.pitch - pitch);
    let (s, c) = roll.sin_cos();
    let (across, up) = (c * dyaw + s * dpitch, -s * dyaw + c * dpitch);
    let q = (across / width).powi(2) + (up / tall).powi(2);
    if q > 16.0 {
        0.0
    } else {
        height * (-q).exp()
    }
}

/// The face: nose (bridge, tip, wings), brow ridge, eyes in their sockets
/// with lids, cheekbones, lips with a closed mouth line, chin and jaw
/// angles, sculpted as sums of smooth bumps so that the surface stays
/// star-shaped (exact inside test) and its normal smooth. Sizes follow an
/// adult's proportions on a 15 cm wide head.
fn face_relief(d: Vec3) -> f32 {
    if d.z < -0.2 {
        return 0.0;
    }
    let mirrored = Angles::of(Vec3::new(d.x.abs(), d.y, d.z));
    let direct = Angles::of(d);
    let m = |yaw, pitch, w, t, roll, h| feature(mirrored, yaw, pitch, w, t, roll, h);
    let c = |yaw, pitch, w, t, h| feature(direct, yaw, pitch, w, t, 0.0, h);
    // Nose: a bridge from the brow down to a rounded tip, small wings.
    c(0.0, -0.04, 0.065, 0.16, 1.3)
        + c(0.0, -0.17, 0.085, 0.075, 1.9)
        + c(0.0, -0.215, 0.07, 0.04, 0.4)
        + m(0.11, -0.2, 0.055, 0.045, 0.0, 0.6)
        // Brow ridge (the forehead above stays the skull's: the hair
        // meshes are fitted around it).
        + m(0.28, 0.2, 0.26, 0.07, -0.15, 0.55)
        // Eye sockets, the eyeballs in them, and the upper lids' crease.
        + m(0.33, 0.07, 0.17, 0.1, 0.0, -1.2)
        + m(0.33, 0.065, 0.1, 0.065, 0.0, 0.75)
        + m(0.33, 0.11, 0.12, 0.025, 0.0, 0.18)
        // Cheekbones and the soft cheeks under them.
        + m(0.52, -0.06, 0.16, 0.1, 0.3, 0.55)
        + m(0.45, -0.3, 0.22, 0.18, 0.0, 0.35)
        // Philtrum, lips and the closed line between them, chin and jaw.
        + c(0.0, -0.32, 0.06, 0.05, 0.25)
        + c(0.0, -0.375, 0.17, 0.035, 0.55)
        + c(0.0, -0.44, 0.15, 0.04, 0.45)
        + c(0.0, -0.41, 0.16, 0.008, -0.2)
        + c(0.0, -0.66, 0.2, 0.12, 0.8)
        + m(0.78, -0.55, 0.18, 0.14, 0.0, 0.6)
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
    let ear = |side: f32| {
        let e = Vec3::new(side * d.x, d.y, d.z);
        // A shell taller than wide, tilted back, with its rim.
        let angles = Angles::of(Vec3::new(-e.z, e.y, e.x));
        feature(angles, 0.08, -0.02, 0.09, 0.2, 0.25, 1.6)
            + feature(angles, 0.12, 0.0, 0.05, 0.16, 0.25, 0.4)
    };
    skull + face_relief(d) + ear(1.0) + ear(-1.0)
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

/// The head and neck as a triangle mesh (about 20 000 vertices: enough for
/// the face's features).
pub fn head_mesh() -> TriangleMesh {
    use std::f32::consts::{PI, TAU};
    let mut mesh = TriangleMesh::default();
    let (rings, segments) = (96, 128);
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

/// A hair tie's band: its thickness (radial) and its width (along the
/// hair), cm.
pub const TIE_THICKNESS: f32 = 0.44;
pub const TIE_WIDTH: f32 = 0.76;

/// A hair tie as a triangle mesh: a ring of flattened cross-section (an
/// elastic band, wider along the hair than it is thick) hugging the
/// gathered hair's disc of `radius` at `centre`, around `axis` (a hair
/// mesh's `Tie`).
pub fn tie_mesh(centre: Vec3, axis: Vec3, radius: f32) -> TriangleMesh {
    use std::f32::consts::TAU;
    const HALF_THICKNESS: f32 = TIE_THICKNESS / 2.0;
    const HALF_WIDTH: f32 = TIE_WIDTH / 2.0;
    let axis = axis.normalize();
    let side = axis.any_orthonormal_vector();
    let other = axis.cross(side);
    let ring_radius = radius + HALF_THICKNESS;
    let (around, across) = (48, 12);
    let mut mesh = TriangleMesh::default();
    // Rows go round the tube, columns round the ring; both angles advance
    // so that the grid's faces point outward.
    let point_and_normal = |r: usize, c: usize| {
        let (tube, ring) = (
            TAU * r as f32 / across as f32,
            TAU * c as f32 / around as f32,
        );
        let outward = side * ring.cos() + other * ring.sin();
        let (radial, along) = (tube.cos(), tube.sin());
        let point = centre
            + outward * (ring_radius + HALF_THICKNESS * radial)
            + axis * (HALF_WIDTH * along);
        // The normal of the elliptical tube.
        let normal =
            (outward * (radial / HALF_THICKNESS) + axis * (along / HALF_WIDTH)).normalize();
        (point, normal)
    };
    let base = mesh.positions.len();
    mesh.add_grid(
        across,
        around,
        |r, c| point_and_normal(r, c).0,
        |_| Vec3::ZERO,
    );
    // add_grid asks for a normal by position; the tube's is known exactly
    // by grid coordinates, so fill them in afterwards.
    for r in 0..=across {
        for c in 0..=around {
            mesh.normals[base + r * (around + 1) + c] = point_and_normal(r, c).1;
        }
    }
    mesh
}
