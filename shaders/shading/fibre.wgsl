// Physically based fibre shading. Twin of src/shading.rs: the same function
// names, constants and order of operations; the derivation and the papers
// are in that module's docs, and tests/shading.rs checks its energy bounds.
//
//   M    d'Eon et al. 2011 (pbrt-v3, Cycles' Chiang model): the
//        longitudinal lobe of variance v = β² (β/2 for TT, 2β for TRT)
//        about the tilted mirror direction, exact where the fibre runs
//        toward the light or the viewer; Karis's Gaussian in sin θ widened
//        there by 1/cos θ and sent TT toward the camera 10-100x as strongly
//        as Cycles does (src/shading.rs, `longitudinal`)
//   R    Marschner 2003 / Karis 2016: M about θi = -(θo + 2α),
//        N = cos(φ/2) / 4, A = F(η, cos(½ angle(ωi, ωo))): the Fresnel of
//        the one offset that mirrors ωi to ωo (within 10% of Chiang 2016's
//        R averaged over the offset h); F is the exact dielectric one
//   TT   Karis 2016: M about θo - α, N = exp(-3.65 cos φ - 3.98),
//        A = (1 - F)² exp(-σa 2 cos γt / cos θt)   (Beer along the refracted
//        ray, sin θt = sin θd / η: pbrt-v4 / Chiang 2016; Karis has cos θd)
//   TRT  Karis 2016: M about θo - 3α, N = exp(17 cos φ - 16.78),
//        A = (1 - F)² F exp(-σa 3.2 / cos θt), F at h = √3/2
//   multiple scattering: forward-scattered light goes on through the deep
//        opacity map's optical depth (after dual scattering, Zinke 2008),
//        scattered by Karis's wrapped diffuse (normalised) with the volume
//        albedo Cycles renders, exp(-3.69 σa^0.665) (a pre-integrated
//        table's role, as in Unreal and HDRP, measured from the path tracer)

const ETA: f32 = 1.55;
// Keep in sync with src/shading.rs.
const MULTIPLE_SCATTERING_NORM: f32 = 0.31830988; // 1/π
const COLOUR_FIT_DENOMINATOR: f32 = 5.887853; // D(βn = 0.3), Chiang 2016 eq. 9

struct Fibre {
    sigma_a: vec3<f32>,
    roughness: f32,
    cuticle_tilt: f32,
}

struct Lobes {
    r: vec3<f32>,
    tt: vec3<f32>,
    trt: vec3<f32>,
}

// e^-x I0(x), I0 the modified Bessel function of the first kind, within
// 0.08% (src/shading.rs): scaled, it stays finite for the narrow lobes'
// arguments of hundreds.
fn scaled_bessel_i0(x: f32) -> f32 {
    if (x < 6.0) {
        return (1.0 + x * (0.193623 + x * 0.151538)) / (1.0 + x * (1.183448 + x * (0.637127 + x * 0.068066)));
    }
    let r = 1.0 / x;
    return (1.0 + r * (0.125 + r * 0.0703125)) * inverseSqrt(6.2831853 * x);
}

// d'Eon's longitudinal lobe of variance `v` for light at longitudinal angle
// θi seen at θo (already turned by the cuticle's tilt), by their cosines
// and sines, peaking where θi = -θo (src/shading.rs, `longitudinal`).
fn longitudinal(cos_i: f32, sin_i: f32, cos_o: f32, sin_o: f32, v: f32) -> f32 {
    let cos_product = cos_i * abs(cos_o);
    let a = cos_product / v;
    let exponent = (cos_product - sin_i * sin_o - 1.0) / v;
    // 2 sinh(1/v) e^(-1/v) = 1 - e^(-2/v): 1 within 2e-9 for v up to 0.1.
    var norm = v;
    if (v > 0.1) {
        norm = v * (1.0 - exp(-2.0 / v));
    }
    return exp(exponent) * scaled_bessel_i0(a) / norm;
}

