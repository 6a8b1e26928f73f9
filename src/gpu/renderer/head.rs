//! The opaque scene (`shaders/head.wgsl`): the backdrop, and the heads, one
//! instanced draw for every character, in the light's depth and in the
//! camera's opaque pass. The head is [`crate::head::head_mesh`]; each
//! instance carries its transform, its hair's colour and which of up to
//! four scalp channels (one per hair mesh) tints the skin under its roots.
//! The WebGL2 fallback draws the same heads, lit without shadow maps.

use super::pipeline::{self, build_pipeline, pipeline_layout, target, Phase, PipelineSpec};
use crate::gpu::bindings::render as slots;
use crate::gpu::GpuContext;
use crate::hairmesh::HairMesh;
use crate::head::{head_mesh, tie_mesh, TriangleMesh, NECK_PIVOT};
use crate::layout::{HeadInstance, HeadVertex};
use crate::preset::Shading;
use glam::{Affine3A, Mat4, Vec2, Vec3, Vec4};
use std::sync::atomic::{AtomicU32, Ordering};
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

/// The backdrop's and the heads' pipelines and geometry.
pub(super) struct HeadDraw {
    pipelines: HeadPipelines,
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
    instances: wgpu::Buffer,
    instance_count: u32,
    /// Head draw calls recorded since the last [`HeadDraw::take_draws`].
    draws: AtomicU32,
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
        let mesh = head_mesh();
        HeadDraw {
            pipelines: HeadPipelines::new(device, frame, shadows, color_format, sample_count),
            vertices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("head vertices"),
                contents: bytemuck::cast_slice(&head_vertices(&mesh, &[])),
                usage: wgpu::BufferUsages::VERTEX,
            }),
            indices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("head indices"),
                contents: bytemuck::cast_slice(&mesh.indices),
                usage: wgpu::BufferUsages::INDEX,
            }),
            index_count: mesh.indices.len() as u32,
            instances: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("head instances"),
                contents: bytemuck::bytes_of(&HeadInstance::at_rest(
                    Affine3A::IDENTITY,
                    &Shading::default(),
                    0,
                )),
                usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
            }),
            instance_count: 1,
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
        let head = head_mesh();
        let mut vertices = head_vertices_over_roots(&head, roots);
        let mut indices = head.indices;
        for (channel, mesh) in meshes.iter().take(4).enumerate() {
            for tie in &mesh.ties {
                let ring = tie_mesh(tie.centre, tie.axis, tie.radius);
                let base = vertices.len() as u32;
                indices.extend(ring.indices.iter().map(|i| base + i));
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
        let buffer = |label, contents: &[u8], usage| {
            ctx.device
                .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some(label),
                    contents,
                    usage,
                })
        };
        self.vertices = buffer(
            "head vertices",
            bytemuck::cast_slice(&vertices),
            wgpu::BufferUsages::VERTEX,
        );
        self.indices = buffer(
            "head indices",
            bytemuck::cast_slice(&indices),
            wgpu::BufferUsages::INDEX,
        );
        self.index_count = indices.len() as u32;
    }

    /// The heads to draw (one per character).
    pub fn set_heads(&mut self, ctx: &GpuContext, heads: &[HeadInstance]) {
        let bytes: &[u8] = bytemuck::cast_slice(heads);
        if bytes.len() as u64 > self.instances.size() {
            self.instances = ctx.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("head instances"),
                size: bytes.len() as u64,
                usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
        }
        ctx.queue.write_buffer(&self.instances, 0, bytes);
        self.instance_count = heads.len() as u32;
    }

    /// The backdrop, a full-screen triangle (first in the opaque pass).
    pub fn draw_backdrop(&self, pass: &mut wgpu::RenderPass<'_>) {
        pass.set_pipeline(&self.pipelines.backdrop);
        pass.draw(0..3, 0..1);
    }

    /// Every head, one instanced draw with `phase`'s pipeline.
    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>, phase: Phase) {
        let pipeline = match phase {
            Phase::LightDepth => &self.pipelines.light_depth,
            Phase::Opaque => &self.pipelines.shaded,
            Phase::DeepOpacity | Phase::Hair => return,
        };
        pass.set_pipeline(pipeline);
        pass.set_vertex_buffer(0, self.vertices.slice(..));
        pass.set_vertex_buffer(1, self.instances.slice(..));
        pass.set_index_buffer(self.indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..self.index_count, 0, 0..self.instance_count);
        self.draws.fetch_add(1, Ordering::Relaxed);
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
            primitive: Default::default(),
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

/// The head's vertices, with the scalp weights of up to four hair meshes
/// (none: all skin).
pub fn head_vertices(head: &TriangleMesh, hair: &[&HairMesh]) -> Vec<HeadVertex> {
    let roots: Vec<Vec<Vec3>> = hair.iter().take(4).map(|mesh| root_samples(mesh)).collect();
    head_vertices_over_roots(head, &roots)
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
