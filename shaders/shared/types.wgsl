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
