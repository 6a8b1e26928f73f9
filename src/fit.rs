//! Fitting a hair mesh (and a preset) to an existing groom: `hairmesh fit`.
//!
//! ```text
//!  Groom (placed, cm) ─roots─> sphere fit ─> azimuthal map ─> uv over [0, 1]²
//!                     ─cells of a uv grid that hold roots─> root layer faces (~--faces)
//!  each layer vertex l/L: the weighted mean, over the strands rooted near it,
//!                         of their points at arc length fraction l/L (the flow)
//!  residual of each strand around its own mean path ─> curl (radius, turns, exponent)
//!  regenerate (CPU reference) ─> report: closest-point error, roots, size, turning/cm
//! ```
//!
//! **Roots and uv.** A scalp is close to a dome: a least-squares sphere
//! through the roots, its axis through their centroid, and the azimuthal
//! equidistant map around that axis (angle from the axis as radius, azimuth
//! as angle) flatten it with little distortion; the map's square of the
//! larger extent is the uv square. A flat patch (a sphere too large to
//! trust) uses its best-fit plane instead.
//!
//! **Faces and density.** The uv square is cut into a G x G grid, G chosen
//! so that the cells holding roots number about `--faces`; those cells are
//! the root layer's quads, so bald patches and partings stay bare. Strands
//! are allocated by area (as always): a groom whose roots are not uniform
//! over its covered area is regenerated uniform, and the root error of the
//! report measures what that costs.
//!
//! **Layers.** Each layer vertex is a Gaussian-weighted mean (in uv, a cell
//! wide) of the groom's strands near its column, sampled at the same arc
//! length fraction l/L, with w = l/L: the hair mesh's unstyled strands
//! follow the groom's flow and its lengths. With `head`, each column is
//! pushed outside the built-in head as the built-in meshes' columns are.
//!
//! **Styling.** What is left of each strand around the mean path of its own
//! neighbourhood is read in a frame transported along that path: its
//! radius (median over strands, fitted as a w^b law) and its turns (the
//! unwrapped angle) give curl's amplitude, exponent and rotations. Strands
//! whose residual does not turn are left uncurled. The turning that is
//! still missing (kinks, flyaways) is matched with kink's amplitude, by
//! regenerating (kink stands for frizz too: both are noise over the scalp).
//!
//! **Tips: clumping and fuzz.** Both show in how the tips of strands rooted
//! close together sit ([`TipPairs`], over pairs of roots closer than a few
//! root spacings). Clumping *gathers* them: a pair in one clump ends much
//! closer than it starts. The fraction of gathered pairs falls with the
//! roots' distance as the chance that both lie in one clump does, which
//! gives the clump's width (and so the grid in the fitted uv); the ratio
//! of tip to root distance within a clump gives its thickness; the
//! percentage is matched by regenerating. Fuzz *scatters* them: with the
//! clumping set, fuzz's amplitude is matched to the median ratio of tip to
//! root distance, by regenerating. The report gives both figures for the
//! groom and for the fit.

pub mod waves;
use crate::formats::groom::{arc_lengths, resample_evenly, Groom};
use crate::generate::{generate, GeneratorInputs};
use crate::hairmesh::evaluate::{evaluate_point, face_corner_weights, HairMeshArrays};
use crate::hairmesh::{HairMesh, Layer};
use crate::preset::Preset;
use glam::{DMat4, DVec4, Vec2, Vec3};

crate::message_error!(
    /// Why a groom cannot be fitted (or the options are not valid): what
    /// about the groom or the option is wrong.
    FitError
);

/// What `hairmesh fit` is asked for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FitOptions {
    /// Layers after the root layer.
    pub layers: u32,
    /// Root layer faces to aim for; `None`: chosen from the groom
    /// ([`AUTOMATIC_FACES`] at most, fewer for small or flat grooms).
    pub faces: Option<u32>,
    /// Push each column outside the built-in head (for grooms made on it).
    pub head: bool,
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions {
            layers: 6,
            faces: None,
            // A groom from elsewhere was not made on the built-in head.
            head: false,
        }
    }
}

impl FitOptions {
    /// Refuses counts no hair mesh can have, naming the option.
    pub fn validate(&self) -> Result<(), FitError> {
        if !(2..=32).contains(&self.layers) {
            return Err(format!(
                "--layers {}: a hair mesh has 2..=32 layers after the root",
                self.layers
            )
            .into());
        }
        if let Some(faces) = self.faces.filter(|f| !(4..=20_000).contains(f)) {
            return Err(format!("--faces {faces}: aim for 4..=20000 faces").into());
        }
        Ok(())
    }
}

/// The figures `hairmesh fit` prints.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct FitReport {
    pub strands: usize,
    pub faces: usize,
    pub layers: usize,
    /// Symmetric mean closest-point distance between the groom's points and
    /// the regenerated points, over the groom's bounding box diagonal.
    pub error: f64,
    /// The same for the roots alone.
    pub root_error: f64,
    /// The groom's file size over the look's files (preset and hair mesh
    /// JSON, bytes on disk).
    pub size_ratio: f64,
    pub groom_bytes: u64,
    pub fitted_bytes: u64,
    /// Mean turning angle per cm (radians), of the groom and of the fit.
    pub groom_turning_per_cm: f64,
    pub fitted_turning_per_cm: f64,
    /// Fraction of pairs of nearby strands whose tips gather (clumping),
    /// of the groom and of the fit (see [`TipPairs`]).
    pub groom_tip_gathering: f64,
    pub fitted_tip_gathering: f64,
    /// Median ratio of tip to root distance of nearby strands (fuzz
    /// scatters tips), of the groom and of the fit.
    pub groom_tip_spread: f64,
    pub fitted_tip_spread: f64,
    /// Waves and curls: each strand's deviation from its own smoothed path
    /// ([`waves`]), of the groom and of the fit.
    pub groom_waves: waves::Waves,
    pub fitted_waves: waves::Waves,
    pub diagonal_cm: f64,
}

/// A fitted hair mesh, the preset that uses it, and the report.
pub struct Fit {
    pub mesh: HairMesh,
    pub preset: Preset,
    pub report: FitReport,
}

/// The most root layer faces an automatic fit aims for (the paper's
/// models have about 300).
pub const AUTOMATIC_FACES: u32 = 300;

/// Arc length samples per strand the fit works with.
const SAMPLES: usize = 33;

/// Steps per cm of the grid the fitted hair mesh's positions are rounded
/// to (10 µm): a hundredth of a strand's width and far below the fit's
/// error, and it halves the hair mesh file (five significant digits
/// instead of nine). Dividing the rounded count by it gives the f32
/// nearest the decimal, which JSON then writes as that decimal.
pub const POSITION_STEPS_PER_CM: f32 = 1000.0;

