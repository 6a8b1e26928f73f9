//! The lights' views of the scene: orthographic projections that hold the
//! scene's bounds, and the three maps the camera passes read, one layer of
//! each for every light that casts shadows (the key, and the studio's rim:
//! `KEY_LIGHT` and `RIM_LIGHT` in shaders/shared/camera.wgsl).
//!
//! ```text
//!  head depth    Depth32Float   the heads, for the hair's and the skin's shadow
//!  hair depth    Depth32Float   the first hair the light meets
//!  deep opacity  2 Rgba16Float  opacity summed in eight layers behind that first hair
//! ```
//!
//! The rim's layer is drawn only under the studio rig, the one that has a
//! rim: lit from behind, voluminous hair is deep, and a rim shadowed only by
//! the skull's ellipsoid made the studio's afro and bangs glow 2.5 to 3
//! times as much as Cycles' rim (web/docs/shading.html).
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
/// The texels across the corner of its layer that the rim's maps fill. A
/// quarter of the key's: the rim is a fill light, and its maps at the key's
/// resolution, read in every fragment as the key's are, made lavapipe's
/// frame 1.3-1.45 times as long (`hairmesh bench --quick`; most of it the
/// per-fragment lookup, which is why the rim is read at the vertices); a
/// texel, about 0.2 cm, is still near a pixel of a whole-head view at 256 px.
pub const RIM_MAP_SIZE: u32 = 256;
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
    /// A light toward `light` (unit) from the scene of `settings`, looking
    /// at the centre of the scene's bounds from twice their radius, its
    /// frustum just holding them, drawn into the top left `texels` square
    /// of its maps' layer (the whole layer: [`SHADOW_MAP_SIZE`]). The
    /// projection itself lands in the corner, so the passes need no
    /// viewport and a lookup's texel is its uv times the layer's size.
    pub fn toward(settings: &RenderSettings, light: Vec3, texels: u32) -> Self {
        let (min, max) = settings.scene_bounds;
        let centre = (min + max) * 0.5;
        let radius = (max - min).length() * 0.5;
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
        // NDC [-1, 1] to [-1, 2f - 1] across and [1 - 2f, 1] up: uv [0, f].
        let f = texels as f32 / SHADOW_MAP_SIZE as f32;
        let corner = Mat4::from_translation(Vec3::new(f - 1.0, 1.0 - f, 0.0))
            * Mat4::from_scale(Vec3::new(f, f, 1.0));
        LightView {
            view_proj: corner * projection * view,
            texel_size: 2.0 * radius / texels as f32,
            opacity_layers: [0, 4].map(|first| {
                Vec4::from_slice(&OPACITY_LAYER_ENDS_CM[first..first + 4]) / (far - near)
            }),
            depth_range: far - near,
        }
    }
}

/// How many lights have maps: the key and the rim.
pub(super) const SHADOW_LIGHTS: u32 = 2;

/// One light's layer of each map, as the light passes draw them.
pub(super) struct LightTargets {
    pub hair_depth: wgpu::TextureView,
    pub head_depth: wgpu::TextureView,
    /// The near four deep opacity layers, then the far four.
    pub opacity: [wgpu::TextureView; 2],
}

/// The lights' maps and the bind groups that read them.
pub(super) struct ShadowMaps {
    /// The near four deep opacity layers, then the far four.
    opacity: [wgpu::Texture; 2],
    /// By light: [`KEY_LIGHT`], [`RIM_LIGHT`].
    pub targets: [LightTargets; SHADOW_LIGHTS as usize],
    /// The hair depth alone, for the deep opacity pass.
    pub light_depth_group: wgpu::BindGroup,
    /// Every map, for the camera passes.
    pub shadow_group: wgpu::BindGroup,
}

/// The key light's layer of the maps.
pub(super) const KEY_LIGHT: usize = 0;
/// The studio rim's layer of the maps.
pub(super) const RIM_LIGHT: usize = 1;

impl ShadowMaps {
    pub fn new(device: &wgpu::Device, layouts: &Layouts) -> Self {
        let texture = |label: &str, format| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size: wgpu::Extent3d {
                    width: SHADOW_MAP_SIZE,
                    height: SHADOW_MAP_SIZE,
                    depth_or_array_layers: SHADOW_LIGHTS,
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
        let hair_depth = texture("hair light depth", DEPTH_FORMAT);
        let head_depth = texture("head shadow", DEPTH_FORMAT);
        let opacity = ["deep opacity, near layers", "deep opacity, far layers"]
            .map(|label| texture(label, OPACITY_FORMAT));
        let layer = |texture: &wgpu::Texture, light: u32| {
            texture.create_view(&wgpu::TextureViewDescriptor {
                dimension: Some(wgpu::TextureViewDimension::D2),
                base_array_layer: light,
                array_layer_count: Some(1),
                ..Default::default()
            })
        };
        let targets = [KEY_LIGHT as u32, RIM_LIGHT as u32].map(|light| LightTargets {
            hair_depth: layer(&hair_depth, light),
            head_depth: layer(&head_depth, light),
            opacity: opacity.each_ref().map(|texture| layer(texture, light)),
        });
        let every_layer = |texture: &wgpu::Texture| {
            texture.create_view(&wgpu::TextureViewDescriptor {
                dimension: Some(wgpu::TextureViewDimension::D2Array),
                ..Default::default()
            })
        };
        let hair_depth_view = every_layer(&hair_depth);
        let head_depth_view = every_layer(&head_depth);
        let opacity_views = opacity.each_ref().map(every_layer);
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
            targets,
            light_depth_group,
            shadow_group,
        }
    }

    /// Fraction of each light's deep opacity map texels (the key's, then
    /// the rim's corner) whose deepest layer holds some hair opacity after
    /// the last frame: a check that hair shadows hair from both.
    pub fn opacity_coverage(&self, ctx: &GpuContext) -> Result<[f32; 2], GpuError> {
        let row = SHADOW_MAP_SIZE * 8;
        let layer_bytes = row as u64 * SHADOW_MAP_SIZE as u64;
        let size = layer_bytes * SHADOW_LIGHTS as u64;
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
        let coverage = |light: usize, texels: u32| {
            let layer = &bytes[light * layer_bytes as usize..][..layer_bytes as usize];
            // Each texel is four f16; any non-zero bit pattern in the last
            // one (other than the sign) is a positive opacity.
            let covered = layer
                .chunks_exact(row as usize)
                .take(texels as usize)
                .flat_map(|line| line.chunks_exact(8).take(texels as usize))
                .filter(|texel| u16::from_le_bytes([texel[6], texel[7]]) & 0x7fff != 0)
                .count();
            covered as f32 / (texels * texels) as f32
        };
        Ok([
            coverage(KEY_LIGHT, SHADOW_MAP_SIZE),
            coverage(RIM_LIGHT, RIM_MAP_SIZE),
        ])
    }
}
