//! The WebGL2 fallback renderer: the viewer's picture where a browser has
//! no WebGPU (wgpu's GL backend).
//!
//! WebGL2 has no compute shaders and no storage buffers in vertex shaders,
//! so nothing of the main renderer's vertex pulling or generation runs.
//! Instead:
//!
//! ```text
//!  CPU      strands::generate (the CPU reference: the same strands as the GPU's)
//!           -> FallbackPoint (20 bytes a point) vertex buffers, one per character
//!  pass 1   opaque     backdrop, heads (head.wgsl, unshadowed)   -> output, depth
//!  pass 2   hair       one quad per segment, instanced            -> Rgba16Float sums, R16Float optical depth
//!  pass 3   composite  the sums over the output                   -> output
//! ```
//!
//! What it gives up, against the WebGPU path: shadow maps (the hair's own
//! shadow is an optical depth that grows toward the roots), MSAA, LOD and
//! motion (the scene is drawn at rest). Strands are capped at
//! [`FALLBACK_STRAND_BUDGET`] over all characters, since the CPU generates
//! them ([`SOFTWARE_FALLBACK_STRAND_BUDGET`] where the GL context draws in
//! software).
//!
//! It draws with `shaders/fallback.wgsl`, the twin of `strands.wgsl` (and
//! of `composite.wgsl` for its last pass): both import the same ribbon
//! expansion (`shared/ribbon.wgsl`), fibre and Kajiya-Kay shading
//! (`shading/`) and full-screen triangle (`shared/fullscreen.wgsl`), so
//! only what WebGL2 forces differs. The heads are the main renderer's own
//! [`HeadDraw`] (`head.wgsl`), lit without shadow maps.

use super::head::HeadDraw;
use super::pipeline::{
    self, build_pipeline, pipeline_layout, target, Phase, PipelineSpec, ACCUMULATION_FORMAT,
    ADDITIVE, DEPTH_FORMAT, REVEALAGE_FORMAT,
};
use super::readback::read_texture;
use super::settings::RenderSettings;
use super::uniforms::frame_uniforms;
use crate::formats::groom::DrawableGroom;
use crate::generate::{generate, GeneratorInputs};
use crate::gpu::bindings::fallback as slots;
use crate::gpu::frame::scalp_channels;
use crate::gpu::GpuContext;
use crate::layout::{FallbackPoint, FallbackStrands, FrameUniforms, HeadInstance, StrandVertex};
use crate::preset::{Shading, ShadingModel};
use crate::scene::{Motion, Scene};
use glam::Vec3;
use wgpu::util::DeviceExt;

/// Most strands the fallback generates for a frame, over all characters.
pub const FALLBACK_STRAND_BUDGET: u32 = 30_000;

/// The budget where the WebGL2 context draws in software (SwiftShader's
/// GL, Mesa's llvmpipe): the fallback has no preview frames, so its one
/// frame must come soon (the default look's first frame took 69 s there at
/// 30 000 strands).
pub const SOFTWARE_FALLBACK_STRAND_BUDGET: u32 = 8_000;

/// One character's strands, ready to draw.
struct FallbackHair {
    points: wgpu::Buffer,
    point_count: u32,
    group: wgpu::BindGroup,
}

/// What the fallback draws (for the viewer's statistics).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FallbackStats {
    pub characters: u32,
    pub strands: u32,
    pub vertices: u32,
    /// Strands per character after the budget (the look's count or fewer).
    pub strands_per_character: u32,
}

/// The fallback's targets: `output` is what the viewer shows.
pub struct FallbackTargets {
    pub width: u32,
    pub height: u32,
    pub output: wgpu::Texture,
    pub output_view: wgpu::TextureView,
    depth: wgpu::TextureView,
    accumulation: wgpu::TextureView,
    optical_depth: wgpu::TextureView,
    sums: wgpu::BindGroup,
}