/// Fits `groom` (placed in Y-up centimetres); `mesh_name` is what the
/// preset's `hair_mesh` will say (the mesh file's path).
/// `groom_bytes` is the groom file's size (for the report's size ratio).
pub fn fit(
    groom: &Groom,
    options: &FitOptions,
    mesh_name: &str,
    groom_bytes: u64,
) -> Result<Fit, FitError> {
    options.validate()?;
    let strands = fittable_strands(groom)?;
    let roots: Vec<Vec3> = strands.iter().map(|s| s[0]).collect();
    let uv = root_uv(&roots)?;
    let FittedMesh {
        mut mesh,
        buckets,
        grid,
        face_of_cell,
    } = fitted_mesh(&strands, &uv, options, mesh_name)?;
    let cell = 1.0 / grid as f32;
    if options.head {
        crate::hairmesh::builtin::push_columns_outside_head(&mut mesh);
    }

    // The look: the groom's strand count and width, then curl from the residuals.
    let mut preset = Preset {
        hair_mesh: mesh_name.to_string(),
        ..Preset::default()
    };
    preset.strands.count = strands.len() as u32;
    preset.strands.segments = 32;
    preset.strands.width = median(groom_root_widths(groom))
        .unwrap_or(preset.strands.width)
        .clamp(1e-4, 1.0);
    estimate_curl(&strands, &uv, &buckets, cell, &mut preset);
    let groom_lines: Vec<&[Vec3]> = groom.strands().collect();
    let groom_waves = waves::measure(&groom_lines);
    let groom_turning = turning_per_cm(&mut groom.strands());
    // The turning the flow and curl leave out; then curl's turns set by the
    // strands' own waves where they have any (and its radius where the flow
    // showed no curl: locks that wave together leave little around it).
    match_turning(groom_turning, &mesh, &mut preset);
    curl_from_waves(&groom_waves, &strands, &mesh, &mut preset);
    match_wave_coherence(&groom_waves, &mesh, &mut preset);
    let root_area: f32 = (0..mesh.faces.len()).map(|f| mesh.face_area(f, 0)).sum();
    let pair_radius = pair_radius(root_area, strands.len());
    let flow_tips = flow_tips(&mesh, &uv, &face_of_cell, grid);
    let groom_tips = TipPairs::of_strands(&strands, &flow_tips, pair_radius);
    // The uv square's width in cm: the root layer's area over its cells'.
    let cm_per_uv = (root_area / (mesh.faces.len() as f32 * cell * cell)).sqrt() as f64;
    estimate_tips(&groom_tips, &mesh, cm_per_uv, pair_radius, &mut preset);
    preset
        .validate()
        .map_err(|e| format!("the fitted preset is not valid: {e}"))?;

    let report = measure(
        groom,
        groom_turning,
        &groom_tips,
        pair_radius,
        &strands,
        &mesh,
        &preset,
        groom_bytes,
    );
    Ok(Fit {
        mesh,
        preset,
        report,
    })
}

/// The strands a fit can use: resampled evenly, those with no length
/// left out; refused with the reason when too few are left.
fn fittable_strands(groom: &Groom) -> Result<Vec<Vec<Vec3>>, FitError> {
    let (min, max) = groom.bounds();
    let size = (max - min).length();
    if groom.strand_count() == 0 {
        return Err("the groom has no strand of two points or more: nothing to fit".into());
    }
    if size.is_nan() || size <= 1e-4 {
        return Err(format!(
            "every point of the groom is at one position ({:?}): nothing to fit",
            min.to_array()
        )
        .into());
    }
    let kept: Vec<&[Vec3]> = groom
        .strands()
        .filter(|points| points.windows(2).map(|p| p[0].distance(p[1])).sum::<f32>() > 1e-6 * size)
        .collect();
    if kept.is_empty() {
        return Err(
            "every strand of the groom has no length (its points at one position): nothing to fit"
                .into(),
        );
    }
    if kept.len() < 16 {
        return Err(format!(
            "a groom of {} strands with a length is too few to fit (16 at least)",
            kept.len()
        )
        .into());
    }
    Ok(kept
        .into_iter()
        .map(|points| resample_evenly(points, &arc_lengths(points), SAMPLES))
        .collect())
}

/// The fitted hair mesh and the grid its root layer was made on.
struct FittedMesh {
    mesh: HairMesh,
    buckets: Buckets,
    grid: u32,
    /// The face of each grid cell (row-major), `u32::MAX` where none.
    face_of_cell: Vec<u32>,
}

/// The hair mesh at the face count asked, or (automatic) at the most faces
/// up to [`AUTOMATIC_FACES`] that give a valid mesh: a small or flat groom
/// leaves cells too thin at 300 faces, so the count halves until the mesh
/// holds (and is at most an eighth of the strands).
fn fitted_mesh(
    strands: &[Vec<Vec3>],
    uv: &[Vec2],
    options: &FitOptions,
    mesh_name: &str,
) -> Result<FittedMesh, FitError> {
    let mut faces = options
        .faces
        .unwrap_or_else(|| AUTOMATIC_FACES.min(strands.len() as u32 / 8).max(4));
    loop {
        match mesh_at(strands, uv, faces, options.layers, mesh_name) {
            Ok(fitted) => return Ok(fitted),
            Err(_) if options.faces.is_none() && faces > 4 => faces = (faces / 2).max(4),
            Err(e) if options.faces.is_some() => {
                return Err(format!("the fitted hair mesh is not valid ({e}); try fewer --faces or --layers, or leave --faces out").into())
            }
            Err(e) => {
                return Err(format!("no hair mesh of 4 faces or more fits this groom ({e})").into())
            }
        }
    }
}

/// The hair mesh of about `faces` root faces and `layers` layers after the
/// root, each column the mean path of the strands around its vertex.
fn mesh_at(
    strands: &[Vec<Vec3>],
    uv: &[Vec2],
    faces: u32,
    layers: u32,
    mesh_name: &str,
) -> Result<FittedMesh, crate::hairmesh::MeshError> {
    let grid = choose_grid(uv, faces);
    let buckets = Buckets::new(uv, grid);
    let cell = 1.0 / grid as f32;
    let RootLayer {
        faces,
        vertex_uv,
        face_of_cell,
    } = root_layer(&buckets, grid);
    let layer_count = layers as usize + 1;
    let mut mesh_layers: Vec<Layer> = (0..layer_count)
        .map(|l| Layer {
            positions: Vec::with_capacity(vertex_uv.len()),
            w: vec![l as f32 / layers as f32; vertex_uv.len()],
        })
        .collect();
    for &at in &vertex_uv {
        let path = mean_path(strands, uv, &buckets, at, cell);
        for (l, layer) in mesh_layers.iter_mut().enumerate() {
            let p = layer_sample(&path, l as f32 / layers as f32, 1.0 / layers as f32);
            layer
                .positions
                .push((p * POSITION_STEPS_PER_CM).round() / POSITION_STEPS_PER_CM);
        }
    }
    let mesh = HairMesh::new(mesh_name.to_string(), faces, vertex_uv, mesh_layers)?;
    Ok(FittedMesh {
        mesh,
        buckets,
        grid,
        face_of_cell,
    })
}

