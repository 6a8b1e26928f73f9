//! A groom read from a file ([`crate::formats::groom`]), drawn by the same
//! renderer and shading as generated hair: its strands are stored once, as
//! the explicit baseline stores its baked strands, and each frame only
//! draws them (shadows and camera pass). The look's shading applies live
//! ([`GroomFrame::set_shading`]); styling does not (the strands are
//! given, not generated).

use super::generator::{vertex_budget, SceneData};
use super::renderer::{DrawnStrands, FrameTargets, FrameUniforms, HeadInstance};
use super::{GpuContext, GpuError, GpuGenerator, GpuStrands, RenderSettings, Renderer};
use crate::camera::OrbitCamera;
use crate::formats::groom::{DrawableGroom, Groom};
use crate::preset::Shading;
use glam::Vec3;

/// A groom on the GPU, with or without the built-in head.
pub struct GroomFrame {
    data: SceneData,
    pub strands: GpuStrands,
    group: wgpu::BindGroup,
    /// The groom's bounds (placed, cm).
    pub bounds: (Vec3, Vec3),
    pub head: bool,
    /// The width every record's relative width multiplies, cm.
    width: f32,
}

impl GroomFrame {
    /// Uploads `groom` (placed in Y-up centimetres), drawn with `shading`;
    /// strands without a width in the file get `default_width`.
    pub fn new(
        ctx: &GpuContext,
        generator: &GpuGenerator,
        renderer: &mut Renderer,
        groom: &Groom,
        shading: &Shading,
        default_width: f32,
        head: bool,
    ) -> Result<Self, GpuError> {
        let drawable = groom.drawable(default_width, vertex_budget(ctx));
        Self::from_drawable(
            ctx,
            generator,
            renderer,
            &drawable,
            groom.bounds(),
            shading,
            head,
        )
    }

    fn from_drawable(
        ctx: &GpuContext,
        generator: &GpuGenerator,
        renderer: &mut Renderer,
        drawable: &DrawableGroom,
        bounds: (Vec3, Vec3),
        shading: &Shading,
        head: bool,
    ) -> Result<Self, GpuError> {
        // Records carry widths relative to the median: a groom of one width
        // draws exactly as generated hair of that width.
        let mut sorted = drawable.root_widths.clone();
        sorted.sort_by(f32::total_cmp);
        let width = sorted
            .get(sorted.len() / 2)
            .copied()
            .unwrap_or(0.0)
            .max(1e-6);
        let relative: Vec<f32> = drawable.root_widths.iter().map(|w| w / width).collect();
        let data = SceneData::stored(ctx, shading, width);
        let strands = GpuStrands::stored(
            ctx,
            generator,
            &data,
            &drawable.vertices,
            &relative,
            drawable.segments,
        )?;
        let group = renderer.strands_bind_group(ctx, &strands);
        // The scalp under the roots takes the hair's colour, as under a
        // hair mesh (a few thousand roots are plenty to find it).
        let per_strand = drawable.segments as usize + 1;
        let strand_count = drawable.root_widths.len();
        let step = strand_count.div_ceil(4000).max(1);
        let roots: Vec<Vec3> = (0..strand_count)
            .step_by(step)
            .map(|s| Vec3::from(drawable.vertices[s * per_strand].position))
            .collect();
        renderer.set_scalp_roots(ctx, &roots);
        let heads: Vec<HeadInstance> = if head {
            vec![HeadInstance::at_rest(glam::Affine3A::IDENTITY, shading, 0)]
        } else {
            Vec::new()
        };
        renderer.set_heads(ctx, &heads);
        Ok(GroomFrame {
            data,
            strands,
            group,
            bounds,
            head,
            width,
        })
    }

    /// A new look's shading (the strands stay).
    pub fn set_shading(&self, ctx: &GpuContext, renderer: &mut Renderer, shading: &Shading) {
        self.data.write_shading(ctx, 0, shading, self.width);
        if self.head {
            renderer.set_heads(
                ctx,
                &[HeadInstance::at_rest(glam::Affine3A::IDENTITY, shading, 0)],
            );
        }
    }

    /// The box the camera frames and the light's shadow map covers: the
    /// groom, and the head when it is drawn.
    pub fn scene_bounds(&self) -> (Vec3, Vec3) {
        groom_scene_bounds(self.bounds, self.head)
    }

    /// The camera that frames the groom (the look's close framing).
    pub fn camera(&self, yaw: f32, pitch: f32, zoom: f32) -> OrbitCamera {
        groom_camera(self.bounds, self.head, yaw, pitch, zoom)
    }

    /// Records the light passes (when `update_shadows`) and the camera pass.
    pub fn encode(
        &self,
        ctx: &GpuContext,
        renderer: &Renderer,
        encoder: &mut wgpu::CommandEncoder,
        uniforms: &FrameUniforms,
        targets: &FrameTargets,
        update_shadows: bool,
    ) {
        let hair = DrawnStrands {
            strands: &self.strands,
            bind_group: &self.group,
        };
        renderer.encode(ctx, encoder, hair, uniforms, targets, update_shadows, None);
    }

    /// Renders one frame to an RGBA8 image (rows top to bottom, sRGB).
    pub fn render_to_image(
        &self,
        ctx: &GpuContext,
        renderer: &Renderer,
        settings: &RenderSettings,
    ) -> Result<Vec<u8>, GpuError> {
        let targets = FrameTargets::new(ctx, renderer, settings.width, settings.height);
        let uniforms = renderer.frame_uniforms(settings, false);
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        self.encode(ctx, renderer, &mut encoder, &uniforms, &targets, true);
        renderer.read_image(ctx, encoder, &targets)
    }
}

/// The box a groom's frame covers: its `bounds` and, with the `head`, the head's.
pub fn groom_scene_bounds(bounds: (Vec3, Vec3), head: bool) -> (Vec3, Vec3) {
    let (min, max) = bounds;
    if head {
        let (head_min, head_max) = crate::camera::HEAD_BOUNDS;
        (min.min(head_min) - 1.0, max.max(head_max) + 1.0)
    } else {
        let margin = Vec3::splat((max - min).length() * 0.02);
        (min - margin, max + margin)
    }
}

/// The camera that frames a groom of `bounds` (the look's close framing).
pub fn groom_camera(
    bounds: (Vec3, Vec3),
    head: bool,
    yaw: f32,
    pitch: f32,
    zoom: f32,
) -> OrbitCamera {
    let box_ = groom_scene_bounds(bounds, head);
    if head {
        OrbitCamera::focused(box_, yaw, pitch, zoom)
    } else {
        OrbitCamera::framing(box_, yaw, pitch, zoom)
    }
}
