//! A groom: explicit strands read from a file (cyHair `.hair` or a text USD
//! layer), to be drawn by the same renderer as generated hair.
//!
//! ```text
//!  .hair ───cyhair::read_hair────┐   (formats::read_groom picks the reader)
//!  .usd[acz] ─usd::read_usd_*───┤
//!  .tfx ────tfx::read_tfx───────├─> Groom (points, counts, widths; file units, file up axis)
//!  .data ───hairsalon::read_data┘      ─place(up, scale)─> Y-up centimetres
//!                                  ─drawable(budget)─> StrandVertex[strands x (S+1)], root widths
//! ```
//!
//! **Placement.** The renderer, the head and the camera work in Y-up
//! centimetres. USD records its up axis and units (`upAxis`,
//! `metersPerUnit`), and its strands are converted from them; cyHair records
//! neither, so a `.hair` file is taken as Y-up centimetres (what
//! `hairmesh export` writes) unless `--up z` or `--scale` say otherwise.
//! Z-up is turned to Y-up by a rotation of -90° about X ((x, y, z) ->
//! (x, z, -y)), which keeps the handedness.
//!
//! **Drawing.** The renderer draws every strand with one vertex count: a
//! groom whose strands all have `S + 1` points is drawn from its points as
//! they are; otherwise each strand is resampled at `S + 1` points evenly
//! spaced along its length (S the most points of a strand, at most
//! [`MAX_DRAWN_SEGMENTS`]), which keeps a polyline exactly where it had
//! fewer points. Each strand is drawn with its root width, tapering as
//! generated hair does; its stored colours are reported, and the look's
//! shading (melanin, roughness) colours it, live in the viewer.

use crate::hash::{pcg_hash, unit_float};
use crate::layout::StrandVertex;
use glam::Vec3;

crate::message_error!(
    /// Why a groom could not be read or placed: one line saying what in the
    /// file is wrong (the readers' messages name the element and its value).
    GroomError
);

/// The largest groom file read, bytes: a 100 000-strand groom is about
/// 100 MB as `.hair` and 150 MB as `.usda`.
pub const MAX_GROOM_BYTES: u64 = 1 << 30;
/// Most segments a drawn groom strand has.
pub const MAX_DRAWN_SEGMENTS: u32 = 64;
/// Widest strand of a placed groom, cm: hair is a tenth of a millimetre;
/// a strand a metre wide is a wrong unit or a broken file.
pub const MAX_WIDTH: f32 = 100.0;
/// Largest coordinate magnitude of a placed groom, cm (100 m): past it a
/// wrong unit is far more likely than a real groom.
pub const MAX_COORDINATE: f32 = 1e4;

/// Which axis a file's "up" is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(not(target_arch = "wasm32"), derive(clap::ValueEnum))]
pub enum UpAxis {
    Y,
    Z,
}

impl UpAxis {
    pub fn name(self) -> &'static str {
        match self {
            UpAxis::Y => "Y",
            UpAxis::Z => "Z",
        }
    }
}

/// Strands as a file holds them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Groom {
    /// "cyHair", "USD", "TressFX" or "USC-HairSalon".
    pub format: &'static str,
    /// Every strand's points, root first, strand after strand.
    pub points: Vec<Vec3>,
    /// Points of each strand (each at least 2).
    pub counts: Vec<u32>,
    /// Width (diameter) of every point, in the file's units; `None` where
    /// the file gives none (the look's width is drawn).
    pub widths: Option<Vec<f32>>,
    /// The up axis the file records (`None`: the format records none).
    pub up_axis: Option<UpAxis>,
    /// Metres per file unit, where the file records it.
    pub meters_per_unit: Option<f64>,
    /// Metres per unit assumed where the file records none (`None`:
    /// centimetres; a dataset's files are in metres).
    pub assumed_meters_per_unit: Option<f64>,
    /// What was read but not used, or worked around (one line each).
    pub notes: Vec<String>,
}

