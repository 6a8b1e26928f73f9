//! USD `BasisCurves`: the writer (text `.usda`, and binary `.usdc` or a
//! `.usdz` package of it, converted by openusd from the text), and the
//! reader ([`read_usd_file`], [`read_usd_bytes`], in `usd/reader.rs`).
//!
//! The layer is what a groom tool reads from USD: stage metadata
//! `upAxis = "Y"` and `metersPerUnit = 0.01` (centimetres), a root `Xform`
//! named `hair` (the default prim), and under it one `BasisCurves` prim per
//! character with:
//!
//! * `type = "linear"`, `wrap = "nonperiodic"`: our points are the strands
//!   themselves (uniform steps of w), so straight segments through them are
//!   exact; a cubic basis would pass near them, not through them;
//! * `curveVertexCounts`, `points` (the `.hair` export's points, written with
//!   Rust's shortest round-trip float formatting, so they read back equal);
//! * `widths`, per vertex (`interpolation = "vertex"`), tapering;
//! * `extent`, the points' bounds widened by half the widest width (what
//!   `UsdGeom.Curves.ComputeExtent` gives);
//! * `primvars:st`, the root uv of each strand (`uniform`), and
//!   `primvars:displayColor`, each strand's mean colour (`uniform`, linear).

use super::export::StrandExport;
use std::io::{self, Cursor, Write};

mod crate_check;
mod crate_children;
mod curves;
mod quiet;
mod reader;
mod resolver;
mod stage;
mod text_check;
mod value;
pub use curves::SAMPLES_PER_SEGMENT;
#[cfg(not(target_arch = "wasm32"))]
pub use reader::read_usd_file;
pub use reader::{read_usd_bytes, read_usda, UsdOptions};
pub use resolver::{MAX_LAYERS, MAX_NESTING};

/// USD's file formats, as a file's extension picks them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UsdFormat {
    /// `.usda`.
    Text,
    /// `.usdc`, or `.usd` (USD's default encoding for it).
    Binary,
    /// `.usdz`: a zip holding a binary layer.
    Package,
}

impl UsdFormat {
    /// The format an extension (without the dot, any case) names.
    pub fn of_extension(extension: &str) -> Option<UsdFormat> {
        match extension.to_ascii_lowercase().as_str() {
            "usda" => Some(UsdFormat::Text),
            "usdc" | "usd" => Some(UsdFormat::Binary),
            "usdz" => Some(UsdFormat::Package),
            _ => None,
        }
    }
}

/// Writes `characters` in `format`: the text layer of [`write_usda`], as
/// is, converted by openusd into a binary crate file (its child lists
/// mended for Pixar's USD, see `usd/crate_children.rs`), or in a `.usdz`
/// package (a zip holding the text layer, which the USDZ specification
/// allows and Pixar's USD reads).
pub fn write_usd(
    out: &mut impl Write,
    characters: &[StrandExport],
    format: UsdFormat,
) -> io::Result<()> {
    let mut text = Vec::new();
    write_usda(&mut text, characters)?;
    match format {
        UsdFormat::Text => out.write_all(&text),
        UsdFormat::Binary => {
            let text = String::from_utf8(text).map_err(failed)?;
            let layer = openusd::usda::parse(&text).map_err(failed)?;
            let mut binary = Cursor::new(Vec::new());
            openusd::usdc::CrateWriter::write(&layer, &mut binary).map_err(failed)?;
            out.write_all(&crate_children::mend_child_lists(binary.into_inner())?)
        }
        UsdFormat::Package => {
            let mut package = openusd::usdz::ArchiveWriter::new(Cursor::new(Vec::new()));
            package.add_layer("hair.usda", &text).map_err(failed)?;
            let zipped = package.finish().map_err(failed)?;
            out.write_all(zipped.get_ref())
        }
    }
}

/// openusd's error chain as an I/O error.
fn failed(error: impl std::fmt::Display) -> io::Error {
    io::Error::other(format!("{error:#}"))
}

