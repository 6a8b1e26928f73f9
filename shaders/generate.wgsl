// The fused strand generation kernel: hair mesh -> styled strand vertices.
// One invocation per strand: root sampling, interpolation through the
// layers, clumping, the styling frame, fuzz/frizz/kink/curl, tangents.
// Mirrors `generate_strand` in src/strands.rs, which is its reference.
//
// Bindings (group 0):
//   0 params          GenerateParams                (uniform)
//   1 mesh_vertices   MeshVertex[layers * vertices]  (layer-major)
//   2 faces           vec4<u32>[faces]               (NO_CORNER for triangles)
//   3 first_strand    u32[faces + 1]                 (strands per face, prefix sums)
//   4 tip_texture     ClumpTexel[grid * grid]
//   5 permutation     u32[256]                       (Improved Noise)
//   6 strand_vertices StrandVertex[strands * (segments + 1)]  (output)

#import shared/types.wgsl
#import shared/math.wgsl
#import shared/hash.wgsl
#import shared/noise.wgsl
#import shared/hair_mesh.wgsl
#import styling/fuzz.wgsl
#import styling/frizz.wgsl
#import styling/kink.wgsl
#import styling/curl.wgsl
#import styling/clump.wgsl

@group(0) @binding(0) var<uniform> params: GenerateParams;
@group(0) @binding(1) var<storage, read> mesh_vertices: array<MeshVertex>;
@group(0) @binding(2) var<storage, read> faces: array<vec4<u32>>;
@group(0) @binding(3) var<storage, read> first_strand: array<u32>;
@group(0) @binding(4) var<storage, read> tip_texture: array<ClumpTexel>;
@group(0) @binding(5) var<storage, read> permutation: array<u32>;
@group(0) @binding(6) var<storage, read_write> strand_vertices: array<StrandVertex>;

// R2 sequence steps in 0.32 fixed point; keep in sync with src/strands.rs.
const R2_STEP_X: u32 = 3242174889u;
const R2_STEP_Y: u32 = 2447445413u;

struct StrandRoot {
    face: u32,
    face_local: vec2<f32>,
    key: u32,
}

fn strand_root(strand: u32) -> StrandRoot {
    // The last face whose first strand is <= strand (partition point).
    var lo = 0u;
    var hi = params.face_count + 1u;
    while (lo < hi) {
        let mid = (lo + hi) / 2u;
        if (first_strand[mid] <= strand) {
            lo = mid + 1u;
        } else {
            hi = mid;
        }
    }
    let face = lo - 1u;
    let index_in_face = strand - first_strand[face];
    let face_hash = hash2(params.seed, face);
    let x = face_hash + index_in_face * R2_STEP_X;
    let y = pcg_hash(face_hash) + index_in_face * R2_STEP_Y;
    return StrandRoot(face, vec2<f32>(unit_float(x), unit_float(y)), hash2(face_hash, index_in_face));
}

fn reflect_about(t: vec3<f32>, segment: vec3<f32>) -> vec3<f32> {
    let e = normalize_or(segment, vec3<f32>(0.0));
    return normalize_or(e * (2.0 * dot(t, e)) - t, e);
}

@compute @workgroup_size(64)
fn generate(@builtin(global_invocation_id) id: vec3<u32>) {
    let strand = id.x + params.first_strand_offset;
    if (strand >= params.strand_count) {
        return;
    }
    let segments = params.segments;
    let base = strand * (segments + 1u);
    let root = strand_root(strand);
    let face = faces[root.face];
    let weights = face_corner_weights(face, root.face_local);
    let uv = blend_uv(face, weights);
    let xi_amplitude = strand_random(root.key, STREAM_FUZZ_AMPLITUDE);
    let xi_angle = strand_random(root.key, STREAM_FUZZ_ANGLE);
    let shade = strand_random(root.key, STREAM_SHADING);

    // Clump membership, reference strand and h: constant along the strand.
    let clumped = strand_random(root.key, STREAM_CLUMP_MEMBERSHIP) < params.clump_percentage;
    var reference_face = vec4<u32>(0u);
    var reference_weights = vec4<f32>(0.0);
    var h = 0.0;
    var noise_uv = uv;
    var curl_uv = uv;
    if (clumped) {
        let grid = params.clump_grid;
        let offset_uv = clump_offset_uv(uv);
        let cell = clump_cell(offset_uv);
        let texel = tip_texture[cell.y * grid + cell.x];
        h = clump_distance(offset_uv, cell);
        reference_face = faces[texel.face];
        reference_weights = face_corner_weights(reference_face, texel.face_local);
        noise_uv = mix(texel.uv, uv, params.clump_variation);
        curl_uv = texel.uv;
    }

    for (var k = 0u; k <= segments; k++) {
        let w = f32(k) / f32(segments);
        let point = evaluate_point(face, weights, w);
        var position = point.position;
        if (k > 0u) {
            var frame_point = point;
            if (clumped) {
                let centre = evaluate_point(reference_face, reference_weights, w);
                let fraction = clump_fraction(distance(centre.position, position), h, w);
                position += (centre.position - position) * fraction;
                frame_point = MeshPoint(
                    position,
                    mix(point.along, centre.along, fraction),
                    mix(point.frame_u, centre.frame_u, fraction),
                    mix(point.frame_v, centre.frame_v, fraction),
                );
            }
            let frame = styling_frame(frame_point);
            let offset = fuzz(w, xi_amplitude, xi_angle)
                + frizz(noise_uv, w)
                + kink(noise_uv, w)
                + curl(curl_uv, w);
            position += frame.u_hat * offset.x + frame.v_hat * offset.y + frame.w_hat * offset.z;
        }
        strand_vertices[base + k] = StrandVertex(position, w, vec3<f32>(0.0), shade);
    }

    // Tangents from this invocation's own writes: central differences, the
    // ends reflected about their end segment.
    if (segments == 1u) {
        let e = normalize_or(strand_vertices[base + 1u].position - strand_vertices[base].position, vec3<f32>(0.0));
        strand_vertices[base].tangent = e;
        strand_vertices[base + 1u].tangent = e;
        return;
    }
    for (var k = 1u; k < segments; k++) {
        let d = strand_vertices[base + k + 1u].position - strand_vertices[base + k - 1u].position;
        strand_vertices[base + k].tangent = normalize_or(d, vec3<f32>(0.0));
    }
    let p0 = strand_vertices[base].position;
    let p1 = strand_vertices[base + 1u].position;
    strand_vertices[base].tangent = reflect_about(strand_vertices[base + 1u].tangent, p1 - p0);
    let pn = strand_vertices[base + segments].position;
    let pm = strand_vertices[base + segments - 1u].position;
    strand_vertices[base + segments].tangent = reflect_about(strand_vertices[base + segments - 1u].tangent, pn - pm);
}
