//! Tests that need a GPU adapter (lavapipe in CI): the WGSL kernel against
//! the CPU reference, `export --on gpu`, snapshot renders of every built-in
//! preset, and scenes (LOD, crowds, animation, the explicit baseline,
//! `bench`; in `gpu/scene.rs`). Without any adapter every test shows as *ignored*, with
//! the reason printed; it is never counted as passed.
//!
//! Snapshots: `tests/snapshots/<preset>.png`, compared under one threshold
//! ([`images_match`]); `UPDATE_SNAPSHOTS=1` rewrites them; a failure writes
//! `<preset>.new.png` and `<preset>.diff.png` beside the golden; under `CI`
//! the adapter must be a CPU one, so goldens stay comparable.

use glam::Vec3;
use hairmesh::generate::{generate, GeneratorInputs, StrandVertex};
use hairmesh::gpu::{GpuContext, GpuGenerator};
use hairmesh::headless::{parse_camera, render_preset};
use hairmesh::preset::{builtin_preset, builtin_presets, Preset};
use libtest_mimic::{Arguments, Failed, Trial};
use std::path::PathBuf;
use std::sync::OnceLock;

#[path = "gpu/dynamics.rs"]
mod dynamics;
#[path = "gpu/fallback.rs"]
mod fallback;
#[path = "gpu/groom.rs"]
mod groom;
#[path = "gpu/look.rs"]
mod look;
#[path = "gpu/scene.rs"]
mod scene;

fn context() -> &'static Result<GpuContext, String> {
    static CONTEXT: OnceLock<Result<GpuContext, String>> = OnceLock::new();
    CONTEXT.get_or_init(|| {
        if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
            std::env::set_var("XDG_RUNTIME_DIR", std::env::temp_dir());
        }
        pollster::block_on(GpuContext::headless()).map_err(|e| e.to_string())
    })
}

fn gpu() -> &'static GpuContext {
    context().as_ref().expect("trials run only with an adapter")
}

/// Strand count for GPU-vs-CPU comparisons: enough strands to touch every
/// face and clump, small enough for lavapipe.
const COMPARE_STRANDS: u32 = 1500;

fn compare(preset: Preset) -> Result<(), Failed> {
    compare_on_mesh(&hairmesh::formats::preset_hair_mesh(&preset)?, &preset)
}

/// Generates `preset` on `mesh` with both generators and compares them.
fn compare_on_mesh(mesh: &hairmesh::hairmesh::HairMesh, preset: &Preset) -> Result<(), Failed> {
    compare_inputs(&GeneratorInputs::new(mesh, preset), mesh)
}

/// `name`'s hair mesh as the dynamics leave it 0.4 s into a turn (the
/// tips swinging behind): both generators style it on the rest pose,
/// carry the styling onto it and keep it outside the head (`generate`'s
/// "Deformed hair").
fn compare_deformed(name: &str) -> Result<(), Failed> {
    use hairmesh::dynamics::{HeadMotion, Simulation};
    let mut preset = builtin_preset(name).unwrap();
    preset.strands.count = COMPARE_STRANDS;
    let rest = hairmesh::formats::preset_hair_mesh(&preset)?;
    let run = Simulation::run(
        &rest,
        preset.dynamics,
        HeadMotion::Turn,
        0.4,
        60.0,
        |_, _| {},
    );
    let moved = run.mesh();
    let inputs = GeneratorInputs::deformed(&rest, &moved, run.head(), run.body(), &preset);
    // The comparison covers points kept out of the head too.
    let free = GeneratorInputs {
        collider: None,
        ..inputs.clone()
    };
    let kept_out = (generate(&inputs).iter().zip(generate(&free)))
        .filter(|(kept, free)| kept.position != free.position)
        .count();
    if kept_out == 0 {
        return Err(format!("{name}: no strand point was kept out of the bust").into());
    }
    println!("{name}: {kept_out} strand points kept out of the bust");
    // Long hair lies on the shoulders and its strands, between columns
    // kept outside, pass up to 2 cm into them: pushing those out through
    // the curved blends of neck, shoulders and arms is ill-conditioned (a
    // 1e-5 cm nudge of the mesh moves the CPU's own wavy strands up to
    // 3.2e-3 cm, 5.8e-5 of the diagonal, and curly's 2.6e-4 cm, measured;
    // the twins differ by 3.9e-3 and 2.4e-4), so the twins are held to 5e-4
    // of the diagonal here, not 1e-4.
    let cpu = generate(&inputs);
    let ctx = gpu();
    let gpu_vertices = GpuGenerator::new(ctx)
        .generate(ctx, &inputs)?
        .read_back(ctx)?;
    compare_vertices_within(&cpu, &gpu_vertices, moved.bounding_box_diagonal(), 5e-4)
}

