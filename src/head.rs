//! The built-in bust: the head (an analytic, star-shaped surface: a
//! radius per direction from the head's centre, sculpted with the face's
//! and ears' bumps), the neck (a round cone) and the torso (shoulders and
//! chest), joined by smooth minima into one surface without creases.
//!
//! Coordinates: centimetres, y up, the face looking down +z, the origin at
//! the centre of the skull about ear height. Being implicit gives two
//! things: an exact inside test ([`outside_distance`]: hair meshes are
//! fitted against it, the dynamics collide with it and tests check that no
//! hair is inside) and a render mesh made from that same function
//! ([`head_mesh`], by surface nets), so what is drawn is what is tested;
//! and coarser meshes of it for busts small on screen ([`bust_mesh`],
//! [`bust_level_for`]).
//!
//! The head and neck move with the head, the torso with the body: a head
//! turned on its body is [`bust_distance`] of the point in each one's
//! frame, and the drawn mesh carries per vertex how much the head moves
//! it ([`head_share`]), the neck twisting between the two.

mod surface_net;

use glam::{Affine3A, Vec3};
use surface_net::{gradient, surface_net_on, Grid};

/// The neck: a round cone (the hull of two spheres, the lower wider)
/// from inside the head down into the chest, leaning back a little; both
/// ends are hidden, one in the head, one in the torso.
const NECK_TOP: Vec3 = Vec3::new(0.0, -4.0, -1.6);
const NECK_TOP_RADIUS: f32 = 5.1;
const NECK_BOTTOM: Vec3 = Vec3::new(0.0, -23.0, -3.6);
const NECK_BOTTOM_RADIUS: f32 = 5.8;
/// The fillet where the neck meets the jaw and the nape: the smooth
/// minimum's width, cm. It takes at most a quarter of this (where head
/// and neck are equally near) from the distance, so hair roots at the
/// nape, lifted 0.45 cm, stay outside.
const JAW_BLEND: f32 = 1.4;

/// The torso (the body's frame): two capsules sloping from the base of the
/// neck out to the shoulders' tips (collarbones and trapezius), the upper
/// arms hanging from them, and an ellipsoid for the chest and upper back,
/// blended, cut flat below. An
/// adult's proportions: the shoulders' top 10 cm below the chin, 39 cm
/// across.
const SHOULDERS_MIDDLE: Vec3 = Vec3::new(0.0, -20.5, SHOULDER_LINE_Z);
const SHOULDER_TIP: Vec3 = Vec3::new(15.0, -25.5, SHOULDER_LINE_Z);
const SHOULDER_RADIUS: f32 = 4.6;
/// The upper arms: round cones from the shoulders' tips down to the cut,
/// narrowing, blended with the shoulders over [`ARM_BLEND`].
const ARM_END: Vec3 = Vec3::new(17.0, -44.0, -3.9);
const ARM_END_RADIUS: f32 = 4.0;
const ARM_BLEND: f32 = 2.0;
/// Where the shoulders' ridge runs, front to back (z, cm): hair falling
/// onto it goes to the front in front of it, to the back behind.
pub const SHOULDER_LINE_Z: f32 = -3.5;
const CHEST_CENTRE: Vec3 = Vec3::new(0.0, -41.0, -3.4);
const CHEST_RADII: Vec3 = Vec3::new(14.5, 17.5, 9.6);
/// The smooth minimum's width between shoulders and chest, cm.
const CHEST_BLEND: f32 = 5.0;
/// Where the bust is cut off below (a plane), cm.
const BUST_BOTTOM_Y: f32 = -42.0;
/// The smooth minimum's width between the neck and the torso (the slope
/// of the trapezius), cm.
const TRAPEZIUS_BLEND: f32 = 6.0;

/// The polynomial smooth minimum of `a` and `b` over a width `k` (Quílez,
/// "Smooth minimum", 2013), and the share of `a` in it (1 where `a` alone
/// decides, 0 where `b` does). It is at most `k / 4` below `min(a, b)`,
/// equal to it where the two differ by `k` or more, and as smooth as
/// they are: the bust's parts meet without a crease.
fn smooth_min(a: f32, b: f32, k: f32) -> (f32, f32) {
    let h = (0.5 + 0.5 * (b - a) / k).clamp(0.0, 1.0);
    (b + (a - b) * h - k * h * (1.0 - h), h)
}

