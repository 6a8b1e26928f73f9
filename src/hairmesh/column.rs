//! A column of the hair mesh as a curve over w: the non-uniform
//! Catmull-Rom span around a w, its tangents, and how far it can stray
//! from its layers (the bound [`super::MAX_COLUMN_OVERSHOOT`] checks).
//! No hair mesh here: a column is its layers' positions and w values.

use glam::Vec3;

/// A span of a column's curve: its four control points and their knots
/// (the column's w values), phantom ends included.
#[derive(Clone, Copy, Debug)]
pub struct CurveSpan {
    pub points: [Vec3; 4],
    pub knots: [f32; 4],
}

/// The tangents (d position / d w) at a span's two inner points:
/// finite differences weighted by the neighbouring intervals.
#[inline]
pub fn span_tangents(span: &CurveSpan) -> (Vec3, Vec3) {
    let [p0, p1, p2, p3] = span.points;
    let [t0, t1, t2, t3] = span.knots;
    let m1 = (p2 - p1) * ((t1 - t0) / ((t2 - t1) * (t2 - t0)))
        + (p1 - p0) * ((t2 - t1) / ((t1 - t0) * (t2 - t0)));
    let m2 = (p3 - p2) * ((t2 - t1) / ((t3 - t2) * (t3 - t1)))
        + (p2 - p1) * ((t3 - t2) / ((t2 - t1) * (t3 - t1)));
    (m1, m2)
}

/// How far a span's curve can stray from the segment between its inner
/// points: it is p1 h00 + p2 h01 + L m1 h10 + L m2 h11 with h00 + h01 = 1
/// (both in [0, 1]) and |h10|, |h11| <= 4/27, so at most
/// 4/27 (|m1| + |m2|) L.
pub fn span_overshoot(span: &CurveSpan) -> f32 {
    let (m1, m2) = span_tangents(span);
    4.0 / 27.0 * (m1.length() + m2.length()) * (span.knots[2] - span.knots[1])
}

/// The span of a column of `layer_count` points that contains `w`, with
/// mirrored phantom points (and knots) past the root and the tip.
/// `point(layer)` returns a layer's position and w.
#[inline]
pub fn column_span(
    layer_count: u32,
    w: f32,
    point: impl Fn(u32) -> (Vec3, f32),
) -> (u32, CurveSpan) {
    let last = layer_count - 1;
    let mut span = 0;
    for layer in 1..last {
        if w >= point(layer).1 {
            span = layer;
        }
    }
    let (p1, w1) = point(span);
    let (p2, w2) = point(span + 1);
    let (p0, w0) = if span > 0 {
        point(span - 1)
    } else {
        (p1 * 2.0 - p2, w1 * 2.0 - w2)
    };
    let (p3, w3) = if span + 2 <= last {
        point(span + 2)
    } else {
        (p2 * 2.0 - p1, w2 * 2.0 - w1)
    };
    (
        span,
        CurveSpan {
            points: [p0, p1, p2, p3],
            knots: [w0, w1, w2, w3],
        },
    )
}

/// Non-uniform Catmull-Rom with the knots at the column's w values
/// (chordal when w follows chord length, as in the built-in meshes): the
/// curve passes through every layer at its w, and unlike the uniform spline
/// it neither overshoots nor bunches vertices where layers are unevenly
/// spaced. Evaluated in Hermite form; returns the position and d position / d w.
#[inline]
pub fn catmull_rom_span(span: &CurveSpan, w: f32) -> (Vec3, Vec3) {
    let [_, p1, p2, _] = span.points;
    let [_, t1, t2, _] = span.knots;
    let length = t2 - t1;
    let (m1, m2) = span_tangents(span);
    let u = ((w - t1) / length).clamp(0.0, 1.0);
    let (u2, u3) = (u * u, u * u * u);
    let position = p1 * (2.0 * u3 - 3.0 * u2 + 1.0)
        + m1 * ((u3 - 2.0 * u2 + u) * length)
        + p2 * (3.0 * u2 - 2.0 * u3)
        + m2 * ((u3 - u2) * length);
    let derivative = (p1 * (6.0 * u2 - 6.0 * u) + p2 * (6.0 * u - 6.0 * u2)) / length
        + m1 * (3.0 * u2 - 4.0 * u + 1.0)
        + m2 * (3.0 * u2 - 2.0 * u);
    (position, derivative)
}
