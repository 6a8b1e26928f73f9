//! Recording a frame: the six passes, and the [`Renderer`]'s methods that
//! record and read them back. A pass opens its attachments, binds what
//! every draw in it reads (the frame's uniforms, the shadow maps), and asks
//! each primitive ([`HairDraw`](super::strands::HairDraw),
//! [`HeadDraw`](super::head::HeadDraw)) to draw itself in its [`Phase`];
//! the primitive picks its pipeline for that phase, or draws nothing in a
//! phase it has no part in.
//!
//! ```text
//!  light:   head shadow (LightDepth, heads) ─ hair depth (LightDepth, hair) ─ deep opacity (DeepOpacity, hair)
//!           for the key, then (studio only) the rim, each into its layer of the maps
//!  camera:  opaque (Opaque: backdrop, heads) ─ hair (Hair: blend sums) ─ composite (per sample, resolve)
//! ```

use super::composite::FrameTargets;
use super::head::HeadLevels;
use super::objects::Renderer;
use super::pipeline::Phase;
use super::readback::read_texture;
use super::settings::{DrawnStrands, RenderSettings};
use super::shadows::{LightTargets, KEY_LIGHT, RIM_LIGHT};
use crate::gpu::bindings::{composite::HAIR_LAYERS_GROUP, render as slots};
use crate::gpu::{GpuContext, GpuError, GpuStrands};
use crate::layout::FrameUniforms;
use crate::lighting::LightingRig;

impl Renderer {
    /// Records the light passes (when `update_shadows`, or when a head's
    /// level of detail changed since they were last drawn) and the camera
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
        let heads = self.head.plan(&ctx.queue, uniforms);
        // The shadow maps depend on the strands, the light and the heads'
        // levels of detail only, not on the camera: a viewer that only
        // orbits keeps them.
        let update_shadows = update_shadows || self.head.shadows_are_stale(&heads);
        if update_shadows {
            let shadows = &self.shadows;
            let key = &shadows.targets[KEY_LIGHT];
            let light = LightPass {
                hair,
                heads: &heads,
                frame_group: &self.frame_group,
                targets: key,
            };
            encode_light_passes(self, encoder, light, timestamps);
            if uniforms.lighting == LightingRig::Studio.code() {
                let rim = FrameUniforms {
                    light_view_proj: uniforms.rim_view_proj,
                    light_dir: uniforms.rim_dir,
                    light_texel_size: uniforms.rim_texel_size,
                    light_layer: RIM_LIGHT as u32,
                    ..*uniforms
                };
                ctx.queue
                    .write_buffer(&self.rim_frame_buffer, 0, bytemuck::bytes_of(&rim));
                let targets = &shadows.targets[RIM_LIGHT];
                let light = LightPass {
                    hair,
                    heads: &heads,
                    frame_group: &self.rim_frame_group,
                    targets,
                };
                encode_light_passes(self, encoder, light, None);
            }
        }
        let start = (!update_shadows).then_some(timestamps).flatten();
        encode_camera_passes(self, encoder, hair, &heads, targets, start, timestamps);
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

fn colour_attachment<'a>(
    view: &'a wgpu::TextureView,
    resolve_target: Option<&'a wgpu::TextureView>,
    load: wgpu::LoadOp<wgpu::Color>,
) -> Option<wgpu::RenderPassColorAttachment<'a>> {
    Some(wgpu::RenderPassColorAttachment {
        view,
        depth_slice: None,
        resolve_target,
        ops: wgpu::Operations {
            load,
            store: wgpu::StoreOp::Store,
        },
    })
}

fn depth_attachment(
    view: &wgpu::TextureView,
    load: wgpu::LoadOp<f32>,
    store: wgpu::StoreOp,
) -> Option<wgpu::RenderPassDepthStencilAttachment<'_>> {
    Some(wgpu::RenderPassDepthStencilAttachment {
        view,
        depth_ops: Some(wgpu::Operations { load, store }),
        stencil_ops: None,
    })
}

/// Timestamp `index` at the start (`at_start`) or the end of a pass.
fn timestamp(
    query_set: Option<&wgpu::QuerySet>,
    index: u32,
    at_start: bool,
) -> Option<wgpu::RenderPassTimestampWrites<'_>> {
    query_set.map(|query_set| wgpu::RenderPassTimestampWrites {
        query_set,
        beginning_of_pass_write_index: at_start.then_some(index),
        end_of_pass_write_index: (!at_start).then_some(index),
    })
}

/// What one light's passes draw, and where.
struct LightPass<'a> {
    hair: DrawnStrands<'a>,
    heads: &'a HeadLevels,
    /// The frame's uniforms with that light's view.
    frame_group: &'a wgpu::BindGroup,
    /// Its layer of the maps.
    targets: &'a LightTargets,
}

