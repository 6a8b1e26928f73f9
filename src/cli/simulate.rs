//! `hairmesh simulate`: the look's hair mesh stepped through a scripted
//! motion (`crate::dynamics`), a report a frame; `hairmesh head`: the
//! built-in bust as OBJ, so that others can check collisions.

use super::args::{parse_size, LookArgs};
use super::error::CliError;
use crate::dynamics::{FrameReport, HeadMotion, Simulation};
use crate::formats::{self, StrandExport};
use crate::generate::{generate, GeneratorInputs};
use crate::headless::{parse_camera, CameraArg, Headless, RenderOptions};
use clap::Args;
use std::fmt::Write as _;
use std::path::PathBuf;

#[derive(Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    look: LookArgs,
    /// still, turn (the character turns 90 degrees in 0.5 s, then holds), nod,
    /// walk or wind (a gust).
    #[arg(long, default_value = "turn")]
    motion: HeadMotion,
    /// Seconds simulated.
    #[arg(long, default_value_t = 4.0, allow_hyphen_values = true)]
    seconds: f32,
    /// Steps (frames) a second.
    #[arg(long, default_value_t = 60.0, allow_hyphen_values = true)]
    fps: f32,
    /// Write the generated strands (.hair) every --every seconds into this folder.
    #[arg(long)]
    strands: Option<PathBuf>,
    /// Seconds between --strands snapshots and --frames pictures.
    #[arg(long, default_value_t = 0.5, allow_hyphen_values = true)]
    every: f32,
    /// Write a picture (PNG) every --every seconds into this folder.
    #[arg(long)]
    frames: Option<PathBuf>,
    /// Write the whole motion as an animated PNG (APNG), 15 pictures a second.
    #[arg(long)]
    animation: Option<PathBuf>,
    /// Picture size of --frames and --animation, WIDTHxHEIGHT.
    #[arg(long, default_value = "480x480", value_parser = parse_size, allow_hyphen_values = true)]
    size: (u32, u32),
    /// The camera of --frames and --animation (as `render --camera`).
    #[arg(long, default_value = "three-quarter", value_parser = parse_camera, allow_hyphen_values = true)]
    camera: CameraArg,
    /// Print the report as JSON.
    #[arg(long)]
    json: bool,
}

/// Pictures a second of `simulate --animation`.
const ANIMATION_FPS: u32 = 15;
/// The most pictures `--frames` and `--animation` draw together.
const MAX_PICTURES: usize = 2000;

/// The longest simulation `simulate` runs, seconds.
pub const MAX_SECONDS: f32 = 600.0;

/// Checks the numbers of a simulation before any work.
pub fn check_timing(seconds: f32, fps: f32) -> Result<(), CliError> {
    if !(seconds.is_finite() && (0.0..=MAX_SECONDS).contains(&seconds)) {
        return Err(CliError::Usage(format!(
            "--seconds {seconds}: simulate 0 to {MAX_SECONDS} seconds"
        )));
    }
    if !(fps.is_finite() && (1.0..=1000.0).contains(&fps)) {
        return Err(CliError::Usage(format!(
            "--fps {fps}: 1 to 1000 steps a second"
        )));
    }
    Ok(())
}

/// Checks `--time` of `render --motion` and `export --motion`: a moment
/// of a simulation from rest.
pub fn check_moment(time: f32) -> Result<(), CliError> {
    check_timing(time, 60.0)
        .map_err(|_| CliError::Usage(format!("--time {time}: 0 to {MAX_SECONDS} seconds")))
}