fn compare_inputs(
    inputs: &GeneratorInputs,
    mesh: &hairmesh::hairmesh::HairMesh,
) -> Result<(), Failed> {
    let cpu = generate(inputs);
    let ctx = gpu();
    let gpu_vertices = GpuGenerator::new(ctx)
        .generate(ctx, inputs)?
        .read_back(ctx)?;
    compare_vertices(&cpu, &gpu_vertices, mesh.bounding_box_diagonal())
}

/// Position tolerance: 1e-4 of the hair mesh's bounding-box diagonal
/// (about 4 micrometres here). f32 on both sides, but the GPU may fuse
/// multiply-adds and uses approximate pow/sin/cos/sqrt (a few ulp each);
/// through noise derivatives (x frequency ~50) and the clump formula's
/// 1/|p_c - p| this stays below ~1e-5 of the diagonal, so 1e-4 leaves a
/// margin while any real divergence (a wrong frame, a different noise cell)
/// moves vertices by whole amplitudes, 1e-2 of the diagonal and more.
fn compare_vertices(
    cpu: &[StrandVertex],
    gpu: &[StrandVertex],
    diagonal: f32,
) -> Result<(), Failed> {
    compare_vertices_within(cpu, gpu, diagonal, 1e-4)
}

/// [`compare_vertices`] with the position tolerance a `share` of the
/// `diagonal`.
fn compare_vertices_within(
    cpu: &[StrandVertex],
    gpu: &[StrandVertex],
    diagonal: f32,
    share: f32,
) -> Result<(), Failed> {
    if cpu.len() != gpu.len() {
        return Err(format!("{} CPU vertices vs {} GPU vertices", cpu.len(), gpu.len()).into());
    }
    let tolerance = share * diagonal;
    let mut worst = (0.0f32, 0usize);
    for (i, (c, g)) in cpu.iter().zip(gpu).enumerate() {
        let d = Vec3::from(c.position).distance(Vec3::from(g.position));
        if d.is_nan() || d > worst.0 {
            worst = (d, i);
        }
        if c.w != g.w || c.shade != g.shade {
            return Err(format!(
                "vertex {i}: w/shade differ ({}, {}) vs ({}, {})",
                c.w, c.shade, g.w, g.shade
            )
            .into());
        }
        // Tangents are unit vectors from differences of neighbouring
        // points ~1 cm apart: a 1e-4-diagonal position error tilts them by
        // ~1e-3 rad at most, so cos > 0.999 (0.045 rad) is a safe bound.
        let dot = Vec3::from(c.tangent).dot(Vec3::from(g.tangent));
        if dot.is_nan() || dot <= 0.999 {
            return Err(format!(
                "vertex {i}: tangents differ, {:?} vs {:?}",
                c.tangent, g.tangent
            )
            .into());
        }
    }
    if worst.0.is_nan() || worst.0 > tolerance {
        return Err(format!(
            "vertex {} differs by {} (tolerance {tolerance}): cpu {:?} gpu {:?}",
            worst.1, worst.0, cpu[worst.1].position, gpu[worst.1].position
        )
        .into());
    }
    println!(
        "worst position difference {:.3e} ({:.2e} of the diagonal)",
        worst.0,
        worst.0 / diagonal
    );
    Ok(())
}

/// Each operation alone on the long mesh, at a noticeable strength.
fn single_operations() -> Vec<(&'static str, Preset)> {
    let mut base = builtin_preset("straight").unwrap();
    base.strands.count = COMPARE_STRANDS;
    let with = |edit: fn(&mut Preset)| {
        let mut p = base.clone();
        edit(&mut p);
        p
    };
    vec![
        ("fuzz", with(|p| p.fuzz.amplitude = 0.8)),
        ("frizz", with(|p| p.frizz.amplitude = 0.6)),
        ("kink", with(|p| p.kink.amplitude = 0.5)),
        ("curl", with(|p| p.curl.amplitude = 0.7)),
        (
            "clump",
            with(|p| {
                p.clump.percentage = 1.0;
                p.clump.noise_amount = 0.03;
            }),
        ),
    ]
}

