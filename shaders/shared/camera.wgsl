// Per-frame uniforms and the lighting shared by the head and the hair:
// deep opacity map lookup, tone mapping. Keep `FrameUniforms` in sync with
// src/layout.rs (tests/shaders.rs checks it).

struct FrameUniforms {
    view_proj: mat4x4<f32>,
    light_view_proj: mat4x4<f32>,  // the key light's view (the rim's in the rim's light passes)
    rim_view_proj: mat4x4<f32>,    // the studio rim's view
    eye: vec3<f32>,                // camera position, cm
    encode_srgb: u32,              // 1: encode sRGB here (the target format does not)
    light_dir: vec3<f32>,          // toward the key light (unit)
    light_intensity: f32,
    skin_color: vec3<f32>,         // linear albedo
    nearest_hair_distance: f32,    // from the eye, cm: where the blend weights start
    opacity_layers: vec4<f32>,     // deep opacity layer ends, light-depth units past the first surface: the near four
    opacity_layers_far: vec4<f32>, // and the far four
    pixel_size: f32,               // a pixel's size at unit distance from the eye
    light_texel_size: f32,         // a shadow map texel, cm (the rim's in its light passes)
    tip_width_fraction: f32,       // a strand's tip width over its root width
    strand_opacity: f32,           // light a strand absorbs over a whole shadow texel
    min_pixel_width: f32,          // narrowest a ribbon is drawn, pixels
    oit_depth_scale: f32,          // cm over which the blend weights fall by e
    light_depth_range: f32,        // the light's far - near, cm
    view_transform: u32,           // 0 filmic (ACES), 1 standard (sRGB curve only)
    sky_radiance: vec3<f32>,       // the environment's radiance straight up
    lighting: u32,                 // 0 studio, 1 sun-sky, 2 furnace (src/lighting.rs)
    rim_dir: vec3<f32>,            // toward the studio rim (unit)
    light_layer: u32,              // the maps' layer the light passes draw: 0 the key, 1 the rim
    rim_texel_size: f32,           // a texel of the rim's maps, cm
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

@group(0) @binding(0) var<uniform> frame: FrameUniforms;
// Every light's maps are one layer of these arrays (src/gpu/renderer/shadows.rs).
@group(2) @binding(0) var opacity_map: texture_2d_array<f32>;
@group(2) @binding(1) var hair_depth: texture_depth_2d_array;
@group(2) @binding(2) var head_depth: texture_depth_2d_array;
@group(2) @binding(3) var opacity_map_far: texture_2d_array<f32>;

// The lights that cast shadows, by their layer of the maps.
const KEY_LIGHT: u32 = 0u;
const RIM_LIGHT: u32 = 1u;

// Position in `light`'s view: texture uv and depth (0 near, 1 far).
fn light_space(world: vec3<f32>, light: u32) -> vec3<f32> {
    var view_proj = frame.light_view_proj;
    if (light == RIM_LIGHT) {
        view_proj = frame.rim_view_proj;
    }
    let clip = view_proj * vec4<f32>(world, 1.0);
    let ndc = clip.xyz / clip.w;
    return vec3<f32>(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5, ndc.z);
}

// Deep opacity maps (Yuksel & Keyser 2008): the opacity accumulated between
// the first surface seen from the light and this point, interpolated between
// the eight layer ends, turned into transmittance.
fn opacity_at(p: vec3<f32>, texel: vec2<i32>, bias: f32, light: u32) -> f32 {
    let size = vec2<i32>(textureDimensions(hair_depth));
    let clamped = clamp(texel, vec2<i32>(0), size - 1);
    let first = textureLoad(hair_depth, clamped, light, 0);
    let depth = p.z - bias - first;
    // In front of the first hair the light meets (most skin): no hair
    // between, and no need to read the layers (what they would give: 0).
    if (depth <= 0.0) {
        return 0.0;
    }
    let near = frame.opacity_layers;
    let near_sums = textureLoad(opacity_map, clamped, light, 0);
    if (depth < near.w) {
        return layers_between(depth, 0.0, 0.0, near, near_sums);
    }
    // Past the near four: the far four, from the last near one.
    let far = frame.opacity_layers_far;
    let far_sums = textureLoad(opacity_map_far, clamped, light, 0);
    if (depth >= far.w) {
        return far_sums.w;
    }
    return layers_between(depth, near.w, near_sums.w, far, far_sums);
}

// The opacity at `depth` between four layer ends `ends` (their sums
// `sums`), linear from the end before them (`start`, its sum `start_sum`).
fn layers_between(depth: f32, start: f32, start_sum: f32, ends: vec4<f32>, sums: vec4<f32>) -> f32 {
    if (depth < ends.x) {
        return mix(start_sum, sums.x, (depth - start) / (ends.x - start));
    } else if (depth < ends.y) {
        return mix(sums.x, sums.y, (depth - ends.x) / (ends.y - ends.x));
    } else if (depth < ends.z) {
        return mix(sums.y, sums.z, (depth - ends.y) / (ends.z - ends.y));
    }
    return mix(sums.z, sums.w, (depth - ends.z) / (ends.w - ends.z));
}

// The key light's angular size as a penumbra's growth: a receiver d cm
// behind the edge of what shadows it sees a penumbra about d * this wide
// (a studio softbox some 8 degrees across).
const LIGHT_PENUMBRA_PER_CM: f32 = 0.14;
// How far (in shadow-map texels) the blocker search looks around a point.
const BLOCKER_SEARCH_TEXELS: f32 = 10.0;

fn head_depth_at(texel: vec2<f32>, light: u32) -> f32 {
    let size = vec2<i32>(textureDimensions(head_depth));
    return textureLoad(head_depth, clamp(vec2<i32>(texel), vec2<i32>(0), size - 1), light, 0);
}

// Fraction of the key light that the heads let reach `p`: percentage-closer
// soft shadows (Fernando 2005). A 3x3 blocker search finds how far behind
// the head `p` lies; the filter footprint then grows with that distance, so
// hair centimetres behind the head gets the wide, soft shadow edge of an
// area light while the face's own shadows (the nose on the lip) stay
// crisp, at least 1.5 texels (about 1 mm).
fn head_visibility(p: vec3<f32>, bias: f32, light: u32) -> f32 {
    let size = vec2<f32>(textureDimensions(head_depth));
    let centre = p.xy * size;
    var blocker_depth = 0.0;
    var blockers = 0.0;
    for (var dy = -1; dy <= 1; dy++) {
        for (var dx = -1; dx <= 1; dx++) {
            let depth = head_depth_at(centre + vec2<f32>(f32(dx), f32(dy)) * BLOCKER_SEARCH_TEXELS, light);
            if (p.z - bias > depth) {
                blocker_depth += depth;
                blockers += 1.0;
            }
        }
    }
    if (blockers == 0.0) {
        return 1.0;
    }
    let behind_cm = max(p.z - blocker_depth / blockers, 0.0) * frame.light_depth_range;
    let spacing = clamp(0.5 * behind_cm * LIGHT_PENUMBRA_PER_CM / frame.light_texel_size, 1.5, BLOCKER_SEARCH_TEXELS);
    var visible = 0.0;
    for (var dy = -1; dy <= 1; dy++) {
        for (var dx = -1; dx <= 1; dx++) {
            let depth = head_depth_at(centre + vec2<f32>(f32(dx), f32(dy)) * spacing, light);
            visible += select(0.0, 1.0, p.z - bias <= depth);
        }
    }
    return visible / 9.0;
}

// Light reaching `world` from the key light: the hair's transmittance from
// its optical depth, bilinearly filtered between the four nearest texels
// (each with its own first hair surface) so that its edges do not
// stair-step, times the head's visibility.
fn light_transmittance(world: vec3<f32>, bias: f32) -> f32 {
    let visible = light_visibility(world, bias, KEY_LIGHT);
    return exp(-visible.x) * visible.y;
}

// What `light` (KEY_LIGHT, RIM_LIGHT) meets on its way to `world`: x, the hair's optical
// depth, bilinear between the four nearest texels (filtering the depth,
// not the transmittance, lets one texel that sees hardly any hair in front
// lift the light less); y, the head's visibility.
fn light_visibility(world: vec3<f32>, bias: f32, light: u32) -> vec2<f32> {
    return vec2<f32>(hair_light_depth(world, bias, light), head_light(world, bias, light));
}

// Its two halves apart, for the hair, which reads the heads' at its
// strands' vertices (`vs_hair`): the hair's optical depth toward `light`
// at `world` (0 outside its maps)...
fn hair_light_depth(world: vec3<f32>, bias: f32, light: u32) -> f32 {
    let p = light_space(world, light);
    if (outside_light(p)) {
        return 0.0;
    }
    return hair_optical_depth(p, bias, light);
}

// ...and the heads' visibility (1 outside its maps).
fn head_light(world: vec3<f32>, bias: f32, light: u32) -> f32 {
    let p = light_space(world, light);
    if (outside_light(p)) {
        return 1.0;
    }
    return head_visibility(p, bias, light);
}

// Whether a point `p` in a light's space lies outside its maps (it is lit).
fn outside_light(p: vec3<f32>) -> bool {
    return any(p.xy < vec2<f32>(0.0)) || any(p.xy > vec2<f32>(1.0)) || p.z > 1.0;
}

// The hair's optical depth toward `light` at `p` in its space, bilinear
// between the four nearest texels.
fn hair_optical_depth(p: vec3<f32>, bias: f32, light: u32) -> f32 {
    let size = vec2<i32>(textureDimensions(hair_depth));
    let position = p.xy * vec2<f32>(size) - 0.5;
    let base = vec2<i32>(floor(position));
    let f = position - floor(position);
    var taps: array<f32, 4>;
    for (var i = 0; i < 4; i++) {
        taps[i] = opacity_at(p, base + vec2<i32>(i & 1, i >> 1u), bias, light);
    }
    return mix(mix(taps[0], taps[1], f.x), mix(taps[2], taps[3], f.x), f.y);
}

// What the studio rim meets on its way to `world`, as `light_visibility`
// says it at a fraction of the cost (it is read at the strands' vertices):
// the hair's depth, filtered wider than the key's, and the head from four
// taps a texel apart (about 2 mm; the key's PCSS blocker search is most of
// its cost).
//
// The hair's depth is taken at four points around `p`, the corners of a
// square four texels across, since the map's detail is finer than a pixel:
// one bilinear lookup made the afro shimmer 1.46x as much as its
// supersampled picture as the camera orbits (`hairmesh aa`; the limit is
// 1.4x), corners two texels across 1.51x once the coils' halos let the
// backdrop through as they should (the fold correction in `ribbon_edge`),
// four across 1.36x. Of the four depths, neither the least nor the mean is
// right alone: the least finds the gaps between locks and lets the rim
// through hair Cycles' rays do not cross (studio `clumped` 1.25x, straight
// 1.16x of Cycles, the rim 40-50% of their light; at the default view a
// mottled glow over the back of the head); the mean, where the rim grazes
// the hair, sees the nearer hair of the texels around a point on the
// surface and darkens the crown (straight 0.86x, wavy 0.80x). Half of
// each: studio luminance within 15% of Cycles on 6 looks of 9 (4 with the
// least), mean |ln ratio| 0.172 to 0.142, the afro's shimmer unchanged.
const RIM_DEPTH_MEAN_SHARE: f32 = 0.5;
fn rim_visibility(world: vec3<f32>, bias: f32) -> vec2<f32> {
    let p = light_space(world, RIM_LIGHT);
    if (outside_light(p)) {
        return vec2<f32>(0.0, 1.0);
    }
    let head_centre = p.xy * vec2<f32>(textureDimensions(head_depth));
    let hair_texel = 1.0 / vec2<f32>(textureDimensions(hair_depth));
    var visible = 0.0;
    var least = 1e9;
    var sum = 0.0;
    for (var i = 0; i < 4; i++) {
        let corner = vec2<f32>(f32(i & 1), f32(i >> 1u)) - 0.5;
        visible += select(0.0, 0.25, p.z - bias <= head_depth_at(head_centre + corner, RIM_LIGHT));
        let hair_at = vec3<f32>(p.xy + corner * 4.0 * hair_texel, p.z);
        let depth = hair_optical_depth(hair_at, bias, RIM_LIGHT);
        least = min(least, depth);
        sum += depth;
    }
    return vec2<f32>(mix(least, 0.25 * sum, RIM_DEPTH_MEAN_SHARE), visible);
}

// Opacity written by one fragment at light depth `z` into the eight
// layers (two targets of four): each channel accumulates everything in
// front of its layer end.
struct OpacityLayers {
    @location(0) near: vec4<f32>,
    @location(1) far: vec4<f32>,
}

fn opacity_layers_for(z: f32, texel: vec2<i32>, opacity: f32) -> OpacityLayers {
    let first = textureLoad(hair_depth, texel, frame.light_layer, 0);
    let depth = vec4<f32>(z - first);
    return OpacityLayers(
        select(vec4<f32>(0.0), vec4<f32>(opacity), depth < frame.opacity_layers),
        select(vec4<f32>(0.0), vec4<f32>(opacity), depth < frame.opacity_layers_far),
    );
}

// Weight of a fragment `distance` from the eye: falls by e every
// `frame.oit_depth_scale` cm behind the nearest hair can be, so that the outer hair
// dominates as it does in a sorted blend; hair more than ~7 depth scales
// back shares the smallest weight. Scaled so that what a fragment adds to
// the f16 sums stays a normal number: CPU drivers flush f16 subnormals to
// zero, which drops the faint contributions of deep hair from the colour
// sum more than from the weight sum and darkens the picture. The largest
// sums (hundreds of opaque layers at full weight) stay far below f16's
// 65504.
const OIT_WEIGHT_SCALE: f32 = 256.0;
fn oit_weight(distance: f32) -> f32 {
    return oit_weight_from(distance, frame.nearest_hair_distance, frame.oit_depth_scale);
}

// The same, falling by e every `scale` cm from `reference` (the eye's
// distance where this fragment's view ray meets the hair, as nearly as
// known).
fn oit_weight_from(distance: f32, reference: f32, scale: f32) -> f32 {
    return clamp(exp(-(distance - reference) / scale), 1e-3, 1.0) * OIT_WEIGHT_SCALE;
}

// How fast the weights fall behind the hair's shell (`oit_reference`), cm:
// gentler than behind the scene's nearest hair, since the shell is near
// every pixel's hair and a steep fall makes a pixel's blend follow
// whichever strands lie in front in it (measured: at 1.5 cm afro's
// anti-aliasing shimmered 1.53x and coily's 1.45x, over the 1.4x allowed).
// Larger shells fall more gently, in proportion past a 13 cm one (afro's
// halo is sparse and 25 cm deep: at 3 cm its shimmer was 1.46x, scaled
// 1.38x).
const SHELL_DEPTH_SCALE_CM: f32 = 3.0;
const SHELL_DEPTH_SCALE_RADIUS_CM: f32 = 13.0;
fn shell_depth_scale(radius: f32) -> f32 {
    return SHELL_DEPTH_SCALE_CM * max(radius / SHELL_DEPTH_SCALE_RADIUS_CM, 1.0);
}

// Where the view ray through `world` enters the sphere of `radius` about
// `centre` that holds a character's hair over its head: the distance from
// the eye at which that pixel's hair begins, smooth across the picture
// (unlike the pixel's own nearest strand, which changes with whichever
// strand crosses its centre). Where the ray misses the sphere, its point
// nearest the centre, which is where it grazes the sphere at the
// sphere's outline: a step there in the weights would be a ring that
// shimmers. Never nearer than the scene's nearest hair.
fn oit_reference(world: vec3<f32>, centre: vec3<f32>, radius: f32) -> f32 {
    let direction = normalize(world - frame.eye);
    let to_eye = frame.eye - centre;
    let b = dot(to_eye, direction);
    let c = dot(to_eye, to_eye) - radius * radius;
    let discriminant = max(b * b - c, 0.0);
    return max(-b - sqrt(discriminant), frame.nearest_hair_distance);
}

// A hair fragment's blend weight at `world`: falling behind the hair's
// shell over the character's head (`head`, `shell_radius`) where it has
// one, else behind the scene's nearest hair (a groom). Both hair
// renderers weigh their blend with it.
fn hair_blend_weight(world: vec3<f32>, head: vec3<f32>, shell_radius: f32) -> f32 {
    let eye_distance = distance(frame.eye, world);
    if (shell_radius > 0.0) {
        return oit_weight_from(eye_distance, oit_reference(world, head, shell_radius), shell_depth_scale(shell_radius));
    }
    return oit_weight(eye_distance);
}

// The environment's radiance toward `direction` (src/lighting.rs): the
// studio's sky gradient, cool above and warm below, or sun-sky's uniform
// white sky.
const STUDIO_SKY_DOWN: vec3<f32> = vec3<f32>(0.10, 0.09, 0.085);
fn environment_radiance(direction: vec3<f32>) -> vec3<f32> {
    if (frame.lighting != LIGHTING_STUDIO) {
        return frame.sky_radiance;
    }
    return mix(STUDIO_SKY_DOWN, frame.sky_radiance, direction.y * 0.5 + 0.5);
}

// 0 studio; sun-sky (1) and furnace (2) light only by a sun and a uniform sky.
const LIGHTING_STUDIO: u32 = 0u;
const VIEW_STANDARD: u32 = 1u;

// The view transform (src/lighting.rs): filmic is Narkowicz's fit of the
// ACES curve after an exposure of 1.1, standard the sRGB curve alone; then
// sRGB encoding when the target does not do it (the web canvas is
// Rgba8Unorm, native is sRGB).
fn finish_colour(linear: vec3<f32>) -> vec4<f32> {
    var mapped = clamp(linear, vec3<f32>(0.0), vec3<f32>(1.0));
    if (frame.view_transform != VIEW_STANDARD) {
        let x = linear * 1.1;
        mapped = clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), vec3<f32>(0.0), vec3<f32>(1.0));
    }
    if (frame.encode_srgb == 1u) {
        let low = mapped * 12.92;
        let high = 1.055 * pow(mapped, vec3<f32>(1.0 / 2.4)) - 0.055;
        return vec4<f32>(select(high, low, mapped <= vec3<f32>(0.0031308)), 1.0);
    }
    return vec4<f32>(mapped, 1.0);
}