/// The fallback's pipelines and the scene's strands.
pub struct FallbackRenderer {
    frame_buffer: wgpu::Buffer,
    frame_group: wgpu::BindGroup,
    strands_layout: wgpu::BindGroupLayout,
    sums_layout: wgpu::BindGroupLayout,
    head: HeadDraw,
    hair_pipeline: wgpu::RenderPipeline,
    composite_pipeline: wgpu::RenderPipeline,
    hair: Vec<FallbackHair>,
    pub stats: FallbackStats,
    color_format: wgpu::TextureFormat,
    strand_budget: u32,
}

impl FallbackRenderer {
    /// The fallback's pipelines for `color_format` (the canvas's: the
    /// shaders encode sRGB where it does not), no strands yet.
    pub fn new(ctx: &GpuContext, color_format: wgpu::TextureFormat) -> Self {
        let device = &ctx.device;
        let layouts = FallbackLayouts::new(device);
        let frame_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("fallback frame uniforms"),
            size: std::mem::size_of::<FrameUniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let frame_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("fallback frame"),
            layout: &layouts.frame,
            entries: &[wgpu::BindGroupEntry {
                binding: slots::FRAME.binding,
                resource: frame_buffer.as_entire_binding(),
            }],
        });
        let module = pipeline::shader_module(
            device,
            "fallback.wgsl",
            crate::gpu::shaders::resolve("fallback.wgsl"),
        );
        FallbackRenderer {
            frame_buffer,
            frame_group,
            head: HeadDraw::new(device, &layouts.frame, None, color_format, 1),
            hair_pipeline: hair_pipeline(device, &module, &layouts),
            composite_pipeline: composite_pipeline(device, &module, &layouts, color_format),
            strands_layout: layouts.strands,
            sums_layout: layouts.sums,
            hair: Vec::new(),
            stats: FallbackStats::default(),
            color_format,
            strand_budget: if ctx.is_software() {
                SOFTWARE_FALLBACK_STRAND_BUDGET
            } else {
                FALLBACK_STRAND_BUDGET
            },
        }
    }

    /// Most strands a frame generates, over all characters, on this
    /// context.
    pub fn strand_budget(&self) -> u32 {
        self.strand_budget
    }

    /// Generates every character of `scene` at rest on the CPU, at most
    /// [`Self::strand_budget`] strands in all (each character the same
    /// share, its look's count or fewer).
    pub fn set_scene(&mut self, ctx: &GpuContext, scene: &Scene) {
        let count = scene.characters.len().max(1) as u32;
        let share = (self.strand_budget / count).max(1);
        self.hair.clear();
        // `add_hair` counts the vertices.
        self.stats = FallbackStats {
            characters: count,
            ..FallbackStats::default()
        };
        let mut heads = Vec::new();
        let (channels, meshes) = scalp_channels(scene);
        for (i, character) in scene.characters.iter().enumerate() {
            let mut preset = character.preset.clone();
            preset.strands.count = preset.strands.count.min(share);
            let placed = scene.posed_mesh(i, 0.0, Motion::STILL);
            let inputs = GeneratorInputs::posed(&character.mesh, &placed, &preset);
            let vertices = generate(&inputs);
            let head = character.placement.position;
            let shell = HairShell {
                head,
                radius: crate::gpu::generator::hair_shell_radius(&inputs.mesh.vertices, head),
            };
            self.add_hair(ctx, &vertices, &preset.shading, preset.strands.width, shell);
            self.stats.strands += preset.strands.count;
            self.stats.strands_per_character =
                self.stats.strands_per_character.max(preset.strands.count);
            heads.push(HeadInstance::at_rest(
                scene.head_transform(i, 0.0, Motion::STILL),
                &character.preset.shading,
                channels[i],
            ));
        }
        self.head.set_scalps(ctx, &meshes);
        self.head.set_heads(ctx, &heads);
    }

    /// A groom's strands instead of a scene (one character, at the origin,
    /// its scalp tinted under `roots`; `head` false hides the head).
    pub fn set_groom(
        &mut self,
        ctx: &GpuContext,
        groom: &DrawableGroom,
        roots: &[Vec3],
        shading: &Shading,
        head: bool,
    ) {
        self.hair.clear();
        let strands = groom.root_widths.len() as u32;
        // `add_hair` counts the vertices.
        self.stats = FallbackStats {
            characters: 1,
            strands,
            vertices: 0,
            strands_per_character: strands,
        };
        let mut widths = groom.root_widths.clone();
        widths.sort_by(f32::total_cmp);
        let width = widths.get(widths.len() / 2).copied().unwrap_or(0.01);
        // A groom has no hair mesh: its blend falls from the scene's nearest
        // hair, as the main renderer's grooms do.
        self.add_hair(ctx, &groom.vertices, shading, width, HairShell::NONE);
        self.head.set_scalp_roots(ctx, &[roots.to_vec()], &[]);
        let heads = if head {
            vec![HeadInstance::at_rest(glam::Affine3A::IDENTITY, shading, 0)]
        } else {
            Vec::new()
        };
        self.head.set_heads(ctx, &heads);
    }

    fn add_hair(
        &mut self,
        ctx: &GpuContext,
        vertices: &[StrandVertex],
        shading: &Shading,
        width: f32,
        shell: HairShell,
    ) {
        let points: Vec<FallbackPoint> = vertices.iter().map(FallbackPoint::new).collect();
        self.stats.vertices += points.len() as u32;
        if points.len() < 2 {
            return;
        }
        let look = FallbackStrands {
            sigma_a: shading.sigma_a().to_array(),
            root_width: width,
            specular: shading.specular,
            variation: shading.variation,
            roughness: shading.roughness,
            cuticle_tilt: shading.cuticle_tilt.to_radians(),
            shading_model: match shading.model {
                ShadingModel::Physical => 0,
                ShadingModel::KajiyaKay => 1,
            },
            roughness_variation: shading.roughness_variation,
            hair_shell_radius: shell.radius,
            cuticle_tilt_variation: shading.cuticle_tilt_variation,
            head: shell.head.to_array(),
            _pad2: 0,
        };
        let device = &ctx.device;
        let uniform = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("fallback strands look"),
            contents: bytemuck::bytes_of(&look),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("fallback strands"),
            layout: &self.strands_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: slots::STRANDS.binding,
                resource: uniform.as_entire_binding(),
            }],
        });
        let buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("fallback strand points"),
            contents: bytemuck::cast_slice(&points),
            usage: wgpu::BufferUsages::VERTEX,
        });
        self.hair.push(FallbackHair {
            points: buffer,
            point_count: points.len() as u32,
            group,
        });
    }

    /// Targets of `width` x `height`.
    pub fn targets(&self, ctx: &GpuContext, width: u32, height: u32) -> FallbackTargets {
        let texture = |label, format, usage| {
            ctx.device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size: wgpu::Extent3d {
                    width,
                    height,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let attachment = wgpu::TextureUsages::RENDER_ATTACHMENT;
        let sampled = attachment | wgpu::TextureUsages::TEXTURE_BINDING;
        let output = texture(
            "fallback output",
            self.color_format,
            sampled | wgpu::TextureUsages::COPY_SRC,
        );
        let view = |t: &wgpu::Texture| t.create_view(&Default::default());
        let accumulation = view(&texture(
            "fallback accumulation",
            ACCUMULATION_FORMAT,
            sampled,
        ));
        let optical_depth = view(&texture(
            "fallback optical depth",
            REVEALAGE_FORMAT,
            sampled,
        ));
        let sums = ctx.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("fallback sums"),
            layout: &self.sums_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: slots::ACCUMULATION.binding,
                    resource: wgpu::BindingResource::TextureView(&accumulation),
                },
                wgpu::BindGroupEntry {
                    binding: slots::OPTICAL_DEPTH.binding,
                    resource: wgpu::BindingResource::TextureView(&optical_depth),
                },
            ],
        });
        FallbackTargets {
            width,
            height,
            output_view: view(&output),
            output,
            depth: view(&texture("fallback depth", DEPTH_FORMAT, attachment)),
            accumulation,
            optical_depth,
            sums,
        }
    }

    /// Records the frame into `encoder` (see the module docs).
    pub fn encode(
        &self,
        ctx: &GpuContext,
        encoder: &mut wgpu::CommandEncoder,
        settings: &RenderSettings,
        targets: &FallbackTargets,
    ) {
        let uniforms = frame_uniforms(settings, true);
        ctx.queue
            .write_buffer(&self.frame_buffer, 0, bytemuck::bytes_of(&uniforms));
        let heads = self.head.plan(&ctx.queue, &uniforms);
        let colour = |view, load| wgpu::RenderPassColorAttachment {
            view,
            depth_slice: None,
            resolve_target: None,
            ops: wgpu::Operations {
                load,
                store: wgpu::StoreOp::Store,
            },
        };
        let depth = |load, store| wgpu::RenderPassDepthStencilAttachment {
            view: &targets.depth,
            depth_ops: Some(wgpu::Operations { load, store }),
            stencil_ops: None,
        };
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("fallback opaque"),
                color_attachments: &[Some(colour(
                    &targets.output_view,
                    wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                ))],
                depth_stencil_attachment: Some(depth(
                    wgpu::LoadOp::Clear(1.0),
                    wgpu::StoreOp::Store,
                )),
                ..Default::default()
            });
            pass.set_bind_group(slots::FRAME_GROUP, &self.frame_group, &[]);
            self.head.draw_backdrop(&mut pass);
            self.head.draw(&mut pass, Phase::Opaque, &heads);
        }
        {
            let clear = wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT);
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("fallback hair"),
                color_attachments: &[
                    Some(colour(&targets.accumulation, clear)),
                    Some(colour(&targets.optical_depth, clear)),
                ],
                depth_stencil_attachment: Some(depth(wgpu::LoadOp::Load, wgpu::StoreOp::Discard)),
                ..Default::default()
            });
            pass.set_pipeline(&self.hair_pipeline);
            pass.set_bind_group(slots::FRAME_GROUP, &self.frame_group, &[]);
            let stride = std::mem::size_of::<FallbackPoint>() as u64;
            for hair in &self.hair {
                pass.set_bind_group(slots::STRANDS_GROUP, &hair.group, &[]);
                pass.set_vertex_buffer(0, hair.points.slice(..));
                pass.set_vertex_buffer(1, hair.points.slice(stride..));
                pass.draw(0..4, 0..hair.point_count - 1);
            }
        }
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("fallback composite"),
                color_attachments: &[Some(colour(&targets.output_view, wgpu::LoadOp::Load))],
                ..Default::default()
            });
            pass.set_pipeline(&self.composite_pipeline);
            pass.set_bind_group(slots::SUMS_GROUP, &targets.sums, &[]);
            pass.draw(0..3, 0..1);
        }
    }

    /// Draws a frame of `settings` and reads it back (RGBA8; encoded sRGB
    /// by the shaders when the colour format does not do it): the native
    /// test of the fallback and of its agreement with the main renderer.
    pub fn render_to_image(
        &self,
        ctx: &GpuContext,
        settings: &RenderSettings,
    ) -> Result<Vec<u8>, crate::gpu::GpuError> {
        let targets = self.targets(ctx, settings.width, settings.height);
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        self.encode(ctx, &mut encoder, settings, &targets);
        read_texture(
            ctx,
            encoder,
            &targets.output,
            settings.width,
            settings.height,
        )
    }
}

