//! Where every resource a shader reads is bound, named as the shader names
//! it: one table per shader family, used by the Rust that builds the bind
//! group layouts and bind groups, and checked against every shader's
//! `@group(g) @binding(b) var name` by `tests/shaders.rs`. A binding moved
//! on one side only fails that test instead of binding the wrong buffer.
//!
//! ```text
//!  generate.wgsl          group 0: uniforms, the scene's arrays, a frame's bundles and outputs
//!  strands.wgsl head.wgsl group 0: frame   1: strands (hair only)   2: shadow maps
//!  simulate.wgsl          group 0: noise uniforms, the crowd's particles, constraints, frames
//!  composite.wgsl         group 0: the hair's blend sums
//! ```

/// One bound resource: the shader's variable name and where it sits.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Slot {
    pub name: &'static str,
    pub group: u32,
    pub binding: u32,
}

const fn slot(name: &'static str, group: u32, binding: u32) -> Slot {
    Slot {
        name,
        group,
        binding,
    }
}

/// The generation kernels (`generate.wgsl`), one group.
pub mod generate {
    use super::{slot, Slot};
    pub const UNIFORMS: Slot = slot("uniforms", 0, 0);
    pub const CHARACTERS: Slot = slot("characters", 0, 1);
    pub const MESH_VERTICES: Slot = slot("mesh_vertices", 0, 2);
    pub const FACES: Slot = slot("faces", 0, 3);
    pub const FIRST_STRAND: Slot = slot("first_strand", 0, 4);
    pub const TIP_TEXTURE: Slot = slot("tip_texture", 0, 5);
    pub const BUNDLES: Slot = slot("bundles", 0, 6);
    /// Written by the kernels.
    pub const STRAND_VERTICES: Slot = slot("strand_vertices", 0, 7);
    /// Written by the kernels.
    pub const STRAND_RECORDS: Slot = slot("strand_records", 0, 8);
    pub const ALL: &[Slot] = &[
        UNIFORMS,
        CHARACTERS,
        MESH_VERTICES,
        FACES,
        FIRST_STRAND,
        TIP_TEXTURE,
        BUNDLES,
        STRAND_VERTICES,
        STRAND_RECORDS,
    ];
}

/// The hair's dynamics (`simulate.wgsl`), one group.
pub mod simulate {
    use super::{slot, Slot};
    pub const UNIFORMS: Slot = slot("uniforms", 0, 0);
    /// Written by the kernel.
    pub const PARTICLES: Slot = slot("particles", 0, 1);
    pub const REST: Slot = slot("rest", 0, 2);
    pub const DISTANCES: Slot = slot("distances", 0, 3);
    pub const PRISMS: Slot = slot("prisms", 0, 4);
    pub const COLOUR_STARTS: Slot = slot("colour_starts", 0, 5);
    pub const CHARACTERS: Slot = slot("characters", 0, 6);
    pub const FRAMES: Slot = slot("frames", 0, 7);
    pub const ALL: &[Slot] = &[
        UNIFORMS,
        PARTICLES,
        REST,
        DISTANCES,
        PRISMS,
        COLOUR_STARTS,
        CHARACTERS,
        FRAMES,
    ];
}

/// The hair ribbons (`strands.wgsl`) and the head (`head.wgsl`).
pub mod render {
    use super::{slot, Slot};
    pub const FRAME_GROUP: u32 = 0;
    pub const STRANDS_GROUP: u32 = 1;
    pub const SHADOWS_GROUP: u32 = 2;
    pub const FRAME: Slot = slot("frame", FRAME_GROUP, 0);
    pub const STRAND_VERTICES: Slot = slot("strand_vertices", STRANDS_GROUP, 0);
    pub const STRAND_RECORDS: Slot = slot("strand_records", STRANDS_GROUP, 1);
    pub const CHARACTERS: Slot = slot("characters", STRANDS_GROUP, 2);
    /// The level's draw uniforms, at a dynamic offset.
    pub const DRAW: Slot = slot("draw", STRANDS_GROUP, 3);
    pub const OPACITY_MAP: Slot = slot("opacity_map", SHADOWS_GROUP, 0);
    pub const HAIR_DEPTH: Slot = slot("hair_depth", SHADOWS_GROUP, 1);
    pub const HEAD_DEPTH: Slot = slot("head_depth", SHADOWS_GROUP, 2);
    /// The deep opacity map's far four layers (`OPACITY_MAP` the near four).
    pub const OPACITY_MAP_FAR: Slot = slot("opacity_map_far", SHADOWS_GROUP, 3);
    pub const ALL: &[Slot] = &[
        FRAME,
        STRAND_VERTICES,
        STRAND_RECORDS,
        CHARACTERS,
        DRAW,
        OPACITY_MAP,
        HAIR_DEPTH,
        HEAD_DEPTH,
        OPACITY_MAP_FAR,
    ];
}

