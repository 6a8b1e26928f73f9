//! The strand generation kernel (`shaders/generate.wgsl`) on the GPU.
//!
//! ```text
//!  SceneData (per scene)   characters[] · mesh_vertices[] (rewritten when posed)
//!                          faces[] · first_strand[] · tip_texture[]
//!  GpuStrands (per frame)  bundles[] (the LOD plan) ──generate──> strand_vertices[], strand_records[]
//! ```
//!
//! Every character of a scene and every level of detail go through one
//! dispatch: invocation i generates the frame's i-th drawn strand, finding
//! its bundle in the plan's table (see [`crate::lod`]). The renderer pulls
//! the vertices and records straight from the storage buffers.
//!
//! The explicit baseline ([`StrandMode::Explicit`]) generates every strand
//! of every character once, at full detail, into a buffer it keeps, as an
//! engine that stores a groom does; its frames only run a tiny kernel that
//! writes the records pointing at the stored strands the plan draws.

use super::bindings::generate as slots;
use super::bindings::{compute_kernels, ComputeKernels};
use super::{GpuContext, GpuError};
use crate::generate::{GeneratorInputs, MeshVertex, StrandVertex};
pub use crate::layout::{CharacterGpu, StrandRecord};
use crate::layout::{DrawnBundle, GenerateUniforms};
use crate::lod::{self, FramePlan, LevelRange};
use crate::noise::PERMUTATION;
use crate::preset::{Shading, ShadingModel};
use wgpu::util::DeviceExt;

/// Invocations per workgroup; keep in sync with `@workgroup_size` in generate.wgsl.
pub const WORKGROUP_SIZE: u32 = 64;
/// Most workgroups per dispatch dimension (WebGPU's limit).
const MAX_GROUPS_PER_DIMENSION: u32 = 65_535;

/// One character's inputs: its generator inputs and its shading.
pub struct CharacterInputs {
    pub inputs: GeneratorInputs,
    pub shading: Shading,
    pub width: f32,
    /// Where the character's head's origin is, world cm.
    pub head_position: glam::Vec3,
}

/// How strands reach the screen.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StrandMode {
    /// Generated from the hair meshes every frame.
    OnTheFly,
    /// Generated once and stored; frames only draw them.
    Explicit,
}

impl StrandMode {
    pub fn name(self) -> &'static str {
        match self {
            StrandMode::OnTheFly => "on_the_fly",
            StrandMode::Explicit => "explicit",
        }
    }
}

/// The compiled kernels.
pub struct GpuGenerator {
    generate: wgpu::ComputePipeline,
    select_explicit: wgpu::ComputePipeline,
    write_limit: wgpu::ComputePipeline,
    layout: wgpu::BindGroupLayout,
    /// Dispatches recorded since the last [`GpuGenerator::take_dispatch_count`].
    dispatches: std::sync::atomic::AtomicU32,
}

/// A scene's hair meshes and looks on the GPU.
pub struct SceneData {
    pub characters: wgpu::Buffer,
    mesh_vertices: wgpu::Buffer,
    faces: wgpu::Buffer,
    first_strand: wgpu::Buffer,
    tip_texture: wgpu::Buffer,
    /// Per character: strands per face, prefix sums (for planning frames).
    pub first_strands: Vec<Vec<u32>>,
    /// First MeshVertex of each character.
    mesh_bases: Vec<u32>,
    /// Where each character's rest copy of its hair mesh starts (after
    /// every character's pose).
    rest_bases: Vec<u32>,
    /// Whether the characters' `rest_mesh_base` point at those copies
    /// ([`SceneData::carry_styling`]).
    carrying_styling: bool,
    /// Segments of every strand (one count for the whole scene).
    pub segments: u32,
    /// Strands of all characters at full detail.
    pub full_strands: u64,
    /// Bytes of hair mesh data uploaded (vertices, faces, strand counts, tip
    /// textures, styling), less the rest copies of the vertices that only
    /// the dynamics read ([`SceneData::carry_styling`]): a still or
    /// scripted scene needs none of them.
    pub hair_mesh_bytes: u64,
}

