// Hair ribbons pulled straight from the generated strand buffer (no vertex
// buffer, no CPU copy; driven by src/gpu/renderer/strands.rs, its WebGL2
// twin is fallback.wgsl): instance = drawn strand, two vertices per strand
// point, drawn as a triangle strip facing the camera (or the light). One
// draw per level of detail: `draw` says which strands, with how many
// vertices; odd vertices morph toward their neighbours' midpoint as the
// bundle approaches the next coarser level (src/lod.rs).
//
// Shading: the physical fibre model of shading/fibre.wgsl (R, TT, TRT and
// multiple scattering, colour from absorption), lit by the key light
// and the studio's rim through their deep opacity maps, plus the
// environment; or Kajiya-Kay for comparison (shading/kajiya_kay.wgsl).
//
// Coverage: a strand is far thinner than a pixel, so its ribbon is drawn
// at least `frame.min_pixel_width` pixels wide and its fragments carry the real
// fraction they cover (`coverage`) as alpha (shared/ribbon.wgsl), blended
// without depending on draw order (weighted blended OIT, resolved by
// composite.wgsl).

#import shared/types.wgsl
#import shared/math.wgsl
#import shared/hash.wgsl
#import shared/camera.wgsl
#import shared/ribbon.wgsl
#import shading/fibre.wgsl
#import shading/rig.wgsl
#import shading/kajiya_kay.wgsl

// Keep in sync with `DrawUniform` in src/layout.rs.
struct DrawUniform {
    first_strand: u32,
    end_strand: u32,
    stride: u32,       // light passes: every stride-th strand
    segments: u32,
    vertex_step: u32,  // > 1 for the explicit baseline's coarser levels
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

@group(1) @binding(0) var<storage, read> strand_vertices: array<StrandVertex>;
@group(1) @binding(1) var<storage, read> strand_records: array<StrandRecord>;
@group(1) @binding(2) var<storage, read> characters: array<Character>;
@group(1) @binding(3) var<uniform> draw: DrawUniform;

struct HairVarying {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) tangent: vec3<f32>,
    @location(2) w: f32,
    @location(3) shade: f32,
    @location(4) across: f32,
    @location(5) coverage: f32,
    // The character's fibre (see `Character`), constant along a strand.
    @location(6) @interpolate(flat) sigma_a: vec3<f32>,
    @location(7) @interpolate(flat) specular: f32,
    @location(8) @interpolate(flat) variation: f32,
    @location(9) @interpolate(flat) roughness: f32,
    @location(10) @interpolate(flat) cuticle_tilt: f32,
    @location(11) @interpolate(flat) shading_model: u32,
    @location(12) @interpolate(flat) head: vec3<f32>,
    @location(13) @interpolate(flat) hair_shell_radius: f32,
    // What the studio rim meets on its way here (`rim_visibility`), looked
    // up at the vertices: the rim is soft fill light, and a lookup in every
    // fragment made lavapipe's frame with 10 000 strands 1.45 times as long.
    @location(14) rim: vec2<f32>,
    // The heads' shadow of the key light (`head_light`), at the vertices
    // too: the 18 taps of its soft shadow in every fragment were 18% of
    // lavapipe's camera passes (20 000 strands, 320x180).
    @location(15) head_light: f32,
}

fn stored_position(record: StrandRecord, k: u32) -> vec3<f32> {
    return strand_vertices[record.vertex_base + k * draw.vertex_step].position;
}

// Point k of a drawn strand, its odd points morphed toward the coarser level.
fn strand_point(record: StrandRecord, k: u32) -> StrandVertex {
    let step = draw.vertex_step;
    var v = strand_vertices[record.vertex_base + k * step];
    if (step > 1u) {
        // A stored strand drawn with fewer vertices: tangents from the drawn
        // neighbours, as the kernel computes them for a coarse strand (ends
        // reflected about their end segment), so both modes shade alike.
        let last = draw.segments;
        if (k > 0u && k < last) {
            v.tangent = normalize_or(stored_position(record, k + 1u) - stored_position(record, k - 1u), v.tangent);
        } else if (k == 0u) {
            let next = normalize_or(stored_position(record, 2u) - v.position, v.tangent);
            v.tangent = reflect_about(next, stored_position(record, 1u) - v.position);
        } else {
            let previous = normalize_or(v.position - stored_position(record, last - 2u), v.tangent);
            v.tangent = reflect_about(previous, v.position - stored_position(record, last - 1u));
        }
    }
    if ((k & 1u) == 1u && record.morph > 0.0) {
        let a = strand_vertices[record.vertex_base + (k - 1u) * step].position;
        let b = strand_vertices[record.vertex_base + (k + 1u) * step].position;
        v.position = mix(v.position, 0.5 * (a + b), record.morph);
        v.tangent = normalize_or(mix(v.tangent, normalize_or(b - a, v.tangent), record.morph), v.tangent);
    }
    return v;
}

