//! Physically based fibre shading: the CPU twin of `shaders/shading/fibre.wgsl`
//! (same function names, same constants, same order of operations), and
//! the colour of hair from melanin.
//!
//! A hair fibre is a rough dielectric cylinder (Marschner et al. 2003).
//! Light leaves it along three paths, each the product of a longitudinal
//! term `M_p`, an azimuthal term `N_p` and an attenuation `A_p`:
//!
//! ```text
//!   R    reflected off the cuticle          white, shifted toward the root by -2 alpha
//!   TT   transmitted through the fibre      coloured, forward: backlit hair glows
//!   TRT  reflected once inside              coloured, shifted toward the tip by 3 alpha
//! ```
//!
//! The longitudinal lobes `M_p` are d'Eon et al. 2011's ("An Energy-
//! Conserving Hair Reflectance Model", as pbrt-v3 and Cycles' Chiang model
//! evaluate them, [`longitudinal`]) about the tilted mirror direction, of
//! variance `β_p²` (β from the roughness: TT half of R, TRT twice); the
//! other closed forms are Karis's real-time fit ("Physically Based Hair
//! Shading in Unreal", SIGGRAPH 2016 course): `N_R = cos(φ/2) / 4`, `N_TT = exp(-3.65 cos φ - 3.98)`,
//! `N_TRT = exp(17 cos φ - 16.78)`; the exact dielectric Fresnel with η = 1.55 and
//! the modified index `η' = 1.19 / cos θd + 0.36 cos θd`. The lobe shifts
//! follow Marschner (α_R = -2α, α_TT = α, α_TRT = 3α with α the cuticle
//! tilt). Absorption is Beer's law along the refracted path with the
//! absorption coefficient σa per unit fibre radius (pbrt-v4 and Chiang et
//! al. 2016): `exp(-σa · 2 cos γt / cos θt)` for TT, θt the refracted
//! ray's longitudinal angle (`sin θt = sin θd / η`), and
//! `exp(-σa · 3.2 / cos θt)` for TRT (Karis's fit of the doubled path).
//! Karis divides by cos θd, the angle outside the fibre, and writes the
//! absorption as a base colour `C = exp(-4 σa)` raised to a power; the
//! two agree near normal incidence, but along a fibre lit from behind
//! (θd near 80°) his path is 4-5 times Cycles'.
//!
//! Multiple scattering (light bounced between many fibres, what makes
//! blond hair look blond and lets light through thick hair) follows the
//! spirit of dual scattering (Zinke et al. 2008): of the light a fibre
//! intercepts, the forward-scattered fraction `a_f` goes on, so the light
//! reaching a point through `S` units of deep-opacity-map optical depth is
//! `exp(-S (1 - a_f))`, per colour channel, where single scattering gets
//! `exp(-S)`. That light is scattered by a soft lobe (Karis's wrapped
//! diffuse, normalised here so that it returns what it receives) with the
//! albedo of a hair volume as Cycles renders it ([`volume_albedo`]: the
//! role Unreal's and Unity HDRP's pre-integrated dual-scattering tables
//! play, here measured from the path tracer and fitted), kept at
//! [`MULTIPLE_SCATTERING_SCALE`] under a directional light. Chiang et al.
//! 2016's colour fit `exp(-√σa · D(βn))` maps an RGB colour to σa, which is
//! how `shading.color` presets keep their meaning (Blender's "direct
//! coloring" uses the same fit).
//!
//! The lights themselves (sun, rim, environment) and how each is shadowed
//! are in `shaders/shading/rig.wgsl`; their numbers in `crate::lighting`.
//!
//! `tests/shading.rs` integrates every lobe over the sphere of outgoing
//! directions (white furnace): none returns more than it receives.

use glam::Vec3;

/// Refractive index of keratin.
pub const ETA: f32 = 1.55;
/// Azimuthal roughness βn at which Chiang's colour fit is evaluated.
pub const AZIMUTHAL_ROUGHNESS: f32 = 0.3;
/// Absorption per unit fibre radius of eumelanin and pheomelanin, linear RGB
/// (the values of Blender's Principled Hair, after Chiang et al. 2016).
pub const EUMELANIN_SIGMA_A: Vec3 = Vec3::new(0.506, 0.841, 1.653);
pub const PHEOMELANIN_SIGMA_A: Vec3 = Vec3::new(0.343, 0.733, 1.924);
/// Normalisation of the multiple-scattering lobe: its wrapped cosine
/// `(n·l + 1) / 4` averages 1/4 over the sphere of viewers, so `1/π`
/// makes it return exactly what it receives (`tests/shading.rs`).
pub const MULTIPLE_SCATTERING_NORM: f32 = std::f32::consts::FRAC_1_PI;

