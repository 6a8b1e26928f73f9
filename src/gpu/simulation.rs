//! The hair's dynamics on the GPU: `shaders/simulate.wgsl`, the twin of
//! [`Simulation`]'s CPU step, for a crowd at once.
//!
//! ```text
//!  Vec<Simulation> ──PackedCrowd──> particles, rest, distances, prisms, colour starts (once)
//!  per step: step_inputs ──> characters (parameters) + frames (colliders per substep)
//!            one dispatch, a workgroup a character, every substep inside it
//!  read_back ──> each Simulation's positions and velocities (reports, meshes)
//! ```
//!
//! The [`Simulation`]s stay the CPU side's record of each character: its
//! clock, parameters and constraint layout; their own positions are only
//! brought up to date by [`GpuSimulation::read_back`].

use super::bindings::simulate as slots;
use super::bindings::{compute_kernels, ComputeKernels};
use super::generator::{map_and_read, read_buffer};
use super::{GpuContext, GpuError};
use crate::dynamics::packed::{step_inputs, PackedCrowd};
use crate::dynamics::Simulation;
use crate::layout::{SimCharacter, SimParticle, SimUniforms};
use crate::noise::PERMUTATION;
use glam::Affine3A;
use wgpu::util::DeviceExt;

/// Lanes of a workgroup: `LANES` in shaders/simulate.wgsl.
pub const SIMULATION_WORKGROUP_SIZE: u32 = 64;

/// A crowd's hair meshes simulated by the compute shader.
pub struct GpuSimulation {
    simulations: Vec<Simulation>,
    layout: Vec<SimCharacter>,
    pipeline: wgpu::ComputePipeline,
    bind_layout: wgpu::BindGroupLayout,
    uniforms: wgpu::Buffer,
    particles: wgpu::Buffer,
    constants: [wgpu::Buffer; 4],
    characters: wgpu::Buffer,
    frames: wgpu::Buffer,
    group: wgpu::BindGroup,
}

fn storage(
    ctx: &GpuContext,
    label: &str,
    contents: &[u8],
    extra: wgpu::BufferUsages,
) -> wgpu::Buffer {
    // wgpu refuses an empty binding: a crowd without prisms binds 16 bytes.
    let padded;
    let contents = if contents.len() < 16 {
        padded = [contents, &[0u8; 16][contents.len()..]].concat();
        &padded[..]
    } else {
        contents
    };
    ctx.device
        .create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST | extra,
        })
}

impl GpuSimulation {
    /// Uploads `simulations` (each at its current state).
    pub fn new(ctx: &GpuContext, simulations: Vec<Simulation>) -> GpuSimulation {
        Self::with_kernel(ctx, &SimulationKernel::new(ctx), simulations)
    }

