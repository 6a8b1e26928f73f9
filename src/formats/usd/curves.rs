//! `BasisCurves` evaluated: the curve bases (bezier, B-spline,
//! Catmull-Rom), their wraps as Hydra expands them, widths in every
//! interpolation, and the points of each curve at [`SAMPLES_PER_SEGMENT`]
//! samples per cubic segment (on the curve itself: a B-spline does not pass
//! through its control points).

use super::super::groom::GroomError;
use super::stage::{Prim, Reading};
use super::value::Value;
use glam::{DMat4, DVec3};

/// Points evaluated on each segment of a cubic curve.
pub const SAMPLES_PER_SEGMENT: usize = 4;

/// Basis matrices' weights at `t` for a cubic segment.
fn cubic_weights(basis: &str, t: f64) -> [f64; 4] {
    let (t2, t3) = (t * t, t * t * t);
    let s = 1.0 - t;
    match basis {
        "bezier" => [s * s * s, 3.0 * t * s * s, 3.0 * t2 * s, t3],
        "bspline" => [
            s * s * s / 6.0,
            (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0,
            (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) / 6.0,
            t3 / 6.0,
        ],
        _ => [
            0.5 * (-t3 + 2.0 * t2 - t),
            0.5 * (3.0 * t3 - 5.0 * t2 + 2.0),
            0.5 * (-3.0 * t3 + 4.0 * t2 + t),
            0.5 * (t3 - t2),
        ],
    }
}

/// How one curve's control points make its segments, as Hydra expands
/// them: pinned B-splines repeat each end point twice, pinned Catmull-Rom
/// curves once (so they start and end on their end points); periodic curves
/// wrap around. Segment s uses `expanded[s * vstep ..][..4]` (cubic) or
/// `[s..s + 2]` (linear).
struct CurveLayout {
    expanded: Vec<usize>,
    step: usize,
    width: usize,
    segments: usize,
    /// Varying values authored for the curve (USD's count: a pinned
    /// curve's are a nonperiodic curve's).
    varying_authored: usize,
    /// Varying values the expansion adds before the first authored one.
    pad: usize,
    periodic: bool,
}

impl CurveLayout {
    fn new(n: usize, cubic: bool, basis: &str, wrap: &str) -> Result<Self, &'static str> {
        let periodic = wrap == "periodic";
        let (step, width) = match (cubic, basis) {
            (false, _) => (1, 2),
            (true, "bezier") => (3, 4),
            (true, _) => (1, 4),
        };
        let pad = match (cubic, basis, wrap) {
            (true, "bspline", "pinned") => 2,
            (true, "catmullRom", "pinned") => 1,
            _ => 0,
        };
        if n < 2 || (cubic && periodic && n < 3) {
            return Err("too few points");
        }
        let mut expanded: Vec<usize> = Vec::with_capacity(n + 4);
        expanded.extend(std::iter::repeat_n(0, pad));
        expanded.extend(0..n);
        expanded.extend(std::iter::repeat_n(n - 1, pad));
        if periodic {
            if cubic && basis == "bezier" && !n.is_multiple_of(3) {
                return Err("periodic bezier needs a multiple of 3");
            }
            expanded.extend((0..width - step).map(|i| i % n));
        }
        let len = expanded.len();
        if len < width || !(len - width).is_multiple_of(step) {
            return Err(if basis == "bezier" && cubic {
                "bezier needs 4 + 3k points"
            } else {
                "too few points"
            });
        }
        let segments = (len - width) / step + 1;
        // A pinned cubic curve of 2 or 3 points has fewer segments than its
        // padding: no varying values (widths that need them are refused).
        let varying_authored = if periodic {
            segments
        } else {
            (segments + 1).saturating_sub(2 * pad)
        };
        Ok(CurveLayout {
            expanded,
            step,
            width,
            segments,
            varying_authored,
            pad,
            periodic,
        })
    }

    /// The curve's own indices of segment `segment`'s control points.
    fn control_points(&self, segment: usize) -> &[usize] {
        &self.expanded[segment * self.step..segment * self.step + self.width]
    }

    /// The authored varying value at the end `j` of the expanded segments.
    fn varying_index(&self, j: usize) -> usize {
        if self.periodic {
            j % self.varying_authored
        } else {
            j.saturating_sub(self.pad)
                .min(self.varying_authored.saturating_sub(1))
        }
    }
}

