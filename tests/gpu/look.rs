//! The look on rendered pixels: anti-aliasing against a supersampled
//! render (`hairmesh aa`) on every built-in look, and the colour laws of
//! the physical fibre model (melanin darkens, redness reddens, blond hair
//! lit from behind glows at its silhouette).

use hairmesh::headless::{parse_camera, CameraArg, Headless, RenderOptions};
use hairmesh::preset::{builtin_preset, Preset};
use libtest_mimic::Failed;

/// The figures every built-in look must reach at 256 px (issue 9), one
/// real-time frame as the viewer draws it (LOD on) against the 4x
/// supersampled reference.
pub const AA_SIZE: u32 = 256;
/// The look whose anti-aliasing every run checks, `afro`, the closest to
/// the limits (its halo is mostly single strands against the backdrop), at
/// [`AA_CHECKED_STRANDS`] strands: each look costs five renders, two of
/// them 1024 px, and on lavapipe their time follows the strands, not the
/// pixels (afro's 100 000 took 222 s of CI, 30 000 take 78 s, with the
/// figures 2.31/255, -0.3% and 1.30x). Every look at its own count runs
/// with `-- --ignored antialiasing`.
pub const AA_CHECKED_LOOK: &str = "afro";
pub const AA_CHECKED_STRANDS: u32 = 30_000;
const MAX_ERROR: f32 = 5.0;
const MAX_BRIGHTNESS_OFF: f32 = 0.03;
const MAX_SHIMMER: f32 = 1.4;

/// `name`'s anti-aliasing at `strands` strands (`None`: its own count).
pub fn antialiasing(name: &str, strands: Option<u32>) -> Result<(), Failed> {
    let mut preset = builtin_preset(name).unwrap();
    if let Some(strands) = strands {
        preset.strands.count = strands;
    }
    let report = hairmesh::aa::measure(
        &preset,
        AA_SIZE,
        parse_camera("three-quarter")?,
        &RenderOptions {
            frame: hairmesh::gpu::FrameOptions {
                lod: Some(hairmesh::lod::LodSettings::default()),
                ..RenderOptions::default().frame
            },
            ..RenderOptions::default()
        },
    )?;
    println!(
        "{name}: error {:.2}/255, brightness {:+.1}%, shimmer {:.2}x over {} hair pixels",
        report.error,
        (report.brightness - 1.0) * 100.0,
        report.shimmer,
        report.hair_pixels
    );
    if report.error > MAX_ERROR
        || (report.brightness - 1.0).abs() > MAX_BRIGHTNESS_OFF
        || report.shimmer > MAX_SHIMMER
    {
        return Err(format!(
            "{name}: error {:.2}/255 (at most {MAX_ERROR}), brightness {:+.1}% (within ±{}%), shimmer {:.2}x (at most {MAX_SHIMMER})",
            report.error,
            (report.brightness - 1.0) * 100.0,
            MAX_BRIGHTNESS_OFF * 100.0,
            report.shimmer
        )
        .into());
    }
    Ok(())
}

/// Whether pixel (x, y) of `image` is hair: it differs from `bare`, the
/// same scene with one strand.
fn is_hair(image: &image::RgbaImage, bare: &image::RgbaImage, x: u32, y: u32) -> bool {
    let (a, b) = (image.get_pixel(x, y).0, bare.get_pixel(x, y).0);
    (0..3).any(|c| a[c].abs_diff(b[c]) > 6)
}

/// A small render of straight hair with `edits`, its hair pixels (those
/// that differ from the same scene with one strand) and the image.
struct Probe {
    hair: Vec<[f32; 3]>,
    /// Hair pixels next to the backdrop: how much brighter than the
    /// backdrop behind them they are (luminance).
    silhouette: Vec<f32>,
}

const PROBE_SIZE: (u32, u32) = (120, 120);

