//! GPU tests of scenes: level of detail on screen, crowds in a fixed number
//! of dispatches and draws, animation regenerating the same strands, the
//! explicit baseline drawing the same picture, and `hairmesh bench`.

use super::{compare_vertices, gpu, images_match};
use glam::Vec3;
use hairmesh::camera::OrbitCamera;
use hairmesh::generate::{generate, GeneratorInputs};
use hairmesh::gpu::renderer::COLOR_FORMAT;
use hairmesh::gpu::{FrameOptions, GpuGenerator, RenderSettings, Renderer, SceneFrame, StrandMode};
use hairmesh::lod::{level_count, LodSettings};
use hairmesh::preset::{builtin_preset, Preset};
use hairmesh::scene::{Motion, Scene};
use libtest_mimic::Failed;

struct Setup {
    generator: GpuGenerator,
    renderer: Renderer,
    frame: SceneFrame,
}

fn setup(scene: Scene, mode: StrandMode) -> Result<Setup, Failed> {
    let ctx = gpu();
    let generator = GpuGenerator::new(ctx);
    let mut renderer = Renderer::new(ctx, COLOR_FORMAT);
    let frame = SceneFrame::new(ctx, &generator, &mut renderer, scene, mode)?;
    Ok(Setup {
        generator,
        renderer,
        frame,
    })
}

impl Setup {
    fn render(
        &mut self,
        size: u32,
        camera: OrbitCamera,
        options: FrameOptions,
    ) -> Result<image::RgbaImage, Failed> {
        let settings = RenderSettings::new(size, size, camera, self.frame.scene.bounds());
        let pixels = self.frame.render_to_image(
            gpu(),
            &self.generator,
            &mut self.renderer,
            &settings,
            &options,
        )?;
        Ok(image::RgbaImage::from_raw(size, size, pixels).ok_or("short image")?)
    }
}

fn still(lod: Option<LodSettings>) -> FrameOptions {
    FrameOptions {
        time: 0.0,
        motion: Motion::STILL,
        lod,
    }
}

/// A look with green hair, so that hair pixels are told apart from skin
/// and backdrop by colour alone.
fn green(name: &str, strands: u32) -> Preset {
    let mut preset = builtin_preset(name).unwrap();
    preset.strands.count = strands;
    preset.shading.color = Some([0.1, 0.8, 0.1]);
    preset
}

fn hair_pixels(image: &image::RgbaImage) -> usize {
    image
        .pixels()
        .filter(|p| {
            let [r, g, b, _] = p.0.map(|c| c as i32);
            g > r + 12 && g > b + 12
        })
        .count()
}

fn mean_difference(a: &image::RgbaImage, b: &image::RgbaImage) -> f64 {
    let total: u64 = a
        .as_raw()
        .iter()
        .zip(b.as_raw())
        .map(|(x, y)| x.abs_diff(*y) as u64)
        .sum();
    total as f64 / a.as_raw().len() as f64 / 255.0
}

/// Strands of the LOD trials: enough for LOD to thin them out from
/// close-up to far away (lavapipe's time follows the strands drawn).
const LOD_STRANDS: u32 = 6_000;

/// From close-up to far away, LOD draws far fewer strands yet covers
/// within 10% of the pixels the full hair covers.
pub fn lod_keeps_covered_area() -> Result<(), Failed> {
    let preset = green("straight", LOD_STRANDS);
    let mut setup = setup(Scene::single(&preset)?, StrandMode::OnTheFly)?;
    let bounds = setup.frame.scene.bounds();
    let mut far_strands = u32::MAX;
    for zoom in [1.6f32, 0.8, 0.4, 0.2] {
        let camera = OrbitCamera::focused(bounds, 25.0, 10.0, zoom);
        let full = hair_pixels(&setup.render(200, camera, still(None))?);
        let lod = hair_pixels(&setup.render(200, camera, still(Some(LodSettings::default())))?);
        let drawn = setup.frame.stats.strands;
        let change = (lod as f64 - full as f64) / full as f64;
        println!(
            "zoom {zoom}: {drawn} of {LOD_STRANDS} strands, hair pixels {lod} vs {full} ({:+.1}%)",
            change * 100.0
        );
        if full < 50 {
            return Err(format!("only {full} hair pixels at zoom {zoom}").into());
        }
        if change.abs() > 0.10 {
            return Err(format!(
                "at zoom {zoom} LOD covers {lod} pixels where the full hair covers {full} ({:+.1}%)",
                change * 100.0
            )
            .into());
        }
        far_strands = drawn;
    }
    if far_strands * 3 > LOD_STRANDS {
        return Err(
            format!("far away LOD still draws {far_strands} of {LOD_STRANDS} strands").into(),
        );
    }
    Ok(())
}