// The unpolarised Fresnel reflectance of keratin, exactly (Schlick's is
// 10-23% low between 40° and 65° for this index).
fn fresnel(cos_theta: f32) -> f32 {
    let cos_i = clamp(cos_theta, 0.0, 1.0);
    let sin_t2 = (1.0 - cos_i * cos_i) / (ETA * ETA);
    let cos_t = sqrt(max(1.0 - sin_t2, 0.0));
    let s = (cos_i - ETA * cos_t) / (cos_i + ETA * cos_t);
    let p = (ETA * cos_i - cos_t) / (ETA * cos_i + cos_t);
    return 0.5 * (s * s + p * p);
}

// The albedo of a head of hair of absorption sigma_a as Cycles renders it
// (src/shading.rs, `volume_albedo`).
const VOLUME_ALBEDO_SCALE: f32 = 3.69;
const VOLUME_ALBEDO_POWER: f32 = 0.665;
fn volume_albedo(sigma_a: vec3<f32>) -> vec3<f32> {
    return exp(-pow(max(sigma_a, vec3<f32>(0.0)), vec3<f32>(VOLUME_ALBEDO_POWER)) * VOLUME_ALBEDO_SCALE);
}

// Fresnel reflectance averaged across the fibre's width (src/shading.rs).
fn fresnel_across_fibre(cos_theta: f32) -> f32 {
    return 0.0845 + 0.747 * pow(clamp(1.0 - cos_theta, 0.0, 1.0), 3.08);
}

fn colour_from_sigma_a(sigma_a: vec3<f32>) -> vec3<f32> {
    return exp(-sqrt(max(sigma_a, vec3<f32>(0.0))) * COLOUR_FIT_DENOMINATOR);
}

fn fibre_lobes(fibre: Fibre, tangent: vec3<f32>, to_light: vec3<f32>, to_viewer: vec3<f32>) -> Lobes {
    let axis = -tangent;
    let sin_i = clamp(dot(axis, to_light), -1.0, 1.0);
    let sin_o = clamp(dot(axis, to_viewer), -1.0, 1.0);
    let cos_theta_d = cos(0.5 * abs(asin(sin_o) - asin(sin_i)));
    let light_perp = to_light - axis * sin_i;
    let viewer_perp = to_viewer - axis * sin_o;
    let cos_phi = dot(light_perp, viewer_perp)
        / sqrt(max(dot(light_perp, light_perp) * dot(viewer_perp, viewer_perp), 1e-20));
    let cos_half_phi = sqrt(clamp(0.5 + 0.5 * cos_phi, 0.0, 1.0));
    let eta_prime = 1.19 / cos_theta_d + 0.36 * cos_theta_d;
    // The refracted ray's longitudinal angle inside the fibre (Snell's law
    // on θd): what lengthens its path through the pigment.
    let sin_theta_t = sqrt(max(1.0 - cos_theta_d * cos_theta_d, 0.0)) / ETA;
    let cos_theta_t = sqrt(max(1.0 - sin_theta_t * sin_theta_t, 0.0));
    let alpha = fibre.cuticle_tilt;
    let beta_r = max(fibre.roughness * fibre.roughness, 1e-3);
    let v_r = beta_r * beta_r;
    let cos_i = sqrt(max(1.0 - sin_i * sin_i, 0.0));
    let cos_o = sqrt(max(1.0 - sin_o * sin_o, 0.0));
    // θo turned by the tilt's multiples, by the angle sum: the tilt is a
    // few degrees, so its sine and cosine by their series, its double and
    // triple by the multiple-angle formulas (src/shading.rs the same).
    let alpha2 = alpha * alpha;
    let sin_a = alpha * (1.0 - alpha2 / 6.0);
    let cos_a = 1.0 - alpha2 * (0.5 - alpha2 / 24.0);
    let sin_2a = 2.0 * sin_a * cos_a;
    let cos_2a = cos_a * cos_a - sin_a * sin_a;
    let sin_3a = sin_a * (3.0 - 4.0 * sin_a * sin_a);
    let cos_3a = cos_a * (4.0 * cos_a * cos_a - 3.0);

    var out: Lobes;
    let m_r = longitudinal(cos_i, sin_i, cos_o * cos_2a - sin_o * sin_2a, sin_o * cos_2a + cos_o * sin_2a, v_r);
    let n_r = 0.25 * cos_half_phi;
    let a_r = fresnel(sqrt(clamp(0.5 + 0.5 * dot(to_light, to_viewer), 0.0, 1.0)));
    out.r = vec3<f32>(m_r * n_r * a_r);

    let m_tt = longitudinal(cos_i, sin_i, cos_o * cos_a + sin_o * sin_a, sin_o * cos_a - cos_o * sin_a, 0.25 * v_r);
    let a = 1.0 / eta_prime;
    let h = cos_half_phi * (1.0 + a * (0.6 - 0.8 * cos_phi));
    let f_tt = fresnel(cos_theta_d * sqrt(clamp(1.0 - h * h, 0.0, 1.0)));
    let chord = 2.0 * sqrt(clamp(1.0 - h * h * a * a, 0.0, 1.0)) / cos_theta_t;
    let t_tt = exp(-fibre.sigma_a * chord);
    let n_tt = exp(-3.65 * cos_phi - 3.98);
    // What R takes across the fibre's width does not enter it.
    let entering = 1.0 - fresnel_across_fibre(cos_theta_d);
    out.tt = t_tt * (m_tt * n_tt * entering * (1.0 - f_tt));

    let m_trt = longitudinal(cos_i, sin_i, cos_o * cos_3a + sin_o * sin_3a, sin_o * cos_3a - cos_o * sin_3a, 4.0 * v_r);
    let f_trt = fresnel(cos_theta_d * 0.5);
    let t_trt = exp(-fibre.sigma_a * (3.2 / cos_theta_t));
    let n_trt = exp(17.0 * cos_phi - 16.78);
    out.trt = t_trt * (m_trt * n_trt * (1.0 - f_trt) * (1.0 - f_trt) * f_trt);
    return out;
}

