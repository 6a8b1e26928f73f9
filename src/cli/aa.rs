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
    #[arg(long, default_value_t = 256, value_parser = clap::value_parser!(u32).range(16..=2048), allow_hyphen_values = true)]
    size: u32,
    /// The view, as for `render`.
    #[arg(long, default_value = "three-quarter", value_parser = parse_camera, allow_hyphen_values = true)]
    camera: CameraArg,
    #[command(flatten)]
    scene: SceneArgs,
    /// Print the figures as JSON.
    #[arg(long)]
    json: bool,
    /// Measure every built-in look (instead of `--preset`) and print one
    /// table, a look a row: the figures the testing docs page shows.
    #[arg(long, conflicts_with_all = ["preset", "set"])]
    all: bool,
}

pub fn run(args: AaArgs) -> Result<String, CliError> {
    if args.all {
        return every_look(&args);
    }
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

/// `aa --all`: every built-in look measured, as a Markdown table (or JSON).
fn every_look(args: &AaArgs) -> Result<String, CliError> {
    let options = args.scene.options();
    let mut reports = Vec::new();
    for (name, _) in crate::preset::builtin_presets() {
        let preset = crate::preset::builtin_preset(name).expect("a built-in name");
        let report = crate::aa::measure(&preset, args.size, args.camera, &options)?;
        eprintln!("{name}: error {:.2}/255", report.error);
        reports.push((name, report));
    }
    let mut out = String::new();
    if args.json {
        let map: serde_json::Map<String, serde_json::Value> = reports
            .iter()
            .map(|(name, r)| {
                (
                    name.to_string(),
                    serde_json::to_value(r).expect("plain numbers"),
                )
            })
            .collect();
        let _ = writeln!(
            out,
            "{}",
            serde_json::to_string_pretty(&map).expect("plain numbers")
        );
        return Ok(out);
    }
    let _ = writeln!(
        out,
        "| look | error (/255) | brightness | shimmer | hair pixels |"
    );
    let _ = writeln!(out, "|---|---|---|---|---|");
    for (name, r) in &reports {
        let _ = writeln!(
            out,
            "| {name} | {:.2} | {:+.1}% | {:.2}x | {} |",
            r.error,
            (r.brightness - 1.0) * 100.0,
            r.shimmer,
            r.hair_pixels
        );
    }
    Ok(out)
}
