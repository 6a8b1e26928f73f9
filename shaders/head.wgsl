// The head under the hair and the background behind it (driven by
// src/gpu/renderer/head.rs, for the main renderer and, unshadowed, the
// WebGL2 fallback).

#import shared/camera.wgsl
#import shared/fullscreen.wgsl

// Keep in sync with `HeadVertex` in src/layout.rs.
struct HeadVertex {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    // Scalp weight under each of up to four hair meshes.
    @location(2) scalp: vec4<f32>,
    // 1 on a hair tie (drawn only with its own hair mesh's channel), 0 on the head.
    @location(8) tie: f32,
    // How much the head carries the vertex rather than the body.
    @location(9) head_share: f32,
}

// Keep in sync with `HeadInstance` in src/layout.rs: one character's bust.
struct HeadInstance {
    // The body's world transform.
    @location(3) model_x: vec4<f32>,
    @location(4) model_y: vec4<f32>,
    @location(5) model_z: vec4<f32>,
    @location(6) model_w: vec4<f32>,
    // Linear hair albedo; w: which scalp weight (0-3) its hair mesh uses.
    @location(7) hair: vec4<f32>,
    // The head's turn on the body: a unit quaternion about head_pivot,
    // which then moves by head_shift (rest frame).
    @location(10) head_turn: vec4<f32>,
    @location(11) head_pivot: vec4<f32>,
    @location(12) head_shift: vec4<f32>,
}

struct PlacedHead {
    world: vec3<f32>,
    normal: vec3<f32>,
    scalp: f32,
    tie: f32,
}

// `v` turned by the unit quaternion `q`.
fn quat_rotate(q: vec4<f32>, v: vec3<f32>) -> vec3<f32> {
    let t = 2.0 * cross(q.xyz, v);
    return v + q.w * t + cross(q.xyz, t);
}

fn place_head(in: HeadVertex, instance: HeadInstance) -> PlacedHead {
    // The vertex's share of the head's turn on the body (normalized
    // linear blend of the quaternions: the neck twists between the two
    // without shrinking), then the body's transform.
    let turn = normalize(mix(vec4<f32>(0.0, 0.0, 0.0, 1.0), instance.head_turn, in.head_share));
    let pivot = instance.head_pivot.xyz;
    let local = quat_rotate(turn, in.position - pivot) + pivot + instance.head_shift.xyz * in.head_share;
    let model = mat4x4<f32>(instance.model_x, instance.model_y, instance.model_z, instance.model_w);
    let world = (model * vec4<f32>(local, 1.0)).xyz;
    // Rotation and uniform scale only: the normal turns with the model.
    let normal = normalize((model * vec4<f32>(quat_rotate(turn, in.normal), 0.0)).xyz);
    let channel = u32(instance.hair.w + 0.5);
    let scalp = dot(in.scalp, select(vec4<f32>(0.0), vec4<f32>(1.0), vec4<u32>(0u, 1u, 2u, 3u) == vec4<u32>(channel)));
    return PlacedHead(world, normal, scalp, in.tie);
}

// Clip position of a head vertex, or one behind the near plane (so its
// triangles are clipped away) for a tie that belongs to another hair mesh.
fn head_clip(head: PlacedHead, view_proj: mat4x4<f32>) -> vec4<f32> {
    if (head.tie > 0.5 && head.scalp < 0.5) {
        return vec4<f32>(0.0, 0.0, -2.0, 1.0);
    }
    return view_proj * vec4<f32>(head.world, 1.0);
}

struct HeadVarying {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) scalp: f32,
    @location(3) @interpolate(flat) hair: vec3<f32>,
    @location(4) tie: f32,
}

@vertex
fn vs_head(in: HeadVertex, instance: HeadInstance) -> HeadVarying {
    let head = place_head(in, instance);
    return HeadVarying(head_clip(head, frame.view_proj), head.world, head.normal, head.scalp, instance.hair.rgb, head.tie);
}

@vertex
fn vs_head_light(in: HeadVertex, instance: HeadInstance) -> HeadVarying {
    let head = place_head(in, instance);
    return HeadVarying(head_clip(head, frame.light_view_proj), head.world, head.normal, head.scalp, instance.hair.rgb, head.tie);
}

// How far past the terminator (in n·l) the skin's wrapped diffuse reaches.
const SKIN_WRAP: f32 = 0.3;

// A hair tie's linear albedo: a near-black fabric elastic.
const TIE_ALBEDO: vec3<f32> = vec3<f32>(0.018, 0.016, 0.016);

@fragment
fn fs_head(in: HeadVarying) -> @location(0) vec4<f32> {
    let n = normalize(in.normal);
    // Turned away from the key light past where the skin's wrapped
    // diffuse and its scattering end, the point takes none of the key's
    // light, shadowed or not: the shadow maps need not be read (about a
    // quarter of a bust's pixels, and most of its fragment's cost).
    if (dot(n, frame.light_dir) <= key_light_reach()) {
        return shade_head(in, 0.0);
    }
    return shade_head(in, light_transmittance(in.world + n * 0.12, 0.002));
}

