//! The hair renderer: deep opacity shadows from a key light, then the
//! backdrop, the head and camera-facing hair ribbons in one MSAA pass.
//!
//! ```text
//!  pass 1  head shadow    head from the light                    -> Depth32Float 1024²
//!  pass 2  hair depth     hair ribbons facing the light          -> Depth32Float 1024² (first hair)
//!  pass 3  deep opacity   hair ribbons, additive                 -> Rgba16Float 1024², 4 layers
//!  pass 4  opaque         backdrop, heads (4x MSAA)              -> colour, depth (per sample)
//!  pass 5  hair           ribbons, weighted blended OIT (4x MSAA) -> Rgba16Float sums, R16Float product
//!  pass 6  composite      hair over the opaque colour, per sample -> MSAA resolve -> final colour
//! ```
//!
//! Hair is a translucent mass of fibres far thinner than a pixel. Each
//! ribbon is drawn at least [`DEFAULT_MIN_PIXEL_WIDTH`] pixels wide and its
//! fragments carry the fraction of that width the strand really covers as
//! alpha; weighted blended order-independent transparency (McGuire and
//! Bavoil 2013) sums them in any order, with weights that fall off with
//! depth so the outer hair dominates. One pass, no sorting, cost linear in
//! the fragments drawn: the coverage of a pixel then matches a supersampled
//! render instead of every strand covering whole samples (see `hairmesh aa`).
//!
//! Light reaching a point is the hair's transmittance from the deep opacity
//! map times the head's shadow-map visibility. Keeping the opaque head out
//! of the opacity layers matters: a receiver must not count its own surface
//! as occluder, which the layers (centimetres thick) cannot tell apart.
//!
//! Hair vertices are pulled from the generator's storage buffer by instance
//! (drawn strand) and vertex index (point x side); nothing is copied through
//! the CPU. Each pass draws the hair with one draw per level of detail
//! (at most [`crate::lod::MAX_LEVELS`]) and the heads with one instanced
//! draw, whatever the number of characters: per-character colours, widths
//! and head transforms come from storage and instance buffers. Ribbons are drawn at least `min_pixel_width` pixels wide so that
//! 100 000 sub-pixel strands still resolve through MSAA instead of
//! flickering; the shadow passes weight each fragment by the width it really
//! covers, so opacity stays physically proportioned.

use super::generator::map_and_read;
use super::{GpuContext, GpuError, GpuStrands};
use crate::camera::OrbitCamera;
use crate::hairmesh::HairMesh;
use crate::head::head_mesh;
use crate::preset::Shading;
use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec3, Vec4};
use std::sync::atomic::{AtomicU32, Ordering};
use wgpu::util::DeviceExt;

/// Per-frame uniforms. Mirrors `FrameUniforms` in shaders/shared/camera.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct FrameUniforms {
    pub view_proj: Mat4,
    pub light_view_proj: Mat4,
    pub eye: Vec4,
    pub light_dir: Vec4,
    pub skin_color: Vec4,
    pub opacity_layers: Vec4,
    pub viewport: Vec4,
    pub strand: Vec4,
    pub misc: [u32; 4],
    /// x: the nearest distance from the eye that hair can have (the scene
    /// bounds' near side), y: the depth scale of the hair's blend weights, cm.
    pub oit: Vec4,
}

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

pub use crate::camera::LightDirection;

/// Narrowest a ribbon is drawn, in pixels: wide enough that a strand's
/// coverage is spread smoothly over the pixels it crosses (its alpha is
/// the rest), narrow enough to stay sharp.
pub const DEFAULT_MIN_PIXEL_WIDTH: f32 = 1.0;
/// Depth over which the hair's blend weights fall by e, cm: about the
/// depth into a head of hair that a viewer sees.
const OIT_DEPTH_SCALE_CM: f32 = 1.5;

/// Resolution of the light's depth and deep opacity maps.
pub const SHADOW_MAP_SIZE: u32 = 1024;
/// Format the native renderer produces (sRGB-encoded by the hardware).
pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
const OPACITY_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
/// The hair's weighted colour and weight sums (blendable in core WebGPU).
const ACCUMULATION_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
/// The product of the hair fragments' (1 - alpha).
const REVEALAGE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R16Float;
/// Ends of the four deep opacity layers, in cm past the first surface the
/// light sees: thin near the surface where the shadow gradient is steep.
const OPACITY_LAYER_ENDS_CM: [f32; 4] = [0.3, 1.0, 2.5, 7.0];
/// Fraction of light a single strand absorbs where it covers a texel fully.
const STRAND_OPACITY: f32 = 0.5;

