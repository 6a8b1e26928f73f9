//! The opaque scene (`shaders/head.wgsl`): the backdrop, and the heads, one
//! instanced draw per level of detail, in the light's depth and in the
//! camera's opaque pass. The head is [`crate::head::bust_mesh`] at its
//! levels; each instance carries its transform, its hair's colour and
//! which of up to four scalp channels (one per hair mesh) tints the skin
//! under its roots. The WebGL2 fallback draws the same heads, lit without
//! shadow maps.
//!
//! Levels: every frame [`HeadDraw::plan`] gives each head the level its
//! size on screen asks for ([`crate::head::bust_level_for`]: sub-pixel triangles cost a
//! software rasteriser as much as large ones and show nothing), and writes
//! the instances grouped by level, so that a frame has at most one head
//! draw per level and pass, whatever the number of characters; a head
//! coarsens only a tenth past a level's limit ([`bust_level_after`]), so a
//! camera held at a limit does not flip it frame after frame. A head
//! casts its shadow at the level it is drawn at (a coarser one in the
//! light's map than in the camera's view would shadow its own convex
//! parts), so the light's maps are redrawn whenever a head's level
//! changes ([`HeadDraw::shadows_are_stale`]).

use super::pipeline::{self, build_pipeline, pipeline_layout, target, Phase, PipelineSpec};
use crate::gpu::bindings::render as slots;
use crate::gpu::GpuContext;
use crate::hairmesh::HairMesh;
use crate::head::{
    bust_level_after, bust_mesh, tie_mesh, TriangleMesh, BUST_CELL_PIXELS, BUST_LEVEL_CELLS,
    NECK_PIVOT,
};
use crate::layout::{FrameUniforms, HeadInstance, HeadVertex};
use crate::preset::Shading;
use glam::{Affine3A, Mat4, Vec2, Vec3, Vec4};
use std::ops::Range;
use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::Mutex;
use wgpu::util::DeviceExt;

impl HeadInstance {
    /// A bust whose body is at `body` and head at `head` (world
    /// transforms; the same at rest), with `shading`'s hair colour on the
    /// scalp of channel `scalp_channel`.
    pub fn new(body: Affine3A, head: Affine3A, shading: &Shading, scalp_channel: u32) -> Self {
        // The head's motion on the body, about the top of the neck.
        let on_body = body.inverse() * head;
        let (_, turn, _) = on_body.to_scale_rotation_translation();
        let turn = if turn.w < 0.0 { -turn } else { turn };
        let shift = on_body.transform_point3(NECK_PIVOT) - NECK_PIVOT;
        HeadInstance {
            model: Mat4::from(body),
            hair: shading.albedo().extend(scalp_channel as f32),
            head_turn: Vec4::from(turn),
            head_pivot: NECK_PIVOT.extend(0.0),
            head_shift: shift.extend(0.0),
        }
    }

    /// A bust at rest at `model`.
    pub fn at_rest(model: Affine3A, shading: &Shading, scalp_channel: u32) -> Self {
        HeadInstance::new(model, model, shading, scalp_channel)
    }
}

/// How many levels of detail the bust has.
const LEVELS: usize = BUST_LEVEL_CELLS.len();

/// The backdrop's and the heads' pipelines and geometry.
pub(super) struct HeadDraw {
    pipelines: HeadPipelines,
    /// Every level's vertices, then the ties'.
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    /// Each level's triangles in `indices` (the ties' after its own).
    level_indices: [Range<u32>; LEVELS],
    /// The heads as set, one per character.
    heads: Vec<HeadInstance>,
    /// The heads grouped by level, as the last [`HeadDraw::plan`] wrote them.
    instances: wgpu::Buffer,
    /// The most pixels a bust's finest cells may span ([`crate::head::bust_level_for`]).
    cell_pixels: f32,
    /// The level of each head when the light's maps were last drawn.
    shadowed_levels: Mutex<Vec<u8>>,
    /// The level of each head at the last [`HeadDraw::plan`], which the
    /// next one keeps near a level's limit ([`bust_level_after`]).
    planned_levels: Mutex<Vec<u8>>,
    /// Head draw calls recorded since the last [`HeadDraw::take_draws`].
    draws: AtomicU32,
}