/// One threshold for every snapshot: at most 0.5% of the pixels may differ
/// by more than 8/255 in any channel. lavapipe renders byte-identically run
/// to run (MSAA included); the allowance absorbs a different LLVM code
/// generation on another CPU, while a changed look changes far more pixels.
fn images_match(golden: &image::RgbaImage, actual: &image::RgbaImage) -> (bool, f64) {
    if golden.dimensions() != actual.dimensions() {
        return (false, 1.0);
    }
    let differing = golden
        .pixels()
        .zip(actual.pixels())
        .filter(|(a, b)| a.0.iter().zip(b.0.iter()).any(|(x, y)| x.abs_diff(*y) > 8))
        .count();
    let fraction = differing as f64 / (golden.width() * golden.height()) as f64;
    (fraction <= 0.005, fraction)
}

fn difference_image(golden: &image::RgbaImage, actual: &image::RgbaImage) -> image::RgbaImage {
    image::RgbaImage::from_fn(actual.width(), actual.height(), |x, y| {
        let (a, b) = (golden.get_pixel(x, y), actual.get_pixel(x, y));
        let d =
            a.0.iter()
                .zip(b.0.iter())
                .map(|(p, q)| p.abs_diff(*q))
                .max()
                .unwrap();
        image::Rgba([d.saturating_mul(4), 0, 0, 255])
    })
}

/// The snapshot size, camera and strand count: 10 000 strands keep every
/// look's shape and colour at 200 px, and on lavapipe a render's time
/// follows its strands (20 000 took 11 s a look).
pub const SNAPSHOT_SIZE: (u32, u32) = (200, 200);
pub const SNAPSHOT_STRANDS: u32 = 10_000;

fn snapshot(name: &str) -> Result<(), Failed> {
    let ctx = gpu();
    if std::env::var_os("CI").is_some() && !ctx.is_cpu() {
        return Err(format!(
            "under CI the snapshots must be rendered on a CPU adapter (lavapipe), got {}",
            ctx.describe()
        )
        .into());
    }
    let mut preset = builtin_preset(name).unwrap();
    preset.strands.count = SNAPSHOT_STRANDS;
    let actual = render_preset(&preset, SNAPSHOT_SIZE, parse_camera("three-quarter")?)?;
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/snapshots");
    let golden_path = dir.join(format!("{name}.png"));
    if std::env::var_os("UPDATE_SNAPSHOTS").is_some() {
        actual.save(&golden_path)?;
        return Ok(());
    }
    let new_path = dir.join(format!("{name}.new.png"));
    let golden = match image::open(&golden_path) {
        Ok(image) => image.to_rgba8(),
        Err(e) => {
            actual.save(&new_path)?;
            return Err(format!(
                "no golden {} ({e}); wrote {}; run with UPDATE_SNAPSHOTS=1 to accept it",
                golden_path.display(),
                new_path.display()
            )
            .into());
        }
    };
    let (ok, fraction) = images_match(&golden, &actual);
    if !ok {
        actual.save(&new_path)?;
        let diff_path = dir.join(format!("{name}.diff.png"));
        difference_image(&golden, &actual).save(&diff_path)?;
        return Err(format!(
            "{name}: {:.2}% of pixels differ (allowed 0.5%); wrote {} and {}",
            fraction * 100.0,
            new_path.display(),
            diff_path.display()
        )
        .into());
    }
    Ok(())
}

fn export_on_gpu_matches_cpu() -> Result<(), Failed> {
    let dir = std::env::temp_dir().join(format!("hairmesh-gpu-{}", std::process::id()));
    std::fs::create_dir_all(&dir)?;
    let mut files = Vec::new();
    for on in ["cpu", "gpu"] {
        let path = dir.join(format!("{on}.hair"));
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_hairmesh"))
            .args([
                "export",
                "--preset",
                "curly",
                "--set",
                "strands.count=800",
                "--on",
                on,
                "--out",
            ])
            .arg(&path)
            .output()?;
        if !out.status.success() {
            return Err(format!(
                "export --on {on} failed: {}",
                String::from_utf8_lossy(&out.stderr)
            )
            .into());
        }
        files.push(std::fs::read(&path)?);
    }
    if files[0].len() != files[1].len() || files[0][..128] != files[1][..128] {
        return Err("the two exports differ in size or header".into());
    }
    let floats = |bytes: &[u8]| -> Vec<f32> {
        bytes[128..]
            .chunks_exact(4)
            .map(|c| f32::from_le_bytes(c.try_into().unwrap()))
            .collect()
    };
    let (cpu, gpu) = (floats(&files[0]), floats(&files[1]));
    let worst = cpu
        .iter()
        .zip(&gpu)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f32::max);
    // 1e-4 of the bob's ~35 cm diagonal, as in compare_vertices.
    if worst > 3.5e-3 {
        return Err(format!("exports differ by up to {worst} cm").into());
    }
    Ok(())
}

