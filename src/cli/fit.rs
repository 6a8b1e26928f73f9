//! `hairmesh fit`: a hair mesh and a preset fitted to a groom, and the
//! report of how close they come.

use super::args::{GroomFileArgs, Switch};
use super::error::CliError;
use crate::files;
use crate::fit::{Fit, FitOptions, FitReport};
use clap::Args;
use std::fmt::Write;
use std::path::{Path, PathBuf};

#[derive(Args)]
pub struct FitArgs {
    /// A groom file (see `hairmesh groom`).
    groom: PathBuf,
    /// The preset to write (.json); it names the hair mesh file.
    #[arg(long)]
    out: PathBuf,
    /// The hair mesh to write (.json or .obj, gzip'd when it ends in .gz);
    /// default: beside --out, NAME.hair-mesh.json.gz.
    #[arg(long)]
    mesh_out: Option<PathBuf>,
    /// Layers after the root layer.
    #[arg(long, default_value_t = FitOptions::default().layers, allow_hyphen_values = true)]
    layers: u32,
    /// Root layer faces to aim for (default: chosen from the groom, 300 at
    /// most, fewer for small or flat grooms).
    #[arg(long, allow_hyphen_values = true)]
    faces: Option<u32>,
    #[command(flatten)]
    reading: GroomFileArgs,
    /// Push the hair mesh's columns outside the built-in head (for grooms
    /// made on it): on or off.
    #[arg(long, value_enum, default_value_t = Switch::Off)]
    head: Switch,
    /// Print the figures as JSON.
    #[arg(long)]
    json: bool,
}

/// Where the hair mesh goes without `--mesh-out`: beside the preset.
fn default_mesh_path(preset_path: &Path) -> PathBuf {
    let stem = preset_path
        .file_stem()
        .map_or_else(|| "fit".into(), |s| s.to_string_lossy().into_owned());
    preset_path.with_file_name(format!("{stem}.hair-mesh.json.gz"))
}

pub fn run(args: FitArgs) -> Result<String, CliError> {
    let preset_path = &args.out;
    let mesh_path = args
        .mesh_out
        .clone()
        .unwrap_or_else(|| default_mesh_path(preset_path));
    let groom_input = std::slice::from_ref(&args.groom);
    files::check_output("--out", preset_path, &["json"], groom_input)?;
    files::check_output(
        "--mesh-out",
        &mesh_path,
        &["json", "obj", "gz"],
        groom_input,
    )?;
    if files::same_file(preset_path, &mesh_path) {
        return Err(CliError::Usage(format!(
            "--mesh-out {}: is --out; give the hair mesh its own file",
            mesh_path.display()
        )));
    }
    let options = FitOptions {
        layers: args.layers,
        faces: args.faces,
        head: args.head == Switch::On,
    };
    options.validate()?;
    let progress = super::progress::Progress::start("reading the groom");
    let (groom, placement) =
        crate::formats::read_groom_placed(&args.groom, &args.reading.reading())?;
    progress.println(&groom.describe(&placement));
    progress.stage("fitting the hair mesh and its styling");
    // The preset names its hair mesh relative to itself when they share a
    // folder (`--preset` finds it there from anywhere), else absolutely.
    let mesh_name = if files::same_file(
        mesh_path.parent().unwrap_or(Path::new(".")),
        preset_path.parent().unwrap_or(Path::new(".")),
    ) || mesh_path.parent() == preset_path.parent()
    {
        mesh_path
            .file_name()
            .map_or_else(String::new, |n| n.to_string_lossy().into_owned())
    } else {
        std::path::absolute(&mesh_path)
            .unwrap_or_else(|_| mesh_path.clone())
            .to_string_lossy()
            .into_owned()
    };
    let groom_bytes = std::fs::metadata(&args.groom).map_or(0, |m| m.len());
    let mut fitted = crate::fit::fit(&groom, &options, &mesh_name, groom_bytes)?;
    // Both files or neither: the preset names the hair mesh.
    let mesh_bytes = crate::formats::hair_mesh_bytes(&fitted.mesh, &mesh_path);
    let preset_text = fitted.preset.to_json_pretty();
    // The report's size is the bytes on disk.
    fitted.report.fitted_bytes = (mesh_bytes.len() + preset_text.len()) as u64;
    fitted.report.size_ratio = groom_bytes as f64 / fitted.report.fitted_bytes.max(1) as f64;
    progress.stage("writing");
    files::write_all_atomically(&[
        (mesh_path.as_path(), mesh_bytes.as_slice()),
        (preset_path.as_path(), preset_text.as_bytes()),
    ])?;
    if args.json {
        let json = serde_json::to_string_pretty(&fitted.report).expect("plain numbers");
        return Ok(json + "\n");
    }
    Ok(report_text(&fitted, &mesh_path, preset_path))
}

/// The fit's report as the terminal shows it, a figure a line.
fn report_text(fitted: &Fit, mesh_path: &Path, preset_path: &Path) -> String {
    let mut out = String::new();
    let r: &FitReport = &fitted.report;
    let _ = writeln!(
        out,
        "hair mesh      {} ({} faces, {} layers)",
        mesh_path.display(),
        r.faces,
        r.layers
    );
    let _ = writeln!(
        out,
        "preset         {} ({} strands)",
        preset_path.display(),
        r.strands
    );
    let _ = writeln!(
        out,
        "error          {:.2}% of the {:.1} cm diagonal (symmetric mean closest-point distance)",
        r.error * 100.0,
        r.diagonal_cm
    );
    let _ = writeln!(out, "root error     {:.2}%", r.root_error * 100.0);
    let _ = writeln!(
        out,
        "size           {:.0}x smaller ({} bytes of groom file; {} of preset and hair mesh files)",
        r.size_ratio, r.groom_bytes, r.fitted_bytes
    );
    let _ = writeln!(
        out,
        "turning        {:.3} rad/cm in the groom, {:.3} in the fit",
        r.groom_turning_per_cm, r.fitted_turning_per_cm
    );
    let _ = writeln!(
        out,
        "tips gathered  {:.1}% of nearby pairs in the groom, {:.1}% in the fit (clumping)",
        r.groom_tip_gathering * 100.0,
        r.fitted_tip_gathering * 100.0
    );
    let _ = writeln!(
        out,
        "tip spread     {:.2} in the groom, {:.2} in the fit (tip over root distance of nearby pairs; fuzz)",
        r.groom_tip_spread, r.fitted_tip_spread
    );
    let (g, f) = (&r.groom_waves, &r.fitted_waves);
    let _ = writeln!(
        out,
        "waves          {:.2} / {:.2} cm rms, wavelength {:.1} / {:.1} cm, neighbours together {:.2} / {:.2} (groom / fit; deviation from each strand's 4 cm average)",
        g.amplitude_cm, f.amplitude_cm, g.wavelength_cm, f.wavelength_cm, g.neighbour_correlation, f.neighbour_correlation
    );
    let p = &fitted.preset;
    let _ = writeln!(
        out,
        "styling        curl {:.2} cm x {:.1} turns, kink {:.2} cm, clump {:.0}% of {}x{} (tip {:.2} cm), fuzz {:.2} cm",
        p.curl.amplitude,
        p.curl.rotations,
        p.kink.amplitude,
        p.clump.percentage * 100.0,
        p.clump.grid,
        p.clump.grid,
        p.clump.thickness,
        p.fuzz.amplitude
    );
    out
}
