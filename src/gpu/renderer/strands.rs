//! The hair ribbons, drawn by `shaders/strands.wgsl` (whose WebGL2 twin,
//! `shaders/fallback.wgsl`, `fallback.rs` drives): one primitive drawn in
//! three phases, the light's depth, the deep opacity layers and the camera's
//! blended pass, each with its own pipeline, all pulling the generator's
//! storage buffers by instance (drawn strand) and vertex index (point x
//! side). One draw per level of detail, whatever the number of characters;
//! each level reads its range, stride and segment count from its slot of
//! the draw uniforms (a dynamic offset).
//!
//! The light passes draw a strided subset: shadows are smooth, so a quarter
//! of a dense head of hair gives the same opacity for a quarter of the
//! cost, and each of those strands counts for `stride` (the shader scales
//! its opacity).

use super::pipeline::{
    self, build_pipeline, pipeline_layout, target, Layouts, Phase, PipelineSpec, STRIP,
};
use super::settings::DrawnStrands;
use crate::gpu::bindings::render as slots;
use crate::gpu::{GpuStrands, StrandMode};
use crate::layout::DrawUniform;
use crate::lod::{LevelRange, MAX_LEVELS};
use std::sync::atomic::{AtomicU32, Ordering};

/// Fraction of light a single strand absorbs where it covers a texel fully.
pub(super) const STRAND_OPACITY: f32 = 0.5;

/// Bytes between draw uniform slots (WebGPU's default uniform offset alignment).
const DRAW_SLOT: u64 = 256;
/// Slots: the camera pass's levels, then the light passes'.
const DRAW_SLOTS: usize = 2 * MAX_LEVELS;