/// Writes `characters` (one `BasisCurves` prim each) as a `.usda` layer.
pub fn write_usda(out: &mut impl Write, characters: &[StrandExport]) -> io::Result<()> {
    let doc = characters.first().map_or("", |c| c.info.as_str());
    writeln!(out, "#usda 1.0")?;
    writeln!(out, "(")?;
    writeln!(out, "    defaultPrim = \"hair\"")?;
    writeln!(out, "    doc = {}", quoted(doc))?;
    writeln!(out, "    metersPerUnit = 0.01")?;
    writeln!(out, "    upAxis = \"Y\"")?;
    writeln!(out, ")")?;
    writeln!(out)?;
    writeln!(out, "def Xform \"hair\"")?;
    writeln!(out, "{{")?;
    for (index, strands) in characters.iter().enumerate() {
        write_curves(out, &format!("character_{index}"), strands)?;
    }
    writeln!(out, "}}")
}

fn write_curves(out: &mut impl Write, name: &str, strands: &StrandExport) -> io::Result<()> {
    let per_strand = strands.points_per_strand();
    if strands.vertices.len() != strands.strand_count as usize * per_strand {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            format!(
                "expected {} points, got {}",
                strands.strand_count as usize * per_strand,
                strands.vertices.len()
            ),
        ));
    }
    writeln!(out, "    def BasisCurves \"{name}\"")?;
    writeln!(out, "    {{")?;
    writeln!(out, "        uniform token type = \"linear\"")?;
    writeln!(out, "        uniform token wrap = \"nonperiodic\"")?;
    write!(out, "        int[] curveVertexCounts = [")?;
    list(
        out,
        (0..strands.strand_count).map(|_| per_strand),
        |o, n| write!(o, "{n}"),
    )?;
    writeln!(out, "]")?;
    let (min, max) = strands.extent();
    writeln!(
        out,
        "        float3[] extent = [({}, {}, {}), ({}, {}, {})]",
        min.x, min.y, min.z, max.x, max.y, max.z
    )?;
    write!(out, "        point3f[] points = [")?;
    list(out, strands.vertices.iter(), |o, v| {
        let [x, y, z] = v.position;
        write!(o, "({x}, {y}, {z})")
    })?;
    writeln!(out, "]")?;
    write!(out, "        float[] widths = [")?;
    list(out, strands.vertices.iter(), |o, v| {
        write!(o, "{}", strands.width(v))
    })?;
    writeln!(out, "] (")?;
    writeln!(out, "            interpolation = \"vertex\"")?;
    writeln!(out, "        )")?;
    write!(out, "        texCoord2f[] primvars:st = [")?;
    list(out, strands.root_uv.iter(), |o, [u, v]| {
        write!(o, "({u}, {v})")
    })?;
    writeln!(out, "] (")?;
    writeln!(out, "            interpolation = \"uniform\"")?;
    writeln!(out, "        )")?;
    write!(out, "        color3f[] primvars:displayColor = [")?;
    list(out, strands.vertices.chunks(per_strand), |o, strand| {
        let mut sum = [0.0f32; 3];
        for v in strand {
            for (s, c) in sum.iter_mut().zip(strands.colour(v)) {
                *s += c;
            }
        }
        let n = strand.len() as f32;
        write!(o, "({}, {}, {})", sum[0] / n, sum[1] / n, sum[2] / n)
    })?;
    writeln!(out, "] (")?;
    writeln!(out, "            interpolation = \"uniform\"")?;
    writeln!(out, "        )")?;
    writeln!(out, "    }}")
}

/// Writes `items` separated by ", ", each by `write_item`.
fn list<W: Write, T>(
    out: &mut W,
    items: impl Iterator<Item = T>,
    mut write_item: impl FnMut(&mut W, T) -> io::Result<()>,
) -> io::Result<()> {
    for (index, item) in items.enumerate() {
        if index > 0 {
            out.write_all(b", ")?;
        }
        write_item(out, item)?;
    }
    Ok(())
}

/// A USD string literal.
fn quoted(text: &str) -> String {
    let mut quoted = String::from("\"");
    for c in text.chars() {
        match c {
            '"' => quoted.push_str("\\\""),
            '\\' => quoted.push_str("\\\\"),
            '\n' => quoted.push_str("\\n"),
            c => quoted.push(c),
        }
    }
    quoted.push('"');
    quoted
}
