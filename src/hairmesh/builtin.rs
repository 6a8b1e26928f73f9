//! The built-in hair meshes, generated deterministically over the built-in
//! head ([`crate::head`]) and fitted so that no strand enters it.
//!
//! Every style starts from the same scalp grid: a latitude/longitude grid
//! whose poles sit at the ears (outside the hair), so it has no pole and its
//! (u, v) is a genuine, nearly isometric 2D parametrization of the scalp:
//! u runs across from the left temple to the right one, v from the front
//! hairline over the crown to the nape. A style gives, for every root, the
//! positions of its copies in the further layers; [`fit_outside_head`] then
//! pushes those out wherever the smooth curve through them would dip into the
//! head, and w is set by chord length so that uniform steps of w are
//! (nearly) uniform steps along the hair.

use super::evaluate::{
    catmull_rom_span, column_span, evaluate_point, face_corner_weights, HairMeshArrays,
};
use super::{HairMesh, Layer, Tie, NO_CORNER};
use crate::head::{head_and_neck_distance, head_radius, outside_distance};
use glam::{Vec2, Vec3};

/// The names of the built-in hair meshes, in the order `hairmesh` lists them.
pub const NAMES: [&str; 6] = ["long", "bob", "bangs", "ponytail", "volume", "afro"];

/// A one-line description of each built-in hair mesh.
pub fn describe(name: &str) -> Option<&'static str> {
    Some(match name {
        "long" => "long straight hair with a centre part, falling past the shoulders",
        "bob" => "chin-length bob with a fringe",
        "bangs" => "chin-length bob with full bangs cut straight above the brow, no parting",
        "ponytail" => "hair gathered at the back of the head into a ponytail",
        "volume" => "voluminous hair standing out all around the head",
        "afro" => {
            "a round afro: hair standing straight out from the scalp to a sphere about 34 cm across"
        }
        _ => return None,
    })
}

/// The built-in hair mesh `name`, or `None` if there is none by that name.
/// Fitting a mesh over the head takes a noticeable fraction of a second and
/// its result never changes, so each one is built once per process (the
/// viewer rebuilds crowds, and asks for meshes, at every edit).
pub fn builtin(name: &str) -> Option<HairMesh> {
    static BUILT: std::sync::Mutex<Vec<HairMesh>> = std::sync::Mutex::new(Vec::new());
    let mut built = BUILT
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    if let Some(mesh) = built.iter().find(|m| m.name == name) {
        return Some(mesh.clone());
    }
    let mesh = build_builtin(name)?;
    built.push(mesh.clone());
    Some(mesh)
}

fn build_builtin(name: &str) -> Option<HairMesh> {
    let mesh = match name {
        "long" => build(
            name,
            ScalpGrid::parted(4, 9).parted_across(3, 6, LONG_SHOULDER_PART),
            long_layers,
        ),
        "bob" => build(name, ScalpGrid::parted(4, 9), bob_layers),
        "bangs" => build(
            name,
            ScalpGrid::cross_parted(8, 3, 6, BANGS_PART),
            bangs_layers,
        ),
        "ponytail" => build_with_w(name, ScalpGrid::new(9, 9), ponytail_layers, ponytail_w)
            .with_ties(vec![PONYTAIL_TIE])
            .expect("the ponytail's tie is valid"),
        "volume" => build(name, ScalpGrid::new(10, 9), volume_layers),
        "afro" => build(name, ScalpGrid::new(8, 8), afro_layers),
        _ => return None,
    };
    Some(mesh)
}

/// How far roots sit above the head surface. The root faces are flat while
/// the scalp is curved, so at their centres they sag by about 3 mm; this
/// keeps even the face centres outside the head.
const ROOT_LIFT: f32 = 0.45;
/// Clearance kept between the head and any hair when fitting.
const CLEARANCE: f32 = 0.35;

/// The scalp grid: columns across (u) at the lateral angles `alphas`, rows
/// front to back (v) at the sagittal angles `betas`. With `part` set, no
/// faces join column `part - 1` to column `part`: the hair is parted there,
/// each side combed its own way. With `cross_part`, no faces join row
/// `cross_part - 1` to row `cross_part`: a parting across the head (the
/// one that sections bangs off from the hair behind them).
struct ScalpGrid {
    alphas: Vec<f32>,
    betas: Vec<f32>,
    part: Option<usize>,
    cross_part: Option<usize>,
}