/// A 3% dolly changes the LOD image no more than it changes the full one
/// (with a little slack): bundles do not pop between levels.
pub fn lod_small_camera_step_changes_little() -> Result<(), Failed> {
    let preset = green("wavy", LOD_STRANDS);
    let mut setup = setup(Scene::single(&preset)?, StrandMode::OnTheFly)?;
    let bounds = setup.frame.scene.bounds();
    let near = OrbitCamera::focused(bounds, 25.0, 10.0, 0.5);
    let mut far = near;
    far.distance *= 1.03;
    let lod = Some(LodSettings::default());
    let lod_change = mean_difference(
        &setup.render(200, near, still(lod))?,
        &setup.render(200, far, still(lod))?,
    );
    let strands = setup.frame.stats.strands;
    let full_change = mean_difference(
        &setup.render(200, near, still(None))?,
        &setup.render(200, far, still(None))?,
    );
    println!("LOD ({strands} strands) mean change {lod_change:.5}, full {full_change:.5}");
    if strands >= LOD_STRANDS {
        return Err("LOD is not active at this distance; the test would show nothing".into());
    }
    if lod_change > 1.5 * full_change + 0.002 {
        return Err(format!(
            "a small camera step changes the LOD image by {lod_change:.5}, the full one by {full_change:.5}"
        )
        .into());
    }
    Ok(())
}

/// 3 or 40 characters: one dispatch, one head draw per pass and level of
/// detail and at most one hair draw per level in each pass (counted as
/// recorded); the crowd shows up in the image.
pub fn crowd_renders_in_fixed_dispatches_and_draws() -> Result<(), Failed> {
    let mut preset = builtin_preset("wavy").unwrap();
    preset.strands.count = 150;
    for count in [3u32, 40] {
        let mut setup = setup(Scene::crowd(count, &preset)?, StrandMode::OnTheFly)?;
        let camera = hairmesh::gpu::frame::scene_camera(&setup.frame.scene, 20.0, 12.0, 1.0);
        let options = FrameOptions {
            time: 1.5,
            motion: Motion::DEFAULT,
            lod: Some(LodSettings::default()),
        };
        let image = setup.render(160, camera, options)?;
        let stats = setup.frame.stats;
        println!("{count} characters: {stats:?}");
        // Under the studio rig five passes draw hair (light depth and deep
        // opacity for the key and for the rim, then the camera), three the
        // heads (the key's and the rim's head shadow, the camera), once for
        // each of the busts' levels of detail in the frame; one dispatch
        // generates everything.
        let levels = level_count(preset.strands.segments);
        let bust_levels = hairmesh::head::BUST_LEVEL_CELLS.len() as u32;
        if stats.dispatches != 1
            || stats.head_draws % 3 != 0
            || stats.head_draws > 3 * bust_levels
            || stats.hair_draws != 5 * stats.hair_draws_per_pass
            || stats.hair_draws_per_pass > levels
            || stats.hair_draws_per_pass == 0
        {
            return Err(format!("{count} characters took {stats:?}").into());
        }
        let corner = *image.get_pixel(0, 0);
        let busy = image
            .pixels()
            .filter(|p| p.0.iter().zip(corner.0).any(|(a, b)| a.abs_diff(b) > 30))
            .count();
        if busy * 50 < image.as_raw().len() / 4 {
            return Err(format!("the crowd of {count} covers only {busy} pixels").into());
        }
    }
    Ok(())
}