/// The fallback's bind group layouts: uniforms only (WebGL2 has no storage
/// buffers in vertex shaders) and the composite's two sums.
struct FallbackLayouts {
    /// The frame's uniforms.
    frame: wgpu::BindGroupLayout,
    /// One character's look ([`FallbackStrands`]).
    strands: wgpu::BindGroupLayout,
    /// The hair's colour and optical depth sums, as the composite reads them.
    sums: wgpu::BindGroupLayout,
}

impl FallbackLayouts {
    fn new(device: &wgpu::Device) -> Self {
        let layout = |label, entries: &[wgpu::BindGroupLayoutEntry]| {
            device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some(label),
                entries,
            })
        };
        let uniform = |binding| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        };
        let sum = |binding| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Float { filterable: false },
                view_dimension: wgpu::TextureViewDimension::D2,
                multisampled: false,
            },
            count: None,
        };
        FallbackLayouts {
            frame: layout("fallback frame", &[uniform(slots::FRAME.binding)]),
            strands: layout("fallback strands", &[uniform(slots::STRANDS.binding)]),
            sums: layout(
                "fallback sums",
                &[
                    sum(slots::ACCUMULATION.binding),
                    sum(slots::OPTICAL_DEPTH.binding),
                ],
            ),
        }
    }
}

