//! The `hairmesh` command line: argument parsing (clap) and the commands.
//! Every failure is one line on stderr and a non-zero exit status.

use crate::preset::{builtin_presets, Preset, DEFAULT_PRESET};
use crate::strands::{generate, GeneratorInputs};
use crate::{cyhair, hairmesh::builtin};
use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "hairmesh",
    version,
    about = "Strand hair generated from hair meshes: presets, export and rendering",
    long_about = None
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// List the built-in presets, one per line: name, then a description.
    Presets,
    /// List the built-in hair meshes, one per line.
    Meshes,
    /// Print the resolved preset as JSON.
    Preset(LookArgs),
    /// Write the generated strands as a cyHair .hair file.
    Export {
        #[command(flatten)]
        look: LookArgs,
        /// Output file (.hair).
        #[arg(long)]
        out: PathBuf,
    },
    /// Print the hair mesh's size next to the size of the strands it generates.
    Info(LookArgs),
}

/// Selects a look: a preset, then `--set` overrides applied in order.
#[derive(Args, Clone)]
struct LookArgs {
    /// A built-in preset name (see `hairmesh presets`) or a preset JSON file.
    #[arg(long, default_value = DEFAULT_PRESET)]
    preset: String,
    /// Override one key, e.g. `--set curl.rotations=5` or `--set hair_mesh=bob`.
    /// The value is JSON; repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
}

impl LookArgs {
    fn resolve(&self) -> Result<Preset, String> {
        let mut preset = Preset::resolve(&self.preset).map_err(|e| e.to_string())?;
        for assignment in &self.set {
            preset = preset
                .with_assignment(assignment)
                .map_err(|e| e.to_string())?;
        }
        Ok(preset)
    }
}

/// Entry point of the binary.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
    }
}

fn run(command: Command) -> Result<(), String> {
    match command {
        Command::Presets => {
            for (name, description) in builtin_presets() {
                println!("{name:<10} {description}");
            }
        }
        Command::Meshes => {
            for name in builtin::NAMES {
                println!("{name:<10} {}", builtin::describe(name).unwrap_or(""));
            }
        }
        Command::Preset(look) => println!("{}", look.resolve()?.to_json_pretty()),
        Command::Export { look, out } => {
            let preset = look.resolve()?;
            let mesh = preset.load_hair_mesh().map_err(|e| e.to_string())?;
            let inputs = GeneratorInputs::new(&mesh, &preset);
            let vertices = generate(&inputs);
            let file = std::fs::File::create(&out)
                .map_err(|e| format!("cannot create {}: {e}", out.display()))?;
            let mut writer = std::io::BufWriter::new(file);
            cyhair::write_hair(
                &mut writer,
                preset.strands.count,
                preset.strands.segments,
                preset.strands.width,
                [0.3, 0.2, 0.1],
                &format!(
                    "hairmesh {} on {}",
                    env!("CARGO_PKG_VERSION"),
                    preset.hair_mesh
                ),
                vertices.iter().map(|v| v.position),
            )
            .and_then(|()| std::io::Write::flush(&mut writer))
            .map_err(|e| format!("cannot write {}: {e}", out.display()))?;
            eprintln!(
                "wrote {} strands x {} points to {}",
                preset.strands.count,
                preset.strands.segments + 1,
                out.display()
            );
        }
        Command::Info(look) => {
            let preset = look.resolve()?;
            let mesh = preset.load_hair_mesh().map_err(|e| e.to_string())?;
            let points = preset.strands.count as u64 * (preset.strands.segments as u64 + 1);
            let mesh_bytes = mesh.byte_size() as u64;
            let explicit_bytes = points * 12;
            println!(
                "hair mesh        {} ({} layers)",
                mesh.name,
                mesh.layer_count()
            );
            println!("hair mesh vertices {}", mesh.vertex_count());
            println!("hair mesh faces  {}", mesh.faces.len());
            println!("hair mesh bytes  {mesh_bytes}");
            println!("strands          {}", preset.strands.count);
            println!("strand vertices  {points}");
            println!("explicit bytes   {explicit_bytes} (positions only, as in a .hair file)");
            println!(
                "ratio            {:.0}x smaller as a hair mesh",
                explicit_bytes as f64 / mesh_bytes as f64
            );
        }
    }
    Ok(())
}