    /// [`Self::new`] with the kernel already compiled for `ctx`'s device.
    pub fn with_kernel(
        ctx: &GpuContext,
        kernel: &SimulationKernel,
        simulations: Vec<Simulation>,
    ) -> GpuSimulation {
        let packed = PackedCrowd::new(&simulations);
        let SimulationKernel {
            pipeline,
            layout: bind_layout,
        } = kernel.clone();
        let uniforms = SimUniforms {
            permutation: PERMUTATION.map(|p| p as u32),
        };
        let uniforms = ctx
            .device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("simulate uniforms"),
                contents: bytemuck::bytes_of(&uniforms),
                usage: wgpu::BufferUsages::UNIFORM,
            });
        let none = wgpu::BufferUsages::empty();
        let particles = storage(
            ctx,
            "particles",
            bytemuck::cast_slice(&packed.particles),
            wgpu::BufferUsages::COPY_SRC,
        );
        let constants = [
            storage(ctx, "rest", bytemuck::cast_slice(&packed.rest), none),
            storage(
                ctx,
                "distances",
                bytemuck::cast_slice(&packed.distances),
                none,
            ),
            storage(ctx, "prisms", bytemuck::cast_slice(&packed.prisms), none),
            storage(
                ctx,
                "colour starts",
                bytemuck::cast_slice(&packed.colour_starts),
                none,
            ),
        ];
        let characters = storage(
            ctx,
            "sim characters",
            bytemuck::cast_slice(&packed.characters),
            none,
        );
        let frames = storage(ctx, "sim frames", &[], none);
        let group = Self::bind(
            ctx,
            &bind_layout,
            &uniforms,
            &particles,
            &constants,
            &characters,
            &frames,
        );
        GpuSimulation {
            simulations,
            layout: packed.characters,
            pipeline,
            bind_layout,
            uniforms,
            particles,
            constants,
            characters,
            frames,
            group,
        }
    }

    fn bind(
        ctx: &GpuContext,
        layout: &wgpu::BindGroupLayout,
        uniforms: &wgpu::Buffer,
        particles: &wgpu::Buffer,
        constants: &[wgpu::Buffer; 4],
        characters: &wgpu::Buffer,
        frames: &wgpu::Buffer,
    ) -> wgpu::BindGroup {
        let [rest, distances, prisms, colour_starts] = constants;
        let buffers = [
            (slots::UNIFORMS, uniforms),
            (slots::PARTICLES, particles),
            (slots::REST, rest),
            (slots::DISTANCES, distances),
            (slots::PRISMS, prisms),
            (slots::COLOUR_STARTS, colour_starts),
            (slots::CHARACTERS, characters),
            (slots::FRAMES, frames),
        ];
        super::bindings::bind_buffers(&ctx.device, "simulate", layout, &buffers)
    }

    /// The characters simulated (their positions as of the last
    /// [`GpuSimulation::read_back`]).
    pub fn simulations(&self) -> &[Simulation] {
        &self.simulations
    }

    /// Sets character `i`'s parameters from the next step (a gust's wind).
    pub fn set_params(&mut self, i: usize, params: crate::preset::Dynamics) {
        self.simulations[i].set_params(params);
    }

    /// Submits one step of `dt` seconds of every character to its `poses`
    /// (head, body): one dispatch, a workgroup a character.
    pub fn step(&mut self, ctx: &GpuContext, dt: f32, poses: &[(Affine3A, Affine3A)]) {
        let (characters, frames) = step_inputs(&self.layout, &self.simulations, dt, poses);
        let frame_bytes: &[u8] = bytemuck::cast_slice(&frames);
        if frame_bytes.len() as u64 > self.frames.size() {
            self.frames = storage(ctx, "sim frames", frame_bytes, wgpu::BufferUsages::empty());
            self.group = Self::bind(
                ctx,
                &self.bind_layout,
                &self.uniforms,
                &self.particles,
                &self.constants,
                &self.characters,
                &self.frames,
            );
        } else {
            ctx.queue.write_buffer(&self.frames, 0, frame_bytes);
        }
        ctx.queue
            .write_buffer(&self.characters, 0, bytemuck::cast_slice(&characters));
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("simulate"),
                timestamp_writes: None,
            });
            pass.set_pipeline(&self.pipeline);
            pass.set_bind_group(0, &self.group, &[]);
            pass.dispatch_workgroups(self.layout.len() as u32, 1, 1);
        }
        ctx.queue.submit([encoder.finish()]);
        for (s, &(head, body)) in self.simulations.iter_mut().zip(poses) {
            s.end_gpu_step(dt, head, body);
        }
    }

    /// Waits for the steps submitted and copies every particle back into
    /// its [`Simulation`].
    pub fn read_back(&mut self, ctx: &GpuContext) -> Result<(), GpuError> {
        let particles: Vec<SimParticle> = bytemuck::pod_collect_to_vec(&read_buffer(
            ctx,
            &self.particles,
            self.particles_size(),
        )?);
        for (s, c) in self.simulations.iter_mut().zip(&self.layout) {
            let first = c.first_particle as usize;
            s.set_state(&particles[first..first + c.particle_count as usize]);
        }
        Ok(())
    }

    /// Asks for every particle back without waiting (the browser cannot
    /// wait): the copy is queued after the steps submitted, and
    /// [`ReadBack::take`] has it once the GPU is done (natively, after a
    /// poll of the device).
    pub fn start_read_back(&self, ctx: &GpuContext) -> ReadBack {
        let size = self.particles_size();
        let staging = ctx.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("simulate read back"),
            size: size.max(16),
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        encoder.copy_buffer_to_buffer(&self.particles, 0, &staging, 0, size);
        ctx.queue.submit([encoder.finish()]);
        let state = std::sync::Arc::new(std::sync::atomic::AtomicU8::new(READING));
        let signal = state.clone();
        staging
            .slice(..size)
            .map_async(wgpu::MapMode::Read, move |result| {
                let now = if result.is_ok() { MAPPED } else { FAILED };
                signal.store(now, std::sync::atomic::Ordering::Release);
            });
        ReadBack {
            staging,
            size,
            state,
        }
    }

    /// Each character's particles within all of them (as read back).
    pub fn per_character<'a>(&self, particles: &'a [SimParticle]) -> Vec<&'a [SimParticle]> {
        (self.layout.iter())
            .map(|c| {
                let first = c.first_particle as usize;
                &particles[first..first + c.particle_count as usize]
            })
            .collect()
    }

    fn particles_size(&self) -> u64 {
        let count: u64 = self
            .layout
            .iter()
            .map(|c| u64::from(c.particle_count))
            .sum();
        count * std::mem::size_of::<SimParticle>() as u64
    }

    /// Waits until every step submitted has run (for timing).
    pub fn wait(&self, ctx: &GpuContext) -> Result<(), GpuError> {
        let staging = ctx.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("simulate wait"),
            size: 16,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        encoder.copy_buffer_to_buffer(&self.particles, 0, &staging, 0, 16);
        ctx.queue.submit([encoder.finish()]);
        map_and_read(ctx, &staging, 16).map(|_| ())
    }
}