/// Which level each head of a frame is drawn at ([`HeadDraw::plan`]), and
/// where each level's group of instances lies in the instance buffer.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct HeadLevels {
    /// Per head, in the order they were set.
    levels: Vec<u8>,
    /// Per level, its instances: the first and how many.
    groups: [(u32, u32); LEVELS],
}

/// The pipelines of `shaders/head.wgsl`.
struct HeadPipelines {
    /// The heads from the light, depth only.
    light_depth: wgpu::RenderPipeline,
    /// The heads from the camera, lit (with shadows or without).
    shaded: wgpu::RenderPipeline,
    /// The backdrop, a full-screen triangle at the far plane.
    backdrop: wgpu::RenderPipeline,
}

impl HeadDraw {
    /// The pipelines over the frame's layout; `shadows` the shadow maps'
    /// layout, or `None` for heads lit without shadows (the fallback).
    /// The geometry is one bare head until [`HeadDraw::set_scalps`] and
    /// [`HeadDraw::set_heads`].
    pub fn new(
        device: &wgpu::Device,
        frame: &wgpu::BindGroupLayout,
        shadows: Option<&wgpu::BindGroupLayout>,
        color_format: wgpu::TextureFormat,
        sample_count: u32,
    ) -> Self {
        let geometry = BustGeometry::new(&[], &[]);
        let (vertices, indices) = geometry.buffers(device);
        let head = HeadInstance::at_rest(Affine3A::IDENTITY, &Shading::default(), 0);
        HeadDraw {
            pipelines: HeadPipelines::new(device, frame, shadows, color_format, sample_count),
            vertices,
            indices,
            level_indices: geometry.level_indices,
            heads: vec![head],
            instances: instance_buffer(device, 1),
            cell_pixels: BUST_CELL_PIXELS,
            shadowed_levels: Mutex::new(Vec::new()),
            planned_levels: Mutex::new(Vec::new()),
            draws: AtomicU32::new(0),
        }
    }

    /// Tints the scalp under the roots of up to four hair meshes (scalp
    /// channels 0-3, chosen per head by [`HeadInstance`]) with the hair
    /// colour, so that partings and sparse roots show hair-coloured scalp.
    /// The ties of those hair meshes are drawn too, each on the heads of
    /// its channel.
    pub fn set_scalps(&mut self, ctx: &GpuContext, meshes: &[&HairMesh]) {
        let roots: Vec<Vec<Vec3>> = meshes
            .iter()
            .take(4)
            .map(|mesh| root_samples(mesh))
            .collect();
        self.set_scalp_roots(ctx, &roots, meshes);
    }

    /// Tints the scalp near `roots` (one set per channel) and draws the
    /// ties of `meshes` (channel k: `meshes[k]`).
    pub fn set_scalp_roots(&mut self, ctx: &GpuContext, roots: &[Vec<Vec3>], meshes: &[&HairMesh]) {
        let geometry = BustGeometry::new(roots, meshes);
        (self.vertices, self.indices) = geometry.buffers(&ctx.device);
        self.level_indices = geometry.level_indices;
    }

    /// The heads to draw (one per character).
    pub fn set_heads(&mut self, ctx: &GpuContext, heads: &[HeadInstance]) {
        if std::mem::size_of_val(heads) as u64 > self.instances.size() {
            self.instances = instance_buffer(&ctx.device, heads.len());
        }
        self.heads = heads.to_vec();
    }

    /// Draws busts at the coarsest level whose finest cells span at most
    /// `cell_pixels` on screen (0: every bust at its finest).
    pub fn set_cell_pixels(&mut self, cell_pixels: f32) {
        self.cell_pixels = cell_pixels.max(0.0);
    }

