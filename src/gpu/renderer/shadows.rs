//! The light's view of the scene: an orthographic projection that holds
//! the scene's bounds, and the three maps the camera passes read.
//!
//! ```text
//!  head depth    Depth32Float   the heads, for the hair's and the skin's shadow
//!  hair depth    Depth32Float   the first hair the light meets
//!  deep opacity  2 Rgba16Float  opacity summed in eight layers behind that first hair
//! ```
//!
//! Light reaching a point is the hair's transmittance from the deep opacity
//! map (Yuksel and Keyser 2008) times the head's shadow-map visibility.
//! Keeping the opaque head out of the opacity layers matters: a receiver
//! must not count its own surface as occluder, which the layers
//! (centimetres thick) cannot tell apart.

use super::pipeline::{Layouts, DEPTH_FORMAT, OPACITY_FORMAT};
use super::settings::RenderSettings;
use crate::gpu::bindings::render as slots;
use crate::gpu::generator::map_and_read;
use crate::gpu::{GpuContext, GpuError};
use glam::{Mat4, Vec3, Vec4};

/// Resolution of the light's depth and deep opacity maps.
pub const SHADOW_MAP_SIZE: u32 = 1024;
/// Ends of the eight deep opacity layers, in cm past the first surface
/// the light sees: thin near the surface where the shadow gradient is
/// steep, and reaching through a head's depth of hair, since hair lit from
/// behind is seen through all of it. Measured against shadow rays traced
/// through every strand (`tests/shadow_reference.py` on a curly bob lit
/// from behind, 3000 strand points): four layers ending at 7 cm let 3.3
/// times the traced light through to hair 10 to 20 cm deep (every point
/// past the last layer gets only its opacity); these eight, 0.9 times.
/// Past the first 2 cm they stay within 20% of the traced light over all
/// strand points; on the points the camera sees, within 10% but at 10-20
/// cm (1.5 times; four layers: 3.4 times).
const OPACITY_LAYER_ENDS_CM: [f32; 8] = [0.25, 0.6, 1.2, 2.2, 4.0, 7.0, 12.0, 24.0];

/// Where the light sees the scene from, as the shaders need it.
pub(super) struct LightView {
    pub view_proj: Mat4,
    /// A shadow map texel's size, cm.
    pub texel_size: f32,
    /// [`OPACITY_LAYER_ENDS_CM`] in the projection's depth units: the
    /// near four, then the far four.
    pub opacity_layers: [Vec4; 2],
    /// Far minus near, cm: one unit of the projection's depth.
    pub depth_range: f32,
}

impl LightView {
    /// The key light of `settings`, looking at the centre of the scene's
    /// bounds from twice their radius, its frustum just holding them.
    pub fn new(settings: &RenderSettings) -> Self {
        let (min, max) = settings.scene_bounds;
        let centre = (min + max) * 0.5;
        let radius = (max - min).length() * 0.5;
        let light = settings.light.to_vector();
        let eye = centre + light * (radius * 2.0);
        let up = if light.y.abs() > 0.95 {
            Vec3::Z
        } else {
            Vec3::Y
        };
        let view = glam::camera::rh::view::look_at_mat4(eye, centre, up);
        let (near, far) = (radius * 0.9, radius * 3.1);
        let projection = glam::camera::rh::proj::directx::orthographic(
            -radius, radius, -radius, radius, near, far,
        );
        LightView {
            view_proj: projection * view,
            texel_size: 2.0 * radius / SHADOW_MAP_SIZE as f32,
            opacity_layers: [0, 4].map(|first| {
                Vec4::from_slice(&OPACITY_LAYER_ENDS_CM[first..first + 4]) / (far - near)
            }),
            depth_range: far - near,
        }
    }
}

/// The light's maps and the bind groups that read them.
pub(super) struct ShadowMaps {
    /// The near four layers, then the far four.
    opacity: [wgpu::Texture; 2],
    pub hair_depth_view: wgpu::TextureView,
    pub head_depth_view: wgpu::TextureView,
    pub opacity_views: [wgpu::TextureView; 2],
    /// The hair depth alone, for the deep opacity pass.
    pub light_depth_group: wgpu::BindGroup,
    /// Every map, for the camera passes.
    pub shadow_group: wgpu::BindGroup,
}

impl ShadowMaps {
    pub fn new(device: &wgpu::Device, layouts: &Layouts) -> Self {
        let texture = |label: &str, format| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size: wgpu::Extent3d {
                    width: SHADOW_MAP_SIZE,
                    height: SHADOW_MAP_SIZE,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                    | wgpu::TextureUsages::TEXTURE_BINDING
                    | wgpu::TextureUsages::COPY_SRC,
                view_formats: &[],
            })
        };
        let hair_depth_view =
            texture("hair light depth", DEPTH_FORMAT).create_view(&Default::default());
        let head_depth_view = texture("head shadow", DEPTH_FORMAT).create_view(&Default::default());
        let opacity = ["deep opacity, near layers", "deep opacity, far layers"]
            .map(|label| texture(label, OPACITY_FORMAT));
        let opacity_views = [0, 1].map(|i| opacity[i].create_view(&Default::default()));
        let view_entry = |slot: crate::gpu::bindings::Slot, view| wgpu::BindGroupEntry {
            binding: slot.binding,
            resource: wgpu::BindingResource::TextureView(view),
        };
        let light_depth_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("light depth"),
            layout: &layouts.light_depth,
            entries: &[view_entry(slots::HAIR_DEPTH, &hair_depth_view)],
        });
        let shadow_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("shadows"),
            layout: &layouts.shadows,
            entries: &[
                view_entry(slots::OPACITY_MAP, &opacity_views[0]),
                view_entry(slots::OPACITY_MAP_FAR, &opacity_views[1]),
                view_entry(slots::HAIR_DEPTH, &hair_depth_view),
                view_entry(slots::HEAD_DEPTH, &head_depth_view),
            ],
        });
        ShadowMaps {
            opacity,
            hair_depth_view,
            head_depth_view,
            opacity_views,
            light_depth_group,
            shadow_group,
        }
    }

    /// Fraction of deep opacity map texels whose deepest layer holds some
    /// hair opacity after the last frame: a check that hair shadows hair.
    pub fn opacity_coverage(&self, ctx: &GpuContext) -> Result<f32, GpuError> {
        let row = SHADOW_MAP_SIZE * 8;
        let size = row as u64 * SHADOW_MAP_SIZE as u64;
        let staging = ctx.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("opacity readback"),
            size,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        let deepest = &self.opacity[1];
        encoder.copy_texture_to_buffer(
            deepest.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &staging,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(row),
                    rows_per_image: Some(SHADOW_MAP_SIZE),
                },
            },
            deepest.size(),
        );
        ctx.queue.submit([encoder.finish()]);
        let bytes = map_and_read(ctx, &staging, size)?;
        // Each texel is four f16; any non-zero bit pattern in the last one
        // (other than the sign) is a positive opacity.
        let covered = bytes
            .chunks_exact(8)
            .filter(|texel| u16::from_le_bytes([texel[6], texel[7]]) & 0x7fff != 0)
            .count();
        Ok(covered as f32 / (SHADOW_MAP_SIZE * SHADOW_MAP_SIZE) as f32)
    }
}