/// A frame's generated strands: vertices, records, and the draws (one per
/// level) that show them.
pub struct GpuStrands {
    pub mode: StrandMode,
    pub vertices: wgpu::Buffer,
    pub records: wgpu::Buffer,
    pub characters: wgpu::Buffer,
    bundles: wgpu::Buffer,
    uniforms: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    /// Drawn strands and vertices of the last prepared frame.
    pub strand_count: u32,
    pub vertex_count: u64,
    /// Vertices per strand at full detail.
    pub vertices_per_strand: u32,
    pub levels: Vec<LevelRange>,
    bundle_count: u32,
    capacity_strands: u64,
    capacity_vertices: u64,
    capacity_bundles: u64,
}

fn storage_buffer(ctx: &GpuContext, label: &str, contents: &[u8]) -> wgpu::Buffer {
    // Zero-length storage bindings are invalid; pad empty arrays.
    let padded;
    let contents = if contents.is_empty() {
        padded = [0u8; 16];
        &padded[..]
    } else {
        contents
    };
    ctx.device
        .create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        })
}

/// What to do about strands that do not fit one buffer.
const STRAND_REMEDY: &str = "lower strands.count or strands.segments";

/// The largest storage binding the device allows.
pub fn binding_limit(ctx: &GpuContext) -> u64 {
    ctx.limits
        .max_storage_buffer_binding_size
        .min(ctx.limits.max_buffer_size)
}

/// Most vertices one frame's strand buffer can hold on this device.
pub fn vertex_budget(ctx: &GpuContext) -> u64 {
    binding_limit(ctx) / std::mem::size_of::<StrandVertex>() as u64
}

impl GpuGenerator {
    pub fn new(ctx: &GpuContext) -> Self {
        let ComputeKernels {
            layout,
            pipelines: [generate, select_explicit, write_limit],
        } = compute_kernels(
            &ctx.device,
            "generate.wgsl",
            slots::ALL,
            slots::UNIFORMS,
            &[slots::STRAND_VERTICES, slots::STRAND_RECORDS],
            ["generate", "select_explicit", "write_limit"],
        );
        GpuGenerator {
            generate,
            select_explicit,
            write_limit,
            layout,
            dispatches: Default::default(),
        }
    }

    /// Generates one character's strands at full detail and waits: the
    /// strands are ready on return (export, the GPU-equals-CPU test).
    pub fn generate(
        &self,
        ctx: &GpuContext,
        inputs: &GeneratorInputs,
    ) -> Result<GpuStrands, GpuError> {
        let (scene, mut strands) = self.one_character(ctx, inputs)?;
        strands.prepare(ctx, self, &scene, &scene.full_plan())?;
        self.submit_generation(ctx, &strands);
        Ok(strands)
    }

    /// The scene of one character generated from `inputs` (default
    /// shading: only the strands matter), with its frame buffers.
    fn one_character(
        &self,
        ctx: &GpuContext,
        inputs: &GeneratorInputs,
    ) -> Result<(SceneData, GpuStrands), GpuError> {
        let scene = SceneData::new(
            ctx,
            std::slice::from_ref(&CharacterInputs {
                inputs: inputs.clone(),
                shading: Shading::default(),
                width: 0.008,
                head_position: glam::Vec3::ZERO,
            }),
        )?;
        let strands = GpuStrands::new(ctx, self, &scene, StrandMode::OnTheFly)?;
        Ok((scene, strands))
    }

    /// Records and submits the prepared plan's generation.
    fn submit_generation(&self, ctx: &GpuContext, strands: &GpuStrands) {
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        self.dispatch(&mut encoder, strands, None);
        ctx.queue.submit([encoder.finish()]);
    }