/// The root layer in the groom's uv: a face for every occupied grid cell,
/// a vertex for every corner of one.
struct RootLayer {
    faces: Vec<[u32; 4]>,
    vertex_uv: Vec<Vec2>,
    /// The face of each cell (row-major), `u32::MAX` where none.
    face_of_cell: Vec<u32>,
}

fn root_layer(buckets: &Buckets, grid: u32) -> RootLayer {
    let cell = 1.0 / grid as f32;
    let mut vertex_of = vec![u32::MAX; ((grid + 1) * (grid + 1)) as usize];
    let mut face_of_cell = vec![u32::MAX; (grid * grid) as usize];
    let mut vertex_uv = Vec::new();
    let mut faces = Vec::new();
    for row in 0..grid {
        for column in 0..grid {
            if buckets.cell(column, row).is_empty() {
                continue;
            }
            let mut corner = |c: u32, r: u32| {
                let index = (r * (grid + 1) + c) as usize;
                if vertex_of[index] == u32::MAX {
                    vertex_of[index] = vertex_uv.len() as u32;
                    vertex_uv.push(Vec2::new(c as f32, r as f32) * cell);
                }
                vertex_of[index]
            };
            let face = [
                corner(column, row),
                corner(column + 1, row),
                corner(column + 1, row + 1),
                corner(column, row + 1),
            ];
            face_of_cell[(row * grid + column) as usize] = faces.len() as u32;
            faces.push(face);
        }
    }
    RootLayer {
        faces,
        vertex_uv,
        face_of_cell,
    }
}

/// A point of an evenly sampled path at fraction `t` of its length.
fn sample(path: &[Vec3], t: f32) -> Vec3 {
    let x = t.clamp(0.0, 1.0) * (path.len() - 1) as f32;
    let i = (x.floor() as usize).min(path.len() - 2);
    path[i].lerp(path[i + 1], x - i as f32)
}

/// A layer's point of `path` at `t`, `spacing` (in t) from its neighbours:
/// the path under a tent filter as wide as the spacing on each side, so
/// that waves the layers are too far apart to carry (shorter than two
/// spacings) are left out of the hair mesh, to curl, instead of aliasing
/// into longer ones. The window narrows to nothing at the root and tip,
/// which stay exact.
fn layer_sample(path: &[Vec3], t: f32, spacing: f32) -> Vec3 {
    const TAPS: i32 = 8;
    let half = spacing.min(t).min(1.0 - t);
    if half <= 0.0 {
        return sample(path, t);
    }
    let (mut sum, mut total) = (Vec3::ZERO, 0.0);
    for k in -TAPS..=TAPS {
        let u = k as f32 / TAPS as f32;
        let weight = 1.0 - u.abs();
        sum += sample(path, t + u * half) * weight;
        total += weight;
    }
    sum / total
}

fn median(mut values: Vec<f32>) -> Option<f32> {
    values.retain(|v| v.is_finite());
    if values.is_empty() {
        return None;
    }
    values.sort_by(f32::total_cmp);
    Some(values[values.len() / 2])
}

fn groom_root_widths(groom: &Groom) -> Vec<f32> {
    let Some(widths) = &groom.widths else {
        return Vec::new();
    };
    groom
        .strand_ranges()
        .map(|range| widths[range.start])
        .collect()
}

