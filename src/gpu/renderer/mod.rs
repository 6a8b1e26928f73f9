//! The hair renderer: deep opacity shadows from a key light, then the
//! backdrop, the heads and camera-facing hair ribbons, blended without
//! sorting and composited per MSAA sample.
//!
//! ```text
//!  pass 1  head shadow    heads from the light                   -> Depth32Float 1024²       shadows.rs
//!  pass 2  hair depth     hair ribbons facing the light          -> Depth32Float 1024²       (first hair)
//!  pass 3  deep opacity   hair ribbons, additive                 -> Rgba16Float 1024², 4 layers
//!  pass 4  opaque         backdrop, heads (4x MSAA)              -> colour, depth (per sample) head.rs
//!  pass 5  hair           ribbons, weighted blended OIT (4x MSAA) -> Rgba16Float sums, R16Float product  hair.rs
//!  pass 6  composite      hair over the opaque colour, per sample -> MSAA resolve -> final   composite.rs
//! ```
//!
//! Where things are: `passes.rs` opens each pass's attachments and asks the
//! primitives to draw in its phase; `hair.rs` (the ribbons) and `head.rs`
//! (heads and backdrop) hold one pipeline per phase they take part in;
//! `shadows.rs` the light's projection and maps; `composite.rs` the
//! camera's targets and the resolve; `pipeline.rs` the formats, layouts and
//! the one pipeline builder. The fibre's lobes are in
//! `shaders/shading/fibre.wgsl`, their Rust mirror in `crate::shading`; the
//! structs shared with WGSL in `crate::layout`, the bindings in
//! `crate::gpu::bindings`.
//!
//! Hair is a translucent mass of fibres far thinner than a pixel. Each
//! ribbon is drawn at least [`DEFAULT_MIN_PIXEL_WIDTH`] pixels wide and its
//! fragments carry the fraction of that width the strand really covers as
//! alpha; weighted blended order-independent transparency (McGuire and
//! Bavoil 2013) sums them in any order, with weights that fall off with
//! depth so the outer hair dominates. One pass, no sorting, cost linear in
//! the fragments drawn: the coverage of a pixel then matches a supersampled
//! render instead of every strand covering whole samples (see `hairmesh aa`).
//! The shadow passes weight each fragment by the width it really covers,
//! so opacity stays physically proportioned.
//!
//! Hair vertices are pulled from the generator's storage buffer; nothing is
//! copied through the CPU. Each pass draws the hair with one draw per level
//! of detail (at most [`crate::lod::MAX_LEVELS`]) and the heads with one
//! instanced draw, whatever the number of characters: per-character
//! colours, widths and head transforms come from storage and instance
//! buffers.

mod composite;
pub mod fallback;
mod hair;
mod head;
mod passes;
mod pipeline;
mod shadows;

pub use self::composite::FrameTargets;
pub use self::hair::{level_shadow_stride, shadow_stride};
pub use self::head::head_vertices;
pub use self::pipeline::COLOR_FORMAT;
pub use self::shadows::SHADOW_MAP_SIZE;
pub use crate::camera::LightDirection;
pub use crate::layout::{DrawUniform, FrameUniforms, HeadInstance, HeadVertex};
pub use crate::preset::srgb_to_linear;

use super::{GpuContext, GpuError, GpuStrands};
use crate::camera::OrbitCamera;
use crate::gpu::bindings::render as slots;
use crate::hairmesh::HairMesh;
use glam::Vec3;

/// The camera's view of one frame.
pub type Camera = OrbitCamera;

/// Everything about a frame that is not geometry (the looks of the
/// characters are in the scene's data).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderSettings {
    pub width: u32,
    pub height: u32,
    pub camera: Camera,
    /// Narrowest a ribbon is drawn, in pixels.
    pub min_pixel_width: f32,
    /// The box the light's shadow map must cover (hair and head).
    pub scene_bounds: (Vec3, Vec3),
    /// Where the key light comes from.
    pub light: LightDirection,
}

impl RenderSettings {
    /// A frame of `width` x `height` of `scene_bounds` seen by `camera`,
    /// with the default ribbon width and key light.
    pub fn new(width: u32, height: u32, camera: Camera, scene_bounds: (Vec3, Vec3)) -> Self {
        RenderSettings {
            width,
            height,
            camera,
            min_pixel_width: DEFAULT_MIN_PIXEL_WIDTH,
            scene_bounds,
            light: LightDirection::default(),
        }
    }
}