/// What a fibre needs to be shaded, as the shader receives it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fibre {
    /// Absorption coefficient per unit radius, linear RGB.
    pub sigma_a: Vec3,
    /// Longitudinal roughness (β_R = roughness²).
    pub roughness: f32,
    /// Cuticle tilt α, radians.
    pub cuticle_tilt: f32,
}

/// The three single-scattering lobes for one pair of directions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lobes {
    pub r: Vec3,
    pub tt: Vec3,
    pub trt: Vec3,
}

/// Absorption of a fibre with `melanin` (0 white .. 1 black) of which
/// `redness` is pheomelanin (Blender's Principled Hair mapping).
pub fn sigma_a_from_melanin(melanin: f32, redness: f32) -> Vec3 {
    let quantity = -(1.0 - melanin).max(1e-4).ln();
    let eumelanin = quantity * (1.0 - redness);
    let pheomelanin = quantity * redness;
    EUMELANIN_SIGMA_A * eumelanin + PHEOMELANIN_SIGMA_A * pheomelanin
}

/// Chiang et al. 2016's denominator D(βn) of the colour ↔ σa fit.
fn colour_fit_denominator(beta_n: f32) -> f32 {
    let b = beta_n;
    5.969 - 0.215 * b + 2.532 * b * b - 10.73 * b.powi(3) + 5.574 * b.powi(4) + 0.245 * b.powi(5)
}

/// σa that gives a hair volume the linear colour `colour` (Chiang 2016,
/// eq. 9): `σa = (ln c / D(βn))²`.
pub fn sigma_a_from_colour(colour: Vec3) -> Vec3 {
    let d = colour_fit_denominator(AZIMUTHAL_ROUGHNESS);
    let channel = |c: f32| (c.max(1e-4).ln() / d).powi(2);
    Vec3::new(channel(colour.x), channel(colour.y), channel(colour.z))
}

/// How far a strand's absorption strays from the look's at variation 1:
/// `σa · (1 ± this)`.
pub const PIGMENT_VARIATION_SCALE: f32 = 0.45;
/// The absorption at a strand's tip over its root's (weathered tips are
/// lighter), reached as `w²`.
pub const TIP_ABSORPTION: f32 = 0.8;

/// One strand's absorption at `w`: the look's `sigma_a` varied per strand
/// by its `shade` (0..1) times the look's `variation`, and a little lighter
/// toward the tip (weathered): `σa · (1 + (TIP_ABSORPTION - 1)·w²)`. The
/// CPU twin of `strand_sigma_a` in `shaders/shading/fibre.wgsl`.
pub fn strand_sigma_a(sigma_a: Vec3, shade: f32, variation: f32, w: f32) -> Vec3 {
    let varied = (shade - 0.5) * 2.0 * variation;
    sigma_a * (1.0 - PIGMENT_VARIATION_SCALE * varied) * (1.0 + (TIP_ABSORPTION - 1.0) * w * w)
}

/// [`volume_albedo`]'s fit, `exp(-3.69 σa^0.665)`: the multiply scattered
/// share of what a head of hair returns under a uniform white sky, as
/// Cycles' Principled Hair renders it (`tests/cycles_reference.py`'s
/// furnace: the wavy and curly looks, σa from 0 to 4 per unit radius,
/// normalised by what hair of no absorption returns; within 8% of every
/// measured value). Chiang's colour fit, `exp(-5.89 √σa)`, is 2-12x darker.
pub const VOLUME_ALBEDO_SCALE: f32 = 3.69;
pub const VOLUME_ALBEDO_POWER: f32 = 0.665;

