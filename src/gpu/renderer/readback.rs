//! Reading an image back from the GPU: a texture copied into a mapped
//! staging buffer, its rows unpadded. Both renderers' `render_to_image`
//! (the CLI, the tests) end here.

use crate::gpu::generator::map_and_read;
use crate::gpu::{GpuContext, GpuError};

/// Finishes `encoder` with a copy of `texture` (RGBA8, `width` x `height`)
/// and reads it back, rows top to bottom.
pub fn read_texture(
    ctx: &GpuContext,
    mut encoder: wgpu::CommandEncoder,
    texture: &wgpu::Texture,
    width: u32,
    height: u32,
) -> Result<Vec<u8>, GpuError> {
    let padded_row = (width * 4).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT)
        * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let size = padded_row as u64 * height as u64;
    let staging = ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("image readback"),
        size,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    encoder.copy_texture_to_buffer(
        texture.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &staging,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded_row),
                rows_per_image: Some(height),
            },
        },
        wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
    );
    ctx.queue.submit([encoder.finish()]);
    let padded = map_and_read(ctx, &staging, size)?;
    let mut pixels = Vec::with_capacity((width * height * 4) as usize);
    for row in padded.chunks_exact(padded_row as usize) {
        pixels.extend_from_slice(&row[..width as usize * 4]);
    }
    Ok(pixels)
}