fn forward_scattering(sigma_a: vec3<f32>) -> vec3<f32> {
    let f = fresnel(1.0);
    return exp(-sigma_a * 2.0) * ((1.0 - f) * (1.0 - f));
}

fn multiple_scattering_transmittance(sigma_a: vec3<f32>, depth: f32) -> vec3<f32> {
    return exp(-(vec3<f32>(1.0) - forward_scattering(sigma_a)) * depth);
}

fn multiple_scattering_lobe(tangent: vec3<f32>, to_light: vec3<f32>, to_viewer: vec3<f32>) -> f32 {
    let facing = normalize_or(to_viewer - tangent * dot(tangent, to_viewer), vec3<f32>(0.0));
    let wrap = 1.0;
    let wrapped = max((dot(facing, to_light) + wrap) / ((1.0 + wrap) * (1.0 + wrap)), 0.0);
    return wrapped * MULTIPLE_SCATTERING_NORM;
}

// The R lobe under a uniform sky of radiance 1: `fibre_lobes`' R
// integrated over every incoming direction (src/shading.rs,
// `environment_reflection`, says how it was fitted).
fn environment_reflection(roughness: f32, cuticle_tilt: f32, tangent: vec3<f32>, to_viewer: vec3<f32>) -> f32 {
    let sin_o = clamp(-dot(tangent, to_viewer), -1.0, 1.0);
    let cos_o = sqrt(1.0 - sin_o * sin_o);
    let along = abs(sin_o * cos(2.0 * cuticle_tilt) + cos_o * sin(2.0 * cuticle_tilt));
    let across = 0.073 - 0.005 * roughness * roughness;
    let grazing = max(0.56 - 0.5 * roughness, 0.02);
    let along2 = along * along;
    let along4 = along2 * along2;
    return across + grazing * along4 * along4 * along2;
}