/// The roots' uv (see the module docs).
fn root_uv(roots: &[Vec3]) -> Result<Vec<Vec2>, FitError> {
    let n = roots.len() as f64;
    let centroid = roots
        .iter()
        .fold(glam::DVec3::ZERO, |a, p| a + p.as_dvec3())
        / n;
    let spread = (roots
        .iter()
        .map(|p| (p.as_dvec3() - centroid).length_squared())
        .sum::<f64>()
        / n)
        .sqrt();
    // Sphere |p - c|² = r²: linear in (c, r² - |c|²).
    let mut normal = DMat4::ZERO;
    let mut rhs = DVec4::ZERO;
    for p in roots {
        let q = (p.as_dvec3() - centroid) / spread;
        let row = DVec4::new(2.0 * q.x, 2.0 * q.y, 2.0 * q.z, 1.0);
        let target = q.length_squared();
        normal += DMat4::from_cols(row * row.x, row * row.y, row * row.z, row * row.w);
        rhs += row * target;
    }
    let solution = (normal.determinant().abs() > 1e-9).then(|| normal.inverse() * rhs);
    let projected: Vec<Vec2> = match solution {
        Some(s) if s.truncate().length() < 20.0 => {
            let centre = centroid + s.truncate() * spread;
            let axis = (centroid - centre).normalize_or(glam::DVec3::Y);
            let e1 = axis.any_orthonormal_vector();
            let e2 = axis.cross(e1);
            roots
                .iter()
                .map(|p| {
                    let d = (p.as_dvec3() - centre).normalize_or(axis);
                    let theta = d.dot(axis).clamp(-1.0, 1.0).acos();
                    let phi = d.dot(e2).atan2(d.dot(e1));
                    Vec2::new((theta * phi.cos()) as f32, (theta * phi.sin()) as f32)
                })
                .collect()
        }
        _ => {
            // A flat patch: its plane, from the two largest principal directions.
            let mut covariance = glam::DMat3::ZERO;
            for p in roots {
                let q = p.as_dvec3() - centroid;
                covariance += glam::DMat3::from_cols(q * q.x, q * q.y, q * q.z);
            }
            let e1 = power_iteration(covariance, largest_column(covariance));
            let deflated = covariance
                - glam::DMat3::from_cols(e1 * e1.x, e1 * e1.y, e1 * e1.z)
                    * (covariance * e1).dot(e1);
            // Started from the deflated matrix's own largest column: a start
            // orthogonal to the second direction (as any fixed vector can be,
            // for a square patch with two equal variances) would never reach it.
            let start = largest_column(deflated);
            let e2 = power_iteration(
                deflated,
                if start.length_squared() > 0.0 {
                    start
                } else {
                    e1.any_orthonormal_vector()
                },
            );
            roots
                .iter()
                .map(|p| {
                    let q = p.as_dvec3() - centroid;
                    Vec2::new(q.dot(e1) as f32, q.dot(e2) as f32)
                })
                .collect()
        }
    };
    let (min, max) = projected.iter().fold(
        (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    );
    let extent = (max - min).max_element();
    if !(extent.is_finite() && extent > 0.0) {
        return Err("the groom's roots are all at one point: there is no scalp to fit".into());
    }
    // A margin so that no root sits on the square's edge.
    let scale = 0.98 / extent;
    let offset = (Vec2::ONE - (max - min) * scale) * 0.5;
    Ok(projected
        .iter()
        .map(|p| (*p - min) * scale + offset)
        .collect())
}

/// The column of `m` of largest length (a start for power iteration that
/// is not orthogonal to `m`'s leading eigenvector).
fn largest_column(m: glam::DMat3) -> glam::DVec3 {
    [m.x_axis, m.y_axis, m.z_axis]
        .into_iter()
        .max_by(|a, b| a.length_squared().total_cmp(&b.length_squared()))
        .unwrap_or(glam::DVec3::X)
}

fn power_iteration(m: glam::DMat3, start: glam::DVec3) -> glam::DVec3 {
    let mut v = start.normalize_or(glam::DVec3::X);
    for _ in 0..64 {
        v = (m * v).normalize_or(v);
    }
    v
}

/// The grid size whose occupied cells number closest to `faces`.
fn choose_grid(uv: &[Vec2], faces: u32) -> u32 {
    let mut best = (u32::MAX, 4u32);
    for grid in 2..=160u32 {
        let mut occupied = vec![false; (grid * grid) as usize];
        for p in uv {
            let c = ((p.x * grid as f32) as u32).min(grid - 1);
            let r = ((p.y * grid as f32) as u32).min(grid - 1);
            occupied[(r * grid + c) as usize] = true;
        }
        let count = occupied.iter().filter(|&&o| o).count() as u32;
        let distance = count.abs_diff(faces);
        if distance < best.0 {
            best = (distance, grid);
        }
        if count > faces * 2 {
            break;
        }
    }
    best.1
}

/// Strand indices by uv grid cell.
struct Buckets {
    grid: u32,
    cells: Vec<Vec<u32>>,
}

impl Buckets {
    fn new(uv: &[Vec2], grid: u32) -> Self {
        let mut cells = vec![Vec::new(); (grid * grid) as usize];
        for (i, p) in uv.iter().enumerate() {
            let c = ((p.x * grid as f32) as u32).min(grid - 1);
            let r = ((p.y * grid as f32) as u32).min(grid - 1);
            cells[(r * grid + c) as usize].push(i as u32);
        }
        Buckets { grid, cells }
    }

    fn cell(&self, column: u32, row: u32) -> &[u32] {
        &self.cells[(row * self.grid + column) as usize]
    }

    /// Strands rooted within `radius` cells of `at` (in uv).
    fn near(&self, at: Vec2, radius: i32) -> impl Iterator<Item = u32> + '_ {
        let g = self.grid as i32;
        let c0 = (at.x * g as f32).floor() as i32;
        let r0 = (at.y * g as f32).floor() as i32;
        (r0 - radius..=r0 + radius)
            .flat_map(move |r| (c0 - radius..=c0 + radius).map(move |c| (c, r)))
            .filter(move |&(c, r)| c >= 0 && r >= 0 && c < g && r < g)
            .flat_map(move |(c, r)| self.cell(c as u32, r as u32).iter().copied())
    }
}

/// The Gaussian-weighted mean of the strands rooted near `at` (in uv, a
/// kernel `cell` wide), sample by sample.
fn mean_path(
    strands: &[Vec<Vec3>],
    uv: &[Vec2],
    buckets: &Buckets,
    at: Vec2,
    cell: f32,
) -> Vec<Vec3> {
    for (radius, width) in [(1, 1.0f32), (2, 2.0), (4, 4.0), (buckets.grid as i32, 1e3)] {
        let h = cell * width;
        let mut sum = vec![Vec3::ZERO; SAMPLES];
        let mut total = 0.0f32;
        for i in buckets.near(at, radius) {
            let d = uv[i as usize].distance(at) / h;
            let weight = (-d * d).exp();
            if weight < 1e-6 {
                continue;
            }
            for (s, p) in sum.iter_mut().zip(&strands[i as usize]) {
                *s += *p * weight;
            }
            total += weight;
        }
        if total > 1e-3 {
            return sum.into_iter().map(|s| s / total).collect();
        }
    }
    strands[0].clone()
}

/// Curl from the strands' spiral around their own neighbourhood's mean path.
fn estimate_curl(
    strands: &[Vec<Vec3>],
    uv: &[Vec2],
    buckets: &Buckets,
    cell: f32,
    preset: &mut Preset,
) {
    let step = (strands.len() / 1500).max(1);
    let mut turns = Vec::new();
    let mut radius_at = vec![Vec::new(); SAMPLES];
    for i in (0..strands.len()).step_by(step) {
        let flow = mean_path(strands, uv, buckets, uv[i], cell * 0.75);
        // A frame transported along the flow.
        let mut tangent = (flow[1] - flow[0]).normalize_or(Vec3::NEG_Y);
        let mut normal = tangent.any_orthonormal_vector();
        let mut angle = 0.0f32;
        let mut previous: Option<f32> = None;
        for k in 1..SAMPLES {
            let next_tangent = (flow[k.min(SAMPLES - 1)] - flow[k - 1]).normalize_or(tangent);
            let rotation = glam::Quat::from_rotation_arc(tangent, next_tangent);
            normal = (rotation * normal).normalize_or(normal);
            tangent = next_tangent;
            let binormal = tangent.cross(normal);
            let offset = strands[i][k] - flow[k];
            let across = offset - tangent * offset.dot(tangent);
            radius_at[k].push(across.length());
            let a = across.dot(binormal).atan2(across.dot(normal));
            if let Some(p) = previous {
                let mut d = a - p;
                d -= std::f32::consts::TAU * (d / std::f32::consts::TAU).round();
                angle += d;
            }
            previous = Some(a);
        }
        turns.push(angle.abs() / std::f32::consts::TAU);
    }
    let rotations = median(turns).unwrap_or(0.0);
    let radius: Vec<f32> = radius_at
        .into_iter()
        .map(|r| median(r).unwrap_or(0.0))
        .collect();
    let tip = radius[SAMPLES - 1];
    // Turning less than once over the strand, or a radius under a strand's
    // width or two, is not a spiral.
    if rotations < 0.75 || tip < 0.05 {
        return;
    }
    // radius(w) = a w^b: the slope of log radius over log w, past the root.
    let (mut sx, mut sy, mut sxx, mut sxy, mut n) = (0.0f32, 0.0f32, 0.0f32, 0.0f32, 0.0f32);
    for (k, &r) in radius.iter().enumerate().skip(SAMPLES / 5) {
        if r > 0.0 {
            let x = (k as f32 / (SAMPLES - 1) as f32).ln();
            let y = r.ln();
            (sx, sy, sxx, sxy, n) = (sx + x, sy + y, sxx + x * x, sxy + x * y, n + 1.0);
        }
    }
    let exponent = if n > 2.0 {
        (n * sxy - sx * sy) / (n * sxx - sx * sx)
    } else {
        1.0
    };
    preset.curl.amplitude = tip.min(10.0);
    preset.curl.amplitude_exponent = exponent.clamp(0.0, 4.0);
    preset.curl.rotations = rotations.min(100.0);
    preset.curl.distribution_exponent = 1.0;
}

