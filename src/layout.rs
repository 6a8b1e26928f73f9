//! Every struct that Rust and WGSL share, in one place, with named fields.
//!
//! Each mirrors the WGSL struct of the same name (the file is in its doc)
//! member for member: the same names, in the same order, at the same
//! offsets. `tests/shaders.rs` reads every shader with naga and checks each
//! struct here field by field against naga's layout, so a lane added on
//! one side only fails a test instead of shading garbage.
//!
//! ```text
//!  shaders/shared/types.wgsl   MeshVertex  GenerateParams  StrandVertex  ClumpTexel
//!                              DrawnBundle  Character  StrandRecord
//!  shaders/generate.wgsl       GenerateUniforms
//!  shaders/shared/camera.wgsl  FrameUniforms
//!  shaders/strands.wgsl        DrawUniform
//!  shaders/head.wgsl           HeadVertex  HeadInstance   (vertex attributes)
//!  shaders/simulate.wgsl       SimUniforms  SimParticle (Particle)  SimDistance (Distance)
//!                              SimPrism (Prism)  SimCharacter  SimFrame
//! ```
//!
//! Members named `_pad*` only fill out WGSL's alignment (a `vec3` or
//! `vec4` starts on 16 bytes); the checks skip them. A `vec3` followed by a
//! scalar packs into one 16-byte lane on both sides.
//!
//! The types stay re-exported where they are used (`strands`, `lod`,
//! `gpu::generator`, `gpu::renderer`); their methods live with the code
//! that fills them.

use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec3, Vec4};

/// A strand's width at the tip, as a fraction of its root width: the taper
/// the renderer draws (`DrawUniform::tip_width_fraction`) and the exports
/// write.
pub const TIP_WIDTH_FRACTION: f32 = 0.35;

/// One layer vertex as the kernel reads it. Mirrors `MeshVertex` in
/// `shaders/shared/types.wgsl` (48 bytes). Packing the uv into the frames'
/// spare lanes keeps the kernel within WebGPU's default of 8 storage
/// buffers per stage.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct MeshVertex {
    /// Position (xyz) and w.
    pub point: [f32; 4],
    /// Unnormalized u-hat (xyz) and the column's u.
    pub frame_u: [f32; 4],
    /// Unnormalized v-hat (xyz) and the column's v.
    pub frame_v: [f32; 4],
}

/// Uniform parameters of the kernel. Mirrors `GenerateParams` in
/// `shaders/shared/types.wgsl`: keep the field order in sync.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct GenerateParams {
    pub strand_count: u32,
    pub segments: u32,
    pub seed: u32,
    pub face_count: u32,
    pub layer_count: u32,
    pub vertices_per_layer: u32,
    pub clump_grid: u32,
    pub first_strand_offset: u32,
    pub fuzz_amplitude: f32,
    pub fuzz_amplitude_exponent: f32,
    pub fuzz_distribution_exponent: f32,
    pub frizz_amplitude: f32,
    pub frizz_amplitude_exponent: f32,
    pub frizz_frequency: f32,
    pub kink_amplitude: f32,
    pub kink_amplitude_exponent: f32,
    pub kink_frequency_uv: f32,
    pub kink_frequency_w: f32,
    pub curl_amplitude: f32,
    pub curl_amplitude_exponent: f32,
    pub curl_distribution_exponent: f32,
    pub curl_frequency: f32,
    pub curl_rotations: f32,
    pub clump_thickness: f32,
    pub clump_exponent: f32,
    pub clump_noise_amount: f32,
    pub clump_noise_frequency: f32,
    pub clump_percentage: f32,
    pub clump_variation: f32,
    pub _pad: [u32; 3],
}

/// One generated strand vertex. Mirrors `StrandVertex` in
/// `shaders/shared/types.wgsl` (32 bytes).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct StrandVertex {
    pub position: [f32; 3],
    /// Texture-space w of the vertex (0 at the root, 1 at the tip).
    pub w: f32,
    pub tangent: [f32; 3],
    /// A per-strand random number in [0, 1), for shading variation.
    pub shade: f32,
}

/// One texel of the tip texture. Layout mirrors `ClumpTexel` in
/// `shaders/shared/types.wgsl` (24 bytes, align 8).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct ClumpTexel {
    /// Original (unperturbed) root uv of the reference strand.
    pub uv: [f32; 2],
    /// Face-local coordinates of the reference strand's root.
    pub face_local: [f32; 2],
    /// Root face of the reference strand.
    pub face: u32,
    pub _pad: u32,
}