/// Evaluates one `BasisCurves` prim into `reading`.
pub(super) fn curves(
    prim: &Prim,
    transform: DMat4,
    reading: &mut Reading,
) -> Result<(), GroomError> {
    let path = &prim.path;
    let kind = curve_token(prim, "type", "cubic", &["linear", "cubic"])?;
    let basis = curve_token(
        prim,
        "basis",
        "bezier",
        &["bezier", "bspline", "catmullRom"],
    )?;
    let wrap = curve_token(
        prim,
        "wrap",
        "nonperiodic",
        &["nonperiodic", "periodic", "pinned"],
    )?;
    let counts = curve_counts(prim)?;
    let points = curve_points(prim)?;
    let total: usize = counts.iter().sum();
    if total != points.len() {
        return Err(format!(
            "{path}: curveVertexCounts add up to {total}, but there are {} points",
            points.len()
        )
        .into());
    }
    if let Some(k) = points.iter().position(|p| !p.is_finite()) {
        return Err(format!(
            "{path}: point {k} is {:?}: every point must be finite",
            points[k].to_array()
        )
        .into());
    }
    let cubic = kind == "cubic";
    let layouts: Vec<CurveLayout> = counts
        .iter()
        .map(|&n| {
            CurveLayout::new(n, cubic, &basis, &wrap).map_err(|need| {
                format!("{path}: a {kind} {basis} {wrap} curve of {n} points: {need}")
            })
        })
        .collect::<Result<_, _>>()?;
    let widths = curve_widths(prim, &counts, &layouts)?;
    if let (Some((values, interpolation)), Some(attribute)) = (&widths, prim.attribute("widths")) {
        if attribute.interpolation.is_none() && interpolation != "vertex" {
            reading.notes.push(format!(
                "{path}: widths has {} values and no interpolation: read as {interpolation} (USD's default, vertex, needs {total})",
                values.len()
            ));
        }
    }
    let evaluation = Evaluation {
        cubic,
        basis: &basis,
        widths: widths.as_ref(),
        // A uniform scale of the transform scales widths too.
        width_scale: transform.transform_vector3(DVec3::X).length(),
        transform,
    };
    let (mut first, mut first_varying) = (0usize, 0usize);
    for (curve, (&n, layout)) in counts.iter().zip(&layouts).enumerate() {
        let at = CurveAt {
            curve,
            first,
            first_varying,
            layout,
        };
        evaluation.curve(&points[first..first + n], &at, reading);
        first += n;
        first_varying += layout.varying_authored;
    }
    reading.curves_prims.push(format!(
        "{path} ({} {}{})",
        counts.len(),
        kind,
        if cubic {
            format!(" {basis}")
        } else {
            String::new()
        }
    ));
    Ok(())
}

/// A token attribute of the prim (`type`, `basis`, `wrap`): `default` when
/// unauthored, else one of `allowed`.
fn curve_token(
    prim: &Prim,
    name: &str,
    default: &str,
    allowed: &[&str],
) -> Result<String, GroomError> {
    match prim.attribute(name) {
        None => Ok(default.to_string()),
        Some(a) => match a.value.text() {
            Some(t) if allowed.contains(&t) => Ok(t.to_string()),
            _ => Err(format!(
                "{}: {name} is {:?}; expected one of {}",
                prim.path,
                a.value.text().unwrap_or("(not a token)"),
                allowed.join(", ")
            )
            .into()),
        },
    }
}

/// `curveVertexCounts`: a count of points per curve.
fn curve_counts(prim: &Prim) -> Result<Vec<usize>, GroomError> {
    let path = &prim.path;
    let counts_attribute = prim
        .attribute("curveVertexCounts")
        .ok_or_else(|| format!("{path}: no curveVertexCounts"))?;
    match counts_attribute.value.numbers() {
        Some((values, 1)) => Ok(values
            .iter()
            .map(|&c| {
                if c >= 0.0 && c.fract() == 0.0 && c < u32::MAX as f64 {
                    Ok(c as usize)
                } else {
                    Err(c)
                }
            })
            .collect::<Result<_, _>>()
            .map_err(|c| format!("{path}: curveVertexCounts holds {c}, not a count"))?),
        _ => Err(format!(
            "{path}: curveVertexCounts is {}, not a list of integers",
            counts_attribute.value
        )
        .into()),
    }
}

/// `points`: every curve's control points.
fn curve_points(prim: &Prim) -> Result<Vec<DVec3>, GroomError> {
    let path = &prim.path;
    let points_attribute = prim
        .attribute("points")
        .ok_or_else(|| format!("{path}: no points"))?;
    match points_attribute.value.numbers() {
        Some((values, 3)) => Ok(values
            .chunks_exact(3)
            .map(|c| DVec3::new(c[0], c[1], c[2]))
            .collect()),
        Some(([], _)) => Ok(Vec::new()),
        _ => Err(format!(
            "{path}: points is {}, not a list of (x, y, z)",
            points_attribute.value
        )
        .into()),
    }
}