/// A light's three passes into its layer of the maps. With `timestamps`,
/// query 2 at their start.
fn encode_light_passes(
    renderer: &Renderer,
    encoder: &mut wgpu::CommandEncoder,
    light_pass: LightPass<'_>,
    timestamps: Option<&wgpu::QuerySet>,
) {
    let LightPass {
        hair,
        heads,
        frame_group,
        targets: light,
    } = light_pass;
    let clear = wgpu::LoadOp::Clear(1.0);
    {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("head shadow"),
            depth_stencil_attachment: depth_attachment(
                &light.head_depth,
                clear,
                wgpu::StoreOp::Store,
            ),
            timestamp_writes: timestamp(timestamps, 2, true),
            ..Default::default()
        });
        pass.set_bind_group(slots::FRAME_GROUP, frame_group, &[]);
        renderer.head.draw(&mut pass, Phase::LightDepth, heads);
    }
    {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("hair light depth"),
            depth_stencil_attachment: depth_attachment(
                &light.hair_depth,
                clear,
                wgpu::StoreOp::Store,
            ),
            ..Default::default()
        });
        pass.set_bind_group(slots::FRAME_GROUP, frame_group, &[]);
        renderer.hair.draw(&mut pass, Phase::LightDepth, hair);
    }
    {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("deep opacity"),
            color_attachments: &light.opacity.each_ref().map(|view| {
                colour_attachment(view, None, wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT))
            }),
            ..Default::default()
        });
        pass.set_bind_group(slots::FRAME_GROUP, frame_group, &[]);
        pass.set_bind_group(
            slots::SHADOWS_GROUP,
            &renderer.shadows.light_depth_group,
            &[],
        );
        renderer.hair.draw(&mut pass, Phase::DeepOpacity, hair);
    }
}

/// The camera's three passes into `targets`. With a query set, query 2 at
/// the start (`start`) and 3 at the end (`end`).
fn encode_camera_passes(
    renderer: &Renderer,
    encoder: &mut wgpu::CommandEncoder,
    hair: DrawnStrands<'_>,
    heads: &HeadLevels,
    targets: &FrameTargets,
    start: Option<&wgpu::QuerySet>,
    end: Option<&wgpu::QuerySet>,
) {
    // The opaque colour stays multisampled until the composite resolves it.
    let colour = targets
        .msaa_color
        .as_ref()
        .unwrap_or(&targets.resolved_view);
    let resolve = targets.msaa_color.as_ref().map(|_| &targets.resolved_view);
    {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("opaque"),
            color_attachments: &[colour_attachment(
                colour,
                None,
                wgpu::LoadOp::Clear(wgpu::Color::BLACK),
            )],
            depth_stencil_attachment: depth_attachment(
                &targets.depth,
                wgpu::LoadOp::Clear(1.0),
                wgpu::StoreOp::Store,
            ),
            timestamp_writes: timestamp(start, 2, true),
            ..Default::default()
        });
        pass.set_bind_group(slots::FRAME_GROUP, &renderer.frame_group, &[]);
        renderer.head.draw_backdrop(&mut pass);
        pass.set_bind_group(slots::SHADOWS_GROUP, &renderer.shadows.shadow_group, &[]);
        renderer.head.draw(&mut pass, Phase::Opaque, heads);
    }
    {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("hair"),
            color_attachments: &[
                colour_attachment(
                    &targets.accumulation,
                    None,
                    wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                ),
                colour_attachment(
                    &targets.revealage,
                    None,
                    wgpu::LoadOp::Clear(wgpu::Color::WHITE),
                ),
            ],
            depth_stencil_attachment: depth_attachment(
                &targets.depth,
                wgpu::LoadOp::Load,
                wgpu::StoreOp::Discard,
            ),
            ..Default::default()
        });
        pass.set_bind_group(slots::FRAME_GROUP, &renderer.frame_group, &[]);
        pass.set_bind_group(slots::SHADOWS_GROUP, &renderer.shadows.shadow_group, &[]);
        renderer.hair.draw(&mut pass, Phase::Hair, hair);
    }
    {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("composite"),
            color_attachments: &[colour_attachment(colour, resolve, wgpu::LoadOp::Load)],
            timestamp_writes: timestamp(end, 3, false),
            ..Default::default()
        });
        pass.set_bind_group(HAIR_LAYERS_GROUP, &targets.hair_layers, &[]);
        pass.set_pipeline(&renderer.composite.pipeline);
        pass.draw(0..3, 0..1);
    }
}