/// Turning the flow and curl leave out (tighter curls than the residual
/// shows, kinks, flyaways) is given back by regenerating (2 000 strands)
/// and bisecting one knob until the strands turn as much per cm as the
/// groom's: curl's rotations (up to 3x the estimate) for curled hair, else
/// kink's amplitude (up to 2 cm).
fn match_turning(target: f64, mesh: &HairMesh, preset: &mut Preset) {
    let curled = preset.curl.amplitude > 0.0;
    let base = preset.clone();
    let with = |knob: f32| {
        let mut trial = base.clone();
        if curled {
            trial.curl.rotations = knob;
        } else {
            trial.kink.amplitude = knob;
        }
        trial
    };
    let turning_with = |knob: f32| {
        let (points, per_strand) = regenerate(mesh, &with(knob), 2000);
        turning_per_cm(&mut points.chunks(per_strand))
    };
    let (low, high) = if curled {
        (preset.curl.rotations, preset.curl.rotations * 3.0)
    } else {
        (0.0, 2.0)
    };
    if turning_with(low) >= target * 0.95 {
        return;
    }
    *preset = with(bisect(low, high, target, turning_with));
}

/// Strands regenerated for matching a knob: enough for the pair figures to
/// settle, few enough to try a dozen values.
const TRIAL_STRANDS: u32 = 4000;

/// Curl from the strands' own waves ([`waves`]), regenerating 2 000
/// strands a trial: the turns and radius whose strands deviate from their
/// smoothed paths with the groom's amplitude and wavelength. Two searches
/// (below), the look that misses least kept. False (nothing changed) for
/// waves under a millimetre or longer than two thirds of a strand.
fn curl_from_waves(
    groom: &waves::Waves,
    strands: &[Vec<Vec3>],
    mesh: &HairMesh,
    preset: &mut Preset,
) -> bool {
    let length = median(
        strands
            .iter()
            .map(|s| s.windows(2).map(|p| p[0].distance(p[1])).sum())
            .collect(),
    )
    .unwrap_or(0.0);
    let wavelength = groom.wavelength_cm as f32;
    if groom.amplitude_cm < 0.1 || !(wavelength > 0.0 && wavelength < length * 2.0 / 3.0) {
        return false;
    }
    let mut curled = preset.clone();
    if curled.curl.amplitude == 0.0 {
        curled.curl.rotations = (length / wavelength).min(100.0);
        curled.curl.amplitude_exponent = 0.3;
        curled.curl.distribution_exponent = 1.0;
        curled.curl.amplitude = curl_radius(groom, mesh, &curled);
    }
    let stepped = curl_by_steps(groom, mesh, curled.clone());
    // Close enough (a tenth in ln of wavelength and amplitude together):
    // the second search is not needed.
    *preset = if stepped.0 < 0.1 {
        stepped.1
    } else {
        let turns = helix_turns(groom.amplitude_cm as f32, wavelength, length);
        let solved = curl_by_secant(groom, mesh, &curled, turns);
        if solved.0 < stepped.0 {
            solved.1
        } else {
            stepped.1
        }
    };
    true
}

/// How far waves `w` are from the groom's: |ln| of the ratio of
/// their wavelengths plus that of their amplitudes.
fn wave_miss(groom: &waves::Waves, w: &waves::Waves) -> f64 {
    (w.wavelength_cm / groom.wavelength_cm).ln().abs()
        + (w.amplitude_cm / groom.amplitude_cm).ln().abs()
}

/// The curl radius at which `look`'s strands deviate as much as the groom's.
fn curl_radius(groom: &waves::Waves, mesh: &HairMesh, look: &Preset) -> f32 {
    let target = groom.amplitude_cm;
    bisect(0.0, 4.0 * target as f32, target, |amplitude| {
        let mut trial = look.clone();
        trial.curl.amplitude = amplitude;
        waves_of(mesh, &trial).amplitude_cm
    })
}

/// The first search, from the curl the residuals showed: rounds of
/// fixed-point steps on the turns (a wavelength is about inversely the
/// turns) and a bisection of the radius. Good where the flow's estimate is
/// near (curled hair); where it is not it can run away (longer waves need
/// a wider helix, which makes them longer still). The miss and the look.
fn curl_by_steps(groom: &waves::Waves, mesh: &HairMesh, start: Preset) -> (f64, Preset) {
    // The waves of `trial` as last measured: each round's first step reads
    // those its look was judged by (a measurement regenerates 2 000 strands).
    let mut measured = waves_of(mesh, &start);
    let mut best = (wave_miss(groom, &measured), start.clone());
    let mut trial = start;
    for _ in 0..3 {
        for step in 0..2 {
            let fitted = if step == 0 {
                measured.wavelength_cm
            } else {
                waves_of(mesh, &trial).wavelength_cm
            };
            if fitted <= 0.0 {
                break;
            }
            trial.curl.rotations =
                (trial.curl.rotations * (fitted / groom.wavelength_cm) as f32).clamp(0.5, 100.0);
        }
        trial.curl.amplitude = curl_radius(groom, mesh, &trial);
        measured = waves_of(mesh, &trial);
        let off = wave_miss(groom, &measured);
        if off < best.0 {
            best = (off, trial.clone());
        }
    }
    best
}