    /// Gives each head the level of detail its size on screen asks for
    /// (at `uniforms`' camera) and writes the instances grouped by level,
    /// for this frame's [`HeadDraw::draw`]s.
    pub fn plan(&self, queue: &wgpu::Queue, uniforms: &FrameUniforms) -> HeadLevels {
        let mut planned = self
            .planned_levels
            .lock()
            .unwrap_or_else(|e| e.into_inner());
        let previous = |i: usize| (planned.len() == self.heads.len()).then(|| planned[i] as usize);
        let levels: Vec<u8> = (self.heads.iter().enumerate())
            .map(|(i, head)| {
                bust_level_after(previous(i), pixels_per_cm(head, uniforms), self.cell_pixels) as u8
            })
            .collect();
        planned.clone_from(&levels);
        drop(planned);
        let mut order: Vec<usize> = (0..self.heads.len()).collect();
        order.sort_by_key(|&i| levels[i]);
        let grouped: Vec<HeadInstance> = order.iter().map(|&i| self.heads[i]).collect();
        if !grouped.is_empty() {
            queue.write_buffer(&self.instances, 0, bytemuck::cast_slice(&grouped));
        }
        let mut groups = [(0, 0); LEVELS];
        let mut first = 0;
        for (level, group) in groups.iter_mut().enumerate() {
            let count = levels.iter().filter(|&&l| l as usize == level).count() as u32;
            *group = (first, count);
            first += count;
        }
        HeadLevels { levels, groups }
    }

    /// Whether the light's maps were drawn with the heads at other levels
    /// than `levels` (or never): a frame that keeps its shadows must
    /// redraw them then.
    pub fn shadows_are_stale(&self, levels: &HeadLevels) -> bool {
        *self
            .shadowed_levels
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            != levels.levels
    }

    /// The backdrop, a full-screen triangle (first in the opaque pass).
    pub fn draw_backdrop(&self, pass: &mut wgpu::RenderPass<'_>) {
        pass.set_pipeline(&self.pipelines.backdrop);
        pass.draw(0..3, 0..1);
    }

    /// Every head, one instanced draw per level with `phase`'s pipeline,
    /// at the levels of this frame's [`HeadDraw::plan`].
    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>, phase: Phase, levels: &HeadLevels) {
        let pipeline = match phase {
            Phase::LightDepth => &self.pipelines.light_depth,
            Phase::Opaque => &self.pipelines.shaded,
            Phase::DeepOpacity | Phase::Hair => return,
        };
        if phase == Phase::LightDepth {
            *self
                .shadowed_levels
                .lock()
                .unwrap_or_else(|e| e.into_inner()) = levels.levels.clone();
        }
        pass.set_pipeline(pipeline);
        pass.set_vertex_buffer(0, self.vertices.slice(..));
        pass.set_index_buffer(self.indices.slice(..), wgpu::IndexFormat::Uint32);
        let stride = std::mem::size_of::<HeadInstance>() as u64;
        for (level, &(first, count)) in levels.groups.iter().enumerate() {
            if count == 0 {
                continue;
            }
            // An offset into the instance buffer rather than a first
            // instance: WebGL2 has no base instance.
            pass.set_vertex_buffer(1, self.instances.slice(first as u64 * stride..));
            pass.draw_indexed(self.level_indices[level].clone(), 0, 0..count);
            self.draws.fetch_add(1, Ordering::Relaxed);
        }
    }

    /// Draw calls recorded since the last call.
    pub fn take_draws(&self) -> u32 {
        self.draws.swap(0, Ordering::Relaxed)
    }
}