fn probe(
    gpu: &mut Headless,
    camera: CameraArg,
    light: &str,
    edits: &[&str],
) -> Result<Probe, Failed> {
    let mut preset: Preset = builtin_preset("straight").unwrap();
    preset.strands.count = 8000;
    for edit in edits {
        preset = preset.with_assignment(edit)?;
    }
    let options = RenderOptions {
        light: hairmesh::camera::LightDirection::parse(light)?,
        ..RenderOptions::default()
    };
    let image = gpu.render(&preset, PROBE_SIZE, camera, &options)?;
    let bare = gpu.render(
        &preset.with_assignment("strands.count=1")?,
        PROBE_SIZE,
        camera,
        &options,
    )?;
    let (w, h) = PROBE_SIZE;
    let is_hair = |x: u32, y: u32| is_hair(&image, &bare, x, y);
    let rgb = |x, y| {
        let p = image.get_pixel(x, y).0;
        [
            p[0] as f32 / 255.0,
            p[1] as f32 / 255.0,
            p[2] as f32 / 255.0,
        ]
    };
    let mut out = Probe {
        hair: Vec::new(),
        silhouette: Vec::new(),
    };
    for y in 1..h - 1 {
        for x in 1..w - 1 {
            if !is_hair(x, y) {
                continue;
            }
            out.hair.push(rgb(x, y));
            // Hair next to background: not hair, and the one-strand render
            // shows the grey backdrop there (skin is far redder than blue).
            let backdrop = |u: u32, v: u32| {
                let p = bare.get_pixel(u, v).0;
                (p[0] as i32 - p[2] as i32) < 12
            };
            let edge = [(x - 1, y), (x + 1, y), (x, y - 1), (x, y + 1)]
                .iter()
                .any(|&(u, v)| !is_hair(u, v) && backdrop(u, v));
            if edge {
                let behind = bare.get_pixel(x, y).0;
                let behind = [0, 1, 2].map(|c| behind[c] as f32 / 255.0);
                out.silhouette
                    .push(luminance(rgb(x, y)) - luminance(behind));
            }
        }
    }
    if out.hair.len() < 500 {
        return Err(format!("only {} hair pixels in the probe", out.hair.len()).into());
    }
    Ok(out)
}

fn mean(pixels: &[[f32; 3]]) -> [f32; 3] {
    let mut sum = [0.0; 3];
    for p in pixels {
        for c in 0..3 {
            sum[c] += p[c] / pixels.len() as f32;
        }
    }
    sum
}

fn luminance(rgb: [f32; 3]) -> f32 {
    hairmesh::aa::luminance(&rgb)
}

pub fn melanin_darkens_hair() -> Result<(), Failed> {
    let mut gpu = Headless::new()?;
    let camera = parse_camera("three-quarter")?;
    let mut previous = f32::INFINITY;
    let mut seen = Vec::new();
    for melanin in ["0.1", "0.3", "0.5", "0.7", "0.9"] {
        let p = probe(
            &mut gpu,
            camera,
            "-35,35",
            &[&format!("shading.melanin={melanin}")],
        )?;
        let lum = luminance(mean(&p.hair));
        seen.push(format!("{melanin}: {lum:.3}"));
        if lum >= previous {
            return Err(format!("hair does not darken with melanin: {}", seen.join(", ")).into());
        }
        previous = lum;
    }
    println!("mean hair luminance by melanin: {}", seen.join(", "));
    Ok(())
}

pub fn redness_reddens_hair() -> Result<(), Failed> {
    let mut gpu = Headless::new()?;
    let camera = parse_camera("three-quarter")?;
    let mut previous = 0.0;
    let mut seen = Vec::new();
    for redness in ["0", "0.5", "1"] {
        let p = probe(
            &mut gpu,
            camera,
            "-35,35",
            &[
                "shading.melanin=0.5",
                &format!("shading.melanin_redness={redness}"),
            ],
        )?;
        let [r, _, b] = mean(&p.hair);
        let ratio = r / b.max(1e-4);
        seen.push(format!("{redness}: {ratio:.2}"));
        if ratio <= previous {
            return Err(format!("red/blue does not grow with redness: {}", seen.join(", ")).into());
        }
        previous = ratio;
    }
    println!("red/blue by redness: {}", seen.join(", "));
    Ok(())
}

