// The fused strand generation kernel: hair meshes -> styled strand vertices.
// One invocation per drawn strand: find its bundle in the frame's table,
// root sampling, interpolation through the layers, clumping, the styling
// frame, fuzz/frizz/kink/curl, tangents. Mirrors `generate_strand` in
// src/generate.rs, which is its reference. All characters of a scene and all
// levels of detail go through one dispatch.
//
// Bindings (group 0):
//   0 uniforms        counts + Improved Noise permutation  (uniform)
//   1 characters      Character[characters]
//   2 mesh_vertices   MeshVertex[...]        (per character, layer-major; then
//                                            each one's rest pose, for Character.rest_mesh_base)
//   3 faces           vec4<u32>[...]         (NO_CORNER for triangles)
//   4 first_strand    u32[...]               (per character: strands per face, prefix sums)
//   5 tip_texture     ClumpTexel[...]        (per character: grid * grid)
//   6 bundles         DrawnBundle[bundles + 1]  (this frame; sentinel last)
//   7 strand_vertices StrandVertex[...]      (output)
//   8 strand_records  StrandRecord[drawn strands]  (output)

#import shared/types.wgsl
#import shared/math.wgsl
#import shared/hash.wgsl
#import shared/noise.wgsl
#import shared/hair_mesh.wgsl
#import shared/head_shape.wgsl
#import styling/fuzz.wgsl
#import styling/frizz.wgsl
#import styling/kink.wgsl
#import styling/curl.wgsl
#import styling/clump.wgsl

// Keep in sync with `GenerateUniforms` in src/layout.rs.
struct GenerateUniforms {
    // x: drawn strands, y: drawn bundles, z: the explicit baseline's
    // vertices per strand, w: unused.
    counts: vec4<u32>,
    permutation: array<vec4<u32>, 64>,
}

@group(0) @binding(0) var<uniform> uniforms: GenerateUniforms;
@group(0) @binding(1) var<storage, read> characters: array<Character>;
@group(0) @binding(2) var<storage, read> mesh_vertices: array<MeshVertex>;
@group(0) @binding(3) var<storage, read> faces: array<vec4<u32>>;
@group(0) @binding(4) var<storage, read> first_strand: array<u32>;
@group(0) @binding(5) var<storage, read> tip_texture: array<ClumpTexel>;
@group(0) @binding(6) var<storage, read> bundles: array<DrawnBundle>;
@group(0) @binding(7) var<storage, read_write> strand_vertices: array<StrandVertex>;
@group(0) @binding(8) var<storage, read_write> strand_records: array<StrandRecord>;

// The current character's styling and the start of its hair mesh, read
// once per invocation; the shared styling and hair mesh code reads these.
var<private> params: GenerateParams;
var<private> mesh_base: u32;

// R2 sequence steps in 0.32 fixed point; keep in sync with src/strands.rs.
const R2_STEP_X: u32 = 3242174889u;
const R2_STEP_Y: u32 = 2447445413u;

struct StrandRoot {
    face_local: vec2<f32>,
    key: u32,
}

// The root of the `index_in_face`-th strand of `face`: a function of the
// seed, the face and the index only, so a prefix of a bundle (LOD) and a
// moved hair mesh (animation) keep the same strands.
fn strand_root(face: u32, index_in_face: u32) -> StrandRoot {
    let face_hash = hash2(params.seed, face);
    let x = face_hash + index_in_face * R2_STEP_X;
    let y = pcg_hash(face_hash) + index_in_face * R2_STEP_Y;
    return StrandRoot(vec2<f32>(unit_float(x), unit_float(y)), hash2(face_hash, index_in_face));
}

// The bundle holding drawn strand `strand`: the last one whose first
// strand is <= strand (partition point over the sorted table).
fn find_bundle(strand: u32) -> u32 {
    var lo = 0u;
    var hi = uniforms.counts.y + 1u;
    while (lo < hi) {
        let mid = (lo + hi) / 2u;
        if (bundles[mid].first_strand <= strand) {
            lo = mid + 1u;
        } else {
            hi = mid;
        }
    }
    return lo - 1u;
}

// Dispatches are two-dimensional past 65535 workgroups (WebGPU's limit per
// dimension): rows of `groups.x` workgroups.
fn strand_index(id: vec3<u32>, groups: vec3<u32>) -> u32 {
    return id.y * groups.x * 64u + id.x;
}