/// Ten characters: the far busts are drawn at coarser levels of detail
/// (more head draws than one level's three), and the picture is within
/// 2/255 on average of every bust drawn at its finest; a single character
/// close up is drawn at its finest.
pub fn crowd_busts_are_drawn_coarser_and_look_the_same() -> Result<(), Failed> {
    let mut preset = builtin_preset("wavy").unwrap();
    preset.strands.count = 150;
    let mut crowd = setup(Scene::crowd(10, &preset)?, StrandMode::OnTheFly)?;
    let camera = hairmesh::gpu::frame::scene_camera(&crowd.frame.scene, 20.0, 12.0, 1.0);
    let lod = Some(LodSettings::default());
    let by_size = crowd.render(192, camera, still(lod))?;
    let by_size_draws = crowd.frame.stats.head_draws;
    crowd.renderer.set_bust_cell_pixels(0.0);
    let finest = crowd.render(192, camera, still(lod))?;
    let finest_draws = crowd.frame.stats.head_draws;
    let difference = mean_difference(&by_size, &finest);
    println!("head draws {by_size_draws} by size, {finest_draws} finest; mean difference {difference:.5}");
    if by_size_draws <= 3 || finest_draws != 3 {
        return Err(format!(
            "head draws {by_size_draws} by size, {finest_draws} finest: the crowd's busts are not drawn coarser"
        )
        .into());
    }
    if difference > 2.0 / 255.0 {
        return Err(format!("the coarser busts change the picture by {difference:.5}").into());
    }
    let mut single = setup(Scene::single(&preset)?, StrandMode::OnTheFly)?;
    let close = OrbitCamera::focused(single.frame.scene.bounds(), 25.0, 10.0, 1.0);
    single.render(256, close, still(lod))?;
    if single.frame.stats.head_draws != 3 {
        return Err(format!(
            "a close bust took {} head draws, not its finest level's 3",
            single.frame.stats.head_draws
        )
        .into());
    }
    Ok(())
}

/// A viewer that keeps its shadows between frames (only the camera moved)
/// still gets shadows cast at the levels its busts are drawn at: zoomed in
/// from far away (the bust drawn at its coarsest, then at its finest), the
/// frame that was told to keep them is the frame that redraws them.
pub fn kept_shadows_follow_the_busts_levels() -> Result<(), Failed> {
    let mut preset = builtin_preset("wavy").unwrap();
    preset.strands.count = 300;
    let mut single = setup(Scene::single(&preset)?, StrandMode::OnTheFly)?;
    let bounds = single.frame.scene.bounds();
    // Hair LOD off: the strands, and with them the hair's own maps, are
    // the same at both distances; only the bust's level changes.
    let options = still(None);
    let mut frame = |camera: OrbitCamera, keep_shadows: bool| -> Result<Vec<u8>, Failed> {
        let settings = RenderSettings::new(160, 160, camera, bounds);
        let Setup {
            generator,
            renderer,
            frame,
        } = &mut single;
        let image = frame.render_keeping_shadows(
            gpu(),
            generator,
            renderer,
            &settings,
            &options,
            keep_shadows,
        )?;
        Ok(image)
    };
    let far = OrbitCamera::focused(bounds, 25.0, 10.0, 0.12);
    let near = OrbitCamera::focused(bounds, 25.0, 10.0, 1.0);
    frame(far, false)?;
    let kept = frame(near, true)?;
    let redrawn = frame(near, false)?;
    let differing = kept.iter().zip(&redrawn).filter(|(a, b)| a != b).count();
    println!("{differing} bytes differ between the kept and the redrawn shadows");
    if differing > 0 {
        return Err(format!(
            "zoomed in, kept shadows differ from redrawn ones in {differing} bytes"
        )
        .into());
    }
    Ok(())
}

