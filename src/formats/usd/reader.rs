//! Reads the `BasisCurves` of a text USD layer into a [`Groom`]: the
//! layer's metadata here; tokens in `tokens.rs`, values and the cursor in
//! `parser.rs`, the prim walk in `walk.rs`, attributes and transforms in
//! `stage.rs`, curve bases in `curves.rs`.
//!
//! A small parser of the `.usda` grammar: layer metadata, prims (`def`,
//! with `over` and `class` skipped, since one layer alone does not compose
//! them), their properties and metadata. What it reads:
//!
//! * stage metadata `upAxis` and `metersPerUnit` (USD's defaults: Y, 0.01);
//! * every `BasisCurves` prim, at any depth, with `curveVertexCounts`,
//!   `points` (the earliest time sample when only samples are authored),
//!   `type` (`linear` or `cubic`), `basis` (`bezier`, `bspline`,
//!   `catmullRom`), `wrap` (`nonperiodic`, `periodic`, `pinned`) and
//!   `widths` in any interpolation (`constant`, `uniform`, `varying`,
//!   `vertex`, `faceVarying`);
//! * the transforms of their ancestors and their own (`xformOp:translate`,
//!   `scale`, `rotateX/Y/Z`, the six `rotateXYZ` orders, `orient`,
//!   `transform`, in `xformOpOrder`, with `!invert!` and
//!   `!resetXformStack!`).
//!
//! Cubic curves are evaluated: [`SAMPLES_PER_SEGMENT`] points per segment
//! on the curve itself (a B-spline does not pass through its control
//! points), widths through the same basis (vertex) or linearly along each
//! segment (varying). Other curve prims (`NurbsCurves`, `HermiteCurves`)
//! and unknown tokens are errors naming the prim; composition arcs
//! (references, payloads, variants) are not followed, and say so in a note.

use super::super::groom::{Groom, GroomError, UpAxis};
use super::parser::{Parser, Value};
use super::stage::Reading;
use super::tokens::{tokenize, Token};
use super::walk::prim;
use glam::DMat4;