/// Strands the light passes skip between the ones they draw in `level`:
/// shadows are smooth, so a quarter of a dense head of hair gives the same
/// opacity for a quarter of the cost; sparse hair keeps every strand. A
/// level whose bundles hold few strands each (LOD far away) keeps every
/// strand too: striding across bundles of one to three strands would skip
/// whole bundles.
pub fn level_shadow_stride(level: &crate::lod::LevelRange, strand_count: u32) -> u32 {
    let strands = level.end_strand - level.first_strand;
    if strands < MIN_STRANDS_PER_STRIDED_BUNDLE * level.bundles.max(1) {
        1
    } else {
        shadow_stride(strand_count)
    }
}

/// Bundles of a level drawn strided must hold this many strands on average.
const MIN_STRANDS_PER_STRIDED_BUNDLE: u32 = 32;

/// The light passes' stride for a frame of `strand_count` evenly spread strands.
pub fn shadow_stride(strand_count: u32) -> u32 {
    if strand_count >= 40_000 {
        4
    } else if strand_count >= 10_000 {
        2
    } else {
        1
    }
}

/// Per-draw uniforms, one 256-byte slot per level and pass (dynamic offset).
/// Mirrors `DrawUniform` in shaders/strands.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct DrawUniform {
    pub first_strand: u32,
    pub end_strand: u32,
    pub stride: u32,
    pub segments: u32,
    pub vertex_step: u32,
    pub _pad: [u32; 3],
}

/// Bytes between draw uniform slots (WebGPU's default uniform offset alignment).
const DRAW_SLOT: u64 = 256;
/// Slots: the camera pass's levels, then the light passes'.
const DRAW_SLOTS: usize = 2 * crate::lod::MAX_LEVELS;

/// One character's head. Mirrors `HeadInstance` in shaders/head.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct HeadInstance {
    pub model: Mat4,
    /// Linear hair albedo (the scalp's tint); w: the scalp channel (0-3).
    pub hair: Vec4,
}

impl HeadInstance {
    pub fn new(model: Mat4, shading: &Shading, scalp_channel: u32) -> Self {
        HeadInstance {
            model,
            hair: shading.albedo().extend(scalp_channel as f32),
        }
    }
}

pub use crate::preset::srgb_to_linear;

struct Pipelines {
    hair_depth: wgpu::RenderPipeline,
    head_depth: wgpu::RenderPipeline,
    hair_opacity: wgpu::RenderPipeline,
    background: wgpu::RenderPipeline,
    head: wgpu::RenderPipeline,
    hair: wgpu::RenderPipeline,
    composite: wgpu::RenderPipeline,
}

/// Shadow maps and the bind groups that read them.
struct ShadowTargets {
    opacity: wgpu::Texture,
    hair_depth_view: wgpu::TextureView,
    head_depth_view: wgpu::TextureView,
    opacity_view: wgpu::TextureView,
    light_depth_group: wgpu::BindGroup,
    shadow_group: wgpu::BindGroup,
}

/// The renderer's GPU objects; one per device, reusable across frames.
pub struct Renderer {
    pipelines: Pipelines,
    frame_buffer: wgpu::Buffer,
    frame_group: wgpu::BindGroup,
    strands_layout: wgpu::BindGroupLayout,
    shadows: ShadowTargets,
    head_vertices: wgpu::Buffer,
    head_indices: wgpu::Buffer,
    head_index_count: u32,
    head_instances: wgpu::Buffer,
    head_instance_count: u32,
    draw_uniforms: wgpu::Buffer,
    hair_layers_layout: wgpu::BindGroupLayout,
    /// Hair and head draw calls recorded since the last [`Renderer::take_draw_counts`].
    hair_draws: AtomicU32,
    head_draws: AtomicU32,
    pub sample_count: u32,
    pub color_format: wgpu::TextureFormat,
}

/// Generated strands and the bind group that exposes them to the ribbons.
#[derive(Clone, Copy)]
pub struct DrawnStrands<'a> {
    pub strands: &'a GpuStrands,
    pub bind_group: &'a wgpu::BindGroup,
}

/// The camera-pass attachments for one output size.
pub struct FrameTargets {
    pub width: u32,
    pub height: u32,
    msaa_color: Option<wgpu::TextureView>,
    depth: wgpu::TextureView,
    resolved: wgpu::Texture,
    /// The final image (single-sampled; also bindable as a texture, which
    /// is how the web viewer shows it inside egui).
    pub resolved_view: wgpu::TextureView,
    /// The hair's blend sums, one per sample.
    accumulation: wgpu::TextureView,
    revealage: wgpu::TextureView,
    /// The sums, as the composite pass reads them.
    hair_layers: wgpu::BindGroup,
}