// Drawn strand `strand`'s bundle (its index and entry), its character and
// its index within the bundle's face.
struct DrawnStrand {
    bundle_index: u32,
    bundle: DrawnBundle,
    character: Character,
    index_in_face: u32,
}

fn drawn_strand(strand: u32) -> DrawnStrand {
    let bundle_index = find_bundle(strand);
    let bundle = bundles[bundle_index];
    return DrawnStrand(bundle_index, bundle, characters[bundle.character], bundle.first_in_face + strand - bundle.first_strand);
}

// What the ribbons need of drawn strand `strand` of bundle `bundle_index`,
// whose vertices start at `vertex_base`: the last strand of a bundle fades
// in (its extra width factor), the others are drawn at the bundle's width.
fn write_record(strand: u32, bundle_index: u32, vertex_base: u32) {
    let bundle = bundles[bundle_index];
    let is_last = strand + 1u == bundles[bundle_index + 1u].first_strand;
    strand_records[strand] = StrandRecord(
        vertex_base,
        bundle.character,
        bundle.width_scale * select(1.0, bundle.last_width, is_last),
        bundle.morph,
    );
}

// What a strand's styling reads at every w (StrandStyling in src/generate.rs).
struct StrandStyling {
    face: vec4<u32>,
    weights: vec4<f32>,
    xi_amplitude: f32,
    xi_angle: f32,
    clumped: bool,
    reference_face: vec4<u32>,
    reference_weights: vec4<f32>,
    h: f32,
    noise_uv: vec2<f32>,
    curl_uv: vec2<f32>,
}

struct StyledPoint {
    point: MeshPoint,
    position: vec3<f32>,
}

// The unstyled point of a strand at w and its styled position, on the hair
// mesh at `mesh_base` (the root, k = 0, is never styled).
fn styled_point(s: StrandStyling, k: u32, w: f32) -> StyledPoint {
    let point = evaluate_point(s.face, s.weights, w);
    var position = point.position;
    if (k == 0u) {
        return StyledPoint(point, position);
    }
    var frame_point = point;
    if (s.clumped) {
        let centre = evaluate_point(s.reference_face, s.reference_weights, w);
        let fraction = clump_fraction(distance(centre.position, position), s.h, w);
        position += (centre.position - position) * fraction;
        frame_point = MeshPoint(
            position,
            mix(point.along, centre.along, fraction),
            mix(point.frame_u, centre.frame_u, fraction),
            mix(point.frame_v, centre.frame_v, fraction),
        );
    }
    let frame = styling_frame(frame_point);
    let offset = fuzz(w, s.xi_amplitude, s.xi_angle)
        + frizz(s.noise_uv, w)
        + kink(s.noise_uv, w)
        + curl(s.curl_uv, w);
    position += frame.u_hat * offset.x + frame.v_hat * offset.y + frame.w_hat * offset.z;
    return StyledPoint(point, position);
}

// src/generate.rs: STRAND_CLEARANCE_CM.
const STRAND_CLEARANCE_CM: f32 = 0.1;

fn affine_point(rows: array<vec4<f32>, 3>, p: vec3<f32>) -> vec3<f32> {
    let q = vec4<f32>(p, 1.0);
    return vec3<f32>(dot(rows[0], q), dot(rows[1], q), dot(rows[2], q));
}

// src/generate.rs: KEEP_OUTSIDE_ROUNDS.
const KEEP_OUTSIDE_ROUNDS: u32 = 4u;

// How far outside the character's bust world point `x` is.
fn posed_bust_distance(character: Character, x: vec3<f32>) -> f32 {
    return bust_distance(affine_point(character.world_to_head, x), affine_point(character.world_to_body, x));
}