/// Animated: the strands the kernel regenerates from the moved hair mesh
/// are the CPU reference's strands of that mesh (same roots, same random
/// numbers: the styling stays attached), and a head turn alone moves every
/// vertex rigidly with the head.
pub fn animation_regenerates_the_same_strands() -> Result<(), Failed> {
    let ctx = gpu();
    let mut preset = builtin_preset("curly").unwrap();
    preset.strands.count = 800;
    let scene = Scene::single(&preset)?;
    let rest = scene.characters[0].mesh.clone();
    let diagonal = rest.bounding_box_diagonal();
    let reference = |motion: Motion, time: f32| {
        generate(&GeneratorInputs::posed(
            &rest,
            &scene.posed_mesh(0, time, motion),
            &preset,
        ))
    };
    let mut setup = setup(scene.clone(), StrandMode::OnTheFly)?;
    let camera = OrbitCamera::focused(scene.bounds(), 0.0, 0.0, 1.0);
    for (motion, time) in [(Motion::DEFAULT, 1.3f32), (Motion::DEFAULT, 4.2)] {
        setup.render(
            32,
            camera,
            FrameOptions {
                time,
                motion,
                lod: None,
            },
        )?;
        let gpu_vertices = setup.frame.strands.read_back(ctx)?;
        compare_vertices(&reference(motion, time), &gpu_vertices, diagonal)?;
    }
    // Head turn only: rigid motion of the rest strands.
    let turn = Motion {
        head_turn_degrees: 20.0,
        sway_cm: 0.0,
    };
    let at_rest = reference(Motion::STILL, 0.0);
    setup.render(
        32,
        camera,
        FrameOptions {
            time: 2.0,
            motion: turn,
            lod: None,
        },
    )?;
    let turned = setup.frame.strands.read_back(ctx)?;
    let head = scene.head_transform(0, 2.0, turn);
    let worst = at_rest
        .iter()
        .zip(&turned)
        .map(|(a, b)| {
            head.transform_point3(Vec3::from(a.position))
                .distance(Vec3::from(b.position))
        })
        .fold(0.0f32, f32::max);
    println!(
        "head turn: worst deviation from rigid {:.2e} of the diagonal",
        worst / diagonal
    );
    if worst > 1e-4 * diagonal {
        return Err(format!("a head turn moved strands by {worst} off the rigid motion").into());
    }
    Ok(())
}

/// The explicit baseline draws exactly the on-the-fly picture at full
/// detail, and the same picture (snapshot threshold) with LOD.
pub fn explicit_baseline_draws_the_same_picture() -> Result<(), Failed> {
    let mut preset = builtin_preset("wavy").unwrap();
    preset.strands.count = 4000;
    let scene = Scene::single(&preset)?;
    let bounds = scene.bounds();
    let mut on_the_fly = setup(scene.clone(), StrandMode::OnTheFly)?;
    let mut explicit = setup(scene, StrandMode::Explicit)?;
    let close = OrbitCamera::focused(bounds, 25.0, 10.0, 1.0);
    let a = on_the_fly.render(160, close, still(None))?;
    let b = explicit.render(160, close, still(None))?;
    if a != b {
        let (_, fraction) = images_match(&a, &b);
        return Err(format!(
            "explicit differs from on the fly at full detail ({:.2}% of pixels)",
            fraction * 100.0
        )
        .into());
    }
    let far = OrbitCamera::focused(bounds, 25.0, 10.0, 0.4);
    let lod = still(Some(LodSettings::default()));
    let a = on_the_fly.render(160, far, lod)?;
    let b = explicit.render(160, far, lod)?;
    if on_the_fly.frame.stats.strands != explicit.frame.stats.strands {
        return Err("the two modes drew different strands".into());
    }
    let (same, fraction) = images_match(&a, &b);
    println!("with LOD: {:.2}% of pixels differ", fraction * 100.0);
    if !same {
        return Err(format!(
            "with LOD the pictures differ in {:.2}% of pixels",
            fraction * 100.0
        )
        .into());
    }
    Ok(())
}

/// `hairmesh render --scene crowd` writes the crowd.
pub fn render_cli_draws_a_crowd() -> Result<(), Failed> {
    let args = [
        "--scene",
        "crowd",
        "--characters",
        "12",
        "--time",
        "2.5",
        "--set",
        "strands.count=200",
        "--size",
        "160x90",
    ];
    let image = super::render_with_cli(&args, (160, 90))?;
    let corner = *image.get_pixel(0, 0);
    if image.pixels().all(|p| *p == corner) {
        return Err("the crowd image is blank".into());
    }
    Ok(())
}