// A cylinder's normal across a ribbon (`across` in [-1, 1] from one edge to
// the other), from the direction it faces.
fn ribbon_normal(t: vec3<f32>, v: vec3<f32>, across: f32) -> vec3<f32> {
    let facing = normalize(v - t * dot(v, t) + vec3<f32>(1e-6));
    let bitangent = cross(t, facing);
    return normalize(facing * sqrt(max(1.0 - across * across, 0.0)) + bitangent * across);
}

// A strand's longitudinal roughness: Cycles' "Random Roughness". Cycles
// scales its roughness parameter r by 1 + (2ξ - 1)·variation, and the
// longitudinal width that gives, 0.726 r + 0.812 r², grows as about the
// 1.15th power of r where the presets are (r 0.15-0.2); our width is
// roughness², so the roughness takes the factor to the power 0.57 and the
// widths spread as Cycles' do (with the factor itself they spread twice
// as far: bangs' roughest strands, 2.25x the width, caught the sun's
// highlight in its fringe where Cycles shows none). ξ is a second random
// number of the strand, taken from the digits of its `shade` below the
// first (pigment and roughness vary independently, as in Cycles). Never
// under the least roughness a preset may set (MIN_ROUGHNESS in
// src/preset/look.rs): narrower lobes would alias.
fn strand_roughness(roughness: f32, shade: f32, variation: f32) -> f32 {
    let xi = fract(shade * 61.0 + 0.5);
    return max(roughness * pow(1.0 + (2.0 * xi - 1.0) * variation, 0.57), 0.1);
}

// A strand's cuticle tilt, scaled by 1 + (2ξ - 1)·variation as its
// roughness is, ξ from the digits of `shade` below the roughness's (so the
// three vary independently): each strand's highlights at their own height.
fn strand_cuticle_tilt(cuticle_tilt: f32, shade: f32, variation: f32) -> f32 {
    let xi = fract(shade * 3721.0 + 0.25);
    return cuticle_tilt * (1.0 + (2.0 * xi - 1.0) * variation);
}

// Keep in sync with src/shading.rs.
const PIGMENT_VARIATION_SCALE: f32 = 0.45;
const TIP_ABSORPTION: f32 = 0.8;

// A strand's absorption: per-strand pigment variation (`shade` its random
// number in [0, 1)), and tips a little lighter (weathered).
fn strand_sigma_a(sigma_a: vec3<f32>, shade: f32, variation: f32, w: f32) -> vec3<f32> {
    let amount = (shade - 0.5) * 2.0 * variation;
    return sigma_a * (1.0 - PIGMENT_VARIATION_SCALE * amount) * mix(1.0, TIP_ABSORPTION, w * w);
}

// Radiance from one directional light of unit irradiance: the three lobes
// through the fibres that cover the light (their deep-opacity depth over
// the strand opacity it was drawn with) and the head's visibility
// `visible`, and multiple scattering through the forward-scattering
// transmittance of the deep-opacity depth (some of it reaching hair the
// head shadows).
fn physical(fibre: Fibre, t: vec3<f32>, v: vec3<f32>, l: vec3<f32>, depth: f32, visible: f32, specular: f32, albedo: vec3<f32>) -> vec3<f32> {
    let lobes = fibre_lobes(fibre, t, l, v);
    let single = (lobes.r + lobes.trt) * specular + lobes.tt;
    let multiple = multiple_scattering_transmittance(fibre.sigma_a, depth)
        * albedo * multiple_scattering_lobe(t, l, v);
    let direct = exp(-depth * DIRECT_LIGHT_DEPTH_SCALE) * visible;
    return single * direct + multiple * (MULTIPLE_SCATTERING_SCALE * max(visible, MULTIPLE_SCATTERING_LEAK));
}
// Keep in sync with src/shading.rs, which says how they were fitted.
const MULTIPLE_SCATTERING_SCALE: f32 = 0.32;
const MULTIPLE_SCATTERING_LEAK: f32 = 0.5;
const DIRECT_LIGHT_DEPTH_SCALE: f32 = 2.0;
