// The lighting rig on a fibre (src/lighting.rs has the contract in
// physical terms): the sun, the studio's rim, the environment.

#import shared/camera.wgsl
#import shading/fibre.wgsl

// The studio rim's irradiance over π (a white card facing it: 0.5). Keep
// in sync with STUDIO_RIM_RADIANCE in src/lighting.rs.
const STUDIO_RIM_RADIANCE: f32 = 0.5;

// Radiance from a fibre at a point the sun reaches through the hair's
// optical depth `sun_depth` and the head's visibility `sun_visible`;
// `n` the ribbon's normal.
fn rig_on_fibre(fibre: Fibre, t: vec3<f32>, v: vec3<f32>, n: vec3<f32>, sun_depth: f32, sun_visible: f32, specular: f32) -> vec3<f32> {
    let l = frame.light_dir;
    let albedo = volume_albedo(fibre.sigma_a);
    var colour = 3.14159265 * frame.light_intensity * sun_visible * physical(fibre, t, v, l, sun_depth, specular, albedo);
    if (frame.lighting != LIGHTING_SUN_SKY) {
        // From behind and above the key: what makes hair glow at the
        // silhouette against a studio backdrop.
        let rim = normalize(vec3<f32>(-l.x, 0.35, -l.z));
        colour += 3.14159265 * STUDIO_RIM_RADIANCE * physical(fibre, t, v, rim, 0.0, specular, albedo);
    }
    let sky_visible = 0.3 + 0.5 * exp(-sun_depth);
    return colour + environment_radiance(n) * albedo * sky_visible;
}