/// The composite pass (`composite.wgsl`).
pub mod composite {
    use super::{slot, Slot};
    pub const HAIR_LAYERS_GROUP: u32 = 0;
    pub const ACCUMULATION: Slot = slot("accumulation", HAIR_LAYERS_GROUP, 0);
    pub const REVEALAGE: Slot = slot("revealage", HAIR_LAYERS_GROUP, 1);
    pub const ALL: &[Slot] = &[ACCUMULATION, REVEALAGE];
}

/// `shaders/fallback.wgsl` (the WebGL2 fallback): the frame as everywhere,
/// the strands' look per draw, and the composite's two sums (group 3, past
/// the groups camera.wgsl declares).
pub mod fallback {
    use super::{slot, Slot};
    pub const FRAME_GROUP: u32 = 0;
    pub const STRANDS_GROUP: u32 = 1;
    pub const SUMS_GROUP: u32 = 3;
    pub const FRAME: Slot = slot("frame", FRAME_GROUP, 0);
    pub const STRANDS: Slot = slot("strands", STRANDS_GROUP, 0);
    pub const ACCUMULATION: Slot = slot("accumulation", SUMS_GROUP, 0);
    pub const OPTICAL_DEPTH: Slot = slot("optical_depth", SUMS_GROUP, 1);
    pub const ALL: &[Slot] = &[FRAME, STRANDS, ACCUMULATION, OPTICAL_DEPTH];
}

/// Every shader with bindings and the table it binds by.
pub const SHADERS: &[(&str, &[Slot])] = &[
    ("generate.wgsl", generate::ALL),
    ("strands.wgsl", render::ALL),
    ("head.wgsl", render::ALL),
    ("simulate.wgsl", simulate::ALL),
    ("composite.wgsl", composite::ALL),
    ("fallback.wgsl", fallback::ALL),
];

/// A bind group of whole buffers, each at its slot's binding (one group).
pub fn bind_buffers(
    device: &wgpu::Device,
    label: &str,
    layout: &wgpu::BindGroupLayout,
    buffers: &[(Slot, &wgpu::Buffer)],
) -> wgpu::BindGroup {
    let entries: Vec<wgpu::BindGroupEntry> = buffers
        .iter()
        .map(|(slot, buffer)| wgpu::BindGroupEntry {
            binding: slot.binding,
            resource: buffer.as_entire_binding(),
        })
        .collect();
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some(label),
        layout,
        entries: &entries,
    })
}

/// A compute shader of one bind group of buffers, ready to dispatch: its
/// group's layout and a pipeline for each entry point asked for.
pub struct ComputeKernels<const N: usize> {
    pub layout: wgpu::BindGroupLayout,
    pub pipelines: [wgpu::ComputePipeline; N],
}

/// Compiles `shader` (a file under `shaders/`) and lays out its one group
/// from its slot table: `uniforms` is a uniform buffer, the slots in
/// `written` are storage the shader writes, every other slot read-only
/// storage. The generator's and the dynamics' kernels are built here.
pub fn compute_kernels<const N: usize>(
    device: &wgpu::Device,
    shader: &'static str,
    slots: &[Slot],
    uniforms: Slot,
    written: &[Slot],
    entry_points: [&str; N],
) -> ComputeKernels<N> {
    let label = shader.trim_end_matches(".wgsl");
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(shader),
        source: wgpu::ShaderSource::Wgsl(super::shaders::resolve(shader).into()),
    });
    let entries: Vec<wgpu::BindGroupLayoutEntry> = slots
        .iter()
        .map(|slot| wgpu::BindGroupLayoutEntry {
            binding: slot.binding,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty: wgpu::BindingType::Buffer {
                ty: if *slot == uniforms {
                    wgpu::BufferBindingType::Uniform
                } else {
                    wgpu::BufferBindingType::Storage {
                        read_only: !written.contains(slot),
                    }
                },
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        })
        .collect();
    let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some(label),
        entries: &entries,
    });
    let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some(label),
        bind_group_layouts: &[Some(&layout)],
        immediate_size: 0,
    });
    let pipelines = entry_points.map(|entry| {
        device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some(entry),
            layout: Some(&pipeline_layout),
            module: &module,
            entry_point: Some(entry),
            compilation_options: Default::default(),
            cache: None,
        })
    });
    ComputeKernels { layout, pipelines }
}
