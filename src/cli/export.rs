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
}

pub fn run(args: ExportArgs) -> Result<String, CliError> {
    let ExportArgs { look, out, on } = args;
    let preset = look.resolve()?;
    crate::files::check_output(
        "--out",
        &out,
        &["hair", "usda", "usdc", "usd", "usdz"],
        &look.input_files(&preset),
    )?;
    let mesh = formats::preset_hair_mesh(&preset)?;
    let inputs = GeneratorInputs::new(&mesh, &preset);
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
