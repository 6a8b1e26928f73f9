//! The [`Renderer`]: its GPU objects, one set per device, built from the
//! pieces below it (the ribbons of `strands.rs`, the heads of `head.rs`,
//! the light's maps of `shadows.rs`, the composite of `composite.rs`), and
//! what a viewer sets between frames. Recording a frame is `passes.rs`'s
//! `impl Renderer`, above this file.

use super::composite::{Composite, FrameTargets};
use super::head::HeadDraw;
use super::pipeline::Layouts;
use super::settings::RenderSettings;
use super::shadows::ShadowMaps;
use super::strands::HairDraw;
use super::uniforms::frame_uniforms;
use crate::gpu::bindings::render as slots;
use crate::gpu::{GpuContext, GpuError, GpuStrands};
use crate::hairmesh::HairMesh;
use crate::layout::{FrameUniforms, HeadInstance};
use glam::Vec3;

/// The renderer's GPU objects; one per device, reusable across frames.
pub struct Renderer {
    pub(super) layouts: Layouts,
    pub(super) frame_buffer: wgpu::Buffer,
    pub(super) frame_group: wgpu::BindGroup,
    /// The frame's uniforms as the rim's light passes see them (the rim's
    /// view in the light's place).
    pub(super) rim_frame_buffer: wgpu::Buffer,
    pub(super) rim_frame_group: wgpu::BindGroup,
    pub(super) hair: HairDraw,
    pub(super) head: HeadDraw,
    pub(super) shadows: ShadowMaps,
    pub(super) composite: Composite,
    pub sample_count: u32,
    pub color_format: wgpu::TextureFormat,
}

impl Renderer {
    /// Builds the pipelines for `color_format` (sRGB natively; the web canvas
    /// passes its own format and the shaders encode sRGB themselves).
    pub fn new(ctx: &GpuContext, color_format: wgpu::TextureFormat) -> Self {
        let device = &ctx.device;
        let sample_count = ctx.msaa_samples;
        let layouts = Layouts::new(device, sample_count);
        let uniform_buffer = |label| {
            let buffer = device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: std::mem::size_of::<FrameUniforms>() as u64,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some(label),
                layout: &layouts.frame,
                entries: &[wgpu::BindGroupEntry {
                    binding: slots::FRAME.binding,
                    resource: buffer.as_entire_binding(),
                }],
            });
            (buffer, group)
        };
        let (frame_buffer, frame_group) = uniform_buffer("frame uniforms");
        let (rim_frame_buffer, rim_frame_group) = uniform_buffer("frame uniforms, rim light");
        Renderer {
            hair: HairDraw::new(device, &layouts, sample_count),
            head: HeadDraw::new(
                device,
                &layouts.frame,
                Some(&layouts.shadows),
                color_format,
                sample_count,
            ),
            shadows: ShadowMaps::new(device, &layouts),
            composite: Composite::new(device, &layouts, color_format, sample_count),
            layouts,
            frame_buffer,
            frame_group,
            rim_frame_buffer,
            rim_frame_group,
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

    /// Draws the busts at the coarsest level of detail whose finest cells
    /// span at most `cell_pixels` on screen (default
    /// [`crate::head::BUST_CELL_PIXELS`]; 0 draws every bust at its finest).
    pub fn set_bust_cell_pixels(&mut self, cell_pixels: f32) {
        self.head.set_cell_pixels(cell_pixels);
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

    /// (hair draws, head draws) recorded since the last call: what a frame
    /// really cost in draw calls, for the stats and the tests.
    pub fn take_draw_counts(&self) -> (u32, u32) {
        (self.hair.take_draws(), self.head.take_draws())
    }

    /// Fraction of the key's and of the rim's deep opacity map texels whose
    /// deepest layer holds some hair opacity after the last frame: a check
    /// that hair shadows hair.
    pub fn opacity_coverage(&self, ctx: &GpuContext) -> Result<[f32; 2], GpuError> {
        self.shadows.opacity_coverage(ctx)
    }
}

impl FrameTargets {
    /// Attachments of `width` x `height` for `renderer`'s pipelines.
    pub fn new(ctx: &GpuContext, renderer: &Renderer, width: u32, height: u32) -> Self {
        FrameTargets::for_pipelines(
            ctx,
            &renderer.layouts,
            renderer.color_format,
            renderer.sample_count,
            width,
            height,
        )
    }
}