pub fn run(args: SimulateArgs) -> Result<String, CliError> {
    check_timing(args.seconds, args.fps)?;
    if !(args.every.is_finite() && args.every > 0.0) {
        return Err(CliError::Usage(format!(
            "--every {}: a positive number of seconds",
            args.every
        )));
    }
    let preset = args.look.resolve()?;
    for (option, dir) in [("--strands", &args.strands), ("--frames", &args.frames)] {
        if let Some(dir) = dir {
            if !dir.is_dir() {
                return Err(CliError::Usage(format!(
                    "{option} {}: not a folder",
                    dir.display()
                )));
            }
        }
    }
    if let Some(path) = &args.animation {
        crate::files::check_output(
            "--animation",
            path,
            &["png"],
            &args.look.input_files(&preset),
        )?;
    }
    let mesh = formats::preset_hair_mesh(&preset)?;
    let every = (args.every * args.fps).round().max(1.0) as u64;
    let mut reports: Vec<FrameReport> = Vec::new();
    let mut failed = None;
    Simulation::run(
        &mesh,
        preset.dynamics,
        args.motion,
        args.seconds,
        args.fps,
        |frame, simulation| {
            reports.push(simulation.report());
            if let (Some(dir), None) = (&args.strands, &failed) {
                if frame % every == 0 {
                    let path = dir.join(format!("frame-{frame:05}.hair"));
                    if let Err(e) = write_strands(&path, &preset, &mesh, simulation) {
                        failed = Some(e);
                    }
                }
            }
        },
    );
    if let Some(e) = failed {
        return Err(e);
    }
    draw_pictures(&args, &preset)?;
    let summary = Summary::of(&reports);
    if args.json {
        let json = serde_json::json!({
            "motion": args.motion.name(),
            "fps": args.fps,
            "summary": summary,
            "frames": reports,
        });
        return Ok(serde_json::to_string_pretty(&json).expect("plain numbers") + "\n");
    }
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{} for {} s at {} steps a second, {} substeps each",
        args.motion.name(),
        args.seconds,
        args.fps,
        preset.dynamics.substeps
    );
    let _ = writeln!(
        out,
        "{:>7}  {:>14}  {:>11}  {:>9}  {:>8}",
        "time s", "kinetic cm2/s2", "inside cm", "stretch", "inverted"
    );
    let shown = (args.fps / 4.0).round().max(1.0) as usize;
    for r in reports.iter().step_by(shown) {
        let _ = writeln!(
            out,
            "{:>7.2}  {:>14.1}  {:>11.3}  {:>8.2}%  {:>8}",
            r.time,
            r.kinetic_energy,
            r.deepest_penetration_cm,
            r.largest_stretch * 100.0,
            r.inverted_prisms
        );
    }
    let _ = writeln!(
        out,
        "peak kinetic energy {:.1} at {:.2} s; deepest inside {:.3} cm; largest stretch {:.2}%; inverted prisms at most {}",
        summary.peak_kinetic_energy,
        summary.peak_time,
        summary.deepest_penetration_cm,
        summary.largest_stretch * 100.0,
        summary.most_inverted_prisms
    );
    Ok(out)
}