fn layout_entry(
    binding: u32,
    visibility: wgpu::ShaderStages,
    ty: wgpu::BindingType,
) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility,
        ty,
        count: None,
    }
}

impl Renderer {
    /// Builds the pipelines for `color_format` (sRGB natively; the web canvas
    /// passes its own format and the shaders encode sRGB themselves).
    pub fn new(ctx: &GpuContext, color_format: wgpu::TextureFormat) -> Self {
        let device = &ctx.device;
        let sample_count = ctx.msaa_samples;
        let frame_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("frame"),
            entries: &[layout_entry(
                0,
                wgpu::ShaderStages::VERTEX_FRAGMENT,
                wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
            )],
        });
        let vertex_storage = |binding| {
            layout_entry(
                binding,
                wgpu::ShaderStages::VERTEX,
                wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Storage { read_only: true },
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
            )
        };
        let strands_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("strands"),
            entries: &[
                vertex_storage(0),
                vertex_storage(1),
                vertex_storage(2),
                layout_entry(
                    3,
                    wgpu::ShaderStages::VERTEX_FRAGMENT,
                    wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: true,
                        min_binding_size: wgpu::BufferSize::new(
                            std::mem::size_of::<DrawUniform>() as u64
                        ),
                    },
                ),
            ],
        });
        let depth_texture_entry = layout_entry(
            1,
            wgpu::ShaderStages::FRAGMENT,
            wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Depth,
                view_dimension: wgpu::TextureViewDimension::D2,
                multisampled: false,
            },
        );
        let light_depth_layout =
            device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("light depth"),
                entries: &[depth_texture_entry],
            });
        let shadow_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("shadows"),
            entries: &[
                layout_entry(
                    0,
                    wgpu::ShaderStages::FRAGMENT,
                    wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                ),
                depth_texture_entry,
                layout_entry(
                    2,
                    wgpu::ShaderStages::FRAGMENT,
                    wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Depth,
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                ),
            ],
        });

        let module = |name: &str| {
            device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(name),
                source: wgpu::ShaderSource::Wgsl(super::shaders::resolve(name).into()),
            })
        };
        let strands_module = module("strands.wgsl");
        let head_module = module("head.wgsl");
        // Per-sample composite over MSAA targets; plain textures without MSAA.
        let composite_source = super::shaders::resolve("composite.wgsl");
        let composite_source = if sample_count > 1 {
            composite_source
        } else {
            composite_source.replace("texture_multisampled_2d", "texture_2d")
        };
        let composite_module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("composite.wgsl"),
            source: wgpu::ShaderSource::Wgsl(composite_source.into()),
        });
        let layout = |groups: &[Option<&wgpu::BindGroupLayout>]| {
            device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: None,
                bind_group_layouts: groups,
                immediate_size: 0,
            })
        };
        let light_layout_hair = layout(&[Some(&frame_layout), Some(&strands_layout)]);
        let light_layout_head = layout(&[Some(&frame_layout)]);
        let opacity_layout_hair = layout(&[
            Some(&frame_layout),
            Some(&strands_layout),
            Some(&light_depth_layout),
        ]);
        let main_layout_hair = layout(&[
            Some(&frame_layout),
            Some(&strands_layout),
            Some(&shadow_layout),
        ]);
        let main_layout_head = layout(&[Some(&frame_layout), None, Some(&shadow_layout)]);
        let background_layout = layout(&[Some(&frame_layout)]);
        let unfiltered = |binding| {
            layout_entry(
                binding,
                wgpu::ShaderStages::FRAGMENT,
                wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Float { filterable: false },
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: sample_count > 1,
                },
            )
        };
        let hair_layers_layout =
            device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("hair layers"),
                entries: &[unfiltered(0), unfiltered(1)],
            });
        let composite_layout = layout(&[Some(&frame_layout), Some(&hair_layers_layout)]);

        let head_buffers = [
            Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<HeadVertex>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x4],
            }),
            Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<HeadInstance>() as u64,
                step_mode: wgpu::VertexStepMode::Instance,
                attributes: &wgpu::vertex_attr_array![3 => Float32x4, 4 => Float32x4, 5 => Float32x4, 6 => Float32x4, 7 => Float32x4],
            }),
        ];
        let depth_state = |write: bool| wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(write),
            // The backdrop sits at the far plane and never writes depth.
            depth_compare: Some(if write {
                wgpu::CompareFunction::Less
            } else {
                wgpu::CompareFunction::Always
            }),
            stencil: Default::default(),
            bias: Default::default(),
        };
        let strip = wgpu::PrimitiveState {
            topology: wgpu::PrimitiveTopology::TriangleStrip,
            ..Default::default()
        };
        let additive = wgpu::BlendState {
            color: wgpu::BlendComponent {
                src_factor: wgpu::BlendFactor::One,
                dst_factor: wgpu::BlendFactor::One,
                operation: wgpu::BlendOperation::Add,
            },
            alpha: wgpu::BlendComponent {
                src_factor: wgpu::BlendFactor::One,
                dst_factor: wgpu::BlendFactor::One,
                operation: wgpu::BlendOperation::Add,
            },
        };
        struct Spec<'a> {
            label: &'a str,
            layout: &'a wgpu::PipelineLayout,
            module: &'a wgpu::ShaderModule,
            vertex: &'a str,
            fragment: Option<&'a str>,
            buffers: &'a [Option<wgpu::VertexBufferLayout<'a>>],
            primitive: wgpu::PrimitiveState,
            targets: &'a [Option<wgpu::ColorTargetState>],
            depth: Option<wgpu::DepthStencilState>,
            samples: u32,
        }
        let build = |spec: Spec| {
            let targets = spec.targets;
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(spec.label),
                layout: Some(spec.layout),
                vertex: wgpu::VertexState {
                    module: spec.module,
                    entry_point: Some(spec.vertex),
                    compilation_options: Default::default(),
                    buffers: spec.buffers,
                },
                fragment: spec.fragment.map(|entry| wgpu::FragmentState {
                    module: spec.module,
                    entry_point: Some(entry),
                    compilation_options: Default::default(),
                    targets,
                }),
                primitive: spec.primitive,
                depth_stencil: spec.depth,
                multisample: wgpu::MultisampleState {
                    count: spec.samples,
                    ..Default::default()
                },
                multiview_mask: None,
                cache: None,
            })
        };
        let opacity_target = [Some(wgpu::ColorTargetState {
            format: OPACITY_FORMAT,
            blend: Some(additive),
            write_mask: wgpu::ColorWrites::ALL,
        })];
        let color_target = [Some(wgpu::ColorTargetState {
            format: color_format,
            blend: None,
            write_mask: wgpu::ColorWrites::ALL,
        })];
        // Weighted blended OIT: sums of weighted colour and weight, and the
        // product of (1 - alpha), whatever the order of the fragments.
        let product = wgpu::BlendComponent {
            src_factor: wgpu::BlendFactor::Zero,
            dst_factor: wgpu::BlendFactor::OneMinusSrc,
            operation: wgpu::BlendOperation::Add,
        };
        let oit_targets = [
            Some(wgpu::ColorTargetState {
                format: ACCUMULATION_FORMAT,
                blend: Some(additive),
                write_mask: wgpu::ColorWrites::ALL,
            }),
            Some(wgpu::ColorTargetState {
                format: REVEALAGE_FORMAT,
                blend: Some(wgpu::BlendState {
                    color: product,
                    alpha: product,
                }),
                write_mask: wgpu::ColorWrites::ALL,
            }),
        ];
        let composite_target = [Some(wgpu::ColorTargetState {
            format: color_format,
            blend: Some(wgpu::BlendState::ALPHA_BLENDING),
            write_mask: wgpu::ColorWrites::ALL,
        })];
        let pipelines = Pipelines {
            hair_depth: build(Spec {
                label: "hair light depth",
                layout: &light_layout_hair,
                module: &strands_module,
                vertex: "vs_hair_light",
                fragment: None,
                buffers: &[],
                primitive: strip,
                targets: &[],
                depth: Some(depth_state(true)),
                samples: 1,
            }),
            head_depth: build(Spec {
                label: "head light depth",
                layout: &light_layout_head,
                module: &head_module,
                vertex: "vs_head_light",
                fragment: None,
                buffers: &head_buffers,
                primitive: Default::default(),
                targets: &[],
                depth: Some(depth_state(true)),
                samples: 1,
            }),
            hair_opacity: build(Spec {
                label: "hair opacity",
                layout: &opacity_layout_hair,
                module: &strands_module,
                vertex: "vs_hair_light",
                fragment: Some("fs_hair_opacity"),
                buffers: &[],
                primitive: strip,
                targets: &opacity_target,
                depth: None,
                samples: 1,
            }),
            background: build(Spec {
                label: "background",
                layout: &background_layout,
                module: &head_module,
                vertex: "vs_background",
                fragment: Some("fs_background"),
                buffers: &[],
                primitive: Default::default(),
                targets: &color_target,
                depth: Some(depth_state(false)),
                samples: sample_count,
            }),
            head: build(Spec {
                label: "head",
                layout: &main_layout_head,
                module: &head_module,
                vertex: "vs_head",
                fragment: Some("fs_head"),
                buffers: &head_buffers,
                primitive: Default::default(),
                targets: &color_target,
                depth: Some(depth_state(true)),
                samples: sample_count,
            }),
            hair: build(Spec {
                label: "hair",
                layout: &main_layout_hair,
                module: &strands_module,
                vertex: "vs_hair",
                fragment: Some("fs_hair"),
                buffers: &[],
                primitive: strip,
                targets: &oit_targets,
                // Tested against the heads, never written: hair is blended.
                depth: Some(wgpu::DepthStencilState {
                    depth_write_enabled: Some(false),
                    ..depth_state(true)
                }),
                samples: sample_count,
            }),
            composite: build(Spec {
                label: "composite",
                layout: &composite_layout,
                module: &composite_module,
                vertex: "vs_composite",
                fragment: Some("fs_composite"),
                buffers: &[],
                primitive: Default::default(),
                targets: &composite_target,
                depth: None,
                samples: sample_count,
            }),
        };

        let frame_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("frame uniforms"),
            size: std::mem::size_of::<FrameUniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let frame_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("frame"),
            layout: &frame_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: frame_buffer.as_entire_binding(),
            }],
        });
        let shadows = ShadowTargets::new(ctx, &light_depth_layout, &shadow_layout);

        let head = head_mesh();
        let head_vertices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("head vertices"),
            contents: bytemuck::cast_slice(&head_vertices(&head, &[])),
            usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
        });
        let head_indices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("head indices"),
            contents: bytemuck::cast_slice(&head.indices),
            usage: wgpu::BufferUsages::INDEX,
        });
        let head_instances = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("head instances"),
            contents: bytemuck::bytes_of(&HeadInstance::new(
                Mat4::IDENTITY,
                &Shading::default(),
                0,
            )),
            usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
        });
        let draw_uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("draw uniforms"),
            size: DRAW_SLOT * DRAW_SLOTS as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        Renderer {
            pipelines,
            frame_buffer,
            frame_group,
            strands_layout,
            shadows,
            head_vertices,
            head_indices,
            head_index_count: head.indices.len() as u32,
            head_instances,
            head_instance_count: 1,
            draw_uniforms,
            hair_layers_layout,
            hair_draws: AtomicU32::new(0),
            head_draws: AtomicU32::new(0),
            sample_count,
            color_format,
        }
    }

    /// Tints the scalp under the roots of up to four hair meshes (scalp
    /// channels 0-3, chosen per head by [`HeadInstance`]) with the hair
    /// colour, so that partings and sparse roots show hair-coloured scalp.
    pub fn set_scalps(&self, ctx: &GpuContext, meshes: &[&HairMesh]) {
        let vertices = head_vertices(&head_mesh(), meshes);
        ctx.queue
            .write_buffer(&self.head_vertices, 0, bytemuck::cast_slice(&vertices));
    }

    /// The heads to draw (one per character).
    pub fn set_heads(&mut self, ctx: &GpuContext, heads: &[HeadInstance]) {
        let bytes: &[u8] = bytemuck::cast_slice(heads);
        if bytes.len() as u64 > self.head_instances.size() {
            self.head_instances = ctx.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("head instances"),
                size: bytes.len() as u64,
                usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
        }
        ctx.queue.write_buffer(&self.head_instances, 0, bytes);
        self.head_instance_count = heads.len() as u32;
    }

    /// Binds a frame's strands (vertices, records, characters) for drawing;
    /// rebuild it when the strands' buffers change.
    pub fn strands_bind_group(&self, ctx: &GpuContext, strands: &GpuStrands) -> wgpu::BindGroup {
        ctx.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("strands"),
            layout: &self.strands_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: strands.vertices.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: strands.records.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: strands.characters.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                        buffer: &self.draw_uniforms,
                        offset: 0,
                        size: wgpu::BufferSize::new(std::mem::size_of::<DrawUniform>() as u64),
                    }),
                },
            ],
        })
    }

    /// The uniforms of a frame.
    pub fn frame_uniforms(&self, settings: &RenderSettings, encode_srgb: bool) -> FrameUniforms {
        let camera = &settings.camera;
        let aspect = settings.width as f32 / settings.height as f32;
        let view_proj = camera.projection(aspect) * camera.view();
        let (min, max) = settings.scene_bounds;
        let centre = (min + max) * 0.5;
        let radius = (max - min).length() * 0.5;
        let light = settings.light.to_vector();
        let light_eye = centre + light * (radius * 2.0);
        let up = if light.y.abs() > 0.95 {
            Vec3::Z
        } else {
            Vec3::Y
        };
        let light_view = glam::camera::rh::view::look_at_mat4(light_eye, centre, up);
        let (near, far) = (radius * 0.9, radius * 3.1);
        let light_proj = glam::camera::rh::proj::directx::orthographic(
            -radius, radius, -radius, radius, near, far,
        );
        let depth_range = far - near;
        FrameUniforms {
            view_proj,
            light_view_proj: light_proj * light_view,
            eye: camera.eye().extend(1.0),
            light_dir: light.extend(2.2),
            skin_color: Vec4::new(
                srgb_to_linear(0.80),
                srgb_to_linear(0.60),
                srgb_to_linear(0.50),
                0.0,
            ),
            opacity_layers: Vec4::from_array(OPACITY_LAYER_ENDS_CM) / depth_range,
            viewport: Vec4::new(
                settings.width as f32,
                settings.height as f32,
                camera.pixel_size_at_unit_distance(settings.height),
                2.0 * radius / SHADOW_MAP_SIZE as f32,
            ),
            strand: Vec4::new(0.0, 0.35, STRAND_OPACITY, settings.min_pixel_width),
            misc: [encode_srgb as u32, 0, 0, 0],
            oit: Vec4::new(
                (camera.eye().distance(centre) - radius).max(0.0),
                OIT_DEPTH_SCALE_CM,
                0.0,
                0.0,
            ),
        }
    }

    /// Records the shadow passes (when `update_shadows`) and the camera pass
    /// into `encoder`, drawing into `targets`. With `timestamps`, writes
    /// query 2 at the start of the first pass and 3 at the end of the last.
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
        self.write_draw_uniforms(ctx, hair.strands);
        // The shadow maps depend on the strands and the light only, not on
        // the camera: a viewer that only orbits keeps them.
        if update_shadows {
            self.encode_shadows(encoder, hair, timestamps);
        }
        let start = (!update_shadows).then_some(timestamps).flatten();
        self.encode_camera_pass(encoder, hair, targets, start, timestamps);
    }

    /// One slot per level for the camera pass, then one per level for the
    /// light passes (strided).
    fn write_draw_uniforms(&self, ctx: &GpuContext, strands: &GpuStrands) {
        let mut slots = vec![0u8; DRAW_SLOT as usize * DRAW_SLOTS];
        for (i, level) in strands
            .levels
            .iter()
            .enumerate()
            .take(crate::lod::MAX_LEVELS)
        {
            let stride = level_shadow_stride(level, strands.strand_count);
            let vertex_step = match strands.mode {
                super::StrandMode::OnTheFly => 1,
                super::StrandMode::Explicit => 1 << level.level,
            };
            for (slot, stride) in [(i, 1), (crate::lod::MAX_LEVELS + i, stride)] {
                let uniform = DrawUniform {
                    first_strand: level.first_strand,
                    end_strand: level.end_strand,
                    stride,
                    segments: level.segments,
                    vertex_step,
                    _pad: [0; 3],
                };
                let at = slot * DRAW_SLOT as usize;
                slots[at..at + std::mem::size_of::<DrawUniform>()]
                    .copy_from_slice(bytemuck::bytes_of(&uniform));
            }
        }
        ctx.queue.write_buffer(&self.draw_uniforms, 0, &slots);
    }

    /// Draws every level of the hair into `pass`: strided for the light passes.
    fn draw_hair(&self, pass: &mut wgpu::RenderPass<'_>, hair: DrawnStrands<'_>, light: bool) {
        let strands = hair.strands;
        for (i, level) in strands
            .levels
            .iter()
            .enumerate()
            .take(crate::lod::MAX_LEVELS)
        {
            let stride = if light {
                level_shadow_stride(level, strands.strand_count)
            } else {
                1
            };
            let slot = if light { crate::lod::MAX_LEVELS + i } else { i };
            pass.set_bind_group(1, hair.bind_group, &[(slot as u64 * DRAW_SLOT) as u32]);
            let count = level.end_strand - level.first_strand;
            pass.draw(0..(level.segments + 1) * 2, 0..count.div_ceil(stride));
            self.hair_draws.fetch_add(1, Ordering::Relaxed);
        }
    }

    fn encode_shadows(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        hair: DrawnStrands<'_>,
        timestamps: Option<&wgpu::QuerySet>,
    ) {
        let depth_only = |view| wgpu::RenderPassDepthStencilAttachment {
            view,
            depth_ops: Some(wgpu::Operations {
                load: wgpu::LoadOp::Clear(1.0),
                store: wgpu::StoreOp::Store,
            }),
            stencil_ops: None,
        };
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("head shadow"),
                depth_stencil_attachment: Some(depth_only(&self.shadows.head_depth_view)),
                timestamp_writes: timestamps.map(|query_set| wgpu::RenderPassTimestampWrites {
                    query_set,
                    beginning_of_pass_write_index: Some(2),
                    end_of_pass_write_index: None,
                }),
                ..Default::default()
            });
            pass.set_bind_group(0, &self.frame_group, &[]);
            pass.set_pipeline(&self.pipelines.head_depth);
            self.draw_head(&mut pass);
        }
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("hair light depth"),
                depth_stencil_attachment: Some(depth_only(&self.shadows.hair_depth_view)),
                ..Default::default()
            });
            pass.set_bind_group(0, &self.frame_group, &[]);
            pass.set_pipeline(&self.pipelines.hair_depth);
            self.draw_hair(&mut pass, hair, true);
        }
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("deep opacity"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &self.shadows.opacity_view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                ..Default::default()
            });
            pass.set_bind_group(0, &self.frame_group, &[]);
            pass.set_bind_group(2, &self.shadows.light_depth_group, &[]);
            pass.set_pipeline(&self.pipelines.hair_opacity);
            self.draw_hair(&mut pass, hair, true);
        }
    }

    /// The camera's view in three passes: the opaque backdrop and heads
    /// (MSAA, depth kept), the hair's blend sums tested against that depth,
    /// and their resolve over the opaque image.
    fn encode_camera_pass(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        hair: DrawnStrands<'_>,
        targets: &FrameTargets,
        start: Option<&wgpu::QuerySet>,
        end: Option<&wgpu::QuerySet>,
    ) {
        fn attachment<'a>(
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
        // The opaque colour stays multisampled until the composite resolves it.
        let colour = targets
            .msaa_color
            .as_ref()
            .unwrap_or(&targets.resolved_view);
        let resolve = targets.msaa_color.as_ref().map(|_| &targets.resolved_view);
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("opaque"),
                color_attachments: &[attachment(
                    colour,
                    None,
                    wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                )],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &targets.depth,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Store,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: start.map(|query_set| wgpu::RenderPassTimestampWrites {
                    query_set,
                    beginning_of_pass_write_index: Some(2),
                    end_of_pass_write_index: None,
                }),
                ..Default::default()
            });
            pass.set_bind_group(0, &self.frame_group, &[]);
            pass.set_pipeline(&self.pipelines.background);
            pass.draw(0..3, 0..1);
            pass.set_bind_group(2, &self.shadows.shadow_group, &[]);
            pass.set_pipeline(&self.pipelines.head);
            self.draw_head(&mut pass);
        }
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("hair"),
                color_attachments: &[
                    attachment(
                        &targets.accumulation,
                        None,
                        wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                    ),
                    attachment(
                        &targets.revealage,
                        None,
                        wgpu::LoadOp::Clear(wgpu::Color::WHITE),
                    ),
                ],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &targets.depth,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Load,
                        store: wgpu::StoreOp::Discard,
                    }),
                    stencil_ops: None,
                }),
                ..Default::default()
            });
            pass.set_bind_group(0, &self.frame_group, &[]);
            pass.set_bind_group(2, &self.shadows.shadow_group, &[]);
            pass.set_pipeline(&self.pipelines.hair);
            self.draw_hair(&mut pass, hair, false);
        }
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("composite"),
                color_attachments: &[attachment(colour, resolve, wgpu::LoadOp::Load)],
                timestamp_writes: end.map(|query_set| wgpu::RenderPassTimestampWrites {
                    query_set,
                    beginning_of_pass_write_index: None,
                    end_of_pass_write_index: Some(3),
                }),
                ..Default::default()
            });
            pass.set_bind_group(0, &self.frame_group, &[]);
            pass.set_bind_group(1, &targets.hair_layers, &[]);
            pass.set_pipeline(&self.pipelines.composite);
            pass.draw(0..3, 0..1);
        }
    }

    /// (hair draws, head draws) recorded since the last call: what a frame
    /// really cost in draw calls, for the stats and the tests.
    pub fn take_draw_counts(&self) -> (u32, u32) {
        (
            self.hair_draws.swap(0, Ordering::Relaxed),
            self.head_draws.swap(0, Ordering::Relaxed),
        )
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
        encoder.copy_texture_to_buffer(
            self.shadows.opacity.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &staging,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(row),
                    rows_per_image: Some(SHADOW_MAP_SIZE),
                },
            },
            self.shadows.opacity.size(),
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

    fn draw_head(&self, pass: &mut wgpu::RenderPass<'_>) {
        pass.set_vertex_buffer(0, self.head_vertices.slice(..));
        pass.set_vertex_buffer(1, self.head_instances.slice(..));
        pass.set_index_buffer(self.head_indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..self.head_index_count, 0, 0..self.head_instance_count);
        self.head_draws.fetch_add(1, Ordering::Relaxed);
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
        mut encoder: wgpu::CommandEncoder,
        targets: &FrameTargets,
    ) -> Result<Vec<u8>, GpuError> {
        let (width, height) = (targets.width, targets.height);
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
            wgpu::TexelCopyTextureInfo {
                texture: &targets.resolved,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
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
}

/// One head vertex. Mirrors `HeadVertex` in shaders/head.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct HeadVertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
    /// Per scalp channel (one hair mesh each): 1 under its roots, 0 on bare skin.
    pub scalp: [f32; 4],
}