/// The albedo of a head of hair of absorption `sigma_a`, every bounce
/// inside the hair included: what the renderer's multiple scattering and
/// environment light return (the CPU twin of `volume_albedo` in
/// `shaders/shading/fibre.wgsl`).
pub fn volume_albedo(sigma_a: Vec3) -> Vec3 {
    let channel = |s: f32| (-s.max(0.0).powf(VOLUME_ALBEDO_POWER) * VOLUME_ALBEDO_SCALE).exp();
    Vec3::new(channel(sigma_a.x), channel(sigma_a.y), channel(sigma_a.z))
}

/// The colour of a hair volume of absorption `sigma_a`: the inverse of
/// [`sigma_a_from_colour`].
pub fn colour_from_sigma_a(sigma_a: Vec3) -> Vec3 {
    let d = colour_fit_denominator(AZIMUTHAL_ROUGHNESS);
    let channel = |s: f32| (-s.max(0.0).sqrt() * d).exp();
    Vec3::new(channel(sigma_a.x), channel(sigma_a.y), channel(sigma_a.z))
}

/// `e^-x I0(x)`, I0 the modified Bessel function of the first kind,
/// scaled so that the narrow lobes' arguments, hundreds, stay finite:
/// below 6 a rational fit (within 0.08%), above it the asymptotic series'
/// first three terms (within 0.05%); no exponential, since the fragment
/// shader takes three of these a light.
pub fn scaled_bessel_i0(x: f32) -> f32 {
    if x < 6.0 {
        (1.0 + x * (0.193_623 + x * 0.151_538))
            / (1.0 + x * (1.183_448 + x * (0.637_127 + x * 0.068_066)))
    } else {
        let r = 1.0 / x;
        (1.0 + r * (0.125 + r * 0.070_312_5)) / (2.0 * std::f32::consts::PI * x).sqrt()
    }
}

/// The longitudinal lobe of d'Eon et al. 2011 (as pbrt-v3 and Cycles'
/// Chiang model have it): light at longitudinal angle θi seen at θo
/// (already turned by the cuticle's tilt), given by their cosines and
/// sines, of variance `v`, peaking where θi = -θo and normalised over the
/// sphere (`∫ M cos θi dθi = 1`):
/// `M = e^(-sin θi sin θo / v) I0(cos θi cos θo / v) / (2 v sinh(1/v))`,
/// written with the scaled Bessel function so that its exponent,
/// `(cos(θi + θo) - 1) / v`, is never positive. Karis's Gaussian in sin θ
/// is the same near the normal plane but 1/cos θ wider in angle where the
/// fibre runs toward the light or the viewer: a fibre lit from behind and
/// seen from the front nearly along its length (a ponytail's crown, every
/// curl's turn) sent its TT light to the camera 10-100 times as strongly as
/// Cycles does (tilted 10-45 degrees from the light; with this lobe within
/// 1.5-2.4x, the rest the azimuthal fits).
pub fn longitudinal(cos_i: f32, sin_i: f32, cos_o: f32, sin_o: f32, v: f32) -> f32 {
    let cos_product = cos_i * cos_o.abs();
    let a = cos_product / v;
    let exponent = (cos_product - sin_i * sin_o - 1.0) / v;
    // 2 sinh(1/v) e^(-1/v) = 1 - e^(-2/v): 1 within 2e-9 for v up to 0.1.
    let norm = if v > 0.1 {
        v * (1.0 - (-2.0 / v).exp())
    } else {
        v
    };
    exponent.exp() * scaled_bessel_i0(a) / norm
}

/// The unpolarised Fresnel reflectance of keratin (a dielectric of index
/// [`ETA`]) for light meeting it at `cos_theta`, exactly, as Chiang et al.
/// 2016 and Cycles have it: Schlick's approximation is 10-23% low between
/// 40° and 65° for this index, where the highlights of a three-quarter
/// view sit.
pub fn fresnel(cos_theta: f32) -> f32 {
    let cos_i = cos_theta.clamp(0.0, 1.0);
    let sin_t2 = (1.0 - cos_i * cos_i) / (ETA * ETA);
    let cos_t = (1.0 - sin_t2).max(0.0).sqrt();
    let s = (cos_i - ETA * cos_t) / (cos_i + ETA * cos_t);
    let p = (ETA * cos_i - cos_t) / (ETA * cos_i + cos_t);
    0.5 * (s * s + p * p)
}

