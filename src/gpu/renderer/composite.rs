//! The camera's targets, and the last pass: the hair's weighted blended
//! sums (McGuire and Bavoil 2013) resolved over the opaque colour
//! (`shaders/composite.wgsl`), per MSAA sample so that hair edges against
//! the head resolve like the head's own edges, then the MSAA resolve into
//! the final image.

use super::pipeline::{self, build_pipeline, pipeline_layout, target, Layouts, PipelineSpec};
use crate::gpu::bindings::composite as slots;
use crate::gpu::GpuContext;

/// The composite's pipeline.
pub(super) struct Composite {
    pub pipeline: wgpu::RenderPipeline,
}

impl Composite {
    pub fn new(
        device: &wgpu::Device,
        layouts: &Layouts,
        color_format: wgpu::TextureFormat,
        sample_count: u32,
    ) -> Self {
        // Per-sample over MSAA targets; plain textures without MSAA.
        let source = crate::gpu::shaders::resolve("composite.wgsl");
        let source = if sample_count > 1 {
            source
        } else {
            source.replace("texture_multisampled_2d", "texture_2d")
        };
        let module = pipeline::shader_module(device, "composite.wgsl", source);
        let layout = pipeline_layout(device, &[(slots::HAIR_LAYERS_GROUP, &layouts.hair_layers)]);
        let pipeline = build_pipeline(
            device,
            PipelineSpec {
                label: "composite",
                layout: &layout,
                module: &module,
                vertex: "vs_composite",
                fragment: Some("fs_composite"),
                buffers: &[],
                primitive: Default::default(),
                targets: &[target(color_format, Some(wgpu::BlendState::ALPHA_BLENDING))],
                depth: None,
                samples: sample_count,
            },
        );
        Composite { pipeline }
    }
}

/// The camera passes' attachments for one output size.
pub struct FrameTargets {
    pub width: u32,
    pub height: u32,
    /// The opaque colour, multisampled until the composite resolves it
    /// (`None` without MSAA: the opaque pass draws into `resolved`).
    pub(super) msaa_color: Option<wgpu::TextureView>,
    pub(super) depth: wgpu::TextureView,
    pub(super) resolved: wgpu::Texture,
    /// The final image (single-sampled; also bindable as a texture, which
    /// is how the web viewer shows it inside egui).
    pub resolved_view: wgpu::TextureView,
    /// The hair's blend sums, one per sample.
    pub(super) accumulation: wgpu::TextureView,
    pub(super) revealage: wgpu::TextureView,
    /// The sums, as the composite pass reads them.
    pub(super) hair_layers: wgpu::BindGroup,
}

impl FrameTargets {
    /// Attachments of `width` x `height` for pipelines of `color_format`
    /// and `sample_count` over `layouts` (`FrameTargets::new` passes a
    /// renderer's).
    pub(super) fn for_pipelines(
        ctx: &GpuContext,
        layouts: &Layouts,
        color_format: wgpu::TextureFormat,
        sample_count: u32,
        width: u32,
        height: u32,
    ) -> Self {
        let device = &ctx.device;
        let size = wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        };
        let texture = |label: &str, format, samples, usage| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size,
                mip_level_count: 1,
                sample_count: samples,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let view = |texture: wgpu::Texture| texture.create_view(&Default::default());
        let attachment = wgpu::TextureUsages::RENDER_ATTACHMENT;
        let readable = attachment | wgpu::TextureUsages::TEXTURE_BINDING;
        let msaa_color = (sample_count > 1).then(|| {
            view(texture(
                "msaa colour",
                color_format,
                sample_count,
                attachment,
            ))
        });
        let depth = view(texture(
            "depth",
            pipeline::DEPTH_FORMAT,
            sample_count,
            attachment,
        ));
        let resolved = texture(
            "colour",
            color_format,
            1,
            readable | wgpu::TextureUsages::COPY_SRC,
        );
        let resolved_view = resolved.create_view(&Default::default());
        let accumulation = view(texture(
            "hair accumulation",
            pipeline::ACCUMULATION_FORMAT,
            sample_count,
            readable,
        ));
        let revealage = view(texture(
            "hair revealage",
            pipeline::REVEALAGE_FORMAT,
            sample_count,
            readable,
        ));
        let hair_layers = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("hair layers"),
            layout: &layouts.hair_layers,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: slots::ACCUMULATION.binding,
                    resource: wgpu::BindingResource::TextureView(&accumulation),
                },
                wgpu::BindGroupEntry {
                    binding: slots::REVEALAGE.binding,
                    resource: wgpu::BindingResource::TextureView(&revealage),
                },
            ],
        });
        FrameTargets {
            width,
            height,
            msaa_color,
            depth,
            resolved,
            resolved_view,
            accumulation,
            revealage,
            hair_layers,
        }
    }
}