/// Roughness that varies from strand to strand (Cycles' Random Roughness)
/// breaks the highlight into strands: on the straight look's hair pixels,
/// close up, where 20 000 strands are about a pixel wide, the luminance's
/// difference from its 3x3 neighbourhood grows with
/// `shading.roughness_variation` (by at least 8%), and the hair's mean
/// luminance stays within 10% (the scale is symmetric about 1; the
/// highlight's peak is not linear in it).
pub fn roughness_variation_breaks_the_highlight_into_strands() -> Result<(), Failed> {
    variation_breaks_the_highlight_into_strands("shading.roughness_variation", "1", &[])
}

/// So does a cuticle tilt that varies from strand to strand: each strand's
/// highlights at their own height (`shading.cuticle_tilt_variation`; the
/// tilt at 5°, the top of human hair's range, where the shift is wider
/// than the lobe).
pub fn cuticle_tilt_variation_breaks_the_highlight_into_strands() -> Result<(), Failed> {
    variation_breaks_the_highlight_into_strands(
        "shading.cuticle_tilt_variation",
        "1",
        &["shading.cuticle_tilt=5"],
    )
}

/// `key` at 0 and at `amount` on the straight look with `extra` assigned.
fn variation_breaks_the_highlight_into_strands(
    key: &str,
    amount: &str,
    extra: &[&str],
) -> Result<(), Failed> {
    let mut gpu = Headless::new()?;
    // Close on the side of the head, where a strand is about a pixel wide
    // and the hair fills most of the frame.
    let camera = parse_camera("-70,20,3")?;
    let size = (200, 200);
    let mut preset: Preset = builtin_preset("straight").unwrap();
    for assignment in extra {
        preset = preset.with_assignment(assignment)?;
    }
    preset.strands.count = 20_000;
    let options = RenderOptions::default();
    let bare = gpu.render(
        &preset.with_assignment("strands.count=1")?,
        size,
        camera,
        &options,
    )?;
    let luminance = |p: [u8; 4]| 0.2126 * p[0] as f32 + 0.7152 * p[1] as f32 + 0.0722 * p[2] as f32;
    let mut measured = Vec::new();
    for variation in ["0", amount] {
        let image = gpu.render(
            &preset.with_assignment(&format!("{key}={variation}"))?,
            size,
            camera,
            &options,
        )?;
        let (mut detail, mut mean, mut n) = (0.0f64, 0.0f64, 0u32);
        for y in 1..size.1 - 1 {
            for x in 1..size.0 - 1 {
                let hair = |i: u32, j: u32| is_hair(&image, &bare, i, j);
                if !(y - 1..=y + 1).all(|j| (x - 1..=x + 1).all(|i| hair(i, j))) {
                    continue;
                }
                let here = luminance(image.get_pixel(x, y).0);
                let around: f32 = (y - 1..=y + 1)
                    .flat_map(|j| (x - 1..=x + 1).map(move |i| (i, j)))
                    .map(|(i, j)| luminance(image.get_pixel(i, j).0))
                    .sum::<f32>()
                    / 9.0;
                detail += f64::from((here - around).powi(2));
                mean += f64::from(here);
                n += 1;
            }
        }
        let n = f64::from(n.max(1));
        measured.push(((detail / n).sqrt(), mean / n));
    }
    let [(flat, flat_mean), (varied, varied_mean)] = [measured[0], measured[1]];
    println!(
        "{key}: luminance detail (rms of the 3x3 high-pass, /255): 0: {flat:.2}, {amount}: {varied:.2}; mean {flat_mean:.1} and {varied_mean:.1}"
    );
    // Measured: 1.15x for roughness variation 1 (its widths spread as
    // Cycles' do), 1.13x for tilt variation 1 at 5°.
    if varied <= flat * 1.08 {
        return Err(
            format!("{key}={amount} left the strand detail at {varied:.2} (0: {flat:.2})").into(),
        );
    }
    if (varied_mean / flat_mean - 1.0).abs() > 0.1 {
        return Err(format!(
            "{key}={amount} moved the mean luminance from {flat_mean:.1} to {varied_mean:.1}"
        )
        .into());
    }
    Ok(())
}

