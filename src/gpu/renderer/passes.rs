//! The six passes of a frame. A pass opens its attachments, binds what
//! every draw in it reads (the frame's uniforms, the shadow maps), and asks
//! each primitive ([`super::hair::HairDraw`], [`super::head::HeadDraw`]) to
//! draw itself in its [`Phase`]; the primitive picks its pipeline for that
//! phase, or draws nothing in a phase it has no part in.
//!
//! ```text
//!  light:   head shadow (LightDepth, heads) ─ hair depth (LightDepth, hair) ─ deep opacity (DeepOpacity, hair)
//!  camera:  opaque (Opaque: backdrop, heads) ─ hair (Hair: blend sums) ─ composite (per sample, resolve)
//! ```

use super::composite::FrameTargets;
use super::{DrawnStrands, Renderer};
use crate::gpu::bindings::{composite::HAIR_LAYERS_GROUP, render as slots};

/// What a pass draws for: each primitive has a pipeline per phase it takes part in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Phase {
    /// Depth from the light (the head's shadow map, the hair's first surface).
    LightDepth,
    /// The hair's opacity in layers behind its first surface, from the light.
    DeepOpacity,
    /// The camera's opaque surfaces, depth kept for the hair.
    Opaque,
    /// The camera's hair: weighted blend sums, depth-tested, not written.
    Hair,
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

/// The light's three passes. With `timestamps`, query 2 at their start.
pub(super) fn encode_light_passes(
    renderer: &Renderer,
    encoder: &mut wgpu::CommandEncoder,
    hair: DrawnStrands<'_>,
    timestamps: Option<&wgpu::QuerySet>,
) {
    let shadows = &renderer.shadows;
    let clear = wgpu::LoadOp::Clear(1.0);
    {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("head shadow"),
            depth_stencil_attachment: depth_attachment(
                &shadows.head_depth_view,
                clear,
                wgpu::StoreOp::Store,
            ),
            timestamp_writes: timestamp(timestamps, 2, true),
            ..Default::default()
        });
        pass.set_bind_group(slots::FRAME_GROUP, &renderer.frame_group, &[]);
        renderer.head.draw(&mut pass, Phase::LightDepth);
    }
    {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("hair light depth"),
            depth_stencil_attachment: depth_attachment(
                &shadows.hair_depth_view,
                clear,
                wgpu::StoreOp::Store,
            ),
            ..Default::default()
        });
        pass.set_bind_group(slots::FRAME_GROUP, &renderer.frame_group, &[]);
        renderer.hair.draw(&mut pass, Phase::LightDepth, hair);
    }
    {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("deep opacity"),
            color_attachments: &[colour_attachment(
                &shadows.opacity_view,
                None,
                wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
            )],
            ..Default::default()
        });
        pass.set_bind_group(slots::FRAME_GROUP, &renderer.frame_group, &[]);
        pass.set_bind_group(slots::SHADOWS_GROUP, &shadows.light_depth_group, &[]);
        renderer.hair.draw(&mut pass, Phase::DeepOpacity, hair);
    }
}

/// The camera's three passes into `targets`. With a query set, query 2 at
/// the start (`start`) and 3 at the end (`end`).
pub(super) fn encode_camera_passes(
    renderer: &Renderer,
    encoder: &mut wgpu::CommandEncoder,
    hair: DrawnStrands<'_>,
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
        renderer.head.draw(&mut pass, Phase::Opaque);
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
