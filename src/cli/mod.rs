//! The `hairmesh` command line: argument parsing (clap) and the commands,
//! a file each. Every failure is one line on stderr and a non-zero exit
//! status.
//!
//! ```text
//!  main ─ Cli::parse ─ run(Command) ─┬─ look.rs     presets, meshes, preset, info
//!                                    ├─ export.rs   strands to .hair / .usda / .usdz
//!                                    ├─ render.rs   look, crowd or groom to .png (headless)
//!                                    ├─ groom.rs    what a groom file holds
//!                                    ├─ fit.rs      hair mesh + preset fitted to a groom
//!                                    ├─ mesh.rs     hair mesh to .json / .obj / .png
//!                                    ├─ aa.rs       anti-aliasing against supersampling
//!                                    ├─ simulate.rs the hair mesh in motion; the colliders as OBJ
//!                                    └─ bench       crate::bench
//! ```
//!
//! Shared options and value parsers are in `args.rs`, the error type in
//! `error.rs`, atomic file output in `output.rs`, the terminal's progress
//! spinner in `progress.rs`.

mod aa;
mod args;
mod error;
mod export;
mod fit;
mod groom;
mod look;
mod mesh;
mod output;
mod progress;
mod render;
mod simulate;

pub use error::CliError;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "hairmesh",
    version,
    about = "Strand hair generated from hair meshes: presets, export and rendering",
    long_about = None
)]
struct Cli {
    /// No progress on the terminal (it is never drawn when standard error
    /// is not a terminal).
    #[arg(long, global = true)]
    quiet: bool,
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
    Preset(args::LookArgs),
    /// Write the generated strands as a cyHair .hair file or USD
    /// BasisCurves (.usda, binary .usdc or .usd, or a .usdz package), by the
    /// output's extension.
    Export(export::ExportArgs),
    /// Render the look to a PNG, headless (any Vulkan adapter, lavapipe included).
    Render(render::RenderArgs),
    /// Read a groom file (.hair, USD, TressFX .tfx, USC-HairSalon .data) and
    /// report what it holds: strands, points, up axis, units and size as
    /// `render --groom` would place it.
    Groom(groom::GroomReportArgs),
    /// Fit a hair mesh and a preset to a groom (any format `groom` reads):
    /// the preset, generated, gives back hair like the groom's; prints how close.
    Fit(fit::FitArgs),
    /// Convert a hair mesh (a built-in name, or a .json or .obj file, either
    /// gzip'd as .gz) to hair mesh JSON or OBJ, by the output's extension.
    Mesh(mesh::MeshArgs),
    /// Simulate the look's hair mesh through a motion (still, turn, nod,
    /// walk, wind) and report each frame: kinetic energy, the deepest point
    /// inside the head, the largest column stretch, inverted prisms.
    Simulate(simulate::SimulateArgs),
    /// Write the built-in bust (head, neck and shoulders: what is drawn and
    /// what the dynamics collide with) as OBJ.
    Head(simulate::HeadArgs),
    /// Time generation and drawing of 1, 10 and 100 characters, with and
    /// without LOD, on the fly and from stored (explicit) strands.
    Bench(crate::bench::BenchArgs),
    /// Print the hair mesh's size next to the size of the strands it generates.
    Info(args::LookArgs),
    /// Measure anti-aliasing: a SIZE x SIZE frame as the viewer draws it
    /// against the same scene rendered 4x larger and box-filtered down
    /// (mean error on hair pixels, brightness ratio, orbit-step shimmer).
    Aa(aa::AaArgs),
}

/// Entry point of the binary.
pub fn main() -> ExitCode {
    // Mesa's Vulkan drivers complain on stderr when XDG_RUNTIME_DIR is unset
    // (as in containers and CI), although headless rendering never uses it.
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        std::env::set_var("XDG_RUNTIME_DIR", std::env::temp_dir());
    }
    // A write past a file size limit (`ulimit -f`) then fails with EFBIG,
    // which the atomic writer reports and cleans up after, instead of the
    // signal killing the process with a temporary file left behind.
    #[cfg(unix)]
    // SAFETY: setting a signal's disposition to "ignore" before any other
    // thread exists has no preconditions.
    unsafe {
        libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
    }
    // clap's usage errors end in a blank line and a hint: one line, as
    // every other error (help and --version print as clap prints them).
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => e.exit(),
        Err(e) => {
            let text = e.to_string();
            eprintln!(
                "{}",
                text.lines().next().unwrap_or("error: invalid arguments")
            );
            return ExitCode::from(2);
        }
    };
    progress::set_quiet(cli.quiet);
    match run(cli.command).and_then(|text| print_stdout(&text)) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
    }
}

/// Writes a command's report to standard output. A reader that stopped
/// reading (`hairmesh preset | head -c 10`) is not an error: it has what it
/// wanted. Any other failure (a full disk) is one, named.
fn print_stdout(text: &str) -> Result<(), CliError> {
    use std::io::Write;
    let mut stdout = std::io::stdout().lock();
    match stdout
        .write_all(text.as_bytes())
        .and_then(|()| stdout.flush())
    {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(CliError::Stdout(e)),
        _ => Ok(()),
    }
}

/// Runs `command`; returns what it prints on standard output (progress and
/// notes go to standard error as they happen).
fn run(command: Command) -> Result<String, CliError> {
    match command {
        Command::Presets => Ok(look::presets()),
        Command::Meshes => Ok(look::meshes()),
        Command::Preset(look) => look::preset(&look),
        Command::Export(args) => export::run(args),
        Command::Render(args) => render::run(args),
        Command::Groom(args) => groom::run(args),
        Command::Fit(args) => fit::run(args),
        Command::Mesh(args) => mesh::run(args),
        Command::Bench(args) => Ok(crate::bench::run(&args)?),
        Command::Simulate(args) => simulate::run(args),
        Command::Head(args) => simulate::head(args),
        Command::Info(look) => look::info(&look),
        Command::Aa(args) => aa::run(args),
    }
}