/// Blond hair lit from straight behind glows at its silhouette (light
/// through the fibres, TT): brighter than the backdrop behind it, where
/// black hair lit the same way is darker than it.
pub fn backlit_blond_glows_at_the_silhouette() -> Result<(), Failed> {
    let mut gpu = Headless::new()?;
    let camera = parse_camera("front")?;
    let blond = probe(&mut gpu, camera, "180,10", &["shading.melanin=0.2"])?;
    let black = probe(&mut gpu, camera, "180,10", &["shading.melanin=0.95"])?;
    let average = |v: &[f32]| v.iter().sum::<f32>() / v.len().max(1) as f32;
    let (glow, dark) = (average(&blond.silhouette), average(&black.silhouette));
    println!(
        "backlit silhouette over the backdrop: blond {glow:+.3} ({} pixels), black {dark:+.3}",
        blond.silhouette.len()
    );
    if blond.silhouette.len() < 50 {
        return Err("too few silhouette pixels".into());
    }
    if glow < 0.04 || dark > 0.0 || glow - dark < 0.08 {
        return Err(format!(
            "no glow: blond silhouette {glow:+.3} over the backdrop, black {dark:+.3}"
        )
        .into());
    }
    Ok(())
}

/// The lighting contract, as pixels: under `sun-sky` with the standard
/// view the backdrop is the sky, radiance 0.3 through the sRGB curve (149
/// of 255); `furnace` is radiance 1 (255); the studio's backdrop is dark;
/// `describe_scene` gives the sun's irradiance (π; 2.2π in the studio).
pub fn the_lighting_contract_holds_in_pixels() -> Result<(), Failed> {
    use hairmesh::lighting::{Lighting, LightingRig, ViewTransform};
    let mut gpu = Headless::new()?;
    // The backdrop is what is measured: a few strands are enough.
    let mut preset = builtin_preset("bangs").ok_or("no built-in bangs")?;
    preset.strands.count = 1000;
    let camera = parse_camera("front")?;
    let mut corner = |rig: LightingRig| -> Result<[u8; 4], Failed> {
        let options = RenderOptions {
            lighting: Lighting {
                rig,
                view: ViewTransform::Standard,
            },
            ..RenderOptions::default()
        };
        let image = gpu.render(&preset, (64, 64), camera, &options)?;
        Ok(image.get_pixel(1, 1).0)
    };
    let (sky, furnace, studio) = (
        corner(LightingRig::SunSky)?,
        corner(LightingRig::Furnace)?,
        corner(LightingRig::Studio)?,
    );
    println!("backdrop: sun-sky {sky:?}, furnace {furnace:?}, studio {studio:?}");
    if sky[..3].iter().any(|&c| c.abs_diff(149) > 1) {
        return Err(format!("sun-sky's sky of radiance 0.3 is {sky:?}, not 149").into());
    }
    if furnace[..3].iter().any(|&c| c < 254) {
        return Err(format!("the furnace's sky of radiance 1 is {furnace:?}, not 255").into());
    }
    if studio[..3].iter().any(|&c| c > 120) {
        return Err(format!("the studio's backdrop is {studio:?}, not dark").into());
    }
    let describe = |rig| {
        let options = RenderOptions {
            lighting: Lighting {
                rig,
                view: ViewTransform::Standard,
            },
            ..RenderOptions::default()
        };
        hairmesh::headless::describe_scene(&preset, (64, 64), camera, &options)
    };
    let sun_sky = describe(LightingRig::SunSky)?;
    let studio = describe(LightingRig::Studio)?;
    let irradiance = |d: &serde_json::Value| d["sun"]["irradiance"].as_f64().unwrap_or(0.0);
    let pi = std::f64::consts::PI;
    if (irradiance(&sun_sky) - pi).abs() > 1e-5 || (irradiance(&studio) - 2.2 * pi).abs() > 1e-4 {
        return Err(format!(
            "sun irradiance {} and {}",
            irradiance(&sun_sky),
            irradiance(&studio)
        )
        .into());
    }
    if sun_sky["rim"] != serde_json::Value::Null || studio["rim"].is_null() {
        return Err("only the studio has a rim".into());
    }
    Ok(())
}