/// `count` angles from `first` to `last`, evenly spaced.
fn spaced(first: f32, last: f32, count: usize) -> impl Iterator<Item = f32> {
    (0..count).map(move |i| first + (last - first) * i as f32 / (count - 1) as f32)
}

/// Lateral half-angle of the scalp, from the centre line toward the ears.
const LATERAL_EXTENT: f32 = 72.0;
/// Half-width of a parting, in degrees.
const PART_HALF_WIDTH: f32 = 2.0;
/// Sagittal angles (from the forward horizontal, over the crown) of the front
/// hairline and of the nape.
const HAIRLINE: f32 = 32.0;
const NAPE: f32 = 218.0;

impl ScalpGrid {
    /// A grid of `columns` evenly spaced columns and no parting.
    fn new(columns: usize, rows: usize) -> Self {
        let alphas = (0..columns)
            .map(|c| (2.0 * c as f32 / (columns - 1) as f32 - 1.0) * LATERAL_EXTENT)
            .collect();
        ScalpGrid {
            alphas,
            betas: spaced(HAIRLINE, NAPE, rows).collect(),
            part: None,
            cross_part: None,
        }
    }

    /// A grid with no side parting but one across the head at sagittal
    /// angle `at`: `front_rows` rows before it, `back_rows` after.
    fn cross_parted(columns: usize, front_rows: usize, back_rows: usize, at: f32) -> Self {
        let mut betas: Vec<f32> = spaced(HAIRLINE, at - PART_HALF_WIDTH, front_rows).collect();
        betas.extend(spaced(at + PART_HALF_WIDTH, NAPE, back_rows));
        ScalpGrid {
            betas,
            cross_part: Some(front_rows),
            ..ScalpGrid::new(columns, 2)
        }
    }

    /// A grid with a centre parting: `columns_per_side` columns on each side.
    fn parted(columns_per_side: usize, rows: usize) -> Self {
        let side = |c: usize| {
            PART_HALF_WIDTH
                + (LATERAL_EXTENT - PART_HALF_WIDTH) * c as f32 / (columns_per_side - 1) as f32
        };
        let mut alphas: Vec<f32> = (0..columns_per_side).rev().map(|c| -side(c)).collect();
        alphas.extend((0..columns_per_side).map(side));
        ScalpGrid {
            alphas,
            betas: spaced(HAIRLINE, NAPE, rows).collect(),
            part: Some(columns_per_side),
            cross_part: None,
        }
    }

    /// This grid with a parting across the head too, at sagittal angle
    /// `at`: `front_rows` rows before it, `back_rows` after.
    fn parted_across(self, front_rows: usize, back_rows: usize, at: f32) -> Self {
        let across = ScalpGrid::cross_parted(2, front_rows, back_rows, at);
        ScalpGrid {
            betas: across.betas,
            cross_part: across.cross_part,
            ..self
        }
    }

    fn columns(&self) -> usize {
        self.alphas.len()
    }

    /// Root direction and uv of grid vertex (column, row).
    fn root(&self, column: usize, row: usize) -> (Vec3, Vec2) {
        let beta = self.betas[row];
        let t = (beta - HAIRLINE) / (NAPE - HAIRLINE);
        let alpha = self.alphas[column];
        let (a, b) = (alpha.to_radians(), beta.to_radians());
        let direction = Vec3::new(a.sin(), a.cos() * b.sin(), a.cos() * b.cos());
        // uv proportional to the angles, the longer side spanning [0, 1].
        let across = 2.0 * LATERAL_EXTENT;
        let along = NAPE - HAIRLINE;
        let scale = across.max(along);
        let uv = Vec2::new((alpha + LATERAL_EXTENT) / scale, t * along / scale);
        (direction, uv)
    }
}

/// A point `offset` above the head surface in direction `direction`.
fn shell(direction: Vec3, offset: f32) -> Vec3 {
    let d = direction.normalize();
    d * (head_radius(d) + offset)
}

