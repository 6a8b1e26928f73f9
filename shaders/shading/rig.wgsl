// The lighting rig on a fibre (src/lighting.rs has the contract in
// physical terms): the sun, the studio's rim, the environment.

#import shared/camera.wgsl
#import shading/fibre.wgsl

// The studio rim's irradiance over π (a white card facing it: 0.5). Keep
// in sync with STUDIO_RIM_RADIANCE in src/lighting.rs.
const STUDIO_RIM_RADIANCE: f32 = 0.5;

// The share of the sky a point of hair sees: what is left open over the
// hair's own depth toward the sun (Cycles' furnace: 0.72 of the sky for
// the long looks, 0.56 for a curly bob); and the share of the R lobe's
// reflection of a uniform sky (`environment_reflection`, from every
// direction) that a fibre in a head of hair gathers (fitted to Cycles'
// furnace on the long looks: 0.028 of the sky across the view, up to
// 2.4x that where the view runs along the fibre).
const SKY_VISIBLE_OPEN: f32 = 0.6;
const SKY_VISIBLE_DEPTH: f32 = 0.4;
const ENVIRONMENT_SPECULAR: f32 = 0.39;
// The light the skin sends back into the hair: the part of a fibre's
// sphere the head and the torso take from the sky is skin, lit by about
// half the sky (the rest of its own view is the hair and the bust).
// Cycles' hair of no pigment under the furnace is reddish from it,
// (0.76, 0.63, 0.58), where ours without it was neutral.
const SKIN_SKY_SHARE: f32 = 0.5;

// The share of the sky an ellipsoid (`centre`, semi-axes `axes`) leaves
// open to a point `offset`: the solid angle of a sphere seen from outside,
// in the space where the ellipsoid is the unit sphere; half the sky on its
// surface.
fn sky_past_ellipsoid(offset: vec3<f32>, centre: vec3<f32>, axes: vec3<f32>) -> f32 {
    let p = (offset - centre) / axes;
    let d2 = max(dot(p, p), 1.0);
    return 0.5 + 0.5 * sqrt(1.0 - 1.0 / d2);
}

// The skull's ellipsoid about the head's origin, its horizontal axes
// averaged so that it needs no turn.
const HEAD_AXES: vec3<f32> = vec3<f32>(8.7, 11.4, 8.7);

// The ellipsoid around the bust's shoulders and chest (src/head.rs: the
// shoulders' tips 19.6 cm out, their top 20 cm under the ears, the chest
// 19 cm deep, the cut at -42), from the head's origin, taken unturned:
// hair lying on the shoulders sees half the sky, as it does in a path
// tracer.
const TORSO_CENTRE: vec3<f32> = vec3<f32>(0.0, -32.0, -3.4);
const TORSO_AXES: vec3<f32> = vec3<f32>(19.0, 11.0, 9.6);

// 1 where a ray from `offset` toward `direction` passes clear of the
// skull's ellipsoid, 0 where it goes through its middle, soft in between
// (a light of some size).
fn head_clear_toward(offset: vec3<f32>, direction: vec3<f32>) -> f32 {
    let p = offset / HEAD_AXES;
    let d = normalize(direction / HEAD_AXES);
    let along = max(-dot(p, d), 0.0);
    let closest = length(p + d * along);
    return smoothstep(0.8, 1.05, closest);
}

// What the hair leaves open of the sky at a point the sun reaches through
// the hair's optical depth `sun_depth`.
fn hair_open_to_sky(sun_depth: f32) -> f32 {
    return SKY_VISIBLE_OPEN + SKY_VISIBLE_DEPTH * exp(-sun_depth);
}

// What the studio rim meets on its way to a point where no map of its own
// says (the WebGL2 fallback): no hair's depth, the skull's ellipsoid for
// the head and the sky's share for the hair. Shaped as `light_visibility`.
fn rim_without_maps(offset: vec3<f32>, sun_depth: f32) -> vec2<f32> {
    return vec2<f32>(0.0, head_clear_toward(offset, frame.rim_dir) * hair_open_to_sky(sun_depth));
}

// Radiance from a fibre; `sun` and `rim` what each light meets on its way
// to the point (x the hair's optical depth, y the head's visibility:
// `light_visibility`); `n` the ribbon's normal, `offset` the point from
// its head's origin.
fn rig_on_fibre(fibre: Fibre, t: vec3<f32>, v: vec3<f32>, n: vec3<f32>, sun: vec2<f32>, rim: vec2<f32>, specular: f32, offset: vec3<f32>) -> vec3<f32> {
    let l = frame.light_dir;
    let albedo = volume_albedo(fibre.sigma_a);
    var colour = 3.14159265 * frame.light_intensity * physical(fibre, t, v, l, sun.x, sun.y, specular, albedo);
    let hair_open = hair_open_to_sky(sun.x);
    if (frame.lighting == LIGHTING_STUDIO) {
        // From behind and above the key: what makes hair glow at the
        // silhouette against a studio backdrop. Shadowed by the head and
        // the hair as the key is, through maps of its own.
        colour += 3.14159265 * STUDIO_RIM_RADIANCE * physical(fibre, t, v, frame.rim_dir, rim.x, rim.y, specular, albedo);
    }
    // The environment: the volume's multiply scattered light and the
    // cuticle's white reflection, through the share of the sky the head,
    // the torso and the hair leave open; and the skin's light from the
    // share they take, scattered by the volume too.
    let head_share = sky_past_ellipsoid(offset, vec3<f32>(0.0), HEAD_AXES);
    let torso_share = sky_past_ellipsoid(offset, TORSO_CENTRE, TORSO_AXES);
    let sky_visible = head_share * torso_share * hair_open;
    let bust_seen = min((1.0 - head_share) + (1.0 - torso_share), 1.0);
    let sky = environment_radiance(n);
    let skin_back = frame.skin_color * sky * SKIN_SKY_SHARE * bust_seen * hair_open;
    let sheen = ENVIRONMENT_SPECULAR * specular * environment_reflection(fibre.roughness, fibre.cuticle_tilt, t, v);
    return colour + sky * (albedo + vec3<f32>(sheen)) * sky_visible + albedo * skin_back;
}