/// `afro`'s curl alone (14 turns on 32 segments, 60-80 degrees at every
/// point), black, 600 strands so that they seldom overlap, under the
/// sun-sky rig's grey sky: how much a render darkens the bald picture
/// measures the hair's coverage.
struct CoilScene {
    coils: Preset,
    options: RenderOptions,
    camera: CameraArg,
    headless: Headless,
    bare: image::RgbaImage,
}

const COIL_SCENE_SIZE: (u32, u32) = (200, 200);

impl CoilScene {
    fn new() -> Result<Self, Failed> {
        use hairmesh::lighting::{Lighting, LightingRig, ViewTransform};
        let mut coils = builtin_preset("afro").unwrap();
        coils.strands.count = 600;
        coils.fuzz.amplitude = 0.0;
        coils.frizz.amplitude = 0.0;
        coils.kink.amplitude = 0.0;
        coils.shading.melanin = 1.0;
        let mut bald = coils.clone();
        bald.strands.count = 1;
        let options = RenderOptions {
            lighting: Lighting {
                rig: LightingRig::SunSky,
                view: ViewTransform::Standard,
            },
            ..RenderOptions::default()
        };
        let camera = parse_camera("three-quarter")?;
        let mut headless = Headless::new()?;
        let bare = headless.render(&bald, COIL_SCENE_SIZE, camera, &options)?;
        Ok(CoilScene {
            coils,
            options,
            camera,
            headless,
            bare,
        })
    }

    /// How much `preset` drawn with `options` darkens the bald picture
    /// (summed linear luminance).
    fn darkening(&mut self, preset: &Preset, options: &RenderOptions) -> Result<f32, Failed> {
        let linear = |c: u8| hairmesh::shading::srgb_to_linear(c as f32 / 255.0);
        let luminance = |p: &image::Rgba<u8>| {
            0.2126 * linear(p.0[0]) + 0.7152 * linear(p.0[1]) + 0.0722 * linear(p.0[2])
        };
        let image = self
            .headless
            .render(preset, COIL_SCENE_SIZE, self.camera, options)?;
        Ok(image
            .pixels()
            .zip(self.bare.pixels())
            .map(|(a, b)| (luminance(b) - luminance(a)).max(0.0))
            .sum())
    }
}