    /// Generates one character's strands at full detail and reads them
    /// back in strand order (the CPU reference's order). A look larger than
    /// one buffer (the device's binding limit, or `max_vertices` when
    /// smaller) is generated in several dispatches (`FramePlan::split`,
    /// which cuts a face's strands part way where it must), each read back
    /// before the next, so any look that fits in memory exports.
    pub fn generate_and_read_back(
        &self,
        ctx: &GpuContext,
        inputs: &GeneratorInputs,
        max_vertices: u64,
    ) -> Result<Vec<StrandVertex>, GpuError> {
        let (scene, mut strands) = self.one_character(ctx, inputs)?;
        let full = scene.full_plan();
        let chunks = full.split(max_vertices.min(vertex_budget(ctx)))?;
        let mut vertices = Vec::with_capacity(full.vertices as usize);
        for chunk in &chunks {
            strands.prepare(ctx, self, &scene, chunk)?;
            self.submit_generation(ctx, &strands);
            vertices.extend(strands.read_back(ctx)?);
        }
        Ok(vertices)
    }

    /// Records the frame's generation (on the fly) or strand selection
    /// (explicit) into `encoder`, with optional timestamps around the pass.
    pub fn dispatch(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        strands: &GpuStrands,
        timestamps: Option<wgpu::ComputePassTimestampWrites<'_>>,
    ) {
        let pipeline = match strands.mode {
            StrandMode::OnTheFly => &self.generate,
            StrandMode::Explicit => &self.select_explicit,
        };
        self.run(encoder, pipeline, strands, strands.strand_count, timestamps);
    }

    /// Records the bandwidth bound: writing `strands` strands' vertices with
    /// no work to compute them (see `write_limit` in generate.wgsl).
    pub fn dispatch_write_limit(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        strands: &GpuStrands,
        strand_count: u32,
        timestamps: Option<wgpu::ComputePassTimestampWrites<'_>>,
    ) {
        self.run(
            encoder,
            &self.write_limit,
            strands,
            strand_count,
            timestamps,
        );
    }

    fn run(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        pipeline: &wgpu::ComputePipeline,
        strands: &GpuStrands,
        count: u32,
        timestamps: Option<wgpu::ComputePassTimestampWrites<'_>>,
    ) {
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("generate strands"),
            timestamp_writes: timestamps,
        });
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, &strands.bind_group, &[]);
        let groups = count.div_ceil(WORKGROUP_SIZE);
        let x = groups.clamp(1, MAX_GROUPS_PER_DIMENSION);
        pass.dispatch_workgroups(x, groups.div_ceil(x).max(1), 1);
        self.dispatches
            .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    }

    /// Dispatches recorded since the last call.
    pub fn take_dispatch_count(&self) -> u32 {
        self.dispatches
            .swap(0, std::sync::atomic::Ordering::Relaxed)
    }
}

/// The radius of the sphere about `head` (world) that holds every hair
/// mesh vertex above it (cm; 0 where none is): the hair's outer shell over
/// the head, from which its blend weights fall (`oit_reference` in
/// shaders/shared/camera.wgsl).
pub(crate) fn hair_shell_radius(vertices: &[crate::layout::MeshVertex], head: glam::Vec3) -> f32 {
    vertices
        .iter()
        .map(|v| glam::Vec3::new(v.point[0], v.point[1], v.point[2]))
        .filter(|p| p.y >= head.y)
        .map(|p| p.distance(head))
        .fold(0.0, f32::max)
}

impl CharacterGpu {
    /// A character's generation parameters and shading (its table offsets zero).
    pub fn look(params: crate::layout::GenerateParams, shading: &Shading, width: f32) -> Self {
        CharacterGpu {
            params,
            mesh_base: 0,
            face_base: 0,
            first_strand_base: 0,
            tip_base: 0,
            strand_base: 0,
            head_x: 0.0,
            head_y: 0.0,
            head_z: 0.0,
            sigma_a: shading.sigma_a().to_array(),
            specular: shading.specular,
            root_width: width,
            color_variation: shading.variation,
            roughness: shading.roughness,
            cuticle_tilt: shading.cuticle_tilt.to_radians(),
            shading_model: match shading.model {
                ShadingModel::Physical => 0,
                ShadingModel::KajiyaKay => 1,
            },
            rest_mesh_base: crate::layout::NO_REST_MESH,
            roughness_variation: shading.roughness_variation,
            hair_shell_radius: 0.0,
            cuticle_tilt_variation: shading.cuticle_tilt_variation,
            _pad: [0; 3],
            world_to_head: crate::layout::affine_rows(glam::Affine3A::IDENTITY),
            world_to_body: crate::layout::affine_rows(glam::Affine3A::IDENTITY),
        }
    }
}

