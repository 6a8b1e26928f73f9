//! What every pass's pipelines share: the [`Phase`]s a primitive draws in,
//! the formats, the bind group layouts (their bindings from
//! [`crate::gpu::bindings`]), and one pipeline builder that the ribbon,
//! head and composite pipelines (and the fallback's) are variants of.

use crate::gpu::bindings::{composite as composite_slots, render as slots, Slot};
use crate::layout::DrawUniform;

/// What a pass draws for: each primitive has a pipeline per phase it takes
/// part in, and draws nothing in the others.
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

/// Format the native renderer produces (sRGB-encoded by the hardware).
pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
pub(super) const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// Four deep opacity layers (the map has two of these: eight layers).
pub(super) const OPACITY_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
/// The hair's weighted colour and weight sums (blendable in core WebGPU).
pub(super) const ACCUMULATION_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
/// The product of the hair fragments' (1 - alpha).
pub(super) const REVEALAGE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R16Float;

/// dst + src, colour and alpha: the deep opacity layers and the hair's sums.
pub(super) const ADDITIVE: wgpu::BlendState = wgpu::BlendState {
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

/// dst * (1 - src): the hair's revealage, a product in any order.
pub(super) const PRODUCT: wgpu::BlendState = {
    let product = wgpu::BlendComponent {
        src_factor: wgpu::BlendFactor::Zero,
        dst_factor: wgpu::BlendFactor::OneMinusSrc,
        operation: wgpu::BlendOperation::Add,
    };
    wgpu::BlendState {
        color: product,
        alpha: product,
    }
};

/// Ribbons: two vertices per strand point.
pub(super) const STRIP: wgpu::PrimitiveState = wgpu::PrimitiveState {
    topology: wgpu::PrimitiveTopology::TriangleStrip,
    strip_index_format: None,
    front_face: wgpu::FrontFace::Ccw,
    cull_mode: None,
    unclipped_depth: false,
    polygon_mode: wgpu::PolygonMode::Fill,
    conservative: false,
};

/// Depth-tested and written, or (the backdrop at the far plane) neither.
pub(super) fn depth_state(write: bool) -> wgpu::DepthStencilState {
    wgpu::DepthStencilState {
        format: DEPTH_FORMAT,
        depth_write_enabled: Some(write),
        depth_compare: Some(if write {
            wgpu::CompareFunction::Less
        } else {
            wgpu::CompareFunction::Always
        }),
        stencil: Default::default(),
        bias: Default::default(),
    }
}

fn entry(
    slot: Slot,
    visibility: wgpu::ShaderStages,
    ty: wgpu::BindingType,
) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding: slot.binding,
        visibility,
        ty,
        count: None,
    }
}

fn texture_entry(
    slot: Slot,
    sample_type: wgpu::TextureSampleType,
    multisampled: bool,
) -> wgpu::BindGroupLayoutEntry {
    texture_entry_of(
        slot,
        wgpu::ShaderStages::FRAGMENT,
        sample_type,
        multisampled,
        wgpu::TextureViewDimension::D2,
    )
}

/// A shadow map: one layer per light (shadows.rs), read by fragments and
/// by the camera's hair vertices (the rim's light).
fn shadow_map_entry(
    slot: Slot,
    sample_type: wgpu::TextureSampleType,
) -> wgpu::BindGroupLayoutEntry {
    texture_entry_of(
        slot,
        wgpu::ShaderStages::VERTEX_FRAGMENT,
        sample_type,
        false,
        wgpu::TextureViewDimension::D2Array,
    )
}

fn texture_entry_of(
    slot: Slot,
    stages: wgpu::ShaderStages,
    sample_type: wgpu::TextureSampleType,
    multisampled: bool,
    view_dimension: wgpu::TextureViewDimension,
) -> wgpu::BindGroupLayoutEntry {
    entry(
        slot,
        stages,
        wgpu::BindingType::Texture {
            sample_type,
            view_dimension,
            multisampled,
        },
    )
}

/// The bind group layouts of every render pipeline.
pub(super) struct Layouts {
    /// Group 0 everywhere: the frame's uniforms.
    pub frame: wgpu::BindGroupLayout,
    /// The drawn strands: vertices, records, characters, the draw's uniforms.
    pub strands: wgpu::BindGroupLayout,
    /// The hair's light depth alone (the deep opacity pass reads it).
    pub light_depth: wgpu::BindGroupLayout,
    /// The deep opacity map and both light depth maps (the camera passes).
    pub shadows: wgpu::BindGroupLayout,
    /// The hair's blend sums, as the composite reads them.
    pub hair_layers: wgpu::BindGroupLayout,
}