// The least n·l at which the key light still adds to the head's colour:
// -WRAP in the studio (the wrapped diffuse), 0 under the sun-sky rig.
fn key_light_reach() -> f32 {
    return select(0.0, -SKIN_WRAP, frame.lighting == LIGHTING_STUDIO);
}

// The head without shadow maps (the WebGL2 fallback draws none): lit
// wherever it faces the light.
@fragment
fn fs_head_unshadowed(in: HeadVarying) -> @location(0) vec4<f32> {
    return shade_head(in, 1.0);
}

// The head's albedo in the studio: skin, or under the roots the scalp in a
// darkened hair colour, or a tie's.
fn head_albedo(in: HeadVarying) -> vec3<f32> {
    return mix(mix(frame.skin_color, in.hair * 0.7, in.scalp), TIE_ALBEDO, in.tie);
}

// The head's colour, `shadow` the key light's transmittance to the point.
fn shade_head(in: HeadVarying, shadow: f32) -> vec4<f32> {
    if (frame.lighting != LIGHTING_STUDIO) {
        return finish_colour(sun_sky_head(in, shadow));
    }
    let n = normalize(in.normal);
    let v = normalize(frame.eye - in.world);
    let l = frame.light_dir;
    let n_dot_l = dot(n, l);
    // A tie is a dark, slightly glossy elastic: no light under its surface.
    let skin = 1.0 - in.tie;
    // Wrapped diffuse with a reddish terminator: a cheap stand-in for skin's
    // subsurface scattering.
    let wrap = max((n_dot_l + SKIN_WRAP) / (1.0 + SKIN_WRAP), 0.0);
    let scatter = vec3<f32>(1.0, 0.55, 0.4) * max(wrap - max(n_dot_l, 0.0), 0.0) * 0.5 * skin;
    let h = normalize(l + v);
    // A broad sheen: skin is rough, and a tight highlight on the face's
    // small features would flicker under a moving camera.
    let specular = mix(pow(max(dot(n, h), 0.0), 14.0) * 0.05, pow(max(dot(n, h), 0.0), 24.0) * 0.12, in.tie);
    let albedo = head_albedo(in);
    // Light scattered under the skin reaches a little way into shadows,
    // reddened; a dim fill from the other side keeps shadowed features
    // (the nose's shadow above the lip) from reading as holes.
    let bleed = vec3<f32>(1.0, 0.45, 0.3) * (sqrt(shadow) - shadow) * max(wrap, 0.0) * 0.35 * skin;
    let fill_dir = normalize(vec3<f32>(-l.x, 0.2, max(l.z, 0.3)));
    let fill = 0.22 * max((dot(n, fill_dir) + 0.5) / 1.5, 0.0);
    let colour = frame.light_intensity * (shadow * (albedo * (max(n_dot_l, 0.0) + scatter) + vec3<f32>(specular))
            + albedo * (bleed + fill))
        + environment_radiance(n) * albedo * 0.8;
    return finish_colour(colour);
}

// Under the sun-sky rig the head is what a path tracer is given: a
// Lambertian surface of the skin's (or the tie's) albedo, lit by the
// shadowed sun and the sky, the sky dimmed under the hair (its occlusion,
// which a path tracer finds itself). The scalp is skin here, as in the
// path tracer: where 20 000 strands leave it open (a parting, a thin
// crown) it shows, as it does in Cycles. The studio paints it in a
// darkened hair colour (`head_albedo`), which keeps a head looking full
// where LOD thins the strands.
fn sun_sky_head(in: HeadVarying, shadow: f32) -> vec3<f32> {
    let n = normalize(in.normal);
    let albedo = mix(frame.skin_color, TIE_ALBEDO, in.tie);
    let sky = environment_radiance(n) * mix(1.0, 0.3, in.scalp);
    return albedo * (frame.light_intensity * shadow * max(dot(n, frame.light_dir), 0.0) + sky);
}

struct BackgroundVarying {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
}

@vertex
fn vs_background(@builtin(vertex_index) index: u32) -> BackgroundVarying {
    return BackgroundVarying(fullscreen_clip(index, 1.0), fullscreen_uv(index));
}

// A dark, slightly warm studio backdrop with a soft light behind the head;
// under the sun-sky rig, the sky.
@fragment
fn fs_background(in: BackgroundVarying) -> @location(0) vec4<f32> {
    if (frame.lighting != LIGHTING_STUDIO) {
        return finish_colour(frame.sky_radiance);
    }
    let centre = in.uv - vec2<f32>(0.5, 0.6);
    let glow = exp(-dot(centre, centre) * 4.0);
    let base = mix(vec3<f32>(0.020, 0.020, 0.024), vec3<f32>(0.060, 0.064, 0.075), in.uv.y);
    return finish_colour(base + vec3<f32>(0.10, 0.095, 0.09) * glow);
}