/// `--frames` and `--animation`: the look simulated through the motion
/// again, scene by scene (`crate::dynamics::scene`, 60 steps a second,
/// the walk drawn in place), drawn headless at the moments they show.
fn draw_pictures(args: &SimulateArgs, preset: &crate::preset::Preset) -> Result<(), CliError> {
    if args.frames.is_none() && args.animation.is_none() {
        return Ok(());
    }
    // Moments in 60 Hz steps, so that both outputs share the pictures
    // they have in common.
    let steps_per = |seconds: f32| ((seconds * 60.0).round() as u64).max(1);
    let last = (args.seconds * 60.0).round() as u64;
    let frame_every = steps_per(args.every);
    let animation_every = steps_per(1.0 / ANIMATION_FPS as f32);
    let wanted = |step: u64| {
        (args.frames.is_some() && step.is_multiple_of(frame_every))
            || (args.animation.is_some() && step.is_multiple_of(animation_every))
    };
    let steps: Vec<u64> = (0..=last).filter(|&s| wanted(s)).collect();
    if steps.len() > MAX_PICTURES {
        return Err(CliError::Usage(format!(
            "{} pictures asked for: at most {MAX_PICTURES} (fewer --seconds, a longer --every)",
            steps.len()
        )));
    }
    let times: Vec<f32> = steps.iter().map(|&s| s as f32 / 60.0).collect();
    let options = RenderOptions {
        simulated: Some(args.motion),
        frame: crate::gpu::FrameOptions {
            lod: Some(crate::lod::LodSettings::default()),
            ..RenderOptions::default().frame
        },
        ..RenderOptions::default()
    };
    let progress = super::progress::Progress::start(&format!("drawing {} pictures", steps.len()));
    let mut animation = Vec::new();
    let mut k = 0;
    Headless::new()?.render_times(
        preset,
        args.size,
        args.camera,
        &options,
        &times,
        |_, image| {
            let step = steps[k];
            k += 1;
            if let (Some(dir), true) = (&args.frames, step.is_multiple_of(frame_every)) {
                let frame = (step as f64 / 60.0 * f64::from(args.fps)).round() as u64;
                super::output::write_png(&dir.join(format!("frame-{frame:05}.png")), &image)?;
            }
            if args.animation.is_some() && step.is_multiple_of(animation_every) {
                animation.push(image);
            }
            Ok::<(), CliError>(())
        },
    )?;
    if let Some(path) = &args.animation {
        progress.stage(&format!("writing {}", path.display()));
        super::output::write_animated_png(path, &animation, (1000 / ANIMATION_FPS) as u16)?;
    }
    Ok(())
}

/// The worst of every frame.
#[derive(serde::Serialize)]
struct Summary {
    peak_kinetic_energy: f64,
    peak_time: f64,
    final_kinetic_energy: f64,
    deepest_penetration_cm: f32,
    largest_stretch: f32,
    most_inverted_prisms: u32,
}

impl Summary {
    fn of(reports: &[FrameReport]) -> Summary {
        let peak = reports
            .iter()
            .max_by(|a, b| a.kinetic_energy.total_cmp(&b.kinetic_energy))
            .copied()
            .unwrap_or_default();
        Summary {
            peak_kinetic_energy: peak.kinetic_energy,
            peak_time: peak.time,
            final_kinetic_energy: reports.last().map_or(0.0, |r| r.kinetic_energy),
            deepest_penetration_cm: reports
                .iter()
                .map(|r| r.deepest_penetration_cm)
                .fold(0.0, f32::max),
            largest_stretch: reports
                .iter()
                .map(|r| r.largest_stretch)
                .fold(0.0, f32::max),
            most_inverted_prisms: reports.iter().map(|r| r.inverted_prisms).max().unwrap_or(0),
        }
    }
}

/// The strands `preset` generates from its hair mesh `rest` as `simulation`
/// has moved it, as cyHair `.hair`.
fn write_strands(
    path: &std::path::Path,
    preset: &crate::preset::Preset,
    rest: &crate::hairmesh::HairMesh,
    simulation: &crate::dynamics::Simulation,
) -> Result<(), CliError> {
    let inputs = GeneratorInputs::deformed(
        rest,
        &simulation.mesh(),
        simulation.head(),
        simulation.body(),
        preset,
    );
    let vertices = generate(&inputs);
    let strands = StrandExport::new(preset, &inputs, &vertices);
    crate::files::write_atomically(path, |writer| formats::cyhair::write_hair(writer, &strands))?;
    Ok(())
}

#[derive(Args)]
pub struct HeadArgs {
    /// Output file (.obj): the bust, head, neck and shoulders.
    #[arg(long)]
    out: PathBuf,
}

/// `hairmesh head --out F.obj`.
pub fn head(args: HeadArgs) -> Result<String, CliError> {
    crate::files::check_output("--out", &args.out, &["obj"], &[])?;
    let text = crate::dynamics::colliders_obj();
    super::output::write_bytes(&args.out, text.as_bytes())?;
    eprintln!("wrote the bust to {}", args.out.display());
    Ok(String::new())
}