/// Strands the light passes skip between the ones they draw in `level`:
/// sparse hair keeps every strand. A level whose bundles hold few strands
/// each (LOD far away) keeps every strand too: striding across bundles of
/// one to three strands would skip whole bundles.
pub fn level_shadow_stride(level: &LevelRange, strand_count: u32) -> u32 {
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

/// The ribbons' pipelines and draw uniforms.
pub(super) struct HairDraw {
    light_depth: wgpu::RenderPipeline,
    deep_opacity: wgpu::RenderPipeline,
    blended: wgpu::RenderPipeline,
    draw_uniforms: wgpu::Buffer,
    /// Draw calls recorded since the last [`HairDraw::take_draws`].
    draws: AtomicU32,
}

impl HairDraw {
    pub fn new(device: &wgpu::Device, layouts: &Layouts, sample_count: u32) -> Self {
        let module = pipeline::shader_module(
            device,
            "strands.wgsl",
            crate::gpu::shaders::resolve("strands.wgsl"),
        );
        let light_layout = pipeline_layout(
            device,
            &[
                (slots::FRAME_GROUP, &layouts.frame),
                (slots::STRANDS_GROUP, &layouts.strands),
            ],
        );
        let opacity_layout = pipeline_layout(
            device,
            &[
                (slots::FRAME_GROUP, &layouts.frame),
                (slots::STRANDS_GROUP, &layouts.strands),
                (slots::SHADOWS_GROUP, &layouts.light_depth),
            ],
        );
        let camera_layout = pipeline_layout(
            device,
            &[
                (slots::FRAME_GROUP, &layouts.frame),
                (slots::STRANDS_GROUP, &layouts.strands),
                (slots::SHADOWS_GROUP, &layouts.shadows),
            ],
        );
        let base = |label, layout, fragment, targets, depth, samples| PipelineSpec {
            label,
            layout,
            module: &module,
            vertex: "vs_hair_light",
            fragment,
            buffers: &[],
            primitive: STRIP,
            targets,
            depth,
            samples,
        };
        // The deep opacity map's near and far four layers.
        let opacity_target: [_; 2] =
            std::array::from_fn(|_| target(pipeline::OPACITY_FORMAT, Some(pipeline::ADDITIVE)));
        // Weighted blended OIT: sums of weighted colour and weight, and the
        // product of (1 - alpha), whatever the order of the fragments.
        let blend_targets = [
            target(pipeline::ACCUMULATION_FORMAT, Some(pipeline::ADDITIVE)),
            target(pipeline::REVEALAGE_FORMAT, Some(pipeline::PRODUCT)),
        ];
        HairDraw {
            light_depth: build_pipeline(
                device,
                base(
                    "hair light depth",
                    &light_layout,
                    None,
                    &[],
                    Some(pipeline::depth_state(true)),
                    1,
                ),
            ),
            deep_opacity: build_pipeline(
                device,
                base(
                    "hair deep opacity",
                    &opacity_layout,
                    Some("fs_hair_opacity"),
                    &opacity_target,
                    None,
                    1,
                ),
            ),
            blended: build_pipeline(
                device,
                PipelineSpec {
                    vertex: "vs_hair",
                    // Tested against the heads, never written: hair is blended.
                    ..base(
                        "hair",
                        &camera_layout,
                        Some("fs_hair"),
                        &blend_targets,
                        Some(wgpu::DepthStencilState {
                            depth_write_enabled: Some(false),
                            ..pipeline::depth_state(true)
                        }),
                        sample_count,
                    )
                },
            ),
            draw_uniforms: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("draw uniforms"),
                size: DRAW_SLOT * DRAW_SLOTS as u64,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }),
            draws: AtomicU32::new(0),
        }
    }

    /// Binds a frame's strands (vertices, records, characters) and the draw
    /// uniforms; rebuild it when the strands' buffers change.
    pub fn bind_group(
        &self,
        device: &wgpu::Device,
        layouts: &Layouts,
        strands: &GpuStrands,
    ) -> wgpu::BindGroup {
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("strands"),
            layout: &layouts.strands,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: slots::STRAND_VERTICES.binding,
                    resource: strands.vertices.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: slots::STRAND_RECORDS.binding,
                    resource: strands.records.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: slots::CHARACTERS.binding,
                    resource: strands.characters.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: slots::DRAW.binding,
                    resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                        buffer: &self.draw_uniforms,
                        offset: 0,
                        size: wgpu::BufferSize::new(std::mem::size_of::<DrawUniform>() as u64),
                    }),
                },
            ],
        })
    }

    /// One slot per level for the camera pass, then one per level for the
    /// light passes (strided).
    pub fn write_draw_uniforms(&self, queue: &wgpu::Queue, strands: &GpuStrands) {
        let mut slots = vec![0u8; DRAW_SLOT as usize * DRAW_SLOTS];
        for (i, level) in strands.levels.iter().enumerate().take(MAX_LEVELS) {
            let stride = level_shadow_stride(level, strands.strand_count);
            let vertex_step = match strands.mode {
                StrandMode::OnTheFly => 1,
                StrandMode::Explicit => 1 << level.level,
            };
            for (slot, stride) in [(i, 1), (MAX_LEVELS + i, stride)] {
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
        queue.write_buffer(&self.draw_uniforms, 0, &slots);
    }

    /// Draws every level of the hair into `pass` with `phase`'s pipeline;
    /// the light phases strided. The pass has bound the frame (and, where
    /// the phase reads them, the shadow maps).
    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>, phase: Phase, hair: DrawnStrands<'_>) {
        let (pipeline, light) = match phase {
            Phase::LightDepth => (&self.light_depth, true),
            Phase::DeepOpacity => (&self.deep_opacity, true),
            Phase::Hair => (&self.blended, false),
            Phase::Opaque => return,
        };
        pass.set_pipeline(pipeline);
        let strands = hair.strands;
        for (i, level) in strands.levels.iter().enumerate().take(MAX_LEVELS) {
            let (slot, stride) = if light {
                (
                    MAX_LEVELS + i,
                    level_shadow_stride(level, strands.strand_count),
                )
            } else {
                (i, 1)
            };
            pass.set_bind_group(
                slots::STRANDS_GROUP,
                hair.bind_group,
                &[(slot as u64 * DRAW_SLOT) as u32],
            );
            let count = level.end_strand - level.first_strand;
            pass.draw(0..(level.segments + 1) * 2, 0..count.div_ceil(stride));
            self.draws.fetch_add(1, Ordering::Relaxed);
        }
    }

    /// Draw calls recorded since the last call.
    pub fn take_draws(&self) -> u32 {
        self.draws.swap(0, Ordering::Relaxed)
    }
}