/// The hair's pipeline: one instance a segment, its two points read from
/// the same [`FallbackPoint`] buffer bound twice (the second one point on).
fn hair_pipeline(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
    layouts: &FallbackLayouts,
) -> wgpu::RenderPipeline {
    let point = |first: u32| -> [wgpu::VertexAttribute; 2] {
        [
            wgpu::VertexAttribute {
                format: wgpu::VertexFormat::Float32x4,
                offset: 0,
                shader_location: first,
            },
            wgpu::VertexAttribute {
                format: wgpu::VertexFormat::Snorm8x4,
                offset: 16,
                shader_location: first + 1,
            },
        ]
    };
    let (start, end) = (point(0), point(2));
    let stride = std::mem::size_of::<FallbackPoint>() as u64;
    let buffers = [
        Some(wgpu::VertexBufferLayout {
            array_stride: stride,
            step_mode: wgpu::VertexStepMode::Instance,
            attributes: &start,
        }),
        Some(wgpu::VertexBufferLayout {
            array_stride: stride,
            step_mode: wgpu::VertexStepMode::Instance,
            attributes: &end,
        }),
    ];
    let layout = pipeline_layout(
        device,
        &[
            (slots::FRAME_GROUP, &layouts.frame),
            (slots::STRANDS_GROUP, &layouts.strands),
        ],
    );
    build_pipeline(
        device,
        PipelineSpec {
            label: "fallback hair",
            layout: &layout,
            module,
            vertex: "vs_fallback_hair",
            fragment: Some("fs_fallback_hair"),
            buffers: &buffers,
            primitive: pipeline::STRIP,
            targets: &[
                target(ACCUMULATION_FORMAT, Some(ADDITIVE)),
                target(REVEALAGE_FORMAT, Some(ADDITIVE)),
            ],
            // Behind the heads hidden, but no hair hides other hair.
            depth: Some(wgpu::DepthStencilState {
                depth_write_enabled: Some(false),
                ..pipeline::depth_state(true)
            }),
            samples: 1,
        },
    )
}

/// The composite's pipeline: the hair's sums over the output, one
/// full-screen triangle.
fn composite_pipeline(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
    layouts: &FallbackLayouts,
    color_format: wgpu::TextureFormat,
) -> wgpu::RenderPipeline {
    let layout = pipeline_layout(device, &[(slots::SUMS_GROUP, &layouts.sums)]);
    build_pipeline(
        device,
        PipelineSpec {
            label: "fallback composite",
            layout: &layout,
            module,
            vertex: "vs_fallback_composite",
            fragment: Some("fs_fallback_composite"),
            buffers: &[],
            primitive: Default::default(),
            targets: &[target(color_format, Some(wgpu::BlendState::ALPHA_BLENDING))],
            depth: None,
            samples: 1,
        },
    )
}

/// A character's head and the hair's shell over it (`hair_shell_radius`).
#[derive(Clone, Copy)]
struct HairShell {
    head: Vec3,
    radius: f32,
}

impl HairShell {
    /// No shell (a groom at the origin).
    const NONE: HairShell = HairShell {
        head: Vec3::ZERO,
        radius: 0.0,
    };
}
