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

/// Writes `frames` (all one size) to `path` as an animated PNG (APNG, which
/// every current browser plays) looping forever, `delay_ms` a frame. APNG
/// keeps the hair's full colour where a GIF's 256 would band it.
pub fn write_animated_png(
    path: &Path,
    frames: &[image::RgbaImage],
    delay_ms: u16,
) -> Result<(), CliError> {
    let Some(first) = frames.first() else {
        return Err(CliError::Usage("an animation needs a frame".into()));
    };
    files::write_atomically(path, |writer| {
        let mut encoder = png::Encoder::new(writer, first.width(), first.height());
        encoder.set_color(png::ColorType::Rgba);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_compression(png::Compression::High);
        let animated = encoder
            .set_animated(frames.len() as u32, 0)
            .and_then(|()| encoder.set_frame_delay(delay_ms, 1000));
        animated.map_err(std::io::Error::other)?;
        let mut png = encoder.write_header().map_err(std::io::Error::other)?;
        for frame in frames {
            png.write_image_data(frame.as_raw())
                .map_err(std::io::Error::other)?;
        }
        png.finish().map_err(std::io::Error::other)
    })?;
    Ok(())
}