/// The second search: the turns solved for with the radius matched at
/// each, from `turns` (the helix that measures as the groom's,
/// [`helix_turns`]), by secant steps of ln(wavelength) against ln(turns).
/// The miss and the look.
fn curl_by_secant(
    groom: &waves::Waves,
    mesh: &HairMesh,
    start: &Preset,
    turns: f32,
) -> (f64, Preset) {
    let at_turns = |rotations: f32| {
        let mut look = start.clone();
        look.curl.rotations = rotations;
        look.curl.amplitude = curl_radius(groom, mesh, &look);
        let waves = waves_of(mesh, &look);
        (look, waves)
    };
    let miss = |w: &waves::Waves| wave_miss(groom, w);
    let mut previous = at_turns(turns);
    let mut best = (miss(&previous.1), previous.0.clone());
    let mut rotations =
        (turns * (previous.1.wavelength_cm / groom.wavelength_cm) as f32).clamp(0.5, 100.0);
    for _ in 0..4 {
        let current = at_turns(rotations);
        if miss(&current.1) < best.0 {
            best = (miss(&current.1), current.0.clone());
        }
        let (w0, w1) = (previous.1.wavelength_cm, current.1.wavelength_cm);
        let (r0, r1) = (
            f64::from(previous.0.curl.rotations),
            f64::from(current.0.curl.rotations),
        );
        if w1 <= 0.0 || (w1 / groom.wavelength_cm).ln().abs() < 0.03 {
            break;
        }
        let slope = (w1.ln() - w0.ln()) / (r1.ln() - r0.ln());
        // A slope that is not the expected sign (noise, or a wavelength
        // that did not move) falls back to a proportional step.
        let step = if slope.is_finite() && slope < -0.2 {
            (groom.wavelength_cm.ln() - w1.ln()) / slope
        } else {
            (w1 / groom.wavelength_cm).ln()
        };
        rotations = (r1 * step.clamp(-0.7, 0.7).exp()).clamp(0.5, 100.0) as f32;
        previous = current;
    }
    best
}

/// The turns of a helix whose deviation from its moving average
/// ([`waves::SMOOTHING_CM`]) has rms `amplitude` and repeats every
/// `wavelength` cm along a strand of `length` cm: the average keeps
/// 1 - sinc(window / wavelength) of a helix's radius r, and a turn of
/// axial pitch p is sqrt(p² + (2πr)²) long along the strand.
fn helix_turns(amplitude: f32, wavelength: f32, length: f32) -> f32 {
    use std::f32::consts::{PI, TAU};
    let x = PI * waves::SMOOTHING_CM / wavelength;
    let kept = (1.0 - x.sin() / x).max(0.05);
    // A turn no wider than most of its length (else it has no pitch).
    let radius = (amplitude / kept).min(0.9 * wavelength / TAU);
    let pitch = (wavelength * wavelength - (TAU * radius).powi(2)).sqrt();
    (length / pitch).clamp(0.5, 100.0)
}

/// The waves of 2 000 strands regenerated with `preset`.
fn waves_of(mesh: &HairMesh, preset: &Preset) -> waves::Waves {
    let (points, per_strand) = regenerate(mesh, preset, 2000);
    let lines: Vec<&[Vec3]> = points.chunks(per_strand).collect();
    waves::measure(&lines)
}

/// Whether neighbours curl together is the phase noise's: its frequency
/// over uv is bisected (regenerating 2 000 strands) until neighbouring
/// strands' deviations correlate as the groom's do ([`waves`]); a low
/// frequency keeps a lock's strands in phase.
fn match_wave_coherence(groom: &waves::Waves, mesh: &HairMesh, preset: &mut Preset) {
    if preset.curl.amplitude <= 0.0 {
        return;
    }
    let base = preset.clone();
    let with = |frequency: f32| {
        let mut trial = base.clone();
        trial.curl.frequency = frequency;
        trial
    };
    // The correlation falls as the frequency grows: bisect its negative.
    let decorrelation = |frequency: f32| -waves_of(mesh, &with(frequency)).neighbour_correlation;
    let frequency = bisect(0.0, 40.0, -groom.neighbour_correlation, decorrelation);
    *preset = with(frequency);
}

/// Regenerates `preset` on `mesh` with at most `count` strands: the points
/// and the vertices per strand.
fn regenerate(mesh: &HairMesh, preset: &Preset, count: u32) -> (Vec<Vec3>, usize) {
    let mut trial = preset.clone();
    trial.strands.count = trial.strands.count.min(count);
    let inputs = GeneratorInputs::new(mesh, &trial);
    let points = generate(&inputs)
        .iter()
        .map(|v| Vec3::from(v.position))
        .collect();
    (points, inputs.vertices_per_strand())
}

/// The value in `[low, high]` where `figure(knob)` reaches `target`, for a
/// figure that grows with its knob (ten bisections); `low` or `high` where
/// the target lies outside.
fn bisect(mut low: f32, mut high: f32, target: f64, figure: impl Fn(f32) -> f64) -> f32 {
    if figure(low) >= target {
        return low;
    }
    if figure(high) <= target {
        return high;
    }
    for _ in 0..10 {
        let middle = 0.5 * (low + high);
        if figure(middle) < target {
            low = middle;
        } else {
            high = middle;
        }
    }
    0.5 * (low + high)
}

/// How the tips of strands rooted close together sit (see the module
/// docs). Pairs are those of up to 1 000 sampled strands with every strand
/// rooted within [`TipPairs::BANDS`] radii, in bands of root distance; none
/// of the figures depends on the strand density, so a regeneration with
/// fewer strands measures the same.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TipPairs {
    /// Per band, the fraction of pairs whose tips are under
    /// [`TipPairs::GATHERED`] of the flow's distance apart.
    pub gathered: [f64; BANDS],
    /// Per band, the pairs' mean root distance (cm).
    pub root_distance: [f64; BANDS],
    /// The median ratio of tip distance to the flow's of the gathered pairs
    /// of the first band (how tight a clump is, relative to its width).
    pub gathered_ratio: f64,
    /// The median ratio of tip distance to the flow's over the pairs rooted
    /// within one radius (fuzz is strand by strand: the nearest show it).
    pub spread: f64,
}

/// Bands of root distance, in pair radii: [0, 1/2), [1/2, 1), [1, 2), ...
const BANDS: usize = 5;
const BAND_EDGES: [f32; BANDS] = [0.5, 1.0, 2.0, 4.0, 8.0];

impl TipPairs {
    /// Tips under this fraction of the flow's distance apart are gathered.
    const GATHERED: f32 = 0.25;

    /// Of evenly resampled strands, with their tips on the unstyled hair of
    /// the fitted hair mesh (`flow_tips`).
    fn of_strands(strands: &[Vec<Vec3>], flow_tips: &[Vec3], radius: f32) -> Self {
        let roots: Vec<Vec3> = strands.iter().map(|s| s[0]).collect();
        let tips: Vec<Vec3> = strands.iter().map(|s| s[s.len() - 1]).collect();
        TipPairs::of(&roots, &tips, flow_tips, radius)
    }