/// How a groom was placed in Y-up centimetres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GroomPlacement {
    pub up_axis: UpAxis,
    /// Whether the up axis came from the file (else assumed or `--up`).
    pub up_from_file: bool,
    /// Whether `--up` gave it.
    pub up_given: bool,
    pub cm_per_unit: f32,
    /// Where the scale came from: "the file", "--scale", "assumed".
    pub scale_source: &'static str,
}

impl Groom {
    /// A groom from parsed arrays: checks that the counts add up and every
    /// point is finite, and drops strands of a single point (nothing to
    /// draw) with a note.
    pub fn new(
        format: &'static str,
        points: Vec<Vec3>,
        counts: Vec<u32>,
        widths: Option<Vec<f32>>,
    ) -> Result<Groom, GroomError> {
        let total: u64 = counts.iter().map(|&c| c as u64).sum();
        if total != points.len() as u64 {
            return Err(format!(
                "the strands' point counts add up to {total}, but there are {} points",
                points.len()
            )
            .into());
        }
        if let Some(widths) = &widths {
            if widths.len() != points.len() {
                return Err(format!("{} widths for {} points", widths.len(), points.len()).into());
            }
        }
        for (strand, range) in strand_ranges(&counts).enumerate() {
            let first = range.start;
            for k in 0..range.len() {
                let p = points[first + k];
                if !p.is_finite() {
                    return Err(format!(
                        "point {k} of strand {strand} is {:?}: every point must be finite",
                        p.to_array()
                    )
                    .into());
                }
                if let Some(w) = widths.as_ref().map(|w| w[first + k]) {
                    if !(w.is_finite() && w >= 0.0) {
                        return Err(format!(
                            "the width of point {k} of strand {strand} is {w}: widths must be finite and not negative"
                        ).into());
                    }
                }
            }
        }
        let mut groom = Groom {
            format,
            points,
            counts,
            widths,
            ..Groom::default()
        };
        let single = groom.counts.iter().filter(|&&c| c < 2).count();
        if single > 0 {
            groom.keep_strands(|count| count >= 2);
            groom.notes.push(format!(
                "{single} strand(s) of fewer than 2 points skipped (nothing to draw)"
            ));
        }
        if groom.counts.is_empty() {
            return Err(if single > 0 {
                format!("no strand of two points or more ({single} of a single point): nothing to draw or fit")
            } else {
                "no strands".to_string()
            }
            .into());
        }
        Ok(groom)
    }

    fn keep_strands(&mut self, keep: impl Fn(u32) -> bool) {
        let (mut points, mut counts) = (Vec::new(), Vec::new());
        let mut widths = self.widths.as_ref().map(|_| Vec::new());
        for (range, &count) in self.strand_ranges().zip(&self.counts) {
            if keep(count) {
                counts.push(count);
                points.extend_from_slice(&self.points[range.clone()]);
                if let (Some(out), Some(all)) = (widths.as_mut(), self.widths.as_ref()) {
                    out.extend_from_slice(&all[range]);
                }
            }
        }
        (self.points, self.counts, self.widths) = (points, counts, widths);
    }

    pub fn strand_count(&self) -> usize {
        self.counts.len()
    }

