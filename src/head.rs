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
    feature_turned(d, yaw, pitch, width, tall, roll.sin_cos(), height)
}

/// [`feature`] with its roll's sine and cosine given (the face's table
/// has them ready: a sine and cosine per bump per call was half the
/// dynamics' collision test).
fn feature_turned(
    d: Angles,
    yaw: f32,
    pitch: f32,
    width: f32,
    tall: f32,
    (s, c): (f32, f32),
    height: f32,
) -> f32 {
    let (dyaw, dpitch) = (d.yaw - yaw, d.pitch - pitch);
    let (across, up) = (c * dyaw + s * dpitch, -s * dyaw + c * dpitch);
    let q = (across / width).powi(2) + (up / tall).powi(2);
    if q > 16.0 {
        0.0
    } else {
        height * (-q).exp()
    }
}

/// One bump of the face: at (`yaw`, `pitch`) radians from +z, `width`
/// across and `tall` high (angular radii), tilted by `roll`, `height` cm
/// out (in, when negative); a `mirrored` one is on both sides of the face.
struct Bump {
    yaw: f32,
    pitch: f32,
    width: f32,
    tall: f32,
    roll: f32,
    height: f32,
    mirrored: bool,
}

const fn bump(yaw: f32, pitch: f32, width: f32, tall: f32, roll: f32, height: f32) -> Bump {
    Bump {
        yaw,
        pitch,
        width,
        tall,
        roll,
        height,
        mirrored: false,
    }
}

const fn both_sides(bump: Bump) -> Bump {
    Bump {
        mirrored: true,
        ..bump
    }
}

/// The face: nose (bridge, tip, wings), brow ridge, eyes in their sockets
/// with lids, cheekbones, lips with a closed mouth line, chin and jaw
/// angles, sculpted as sums of smooth bumps so that the surface stays
/// star-shaped (exact inside test) and its normal smooth. Sizes follow an
/// adult's proportions on a 15 cm wide head.
const FACE: [Bump; 16] = [
    // Nose: a bridge from the brow down to a rounded tip, small wings.
    bump(0.0, -0.04, 0.065, 0.16, 0.0, 1.3),
    bump(0.0, -0.17, 0.085, 0.075, 0.0, 1.9),
    bump(0.0, -0.215, 0.07, 0.04, 0.0, 0.4),
    both_sides(bump(0.11, -0.2, 0.055, 0.045, 0.0, 0.6)),
    // Brow ridge (the forehead above stays the skull's: the hair meshes
    // are fitted around it).
    both_sides(bump(0.28, 0.2, 0.26, 0.07, -0.15, 0.55)),
    // Eye sockets, the eyeballs in them, and the upper lids' crease.
    both_sides(bump(0.33, 0.07, 0.17, 0.1, 0.0, -1.2)),
    both_sides(bump(0.33, 0.065, 0.1, 0.065, 0.0, 0.75)),
    both_sides(bump(0.33, 0.11, 0.12, 0.025, 0.0, 0.18)),
    // Cheekbones and the soft cheeks under them.
    both_sides(bump(0.52, -0.06, 0.16, 0.1, 0.3, 0.55)),
    both_sides(bump(0.45, -0.3, 0.22, 0.18, 0.0, 0.35)),
    // Philtrum, lips and the closed line between them, chin and jaw.
    bump(0.0, -0.32, 0.06, 0.05, 0.0, 0.25),
    bump(0.0, -0.375, 0.17, 0.035, 0.0, 0.55),
    bump(0.0, -0.44, 0.15, 0.04, 0.0, 0.45),
    bump(0.0, -0.41, 0.16, 0.008, 0.0, -0.2),
    bump(0.0, -0.66, 0.2, 0.12, 0.0, 0.8),
    both_sides(bump(0.78, -0.55, 0.18, 0.14, 0.0, 0.6)),
];

/// The face's relief along unit vector `d`: the sum of its [`FACE`] bumps
/// (nothing behind the ears).
fn face_relief(d: Vec3) -> f32 {
    if d.z < -0.2 {
        return 0.0;
    }
    let mirrored = Angles::of(Vec3::new(d.x.abs(), d.y, d.z));
    let direct = Angles::of(d);
    let height = |(b, prepared): (&Bump, &PreparedBump)| {
        let angles = if b.mirrored { mirrored } else { direct };
        feature_turned(
            angles,
            b.yaw,
            b.pitch,
            b.width,
            b.tall,
            prepared.roll,
            b.height,
        )
    };
    // Summed from the first bump (not from 0.0), as the surface always was.
    (FACE.iter().zip(prepared_face()))
        .map(height)
        .reduce(|sum, h| sum + h)
        .unwrap_or(0.0)
}

/// What a face bump needs that is not a constant expression, computed
/// once: its roll's sine and cosine, and the cone it can reach.
struct PreparedBump {
    roll: (f32, f32),
    /// The centre's unit vector and the cosine of the cone's half angle
    /// (see [`face_relief_bound`]).
    centre: Vec3,
    cos_reach: f32,
}