    /// Of generated strands (`per_strand` points each), beside the same
    /// strands generated unstyled.
    fn of_generated(points: &[Vec3], unstyled: &[Vec3], per_strand: usize, radius: f32) -> Self {
        let every = |points: &[Vec3], first: usize| -> Vec<Vec3> {
            points
                .iter()
                .skip(first)
                .step_by(per_strand)
                .copied()
                .collect()
        };
        TipPairs::of(
            &every(points, 0),
            &every(points, per_strand - 1),
            &every(unstyled, per_strand - 1),
            radius,
        )
    }

    /// Pairs compare their tips' distance with their tips' distance on the
    /// unstyled hair (the flow): the flow alone gives a ratio of 1.
    fn of(roots: &[Vec3], tips: &[Vec3], flow_tips: &[Vec3], radius: f32) -> Self {
        let reach = radius * BAND_EDGES[BANDS - 1];
        let key = |p: Vec3| (p / reach).floor().as_ivec3();
        let mut cells: std::collections::HashMap<glam::IVec3, Vec<u32>> =
            std::collections::HashMap::new();
        for (i, root) in roots.iter().enumerate() {
            cells.entry(key(*root)).or_default().push(i as u32);
        }
        let mut gathered = [0usize; BANDS];
        let mut pairs = [0usize; BANDS];
        let mut root_distance = [0.0f64; BANDS];
        let mut gathered_ratios = Vec::new();
        let mut ratios = Vec::new();
        let step = roots.len().div_ceil(1000).max(1);
        for i in (0..roots.len()).step_by(step) {
            let centre = key(roots[i]);
            for dz in -1..=1 {
                for dy in -1..=1 {
                    for dx in -1..=1 {
                        let Some(near) = cells.get(&(centre + glam::IVec3::new(dx, dy, dz))) else {
                            continue;
                        };
                        for &j in near {
                            let j = j as usize;
                            let r = roots[i].distance(roots[j]);
                            if j == i || r >= reach || r <= 0.0 {
                                continue;
                            }
                            let band = BAND_EDGES.iter().position(|&e| r < e * radius).unwrap_or(0);
                            let flow = flow_tips[i].distance(flow_tips[j]).max(1e-4);
                            let ratio = tips[i].distance(tips[j]) / flow;
                            pairs[band] += 1;
                            root_distance[band] += r as f64;
                            if ratio < Self::GATHERED {
                                gathered[band] += 1;
                                if band == 0 {
                                    gathered_ratios.push(ratio);
                                }
                            }
                            if band < 2 {
                                ratios.push(ratio);
                            }
                        }
                    }
                }
            }
        }
        let fraction = |band: usize| gathered[band] as f64 / pairs[band].max(1) as f64;
        TipPairs {
            gathered: std::array::from_fn(fraction),
            root_distance: std::array::from_fn(|b| root_distance[b] / pairs[b].max(1) as f64),
            gathered_ratio: median(gathered_ratios).unwrap_or(0.0) as f64,
            spread: median(ratios).unwrap_or(0.0) as f64,
        }
    }
}

/// Where each groom strand's tip would be on the fitted hair mesh's
/// unstyled hair: its root's uv names the root face (a grid cell) and the
/// point in it.
fn flow_tips(mesh: &HairMesh, uv: &[Vec2], face_of_cell: &[u32], grid: u32) -> Vec<Vec3> {
    let arrays = HairMeshArrays::new(mesh);
    uv.iter()
        .map(|p| {
            let cell = (*p * grid as f32)
                .floor()
                .clamp(Vec2::ZERO, Vec2::splat(grid as f32 - 1.0));
            let face = face_of_cell[(cell.y as u32 * grid + cell.x as u32) as usize];
            let face = &mesh.faces[face as usize];
            let local = (*p * grid as f32 - cell).clamp(Vec2::ZERO, Vec2::ONE);
            evaluate_point(&arrays, face, face_corner_weights(face, local), 1.0).position
        })
        .collect()
}

/// `preset` with every styling operation off: the hair mesh's own strands,
/// rooted where `preset`'s are.
fn unstyled(preset: &Preset) -> Preset {
    Preset {
        hair_mesh: preset.hair_mesh.clone(),
        strands: preset.strands,
        ..Preset::default()
    }
}

/// The radius of the pairs [`TipPairs`] looks at: four root spacings of
/// `strands` over the root layer's area (cm²).
fn pair_radius(root_area: f32, strands: usize) -> f32 {
    4.0 * (root_area / strands.max(1) as f32).sqrt().max(1e-4)
}

/// Clumping and fuzz from the groom's tips (see the module docs): the
/// clump's width and thickness directly, its percentage and fuzz's
/// amplitude by regenerating.
fn estimate_tips(
    groom: &TipPairs,
    mesh: &HairMesh,
    cm_per_uv: f64,
    radius: f32,
    preset: &mut Preset,
) {
    let (flow, _) = regenerate(mesh, &unstyled(preset), TRIAL_STRANDS);
    let tips_of = |preset: &Preset| {
        let (points, per_strand) = regenerate(mesh, preset, TRIAL_STRANDS);
        TipPairs::of_generated(&points, &flow, per_strand, radius)
    };
    preset.clump.percentage = 0.0;
    let background = tips_of(preset);
    // Gathering beyond what the flow itself gives, per band.
    let excess = |band: usize| {
        ((groom.gathered[band] - background.gathered[band]) / (1.0 - background.gathered[band]))
            .max(0.0)
    };
    let near = excess(0);
    // A fitted flow is not the groom's: where the groom's converges more,
    // a few per cent of its pairs gather without any clumping (4% for a
    // plain groom of the built-in meshes), so less than 6% is not clumping.
    if near > 0.06 {
        // Two roots r apart share a square clump of width L with a chance
        // of about 1 - 4x/pi + x²/pi (x = r / L), a half at x = 0.441:
        // where the excess gathering falls to half of the nearest band's.
        let half = (1..BANDS).find(|&b| excess(b) < near * 0.5).map_or(
            groom.root_distance[BANDS - 1],
            |b| {
                let (e0, e1) = (excess(b - 1), excess(b));
                let (r0, r1) = (groom.root_distance[b - 1], groom.root_distance[b]);
                r0 + (r1 - r0) * ((e0 - near * 0.5) / (e0 - e1).max(1e-9)).clamp(0.0, 1.0)
            },
        );
        let width = (half / 0.441).clamp(radius as f64, 50.0 * radius as f64);
        preset.clump.grid = ((cm_per_uv / width).round() as u32).clamp(2, 128);
        // A clumped tip ends h a from the clump's centre, h its root's
        // distance from the centre over half the width: tips r apart in one
        // clump end about 2 a r / L apart.
        preset.clump.thickness = (groom.gathered_ratio * width * 0.5).clamp(0.0, width) as f32;
        preset.clump.exponent = 1.0;
        preset.clump.noise_amount = 0.0;
        preset.clump.variation = 0.0;
        let match_percentage = |preset: &mut Preset| {
            let base = preset.clone();
            preset.clump.percentage = bisect(0.0, 1.0, groom.gathered[0], |p| {
                let mut trial = base.clone();
                trial.clump.percentage = p;
                tips_of(&trial).gathered[0]
            });
        };
        match_percentage(preset);
        match_fuzz(groom, preset, &tips_of);
        // Fuzz scatters clumps a little: match the percentage again.
        match_percentage(preset);
    } else {
        match_fuzz(groom, preset, &tips_of);
    }
}

