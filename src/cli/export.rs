//! `hairmesh export`: the generated strands as cyHair `.hair` or USD
//! (`.usda` text, or a `.usdz` package of it; `.usdc` is refused, see
//! [`crate::formats::usd::write_usd`]).

use super::args::{Device, LookArgs};
use super::error::CliError;
use crate::formats::{self, StrandExport};
use crate::generate::{generate, GeneratorInputs};
use crate::gpu::{GpuContext, GpuGenerator};
use clap::Args;
use std::path::PathBuf;

#[derive(Args)]
pub struct ExportArgs {
    #[command(flatten)]
    look: LookArgs,
    /// Output file: .hair (cyHair), .usda (text USD), .usdc or .usd (binary
    /// USD) or .usdz (a USD package of the text layer).
    #[arg(long)]
    out: PathBuf,
    /// Generate on the CPU (the reference) or the GPU (read back).
    #[arg(long, value_enum, default_value_t = Device::Cpu)]
    on: Device,
    /// The hair at this many seconds of --motion, simulated from rest (60
    /// steps a second; `crate::dynamics`).
    #[arg(long, allow_hyphen_values = true)]
    time: Option<f32>,
    /// still, turn, nod, walk or wind: the motion --time is a moment of.
    #[arg(long)]
    motion: Option<crate::dynamics::HeadMotion>,
}

/// The hair mesh at `time` of `motion` simulated from rest, world space,
/// with the head's and the body's transforms then.
pub fn simulated_mesh(
    mesh: &crate::hairmesh::HairMesh,
    preset: &crate::preset::Preset,
    time: Option<f32>,
    motion: Option<crate::dynamics::HeadMotion>,
) -> Result<(crate::hairmesh::HairMesh, glam::Affine3A, glam::Affine3A), CliError> {
    match (time, motion) {
        (None, None) => Ok((
            mesh.clone(),
            glam::Affine3A::IDENTITY,
            glam::Affine3A::IDENTITY,
        )),
        (Some(time), Some(motion)) => {
            super::simulate::check_moment(time)?;
            let run = crate::dynamics::Simulation::run(
                mesh,
                preset.dynamics,
                motion,
                time,
                60.0,
                |_, _| {},
            );
            Ok((run.mesh(), run.head(), run.body()))
        }
        _ => Err(CliError::Usage(
            "--time and --motion go together: the moment of a motion".into(),
        )),
    }
}

pub fn run(args: ExportArgs) -> Result<String, CliError> {
    let ExportArgs {
        look,
        out,
        on,
        time,
        motion,
    } = args;
    let preset = look.resolve()?;
    crate::files::check_output(
        "--out",
        &out,
        &["hair", "usda", "usdc", "usd", "usdz"],
        &look.input_files(&preset),
    )?;
    let rest = formats::preset_hair_mesh(&preset)?;
    let (mesh, head, body) = simulated_mesh(&rest, &preset, time, motion)?;
    let inputs = if time.is_some() {
        GeneratorInputs::deformed(&rest, &mesh, head, body, &preset)
    } else {
        GeneratorInputs::new(&mesh, &preset)
    };
    let progress =
        super::progress::Progress::start(&format!("generating {} strands", preset.strands.count));
    let vertices = match on {
        Device::Cpu => generate(&inputs),
        Device::Gpu => {
            let ctx = pollster::block_on(GpuContext::headless())?;
            eprintln!("adapter: {}", ctx.describe());
            let generator = GpuGenerator::new(&ctx);
            generator.generate_and_read_back(&ctx, &inputs, u64::MAX)?
        }
    };
    let strands = StrandExport::new(&preset, &inputs, &vertices);
    let usd = out
        .extension()
        .and_then(|e| formats::usd::UsdFormat::of_extension(&e.to_string_lossy()));
    progress.stage(&format!("writing {}", out.display()));
    crate::files::write_atomically(&out, |writer| match usd {
        Some(format) => formats::usd::write_usd(writer, std::slice::from_ref(&strands), format),
        None => formats::cyhair::write_hair(writer, &strands),
    })?;
    drop(progress);
    eprintln!(
        "wrote {} strands x {} points to {}",
        preset.strands.count,
        preset.strands.segments + 1,
        out.display()
    );
    Ok(String::new())
}
