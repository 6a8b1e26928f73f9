//! `hairmesh aa`: how far one real-time frame is from a supersampled render
//! of the same scene (the measurement of `shared/design/LOOK.md`).
//!
//! * The reference for a W x W frame is the scene rendered at 4W x 4W
//!   without level of detail and box-filtered down (each pixel the mean of
//!   a 4 x 4 block): 16x supersampling on top of the renderer's own MSAA.
//! * Hair pixels: the same reference with one strand differs from it by more
//!   than 0.01 in luminance.
//! * Error: the mean absolute RGB difference over hair pixels, in 1/255.
//! * Brightness: mean hair luminance of the frame over the reference's
//!   (Rec. 709 weights on the stored sRGB values).
//! * Shimmer: the mean hair-pixel luminance change between two views 0.3
//!   degrees of orbit apart, in the frame over the same in the reference.
//!   1.0 flickers no more than the supersampled picture.

use crate::headless::{CameraArg, Headless, HeadlessError, RenderOptions};
use crate::preset::Preset;
use image::RgbaImage;

/// Why anti-aliasing could not be measured.
#[derive(Debug, thiserror::Error)]
pub enum AaError {
    #[error(transparent)]
    Render(#[from] HeadlessError),
    #[error("frames and references differ in size")]
    SizeMismatch,
    #[error("no hair pixels in view")]
    NoHair,
}

/// Supersampling factor per side of the reference.
pub const SUPERSAMPLING: u32 = 4;
/// Orbit step between the two views of the shimmer figure, degrees.
pub const ORBIT_STEP_DEGREES: f32 = 0.3;
/// Luminance difference (0..1) from the one-strand render that marks hair.
const HAIR_THRESHOLD: f32 = 0.01;

/// The three figures, and how many pixels they are over.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct AaReport {
    /// Mean absolute RGB error on hair pixels, 1/255 units.
    pub error: f32,
    /// Mean hair luminance of the frame / of the reference.
    pub brightness: f32,
    /// Orbit-step change of the frame / of the reference.
    pub shimmer: f32,
    pub hair_pixels: usize,
}

/// Each output pixel the mean of a `factor` x `factor` block, in f32 RGB (0..1).
pub fn box_filter(image: &RgbaImage, factor: u32) -> Vec<[f32; 3]> {
    let (w, h) = (image.width() / factor, image.height() / factor);
    let mut out = vec![[0.0f32; 3]; (w * h) as usize];
    let scale = 1.0 / (255.0 * (factor * factor) as f32);
    for (x, y, pixel) in image.enumerate_pixels() {
        let (ox, oy) = (x / factor, y / factor);
        if ox < w && oy < h {
            let o = &mut out[(oy * w + ox) as usize];
            for c in 0..3 {
                o[c] += pixel[c] as f32 * scale;
            }
        }
    }
    out
}

/// Rec. 709 luminance of stored (sRGB) values in 0..1.
pub fn luminance(rgb: &[f32; 3]) -> f32 {
    0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2]
}

/// The figures for frames and references already rendered (`frame_a`,
/// `frame_b` at W; `reference_a`, `reference_b` and `one_strand` at 4W).
pub fn compare(
    frame_a: &RgbaImage,
    frame_b: &RgbaImage,
    reference_a: &RgbaImage,
    reference_b: &RgbaImage,
    one_strand: &RgbaImage,
) -> Result<AaReport, AaError> {
    let frame_a = box_filter(frame_a, 1);
    let frame_b = box_filter(frame_b, 1);
    let reference_a = box_filter(reference_a, SUPERSAMPLING);
    let reference_b = box_filter(reference_b, SUPERSAMPLING);
    let bare = box_filter(one_strand, SUPERSAMPLING);
    if [&frame_b, &reference_a, &reference_b, &bare]
        .iter()
        .any(|image| image.len() != frame_a.len())
    {
        return Err(AaError::SizeMismatch);
    }
    let (mut error, mut lum_frame, mut lum_reference, mut change_frame, mut change_reference) =
        (0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let mut hair_pixels = 0usize;
    for i in 0..frame_a.len() {
        if (luminance(&reference_a[i]) - luminance(&bare[i])).abs() <= HAIR_THRESHOLD {
            continue;
        }
        hair_pixels += 1;
        error += (0..3)
            .map(|c| (frame_a[i][c] - reference_a[i][c]).abs() as f64)
            .sum::<f64>()
            / 3.0;
        lum_frame += luminance(&frame_a[i]) as f64;
        lum_reference += luminance(&reference_a[i]) as f64;
        change_frame += (luminance(&frame_b[i]) - luminance(&frame_a[i])).abs() as f64;
        change_reference += (luminance(&reference_b[i]) - luminance(&reference_a[i])).abs() as f64;
    }
    if hair_pixels == 0 {
        return Err(AaError::NoHair);
    }
    let n = hair_pixels as f64;
    Ok(AaReport {
        error: (error / n * 255.0) as f32,
        brightness: (lum_frame / lum_reference.max(1e-12)) as f32,
        shimmer: (change_frame / change_reference.max(1e-12)) as f32,
        hair_pixels,
    })
}

/// Renders `preset` as a `size` x `size` frame drawn with `options` (as the
/// viewer draws it) and its supersampled reference, and compares them.
pub fn measure(
    preset: &Preset,
    size: u32,
    camera: CameraArg,
    options: &RenderOptions,
) -> Result<AaReport, AaError> {
    let stepped = CameraArg {
        yaw: camera.yaw + ORBIT_STEP_DEGREES,
        ..camera
    };
    let reference_options = RenderOptions {
        frame: crate::gpu::FrameOptions {
            lod: None,
            ..options.frame
        },
        ..*options
    };
    let big = (size * SUPERSAMPLING, size * SUPERSAMPLING);
    let mut gpu = Headless::new()?;
    let frame_a = gpu.render(preset, (size, size), camera, options)?;
    let frame_b = gpu.render(preset, (size, size), stepped, options)?;
    let reference_a = gpu.render(preset, big, camera, &reference_options)?;
    let reference_b = gpu.render(preset, big, stepped, &reference_options)?;
    // The scene without its hair but one strand: what is not hair.
    let mut bare = preset.clone();
    bare.strands.count = 1;
    let one_strand = gpu.render(&bare, big, camera, &reference_options)?;
    compare(&frame_a, &frame_b, &reference_a, &reference_b, &one_strand)
}