/// The face's bumps prepared. Where a bump can be non-zero is a cone about
/// its centre's direction: a bump vanishes where its `q` passes 16, beyond
/// 4·√(width² + tall²) of (yaw, pitch) from its centre, and an arc of that
/// much yaw and pitch is at most √2 times as long on the sphere.
fn prepared_face() -> &'static [PreparedBump; 16] {
    static PREPARED: std::sync::OnceLock<[PreparedBump; 16]> = std::sync::OnceLock::new();
    PREPARED.get_or_init(|| {
        FACE.map(|b| {
            let (sy, cy) = b.yaw.sin_cos();
            let (sp, cp) = b.pitch.sin_cos();
            let reach = std::f32::consts::SQRT_2 * 4.0 * b.width.hypot(b.tall);
            // A little wider than exact, against rounding.
            let cos_reach = if reach >= std::f32::consts::PI {
                -1.0
            } else {
                (reach + 1e-3).cos()
            };
            PreparedBump {
                roll: b.roll.sin_cos(),
                centre: Vec3::new(cp * sy, sp, cp * cy),
                cos_reach,
            }
        })
    })
}

/// An upper bound of [`face_relief`] at unit vector `d`: the heights of
/// the raised bumps whose cones hold `d` (its mirror image for a bump on
/// both sides). Dot products only, no trigonometry.
fn face_relief_bound(d: Vec3) -> f32 {
    if d.z < -0.2 {
        return 0.0;
    }
    let mirror = Vec3::new(d.x.abs(), d.y, d.z);
    (FACE.iter().zip(prepared_face()))
        .filter(|(b, prepared)| {
            let seen = if b.mirrored { mirror } else { d };
            b.height > 0.0 && seen.dot(prepared.centre) >= prepared.cos_reach
        })
        .map(|(b, _)| b.height)
        .sum()
}

/// The skull's ellipsoid along unit vector `d`: the head's radius before
/// the face's and ears' bumps. The lower half narrows into jaw and chin.
fn skull_radius(d: Vec3) -> f32 {
    let below = (-d.y).max(0.0);
    let ax = 7.6 * (1.0 - 0.3 * below * below);
    let ay = if d.y > 0.0 { 11.6 } else { 11.2 };
    let az = if d.z > 0.0 {
        9.4 * (1.0 - 0.08 * below)
    } else {
        10.2
    };
    1.0 / ((d.x / ax).powi(2) + (d.y / ay).powi(2) + (d.z / az).powi(2)).sqrt()
}

/// The most one ear adds: its shell's height plus its rim's.
const EAR_MAX: f32 = 2.0;
/// An ear's bumps vanish (their `q` passes 16) more than 0.957 radians of
/// yaw or 0.9 of pitch from the ear's axis (the larger of 0.08 or 0.02 +
/// 4·√(0.09² + 0.2²) and 0.12 + 4·√(0.05² + 0.16²)): where |z| >
/// tan(0.957)·|x| on that side, or |y| > sin(0.9).
const EAR_REACH: f32 = 1.43;
const EAR_HEIGHT: f32 = 0.79;

/// An upper bound of [`head_radius`] at unit vector `d`, cheap (no
/// trigonometry): the skull, plus the face's raised bumps that can reach
/// `d` and an ear's most where an ear can be. The dynamics' collisions
/// test every particle every substep; most are over the back and top of
/// the head or hang below it, where this bound is the skull's ellipsoid
/// itself and settles that they are clear.
fn head_radius_bound(d: Vec3) -> f32 {
    let ear = if d.z.abs() <= EAR_REACH * d.x.abs() && d.y.abs() <= EAR_HEIGHT {
        EAR_MAX
    } else {
        0.0
    };
    skull_radius(d) + face_relief_bound(d) + ear
}

/// A lower bound of [`outside_distance`], cheap where the point is clear
/// of the head's face and ears (see [`head_radius_bound`]).
pub fn outside_distance_bound(p: Vec3) -> f32 {
    let length = p.length();
    let head = if length > 0.0 {
        length - head_radius_bound(p / length)
    } else {
        -head_radius_bound(Vec3::Y)
    };
    head.min(neck_outside_distance(p))
}

/// Distance from the head's centre to its surface along unit vector `d`.
pub fn head_radius(d: Vec3) -> f32 {
    let skull = skull_radius(d);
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
    head_outside_distance(p).min(neck_outside_distance(p))
}

/// The head's part of [`outside_distance`]: radial, without the neck.
fn head_outside_distance(p: Vec3) -> f32 {
    let length = p.length();
    if length > 0.0 {
        length - head_radius(p / length)
    } else {
        -head_radius(Vec3::Y)
    }
}