/// A coil covers as much of the picture as its strands' own area, drawn
/// with few points a turn or many: the ribbon's joints are mitred
/// (shared/ribbon.wgsl), so a quad keeps the strand's width across its own
/// segment where the strand bends. The coil scene's curl against the same
/// curl on 128 segments: the ratio of the two darkenings must be the ratio
/// of the strands' areas (length times tapered width: the coarse polyline
/// cuts the turns' corners). Measured: 1.05x with the mitre, 0.61x
/// without; 1.00x with the fold correction.
pub fn a_coil_covers_as_much_with_few_points_as_with_many() -> Result<(), Failed> {
    let mut scene = CoilScene::new()?;
    let coarse = scene.coils.clone();
    let mut fine = coarse.clone();
    fine.strands.segments = coarse.strands.segments * 4;
    let options = scene.options;
    let (coarse_dark, fine_dark) = (
        scene.darkening(&coarse, &options)?,
        scene.darkening(&fine, &options)?,
    );
    let (coarse_area, fine_area) = (strand_area(&coarse)?, strand_area(&fine)?);
    let ratio = (coarse_dark / fine_dark.max(1e-6)) / (coarse_area / fine_area);
    println!(
        "darkening of the sky: {} segments {coarse_dark:.1}, {} segments {fine_dark:.1}; strand areas {coarse_area:.1} and {fine_area:.1} cm²; coverage per area {ratio:.3}x",
        coarse.strands.segments, fine.strands.segments
    );
    if fine_dark < 50.0 {
        return Err(format!("the fine coils darken the picture by only {fine_dark:.1}").into());
    }
    if !(0.92..=1.08).contains(&ratio) {
        return Err(format!(
            "coils on {} segments cover {ratio:.3}x what they cover on {} for their area (within 8%)",
            coarse.strands.segments, fine.strands.segments
        )
        .into());
    }
    Ok(())
}

/// A coil's coverage is its strands', whatever width its ribbons are drawn
/// at: where segments are as short on screen as the ribbon is wide, the
/// mitred quads fold over each other on every bend, and without the fold
/// correction (shared/ribbon.wgsl) the folds are drawn twice, more the
/// wider the ribbon. The coil scene drawn 1 and 2 pixels wide must darken
/// the picture alike (within 15%). Measured: 0.88x with the correction
/// (it takes a little too much out of wide folds), 1.25x without.
pub fn a_coil_covers_as_much_drawn_wide_as_narrow() -> Result<(), Failed> {
    let mut scene = CoilScene::new()?;
    let coils = scene.coils.clone();
    let narrow = RenderOptions {
        ribbon_pixels: 1.0,
        ..scene.options
    };
    let wide = RenderOptions {
        ribbon_pixels: 2.0,
        ..scene.options
    };
    let (narrow_dark, wide_dark) = (
        scene.darkening(&coils, &narrow)?,
        scene.darkening(&coils, &wide)?,
    );
    let ratio = wide_dark / narrow_dark.max(1e-6);
    println!(
        "darkening of the sky: ribbons 1 px {narrow_dark:.1}, 2 px {wide_dark:.1}: {ratio:.3}x"
    );
    if narrow_dark < 50.0 {
        return Err(format!("the coils darken the picture by only {narrow_dark:.1}").into());
    }
    if !(0.85..=1.15).contains(&ratio) {
        return Err(format!(
            "coils drawn 2 px wide cover {ratio:.3}x what they cover drawn 1 px wide (within 15%)"
        )
        .into());
    }
    Ok(())
}

/// The area of `preset`'s strands, cm²: each segment's length times its
/// width (tapered toward the tip as drawn and exported).
fn strand_area(preset: &Preset) -> Result<f32, Failed> {
    use hairmesh::generate::{generate, GeneratorInputs};
    let mesh = hairmesh::formats::preset_hair_mesh(preset)?;
    let inputs = GeneratorInputs::new(&mesh, preset);
    let vertices = generate(&inputs);
    let export = hairmesh::formats::StrandExport::new(preset, &inputs, &vertices);
    Ok(vertices
        .chunks(inputs.vertices_per_strand())
        .flat_map(|strand| strand.windows(2))
        .map(|pair| {
            let (a, b) = (
                glam::Vec3::from(pair[0].position),
                glam::Vec3::from(pair[1].position),
            );
            // The width is linear along the strand: its mean over the
            // segment is the mean of its ends'.
            a.distance(b) * 0.5 * (export.width(&pair[0]) + export.width(&pair[1]))
        })
        .sum())
}