/// `widths` with their interpolation, checked against the curves' counts.
fn curve_widths(
    prim: &Prim,
    counts: &[usize],
    layouts: &[CurveLayout],
) -> Result<Option<(Vec<f64>, String)>, GroomError> {
    let path = &prim.path;
    let Some(a) = prim.attribute("widths") else {
        return Ok(None);
    };
    let values: Vec<f64> = match &a.value {
        Value::Number(n) => vec![*n],
        other => match other.numbers() {
            Some((v, 1)) => v.to_vec(),
            _ => return Err(format!("{path}: widths is {other}, not a list of numbers").into()),
        },
    };
    let total: usize = counts.iter().sum();
    let varying: usize = layouts.iter().map(|l| l.varying_authored).sum();
    let expected = |interpolation: &str| match interpolation {
        "constant" => Some(1),
        "uniform" => Some(counts.len()),
        "vertex" => Some(total),
        "varying" | "faceVarying" => Some(varying),
        _ => None,
    };
    let interpolation = match &a.interpolation {
        Some(i) => i.clone(),
        // Unauthored: USD's default is vertex; a lone value is meant for all.
        None => ["vertex", "constant", "uniform", "varying"]
            .into_iter()
            .find(|i| expected(i) == Some(values.len()))
            .unwrap_or("vertex")
            .to_string(),
    };
    match expected(&interpolation) {
        None => {
            return Err(format!(
                "{path}: widths interpolation {interpolation:?} is unknown"
            )
            .into())
        }
        Some(n) if n != values.len() => {
            return Err(format!(
                "{path}: widths has {} values, but {interpolation} interpolation over these curves needs {n}",
                values.len()
            )
            .into())
        }
        _ => {}
    }
    if matches!(interpolation.as_str(), "varying" | "faceVarying") {
        if let Some(k) = layouts.iter().position(|l| l.varying_authored == 0) {
            return Err(format!(
                "{path}: curve {k} ({} points, pinned) has no varying values: give its widths per vertex",
                counts[k]
            )
            .into());
        }
    }
    if let Some(w) = values.iter().find(|w| !(w.is_finite() && **w >= 0.0)) {
        return Err(
            format!("{path}: a width is {w}: widths must be finite and not negative").into(),
        );
    }
    Ok(Some((values, interpolation)))
}

/// How every curve of a prim is evaluated.
struct Evaluation<'a> {
    cubic: bool,
    basis: &'a str,
    /// The widths' values and interpolation, if authored.
    widths: Option<&'a (Vec<f64>, String)>,
    width_scale: f64,
    transform: DMat4,
}

/// Where one curve's values start in the prim's arrays.
struct CurveAt<'a> {
    curve: usize,
    first: usize,
    first_varying: usize,
    layout: &'a CurveLayout,
}

impl Evaluation<'_> {
    /// Evaluates one curve of control points `cvs` into `reading`.
    fn curve(&self, cvs: &[DVec3], at: &CurveAt, reading: &mut Reading) {
        let layout = at.layout;
        let mut out_points = Vec::new();
        let mut out_widths = Vec::new();
        for segment in 0..layout.segments {
            let last = segment + 1 == layout.segments;
            let samples = if !self.cubic { 1 } else { SAMPLES_PER_SEGMENT };
            for s in 0..samples + last as usize {
                let t = s as f64 / samples as f64;
                let indices = layout.control_points(segment);
                let cubic_weights_at;
                let weights: &[f64] = if self.cubic {
                    cubic_weights_at = cubic_weights(self.basis, t);
                    &cubic_weights_at
                } else {
                    cubic_weights_at = [1.0 - t, t, 0.0, 0.0];
                    &cubic_weights_at[..2]
                };
                let p: DVec3 = indices.iter().zip(weights).map(|(&i, k)| cvs[i] * *k).sum();
                out_points.push(p);
                out_widths.push(self.width_at(at, segment, t, indices, weights));
            }
        }
        reading.counts.push(out_points.len() as u32);
        reading.groom_points.extend(
            out_points
                .iter()
                .map(|p| self.transform.transform_point3(*p).as_vec3()),
        );
        reading.widths.extend(out_widths);
    }

    /// The width at parameter t of segment `segment`, whose control points
    /// are `indices` (into the curve's own points) with `weights`.
    fn width_at(
        &self,
        at: &CurveAt,
        segment: usize,
        t: f64,
        indices: &[usize],
        weights: &[f64],
    ) -> Option<f32> {
        let (values, interpolation) = self.widths?;
        let w = match interpolation.as_str() {
            "constant" => values[0],
            "uniform" => values[at.curve],
            "vertex" => indices
                .iter()
                .zip(weights)
                .map(|(&i, k)| values[at.first + i] * k)
                .sum::<f64>()
                .max(0.0),
            _ => {
                let end = |j: usize| values[at.first_varying + at.layout.varying_index(j)];
                end(segment) + (end(segment + 1) - end(segment)) * t
            }
        };
        Some((w * self.width_scale) as f32)
    }
}