/// One drawn bundle as the kernel reads it. Mirrors `DrawnBundle` in
/// shaders/shared/types.wgsl (36 bytes).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct DrawnBundle {
    /// Index of the bundle's first strand among the frame's drawn strands.
    pub first_strand: u32,
    pub character: u32,
    /// Face of the character's hair mesh.
    pub face: u32,
    /// First output vertex of the bundle's first strand.
    pub vertex_base: u32,
    /// Segments each strand of this bundle is generated with.
    pub segments: u32,
    /// Width factor of every drawn strand (N / c).
    pub width_scale: f32,
    /// Extra factor of the last drawn strand (its fade-in).
    pub last_width: f32,
    /// Morph of the odd vertices toward the next coarser level.
    pub morph: f32,
    /// Index within its face of the bundle's first strand: 0, except where
    /// a face's strands are split across dispatches (`FramePlan::split`).
    pub first_in_face: u32,
}

/// One character on the GPU. Mirrors `Character` in shaders/shared/types.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct CharacterGpu {
    pub params: GenerateParams,
    /// First `MeshVertex` of its hair mesh.
    pub mesh_base: u32,
    /// First face.
    pub face_base: u32,
    /// First entry of its `first_strand` table.
    pub first_strand_base: u32,
    /// First `ClumpTexel` of its tip texture.
    pub tip_base: u32,
    /// Its first strand in the explicit baseline's buffer.
    pub strand_base: u32,
    /// Where its head's origin is, world cm: the environment's occlusion
    /// by the head (`shaders/shading/rig.wgsl`).
    pub head_x: f32,
    pub head_y: f32,
    pub head_z: f32,
    /// The fibre's absorption σa per unit radius (linear RGB).
    pub sigma_a: [f32; 3],
    /// Strength of the specular lobes.
    pub specular: f32,
    /// Strand width at the root, cm.
    pub root_width: f32,
    /// How much the strands' colour varies, 0..1.
    pub color_variation: f32,
    /// Longitudinal roughness.
    pub roughness: f32,
    /// Cuticle tilt, radians.
    pub cuticle_tilt: f32,
    /// 0: physical, 1: Kajiya-Kay (`ShadingModel`).
    pub shading_model: u32,
    /// First `MeshVertex` of its hair mesh as authored, when the one at
    /// `mesh_base` is it deformed by the dynamics (the styling is carried:
    /// `crate::generate`'s "Deformed hair"); [`NO_REST_MESH`] otherwise.
    pub rest_mesh_base: u32,
    /// How much the strands' roughness varies, 0..1 (`Shading::roughness_variation`).
    pub roughness_variation: f32,
    /// Radius, cm, of the sphere about `head_x/y/z` that holds the hair
    /// above the head's origin: where a view ray enters it is where the
    /// hair's blend weights start to fall (`oit_reference` in
    /// shaders/shared/camera.wgsl); 0 for none.
    pub hair_shell_radius: f32,
    /// How much the strands' cuticle tilt varies, 0..1
    /// (`Shading::cuticle_tilt_variation`).
    pub cuticle_tilt_variation: f32,
    pub _pad: [u32; 3],
    /// With `rest_mesh_base`: the bust its strands are kept outside of
    /// (`crate::generate::HeadCollider`), as the rows of the affine
    /// transforms from world to its head's frame and to its body's.
    pub world_to_head: [[f32; 4]; 3],
    pub world_to_body: [[f32; 4]; 3],
}

/// The rows of `transform` (three of a 3x4 matrix), as
/// [`CharacterGpu::world_to_head`] holds them.
pub fn affine_rows(transform: glam::Affine3A) -> [[f32; 4]; 3] {
    let m = glam::Mat4::from(transform).transpose();
    [
        m.x_axis.to_array(),
        m.y_axis.to_array(),
        m.z_axis.to_array(),
    ]
}

/// [`CharacterGpu::rest_mesh_base`] of a hair mesh styled as it is.
pub const NO_REST_MESH: u32 = u32::MAX;

/// What the ribbons read per drawn strand. Mirrors `StrandRecord`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct StrandRecord {
    pub vertex_base: u32,
    pub character: u32,
    pub width: f32,
    pub morph: f32,
}