/// Direction at azimuth `azimuth` (degrees from +z toward +x) and elevation
/// `elevation` (degrees above the horizontal).
fn azimuth_elevation(azimuth: f32, elevation: f32) -> Vec3 {
    let (a, e) = (azimuth.to_radians(), elevation.to_radians());
    Vec3::new(a.sin() * e.cos(), e.sin(), a.cos() * e.cos())
}

fn azimuth_of(d: Vec3) -> f32 {
    d.x.atan2(d.z).to_degrees()
}

fn smoothstep(edge0: f32, edge1: f32, x: f32) -> f32 {
    let t = ((x - edge0) / (edge1 - edge0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// Where hair from a root is combed to: toward its own side, from just behind
/// the temple (front rows) round to the back (nape rows), so that front hair
/// frames the face rather than covering it.
fn combed_azimuth(root: Vec3, uv: Vec2, front_azimuth: f32) -> f32 {
    let side = if root.x < 0.0 { -1.0 } else { 1.0 };
    let t = uv.y / ((NAPE - HAIRLINE) / (2.0 * LATERAL_EXTENT).max(NAPE - HAIRLINE));
    side * (front_azimuth + (178.0 - front_azimuth) * t)
}

/// 0 at the temples, 1 at the parting.
fn toward_part(root: Vec3) -> f32 {
    1.0 - root.x.abs().asin().to_degrees() / LATERAL_EXTENT
}

fn nlerp(a: Vec3, b: Vec3, t: f32) -> Vec3 {
    a.lerp(b, t).normalize()
}

fn long_layers(root: Vec3, uv: Vec2) -> Vec<Vec3> {
    // Hair from near the parting lies on top of the hair from the temples.
    let layer = toward_part(root);
    let target = azimuth_elevation(combed_azimuth(root, uv, 75.0), -6.0 - 6.0 * layer);
    let fall_start = shell(target, 2.2 + 1.4 * layer);
    let outward = Vec3::new(fall_start.x, 0.0, fall_start.z).normalize_or_zero();
    let mut layers = vec![
        shell(root, ROOT_LIFT),
        shell(nlerp(root, target, 0.35), 1.1),
        shell(nlerp(root, target, 0.7), 1.9),
        fall_start,
    ];
    let fall_end = fall_start + Vec3::new(0.0, -26.0, 0.0) + outward * 1.5;
    let in_front = uv.y < (LONG_SHOULDER_PART - HAIRLINE) / (NAPE - HAIRLINE);
    let off_shoulder = if in_front { Vec3::Z } else { -Vec3::Z };
    layers.extend(draped_fall(
        fall_start,
        fall_end,
        3,
        1.6 + 1.4 * layer,
        off_shoulder,
    ));
    layers
}

/// Where the `long` look's hair divides over the shoulders (the sagittal
/// angle of its parting across the head, degrees): what grows in front of
/// it falls in front of the shoulders, the rest behind. Its falls come down
/// on either side of the shoulders' ridge ([`SHOULDER_LINE_Z`]), and no
/// bundle spans the two (one would pass through the shoulder).
const LONG_SHOULDER_PART: f32 = 90.0;

/// Hair falling from `top` to `bottom` (straight down, or nearly), draped
/// over the shoulders: where the fall would come within `clearance` of
/// the bust it is moved along `off_shoulder` (forward or back: hair slides
/// off a shoulder to the front or the back) and keeps that offset below,
/// as hair that has slid off a shoulder hangs from where it left it.
/// `count` points after `top`, evenly spaced down the fall.
fn draped_fall(
    top: Vec3,
    bottom: Vec3,
    count: usize,
    clearance: f32,
    off_shoulder: Vec3,
) -> Vec<Vec3> {
    const STEPS_PER_POINT: usize = 16;
    let mut shift = Vec3::ZERO;
    let mut points = Vec::with_capacity(count);
    for step in 1..=count * STEPS_PER_POINT {
        let mut p = top.lerp(bottom, step as f32 / (count * STEPS_PER_POINT) as f32) + shift;
        // Half a centimetre at most a move: the torso's distance is not
        // linear over more (the shoulder is round).
        for _ in 0..64 {
            let d = outside_distance(p);
            if d >= clearance {
                break;
            }
            // How fast the distance grows that way, a third or more.
            let e = 0.01;
            let rate = ((outside_distance(p + off_shoulder * e)
                - outside_distance(p - off_shoulder * e))
                / (2.0 * e))
                .max(0.35);
            p += off_shoulder * ((clearance - d) / rate).min(0.5);
        }
        shift = p - top.lerp(bottom, step as f32 / (count * STEPS_PER_POINT) as f32);
        if step % STEPS_PER_POINT == 0 {
            points.push(p);
        }
    }
    points
}

fn bob_layers(root: Vec3, uv: Vec2) -> Vec<Vec3> {
    // Front roots near the centre line form a fringe that stops above the
    // brow; the rest falls to the jaw and tucks under a little.
    let fringe = smoothstep(0.32, 0.12, uv.y) * smoothstep(0.5, 0.2, (uv.x - 0.4).abs());
    let layer = toward_part(root);
    let side = azimuth_elevation(combed_azimuth(root, uv, 65.0), -38.0 - 4.0 * layer);
    let front = azimuth_elevation(azimuth_of(root), 24.0 + 4.0 * uv.y);
    let target = nlerp(side, front, fringe);
    let end = shell(target, 1.8 + 1.0 * layer);
    let inward = -Vec3::new(end.x, 0.0, end.z).normalize_or_zero();
    vec![
        shell(root, ROOT_LIFT),
        shell(nlerp(root, target, 0.35), 1.0),
        shell(nlerp(root, target, 0.7), 1.7),
        end,
        end + Vec3::new(0.0, -2.5 * (1.0 - fringe) - 0.8, 0.0) + inward * 0.9,
    ]
}

/// Where the ponytail is gathered: at the back of the head a little above
/// its middle, the hair leaving backward and slightly down.
const PONYTAIL_TIE: Tie = Tie {
    centre: Vec3::new(0.0, 2.6, -11.6),
    axis: Vec3::new(0.0, -0.25, -0.97),
    radius: 1.1,
};
/// Largest u of the scalp grid's roots (its uv spans [0, 1] along v).
const SCALP_U_MAX: f32 = 2.0 * LATERAL_EXTENT / (NAPE - HAIRLINE);

/// Square [-1, 1]² to the unit disc, keeping the grid's order (so bundles
/// stay proper prisms): Fong's elliptical grid mapping.
fn square_to_disc(p: Vec2) -> Vec2 {
    Vec2::new(
        p.x * (1.0 - 0.5 * p.y * p.y).sqrt(),
        p.y * (1.0 - 0.5 * p.x * p.x).sqrt(),
    )
}

/// Height of the bangs' straight cut: just above the brow ridge.
const BANGS_CUT_Y: f32 = 2.8;
/// Sagittal angle of the parting that sections the bangs off, just in front
/// of the top of the head.
const BANGS_PART: f32 = 80.0;

fn bangs_layers(root: Vec3, uv: Vec2) -> Vec<Vec3> {
    // The bangs are a wedge of the front and top of the scalp; the columns
    // between them and the sides sweep diagonally, framing the face.
    let across = (uv.x - 0.5 * SCALP_U_MAX).abs();
    let in_front = uv.y < (BANGS_PART - HAIRLINE) / (NAPE - HAIRLINE);
    let fringe = if in_front {
        smoothstep(0.36, 0.22, across)
    } else {
        0.0
    };
    // Behind the bangs, with no side parting, the hair is combed back: the
    // middle of the top straight back, the sides turning to fall past the
    // temples, the lower hair toward its own azimuth; hair from higher on
    // the head lies over the hair below. The fall turns monotonically with
    // the root's lateral angle, so no bundle spans the head.
    let height = root.y / 11.6;
    let layer = height.clamp(0.0, 1.0);
    let lateral = root.x.clamp(-1.0, 1.0).asin().to_degrees();
    let combed = 180.0 - 115.0 * smoothstep(0.0, 62.0, lateral.abs());
    let fall = lateral.signum() * azimuth_of(root).abs().max(combed);
    let side = azimuth_elevation(fall, -38.0 - 6.0 * height);
    // Forward over the forehead, spread a little wider than the roots.
    let front = azimuth_elevation(lateral * 1.1, 17.0);
    let target = nlerp(side, front, fringe);
    let end = shell(target, 1.6 + 1.0 * layer);
    let inward = -Vec3::new(end.x, 0.0, end.z).normalize_or_zero();
    // The bob's ends turn under a little; the bangs fall to the cut.
    let tucked = end + Vec3::new(0.0, -3.3, 0.0) + inward * 0.9;
    // The hair from the hairline, under the rest, stops a little higher so
    // that the bangs' outer hair covers it down to the cut.
    let cut_y = BANGS_CUT_Y + 0.8 * (1.0 - layer);
    let cut = Vec3::new(end.x, cut_y.min(end.y - 0.3), end.z) - inward * 0.2;
    vec![
        shell(root, ROOT_LIFT),
        shell(nlerp(root, target, 0.35), 1.0),
        shell(nlerp(root, target, 0.7), 1.6),
        end,
        tucked.lerp(cut, fringe),
    ]
}

fn ponytail_layers(root: Vec3, uv: Vec2) -> Vec<Vec3> {
    let tie = PONYTAIL_TIE;
    let tie_direction = tie.centre.normalize();
    // Each root keeps its place in the gathered hair: left to right across,
    // the front's roots (which come over the crown) on top and outside, the
    // nape's underneath.
    let disc = square_to_disc(Vec2::new(2.0 * uv.x / SCALP_U_MAX - 1.0, 1.0 - 2.0 * uv.y));
    // The tail's round cross-section where it runs along `direction` (in
    // the y-z plane): across is x, "up" turns with the tail.
    let section = |direction: Vec3, radius: f32| {
        let up = Vec3::new(0.0, -direction.z, direction.y).normalize();
        (Vec3::X * disc.x + up * disc.y) * radius
    };
    let along = |distance: f32, drop: f32| {
        tie.centre + tie.axis.normalize() * distance + Vec3::new(0.0, -drop, 0.0)
    };
    let falling = Vec3::new(0.0, -1.0, -0.15).normalize();
    // Combed flat over the scalp toward the tie: the front's roots travel
    // some 130 degrees round the head, so the layers follow it closely
    // enough that the curve through them never cuts into it.
    let mut layers = vec![shell(root, ROOT_LIFT)];
    for (t, offset) in [(0.3, 0.6), (0.6, 0.75), (0.85, 1.05)] {
        layers.push(shell(slerp(root, tie_direction, t), offset));
    }
    layers.extend([
        // Tight in the tie, then fanning out as it falls, tips a little closer.
        tie.centre + section(tie.axis, tie.radius * 0.75),
        along(2.6, 1.2) + section(Vec3::new(0.0, -0.55, -0.83), 1.7),
        along(4.5, 7.5) + section(falling, 2.5),
        along(5.0, 22.0) + section(falling, 1.9),
    ]);
    layers
}

/// The unit direction a fraction `t` of the way from `a` to `b` along the
/// great circle (by angle, unlike [`nlerp`]).
fn slerp(a: Vec3, b: Vec3, t: f32) -> Vec3 {
    let (a, b) = (a.normalize(), b.normalize());
    let angle = a.dot(b).clamp(-1.0, 1.0).acos();
    if angle < 1e-4 {
        return a;
    }
    ((a * ((1.0 - t) * angle).sin() + b * (t * angle).sin()) / angle.sin()).normalize()
}

fn volume_layers(root: Vec3, _uv: Vec2) -> Vec<Vec3> {
    let sag = |d: Vec3, amount: f32| (d - Vec3::Y * amount).normalize();
    vec![
        shell(root, ROOT_LIFT),
        shell(sag(root, 0.05), 3.0),
        shell(sag(root, 0.15), 6.5),
        shell(sag(root, 0.3), 9.5),
    ]
}

/// The afro's sphere: hair grows straight out from this centre (behind and
/// above the head's) to this radius, so the silhouette is round and the
/// face stays clear below the brow.
const AFRO_CENTRE: Vec3 = Vec3::new(0.0, 3.0, -3.0);
const AFRO_RADIUS: f32 = 17.0;

fn afro_layers(root: Vec3, _uv: Vec2) -> Vec<Vec3> {
    let start = shell(root, ROOT_LIFT);
    let outward = (start - AFRO_CENTRE).normalize();
    let from_centre = start.distance(AFRO_CENTRE);
    // Lifted off the scalp along its normal first, then radial from the centre.
    let lifted = shell(root, 1.5);
    let at = |t: f32| AFRO_CENTRE + outward * (from_centre + t * (AFRO_RADIUS - from_centre));
    vec![start, lifted.lerp(at(0.15), 0.5), at(0.4), at(0.7), at(1.0)]
}

/// How a style sets the w of a column's points.
type WRule = fn(&[Vec3]) -> Vec<f32>;

fn build(name: &str, grid: ScalpGrid, layers_of: fn(Vec3, Vec2) -> Vec<Vec3>) -> HairMesh {
    build_with_w(name, grid, layers_of, chord_length_w)
}

fn build_with_w(
    name: &str,
    grid: ScalpGrid,
    layers_of: fn(Vec3, Vec2) -> Vec<Vec3>,
    w_of: WRule,
) -> HairMesh {
    let mut uv = Vec::new();
    let mut columns = Vec::new();
    for row in 0..grid.betas.len() {
        for column in 0..grid.columns() {
            let (direction, root_uv) = grid.root(column, row);
            uv.push(root_uv);
            let mut points = layers_of(direction, root_uv);
            fit_outside_head(&mut points, w_of);
            columns.push(points);
        }
    }
    let mut faces = Vec::new();
    let columns_u32 = grid.columns() as u32;
    for row in 0..grid.betas.len() as u32 - 1 {
        for column in 0..columns_u32 - 1 {
            if grid.part == Some(column as usize + 1) || grid.cross_part == Some(row as usize + 1) {
                continue;
            }
            let at = |c: u32, r: u32| r * columns_u32 + c;
            faces.push([
                at(column, row),
                at(column + 1, row),
                at(column + 1, row + 1),
                at(column, row + 1),
            ]);
        }
    }
    let layer_count = columns[0].len();
    let mut layers: Vec<Layer> = (0..layer_count)
        .map(|_| Layer {
            positions: Vec::new(),
            w: Vec::new(),
        })
        .collect();
    for points in &columns {
        for ((layer, point), w) in layers.iter_mut().zip(points).zip(w_of(points)) {
            layer.positions.push(*point);
            layer.w.push(w);
        }
    }
    let mut mesh = HairMesh {
        name: name.to_string(),
        faces,
        uv,
        layers,
        ties: Vec::new(),
    };
    fit_bundles_outside_head(&mut mesh);
    mesh.validate().expect("built-in hair meshes are valid");
    mesh
}

/// Pushes each column of `mesh` (a root vertex and its copies, with their
/// own w) out from the head's centre until the curve through it keeps
/// clear of the built-in head: the per-column pass of the built-in meshes,
/// for `hairmesh fit`. Bundles are not re-checked as a whole: a fitted
/// mesh's corners can fall to different sides of the head (a parting),
/// and pushing their blend out would throw the layers far from the hair.
pub fn push_columns_outside_head(mesh: &mut HairMesh) {
    let per_layer = mesh.vertices_per_layer();
    for vertex in 0..per_layer {
        let mut points: Vec<Vec3> = mesh.layers.iter().map(|l| l.positions[vertex]).collect();
        let w: Vec<f32> = mesh.layers.iter().map(|l| l.w[vertex]).collect();
        fit_outside_head_with(&mut points, &|_: &[Vec3]| w.clone());
        for (layer, p) in mesh.layers.iter_mut().zip(points) {
            layer.positions[vertex] = p;
        }
    }
}

/// Second fitting pass, over whole bundles: the blend of four corner curves
/// can dip inside the head between columns that are each outside (the head
/// is convex, the bundle's faces are flat), roots included. Samples every
/// bundle at the generator's own points and pushes the layer vertices around
/// any sample that is too close outward, until none is.
fn fit_bundles_outside_head(mesh: &mut HairMesh) {
    let (local_samples, w_samples) = (10, 48);
    for _ in 0..40 {
        let arrays = HairMeshArrays::new(mesh);
        let mut push = vec![0.0f32; mesh.vertex_count()];
        for face in &arrays.faces {
            for i in 0..=local_samples {
                for j in 0..=local_samples {
                    let local = Vec2::new(i as f32, j as f32) / local_samples as f32;
                    let weights = face_corner_weights(face, local);
                    for k in 0..=w_samples {
                        let w = k as f32 / w_samples as f32;
                        let point = evaluate_point(&arrays, face, weights, w);
                        let deficit = CLEARANCE * 0.5 - head_and_neck_distance(point.position);
                        if deficit <= 0.0 {
                            continue;
                        }
                        for (corner, weight) in face.iter().zip(weights) {
                            if *corner == NO_CORNER || weight < 0.05 {
                                continue;
                            }
                            let (span, _) = column_span(arrays.layer_count, w, |layer| {
                                arrays.point(layer, *corner)
                            });
                            for layer in [span, span + 1] {
                                let index = (layer * arrays.vertices_per_layer + corner) as usize;
                                push[index] = push[index].max(deficit + 0.05);
                            }
                        }
                    }
                }
            }
        }
        if push.iter().all(|&p| p == 0.0) {
            return;
        }
        let per_layer = mesh.vertices_per_layer();
        for (layer_index, layer) in mesh.layers.iter_mut().enumerate() {
            for (vertex, p) in layer.positions.iter_mut().enumerate() {
                *p += p.normalize() * push[layer_index * per_layer + vertex];
            }
        }
    }
}

/// w of each point of a column: its chord length from the root over the total.
fn chord_length_w(points: &[Vec3]) -> Vec<f32> {
    let total: f32 = points.windows(2).map(|p| p[0].distance(p[1])).sum();
    let mut travelled = 0.0;
    let mut w = vec![0.0];
    for pair in points.windows(2) {
        travelled += pair[0].distance(pair[1]);
        w.push(travelled / total);
    }
    *w.last_mut().expect("columns have points") = 1.0;
    w
}

/// The ponytail's w: chord length from the root to the tie, and from the
/// tie to the tip, each stretched over its own part of [0, 1] so that every
/// column reaches the tie at the same w. A strand blends its face's corner
/// columns at one w; were the tie at different w in each (the front's hair
/// travels 20 cm to it, the nape's 3 cm), the strand would be at the tie in
/// one corner and well before it in another, and pass outside the band.
fn ponytail_w(points: &[Vec3]) -> Vec<f32> {
    let (head, tail) = points.split_at(PONYTAIL_TIE_LAYER + 1);
    let to_tie = chord_length_w(head);
    let mut from_tie = vec![head[PONYTAIL_TIE_LAYER]];
    from_tie.extend_from_slice(tail);
    let after = chord_length_w(&from_tie);
    let mut w: Vec<f32> = to_tie.iter().map(|w| w * PONYTAIL_TIE_W).collect();
    w.extend(
        after[1..]
            .iter()
            .map(|w| PONYTAIL_TIE_W + w * (1.0 - PONYTAIL_TIE_W)),
    );
    w
}
/// The ponytail's tie layer and its w (about where the tie is along the
/// longest strands).
const PONYTAIL_TIE_LAYER: usize = 4;
const PONYTAIL_TIE_W: f32 = 0.45;

/// Pushes the non-root points of one column out from the head's centre until
/// the curve through them (the one the strand generator evaluates, with
/// chord-length w) keeps [`CLEARANCE`] from the head everywhere.
fn fit_outside_head(points: &mut [Vec3], w_of: WRule) {
    fit_outside_head_with(points, &w_of);
}

fn fit_outside_head_with(points: &mut [Vec3], w_of: &dyn Fn(&[Vec3]) -> Vec<f32>) {
    const SAMPLES: usize = 160;
    for _ in 0..64 {
        let w = w_of(points);
        let mut worst: Option<(u32, f32)> = None;
        for i in 0..=SAMPLES {
            let at = i as f32 / SAMPLES as f32;
            let (span, curve) = column_span(points.len() as u32, at, |k| {
                (points[k as usize], w[k as usize])
            });
            let (p, _) = catmull_rom_span(&curve, at);
            let deficit = CLEARANCE - head_and_neck_distance(p);
            if deficit > 0.0 && worst.is_none_or(|(_, d)| deficit > d) {
                worst = Some((span, deficit));
            }
        }
        let Some((span, deficit)) = worst else { return };
        for k in [span as usize, span as usize + 1] {
            if k > 0 {
                let p = points[k];
                points[k] = p + p.normalize() * (deficit + 0.05);
            }
        }
    }
}