    /// Where each strand's points (and widths) are, strand after strand.
    pub fn strand_ranges(&self) -> impl Iterator<Item = std::ops::Range<usize>> + '_ {
        strand_ranges(&self.counts)
    }

    /// Each strand's points, root first.
    pub fn strands(&self) -> impl Iterator<Item = &[Vec3]> {
        self.strand_ranges().map(|range| &self.points[range])
    }

    /// Converts the groom to Y-up centimetres: `up` and `scale` (cm per
    /// file unit) override what the file records.
    pub fn place(
        &mut self,
        up: Option<UpAxis>,
        scale: Option<f32>,
    ) -> Result<GroomPlacement, GroomError> {
        let up_axis = up.or(self.up_axis).unwrap_or(UpAxis::Y);
        let (cm_per_unit, scale_source) = match (scale, self.meters_per_unit) {
            (Some(s), _) => (s, "--scale"),
            (None, Some(m)) => ((m * 100.0) as f32, "the file"),
            (None, None) => (
                self.assumed_meters_per_unit
                    .map_or(1.0, |m| (m * 100.0) as f32),
                "assumed",
            ),
        };
        if !(cm_per_unit.is_finite() && cm_per_unit > 0.0) {
            return Err(format!(
                "the scale is {cm_per_unit} cm per unit: it must be a positive number"
            )
            .into());
        }
        for p in &mut self.points {
            let q = match up_axis {
                UpAxis::Y => *p,
                UpAxis::Z => Vec3::new(p.x, p.z, -p.y),
            };
            *p = q * cm_per_unit;
        }
        if let Some(widths) = &mut self.widths {
            widths.iter_mut().for_each(|w| *w *= cm_per_unit);
        }
        if let Some(w) = self
            .widths
            .iter()
            .flatten()
            .find(|w| !(w.is_finite() && **w <= MAX_WIDTH))
        {
            return Err(format!(
                "placed at {cm_per_unit} cm per unit, a strand is {w:e} cm wide (more than {MAX_WIDTH} cm): give its units with --scale"
            )
            .into());
        }
        let (min, max) = self.bounds();
        let largest = min.abs().max(max.abs()).max_element();
        if largest > MAX_COORDINATE {
            return Err(format!(
                "placed at {cm_per_unit} cm per unit, the groom reaches {largest:e} cm from the origin (more than {MAX_COORDINATE} cm): give its units with --scale"
            ).into());
        }
        Ok(GroomPlacement {
            up_axis,
            up_from_file: up.is_none() && self.up_axis.is_some(),
            up_given: up.is_some(),
            cm_per_unit,
            scale_source,
        })
    }

    /// The box around every point.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        self.points.iter().fold(
            (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
            |(lo, hi), p| (lo.min(*p), hi.max(*p)),
        )
    }

    /// A report of the groom and its placement, for the CLI and the viewer.
    pub fn describe(&self, placement: &GroomPlacement) -> String {
        let (min, max) = self.bounds();
        let size = max - min;
        let up = if placement.up_from_file {
            format!("up axis {} (from the file)", placement.up_axis.name())
        } else if placement.up_given {
            format!("up axis {} (--up)", placement.up_axis.name())
        } else {
            format!(
                "up axis {} ({} records none; --up z turns a Z-up groom)",
                placement.up_axis.name(),
                self.format
            )
        };
        let units = match placement.scale_source {
            "assumed" => format!(
                "units assumed {} ({} records none; --scale gives cm per unit)",
                if placement.cm_per_unit == 100.0 {
                    "m"
                } else {
                    "cm"
                },
                self.format
            ),
            source => format!("{} cm per unit ({source})", placement.cm_per_unit),
        };
        format!(
            "{} groom: {} strands, {} points; {up}; {units}; {:.1} x {:.1} x {:.1} cm",
            self.format,
            self.strand_count(),
            self.points.len(),
            size.x,
            size.y,
            size.z
        )
    }

    /// The strands as the renderer draws them: `S + 1` vertices each (see
    /// the module docs), no more than `max_vertices` in all, and each
    /// strand's root width (cm; `default_width` where the file has none).
    pub fn drawable(&self, default_width: f32, max_vertices: u64) -> DrawableGroom {
        let strands = self.strand_count() as u64;
        let longest = self.counts.iter().copied().max().unwrap_or(2);
        let budget = (max_vertices / strands.max(1)).saturating_sub(1).max(1);
        let segments = (longest - 1)
            .min(MAX_DRAWN_SEGMENTS)
            .min(budget as u32)
            .max(1);
        let per_strand = segments as usize + 1;
        let mut vertices = vec![StrandVertex::default(); self.strand_count() * per_strand];
        let mut root_widths = Vec::with_capacity(self.strand_count());
        for (strand, (range, out)) in self
            .strand_ranges()
            .zip(vertices.chunks_mut(per_strand))
            .enumerate()
        {
            root_widths.push(
                self.widths
                    .as_ref()
                    .map_or(default_width, |w| w[range.start]),
            );
            let points = &self.points[range];
            let arc = arc_lengths(points);
            let length = arc[arc.len() - 1];
            let w_of = |a: f32| if length > 0.0 { a / length } else { 0.0 };
            let shade = unit_float(pcg_hash(strand as u32 ^ 0x9e37_79b9));
            if points.len() == per_strand {
                for (k, v) in out.iter_mut().enumerate() {
                    v.position = points[k].to_array();
                    v.w = w_of(arc[k]);
                    v.shade = shade;
                }
            } else {
                let even = resample_evenly(points, &arc, per_strand);
                for (k, (v, p)) in out.iter_mut().zip(even).enumerate() {
                    v.position = p.to_array();
                    v.w = k as f32 / segments as f32;
                    v.shade = shade;
                }
            }
            crate::generate::write_tangents(out);
        }
        DrawableGroom {
            vertices,
            root_widths,
            segments,
        }
    }
}