/// `simulate.wgsl` compiled, with its group's layout: made once per device
/// and shared by every [`GpuSimulation`] on it (the viewer starts its
/// dynamics again with every new scene, motion or reset).
#[derive(Clone)]
pub struct SimulationKernel {
    pipeline: wgpu::ComputePipeline,
    layout: wgpu::BindGroupLayout,
}

impl SimulationKernel {
    pub fn new(ctx: &GpuContext) -> Self {
        let ComputeKernels {
            layout,
            pipelines: [pipeline],
        } = compute_kernels(
            &ctx.device,
            "simulate.wgsl",
            slots::ALL,
            slots::UNIFORMS,
            &[slots::PARTICLES],
            ["simulate"],
        );
        SimulationKernel { pipeline, layout }
    }
}

const READING: u8 = 0;
const MAPPED: u8 = 1;
const FAILED: u8 = 2;

/// Particles on their way back from the GPU ([`GpuSimulation::start_read_back`]).
pub struct ReadBack {
    staging: wgpu::Buffer,
    size: u64,
    state: std::sync::Arc<std::sync::atomic::AtomicU8>,
}

impl ReadBack {
    /// Whether the particles have arrived (or the copy failed: a lost
    /// device); `take` then answers.
    pub fn is_done(&self) -> bool {
        self.state.load(std::sync::atomic::Ordering::Acquire) != READING
    }

    /// The particles, once arrived; `None` while they are on their way or
    /// when the copy failed.
    pub fn take(&self) -> Option<Vec<SimParticle>> {
        if self.state.load(std::sync::atomic::Ordering::Acquire) != MAPPED {
            return None;
        }
        let particles = {
            let view = self.staging.slice(..self.size).get_mapped_range().ok()?;
            bytemuck::pod_collect_to_vec(&view)
        };
        self.staging.unmap();
        Some(particles)
    }
}