// src/head.rs: `pushed_outside_posed`, the bust placed by the character's
// world-to-head and world-to-body rows. The cheap bound is the CPU's
// shortcut with the same answer (past MAX_HEAD_RADIUS only the neck and
// the torso need asking; each blend takes at most a quarter of its width).
fn pushed_outside_posed(character: Character, x: vec3<f32>, clearance: f32) -> vec3<f32> {
    let in_head = affine_point(character.world_to_head, x);
    let near = min(min(length(in_head) - MAX_HEAD_RADIUS, neck_distance(in_head)) - JAW_BLEND / 4.0,
        torso_distance(affine_point(character.world_to_body, x)));
    if (near - TRAPEZIUS_BLEND / 4.0 >= clearance) {
        return x;
    }
    var d = posed_bust_distance(character, x);
    if (d >= clearance) {
        return x;
    }
    let e = 0.01;
    var out = x;
    for (var i = 0u; i < PUSH_STEPS; i++) {
        let gradient = vec3<f32>(
            posed_bust_distance(character, out + vec3<f32>(e, 0.0, 0.0)) - posed_bust_distance(character, out - vec3<f32>(e, 0.0, 0.0)),
            posed_bust_distance(character, out + vec3<f32>(0.0, e, 0.0)) - posed_bust_distance(character, out - vec3<f32>(0.0, e, 0.0)),
            posed_bust_distance(character, out + vec3<f32>(0.0, 0.0, e)) - posed_bust_distance(character, out - vec3<f32>(0.0, 0.0, e)),
        );
        out += normalize_or(gradient, vec3<f32>(0.0, 1.0, 0.0)) * (clearance - d);
        d = posed_bust_distance(character, out);
        if (d >= 0.9 * clearance) {
            break;
        }
    }
    return out;
}

// `HeadCollider::keep_outside` (src/generate.rs): `p` pushed out of the
// character's bust and put back at `segment` from `previous`, while that
// takes it back inside; then pushed out a last time.
fn keep_outside(character: Character, p: vec3<f32>, previous: vec3<f32>, segment: f32) -> vec3<f32> {
    var out = p;
    for (var i = 0u; i < KEEP_OUTSIDE_ROUNDS; i++) {
        let pushed = pushed_outside_posed(character, out, STRAND_CLEARANCE_CM);
        if (all(pushed == out)) {
            return out;
        }
        out = previous + normalize_or(pushed - previous, vec3<f32>(0.0)) * segment;
    }
    return pushed_outside_posed(character, out, STRAND_CLEARANCE_CM);
}

fn identity_3x3() -> mat3x3<f32> {
    return mat3x3<f32>(vec3<f32>(1.0, 0.0, 0.0), vec3<f32>(0.0, 1.0, 0.0), vec3<f32>(0.0, 0.0, 1.0));
}

// The styling frame at a point as a rotation (its axes as columns).
fn frame_matrix(point: MeshPoint) -> mat3x3<f32> {
    let frame = styling_frame(point);
    return mat3x3<f32>(frame.u_hat, frame.v_hat, frame.w_hat);
}

// The least rotation turning unit `a` onto unit `b` (rotation_between in
// src/generate.rs).
fn rotation_between(a: vec3<f32>, b: vec3<f32>) -> mat3x3<f32> {
    let c = dot(a, b);
    if (c < -0.9999) {
        let n = any_orthonormal_vector(a);
        return mat3x3<f32>(n * (2.0 * n.x), n * (2.0 * n.y), n * (2.0 * n.z)) - identity_3x3();
    }
    let v = cross(a, b);
    let k = mat3x3<f32>(vec3<f32>(0.0, v.z, -v.y), vec3<f32>(-v.z, 0.0, v.x), vec3<f32>(v.y, -v.x, 0.0));
    return identity_3x3() + k + k * k * (1.0 / (1.0 + c));
}