impl HeadPipelines {
    /// As [`HeadDraw::new`]: the heads' vertex and instance buffers, the
    /// shaded fragment with or without `shadows`.
    fn new(
        device: &wgpu::Device,
        frame: &wgpu::BindGroupLayout,
        shadows: Option<&wgpu::BindGroupLayout>,
        color_format: wgpu::TextureFormat,
        sample_count: u32,
    ) -> Self {
        let module = pipeline::shader_module(
            device,
            "head.wgsl",
            crate::gpu::shaders::resolve("head.wgsl"),
        );
        let frame_only = pipeline_layout(device, &[(slots::FRAME_GROUP, frame)]);
        let (shaded_layout, shaded_fragment) = match shadows {
            Some(shadows) => (
                pipeline_layout(
                    device,
                    &[(slots::FRAME_GROUP, frame), (slots::SHADOWS_GROUP, shadows)],
                ),
                "fs_head",
            ),
            None => (
                pipeline_layout(device, &[(slots::FRAME_GROUP, frame)]),
                "fs_head_unshadowed",
            ),
        };
        let buffers = [
            Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<HeadVertex>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x4, 8 => Float32, 9 => Float32],
            }),
            Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<HeadInstance>() as u64,
                step_mode: wgpu::VertexStepMode::Instance,
                attributes: &wgpu::vertex_attr_array![3 => Float32x4, 4 => Float32x4, 5 => Float32x4, 6 => Float32x4, 7 => Float32x4, 10 => Float32x4, 11 => Float32x4, 12 => Float32x4],
            }),
        ];
        let colour = [target(color_format, None)];
        let head = |label, layout, vertex, fragment, targets, samples| PipelineSpec {
            label,
            layout,
            module: &module,
            vertex,
            fragment,
            buffers: &buffers,
            primitive: closed_surfaces(),
            targets,
            depth: Some(pipeline::depth_state(true)),
            samples,
        };
        HeadPipelines {
            light_depth: build_pipeline(
                device,
                head(
                    "head light depth",
                    &frame_only,
                    "vs_head_light",
                    None,
                    &[],
                    1,
                ),
            ),
            shaded: build_pipeline(
                device,
                head(
                    "head",
                    &shaded_layout,
                    "vs_head",
                    Some(shaded_fragment),
                    &colour,
                    sample_count,
                ),
            ),
            backdrop: build_pipeline(
                device,
                PipelineSpec {
                    buffers: &[],
                    primitive: Default::default(),
                    // At the far plane: never tested, never written.
                    depth: Some(pipeline::depth_state(false)),
                    ..head(
                        "backdrop",
                        &frame_only,
                        "vs_background",
                        Some("fs_background"),
                        &colour,
                        sample_count,
                    )
                },
            ),
        }
    }
}

/// The bust at every level, its scalp tinted under `roots` (one set per
/// channel), and the ties of `meshes` (channel k: `meshes[k]`): one vertex
/// and one index list for all of them.
struct BustGeometry {
    vertices: Vec<HeadVertex>,
    indices: Vec<u32>,
    level_indices: [Range<u32>; LEVELS],
}

impl BustGeometry {
    fn new(roots: &[Vec<Vec3>], meshes: &[&HairMesh]) -> Self {
        let mut vertices = Vec::new();
        let mut level_triangles = Vec::new();
        for level in 0..LEVELS {
            let bust = bust_mesh(level);
            let base = vertices.len() as u32;
            vertices.extend(head_vertices_over_roots(bust, roots));
            level_triangles.push(bust.indices.iter().map(|i| base + i).collect::<Vec<u32>>());
        }
        // The ties, shared by every level.
        let mut ties = Vec::new();
        for (channel, mesh) in meshes.iter().take(4).enumerate() {
            for tie in &mesh.ties {
                let ring = tie_mesh(tie.centre, tie.axis, tie.radius);
                let base = vertices.len() as u32;
                ties.extend(ring.indices.iter().map(|i| base + i));
                let mut scalp = [0.0; 4];
                scalp[channel] = 1.0;
                vertices.extend(ring.positions.iter().zip(&ring.normals).map(|(p, n)| {
                    HeadVertex {
                        position: p.to_array(),
                        normal: n.to_array(),
                        scalp,
                        tie: 1.0,
                        head_share: 1.0,
                    }
                }));
            }
        }
        let mut indices = Vec::new();
        let level_indices = std::array::from_fn(|level| {
            let start = indices.len() as u32;
            indices.extend_from_slice(&level_triangles[level]);
            indices.extend_from_slice(&ties);
            start..indices.len() as u32
        });
        BustGeometry {
            vertices,
            indices,
            level_indices,
        }
    }