/// Narrowest a ribbon is drawn, in pixels: wide enough that a strand's
/// coverage is spread smoothly over the pixels it crosses (its alpha is
/// the rest), narrow enough to stay sharp.
pub const DEFAULT_MIN_PIXEL_WIDTH: f32 = 1.0;
/// Depth over which the hair's blend weights fall by e, cm: about the
/// depth into a head of hair that a viewer sees.
const OIT_DEPTH_SCALE_CM: f32 = 1.5;
/// Radiance of a white Lambertian surface facing the key light.
const LIGHT_INTENSITY: f32 = 2.2;
/// The skin's albedo, sRGB.
const SKIN_SRGB: [f32; 3] = [0.80, 0.60, 0.50];

/// Generated strands and the bind group that exposes them to the ribbons.
#[derive(Clone, Copy)]
pub struct DrawnStrands<'a> {
    pub strands: &'a GpuStrands,
    pub bind_group: &'a wgpu::BindGroup,
}

/// The renderer's GPU objects; one per device, reusable across frames.
pub struct Renderer {
    layouts: pipeline::Layouts,
    frame_buffer: wgpu::Buffer,
    frame_group: wgpu::BindGroup,
    hair: hair::HairDraw,
    head: head::HeadDraw,
    shadows: shadows::ShadowMaps,
    composite: composite::Composite,
    pub sample_count: u32,
    pub color_format: wgpu::TextureFormat,
}

impl Renderer {
    /// Builds the pipelines for `color_format` (sRGB natively; the web canvas
    /// passes its own format and the shaders encode sRGB themselves).
    pub fn new(ctx: &GpuContext, color_format: wgpu::TextureFormat) -> Self {
        let device = &ctx.device;
        let sample_count = ctx.msaa_samples;
        let layouts = pipeline::Layouts::new(device, sample_count);
        let frame_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("frame uniforms"),
            size: std::mem::size_of::<FrameUniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let frame_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("frame"),
            layout: &layouts.frame,
            entries: &[wgpu::BindGroupEntry {
                binding: slots::FRAME.binding,
                resource: frame_buffer.as_entire_binding(),
            }],
        });
        Renderer {
            hair: hair::HairDraw::new(device, &layouts, sample_count),
            head: head::HeadDraw::new(
                device,
                &layouts.frame,
                Some(&layouts.shadows),
                color_format,
                sample_count,
            ),
            shadows: shadows::ShadowMaps::new(device, &layouts),
            composite: composite::Composite::new(device, &layouts, color_format, sample_count),
            layouts,
            frame_buffer,
            frame_group,
            sample_count,
            color_format,
        }
    }

    /// Tints the scalp under the roots of up to four hair meshes (scalp
    /// channels 0-3, chosen per head by [`HeadInstance`]) with the hair
    /// colour, and draws their ties.
    pub fn set_scalps(&mut self, ctx: &GpuContext, meshes: &[&HairMesh]) {
        self.head.set_scalps(ctx, meshes);
    }

    /// Tints the scalp near `roots` (a groom's roots: channel 0), no ties.
    pub fn set_scalp_roots(&mut self, ctx: &GpuContext, roots: &[Vec3]) {
        self.head.set_scalp_roots(ctx, &[roots.to_vec()], &[]);
    }

    /// The heads to draw (one per character).
    pub fn set_heads(&mut self, ctx: &GpuContext, heads: &[HeadInstance]) {
        self.head.set_heads(ctx, heads);
    }

    /// Binds a frame's strands (vertices, records, characters) for drawing;
    /// rebuild it when the strands' buffers change.
    pub fn strands_bind_group(&self, ctx: &GpuContext, strands: &GpuStrands) -> wgpu::BindGroup {
        self.hair.bind_group(&ctx.device, &self.layouts, strands)
    }

    /// The uniforms of a frame.
    pub fn frame_uniforms(&self, settings: &RenderSettings, encode_srgb: bool) -> FrameUniforms {
        frame_uniforms(settings, encode_srgb)
    }

    /// Records the light passes (when `update_shadows`) and the camera
    /// passes into `encoder`, drawing into `targets`. With `timestamps`,
    /// writes query 2 at the start of the first pass and 3 at the end of the last.
    #[allow(clippy::too_many_arguments)]
    pub fn encode(
        &self,
        ctx: &GpuContext,
        encoder: &mut wgpu::CommandEncoder,
        hair: DrawnStrands<'_>,
        uniforms: &FrameUniforms,
        targets: &FrameTargets,
        update_shadows: bool,
        timestamps: Option<&wgpu::QuerySet>,
    ) {
        ctx.queue
            .write_buffer(&self.frame_buffer, 0, bytemuck::bytes_of(uniforms));
        self.hair.write_draw_uniforms(&ctx.queue, hair.strands);
        // The shadow maps depend on the strands and the light only, not on
        // the camera: a viewer that only orbits keeps them.
        if update_shadows {
            passes::encode_light_passes(self, encoder, hair, timestamps);
        }
        let start = (!update_shadows).then_some(timestamps).flatten();
        passes::encode_camera_passes(self, encoder, hair, targets, start, timestamps);
    }

    /// (hair draws, head draws) recorded since the last call: what a frame
    /// really cost in draw calls, for the stats and the tests.
    pub fn take_draw_counts(&self) -> (u32, u32) {
        (self.hair.take_draws(), self.head.take_draws())
    }

    /// Fraction of deep opacity map texels whose deepest layer holds some
    /// hair opacity after the last frame: a check that hair shadows hair.
    pub fn opacity_coverage(&self, ctx: &GpuContext) -> Result<f32, GpuError> {
        self.shadows.opacity_coverage(ctx)
    }

    /// Renders one frame of already generated strands into an RGBA8 image
    /// (rows top to bottom, sRGB).
    pub fn render_to_image(
        &self,
        ctx: &GpuContext,
        strands: &GpuStrands,
        settings: &RenderSettings,
    ) -> Result<Vec<u8>, GpuError> {
        let targets = FrameTargets::new(ctx, self, settings.width, settings.height);
        let group = self.strands_bind_group(ctx, strands);
        let uniforms = self.frame_uniforms(settings, false);
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        let hair = DrawnStrands {
            strands,
            bind_group: &group,
        };
        self.encode(ctx, &mut encoder, hair, &uniforms, &targets, true, None);
        self.read_image(ctx, encoder, &targets)
    }

    /// Finishes `encoder` with a copy of `targets`' image and reads it back
    /// (RGBA8, rows top to bottom).
    pub fn read_image(
        &self,
        ctx: &GpuContext,
        encoder: wgpu::CommandEncoder,
        targets: &FrameTargets,
    ) -> Result<Vec<u8>, GpuError> {
        read_texture(
            ctx,
            encoder,
            &targets.resolved,
            targets.width,
            targets.height,
        )
    }
}

