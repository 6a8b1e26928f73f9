//! `hairmesh aa`: anti-aliasing measured against a supersampled render.

use super::args::{LookArgs, SceneArgs};
use super::error::CliError;
use crate::headless::{parse_camera, CameraArg};
use clap::Args;
use std::fmt::Write;

#[derive(Args)]
pub struct AaArgs {
    #[command(flatten)]
    look: LookArgs,
    /// Frame size in pixels (the reference is 4x that per side).
    #[arg(long, default_value_t = 256, value_parser = clap::value_parser!(u32).range(16..=2048))]
    size: u32,
    /// The view, as for `render`.
    #[arg(long, default_value = "three-quarter", value_parser = parse_camera, allow_hyphen_values = true)]
    camera: CameraArg,
    #[command(flatten)]
    scene: SceneArgs,
    /// Print the figures as JSON.
    #[arg(long)]
    json: bool,
}

pub fn run(args: AaArgs) -> Result<String, CliError> {
    let mut out = String::new();
    let preset = args.look.resolve()?;
    let report = crate::aa::measure(&preset, args.size, args.camera, &args.scene.options())?;
    if args.json {
        let _ = writeln!(
            out,
            "{}",
            serde_json::to_string_pretty(&report).expect("plain numbers")
        );
        return Ok(out);
    }
    let _ = writeln!(out, "hair pixels  {}", report.hair_pixels);
    let _ = writeln!(
        out,
        "error        {:.2}/255 (mean absolute RGB on hair pixels)",
        report.error
    );
    let _ = writeln!(
        out,
        "brightness   {:+.1}% (mean hair luminance vs the reference)",
        (report.brightness - 1.0) * 100.0
    );
    let _ = writeln!(
        out,
        "shimmer      {:.2}x (orbit-step change vs the reference's)",
        report.shimmer
    );
    Ok(out)
}