impl Layouts {
    pub fn new(device: &wgpu::Device, sample_count: u32) -> Self {
        let layout = |label, entries: &[wgpu::BindGroupLayoutEntry]| {
            device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some(label),
                entries,
            })
        };
        let vertex_storage = |slot| {
            entry(
                slot,
                wgpu::ShaderStages::VERTEX,
                wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Storage { read_only: true },
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
            )
        };
        let depth = wgpu::TextureSampleType::Depth;
        let blend_sums = wgpu::TextureSampleType::Float { filterable: false };
        let opacity = wgpu::TextureSampleType::Float { filterable: true };
        Layouts {
            frame: layout(
                "frame",
                &[entry(
                    slots::FRAME,
                    wgpu::ShaderStages::VERTEX_FRAGMENT,
                    wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                )],
            ),
            strands: layout(
                "strands",
                &[
                    vertex_storage(slots::STRAND_VERTICES),
                    vertex_storage(slots::STRAND_RECORDS),
                    vertex_storage(slots::CHARACTERS),
                    entry(
                        slots::DRAW,
                        wgpu::ShaderStages::VERTEX_FRAGMENT,
                        wgpu::BindingType::Buffer {
                            ty: wgpu::BufferBindingType::Uniform,
                            has_dynamic_offset: true,
                            min_binding_size: wgpu::BufferSize::new(
                                std::mem::size_of::<DrawUniform>() as u64,
                            ),
                        },
                    ),
                ],
            ),
            light_depth: layout("light depth", &[shadow_map_entry(slots::HAIR_DEPTH, depth)]),
            shadows: layout(
                "shadows",
                &[
                    shadow_map_entry(slots::OPACITY_MAP, opacity),
                    shadow_map_entry(slots::HAIR_DEPTH, depth),
                    shadow_map_entry(slots::HEAD_DEPTH, depth),
                    shadow_map_entry(slots::OPACITY_MAP_FAR, opacity),
                ],
            ),
            hair_layers: layout(
                "hair layers",
                &[
                    texture_entry(composite_slots::ACCUMULATION, blend_sums, sample_count > 1),
                    texture_entry(composite_slots::REVEALAGE, blend_sums, sample_count > 1),
                ],
            ),
        }
    }
}

/// A pipeline layout with each bind group layout at its group index (the
/// groups between are left empty).
pub(super) fn pipeline_layout(
    device: &wgpu::Device,
    groups: &[(u32, &wgpu::BindGroupLayout)],
) -> wgpu::PipelineLayout {
    let count = groups
        .iter()
        .map(|(g, _)| *g as usize + 1)
        .max()
        .unwrap_or(0);
    let mut layouts: Vec<Option<&wgpu::BindGroupLayout>> = vec![None; count];
    for (group, layout) in groups {
        layouts[*group as usize] = Some(layout);
    }
    device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: None,
        bind_group_layouts: &layouts,
        immediate_size: 0,
    })
}

/// A shader of `shaders/`, its imports resolved.
pub(super) fn shader_module(
    device: &wgpu::Device,
    name: &str,
    source: String,
) -> wgpu::ShaderModule {
    device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(name),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    })
}

/// What differs between the render pipelines.
pub(super) struct PipelineSpec<'a> {
    pub label: &'a str,
    pub layout: &'a wgpu::PipelineLayout,
    pub module: &'a wgpu::ShaderModule,
    pub vertex: &'a str,
    /// `None`: depth only.
    pub fragment: Option<&'a str>,
    pub buffers: &'a [Option<wgpu::VertexBufferLayout<'a>>],
    pub primitive: wgpu::PrimitiveState,
    pub targets: &'a [Option<wgpu::ColorTargetState>],
    pub depth: Option<wgpu::DepthStencilState>,
    pub samples: u32,
}

pub(super) fn build_pipeline(device: &wgpu::Device, spec: PipelineSpec) -> wgpu::RenderPipeline {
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
            targets: spec.targets,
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
}

/// One colour target of `format`, blended by `blend`.
pub(super) fn target(
    format: wgpu::TextureFormat,
    blend: Option<wgpu::BlendState>,
) -> Option<wgpu::ColorTargetState> {
    Some(wgpu::ColorTargetState {
        format,
        blend,
        write_mask: wgpu::ColorWrites::ALL,
    })
}