/// Fresnel reflectance of keratin averaged across the fibre's width: the
/// cuticle meets light at `cos_theta` on the fibre's axis and ever more
/// obliquely toward its edges (offset h: `cos_theta · √(1 - h²)`), where
/// it reflects more. What of a light crossing the fibre the cuticle
/// reflects, all directions together, so what does not enter it (the TT
/// lobe's entry). Not the R lobe's attenuation toward one viewer: there
/// the mirror geometry picks the one offset whose normal is the half
/// vector, so R takes the Fresnel of the half angle, and the averaging
/// over h is the azimuthal lobe's `cos(φ/2) / 4` (R with this average
/// was 1.7-2x Chiang's all along the specular cone). A fit of the exact
/// dielectric average over h (η = 1.55), within 14%.
pub fn fresnel_across_fibre(cos_theta: f32) -> f32 {
    0.0845 + 0.747 * (1.0 - cos_theta).clamp(0.0, 1.0).powf(3.08)
}

/// The single-scattering lobes of a fibre along `tangent` (root to tip)
/// lit from `to_light` and seen from `to_viewer` (unit vectors). Each lobe
/// is radiance per unit irradiance perpendicular to the light, the
/// integrand of `L_o = ∫ S L_i dω_i`: as in pbrt, the cylinder's
/// projected-area cosine is part of S, so a directional light of
/// irradiance E gives `L_o = S E`.
pub fn fibre_lobes(fibre: &Fibre, tangent: Vec3, to_light: Vec3, to_viewer: Vec3) -> Lobes {
    // Karis's convention: the fibre axis points toward the root, so that a
    // negative shift moves the highlight toward the root.
    let axis = -tangent;
    let sin_i = axis.dot(to_light).clamp(-1.0, 1.0);
    let sin_o = axis.dot(to_viewer).clamp(-1.0, 1.0);
    let cos_theta_d = (0.5 * (sin_o.asin() - sin_i.asin()).abs()).cos();
    let light_perp = to_light - axis * sin_i;
    let viewer_perp = to_viewer - axis * sin_o;
    // The guard only keeps a light or viewer on the axis itself finite: a
    // guard of 1e-4, as this had, pulled cos φ halfway to 0 where both lie
    // within 6° of the axis, so that a grazing view's R weighed light from
    // in front and from behind nearly alike.
    let cos_phi = light_perp.dot(viewer_perp)
        / (light_perp.length_squared() * viewer_perp.length_squared())
            .max(1e-20)
            .sqrt();
    let cos_half_phi = (0.5 + 0.5 * cos_phi).clamp(0.0, 1.0).sqrt();
    let eta_prime = 1.19 / cos_theta_d + 0.36 * cos_theta_d;
    // The refracted ray's longitudinal angle inside the fibre, θt (Snell's
    // law on θd, sin θt = sin θd / η): its path through the pigment is the
    // chord over cos θt, as in pbrt-v4 and Cycles' Chiang model. Karis
    // divides by cos θd, the angle outside, which is the same near normal
    // incidence but, where the fibre runs nearly toward the light and the
    // viewer (θd near 80°, hair lit from behind and seen along it), makes
    // the path 4-5 times too long and the TT light a fraction of Cycles'.
    let sin_theta_t = (1.0 - cos_theta_d * cos_theta_d).max(0.0).sqrt() / ETA;
    let cos_theta_t = (1.0 - sin_theta_t * sin_theta_t).max(0.0).sqrt();
    let alpha = fibre.cuticle_tilt;
    let beta_r = (fibre.roughness * fibre.roughness).max(1e-3);
    // The longitudinal lobes' variance: the renderer's width squared, as
    // Cycles' v = (0.726 β + 0.812 β² + 3.7 β²⁰)² for its Roughness β
    // (tests/cycles_reference.py picks β so that the two widths agree).
    let v_r = beta_r * beta_r;
    let cos_i = (1.0 - sin_i * sin_i).max(0.0).sqrt();
    let cos_o = (1.0 - sin_o * sin_o).max(0.0).sqrt();
    // θo turned by the tilt's multiples, by the angle sum: the tilt is a
    // few degrees, so its sine and cosine by their series, its double and
    // triple by the multiple-angle formulas (as the shader has them).
    let alpha2 = alpha * alpha;
    let sin_a = alpha * (1.0 - alpha2 / 6.0);
    let cos_a = 1.0 - alpha2 * (0.5 - alpha2 / 24.0);
    let sin_2a = 2.0 * sin_a * cos_a;
    let cos_2a = cos_a * cos_a - sin_a * sin_a;
    let sin_3a = sin_a * (3.0 - 4.0 * sin_a * sin_a);
    let cos_3a = cos_a * (4.0 * cos_a * cos_a - 3.0);
    // The lobe of variance `v` seen at θo turned by the angle whose sine
    // and cosine are `sin_k`, `cos_k`.
    let m = |sin_k: f32, cos_k: f32, v: f32| {
        let cos_t = cos_o * cos_k - sin_o * sin_k;
        let sin_t = sin_o * cos_k + cos_o * sin_k;
        longitudinal(cos_i, sin_i, cos_t, sin_t, v)
    };

    // R: Fresnel at the half angle between the two directions, the angle
    // at which the one point of the cuticle that mirrors the light toward
    // the viewer meets it (within 10% of Chiang's R averaged over the
    // fibre's width, all along the specular cone: tests/shading.rs).
    let m_r = m(sin_2a, cos_2a, v_r);
    let n_r = 0.25 * cos_half_phi;
    let a_r = fresnel((0.5 + 0.5 * to_light.dot(to_viewer)).clamp(0.0, 1.0).sqrt());
    let r = Vec3::splat(m_r * n_r * a_r);

    // TT: Karis's fit of the exit offset h for the azimuth, two
    // transmissions, Beer's law along the chord 2 cos γt (radius 1).
    let m_tt = m(-sin_a, cos_a, 0.25 * v_r);
    let a = 1.0 / eta_prime;
    let h = cos_half_phi * (1.0 + a * (0.6 - 0.8 * cos_phi));
    let f_tt = fresnel(cos_theta_d * (1.0 - h * h).clamp(0.0, 1.0).sqrt());
    let chord = 2.0 * (1.0 - h * h * a * a).clamp(0.0, 1.0).sqrt() / cos_theta_t;
    let t_tt = exp3(-fibre.sigma_a * chord);
    let n_tt = (-3.65 * cos_phi - 3.98).exp();
    // What R takes across the fibre's width does not enter it.
    let entering = 1.0 - fresnel_across_fibre(cos_theta_d);
    let tt = t_tt * (m_tt * n_tt * entering * (1.0 - f_tt));

    // TRT: evaluated at h = √3/2, twice the path.
    let m_trt = m(-sin_3a, cos_3a, 4.0 * v_r);
    let f_trt = fresnel(cos_theta_d * 0.5);
    let t_trt = exp3(-fibre.sigma_a * (3.2 / cos_theta_t));
    let n_trt = (17.0 * cos_phi - 16.78).exp();
    let trt = t_trt * (m_trt * n_trt * (1.0 - f_trt) * (1.0 - f_trt) * f_trt);
    Lobes { r, tt, trt }
}