    /// Its vertex and index buffers.
    fn buffers(&self, device: &wgpu::Device) -> (wgpu::Buffer, wgpu::Buffer) {
        let buffer = |label, contents: &[u8], usage| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage,
            })
        };
        (
            buffer(
                "head vertices",
                bytemuck::cast_slice(&self.vertices),
                wgpu::BufferUsages::VERTEX,
            ),
            buffer(
                "head indices",
                bytemuck::cast_slice(&self.indices),
                wgpu::BufferUsages::INDEX,
            ),
        )
    }
}

/// The bust and the ties are closed and face out, so what faces away is
/// always hidden behind what faces the eye (or the light): culled before
/// it is rasterized, the image is the same and a software rasteriser
/// draws half the triangles.
fn closed_surfaces() -> wgpu::PrimitiveState {
    wgpu::PrimitiveState {
        cull_mode: Some(wgpu::Face::Back),
        ..Default::default()
    }
}

/// An instance buffer for `heads` heads.
fn instance_buffer(device: &wgpu::Device, heads: usize) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("head instances"),
        size: (heads.max(1) * std::mem::size_of::<HeadInstance>()) as u64,
        usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

/// How many pixels a centimetre at `head`'s head spans on screen at
/// `uniforms`' camera (a perspective one: `pixel_size` is a pixel's size
/// at unit distance).
fn pixels_per_cm(head: &HeadInstance, uniforms: &FrameUniforms) -> f32 {
    let scale = head.model.x_axis.truncate().length();
    let centre = head.model.transform_point3(Vec3::ZERO);
    let distance = centre.distance(uniforms.eye).max(1e-3);
    scale / (uniforms.pixel_size * distance).max(1e-9)
}

/// The head's vertices, scalp (channel k) wherever it lies within a couple
/// of centimetres of a point of `roots[k]`.
pub fn head_vertices_over_roots(head: &TriangleMesh, roots: &[Vec<Vec3>]) -> Vec<HeadVertex> {
    let channels: Vec<Vec<f32>> = roots
        .iter()
        .take(4)
        .map(|roots| scalp_weights(head, roots))
        .collect();
    head.positions
        .iter()
        .zip(&head.normals)
        .zip(&head.head_shares)
        .enumerate()
        .map(|(i, ((p, n), share))| {
            let mut scalp = [0.0; 4];
            for (channel, weights) in channels.iter().enumerate() {
                scalp[channel] = weights[i];
            }
            HeadVertex {
                position: p.to_array(),
                normal: n.to_array(),
                scalp,
                tie: 0.0,
                head_share: *share,
            }
        })
        .collect()
}

/// The root layer of `mesh`, sampled finely face by face.
fn root_samples(mesh: &HairMesh) -> Vec<Vec3> {
    let mut roots = Vec::new();
    let arrays = crate::hairmesh::evaluate::HairMeshArrays::new(mesh);
    for face in &arrays.faces {
        for i in 0..=4 {
            for j in 0..=4 {
                let local = Vec2::new(i as f32, j as f32) / 4.0;
                let weights = crate::hairmesh::evaluate::face_corner_weights(face, local);
                roots.push(
                    crate::hairmesh::evaluate::evaluate_point(&arrays, face, weights, 0.0).position,
                );
            }
        }
    }
    roots
}

/// Per head vertex, how much it is scalp under `roots`: fully within 0.8 cm
/// of a root, fading out over the next 1.2 cm.
fn scalp_weights(head: &TriangleMesh, roots: &[Vec3]) -> Vec<f32> {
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