/// The way out of the neck at `p`: away from its axis.
fn neck_normal(p: Vec3) -> Vec3 {
    let axis = NECK_BOTTOM - NECK_TOP;
    let t = ((p - NECK_TOP).dot(axis) / axis.length_squared()).clamp(0.0, 1.0);
    (p - (NECK_TOP + axis * t)).normalize_or(Vec3::X)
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

/// More than the largest radius the head has in any direction, cm (12.01,
/// at the nose and brow: the face's bumps on the skull). Past it only the
/// neck can be near; the strand generator's clearance
/// (`shaders/shared/head_shape.wgsl`'s twin of [`pushed_outside`]) skips
/// the head's test there.
pub const MAX_HEAD_RADIUS: f32 = 12.5;

/// `p` (head frame) moved to lie about `clearance` outside the head and
/// neck (at least 0.9 of it), or `p` itself when it already does: Newton
/// steps out of the deeper of the two, away from the neck's axis or along
/// the gradient of the head's radial distance (central differences, 0.01
/// cm apart), taken anew each step because the surface curves (the ears,
/// the jaw, where the neck meets the head); at most [`PUSH_STEPS`]. What
/// the strand generator keeps a strand's points outside with; the
/// dynamics' particles have their own collisions, with friction
/// (`crate::dynamics`).
pub fn pushed_outside(p: Vec3, clearance: f32) -> Vec3 {
    if outside_distance_bound(p) >= clearance {
        return p;
    }
    let mut d = outside_distance(p);
    if d >= clearance {
        return p;
    }
    let e = 0.01;
    let head = head_outside_distance;
    let mut out = p;
    for _ in 0..PUSH_STEPS {
        // Out of whichever is deeper: the neck's way out is exact, the
        // head's its distance's gradient (the minimum of the two has none
        // where they meet, nor at the neck's ends).
        let normal = if neck_outside_distance(out) < head(out) {
            neck_normal(out)
        } else {
            Vec3::new(
                head(out + Vec3::X * e) - head(out - Vec3::X * e),
                head(out + Vec3::Y * e) - head(out - Vec3::Y * e),
                head(out + Vec3::Z * e) - head(out - Vec3::Z * e),
            )
            .normalize_or(Vec3::Y)
        };
        out += normal * (clearance - d);
        d = outside_distance(out);
        if d >= 0.9 * clearance {
            break;
        }
    }
    out
}

/// The most Newton steps [`pushed_outside`] takes.
pub const PUSH_STEPS: u32 = 6;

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

#[cfg(test)]
mod tests {
    use super::*;

    /// [`MAX_HEAD_RADIUS`] is above the head's radius in every direction
    /// (the strand generator's shortcut depends on it), and not far above.
    #[test]
    fn no_direction_reaches_past_the_largest_radius() {
        let (rows, columns) = (360, 720);
        let mut largest = 0.0f32;
        for r in 0..=rows {
            for c in 0..columns {
                let theta = std::f32::consts::PI * r as f32 / rows as f32;
                let phi = std::f32::consts::TAU * c as f32 / columns as f32;
                largest = largest.max(head_radius(direction(theta, phi).normalize()));
            }
        }
        assert!(largest < MAX_HEAD_RADIUS, "the head reaches {largest} cm");
        assert!(
            largest > MAX_HEAD_RADIUS - 1.0,
            "the head reaches only {largest} cm"
        );
    }

    /// A point inside the head, or in the neck, comes out about
    /// `clearance` outside; one outside stays where it is.
    #[test]
    fn pushed_outside_lands_clear_of_the_head() {
        for p in [
            Vec3::new(0.0, 9.0, 0.0),
            Vec3::new(6.5, 0.0, 0.0),
            Vec3::new(-7.0, 1.0, -2.0),
            Vec3::new(0.0, -15.0, -2.0),
            Vec3::new(3.97, -26.79, -6.25),
            Vec3::new(2.0, -6.5, -3.0),
            Vec3::new(2.0, 3.0, 8.5),
        ] {
            assert!(is_inside(p), "{p} should be inside");
            let out = pushed_outside(p, 0.1);
            let d = outside_distance(out);
            assert!(
                (0.09..0.2).contains(&d),
                "{p} went to {out}, {d} cm outside"
            );
        }
        let clear = Vec3::new(0.0, 14.0, 0.0);
        assert_eq!(pushed_outside(clear, 0.1), clear);
    }

    /// The cheap bound the collisions skip with is above the head's radius
    /// in every direction of a fine grid (0.1 degree steps near the face's
    /// and ears' edges would not do better: the bumps end exactly where the
    /// bound's regions do).
    #[test]
    fn the_radius_bound_is_above_the_radius_everywhere() {
        let (rows, columns) = (720, 1440);
        let mut tightest = f32::INFINITY;
        for r in 0..=rows {
            for c in 0..columns {
                let theta = std::f32::consts::PI * r as f32 / rows as f32;
                let phi = std::f32::consts::TAU * c as f32 / columns as f32;
                let d = direction(theta, phi).normalize();
                let (radius, bound) = (head_radius(d), head_radius_bound(d));
                assert!(
                    bound >= radius,
                    "at {d}: radius {radius} over its bound {bound}"
                );
                tightest = tightest.min(bound - radius);
            }
        }
        assert!(tightest < 1e-4, "the bound is never tight: {tightest}");
    }
}