/// The head's vertices, with the scalp weights of up to four hair meshes
/// (none: all skin).
pub fn head_vertices(head: &crate::head::TriangleMesh, hair: &[&HairMesh]) -> Vec<HeadVertex> {
    let channels: Vec<Vec<f32>> = hair
        .iter()
        .take(4)
        .map(|mesh| scalp_weights(head, mesh))
        .collect();
    head.positions
        .iter()
        .zip(&head.normals)
        .enumerate()
        .map(|(i, (p, n))| {
            let mut scalp = [0.0; 4];
            for (channel, weights) in channels.iter().enumerate() {
                scalp[channel] = weights[i];
            }
            HeadVertex {
                position: p.to_array(),
                normal: n.to_array(),
                scalp,
            }
        })
        .collect()
}

/// Per head vertex, how much it is scalp under `mesh`: a vertex is scalp
/// when it lies within a couple of centimetres of the root layer, which is
/// sampled finely face by face.
fn scalp_weights(head: &crate::head::TriangleMesh, mesh: &HairMesh) -> Vec<f32> {
    let mut roots = Vec::new();
    {
        let arrays = crate::strands::HairMeshArrays::new(mesh);
        for face in &arrays.faces {
            for i in 0..=4 {
                for j in 0..=4 {
                    let local = glam::Vec2::new(i as f32, j as f32) / 4.0;
                    let weights = crate::strands::face_corner_weights(face, local);
                    roots
                        .push(crate::strands::evaluate_point(&arrays, face, weights, 0.0).position);
                }
            }
        }
    }
    head.positions
        .iter()
        .map(|p| {
            let nearest = roots
                .iter()
                .map(|r| r.distance_squared(*p))
                .fold(f32::INFINITY, f32::min)
                .sqrt();
            let scalp = 1.0 - ((nearest - 0.8) / 1.2).clamp(0.0, 1.0);
            scalp * scalp * (3.0 - 2.0 * scalp)
        })
        .collect()
}