/// Reads every `BasisCurves` prim of a `.usda` layer (see the module docs).
pub fn read_usda(text: &str) -> Result<Groom, GroomError> {
    let first_line = text.lines().next().unwrap_or("");
    if !first_line.starts_with("#usda ") {
        return Err(format!(
            "not a text USD layer: the first line is {:?}, expected \"#usda 1.0\"",
            first_line.chars().take(40).collect::<String>()
        )
        .into());
    }
    let mut parser = Parser {
        tokens: tokenize(text)?,
        at: 0,
    };
    let mut up_axis = UpAxis::Y;
    let mut meters_per_unit = 0.01;
    if parser.peek() == Some(&Token::Punct('(')) {
        for (key, value) in parser.metadata()? {
            match key.as_str() {
                "upAxis" => {
                    up_axis = match value.text() {
                        Some("Y") => UpAxis::Y,
                        Some("Z") => UpAxis::Z,
                        _ => return Err(format!("upAxis is {value}: USD's up axis is \"Y\" or \"Z\"").into()),
                    }
                }
                "metersPerUnit" => match value {
                    Value::Number(m) if m.is_finite() && m > 0.0 => meters_per_unit = m,
                    other => return Err(format!("metersPerUnit is {other}: it must be a positive number").into()),
                },
                "subLayers" => return Err("the layer has subLayers, which are not followed: flatten it first (`usdcat --flatten IN -o OUT.usda`)".into()),
                _ => {}
            }
        }
    }
    let mut reading = Reading {
        groom_points: Vec::new(),
        counts: Vec::new(),
        widths: Vec::new(),
        curves_prims: Vec::new(),
        other_prims: Vec::new(),
        notes: Vec::new(),
    };
    while parser.peek().is_some() {
        prim(&mut parser, "", DMat4::IDENTITY, &mut reading)?;
    }
    if reading.curves_prims.is_empty() {
        let seen = if reading.other_prims.is_empty() {
            "no prims".to_string()
        } else {
            format!(
                "prims: {}",
                reading
                    .other_prims
                    .iter()
                    .take(6)
                    .cloned()
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        };
        return Err(format!("no BasisCurves prim in the layer ({seen})").into());
    }
    let widths = if reading.widths.iter().all(Option::is_some) {
        Some(reading.widths.into_iter().flatten().collect())
    } else {
        if reading.widths.iter().any(Option::is_some) {
            reading
                .notes
                .push("some curves have no widths: all are drawn with the look's width".into());
        }
        None
    };
    let mut groom = Groom::new("USD", reading.groom_points, reading.counts, widths)?;
    groom.up_axis = Some(up_axis);
    groom.meters_per_unit = Some(meters_per_unit);
    reading.notes.insert(
        0,
        format!("BasisCurves read: {}", reading.curves_prims.join(", ")),
    );
    groom.notes.extend(reading.notes);
    Ok(groom)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    fn layer(body: &str) -> String {
        format!("#usda 1.0\n(\n    upAxis = \"Z\"\n    metersPerUnit = 1\n)\n\ndef Xform \"groom\"\n{{\n{body}\n}}\n")
    }

    const LINEAR: &str = r#"
    def BasisCurves "a" (
        doc = "two strands"
    )
    {
        uniform token type = "linear"
        int[] curveVertexCounts = [3, 2]
        point3f[] points = [(0, 0, 0), (0, -1, 0), (0, -2, 0), (1, 0, 0), (1, -1e0, 0)]
        float[] widths = [0.5, 0.25] (interpolation = "uniform")
        color3f[] primvars:displayColor = [(0.1, 0.1, 0.1)] (interpolation = "constant")
    }"#;

    #[test]
    fn reads_linear_curves_their_widths_and_the_stage_metadata() {
        let groom = read_usda(&layer(LINEAR)).unwrap();
        assert_eq!(groom.counts, vec![3, 2]);
        assert_eq!(groom.points[4], Vec3::new(1.0, -1.0, 0.0));
        assert_eq!(
            groom.widths.as_ref().unwrap(),
            &vec![0.5, 0.5, 0.5, 0.25, 0.25]
        );
        assert_eq!(groom.up_axis, Some(UpAxis::Z));
        assert_eq!(groom.meters_per_unit, Some(1.0));
    }

    #[test]
    fn evaluates_cubic_bases_on_the_curve() {
        // A straight line of 4 control points: every basis stays on it,
        // and catmullRom/bezier end on their end points.
        for (basis, wrap, ends) in [
            ("bezier", "nonperiodic", (0.0, -3.0)),
            ("catmullRom", "pinned", (0.0, -3.0)),
            ("bspline", "pinned", (0.0, -3.0)),
            ("catmullRom", "nonperiodic", (-1.0, -2.0)),
            ("bspline", "nonperiodic", (-1.0, -2.0)),
        ] {
            let body = format!(
                "def BasisCurves \"c\" {{\n uniform token basis = \"{basis}\"\n uniform token wrap = \"{wrap}\"\n int[] curveVertexCounts = [4]\n point3f[] points = [(0,0,0),(0,-1,0),(0,-2,0),(0,-3,0)]\n float[] widths = [1, 1, 1, 1] (interpolation = \"vertex\")\n}}"
            );
            let groom = read_usda(&layer(&body)).unwrap();
            assert!(
                groom.points.iter().all(|p| p.x == 0.0 && p.z == 0.0),
                "{basis}: on the line"
            );
            let (first, last) = ends;
            let end = groom.points.last().unwrap().y;
            assert!(
                (groom.points[0].y - first).abs() < 1e-6,
                "{basis} {wrap} starts at {}",
                groom.points[0].y
            );
            assert!((end - last).abs() < 1e-6, "{basis} {wrap} ends at {end}");
            assert!(
                groom.widths.unwrap().iter().all(|w| (w - 1.0).abs() < 1e-6),
                "{basis}"
            );
        }
    }

    #[test]
    fn transforms_of_ancestors_apply() {
        let text = "#usda 1.0\ndef Xform \"root\" {\n double3 xformOp:translate = (10, 0, 0)\n uniform token[] xformOpOrder = [\"xformOp:translate\"]\n def BasisCurves \"c\" {\n uniform token type = \"linear\"\n int[] curveVertexCounts = [2]\n point3f[] points = [(0,0,0),(0,-1,0)]\n }\n}\n";
        let groom = read_usda(text).unwrap();
        assert_eq!(groom.points[1], Vec3::new(10.0, -1.0, 0.0));
        assert_eq!(groom.widths, None);
    }

    #[test]
    fn broken_layers_get_one_clear_error_each() {
        let good = layer(LINEAR);
        let cases = [
            (good[..good.len() / 2].to_string(), "truncated"),
            (
                good.replace("[3, 2]", "[3, 3]"),
                "add up to 6, but there are 5 points",
            ),
            (
                good.replace("(0, -2, 0)", "(0, nan, 0)"),
                "point 2 is [0.0, NaN, 0.0]",
            ),
            (
                good.replace("BasisCurves", "NurbsCurves"),
                "only BasisCurves are read",
            ),
            (
                good.replace("\"linear\"", "\"quadratic\""),
                "type is \"quadratic\"",
            ),
            (
                good.replace("[0.5, 0.25]", "[0.5, 0.25, 1]"),
                "widths has 3 values",
            ),
            (
                good.replace("def BasisCurves \"a\"", "def Mesh \"a\""),
                "no BasisCurves prim in the layer (prims: Xform /groom, Mesh /groom/a)",
            ),
            ("PLY\n".to_string(), "not a text USD layer"),
            (
                good.replace("upAxis = \"Z\"", "upAxis = \"X\""),
                "upAxis is \"X\": USD's up axis",
            ),
            // Values are quoted as USD spells them, not as Rust debugs them.
            (
                good.replace("upAxis = \"Z\"", "upAxis = 5"),
                "upAxis is 5: USD's up axis",
            ),
        ];
        for (text, expected) in cases {
            let e = read_usda(&text).unwrap_err();
            assert!(e.contains(expected), "{e:?} should say {expected:?}");
            assert!(!e.contains('\n'), "one line: {e:?}");
        }
    }
}
