//! `hairmesh groom`: what a groom file holds, as `render --groom` places it.

use super::args::parse_scale;
use super::error::CliError;
use crate::formats::groom::UpAxis;
use clap::Args;
use std::fmt::Write;
use std::path::PathBuf;

#[derive(Args)]
pub struct GroomReportArgs {
    /// A cyHair .hair or text USD .usda file.
    file: PathBuf,
    /// The groom's up axis (default: what the file records).
    #[arg(long, value_enum)]
    up: Option<UpAxis>,
    /// Centimetres per groom unit (default: the file's metersPerUnit; 1 for .hair).
    #[arg(long, value_parser = parse_scale, allow_hyphen_values = true)]
    scale: Option<f32>,
}

pub fn run(args: GroomReportArgs) -> Result<String, CliError> {
    let mut out = String::new();
    let (groom, placement) = crate::formats::read_groom_placed(&args.file, args.up, args.scale)?;
    let _ = writeln!(out, "{}", groom.describe(&placement));
    let (min, max) = groom.bounds();
    let _ = writeln!(
        out,
        "bounds: ({:.2}, {:.2}, {:.2}) to ({:.2}, {:.2}, {:.2}) cm, Y up",
        min.x, min.y, min.z, max.x, max.y, max.z
    );
    for note in &groom.notes {
        let _ = writeln!(out, "note: {note}");
    }
    Ok(out)
}