/// What the renderer keeps of the multiple-scattering lobe's light under
/// a directional light (`physical` in `shaders/shading/fibre.wgsl`): the
/// lobe returns all it receives at every fibre, but a head of hair sends
/// much of it out of its back and into the head. Fitted against Cycles'
/// sun-only furnace (white and melanin-0.3 hair, camera on the lit side).
pub const MULTIPLE_SCATTERING_SCALE: f32 = 0.32;
/// The share of the multiply scattered light that reaches hair the head
/// shadows from the light (it arrives through the hair around the shadow):
/// Cycles' head-shadowed view returns 0.29 of its lit one.
pub const MULTIPLE_SCATTERING_LEAK: f32 = 0.5;
/// The direct light's optical depth per unit of deep-opacity depth. The
/// deep opacity map adds half a fibre's cover (the renderer's strand
/// opacity, 0.5) for what the volume's light is dimmed by; the single
/// scattering lobes take the light that reaches a fibre straight from the
/// sun, which any fibre in the way stops (Cycles' shadow rays end at hair):
/// the fibres' whole cover, twice that depth. Measured against Cycles at
/// 128 px, 20 000 strands: backlit (light 180,10, front camera) curly 5.8x
/// as bright as Cycles with the depth as it was, 3.6x with this; wavy 1.70x
/// and 1.26x; front-lit (three-quarter, -35,35) curly 1.07x and 0.95x,
/// wavy 0.95x both.
pub const DIRECT_LIGHT_DEPTH_SCALE: f32 = 2.0;

