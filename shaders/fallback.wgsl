// The WebGL2 fallback's hair (src/gpu/renderer/fallback.rs): WebGL2 has no
// compute shaders and no storage buffers in vertex shaders, so strands are
// generated on the CPU and drawn from vertex buffers. Each instance is one
// segment: the point buffer is bound twice, the second binding one point
// further on, so instance i reads points i and i + 1 and expands them into
// a camera-facing quad (a triangle strip of 4 vertices). The instance that
// spans two strands (w falls from the tip to the next root) is dropped.
//
// The ribbon is the main renderer's (shared/ribbon.wgsl), and so is the
// shading: the physical fibre model of shading/fibre.wgsl with the key
// and back lights and ambient, as strands.wgsl, or Kajiya-Kay
// (shading/kajiya_kay.wgsl, the fallback's simpler look), but without
// shadow maps: the hair's own shadow is approximated by an optical depth
// that grows toward the roots. Transparency is weighted blended OIT with both sums
// additive (WebGL2 cannot blend its two targets differently): the second
// target sums -ln(1 - alpha), whose exponential is the product of
// (1 - alpha) that the WebGPU path multiplies out.

#import shared/math.wgsl
#import shared/camera.wgsl
#import shared/fullscreen.wgsl
#import shared/ribbon.wgsl
#import shading/fibre.wgsl
#import shading/rig.wgsl
#import shading/kajiya_kay.wgsl

// Keep in sync with `FallbackStrands` in src/gpu/renderer/fallback.rs.
struct FallbackStrands {
    sigma_a: vec3<f32>,
    root_width: f32,
    specular: f32,
    variation: f32,
    roughness: f32,
    cuticle_tilt: f32,
    shading_model: u32,
    roughness_variation: f32,
    hair_shell_radius: f32, // cm, 0: none
    cuticle_tilt_variation: f32,
    head: vec3<f32>,        // world cm
    _pad2: u32,
}

@group(1) @binding(0) var<uniform> strands: FallbackStrands;

struct SegmentIn {
    @location(0) start: vec4<f32>,          // position, w
    @location(1) start_tangent: vec4<f32>,  // tangent, shade (snorm8x4)
    @location(2) end: vec4<f32>,
    @location(3) end_tangent: vec4<f32>,
}

struct FallbackVarying {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) tangent: vec3<f32>,
    @location(2) w: f32,
    @location(3) shade: f32,
    @location(4) across: f32,
    @location(5) coverage: f32,
}

@vertex
fn vs_fallback_hair(@builtin(vertex_index) vertex_index: u32, segment: SegmentIn) -> FallbackVarying {
    var out: FallbackVarying;
    if (segment.end.w <= segment.start.w) {
        // Between two strands: outside the clip volume, so nothing is drawn.
        out.clip = vec4<f32>(2.0, 2.0, 2.0, 1.0);
        return out;
    }
    let at_end = (vertex_index & 2u) != 0u;
    let side = f32(vertex_index & 1u) * 2.0 - 1.0;
    let point = select(segment.start, segment.end, at_end);
    let packed = select(segment.start_tangent, segment.end_tangent, at_end);
    let tangent = normalize_or(packed.xyz, normalize_or(segment.end.xyz - segment.start.xyz, vec3<f32>(0.0, -1.0, 0.0)));
    let view = view_from_eye(point.xyz, frame.pixel_size);
    let edge = ribbon_edge(point.xyz, tangent, segment.end.xyz - segment.start.xyz, segment.end.xyz - segment.start.xyz, point.w, side, view, strands.root_width, 1.0);
    out.clip = frame.view_proj * vec4<f32>(edge.world, 1.0);
    out.world = edge.world;
    out.tangent = tangent;
    out.w = point.w;
    out.shade = packed.w * 0.5 + 0.5;
    out.across = side;
    out.coverage = edge.coverage;
    return out;
}

struct FallbackFragment {
    @location(0) accumulation: vec4<f32>,
    @location(1) optical_depth: vec4<f32>,
}

// The fallback's Kajiya-Kay: the diffuse alone, one unshifted highlight.
const FALLBACK_KAJIYA_KAY: KajiyaKay = KajiyaKay(0.0, 0.0, 0.0, 60.0, 0.2, 0.0, 1.0, 0.0, false);

// Optical depth of the hair in front of a point toward the light, without
// a shadow map: hair near the roots lies under the rest of the head of hair.
fn self_shadow(w: f32) -> f32 {
    return mix(2.5, 0.4, smoothstep(0.0, 0.6, w));
}

@fragment
fn fs_fallback_hair(in: FallbackVarying) -> FallbackFragment {
    let t = normalize(in.tangent);
    let v = normalize(frame.eye - in.world);
    let l = frame.light_dir;
    let n = ribbon_normal(t, v, in.across);
    let sigma_a = strand_sigma_a(strands.sigma_a, in.shade, strands.variation, in.w);
    let roughness = strand_roughness(strands.roughness, in.shade, strands.roughness_variation);
    let tilt = strand_cuticle_tilt(strands.cuticle_tilt, in.shade, strands.cuticle_tilt_variation);
    let fibre = Fibre(sigma_a, roughness, tilt);
    let depth = self_shadow(in.w);
    var colour: vec3<f32>;
    if (strands.shading_model == 1u) {
        let albedo = colour_from_sigma_a(sigma_a);
        colour = frame.light_intensity * exp(-depth)
                * kajiya_kay(FALLBACK_KAJIYA_KAY, t, n, v, l, albedo, strands.specular, in.shade)
            + environment_radiance(n) * albedo * (0.3 + 0.5 * exp(-depth));
    } else {
        let offset = in.world - strands.head;
        colour = rig_on_fibre(fibre, t, v, n, vec2<f32>(depth, 1.0), rim_without_maps(offset, depth), strands.specular, offset);
    }
    let alpha = clamp(in.coverage, 0.0, 0.999);
    let weight = alpha * hair_blend_weight(in.world, strands.head, strands.hair_shell_radius);
    let mapped = finish_colour(colour).rgb;
    var out: FallbackFragment;
    out.accumulation = vec4<f32>(mapped * weight, weight);
    out.optical_depth = vec4<f32>(-log(1.0 - alpha), 0.0, 0.0, 0.0);
    return out;
}

// The composite: the hair's sums over the opaque image, which the output
// already holds (blended with src alpha = 1 - the product of (1 - alpha)).
@group(3) @binding(0) var accumulation: texture_2d<f32>;
@group(3) @binding(1) var optical_depth: texture_2d<f32>;

@vertex
fn vs_fallback_composite(@builtin(vertex_index) index: u32) -> @builtin(position) vec4<f32> {
    return fullscreen_clip(index, 0.0);
}

@fragment
fn fs_fallback_composite(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    let texel = vec2<i32>(position.xy);
    let sum = textureLoad(accumulation, texel, 0);
    let covered = 1.0 - exp(-textureLoad(optical_depth, texel, 0).r);
    if (sum.a <= 1e-7 || covered <= 0.0) {
        discard;
    }
    return vec4<f32>(sum.rgb / sum.a, clamp(covered, 0.0, 1.0));
}