@compute @workgroup_size(64)
fn generate(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let strand = strand_index(id, groups);
    if (strand >= uniforms.counts.x) {
        return;
    }
    let drawn = drawn_strand(strand);
    let bundle = drawn.bundle;
    let character = drawn.character;
    let index_in_face = drawn.index_in_face;
    params = character.params;
    mesh_base = character.mesh_base;
    let segments = bundle.segments;
    let base = bundle.vertex_base + (strand - bundle.first_strand) * (segments + 1u);
    write_record(strand, drawn.bundle_index, base);

    let root = strand_root(bundle.face, index_in_face);
    let face = faces[character.face_base + bundle.face];
    let weights = face_corner_weights(face, root.face_local);
    let uv = blend_uv(face, weights);
    let xi_amplitude = strand_random(root.key, STREAM_FUZZ_AMPLITUDE);
    let xi_angle = strand_random(root.key, STREAM_FUZZ_ANGLE);
    let shade = strand_random(root.key, STREAM_SHADING);

    // Clump membership, reference strand and h: constant along the strand.
    let clumped = strand_random(root.key, STREAM_CLUMP_MEMBERSHIP) < params.clump_percentage;
    var styling = StrandStyling(face, weights, xi_amplitude, xi_angle, clumped,
        vec4<u32>(0u), vec4<f32>(0.0), 0.0, uv, uv);
    if (clumped) {
        let grid = params.clump_grid;
        let offset_uv = clump_offset_uv(uv);
        let cell = clump_cell(offset_uv);
        let texel = tip_texture[character.tip_base + cell.y * grid + cell.x];
        styling.h = clump_distance(offset_uv, cell);
        styling.reference_face = faces[character.face_base + texel.face];
        styling.reference_weights = face_corner_weights(styling.reference_face, texel.face_local);
        styling.noise_uv = mix(texel.uv, uv, params.clump_variation);
        styling.curl_uv = texel.uv;
    }

    if (character.rest_mesh_base == NO_REST_MESH) {
        for (var k = 0u; k <= segments; k++) {
            let w = f32(k) / f32(segments);
            let styled = styled_point(styling, k, w);
            strand_vertices[base + k] = StrandVertex(styled.position, w, vec3<f32>(0.0), shade);
        }
    } else {
        // Deformed hair (src/generate.rs): styled on the rest mesh, the
        // offsets carried by a rotation-minimizing frame, each segment at
        // its rest length and outside the head.
        var carry = identity_3x3();
        var previous = vec3<f32>(0.0);
        var previous_rest = vec3<f32>(0.0);
        for (var k = 0u; k <= segments; k++) {
            let w = f32(k) / f32(segments);
            mesh_base = character.rest_mesh_base;
            let rest = styled_point(styling, k, w);
            mesh_base = character.mesh_base;
            let now = evaluate_point(face, weights, w);
            var position = now.position;
            if (k == 0u) {
                carry = frame_matrix(now) * transpose(frame_matrix(rest.point));
            } else {
                let rest_direction = normalize_or(carry * rest.point.along, vec3<f32>(0.0));
                let direction = normalize_or(now.along, vec3<f32>(0.0));
                if (any(rest_direction != vec3<f32>(0.0)) && any(direction != vec3<f32>(0.0))) {
                    carry = rotation_between(rest_direction, direction) * carry;
                }
                let carried = now.position + carry * (rest.position - rest.point.position);
                let step = normalize_or(carried - previous, vec3<f32>(0.0));
                let segment = distance(rest.position, previous_rest);
                position = keep_outside(character, previous + step * segment, previous, segment);
            }
            previous = position;
            previous_rest = rest.position;
            strand_vertices[base + k] = StrandVertex(position, w, vec3<f32>(0.0), shade);
        }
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

// The explicit baseline's per-frame work: no generation, only the records
// that point the ribbons at strands stored once in `strand_vertices`
// (every strand of every character at full detail, character by character,
// `counts.z` vertices each). The LOD table picks the same strands as on
// the fly; the draw's vertex step skips vertices for coarser levels.
@compute @workgroup_size(64)
fn select_explicit(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let strand = strand_index(id, groups);
    if (strand >= uniforms.counts.x) {
        return;
    }
    let drawn = drawn_strand(strand);
    let character = drawn.character;
    let stored = character.strand_base + first_strand[character.first_strand_base + drawn.bundle.face] + drawn.index_in_face;
    write_record(strand, drawn.bundle_index, stored * uniforms.counts.z);
}

// The bandwidth bound generation is measured against: the same vertices
// and records written, one invocation per strand, with no work to compute
// them.
@compute @workgroup_size(64)
fn write_limit(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let strand = strand_index(id, groups);
    if (strand >= uniforms.counts.x) {
        return;
    }
    let vertices = uniforms.counts.z;
    let base = strand * vertices;
    let p = vec3<f32>(f32(strand), 0.0, 0.0);
    for (var k = 0u; k < vertices; k++) {
        strand_vertices[base + k] = StrandVertex(p, f32(k), p, 0.5);
    }
    strand_records[strand] = StrandRecord(base, 0u, 1.0, 0.0);
}