/// Exact signed distance to the round cone from `a` (radius `ra`) to `b`
/// (radius `rb`) (Quílez, "distance functions": sdRoundCone).
fn round_cone_distance(p: Vec3, a: Vec3, b: Vec3, ra: f32, rb: f32) -> f32 {
    let ba = b - a;
    let l2 = ba.length_squared();
    let rr = ra - rb;
    let a2 = l2 - rr * rr;
    let pa = p - a;
    let y = pa.dot(ba);
    let z = y - l2;
    let x2 = (pa * l2 - ba * y).length_squared();
    let (y2, z2) = (y * y * l2, z * z * l2);
    let k = rr.signum() * rr * rr * x2;
    if z.signum() * a2 * z2 > k {
        return (x2 + z2).sqrt() / l2 - rb;
    }
    if y.signum() * a2 * y2 < k {
        return (x2 + y2).sqrt() / l2 - ra;
    }
    ((x2 * a2 / l2).sqrt() + y * rr) / l2 - ra
}

/// Signed distance to the ellipsoid of `radii` about the origin: exact in
/// sign, close to the distance near the surface (Quílez's bound, `k0 (k0 -
/// 1) / k1`).
fn ellipsoid_distance(p: Vec3, radii: Vec3) -> f32 {
    let k0 = (p / radii).length();
    let k1 = (p / (radii * radii)).length();
    if k1 > 0.0 {
        k0 * (k0 - 1.0) / k1
    } else {
        -radii.min_element()
    }
}

/// How far `p` (the body's frame, cm) is outside the torso: shoulders,
/// upper arms and chest in one smooth surface, cut at [`BUST_BOTTOM_Y`].
pub fn torso_distance(p: Vec3) -> f32 {
    // Symmetric: the nearer shoulder is the one on p's side.
    let side = Vec3::new(p.x.abs(), p.y, p.z);
    let axis = SHOULDER_TIP - SHOULDERS_MIDDLE;
    let t = ((side - SHOULDERS_MIDDLE).dot(axis) / axis.length_squared()).clamp(0.0, 1.0);
    let shoulder = side.distance(SHOULDERS_MIDDLE + axis * t) - SHOULDER_RADIUS;
    let arm = round_cone_distance(side, SHOULDER_TIP, ARM_END, SHOULDER_RADIUS, ARM_END_RADIUS);
    let shoulders = smooth_min(shoulder, arm, ARM_BLEND).0;
    let chest = ellipsoid_distance(p - CHEST_CENTRE, CHEST_RADII);
    smooth_min(shoulders, chest, CHEST_BLEND)
        .0
        .max(BUST_BOTTOM_Y - p.y)
}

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