// One ribbon vertex: a side (`vertex_index`'s parity) of point `v`, point
// k of the strand `record`. `perspective` faces the ribbon toward the eye
// (`pixel_scale` the size of a pixel at unit distance), otherwise toward
// `light_dir` (`pixel_scale` the world size of a shadow texel).
fn ribbon_vertex(vertex_index: u32, record: StrandRecord, v: StrandVertex, view_proj: mat4x4<f32>, perspective: bool, light_dir: vec3<f32>, pixel_scale: f32) -> HairVarying {
    let k = vertex_index / 2u;
    let side = f32(vertex_index & 1u) * 2.0 - 1.0;
    // Field by field, not the whole Character (its GenerateParams are 128 bytes).
    let c = record.character;
    var view = RibbonView(light_dir, pixel_scale);
    if (perspective) {
        view = view_from_eye(v.position, pixel_scale);
    }
    // The segment to the next drawn point (from the previous, at the tip),
    // for the joint's mitre.
    var segment: vec3<f32>;
    if (k < draw.segments) {
        segment = stored_position(record, k + 1u) - v.position;
    } else {
        segment = v.position - stored_position(record, k - 1u);
    }
    // And the one before it, for the fold (the same one at either end).
    var other_segment = segment;
    if (k > 0u && k < draw.segments) {
        other_segment = v.position - stored_position(record, k - 1u);
    }
    // A strand fading in under LOD (record.width < 1) fades its minimum width too.
    let edge = ribbon_edge(v.position, v.tangent, segment, other_segment, v.w, side, view, characters[c].root_width * record.width, min(record.width, 1.0));
    var out: HairVarying;
    out.clip = view_proj * vec4<f32>(edge.world, 1.0);
    out.world = edge.world;
    out.tangent = v.tangent;
    out.w = v.w;
    out.shade = v.shade;
    out.across = side;
    out.coverage = edge.coverage;
    out.sigma_a = characters[c].sigma_a;
    out.specular = characters[c].specular;
    out.variation = characters[c].color_variation;
    out.roughness = strand_roughness(characters[c].roughness, v.shade, characters[c].roughness_variation);
    out.cuticle_tilt = strand_cuticle_tilt(characters[c].cuticle_tilt, v.shade, characters[c].cuticle_tilt_variation);
    out.shading_model = characters[c].shading_model;
    out.head = vec3<f32>(characters[c].head_x, characters[c].head_y, characters[c].head_z);
    out.hair_shell_radius = characters[c].hair_shell_radius;
    out.rim = vec2<f32>(0.0, 1.0);
    out.head_light = 1.0;
    return out;
}

// How far past the first hair the rim meets a point must lie to be
// shadowed, in the rim's texels: a texel's first hair is the nearest over
// all of it, so where the rim grazes the hair (it does over the crown)
// fibres at the surface a texel along lie that much deeper. Measured on the
// rim alone against Cycles' (straight, studio, three-quarter), with one
// lookup: 0.49 of its light at 0.1 cm, 0.81 at two texels; the afro 0.74
// and 0.79 (the old, unmapped rim: 0.86 and 2.7). With `rim_visibility`'s
// least of four lookups (before it took half their mean): 1.08 and 0.94.
const RIM_BIAS_TEXELS: f32 = 2.0;
// How far past the first hair (in the key light's depth units) a fragment
// must lie to be shadowed.
const KEY_LIGHT_BIAS: f32 = 0.0015;

@vertex
fn vs_hair(@builtin(vertex_index) vertex_index: u32, @builtin(instance_index) instance: u32) -> HairVarying {
    let record = strand_records[draw.first_strand + instance];
    let point = strand_point(record, vertex_index / 2u);
    var out = ribbon_vertex(vertex_index, record, point, frame.view_proj, true, vec3<f32>(0.0), frame.pixel_size);
    out.head_light = head_light(point.position, KEY_LIGHT_BIAS, KEY_LIGHT);
    if (frame.lighting == LIGHTING_STUDIO) {
        // At the strand's centre line, not the ribbon's edge: the edge
        // moves with the camera, and the rim's light must not.
        out.rim = rim_visibility(point.position, RIM_BIAS_TEXELS * frame.rim_texel_size / frame.light_depth_range);
    }
    return out;
}

// The light passes draw every `draw.stride`-th strand of the level (instance
// i is strand i * stride), each standing for the strands it skips: strands
// of a face are an evenly spread low-discrepancy sequence, so a strided
// subset is too. Its ribbon is at least `stride` texels wide (its
// coverage as much less), spreading its opacity over about where the
// strands it stands for lie: a strided map drawn one texel wide is
// speckled at texel scale, which the camera reads at sub-pixel positions,
// and made afro's `hairmesh aa` shimmer 1.47x (with the fold correction of
// `ribbon_edge`); drawn `stride` wide, 1.36x.
@vertex
fn vs_hair_light(@builtin(vertex_index) vertex_index: u32, @builtin(instance_index) instance: u32) -> HairVarying {
    let record = strand_records[min(draw.first_strand + instance * draw.stride, draw.end_strand - 1u)];
    let point = strand_point(record, vertex_index / 2u);
    return ribbon_vertex(vertex_index, record, point, frame.light_view_proj, false, frame.light_dir, frame.light_texel_size * f32(draw.stride));
}