/// Mirrors `GenerateUniforms` in generate.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
pub struct GenerateUniforms {
    pub counts: [u32; 4],
    pub permutation: [u32; 256],
}

/// Per-frame uniforms. Mirrors `FrameUniforms` in shaders/shared/camera.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct FrameUniforms {
    pub view_proj: Mat4,
    /// The key light's view (in the rim's light passes, the rim's).
    pub light_view_proj: Mat4,
    /// The studio rim's view.
    pub rim_view_proj: Mat4,
    /// The camera's position, cm.
    pub eye: Vec3,
    /// 1: the shaders encode sRGB themselves (a canvas whose format is not
    /// sRGB); 0: the target's format does.
    pub encode_srgb: u32,
    /// Toward the key light, unit length.
    pub light_dir: Vec3,
    pub light_intensity: f32,
    /// The skin's linear albedo.
    pub skin_color: Vec3,
    /// The nearest distance from the eye that hair can have (the scene
    /// bounds' near side), cm: where the hair's blend weights start.
    pub nearest_hair_distance: f32,
    /// Ends of the eight deep opacity layers, in light-depth units past the
    /// first surface the light sees: the near four, then the far four.
    pub opacity_layers: Vec4,
    pub opacity_layers_far: Vec4,
    /// A pixel's size at unit distance from the eye.
    pub pixel_size: f32,
    /// A shadow map texel's size, cm.
    pub light_texel_size: f32,
    /// A strand's width at the tip, as a fraction of its root width.
    pub tip_width_fraction: f32,
    /// Fraction of light a strand absorbs where it covers a shadow texel fully.
    pub strand_opacity: f32,
    /// Narrowest a ribbon is drawn, pixels.
    pub min_pixel_width: f32,
    /// Depth over which the hair's blend weights fall by e, cm.
    pub oit_depth_scale: f32,
    /// The light's depth range (far - near), cm: light depths to lengths.
    pub light_depth_range: f32,
    /// `crate::lighting::ViewTransform::code`: 0 filmic, 1 standard.
    pub view_transform: u32,
    /// The environment's radiance straight up (sun-sky and furnace: everywhere).
    pub sky_radiance: Vec3,
    /// `crate::lighting::LightingRig::code`: 0 studio, 1 sun-sky, 2 furnace.
    pub lighting: u32,
    /// Toward the studio rim, unit length.
    pub rim_dir: Vec3,
    /// The shadow maps' layer the light passes draw: 0 the key, 1 the rim.
    pub light_layer: u32,
    /// A texel of the rim's maps, cm.
    pub rim_texel_size: f32,
    pub _pad: [u32; 3],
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

/// One character's head. Mirrors `HeadInstance` in shaders/head.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct HeadInstance {
    /// The body's world transform.
    pub model: Mat4,
    /// Linear hair albedo (the scalp's tint); w: the scalp channel (0-3).
    pub hair: Vec4,
    /// The head's turn on the body (in the bust's rest frame): a unit
    /// quaternion (x, y, z, w), w ≥ 0, about `head_pivot`, which then
    /// moves by `head_shift`. A vertex moves by its share of it.
    pub head_turn: Vec4,
    pub head_pivot: Vec4,
    pub head_shift: Vec4,
}

/// One head vertex. Mirrors `HeadVertex` in shaders/head.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct HeadVertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
    /// Per scalp channel (one hair mesh each): 1 under its roots, 0 on bare
    /// skin. A tie's vertices are 1 in their hair mesh's channel.
    pub scalp: [f32; 4],
    /// 1 on a hair tie ([`crate::hairmesh::Tie`]), 0 on the head: a tie is
    /// drawn only on heads whose scalp channel is its hair mesh's.
    pub tie: f32,
    /// How much the head carries this vertex rather than the body
    /// ([`crate::head::head_share`]).
    pub head_share: f32,
}