/// Fuzz's amplitude (up to 2 cm) matched to the groom's spread of tips.
fn match_fuzz(groom: &TipPairs, preset: &mut Preset, tips_of: &dyn Fn(&Preset) -> TipPairs) {
    let base = preset.clone();
    preset.fuzz.amplitude = bisect(0.0, 2.0, groom.spread, |amplitude| {
        let mut trial = base.clone();
        trial.fuzz.amplitude = amplitude;
        tips_of(&trial).spread
    });
}

/// Mean turning angle per cm (radians) of a set of polylines.
fn turning_per_cm(polylines: &mut dyn Iterator<Item = &[Vec3]>) -> f64 {
    let (mut angle, mut length) = (0.0f64, 0.0f64);
    for line in polylines {
        for k in 1..line.len() {
            length += line[k].distance(line[k - 1]) as f64;
            if k + 1 < line.len() {
                let (a, b) = (line[k] - line[k - 1], line[k + 1] - line[k]);
                if a.length() > 0.0 && b.length() > 0.0 {
                    angle += a.angle_between(b) as f64;
                }
            }
        }
    }
    angle / length.max(1e-9)
}

/// The report's figures: regenerates the fit on the CPU and compares.
#[allow(clippy::too_many_arguments)]
fn measure(
    groom: &Groom,
    groom_turning: f64,
    groom_tips: &TipPairs,
    pair_radius: f32,
    strands: &[Vec<Vec3>],
    mesh: &HairMesh,
    preset: &Preset,
    groom_bytes: u64,
) -> FitReport {
    let inputs = GeneratorInputs::new(mesh, preset);
    let vertices = generate(&inputs);
    let per_strand = inputs.vertices_per_strand();
    let fitted: Vec<Vec3> = vertices.iter().map(|v| Vec3::from(v.position)).collect();
    let fitted_roots: Vec<Vec3> = fitted.iter().step_by(per_strand).copied().collect();
    let groom_roots: Vec<Vec3> = strands.iter().map(|s| s[0]).collect();
    let (min, max) = groom.bounds();
    let diagonal = (max - min).length().max(1e-6) as f64;
    let error = symmetric_distance(&groom.points, &fitted) / diagonal;
    let root_error = symmetric_distance(&groom_roots, &fitted_roots) / diagonal;
    // The files as written (the CLI corrects it for an OBJ hair mesh).
    let fitted_bytes =
        (crate::hairmesh::file::to_json(mesh).len() + preset.to_json_pretty().len()) as u64;
    let (flow, _) = regenerate(mesh, &unstyled(preset), preset.strands.count);
    let fitted_tips = TipPairs::of_generated(&fitted, &flow, per_strand, pair_radius);
    let mut fitted_lines = fitted.chunks(per_strand);
    let groom_lines: Vec<&[Vec3]> = groom.strands().collect();
    let fitted_strands: Vec<&[Vec3]> = fitted.chunks(per_strand).collect();
    FitReport {
        groom_waves: waves::measure(&groom_lines),
        fitted_waves: waves::measure(&fitted_strands),
        strands: strands.len(),
        faces: mesh.faces.len(),
        layers: mesh.layer_count(),
        error,
        root_error,
        size_ratio: groom_bytes as f64 / fitted_bytes as f64,
        groom_bytes,
        fitted_bytes,
        groom_turning_per_cm: groom_turning,
        fitted_turning_per_cm: turning_per_cm(&mut fitted_lines),
        groom_tip_gathering: groom_tips.gathered[0],
        fitted_tip_gathering: fitted_tips.gathered[0],
        groom_tip_spread: groom_tips.spread,
        fitted_tip_spread: fitted_tips.spread,
        diagonal_cm: diagonal,
    }
}

/// Symmetric mean closest-point distance between two point sets (each
/// subsampled to at most 60 000 points), through a uniform grid.
fn symmetric_distance(a: &[Vec3], b: &[Vec3]) -> f64 {
    let thin = |points: &[Vec3]| -> Vec<Vec3> {
        let step = points.len().div_ceil(60_000).max(1);
        points.iter().step_by(step).copied().collect()
    };
    let (a, b) = (thin(a), thin(b));
    (mean_closest(&a, &b) + mean_closest(&b, &a)) * 0.5
}

fn mean_closest(from: &[Vec3], to: &[Vec3]) -> f64 {
    let (min, max) = to.iter().fold(
        (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    );
    let size = ((max - min).max_element() / 64.0).max(1e-4);
    let key = |p: Vec3| ((p - min) / size).floor().as_ivec3();
    let mut cells: std::collections::HashMap<glam::IVec3, Vec<Vec3>> =
        std::collections::HashMap::new();
    for p in to {
        cells.entry(key(*p)).or_default().push(*p);
    }
    let mut total = 0.0f64;
    for p in from {
        let centre = key(*p);
        let mut best = f32::INFINITY;
        let mut ring = 0i32;
        // Grow the searched shell until the nearest found is surely nearest.
        loop {
            for dz in -ring..=ring {
                for dy in -ring..=ring {
                    for dx in -ring..=ring {
                        if dx.abs().max(dy.abs()).max(dz.abs()) != ring {
                            continue;
                        }
                        if let Some(points) = cells.get(&(centre + glam::IVec3::new(dx, dy, dz))) {
                            for q in points {
                                best = best.min(p.distance_squared(*q));
                            }
                        }
                    }
                }
            }
            if best.sqrt() <= ring as f32 * size || ring > 130 {
                break;
            }
            ring += 1;
        }
        total += best.sqrt() as f64;
    }
    total / from.len().max(1) as f64
}
