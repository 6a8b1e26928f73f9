//! `hairmesh groom`: what a groom file holds, as `render --groom` places it.

use super::args::GroomFileArgs;
use super::error::CliError;
use clap::Args;
use std::fmt::Write;
use std::path::PathBuf;

#[derive(Args)]
pub struct GroomReportArgs {
    /// A groom: cyHair .hair, USD (.usda, .usdc, .usdz, .usd), TressFX
    /// .tfx or USC-HairSalon .data.
    file: PathBuf,
    #[command(flatten)]
    reading: GroomFileArgs,
}

pub fn run(args: GroomReportArgs) -> Result<String, CliError> {
    let mut out = String::new();
    let progress = super::progress::Progress::start("reading the groom");
    let (groom, placement) =
        crate::formats::read_groom_placed(&args.file, &args.reading.reading())?;
    drop(progress);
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