/// A lower bound of [`head_and_neck_distance`], cheap where the point is
/// clear of the head's face and ears (see [`head_radius_bound`]).
fn head_and_neck_distance_bound(p: Vec3) -> f32 {
    let length = p.length();
    let head = if length > 0.0 {
        length - head_radius_bound(p / length)
    } else {
        -head_radius_bound(Vec3::Y)
    };
    head.min(neck_distance(p)) - JAW_BLEND / 4.0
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

/// How far `p` is outside the bust at rest (the head's frame, which is
/// the body's at rest; negative inside): the head and neck and the torso
/// in one smooth surface. Radial for the head, a true distance for the
/// neck and close to one for the torso, blended: exact in sign, which is
/// what the fitting, the tests and the mesh need.
pub fn outside_distance(p: Vec3) -> f32 {
    bust_distance(p, p)
}

/// How far outside the bust a point is whose place in the head's frame is
/// `in_head` and in the body's `in_body` (the same point, the head turned
/// on the body): the head and neck, carried by the head, blended with the
/// torso, carried by the body.
pub fn bust_distance(in_head: Vec3, in_body: Vec3) -> f32 {
    let head = head_and_neck_distance(in_head);
    smooth_min(head, torso_distance(in_body), TRAPEZIUS_BLEND).0
}

/// A lower bound of [`bust_distance`], cheap where the point is clear of
/// the head's face and ears: each blend takes at most a quarter of its
/// width from the nearer part. What the collisions and the strand
/// generator skip the exact distance with.
pub fn bust_distance_bound(in_head: Vec3, in_body: Vec3) -> f32 {
    head_and_neck_distance_bound(in_head).min(torso_distance(in_body)) - TRAPEZIUS_BLEND / 4.0
}

/// How far outside the head and neck `p` (head frame) is: the part of the
/// bust the head carries, jaw and neck blended.
pub fn head_and_neck_distance(p: Vec3) -> f32 {
    smooth_min(head_outside_distance(p), neck_distance(p), JAW_BLEND).0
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

fn neck_distance(p: Vec3) -> f32 {
    round_cone_distance(
        p,
        NECK_TOP,
        NECK_BOTTOM,
        NECK_TOP_RADIUS,
        NECK_BOTTOM_RADIUS,
    )
}

/// How much of the bust's surface at `p` (rest) the head carries, 0 to
/// 1: the head's share in the neck's blend with the torso, and up the
/// neck a share rising from its base to under the jaw, so that a head
/// turned on the body twists the whole neck and not a ring of it.
pub fn head_share(p: Vec3) -> f32 {
    let (_, blend) = smooth_min(
        head_and_neck_distance(p),
        torso_distance(p),
        TRAPEZIUS_BLEND,
    );
    let up_the_neck =
        ((p.y - NECK_TWIST_BOTTOM_Y) / (NECK_TWIST_TOP_Y - NECK_TWIST_BOTTOM_Y)).clamp(0.0, 1.0);
    blend.min(up_the_neck * up_the_neck * (3.0 - 2.0 * up_the_neck))
}

/// The top of the neck, which the head turns and nods about (head frame,
/// cm): the motions' pivot and the drawn neck's.
pub const NECK_PIVOT: Vec3 = Vec3::new(0.0, -9.0, -1.0);

/// The heights between which the neck goes over from the body to the head
/// ([`head_share`]), cm.
const NECK_TWIST_BOTTOM_Y: f32 = -20.0;
const NECK_TWIST_TOP_Y: f32 = -10.0;

/// Whether `p` is inside the bust at rest.
pub fn is_inside(p: Vec3) -> bool {
    outside_distance(p) < 0.0
}

/// More than the largest radius the head has in any direction, cm (12.01,
/// at the nose and brow: the face's bumps on the skull). Past it only the
/// neck and the torso can be near; the strand generator's clearance on
/// the GPU (`shaders/generate.wgsl`'s twin of [`pushed_outside_posed`])
/// bounds the head's distance with it.
pub const MAX_HEAD_RADIUS: f32 = 12.5;

/// `p` (the rest frame) moved to lie about `clearance` outside the bust:
/// [`pushed_outside_posed`] with head and body at rest.
pub fn pushed_outside(p: Vec3, clearance: f32) -> Vec3 {
    pushed_outside_posed(p, &Affine3A::IDENTITY, &Affine3A::IDENTITY, clearance)
}

/// `x` (world) moved to lie about `clearance` outside the bust whose head
/// and body the world-to-local transforms `to_head` and `to_body` place
/// (at least 0.9 of it), or `x` itself when it already does: Newton steps
/// along the gradient of [`bust_distance`] (central differences, 0.01 cm
/// apart; the blends make it smooth where jaw, neck and shoulders meet),
/// taken anew each step because the surface curves (the ears, the jaw);
/// at most [`PUSH_STEPS`]. What the strand generator keeps a strand's
/// points outside with; the dynamics' particles have their own
/// collisions, with friction (`crate::dynamics`).
pub fn pushed_outside_posed(
    x: Vec3,
    to_head: &Affine3A,
    to_body: &Affine3A,
    clearance: f32,
) -> Vec3 {
    let distance =
        |q: Vec3| bust_distance(to_head.transform_point3(q), to_body.transform_point3(q));
    if bust_distance_bound(to_head.transform_point3(x), to_body.transform_point3(x)) >= clearance {
        return x;
    }
    let mut d = distance(x);
    if d >= clearance {
        return x;
    }
    let e = 0.01;
    let mut out = x;
    for _ in 0..PUSH_STEPS {
        let normal = Vec3::new(
            distance(out + Vec3::X * e) - distance(out - Vec3::X * e),
            distance(out + Vec3::Y * e) - distance(out - Vec3::Y * e),
            distance(out + Vec3::Z * e) - distance(out - Vec3::Z * e),
        )
        .normalize_or(Vec3::Y);
        out += normal * (clearance - d);
        d = distance(out);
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
    /// Per vertex, how much the head carries it (1) rather than the body
    /// (0): see [`head_share`].
    pub head_shares: Vec<f32>,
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
                self.head_shares.push(1.0);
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

/// Half the bust's width, cm, and more: past the shoulders' tips, where
/// the arms begin (2 cm more than the arms reach at the cut).
const BUST_HALF_WIDTH: f32 = SHOULDER_TIP.x + SHOULDER_RADIUS + 2.0;

/// The box (cm) that holds the face and the ears, the front of the skull
/// and its crown: the bust's detail. Its levels of detail mesh it at their
/// finest cells and the rest (the back of the skull, the neck, the
/// shoulders and chest, large and smooth) coarser.
const DETAIL_MIN: Vec3 = Vec3::new(-10.5, -14.0, -5.0);
const DETAIL_MAX: Vec3 = Vec3::new(10.5, MAX_HEAD_RADIUS, MAX_HEAD_RADIUS);

/// How fast the grid's spacing grows past the detail box, per plane.
const GRADING: f32 = 1.5;

/// The bust's levels of detail, finest first: the cells they resolve
/// within the detail box and outside it, cm. Level 0 draws the face as a
/// 0.4 cm grid did (the gradient's normals; looked at, side by side) at
/// 20 000 triangles instead of 71 000 (32 000 on a uniform 0.6 cm grid);
/// the others have 9 300, 5 100 and 1 900 (the test prints them).
/// All but level 1 are surface nets on a grid graded between the two;
/// level 1 is level 0 with its vertices outside the detail box merged
/// into one per 2.4 cm cube ([`clustered_outside_detail`]), since a graded
/// grid, fine along x wherever the face is, stays fine across the chest.
pub const BUST_LEVEL_CELLS: [(f32, f32); 4] = [(0.6, 1.2), (0.6, 2.4), (1.2, 2.4), (2.4, 2.4)];

/// The level that is level 0 clustered outside the detail box.
const CLUSTERED_LEVEL: usize = 1;

/// The most pixels a level's finest cells (the face's) may span on
/// screen: a bust is drawn at the coarsest level whose cells project
/// smaller. Past about 3 pixels the face's features (the nose, the lips)
/// visibly soften.
pub const BUST_CELL_PIXELS: f32 = 2.5;

/// How many times [`BUST_CELL_PIXELS`] the cells outside the detail box
/// may span: there the surface is smooth and its curvature decides, not
/// its features. A cell of h cm on an arm (the bust's tightest curve
/// there, 4 cm radius) sags h²/32 cm from it, so cells of 8 pixels sag
/// about half a pixel (h = 2.4) or less.
const SMOOTH_CELL_RATIO: f32 = 3.2;

/// The level of detail for a bust `pixels_per_cm` large on screen (at its
/// head): the coarsest whose finest cells span at most `cell_pixels`
/// ([`BUST_CELL_PIXELS`] by default) and its others at most
/// [`SMOOTH_CELL_RATIO`] times that; level 0 if none does.
pub fn bust_level_for(pixels_per_cm: f32, cell_pixels: f32) -> usize {
    (0..BUST_LEVEL_CELLS.len())
        .rev()
        .find(|&level| {
            let (fine, coarse) = BUST_LEVEL_CELLS[level];
            fine * pixels_per_cm <= cell_pixels
                && coarse * pixels_per_cm <= SMOOTH_CELL_RATIO * cell_pixels
        })
        .unwrap_or(0)
}

/// How much smaller than a coarser level's limit a bust must be before it
/// is drawn at that level, having been drawn finer: a zoom that holds a
/// bust at a limit would otherwise flip its level, and redraw the light's
/// maps, frame after frame. Only coarsening waits: a bust grows into a
/// finer level at the limit, so no cell ever spans more than the limit.
const BUST_LEVEL_HYSTERESIS: f32 = 0.1;

/// [`bust_level_for`] for a bust drawn at `previous` last frame (`None`:
/// not drawn): coarser than `previous` only once it is
/// [`BUST_LEVEL_HYSTERESIS`] past the coarser level's limit.
pub fn bust_level_after(previous: Option<usize>, pixels_per_cm: f32, cell_pixels: f32) -> usize {
    let target = bust_level_for(pixels_per_cm, cell_pixels);
    match previous {
        Some(previous) if target > previous => {
            bust_level_for(pixels_per_cm * (1.0 + BUST_LEVEL_HYSTERESIS), cell_pixels).max(previous)
        }
        _ => target,
    }
}

/// Where the bust's grids put a plane on every axis (cm): the finest
/// planes lie on this lattice, the planes of a 0.6 cm uniform grid that
/// was looked at. The mouth's crease is narrower than a cell, and every
/// shift of the grid meshes it differently (one shift of 0.3 cm lit a
/// facet inside it as a white tooth).
const LATTICE_ORIGIN: Vec3 = Vec3::new(-BUST_HALF_WIDTH - 1.2, BUST_BOTTOM_Y - 1.2, -15.2);

/// Sample planes covering `lo..hi`: every `fine` over `detail` (widened to
/// planes at `origin` plus whole steps), and beyond it each step
/// [`GRADING`] times the one before, up to `coarse`.
fn graded_axis(
    lo: f32,
    hi: f32,
    detail: (f32, f32),
    origin: f32,
    fine: f32,
    coarse: f32,
) -> Vec<f32> {
    let snap = |x: f32, round: fn(f32) -> f32| origin + round((x - origin) / fine) * fine;
    let (a, b) = (
        snap(detail.0.max(lo), f32::floor),
        snap(detail.1.min(hi), f32::ceil),
    );
    let cells = ((b - a) / fine).round().max(1.0) as usize;
    let beyond = |from: f32, end: f32, direction: f32| {
        let (mut at, mut spacing, mut planes) = (from, fine, Vec::new());
        while (end - at) * direction > 0.0 {
            spacing = (spacing * GRADING).min(coarse);
            at += spacing * direction;
            planes.push(at);
        }
        planes
    };
    let mut planes = beyond(a, lo, -1.0);
    planes.reverse();
    planes.extend((0..=cells).map(|i| a + i as f32 * fine));
    planes.extend(beyond(b, hi, 1.0));
    planes
}

/// The bust (head, face, ears, neck and shoulders) as one triangle mesh at
/// its finest level of detail: [`bust_mesh`]`(0)`.
pub fn head_mesh() -> TriangleMesh {
    bust_mesh(0).clone()
}

/// The bust at level of detail `level` (below [`BUST_LEVEL_CELLS`]'s
/// length), made once from [`outside_distance`]: each vertex on the
/// surface, with the gradient's normal (the surface is smooth, so shading
/// is seamless) and its [`head_share`] (what the renderer needs to turn
/// the head on the body).
pub fn bust_mesh(level: usize) -> &'static TriangleMesh {
    static LEVELS: [std::sync::OnceLock<TriangleMesh>; BUST_LEVEL_CELLS.len()] =
        [const { std::sync::OnceLock::new() }; BUST_LEVEL_CELLS.len()];
    LEVELS[level].get_or_init(|| {
        let (fine, coarse) = BUST_LEVEL_CELLS[level];
        if level == CLUSTERED_LEVEL {
            return clustered_outside_detail(bust_mesh(0), coarse);
        }
        bust_net(fine, coarse)
    })
}

/// The bust by surface nets on a grid graded from `fine` cells in the
/// detail box to `coarse` outside it.
fn bust_net(fine: f32, coarse: f32) -> TriangleMesh {
    let margin = Vec3::splat(2.0 * coarse);
    let (min, max) = (
        Vec3::new(-BUST_HALF_WIDTH, BUST_BOTTOM_Y, -14.0) - margin,
        Vec3::new(BUST_HALF_WIDTH, MAX_HEAD_RADIUS, MAX_HEAD_RADIUS) + margin,
    );
    let axis = |i: usize| {
        let detail = (DETAIL_MIN[i], DETAIL_MAX[i]);
        graded_axis(min[i], max[i], detail, LATTICE_ORIGIN[i], fine, coarse)
    };
    let grid = Grid {
        axes: [axis(0), axis(1), axis(2)],
    };
    let net = surface_net_on(&outside_distance, &grid);
    let normals = (net.positions.iter())
        .map(|p| gradient(&outside_distance, *p, 1e-2).normalize_or(Vec3::Y))
        .collect();
    let head_shares = net.positions.iter().map(|p| head_share(*p)).collect();
    TriangleMesh {
        positions: net.positions,
        normals,
        head_shares,
        indices: net.indices,
    }
}

/// `mesh` with its vertices outside the detail box merged by vertex
/// clustering (Rossignac and Borrel 1993): one per `cell`-sized cube of
/// the lattice, the member nearest the members' mean (so it stays on the
/// surface, with its normal). Triangles that lose a corner go, and so do
/// pairs that collapse onto the same three vertices (a fin of no volume).
/// The surface there is smooth and its cubes are far smaller than its
/// parts (an arm is 8 cm across), so the merged mesh stays closed. Where a
/// merge turns a triangle over (a few, where the fine box meets the coarse
/// cubes), the cubes at its corners are left unmerged, until none is.
fn clustered_outside_detail(mesh: &TriangleMesh, cell: f32) -> TriangleMesh {
    let mut unmerged = std::collections::HashSet::new();
    loop {
        let (clustered, flipped) = clustered_once(mesh, cell, &unmerged);
        if flipped.is_empty() {
            return clustered;
        }
        unmerged.extend(flipped);
    }
}

/// One pass of [`clustered_outside_detail`], the cubes of `unmerged` left
/// as they are: the mesh, and the cubes at the corners of the triangles
/// it turned over.
fn clustered_once(
    mesh: &TriangleMesh,
    cell: f32,
    unmerged: &std::collections::HashSet<[i32; 3]>,
) -> (TriangleMesh, Vec<[i32; 3]>) {
    use std::collections::HashMap;
    let inside_detail = |p: Vec3| p.cmpge(DETAIL_MIN).all() && p.cmple(DETAIL_MAX).all();
    let cube_of = |p: Vec3| ((p - LATTICE_ORIGIN) / cell).floor().as_ivec3().to_array();
    // Clusters numbered in vertex order, so the result does not depend on
    // the hash map's order.
    let mut cluster_of_cube: HashMap<[i32; 3], usize> = HashMap::new();
    let mut members: Vec<Vec<usize>> = Vec::new();
    let mut cluster = Vec::with_capacity(mesh.positions.len());
    for (i, p) in mesh.positions.iter().enumerate() {
        let cube = cube_of(*p);
        let id = if inside_detail(*p) || unmerged.contains(&cube) {
            members.push(Vec::new());
            members.len() - 1
        } else {
            *cluster_of_cube.entry(cube).or_insert_with(|| {
                members.push(Vec::new());
                members.len() - 1
            })
        };
        members[id].push(i);
        cluster.push(id);
    }
    let kept: Vec<usize> = (members.iter())
        .map(|group| {
            let mean = group.iter().map(|&i| mesh.positions[i]).sum::<Vec3>() / group.len() as f32;
            let distance = |i: &usize| mesh.positions[*i].distance_squared(mean);
            *group
                .iter()
                .min_by(|a, b| distance(a).total_cmp(&distance(b)))
                .expect("a member")
        })
        .collect();
    let mut triangles: HashMap<[u32; 3], usize> = HashMap::new();
    let mut indices: Vec<[u32; 3]> = Vec::new();
    let mut flipped = Vec::new();
    for t in mesh.indices.chunks_exact(3) {
        let corners = [t[0], t[1], t[2]].map(|v| cluster[v as usize] as u32);
        let [a, b, c] = corners;
        if a == b || b == c || c == a {
            continue;
        }
        let p = |v: u32| mesh.positions[kept[v as usize]];
        let facing = (p(b) - p(a)).cross(p(c) - p(a));
        let original = [t[0], t[1], t[2]].map(|v| mesh.positions[v as usize]);
        if facing.dot((original[1] - original[0]).cross(original[2] - original[0])) <= 0.0 {
            flipped.extend(original.map(cube_of));
        }
        let mut key = corners;
        key.sort_unstable();
        match triangles.get(&key) {
            // The same three vertices twice: a fin (or a duplicate); both go.
            Some(&at) => indices[at] = [u32::MAX; 3],
            None => {
                triangles.insert(key, indices.len());
                indices.push(corners);
            }
        }
    }
    let merged = TriangleMesh {
        positions: kept.iter().map(|&i| mesh.positions[i]).collect(),
        normals: kept.iter().map(|&i| mesh.normals[i]).collect(),
        head_shares: kept.iter().map(|&i| mesh.head_shares[i]).collect(),
        indices: (indices.into_iter())
            .filter(|t| t[0] != u32::MAX)
            .flatten()
            .collect(),
    };
    (merged, flipped)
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

    /// Unit direction for polar angle `theta` (from +y) and azimuth `phi` (from +z).
    fn direction(theta: f32, phi: f32) -> Vec3 {
        Vec3::new(
            theta.sin() * phi.sin(),
            theta.cos(),
            theta.sin() * phi.cos(),
        )
    }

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
            Vec3::new(3.97, -18.79, -6.25),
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

    /// The bust's mesh is closed, faces out, and lies on the surface of
    /// the inside test it was made from, at every level of detail; each
    /// level has fewer triangles than the one before, the coarsest a
    /// tenth of the finest's or less.
    #[test]
    fn the_bust_mesh_is_the_inside_tests_surface() {
        let (mut finer, mut finest) = (usize::MAX, 0);
        for level in 0..BUST_LEVEL_CELLS.len() {
            let started = std::time::Instant::now();
            let mesh = bust_mesh(level);
            let triangles = mesh.indices.len() / 3;
            let (volume, open) = surface_net::volume_and_open_edges(&mesh.positions, &mesh.indices);
            let worst = mesh
                .positions
                .iter()
                .map(|p| outside_distance(*p).abs())
                .fold(0.0, f32::max);
            eprintln!(
                "level {level}: {} vertices, {triangles} triangles in {:?}; volume {volume}, open edges {open}, worst {worst}",
                mesh.positions.len(),
                started.elapsed()
            );
            assert_eq!(open, 0, "level {level}'s mesh has open edges");
            // Facing out, and a bust's volume (an adult's head is about 4
            // litres; with the neck, shoulders, arms and chest to the cut).
            assert!((10_000.0..20_000.0).contains(&volume), "{volume} cm³");
            assert!(worst < 1e-3, "a vertex {worst} cm off the surface");
            // No triangle turned over (merging vertices can flip one): each
            // faces the way the surface's normals at its corners do.
            let flipped = (mesh.indices.chunks_exact(3))
                .filter(|t| {
                    let [a, b, c] = [0, 1, 2].map(|k| t[k] as usize);
                    let p = |v: usize| mesh.positions[v];
                    let facing = (p(b) - p(a)).cross(p(c) - p(a));
                    facing.dot(mesh.normals[a] + mesh.normals[b] + mesh.normals[c]) <= 0.0
                })
                .count();
            assert_eq!(flipped, 0, "level {level}: {flipped} triangles face inward");
            assert!(triangles < finer, "level {level}: {triangles} triangles");
            finer = triangles;
            finest = finest.max(triangles);
        }
        assert!(
            10 * finer <= finest,
            "the coarsest level has {finer} triangles"
        );
    }

    /// A bust is drawn at the coarsest level whose finest cells span at
    /// most [`BUST_CELL_PIXELS`], and at level 0 however close it comes.
    #[test]
    fn a_bust_is_drawn_as_coarse_as_its_size_allows() {
        let level = |pixels_per_cm| bust_level_for(pixels_per_cm, BUST_CELL_PIXELS);
        let smooth = SMOOTH_CELL_RATIO * BUST_CELL_PIXELS;
        assert_eq!(level(100.0), 0);
        // The face's cells at their limit, the rest's too large.
        assert_eq!(level(BUST_CELL_PIXELS / 0.6), 0);
        assert_eq!(level(smooth / 2.4 + 0.01), 0);
        assert_eq!(level(BUST_CELL_PIXELS / 0.6 - 0.01), 0);
        assert_eq!(level(smooth / 2.4), 1);
        assert_eq!(level(BUST_CELL_PIXELS / 1.2), 2);
        assert_eq!(level(BUST_CELL_PIXELS / 1.3), 2);
        assert_eq!(level(BUST_CELL_PIXELS / 2.4), 3);
        assert_eq!(level(0.01), 3);
        // None spans no pixels: every bust at its finest.
        assert_eq!(bust_level_for(0.01, 0.0), 0);
    }

    /// A bust held at a level's limit keeps its level; it coarsens once
    /// it is a tenth past the limit and refines at the limit itself.
    #[test]
    fn a_bust_at_a_limit_keeps_its_level() {
        let limit = BUST_CELL_PIXELS / 1.2; // level 2's face cells at the limit
        let after =
            |previous, pixels_per_cm| bust_level_after(previous, pixels_per_cm, BUST_CELL_PIXELS);
        assert_eq!(bust_level_for(limit * 1.01, BUST_CELL_PIXELS), 1);
        assert_eq!(bust_level_for(limit * 0.99, BUST_CELL_PIXELS), 2);
        // Drawn at level 1, it stays there just under the limit...
        assert_eq!(after(Some(1), limit * 0.99), 1);
        assert_eq!(after(Some(1), limit * 0.95), 1);
        // ...and coarsens well under it.
        assert_eq!(after(Some(1), limit * 0.85), 2);
        // Drawn at level 2, it refines as soon as it passes the limit.
        assert_eq!(after(Some(2), limit * 1.01), 1);
        assert_eq!(after(Some(2), limit * 0.99), 2);
        // A bust not drawn before gets the level its size asks for, and
        // one that shrinks far skips levels.
        assert_eq!(after(None, limit * 0.99), 2);
        assert_eq!(after(Some(0), 0.01), 3);
    }

    /// The graded grid covers its range, is as fine as asked in the
    /// detail, and grows smoothly to the coarse step outside it.
    #[test]
    fn graded_axes_are_fine_in_the_detail_and_grow_outside() {
        let planes = graded_axis(-30.0, 20.0, (-5.0, 5.0), -0.1, 0.6, 1.8);
        assert!(planes.iter().any(|&x| (x - 4.7).abs() < 1e-4), "{planes:?}");
        assert!(planes[0] <= -30.0 && *planes.last().unwrap() >= 20.0);
        let steps: Vec<f32> = planes.windows(2).map(|w| w[1] - w[0]).collect();
        for (w, s) in planes.windows(2).zip(&steps) {
            if w[0] >= -5.0 && w[1] <= 5.0 {
                assert!(*s <= 0.6 + 1e-5, "{s} in the detail");
            }
            assert!(*s > 0.0 && *s <= 1.8 + 1e-5, "{s}");
        }
        for pair in steps.windows(2) {
            let ratio = pair[1] / pair[0];
            assert!(
                (1.0 / GRADING - 1e-4..=GRADING + 1e-4).contains(&ratio),
                "{ratio}"
            );
        }
    }
}
