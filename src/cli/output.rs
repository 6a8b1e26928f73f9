//! Writing a command's files: every one through the atomic path.

use super::error::CliError;
use crate::files;
use std::path::Path;

/// Writes `image` to `path` as a PNG.
pub fn write_png(path: &Path, image: &image::RgbaImage) -> Result<(), CliError> {
    files::write_atomically(path, |writer| {
        image
            .write_to(writer, image::ImageFormat::Png)
            .map_err(std::io::Error::other)
    })?;
    Ok(())
}

/// Writes `bytes` to `path` atomically.
pub fn write_bytes(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    files::write_atomically(path, |writer| std::io::Write::write_all(writer, bytes))?;
    Ok(())
}