/// Appends each character's rest pose after every pose in `mesh`: what
/// the styling is carried from once the dynamics move the poses
/// ([`SceneData::carry_styling`]). Inputs that are themselves deformed
/// carry theirs from the start (their `rest_mesh_base` and head set).
/// Returns where each rest copy starts.
fn append_rest_poses(
    characters: &[CharacterInputs],
    gpu: &mut [CharacterGpu],
    mesh: &mut Vec<MeshVertex>,
) -> Vec<u32> {
    let mut rest_bases = Vec::with_capacity(characters.len());
    for (c, character) in characters.iter().zip(gpu.iter_mut()) {
        let base = mesh.len() as u32;
        rest_bases.push(base);
        let rest = c.inputs.rest.as_ref().unwrap_or(&c.inputs.mesh);
        mesh.extend_from_slice(&rest.vertices);
        if c.inputs.rest.is_some() {
            character.rest_mesh_base = base;
        }
        if let Some(collider) = c.inputs.collider {
            character.world_to_head = crate::layout::affine_rows(collider.to_head);
            character.world_to_body = crate::layout::affine_rows(collider.to_body);
        }
    }
    rest_bases
}

impl SceneData {
    /// A scene of one character that has no hair mesh: strands given whole
    /// (a groom read from a file) are drawn with its shading and `width`,
    /// and nothing is generated.
    pub fn stored(ctx: &GpuContext, shading: &Shading, width: f32) -> Self {
        let params = bytemuck::Zeroable::zeroed();
        let character = CharacterGpu::look(params, shading, width);
        SceneData {
            characters: storage_buffer(ctx, "characters", bytemuck::bytes_of(&character)),
            mesh_vertices: storage_buffer(ctx, "mesh vertices", &[]),
            faces: storage_buffer(ctx, "faces", &[]),
            first_strand: storage_buffer(ctx, "first strand", &[]),
            tip_texture: storage_buffer(ctx, "tip texture", &[]),
            first_strands: vec![vec![0]],
            mesh_bases: vec![0],
            rest_bases: vec![crate::layout::NO_REST_MESH],
            carrying_styling: false,
            segments: 1,
            full_strands: 0,
            hair_mesh_bytes: 0,
        }
    }

    /// Rewrites character `character`'s shading and root width (a live look edit).
    pub fn write_shading(&self, ctx: &GpuContext, character: usize, shading: &Shading, width: f32) {
        let look = CharacterGpu::look(bytemuck::Zeroable::zeroed(), shading, width);
        // The shading fields follow the parameters and table offsets.
        let start = std::mem::offset_of!(CharacterGpu, sigma_a);
        let bytes = &bytemuck::bytes_of(&look)[start..];
        let offset = (character * std::mem::size_of::<CharacterGpu>() + start) as u64;
        ctx.queue.write_buffer(&self.characters, offset, bytes);
    }