/// `hairmesh bench --json` reports every key of every case.
pub fn bench_reports_json() -> Result<(), Failed> {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_hairmesh"))
        .args([
            "bench",
            "--quick",
            "--json",
            "--characters",
            "1,2",
            "--frames",
            "2",
            "--strands",
            "100",
        ])
        .output()?;
    if !out.status.success() {
        return Err(format!("bench failed: {}", String::from_utf8_lossy(&out.stderr)).into());
    }
    let report: serde_json::Value = serde_json::from_slice(&out.stdout)?;
    for key in ["adapter", "timer"] {
        if report[key].as_str().is_none_or(|s| s.is_empty()) {
            return Err(format!("no {key} in {report}").into());
        }
    }
    let (mesh, explicit) = (
        report["hair_mesh_bytes"].as_u64(),
        report["explicit_bytes"].as_u64(),
    );
    if mesh.is_none_or(|b| b == 0) || explicit != Some(100 * 17 * 32) {
        return Err(format!("bytes: hair mesh {mesh:?}, explicit {explicit:?}").into());
    }
    if !report["write_limit_ms"].as_f64().is_some_and(|t| t > 0.0) {
        return Err("no write_limit_ms".into());
    }
    let simulation = report["simulation"].as_array().ok_or("no simulation")?;
    let particles: Vec<u64> = simulation
        .iter()
        .map(|s| s["particles"].as_u64().unwrap_or(0))
        .collect();
    if simulation.len() != 2 || particles[1] <= particles[0] || particles[0] == 0 {
        return Err(format!("simulation cases {simulation:?}").into());
    }
    for s in simulation {
        let share = s["share_of_frame"].as_f64().unwrap_or(-1.0);
        let positive = |key: &str| s[key]["median"].as_f64().is_some_and(|t| t > 0.0);
        if !positive("step_ms") || !positive("gpu_step_ms") || !(0.0..1.0).contains(&share) {
            return Err(format!("malformed simulation case {s}").into());
        }
    }
    let cases = report["cases"].as_array().ok_or("no cases")?;
    if cases.len() != 8 {
        return Err(format!("{} cases, expected 2 crowds x 2 LOD x 2 modes", cases.len()).into());
    }
    for case in cases {
        for key in ["generate_ms", "draw_ms", "frame_ms"] {
            if !case[key]
                .as_f64()
                .is_some_and(|t| t.is_finite() && t >= 0.0)
            {
                return Err(format!("case {case} has no {key}").into());
            }
        }
        let mode = case["mode"].as_str().unwrap_or("");
        if !["on_the_fly", "explicit"].contains(&mode)
            || case["characters"].as_u64().is_none()
            || case["lod"].as_bool().is_none()
            || case["strands"].as_u64().is_none_or(|s| s == 0)
            || case["vertices"].as_u64().is_none_or(|v| v == 0)
        {
            return Err(format!("malformed case {case}").into());
        }
    }
    Ok(())
}

/// `simulate --frames --animation` draws the motion: the pictures change
/// as the head turns, the animation holds every fifteenth of a second, and
/// `render --time T --motion M` draws simulate's picture at T, pixel for
/// pixel (one simulation, however it is asked for).
pub fn simulate_draws_the_motion_and_render_draws_its_moment() -> Result<(), Failed> {
    let dir = super::scratch_dir("simulate-frames");
    let look = ["--preset", "straight", "--set", "strands.count=1500"];
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_hairmesh"))
        .arg("simulate")
        .args(look)
        .args(["--motion", "turn", "--seconds", "0.5", "--every", "0.5"])
        .args(["--size", "64x64", "--frames"])
        .arg(&dir)
        .arg("--animation")
        .arg(dir.join("turn.png"))
        .output()?;
    if !out.status.success() {
        return Err(format!("simulate failed: {}", String::from_utf8_lossy(&out.stderr)).into());
    }
    let at_rest = image::open(dir.join("frame-00000.png"))?.to_rgba8();
    let turned = image::open(dir.join("frame-00030.png"))?.to_rgba8();
    let changed = 255.0 * mean_difference(&at_rest, &turned);
    if changed < 2.0 {
        return Err(format!("the turn changes the picture by only {changed:.2}/255").into());
    }
    // 0 to 0.5 s at 15 pictures a second: 8 pictures, each 66 ms.
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(
        dir.join("turn.png"),
    )?));
    let reader = decoder.read_info()?;
    let control = reader
        .info()
        .animation_control
        .ok_or("not an animated PNG")?;
    if control.num_frames != 8 {
        return Err(format!("{} pictures in the animation, not 8", control.num_frames).into());
    }
    let mut args: Vec<&str> = look.to_vec();
    args.extend(["--time", "0.5", "--motion", "turn", "--size", "64x64"]);
    let rendered = super::render_with_cli(&args, (64, 64))?;
    if rendered != turned {
        let off = 255.0 * mean_difference(&rendered, &turned);
        return Err(
            format!("render --time 0.5 --motion turn is {off:.3}/255 off simulate's").into(),
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
    Ok(())
}