/// Where each strand's points are, for strands of `counts` points.
fn strand_ranges(counts: &[u32]) -> impl Iterator<Item = std::ops::Range<usize>> + '_ {
    counts.iter().scan(0usize, |first, &count| {
        let range = *first..*first + count as usize;
        *first = range.end;
        Some(range)
    })
}

/// The length of a polyline from its first point to each of its points.
pub fn arc_lengths(points: &[Vec3]) -> Vec<f32> {
    let mut length = 0.0f32;
    points
        .iter()
        .enumerate()
        .map(|(k, p)| {
            if k > 0 {
                length += p.distance(points[k - 1]);
            }
            length
        })
        .collect()
}

/// `n` points (n >= 2) evenly spaced along a polyline of at least 2 points
/// whose [`arc_lengths`] are `arc`, walking it once.
pub fn resample_evenly(points: &[Vec3], arc: &[f32], n: usize) -> Vec<Vec3> {
    let length = arc[arc.len() - 1];
    let mut segment = 0usize;
    (0..n)
        .map(|k| {
            let target = length * k as f32 / (n - 1) as f32;
            while segment + 2 < points.len() && arc[segment + 1] < target {
                segment += 1;
            }
            let span = arc[segment + 1] - arc[segment];
            let t = if span > 0.0 {
                ((target - arc[segment]) / span).clamp(0.0, 1.0)
            } else {
                0.0
            };
            points[segment].lerp(points[segment + 1], t)
        })
        .collect()
}

/// A groom as the renderer draws it.
pub struct DrawableGroom {
    /// `segments + 1` vertices per strand, strand after strand.
    pub vertices: Vec<StrandVertex>,
    /// Each strand's width at the root, cm.
    pub root_widths: Vec<f32>,
    pub segments: u32,
}

