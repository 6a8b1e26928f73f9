// Structs shared by the kernels and the renderer. Each mirrors a #[repr(C)]
// Rust struct (src/layout.rs);
// tests/shaders.rs checks sizes and offsets against naga's layout.

const NO_CORNER: u32 = 0xffffffffu;
// Character.rest_mesh_base of a hair mesh styled as it is (NO_REST_MESH in src/layout.rs).
const NO_REST_MESH: u32 = 0xffffffffu;

// Keep in sync with `GenerateParams` in src/layout.rs.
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

// Keep in sync with `CharacterGpu` in src/layout.rs: one character
// of a scene, its styling and where its data starts in the shared arrays.
struct Character {
    params: GenerateParams,
    mesh_base: u32,         // first MeshVertex
    face_base: u32,         // first face
    first_strand_base: u32, // first entry of its first_strand table
    tip_base: u32,          // first ClumpTexel
    strand_base: u32,       // its first strand in the explicit baseline's buffer
    head_x: f32,            // its head's origin, world cm (the sky's occlusion)
    head_y: f32,
    head_z: f32,
    sigma_a: vec3<f32>,     // the fibre's absorption per unit radius (linear RGB)
    specular: f32,          // strength of the specular lobes
    root_width: f32,        // cm
    color_variation: f32,   // 0..1
    roughness: f32,         // longitudinal
    cuticle_tilt: f32,      // radians
    shading_model: u32,     // 0 physical, 1 Kajiya-Kay
    rest_mesh_base: u32,    // its hair mesh as authored when the one at mesh_base is it deformed; NO_REST_MESH otherwise
    roughness_variation: f32, // 0..1
    hair_shell_radius: f32, // cm, the sphere about the head holding the hair above it (0: none)
    cuticle_tilt_variation: f32, // 0..1
    _pad3: u32,
    _pad4: u32,
    _pad5: u32,
    // With rest_mesh_base: the bust its strands are kept outside of, as the
    // rows of the affine transforms from world to its head's frame and to
    // its body's.
    world_to_head: array<vec4<f32>, 3>,
    world_to_body: array<vec4<f32>, 3>,
}

// Keep in sync with `DrawnBundle` in src/layout.rs: one bundle of a frame.
struct DrawnBundle {
    first_strand: u32,  // its first drawn strand
    character: u32,
    face: u32,          // face of the character's hair mesh
    vertex_base: u32,   // first output vertex
    segments: u32,
    width_scale: f32,
    last_width: f32,    // extra width factor of the last drawn strand
    morph: f32,         // odd vertices toward the coarser level
    first_in_face: u32, // index in its face of its first strand
}

// Keep in sync with `StrandRecord` in src/layout.rs: what the
// ribbons need of a drawn strand besides its vertices.
struct StrandRecord {
    vertex_base: u32,
    character: u32,
    width: f32,         // width factor (LOD)
    morph: f32,
}

// Keep in sync with `MeshVertex` in src/layout.rs.
struct MeshVertex {
    point: vec4<f32>,    // position, w
    frame_u: vec4<f32>,  // unnormalized u-hat, u of the column
    frame_v: vec4<f32>,  // unnormalized v-hat, v of the column
}

// Keep in sync with `ClumpTexel` in src/layout.rs.
struct ClumpTexel {
    uv: vec2<f32>,
    face_local: vec2<f32>,
    face: u32,
    _pad: u32,
}

// Keep in sync with `StrandVertex` in src/layout.rs.
struct StrandVertex {
    position: vec3<f32>,
    w: f32,
    tangent: vec3<f32>,
    shade: f32,
}