/// A fresh directory under the system's temporary directory.
fn scratch_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("hairmesh-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    dir
}

/// Runs `hairmesh render ARGS --out TMP.png` and reads the image, which
/// must be `size` pixels.
fn render_with_cli(args: &[&str], size: (u32, u32)) -> Result<image::RgbaImage, Failed> {
    let path = std::env::temp_dir().join(format!(
        "hairmesh-render-{}-{}.png",
        std::process::id(),
        args.join("_").replace(['/', '='], "-")
    ));
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_hairmesh"))
        .arg("render")
        .args(args)
        .arg("--out")
        .arg(&path)
        .output()?;
    if !out.status.success() {
        return Err(format!("render failed: {}", String::from_utf8_lossy(&out.stderr)).into());
    }
    let image = image::open(&path)?.to_rgba8();
    let _ = std::fs::remove_file(&path);
    if image.dimensions() != size {
        return Err(format!("wrong size {:?}", image.dimensions()).into());
    }
    Ok(image)
}

fn render_cli_writes_a_png() -> Result<(), Failed> {
    let image = render_with_cli(
        &["--set", "strands.count=5000", "--size", "96x64"],
        (96, 64),
    )?;
    // Hair pixels: the centre column holds some brownish (red > blue) pixels
    // that are not the grey backdrop.
    let hair = image
        .pixels()
        .filter(|p| p.0[0] as i32 - p.0[2] as i32 > 20)
        .count();
    if hair < 200 {
        return Err(format!("only {hair} hair-coloured pixels").into());
    }
    Ok(())
}

/// A look generated in several dispatches (as one too big for a buffer
/// is) gives the strands of one dispatch, bit for bit and in order.
fn a_look_split_across_dispatches_is_the_same_strands() -> Result<(), Failed> {
    let ctx = gpu();
    let mut preset = builtin_preset("curly").unwrap();
    preset.strands.count = COMPARE_STRANDS;
    let inputs = GeneratorInputs::new(&hairmesh::formats::preset_hair_mesh(&preset)?, &preset);
    let generator = GpuGenerator::new(ctx);
    let whole = generator.generate(ctx, &inputs)?.read_back(ctx)?;
    let total = whole.len() as u64;
    // Not a multiple of a strand's vertices: faces split part way.
    let split = generator.generate_and_read_back(ctx, &inputs, total / 5 + 7)?;
    if split.len() != whole.len() {
        return Err(format!("{} vertices split, {} whole", split.len(), whole.len()).into());
    }
    if let Some(i) = (0..whole.len()).find(|&i| whole[i] != split[i]) {
        return Err(format!("vertex {i}: {:?} split, {:?} whole", split[i], whole[i]).into());
    }
    // A strand cannot be split: named, not drawn wrong.
    let err = generator
        .generate_and_read_back(ctx, &inputs, 10)
        .expect_err("a strand has more than 10 vertices");
    if !err.to_string().contains("one strand has") {
        return Err(format!("unexpected error: {err}").into());
    }
    Ok(())
}

/// The deep opacity maps of the key and of the studio's rim fill with hair
/// opacity (so hair shadows hair from both), and the light passes draw real
/// strands (their stride is set).
fn hair_shadows_hair() -> Result<(), Failed> {
    use hairmesh::gpu::renderer::COLOR_FORMAT;
    use hairmesh::gpu::{RenderSettings, Renderer};
    let ctx = gpu();
    let mut preset = builtin_preset("straight").unwrap();
    preset.strands.count = 20_000;
    let mesh = hairmesh::formats::preset_hair_mesh(&preset)?;
    let strands = GpuGenerator::new(ctx).generate(ctx, &GeneratorInputs::new(&mesh, &preset))?;
    let renderer = Renderer::new(ctx, COLOR_FORMAT);
    let bounds = hairmesh::camera::scene_bounds(&mesh);
    let settings = RenderSettings::new(
        64,
        64,
        hairmesh::camera::OrbitCamera::framing(bounds, 35.0, 10.0, 1.0),
        bounds,
    );
    renderer.render_to_image(ctx, &strands, &settings)?;
    // The hair covers a good part of each light's view of the scene box.
    let [key, rim] = renderer.opacity_coverage(ctx)?;
    println!("deep opacity maps holding hair: key {key:.3}, rim {rim:.3}");
    for (light, coverage) in [("key", key), ("rim", rim)] {
        if coverage < 0.05 {
            return Err(format!(
                "only {:.1}% of the {light}'s deep opacity map holds hair",
                coverage * 100.0
            )
            .into());
        }
    }
    Ok(())
}