/// A hair mesh drawn as a groom of lines, for pictures of the mesh itself
/// (`hairmesh mesh NAME --out mesh.png`): each root vertex's column as the
/// hair mesh interpolates it (16 points from root to tip), and every edge
/// of every layer once, all `width` cm wide.
pub fn hair_mesh_wireframe(
    mesh: &crate::hairmesh::HairMesh,
    width: f32,
) -> Result<Groom, GroomError> {
    use crate::hairmesh::evaluate::{evaluate_point, HairMeshArrays};
    const COLUMN_POINTS: usize = 16;
    let arrays = HairMeshArrays::new(mesh);
    let (mut points, mut counts) = (Vec::new(), Vec::new());
    for vertex in 0..mesh.vertices_per_layer() as u32 {
        let face = [
            vertex,
            crate::hairmesh::NO_CORNER,
            crate::hairmesh::NO_CORNER,
            crate::hairmesh::NO_CORNER,
        ];
        for k in 0..COLUMN_POINTS {
            let w = k as f32 / (COLUMN_POINTS - 1) as f32;
            points.push(evaluate_point(&arrays, &face, [1.0, 0.0, 0.0, 0.0], w).position);
        }
        counts.push(COLUMN_POINTS as u32);
    }
    let mut edges = std::collections::BTreeSet::new();
    for face in &mesh.faces {
        let corners = crate::hairmesh::face_corners(face);
        for (i, &a) in corners.iter().enumerate() {
            let b = corners[(i + 1) % corners.len()];
            edges.insert((a.min(b), a.max(b)));
        }
    }
    for layer in &mesh.layers {
        for &(a, b) in &edges {
            points.extend([layer.positions[a as usize], layer.positions[b as usize]]);
            counts.push(2);
        }
    }
    let widths = Some(vec![width; points.len()]);
    Groom::new("hair mesh", points, counts, widths)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_strands() -> Groom {
        let points = vec![
            Vec3::ZERO,
            Vec3::new(0.0, -1.0, 0.0),
            Vec3::new(0.0, -3.0, 0.0),
            Vec3::X,
            Vec3::new(1.0, -4.0, 0.0),
        ];
        Groom::new("test", points, vec![3, 2], Some(vec![0.1; 5])).unwrap()
    }

    #[test]
    fn counts_that_do_not_add_up_and_nan_points_are_refused() {
        let e = Groom::new("t", vec![Vec3::ZERO; 5], vec![3, 3], None).unwrap_err();
        assert!(e.contains("add up to 6, but there are 5 points"), "{e}");
        let mut points = vec![Vec3::ZERO; 4];
        points[3].y = f32::NAN;
        let e = Groom::new("t", points, vec![2, 2], None).unwrap_err();
        assert!(e.contains("point 1 of strand 1"), "{e}");
        let e = Groom::new("t", vec![Vec3::ZERO; 1], vec![1], None).unwrap_err();
        assert!(
            e.contains("no strand of two points or more (1 of a single point)"),
            "{e}"
        );
    }

    #[test]
    fn z_up_turns_to_y_up_and_scale_applies_to_points_and_widths() {
        let mut groom = two_strands();
        groom.meters_per_unit = Some(0.1);
        let placement = groom.place(Some(UpAxis::Z), None).unwrap();
        assert_eq!(placement.cm_per_unit, 10.0);
        assert_eq!(groom.points[1], Vec3::new(0.0, 0.0, 10.0));
        assert_eq!(groom.widths.as_ref().unwrap()[0], 1.0);
        let mut far = two_strands();
        let e = far.place(None, Some(1e5)).unwrap_err();
        assert!(e.contains("--scale"), "{e}");
    }

    #[test]
    fn strands_are_resampled_evenly_along_their_length() {
        let drawable = two_strands().drawable(0.01, u64::MAX);
        assert_eq!(drawable.segments, 2);
        // The second strand (2 points, length 4) gets a midpoint.
        let mid = Vec3::from(drawable.vertices[4].position);
        assert!((mid - Vec3::new(1.0, -2.0, 0.0)).length() < 1e-6);
        // The first keeps its points; w follows its length.
        assert_eq!(drawable.vertices[1].position, [0.0, -1.0, 0.0]);
        assert!((drawable.vertices[1].w - 1.0 / 3.0).abs() < 1e-6);
        assert_eq!(drawable.root_widths, vec![0.1, 0.1]);
        // A budget of 4 vertices for 2 strands leaves one segment each.
        assert_eq!(two_strands().drawable(0.01, 4).segments, 1);
    }
}
