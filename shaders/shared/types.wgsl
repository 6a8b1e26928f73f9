// Structs shared by the kernels and the renderer. Each mirrors a #[repr(C)]
// Rust struct (src/strands.rs, src/style/clump.rs, src/gpu/renderer.rs);
// tests/shader_layout.rs checks sizes and offsets against naga's layout.

const NO_CORNER: u32 = 0xffffffffu;

// Keep in sync with `GenerateParams` in src/strands.rs.
struct GenerateParams {
    strand_count: u32,
    segments: u32,
    seed: u32,
    face_count: u32,
    layer_count: u32,
    vertices_per_layer: u32,
    clump_grid: u32,
    first_strand_offset: u32,
    fuzz_amplitude: f32,
    fuzz_amplitude_exponent: f32,
    fuzz_distribution_exponent: f32,
    frizz_amplitude: f32,
    frizz_amplitude_exponent: f32,
    frizz_frequency: f32,
    kink_amplitude: f32,
    kink_amplitude_exponent: f32,
    kink_frequency_uv: f32,
    kink_frequency_w: f32,
    curl_amplitude: f32,
    curl_amplitude_exponent: f32,
    curl_distribution_exponent: f32,
    curl_frequency: f32,
    curl_rotations: f32,
    clump_thickness: f32,
    clump_exponent: f32,
    clump_noise_amount: f32,
    clump_noise_frequency: f32,
    clump_percentage: f32,
    clump_variation: f32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

// Keep in sync with `CharacterGpu` in src/gpu/generator.rs: one character
// of a scene, its styling and where its data starts in the shared arrays.
struct Character {
    params: GenerateParams,
    mesh_base: u32,         // first MeshVertex
    face_base: u32,         // first face
    first_strand_base: u32, // first entry of its first_strand table
    tip_base: u32,          // first ClumpTexel
    strand_base: u32,       // its first strand in the explicit baseline's buffer
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
    absorption: vec4<f32>,  // σa per unit fibre radius (linear RGB), w: specular strength
    look: vec4<f32>,        // x: root width (cm), y: colour variation
    fibre: vec4<f32>,       // x: roughness, y: cuticle tilt (rad), z: model (0 physical, 1 Kajiya-Kay)
}

// Keep in sync with `DrawnBundle` in src/lod.rs: one bundle of a frame.
struct DrawnBundle {
    first_strand: u32,  // its first drawn strand
    character: u32,
    face: u32,          // face of the character's hair mesh
    vertex_base: u32,   // first output vertex
    segments: u32,
    width_scale: f32,
    last_width: f32,    // extra width factor of the last drawn strand
    morph: f32,         // odd vertices toward the coarser level
}

// Keep in sync with `StrandRecord` in src/gpu/generator.rs: what the
// ribbons need of a drawn strand besides its vertices.
struct StrandRecord {
    vertex_base: u32,
    character: u32,
    width: f32,         // width factor (LOD)
    morph: f32,
}

// Keep in sync with `MeshVertex` in src/strands.rs.
struct MeshVertex {
    point: vec4<f32>,    // position, w
    frame_u: vec4<f32>,  // unnormalized u-hat, u of the column
    frame_v: vec4<f32>,  // unnormalized v-hat, v of the column
}

// Keep in sync with `ClumpTexel` in src/style/clump.rs.
struct ClumpTexel {
    uv: vec2<f32>,
    face_local: vec2<f32>,
    face: u32,
    _pad: u32,
}

// Keep in sync with `StrandVertex` in src/strands.rs.
struct StrandVertex {
    position: vec3<f32>,
    w: f32,
    tangent: vec3<f32>,
    shade: f32,
}