fn main() {
    let mut args = Arguments::from_args();
    // lavapipe spreads each draw over every core already: trials one at a
    // time take about as long and hold one scene's memory, not several.
    args.test_threads.get_or_insert(1);
    let mut trials = Vec::new();
    for (name, _) in builtin_presets() {
        trials.push(timed_test(format!("gpu_equals_cpu::{name}"), move || {
            let mut preset = builtin_preset(name).unwrap();
            preset.strands.count = COMPARE_STRANDS;
            compare(preset)
        }));
    }
    for (name, preset) in single_operations() {
        trials.push(timed_test(
            format!("gpu_equals_cpu::only_{name}"),
            move || compare(preset),
        ));
    }
    trials.push(timed_test("gpu_equals_cpu::triangles", || {
        let mut preset = builtin_preset("coily").unwrap();
        preset.strands.count = COMPARE_STRANDS;
        compare_on_mesh(
            &triangulated(&hairmesh::formats::preset_hair_mesh(&preset)?),
            &preset,
        )
    }));
    for name in ["wavy", "curly"] {
        trials.push(timed_test(
            format!("gpu_equals_cpu::deformed_{name}"),
            move || compare_deformed(name),
        ));
    }
    trials.push(timed_test(
        "export_on_gpu_matches_cpu",
        export_on_gpu_matches_cpu,
    ));
    trials.push(timed_test(
        "a_look_split_across_dispatches_is_the_same_strands",
        a_look_split_across_dispatches_is_the_same_strands,
    ));
    trials.push(timed_test(
        "render_cli_writes_a_png",
        render_cli_writes_a_png,
    ));
    trials.push(timed_test("hair_shadows_hair", hair_shadows_hair));
    trials.push(timed_test(
        "lod::keeps_covered_area",
        scene::lod_keeps_covered_area,
    ));
    trials.push(timed_test(
        "lod::small_camera_step_changes_little",
        scene::lod_small_camera_step_changes_little,
    ));
    trials.push(timed_test(
        "crowd::fixed_dispatches_and_draws",
        scene::crowd_renders_in_fixed_dispatches_and_draws,
    ));
    trials.push(timed_test(
        "crowd::busts_are_drawn_coarser_and_look_the_same",
        scene::crowd_busts_are_drawn_coarser_and_look_the_same,
    ));
    trials.push(timed_test(
        "crowd::kept_shadows_follow_the_busts_levels",
        scene::kept_shadows_follow_the_busts_levels,
    ));
    trials.push(timed_test(
        "crowd::render_cli",
        scene::render_cli_draws_a_crowd,
    ));
    trials.push(timed_test(
        "animation::regenerates_the_same_strands",
        scene::animation_regenerates_the_same_strands,
    ));
    trials.push(timed_test(
        "dynamics::simulate_draws_the_motion_and_render_draws_its_moment",
        scene::simulate_draws_the_motion_and_render_draws_its_moment,
    ));
    trials.push(timed_test(
        "dynamics::gpu_simulation_is_the_cpu_twin",
        dynamics::gpu_simulation_is_the_cpu_twin,
    ));
    trials.push(timed_test(
        "dynamics::scene_dynamics_on_the_gpu_draw_what_the_cpu_draws",
        dynamics::scene_dynamics_on_the_gpu_draw_what_the_cpu_draws,
    ));
    trials.push(timed_test(
        "explicit::draws_the_same_picture",
        scene::explicit_baseline_draws_the_same_picture,
    ));
    trials.push(timed_test("bench::reports_json", scene::bench_reports_json));
    trials.push(timed_test(
        "look::melanin_darkens_hair",
        look::melanin_darkens_hair,
    ));
    trials.push(timed_test(
        "look::redness_reddens_hair",
        look::redness_reddens_hair,
    ));
    trials.push(timed_test(
        "look::roughness_variation_breaks_the_highlight_into_strands",
        look::roughness_variation_breaks_the_highlight_into_strands,
    ));
    trials.push(timed_test(
        "look::cuticle_tilt_variation_breaks_the_highlight_into_strands",
        look::cuticle_tilt_variation_breaks_the_highlight_into_strands,
    ));
    trials.push(timed_test(
        "look::backlit_blond_glows_at_the_silhouette",
        look::backlit_blond_glows_at_the_silhouette,
    ));
    trials.push(timed_test(
        "look::the_lighting_contract_holds_in_pixels",
        look::the_lighting_contract_holds_in_pixels,
    ));
    trials.push(timed_test(
        "groom::hair_and_usda_of_one_look_draw_the_same_picture",
        groom::hair_and_usda_of_one_look_draw_the_same_picture,
    ));
    trials.push(timed_test(
        "groom::an_exported_look_drawn_as_a_groom_covers_the_looks_pixels",
        groom::an_exported_look_drawn_as_a_groom_covers_the_looks_pixels,
    ));
    trials.push(timed_test(
        "fallback::one_look_covers_the_main_renderers_pixels",
        || fallback::covers_what_the_main_renderer_covers(1),
    ));
    trials.push(timed_test(
        "fallback::a_crowd_covers_the_main_renderers_pixels",
        || fallback::covers_what_the_main_renderer_covers(12),
    ));
    trials.push(timed_test(
        "groom::a_hair_mesh_picture_shows_its_columns_and_layers",
        groom::a_hair_mesh_picture_shows_its_columns_and_layers,
    ));
    trials.push(timed_test(
        "look::a_coil_covers_as_much_with_few_points_as_with_many",
        look::a_coil_covers_as_much_with_few_points_as_with_many,
    ));
    trials.push(timed_test(
        "look::a_coil_covers_as_much_drawn_wide_as_narrow",
        look::a_coil_covers_as_much_drawn_wide_as_narrow,
    ));
    // Anti-aliasing renders a look five times, two of them 1024 px: every
    // run measures the look closest to the limits with fewer strands (see
    // look::AA_CHECKED_STRANDS); every look at its own count runs with
    // `-- --ignored`, and `hairmesh aa --all` prints the table for every
    // look (the Renderer docs page).
    trials.push(timed_test(
        format!(
            "look::antialiasing::{}_at_{}_strands",
            look::AA_CHECKED_LOOK,
            look::AA_CHECKED_STRANDS
        ),
        || look::antialiasing(look::AA_CHECKED_LOOK, Some(look::AA_CHECKED_STRANDS)),
    ));
    for (name, _) in builtin_presets() {
        let trial = timed_test(format!("look::antialiasing::{name}"), move || {
            look::antialiasing(name, None)
        });
        trials.push(trial.with_ignored_flag(true));
    }
    for (name, _) in builtin_presets() {
        trials.push(timed_test(format!("snapshot::{name}"), move || {
            snapshot(name)
        }));
    }
    if let Err(reason) = context() {
        println!("GPU tests ignored: {reason}");
        trials = trials
            .into_iter()
            .map(|t| t.with_ignored_flag(true))
            .collect();
    } else {
        println!("GPU tests on {}", gpu().describe());
    }
    libtest_mimic::run(&args, trials).exit();
}

/// A trial that prints its wall time when it ends: the figures that size
/// what CI runs (see the testing docs page).
fn timed_test(
    name: impl Into<String>,
    runner: impl FnOnce() -> Result<(), Failed> + Send + 'static,
) -> Trial {
    let name = name.into();
    Trial::test(name.clone(), move || {
        let start = std::time::Instant::now();
        let result = runner();
        println!("time {name}: {:.1} s", start.elapsed().as_secs_f64());
        result
    })
}

/// The same hair mesh with every quad split into two triangles.
fn triangulated(mesh: &hairmesh::hairmesh::HairMesh) -> hairmesh::hairmesh::HairMesh {
    use hairmesh::hairmesh::NO_CORNER;
    let faces = mesh
        .faces
        .iter()
        .flat_map(|f| {
            if f[3] == NO_CORNER {
                vec![*f]
            } else {
                vec![[f[0], f[1], f[2], NO_CORNER], [f[0], f[2], f[3], NO_CORNER]]
            }
        })
        .collect();
    hairmesh::hairmesh::HairMesh::new("triangulated", faces, mesh.uv.clone(), mesh.layers.clone())
        .unwrap()
}