    /// Uploads every character's hair mesh, strand allocation, tip texture
    /// and look. All characters must share one segment count.
    pub fn new(ctx: &GpuContext, characters: &[CharacterInputs]) -> Result<Self, GpuError> {
        let segments = characters.first().map_or(1, |c| c.inputs.params.segments);
        if let Some(other) = characters
            .iter()
            .find(|c| c.inputs.params.segments != segments)
        {
            return Err(GpuError::Scene(format!(
                "every character of a scene needs the same strands.segments ({segments}), one has {}",
                other.inputs.params.segments
            )));
        }
        let (mut gpu, mut mesh, mut faces, mut first, mut tips) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
        let mut first_strands = Vec::new();
        let mut mesh_bases = Vec::new();
        let mut strand_base = 0u64;
        for c in characters {
            let inputs = &c.inputs;
            mesh_bases.push(mesh.len() as u32);
            gpu.push(CharacterGpu {
                mesh_base: mesh.len() as u32,
                face_base: faces.len() as u32,
                first_strand_base: first.len() as u32,
                tip_base: tips.len() as u32,
                strand_base: strand_base as u32,
                head_x: c.head_position.x,
                head_y: c.head_position.y,
                head_z: c.head_position.z,
                hair_shell_radius: hair_shell_radius(&inputs.mesh.vertices, c.head_position),
                ..CharacterGpu::look(inputs.params, &c.shading, c.width)
            });
            strand_base += inputs.params.strand_count as u64;
            mesh.extend_from_slice(&inputs.mesh.vertices);
            faces.extend_from_slice(&inputs.mesh.faces);
            first.extend_from_slice(&inputs.first_strand);
            tips.extend_from_slice(&inputs.tip_texture);
            first_strands.push(inputs.first_strand.clone());
        }
        let carrying_styling = characters.iter().any(|c| c.inputs.rest.is_some());
        // The rest copies are as large as the poses before them.
        let rest_copy_bytes = std::mem::size_of_val(mesh.as_slice());
        let rest_bases = append_rest_poses(characters, &mut gpu, &mut mesh);
        if strand_base > u32::MAX as u64 / (segments as u64 + 1) {
            return Err(GpuError::Scene(format!(
                "{strand_base} strands are more than one scene can index"
            )));
        }
        let characters: &[u8] = bytemuck::cast_slice(&gpu);
        let inputs: [(&'static str, &[u8]); 4] = [
            ("the hair mesh vertices", bytemuck::cast_slice(&mesh)),
            ("the hair mesh faces", bytemuck::cast_slice(&faces)),
            ("the strand allocation", bytemuck::cast_slice(&first)),
            ("the tip texture", bytemuck::cast_slice(&tips)),
        ];
        let hair_mesh_bytes = (characters.len()
            + inputs.iter().map(|(_, b)| b.len()).sum::<usize>()
            - rest_copy_bytes) as u64;
        // Each input is one storage binding: one too big for the device is
        // refused here, with the limit named, rather than by wgpu's
        // validation (a panic) when it is bound.
        let limit = binding_limit(ctx);
        for (what, contents) in inputs {
            let needed = contents.len() as u64;
            if needed > limit {
                return Err(GpuError::TooLarge {
                    what,
                    needed,
                    limit,
                    remedy: "use a hair mesh with fewer vertices and faces, or lower strands.count",
                });
            }
        }
        let [mesh_vertices, face_bytes, first_strand, tip_texture] = inputs.map(|(_, b)| b);
        Ok(SceneData {
            characters: storage_buffer(ctx, "characters", characters),
            mesh_vertices: storage_buffer(ctx, "mesh vertices", mesh_vertices),
            faces: storage_buffer(ctx, "faces", face_bytes),
            first_strand: storage_buffer(ctx, "first strand", first_strand),
            tip_texture: storage_buffer(ctx, "tip texture", tip_texture),
            first_strands,
            mesh_bases,
            carrying_styling,
            rest_bases,
            segments,
            full_strands: strand_base,
            hair_mesh_bytes,
        })
    }

    /// Whether the poses written are the hair meshes deformed by the
    /// dynamics (`true`: every character is styled on its rest pose and
    /// the styling carried, `crate::generate`'s "Deformed hair") or moved
    /// rigidly, as authored (`false`: styled as they are). Writes only
    /// when that changes.
    pub fn carry_styling(&mut self, ctx: &GpuContext, carry: bool) {
        if carry == self.carrying_styling {
            return;
        }
        self.carrying_styling = carry;
        let field = std::mem::offset_of!(CharacterGpu, rest_mesh_base);
        for (character, &rest) in self.rest_bases.iter().enumerate() {
            let base = if carry {
                rest
            } else {
                crate::layout::NO_REST_MESH
            };
            let offset = (character * std::mem::size_of::<CharacterGpu>() + field) as u64;
            ctx.queue
                .write_buffer(&self.characters, offset, bytemuck::bytes_of(&base));
        }
    }

    /// Where character `character`'s head and body are now (their world
    /// transforms): the bust its carried strands are kept outside of.
    pub fn write_head(
        &self,
        ctx: &GpuContext,
        character: usize,
        head: glam::Affine3A,
        body: glam::Affine3A,
    ) {
        let collider = crate::generate::HeadCollider::new(head, body);
        let rows = [
            crate::layout::affine_rows(collider.to_head),
            crate::layout::affine_rows(collider.to_body),
        ];
        let field = std::mem::offset_of!(CharacterGpu, world_to_head);
        let offset = (character * std::mem::size_of::<CharacterGpu>() + field) as u64;
        ctx.queue
            .write_buffer(&self.characters, offset, bytemuck::cast_slice(&rows));
    }

    /// Replaces character `character`'s hair mesh vertices (a new pose; the
    /// topology, uv and strand allocation stay).
    pub fn write_pose(&self, ctx: &GpuContext, character: usize, vertices: &[MeshVertex]) {
        let offset = self.mesh_bases[character] as u64 * std::mem::size_of::<MeshVertex>() as u64;
        ctx.queue
            .write_buffer(&self.mesh_vertices, offset, bytemuck::cast_slice(vertices));
    }

    /// Every strand of every character at full detail, in character and face order.
    pub fn full_plan(&self) -> FramePlan {
        let views: Vec<lod::CharacterView> = self
            .first_strands
            .iter()
            .map(|first| lod::CharacterView {
                first_strand: first,
                extents: &[],
            })
            .collect();
        lod::plan_frame(&views, self.segments, &lod::ViewInfo::NONE, None, u64::MAX)
            .expect("an unlimited budget always fits")
    }
}

impl GpuStrands {
    /// Frame buffers for `scene`. The explicit mode generates and stores
    /// every strand now.
    pub fn new(
        ctx: &GpuContext,
        generator: &GpuGenerator,
        scene: &SceneData,
        mode: StrandMode,
    ) -> Result<Self, GpuError> {
        let vertices_per_strand = scene.segments + 1;
        let vertices = empty_buffer(ctx, 32, "strand vertices");
        let records = empty_buffer(ctx, 16, "strand records");
        let bundles = empty_buffer(ctx, std::mem::size_of::<DrawnBundle>() as u64, "bundles");
        let uniforms = ctx
            .device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("generate uniforms"),
                contents: bytemuck::bytes_of(&GenerateUniforms {
                    counts: [0, 0, vertices_per_strand, 0],
                    permutation: PERMUTATION.map(|p| p as u32),
                }),
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            });
        let bind_group = bind(
            ctx,
            generator,
            scene,
            [&uniforms, &bundles, &vertices, &records],
        );
        let mut strands = GpuStrands {
            mode: StrandMode::OnTheFly,
            vertices,
            records,
            characters: scene.characters.clone(),
            bundles,
            uniforms,
            bind_group,
            strand_count: 0,
            vertex_count: 0,
            vertices_per_strand,
            levels: Vec::new(),
            bundle_count: 0,
            capacity_strands: 0,
            capacity_vertices: 0,
            capacity_bundles: 0,
        };
        if mode == StrandMode::Explicit {
            // Bake: one full-detail generation into the buffer that is kept,
            // allocated at exactly its size.
            let plan = scene.full_plan();
            strands.reserve_vertices(ctx, generator, scene, plan.vertices)?;
            strands.prepare(ctx, generator, scene, &plan)?;
            generator.submit_generation(ctx, &strands);
            strands.mode = StrandMode::Explicit;
        }
        Ok(strands)
    }

    /// Strands given whole (a groom read from a file), stored and drawn as
    /// the explicit baseline draws its baked strands: `vertices` holds
    /// `segments + 1` per strand and `widths` each strand's width relative
    /// to the scene's character width. `scene` is [`SceneData::stored`].
    pub fn stored(
        ctx: &GpuContext,
        generator: &GpuGenerator,
        scene: &SceneData,
        vertices: &[StrandVertex],
        widths: &[f32],
        segments: u32,
    ) -> Result<Self, GpuError> {
        let mut strands = GpuStrands::new(ctx, generator, scene, StrandMode::OnTheFly)?;
        let per_strand = segments as u64 + 1;
        strands.reserve_vertices(ctx, generator, scene, vertices.len() as u64)?;
        ctx.queue
            .write_buffer(&strands.vertices, 0, bytemuck::cast_slice(vertices));
        let records: Vec<StrandRecord> = widths
            .iter()
            .enumerate()
            .map(|(strand, &width)| StrandRecord {
                vertex_base: (strand as u64 * per_strand) as u32,
                character: 0,
                width,
                morph: 0.0,
            })
            .collect();
        let record_bytes: &[u8] = bytemuck::cast_slice(&records);
        if record_bytes.len() as u64 > binding_limit(ctx) {
            return Err(GpuError::TooLarge {
                what: "the strand records",
                needed: record_bytes.len() as u64,
                limit: binding_limit(ctx),
                remedy: "draw a groom with fewer strands",
            });
        }
        strands.records = storage_buffer(ctx, "stored strand records", record_bytes);
        strands.capacity_strands = records.len() as u64;
        strands.strand_count = records.len() as u32;
        strands.vertex_count = vertices.len() as u64;
        strands.vertices_per_strand = segments + 1;
        strands.levels = vec![LevelRange {
            segments,
            first_strand: 0,
            end_strand: records.len() as u32,
            level: 0,
            bundles: 1,
        }];
        strands.mode = StrandMode::Explicit;
        Ok(strands)
    }

    /// Bytes of the stored strands (the explicit baseline's memory).
    pub fn stored_bytes(scene: &SceneData) -> u64 {
        scene.full_strands
            * (scene.segments as u64 + 1)
            * std::mem::size_of::<StrandVertex>() as u64
    }

    /// Allocates room for exactly `vertices` vertices.
    fn reserve_vertices(
        &mut self,
        ctx: &GpuContext,
        generator: &GpuGenerator,
        scene: &SceneData,
        vertices: u64,
    ) -> Result<(), GpuError> {
        let bytes = vertices * std::mem::size_of::<StrandVertex>() as u64;
        let limit = binding_limit(ctx);
        if bytes > limit {
            return Err(GpuError::TooLarge {
                what: "the stored strands",
                needed: bytes,
                limit,
                remedy: STRAND_REMEDY,
            });
        }
        self.vertices = ctx.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("stored strands"),
            size: bytes.max(32),
            usage: wgpu::BufferUsages::STORAGE
                | wgpu::BufferUsages::COPY_SRC
                | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        self.capacity_vertices = vertices;
        self.bind_group = bind(
            ctx,
            generator,
            scene,
            [&self.uniforms, &self.bundles, &self.vertices, &self.records],
        );
        Ok(())
    }

    /// Uploads `plan` (growing the buffers when needed) so that the next
    /// dispatch generates, or selects, its strands.
    pub fn prepare(
        &mut self,
        ctx: &GpuContext,
        generator: &GpuGenerator,
        scene: &SceneData,
        plan: &FramePlan,
    ) -> Result<(), GpuError> {
        let limit = binding_limit(ctx);
        let vertex_size = std::mem::size_of::<StrandVertex>() as u64;
        let needed_vertices = match self.mode {
            StrandMode::OnTheFly => plan.vertices,
            StrandMode::Explicit => self.capacity_vertices,
        };
        if needed_vertices * vertex_size > limit {
            return Err(GpuError::TooLarge {
                what: "the strand vertex buffer",
                needed: needed_vertices * vertex_size,
                limit,
                remedy: STRAND_REMEDY,
            });
        }
        let mut rebind = false;
        let grow = |needed: u64| (needed + needed / 4).max(64);
        if needed_vertices > self.capacity_vertices {
            assert!(
                self.mode == StrandMode::OnTheFly,
                "explicit strands are baked once"
            );
            let capacity = grow(needed_vertices).min(limit / vertex_size);
            self.vertices = ctx.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("strand vertices"),
                size: capacity * vertex_size,
                usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
                mapped_at_creation: false,
            });
            self.capacity_vertices = capacity;
            rebind = true;
        }
        if plan.strands as u64 > self.capacity_strands {
            let capacity = grow(plan.strands as u64);
            self.records = empty_buffer(ctx, capacity * 16, "strand records");
            self.capacity_strands = capacity;
            rebind = true;
        }
        if plan.bundles.len() as u64 > self.capacity_bundles {
            let capacity = grow(plan.bundles.len() as u64);
            self.bundles = empty_buffer(
                ctx,
                capacity * std::mem::size_of::<DrawnBundle>() as u64,
                "bundles",
            );
            self.capacity_bundles = capacity;
            rebind = true;
        }
        if rebind {
            self.bind_group = bind(
                ctx,
                generator,
                scene,
                [&self.uniforms, &self.bundles, &self.vertices, &self.records],
            );
        }
        ctx.queue
            .write_buffer(&self.bundles, 0, bytemuck::cast_slice(&plan.bundles));
        self.bundle_count = plan.bundles.len() as u32 - 1;
        let counts = [plan.strands, self.bundle_count, self.vertices_per_strand, 0];
        ctx.queue
            .write_buffer(&self.uniforms, 0, bytemuck::cast_slice(&counts));
        self.strand_count = plan.strands;
        self.vertex_count = plan.vertices;
        self.levels = plan.levels.clone();
        Ok(())
    }

    /// Makes room for `strands` strands at full detail (the write-limit
    /// kernel's output) and sets the count the next write-limit dispatch uses.
    pub fn prepare_write_limit(
        &mut self,
        ctx: &GpuContext,
        generator: &GpuGenerator,
        scene: &SceneData,
        strands: u32,
    ) -> Result<(), GpuError> {
        let plan = FramePlan {
            bundles: vec![Default::default()],
            strands,
            vertices: strands as u64 * self.vertices_per_strand as u64,
            ..Default::default()
        };
        self.prepare(ctx, generator, scene, &plan)
    }

    /// Copies the generated vertices back to the CPU (in plan order).
    pub fn read_back(&self, ctx: &GpuContext) -> Result<Vec<StrandVertex>, GpuError> {
        let bytes = read_buffer(
            ctx,
            &self.vertices,
            self.vertex_count * std::mem::size_of::<StrandVertex>() as u64,
        )?;
        Ok(bytemuck::pod_collect_to_vec(&bytes))
    }
}

fn empty_buffer(ctx: &GpuContext, size: u64, label: &str) -> wgpu::Buffer {
    ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: size.max(16),
        usage: wgpu::BufferUsages::STORAGE
            | wgpu::BufferUsages::COPY_DST
            | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    })
}

/// The kernels' bind group: the scene's arrays and a frame's
/// [uniforms, bundles, vertices, records].
fn bind(
    ctx: &GpuContext,
    generator: &GpuGenerator,
    scene: &SceneData,
    frame: [&wgpu::Buffer; 4],
) -> wgpu::BindGroup {
    let [uniforms, bundles, vertices, records] = frame;
    let buffers = [
        (slots::UNIFORMS, uniforms),
        (slots::CHARACTERS, &scene.characters),
        (slots::MESH_VERTICES, &scene.mesh_vertices),
        (slots::FACES, &scene.faces),
        (slots::FIRST_STRAND, &scene.first_strand),
        (slots::TIP_TEXTURE, &scene.tip_texture),
        (slots::BUNDLES, bundles),
        (slots::STRAND_VERTICES, vertices),
        (slots::STRAND_RECORDS, records),
    ];
    super::bindings::bind_buffers(&ctx.device, "generate", &generator.layout, &buffers)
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