@fragment
fn fs_hair_opacity(in: HairVarying) -> OpacityLayers {
    let opacity = frame.strand_opacity * in.coverage * f32(draw.stride);
    return opacity_layers_for(in.clip.z, vec2<i32>(in.clip.xy), opacity);
}

// The model before the physical one, kept for comparison
// (`shading.model = "kajiya_kay"`): diffuse leaning toward the ribbon's
// normal, Scheuermann's two shifted highlights, each jittered per strand.
const HAIR_KAJIYA_KAY: KajiyaKay = KajiyaKay(0.4, 0.1, -0.08, 90.0, 0.22, 0.12, 18.0, 1.2, true);

// Per-fragment outputs of weighted blended order-independent transparency
// (McGuire and Bavoil 2013): premultiplied colour and coverage weighted by
// depth into one target, the product of (1 - coverage) into the other.
struct HairFragment {
    @location(0) accumulation: vec4<f32>,
    @location(1) revealage: vec4<f32>,
}

// Lobe width added per radian of tangent change across a pixel, and the
// roughest it may make a fibre. 0.3 since R took the half angle's Fresnel
// (web/docs/renderer.html): at 0.25 afro's shimmer was 1.407x, over the
// 1.4x bound; 1.39x at 0.3.
const SPECULAR_AA: f32 = 0.3;
const SPECULAR_AA_MAX_ROUGHNESS: f32 = 0.55;

@fragment
fn fs_hair(in: HairVarying) -> HairFragment {
    let t = normalize(in.tangent);
    let v = normalize(frame.eye - in.world);
    let l = frame.light_dir;
    let n = ribbon_normal(t, v, in.across);
    let sigma_a = strand_sigma_a(in.sigma_a, in.shade, in.variation, in.w);
    // Specular anti-aliasing: where the fibre turns within a pixel (curls
    // and coils far away), one shading sample per pixel would catch the
    // highlight at a random point of the turn and flicker as the view
    // moves. Widen the longitudinal lobes by the tangent's change across
    // the pixel instead, as Toksvig's filtering does for normals; a
    // supersampled render averages the same spread of directions.
    let turn = length(fwidth(t));
    let beta = in.roughness * in.roughness;
    // Capped: much wider Gaussians than this lose energy to the ends of
    // the sin θ range (measured: coily 6.6% darker than its supersampled
    // reference without the cap).
    let widened = sqrt(sqrt(beta * beta + SPECULAR_AA * SPECULAR_AA * turn * turn));
    let roughness = min(widened, max(in.roughness, SPECULAR_AA_MAX_ROUGHNESS));
    let fibre = Fibre(sigma_a, roughness, in.cuticle_tilt);

    let visible = vec2<f32>(hair_light_depth(in.world, KEY_LIGHT_BIAS, KEY_LIGHT), in.head_light);
    // light_intensity is the radiance of a white Lambertian surface facing the
    // light (the head's convention), E/π; the fibre lobes take irradiance E.
    var colour: vec3<f32>;
    if (in.shading_model == 1u) {
        let albedo = colour_from_sigma_a(sigma_a);
        let ambient = environment_radiance(n) * albedo * (0.3 + 0.5 * exp(-visible.x));
        let root_shade = mix(0.55, 1.0, smoothstep(0.0, 0.35, in.w));
        let kk_albedo = albedo * root_shade * mix(1.0, 1.25, in.w * in.w);
        colour = frame.light_intensity * visible.y * exp(-visible.x)
                * kajiya_kay(HAIR_KAJIYA_KAY, t, n, v, l, kk_albedo, in.specular, in.shade)
            + ambient * root_shade;
    } else {
        colour = rig_on_fibre(fibre, t, v, n, visible, in.rim, in.specular, in.world - in.head);
    }
    let alpha = clamp(in.coverage, 0.0, 1.0);
    let weight = alpha * hair_blend_weight(in.world, in.head, in.hair_shell_radius);
    // Tone mapped per fragment, as the opaque surfaces are before the MSAA
    // resolve averages them: blending radiance first would put the average
    // of a pixel's strands through the curve's toe, darker than the
    // average of their pictures (a supersampled render's box filter).
    let mapped = finish_colour(colour).rgb;
    var out: HairFragment;
    out.accumulation = vec4<f32>(mapped * weight, weight);
    out.revealage = vec4<f32>(alpha);
    return out;
}
