//! What a command can fail with: each module's own error, or a combination
//! of options that does not apply. The binary prints it as one line.

use crate::files::OutputError;
use crate::formats::groom::GroomError;
use crate::preset::PresetError;
use thiserror::Error;

/// A failed command.
#[derive(Debug, Error)]
pub enum CliError {
    /// A look's `--preset` or `--set` refused; `argument` names it.
    #[error("{argument}: {source}")]
    Look {
        argument: String,
        source: PresetError,
    },
    #[error(transparent)]
    Preset(#[from] PresetError),
    #[error(transparent)]
    Output(#[from] OutputError),
    #[error(transparent)]
    Groom(#[from] GroomError),
    #[error(transparent)]
    Render(#[from] crate::headless::HeadlessError),
    #[error(transparent)]
    Gpu(#[from] crate::gpu::GpuError),
    #[error(transparent)]
    Fit(#[from] crate::fit::FitError),
    #[error(transparent)]
    Aa(#[from] crate::aa::AaError),
    #[error(transparent)]
    Bench(#[from] crate::bench::BenchError),
    /// Options that do not go together (`--groom` with `--scene crowd`).
    #[error("{0}")]
    Usage(String),
    #[error("cannot write to standard output: {0}")]
    Stdout(std::io::Error),
}