/// Fraction of intercepted light a fibre scatters forward (the TT
/// lobe's attenuation at normal incidence straight through): what keeps
/// going through a thick head of hair.
pub fn forward_scattering(sigma_a: Vec3) -> Vec3 {
    let f = fresnel(1.0);
    exp3(-sigma_a * 2.0) * ((1.0 - f) * (1.0 - f))
}

/// Light reaching a point through deep-opacity optical depth `depth`, for
/// the multiple-scattering term: the forward-scattered share goes on.
pub fn multiple_scattering_transmittance(sigma_a: Vec3, depth: f32) -> Vec3 {
    exp3(-(Vec3::ONE - forward_scattering(sigma_a)) * depth)
}

/// The multiple-scattering lobe (without its albedo): Karis's wrapped
/// diffuse about the fibre's view-facing normal (wrap 1), normalised so
/// that it returns what it receives. (Karis also blends in 1/3 of
/// Kajiya-Kay's `1 - |t·l|`, which is constant over the viewers and would
/// return up to 4x the energy: left out.)
pub fn multiple_scattering_lobe(tangent: Vec3, to_light: Vec3, to_viewer: Vec3) -> f32 {
    let facing = (to_viewer - tangent * tangent.dot(to_viewer)).normalize_or_zero();
    let wrap = 1.0;
    let wrapped = ((facing.dot(to_light) + wrap) / ((1.0 + wrap) * (1.0 + wrap))).max(0.0);
    wrapped * MULTIPLE_SCATTERING_NORM
}

/// The R lobe's reflection of a uniform sky of radiance 1 (the cuticle's
/// white sheen in the environment): `fibre_lobes`' R integrated over every
/// incoming direction, for a fibre of `roughness` and `cuticle_tilt` along
/// `tangent` seen from `to_viewer`. 0.073 across the view (the Fresnel
/// of the fibre's width, [`fresnel_across_fibre`]: for a narrow lobe each
/// point of the width mirrors one direction of the sky); it rises as the
/// mirror cone, θo turned by twice the tilt, runs toward the fibre's axis,
/// where it meets the cuticle ever more obliquely and Fresnel grows (0.57
/// at 85° for roughness 0.35: d'Eon's longitudinal lobe keeps its whole
/// energy there), less for a rough fibre. A fit of the numerical
/// integral, `0.073 - 0.005 ρ² + max(0.56 - 0.5 ρ, 0.02) sin¹⁰|θo + 2α|`,
/// within 6% across the view and 30% at 45°, 75° and 85° either way
/// along the fibre for roughness 0.15 to 1 and tilt 0 and 5°
/// (`tests/shading.rs`); at 60° it is up to 1.6x the integral.
/// The renderer's environment term takes a share of it
/// (`ENVIRONMENT_SPECULAR` in shaders/shading/rig.wgsl) through the sky
/// the head and the hair leave open.
pub fn environment_reflection(
    roughness: f32,
    cuticle_tilt: f32,
    tangent: Vec3,
    to_viewer: Vec3,
) -> f32 {
    // θo about Karis's axis (toward the root), as `fibre_lobes` has it.
    let sin_o = (-tangent.dot(to_viewer)).clamp(-1.0, 1.0);
    let cos_o = (1.0 - sin_o * sin_o).sqrt();
    let (sin_2a, cos_2a) = (2.0 * cuticle_tilt).sin_cos();
    let along = (sin_o * cos_2a + cos_o * sin_2a).abs();
    let across = 0.073 - 0.005 * roughness * roughness;
    let grazing = (0.56 - 0.5 * roughness).max(0.02);
    across + grazing * along.powi(10)
}

fn exp3(v: Vec3) -> Vec3 {
    Vec3::new(v.x.exp(), v.y.exp(), v.z.exp())
}

/// Converts an sRGB component to linear.
pub fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Converts a linear component to sRGB.
pub fn linear_to_srgb(c: f32) -> f32 {
    if c <= 0.0031308 {
        c * 12.92
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}