/// The frame's uniforms for `settings` (the camera, the light's view,
/// the constants of the look); `encode_srgb` where the target format does
/// not encode sRGB itself (the web canvas).
pub fn frame_uniforms(settings: &RenderSettings, encode_srgb: bool) -> FrameUniforms {
    let camera = &settings.camera;
    let aspect = settings.width as f32 / settings.height as f32;
    let (min, max) = settings.scene_bounds;
    let radius = (max - min).length() * 0.5;
    let light = shadows::LightView::new(settings);
    FrameUniforms {
        view_proj: camera.projection(aspect) * camera.view(),
        light_view_proj: light.view_proj,
        eye: camera.eye(),
        encode_srgb: encode_srgb as u32,
        light_dir: settings.light.to_vector(),
        light_intensity: LIGHT_INTENSITY,
        skin_color: Vec3::from_array(SKIN_SRGB.map(srgb_to_linear)),
        nearest_hair_distance: (camera.eye().distance((min + max) * 0.5) - radius).max(0.0),
        opacity_layers: light.opacity_layers,
        pixel_size: camera.pixel_size_at_unit_distance(settings.height),
        light_texel_size: light.texel_size,
        tip_width_fraction: crate::layout::TIP_WIDTH_FRACTION,
        strand_opacity: hair::STRAND_OPACITY,
        min_pixel_width: settings.min_pixel_width,
        oit_depth_scale: OIT_DEPTH_SCALE_CM,
        light_depth_range: light.depth_range,
        _pad: 0.0,
    }
}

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
    let padded = super::generator::map_and_read(ctx, &staging, size)?;
    let mut pixels = Vec::with_capacity((width * height * 4) as usize);
    for row in padded.chunks_exact(padded_row as usize) {
        pixels.extend_from_slice(&row[..width as usize * 4]);
    }
    Ok(pixels)
}