impl ShadowTargets {
    fn new(
        ctx: &GpuContext,
        light_depth_layout: &wgpu::BindGroupLayout,
        shadow_layout: &wgpu::BindGroupLayout,
    ) -> Self {
        let device = &ctx.device;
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
        let opacity = texture("deep opacity", OPACITY_FORMAT);
        let opacity_view = opacity.create_view(&Default::default());
        let light_depth_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("light depth"),
            layout: light_depth_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 1,
                resource: wgpu::BindingResource::TextureView(&hair_depth_view),
            }],
        });
        let shadow_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("shadows"),
            layout: shadow_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(&opacity_view),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(&hair_depth_view),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::TextureView(&head_depth_view),
                },
            ],
        });
        ShadowTargets {
            opacity,
            hair_depth_view,
            head_depth_view,
            opacity_view,
            light_depth_group,
            shadow_group,
        }
    }
}

impl FrameTargets {
    /// Attachments of `width` x `height` for `renderer`'s pipelines.
    pub fn new(ctx: &GpuContext, renderer: &Renderer, width: u32, height: u32) -> Self {
        let device = &ctx.device;
        let sample_count = renderer.sample_count;
        let size = wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        };
        let texture = |label: &str, format, samples, usage| {
            device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size,
                    mip_level_count: 1,
                    sample_count: samples,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage,
                    view_formats: &[],
                })
                .create_view(&Default::default())
        };
        let readable =
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING;
        let msaa_color = (sample_count > 1).then(|| {
            texture(
                "msaa colour",
                renderer.color_format,
                sample_count,
                wgpu::TextureUsages::RENDER_ATTACHMENT,
            )
        });
        let depth = texture(
            "depth",
            DEPTH_FORMAT,
            sample_count,
            wgpu::TextureUsages::RENDER_ATTACHMENT,
        );
        let resolved = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("colour"),
            size,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: renderer.color_format,
            usage: readable | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let resolved_view = resolved.create_view(&Default::default());
        let accumulation = texture(
            "hair accumulation",
            ACCUMULATION_FORMAT,
            sample_count,
            readable,
        );
        let revealage = texture("hair revealage", REVEALAGE_FORMAT, sample_count, readable);
        let hair_layers = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("hair layers"),
            layout: &renderer.hair_layers_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(&accumulation),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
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
