//! The strand generation kernel (`shaders/generate.wgsl`) on the GPU:
//! uploads [`GeneratorInputs`], dispatches one invocation per strand, and
//! leaves the styled vertices in a storage buffer that the renderer pulls
//! from directly (or that [`GpuStrands::read_back`] copies out for export
//! and the GPU-equals-CPU test).

use super::shaders;
use super::{GpuContext, GpuError};
use crate::noise::PERMUTATION;
use crate::strands::{GeneratorInputs, StrandVertex};
use wgpu::util::DeviceExt;

/// Invocations per workgroup; keep in sync with `@workgroup_size` in generate.wgsl.
pub const WORKGROUP_SIZE: u32 = 64;

/// The compiled kernel.
pub struct GpuGenerator {
    pipeline: wgpu::ComputePipeline,
    layout: wgpu::BindGroupLayout,
}

/// Generated strands living on the GPU, with the inputs they came from.
pub struct GpuStrands {
    pub vertices: wgpu::Buffer,
    pub strand_count: u32,
    pub vertices_per_strand: u32,
    bind_group: wgpu::BindGroup,
}

fn storage_entry(binding: u32, read_only: bool) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Storage { read_only },
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

impl GpuGenerator {
    pub fn new(ctx: &GpuContext) -> Self {
        let module = ctx
            .device
            .create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some("generate.wgsl"),
                source: wgpu::ShaderSource::Wgsl(shaders::resolve("generate.wgsl").into()),
            });
        let mut entries = vec![wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        }];
        entries.extend((1..=5).map(|b| storage_entry(b, true)));
        entries.push(storage_entry(6, false));
        let layout = ctx
            .device
            .create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("generate"),
                entries: &entries,
            });
        let pipeline_layout = ctx
            .device
            .create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("generate"),
                bind_group_layouts: &[Some(&layout)],
                immediate_size: 0,
            });
        let pipeline = ctx
            .device
            .create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some("generate"),
                layout: Some(&pipeline_layout),
                module: &module,
                entry_point: Some("generate"),
                compilation_options: Default::default(),
                cache: None,
            });
        GpuGenerator { pipeline, layout }
    }

    /// Uploads the inputs and allocates the output buffer (generation itself
    /// is recorded by [`GpuGenerator::dispatch`]).
    pub fn upload(
        &self,
        ctx: &GpuContext,
        inputs: &GeneratorInputs,
    ) -> Result<GpuStrands, GpuError> {
        let device = &ctx.device;
        let vertices_per_strand = inputs.params.segments + 1;
        let vertex_bytes = inputs.params.strand_count as u64
            * vertices_per_strand as u64
            * std::mem::size_of::<StrandVertex>() as u64;
        let limit = ctx
            .limits
            .max_storage_buffer_binding_size
            .min(ctx.limits.max_buffer_size);
        if vertex_bytes > limit {
            return Err(GpuError::TooLarge {
                what: "the strand vertex buffer",
                needed: vertex_bytes,
                limit,
            });
        }
        let storage = |label: &str, contents: &[u8]| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
            })
        };
        let params = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("generate params"),
            contents: bytemuck::bytes_of(&inputs.params),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
        let permutation: Vec<u32> = PERMUTATION.iter().map(|&p| p as u32).collect();
        let mesh_vertices = storage("mesh vertices", bytemuck::cast_slice(&inputs.mesh.vertices));
        let faces = storage("faces", bytemuck::cast_slice(&inputs.mesh.faces));
        let first_strand = storage("first strand", bytemuck::cast_slice(&inputs.first_strand));
        let tip_texture = storage("tip texture", bytemuck::cast_slice(&inputs.tip_texture));
        let permutation = storage("permutation", bytemuck::cast_slice(&permutation));
        let vertices = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("strand vertices"),
            size: vertex_bytes.max(32),
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let buffers = [
            &params,
            &mesh_vertices,
            &faces,
            &first_strand,
            &tip_texture,
            &permutation,
            &vertices,
        ];
        let entries: Vec<wgpu::BindGroupEntry> = buffers
            .iter()
            .enumerate()
            .map(|(binding, buffer)| wgpu::BindGroupEntry {
                binding: binding as u32,
                resource: buffer.as_entire_binding(),
            })
            .collect();
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("generate"),
            layout: &self.layout,
            entries: &entries,
        });
        Ok(GpuStrands {
            vertices,
            strand_count: inputs.params.strand_count,
            vertices_per_strand,
            bind_group,
        })
    }

    /// Records the generation of all strands into `encoder`.
    pub fn dispatch(&self, encoder: &mut wgpu::CommandEncoder, strands: &GpuStrands) {
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("generate strands"),
            timestamp_writes: None,
        });
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &strands.bind_group, &[]);
        pass.dispatch_workgroups(strands.strand_count.div_ceil(WORKGROUP_SIZE), 1, 1);
    }

    /// Uploads, generates and waits: the strands are ready on return.
    pub fn generate(
        &self,
        ctx: &GpuContext,
        inputs: &GeneratorInputs,
    ) -> Result<GpuStrands, GpuError> {
        let strands = self.upload(ctx, inputs)?;
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        self.dispatch(&mut encoder, &strands);
        ctx.queue.submit([encoder.finish()]);
        Ok(strands)
    }
}

impl GpuStrands {
    /// Copies the generated vertices back to the CPU.
    pub fn read_back(&self, ctx: &GpuContext) -> Result<Vec<StrandVertex>, GpuError> {
        let count = self.strand_count as usize * self.vertices_per_strand as usize;
        let bytes = read_buffer(
            ctx,
            &self.vertices,
            (count * std::mem::size_of::<StrandVertex>()) as u64,
        )?;
        Ok(bytemuck::pod_collect_to_vec(&bytes))
    }
}

/// Copies the first `size` bytes of `buffer` (which needs COPY_SRC) to the CPU.
pub fn read_buffer(
    ctx: &GpuContext,
    buffer: &wgpu::Buffer,
    size: u64,
) -> Result<Vec<u8>, GpuError> {
    let staging = ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size: size.max(4),
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    encoder.copy_buffer_to_buffer(buffer, 0, &staging, 0, size);
    ctx.queue.submit([encoder.finish()]);
    map_and_read(ctx, &staging, size)
}

/// Maps a MAP_READ buffer, waits, and copies its first `size` bytes.
pub fn map_and_read(
    ctx: &GpuContext,
    staging: &wgpu::Buffer,
    size: u64,
) -> Result<Vec<u8>, GpuError> {
    let slice = staging.slice(..size);
    let (sender, receiver) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |result| {
        let _ = sender.send(result);
    });
    ctx.device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| GpuError::Readback(e.to_string()))?;
    receiver
        .recv()
        .map_err(|e| GpuError::Readback(e.to_string()))?
        .map_err(|e| GpuError::Readback(e.to_string()))?;
    let data = slice
        .get_mapped_range()
        .map_err(|e| GpuError::Readback(format!("{e:?}")))?
        .to_vec();
    staging.unmap();
    Ok(data)
}