/// The look of one character's strands in the WebGL2 fallback (a uniform
/// per draw). Mirrors `FallbackStrands` in shaders/fallback.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct FallbackStrands {
    /// The fibre's absorption (linear RGB).
    pub sigma_a: [f32; 3],
    /// Strand width at the root, cm.
    pub root_width: f32,
    pub specular: f32,
    pub variation: f32,
    pub roughness: f32,
    /// Radians.
    pub cuticle_tilt: f32,
    /// 0 physical, 1 Kajiya-Kay.
    pub shading_model: u32,
    pub roughness_variation: f32,
    /// cm: the sphere about `head` holding the hair above it, from which the
    /// blend's weights fall (`CharacterGpu::hair_shell_radius`); 0 for none.
    pub hair_shell_radius: f32,
    pub cuticle_tilt_variation: f32,
    /// The character's head's origin, world cm: the rig's offsets (the
    /// head's and the torso's share of the sky) and the shell are about it.
    pub head: [f32; 3],
    pub _pad2: u32,
}

/// One strand point of the WebGL2 fallback's vertex buffer (20 bytes):
/// position and w, and the tangent and shade as snorm8. Read by
/// `vs_fallback_hair` in shaders/fallback.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct FallbackPoint {
    pub position: [f32; 3],
    pub w: f32,
    /// Tangent xyz and shade (mapped to [-1, 1]), snorm8.
    pub tangent_shade: [i8; 4],
}

impl FallbackPoint {
    pub fn new(vertex: &StrandVertex) -> Self {
        let snorm = |x: f32| (x.clamp(-1.0, 1.0) * 127.0).round() as i8;
        let [x, y, z] = vertex.tangent;
        FallbackPoint {
            position: vertex.position,
            w: vertex.w,
            tangent_shade: [
                snorm(x),
                snorm(y),
                snorm(z),
                snorm(vertex.shade * 2.0 - 1.0),
            ],
        }
    }
}

/// The dynamics kernel's uniforms: Improved Noise's permutation (the
/// wind's turbulence). Mirrors `SimUniforms` in shaders/simulate.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
pub struct SimUniforms {
    pub permutation: [u32; 256],
}

/// One particle of the hair's dynamics (48 bytes): position, velocity and
/// the position at the substep's start (w lanes unused). Mirrors
/// `Particle` in shaders/simulate.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct SimParticle {
    pub x: [f32; 4],
    pub v: [f32; 4],
    pub previous: [f32; 4],
}

/// A distance constraint between particles `a` and `b` (16 bytes):
/// `Distance` in shaders/simulate.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct SimDistance {
    pub a: u32,
    pub b: u32,
    pub rest: f32,
    pub _pad: u32,
}

/// A prism between two layers (32 bytes): its six particles (the low
/// triangle, then the high) and rest volume. `Prism` in
/// shaders/simulate.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct SimPrism {
    pub corners: [u32; 6],
    pub rest: f32,
    pub _pad: u32,
}

/// One character's simulation: where its particles and constraints are in
/// the crowd's arrays, and this step's parameters (96 bytes).
/// `SimCharacter` in shaders/simulate.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct SimCharacter {
    pub first_particle: u32,
    pub particle_count: u32,
    pub per_layer: u32,
    pub layers: u32,
    /// Into the distances: the bends (layers - 2 a column), the column
    /// segments (layers - 1 a column), column by column.
    pub first_bend: u32,
    pub first_column: u32,
    /// Into the colour starts: the edges' colours, then the prisms'.
    pub first_edge_colour: u32,
    pub edge_colours: u32,
    pub first_prism_colour: u32,
    pub prism_colours: u32,
    /// Into the frames: this step's `substeps + 1` collider frames.
    pub first_frame: u32,
    pub substeps: u32,
    /// The substep, s.
    pub h: f32,
    /// Compliances over h² (negative: the constraint is off).
    pub bend_alpha: f32,
    pub edge_alpha: f32,
    pub shape_alpha: f32,
    /// The prisms' pull toward their rest volume.
    pub volume_alpha: f32,
    /// The velocity kept over a substep (damping).
    pub keep: f32,
    pub friction: f32,
    pub gravity: f32,
    pub wind_strength: f32,
    /// The wind's direction (x, z), unit.
    pub wind_x: f32,
    pub wind_z: f32,
    pub wind_turbulence: f32,
}

/// Where the colliders are at a substep's end (272 bytes): the head's and
/// body's world transforms and their inverses, and the substep's time.
/// `SimFrame` in shaders/simulate.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct SimFrame {
    pub head: Mat4,
    pub body: Mat4,
    pub to_head: Mat4,
    pub to_body: Mat4,
    pub time: f32,
    pub _pad: [f32; 3],
}
