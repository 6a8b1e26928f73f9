//! `hairmesh bench`: how fast strands are generated and drawn, on the
//! adapter at hand, for crowds of 1, 10 and 100 characters, with and
//! without LOD, on the fly from hair meshes and from stored (explicit)
//! strands; and the bandwidth bound, a kernel that only writes one
//! character's vertex bytes.
//!
//! Each case renders `frames` frames after a warm-up frame and reports the
//! median and the spread (10th to 90th percentile) of: generation (the
//! compute pass), drawing (shadow passes and camera pass) and the whole
//! frame (CPU wall time from planning to the GPU finishing). With GPU
//! timestamp queries the first two are GPU times within one submission;
//! without them each part is its own submission timed by the wall clock
//! (`timer` says which). The scene is still (no animation) so that both
//! modes draw the same picture; on the fly still regenerates every strand
//! every frame.
//!
//! Beside them, the dynamics (`crate::dynamics::scene`): the CPU time of
//! one 60 Hz step of every character of each crowd walking, and its share
//! of a frame that also generates and draws that crowd (on the fly, LOD).

use crate::generate::GeneratorInputs;
use crate::gpu::frame::scene_camera;
use crate::gpu::generator::{CharacterInputs, SceneData};
use crate::gpu::renderer::{FrameTargets, COLOR_FORMAT};
use crate::gpu::{
    FrameOptions, GpuContext, GpuError, GpuGenerator, GpuStrands, RenderSettings, Renderer,
    SceneFrame, StrandMode,
};
use crate::lod::LodSettings;
use crate::preset::{Preset, DEFAULT_PRESET};
use crate::scene::{Motion, Scene};
use serde::Serialize;
use std::time::Instant;

/// Why the benchmark could not run.
#[derive(Debug, thiserror::Error)]
pub enum BenchError {
    #[error(transparent)]
    Preset(#[from] crate::preset::PresetError),
    #[error(transparent)]
    Scene(#[from] crate::scene::SceneError),
    #[error(transparent)]
    Gpu(#[from] GpuError),
}

#[derive(clap::Args, Clone, Debug)]
pub struct BenchArgs {
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
    /// A short run (under a minute on lavapipe): 400 strands of 16 segments
    /// per character, 3 frames, 320x180.
    #[arg(long)]
    pub quick: bool,
    /// Strands per character (default: the preset's; 400 with --quick).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=4_000_000))]
    pub strands: Option<u32>,
    /// Timed frames per case (default 20; 3 with --quick).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=10_000))]
    pub frames: Option<u32>,
    /// Crowd sizes, comma separated.
    #[arg(long, value_delimiter = ',', default_value = "1,10,100",
          value_parser = clap::value_parser!(u32).range(1..=crate::scene::MAX_CHARACTERS as i64))]
    pub characters: Vec<u32>,
    /// The look every crowd is built around.
    #[arg(long, default_value = DEFAULT_PRESET)]
    pub preset: String,
    /// How to time generation and drawing: GPU timestamp queries, the wall
    /// clock around separate submissions, or `auto`: timestamps where the
    /// adapter has them and is a real GPU (lavapipe's timestamps do not
    /// bracket compute work: they put a 10 ms generation at 0.02 ms).
    #[arg(long, value_enum, default_value_t = TimerChoice::Auto)]
    pub timer: TimerChoice,
    /// Only these levels of detail, comma separated (to time one change
    /// on the cases it touches; the table says which ran; each runs once).
    #[arg(long, value_enum, value_delimiter = ',', default_values_t = [LodChoice::Off, LodChoice::On])]
    pub lod: Vec<LodChoice>,
    /// Only these ways strands reach the screen, comma separated (each
    /// case runs once, in the table's order, however often it is named).
    #[arg(long, value_enum, value_delimiter = ',', default_values_t = [ModeChoice::OnTheFly, ModeChoice::Explicit])]
    pub mode: Vec<ModeChoice>,
}

#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum LodChoice {
    Off,
    On,
}

#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModeChoice {
    OnTheFly,
    Explicit,
}

/// The (LOD, mode) cases `args` asks for, each once, LOD off first.
fn chosen_cases(args: &BenchArgs) -> Vec<(bool, StrandMode)> {
    let lods = [LodChoice::Off, LodChoice::On].into_iter();
    let modes = [ModeChoice::OnTheFly, ModeChoice::Explicit];
    lods.filter(|lod| args.lod.contains(lod))
        .flat_map(|lod| {
            (modes.into_iter())
                .filter(|mode| args.mode.contains(mode))
                .map(move |mode| (lod == LodChoice::On, mode.mode()))
        })
        .collect()
}

impl ModeChoice {
    fn mode(self) -> StrandMode {
        match self {
            ModeChoice::OnTheFly => StrandMode::OnTheFly,
            ModeChoice::Explicit => StrandMode::Explicit,
        }
    }
}

#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum TimerChoice {
    Auto,
    Gpu,
    Wall,
}

/// Median and spread of one measured quantity, in milliseconds.
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct Spread {
    pub median: f64,
    pub p10: f64,
    pub p90: f64,
}

impl Spread {
    /// "median [p10-p90]", as the tables print it.
    fn cell(&self) -> String {
        format!("{:.2} [{:.2}-{:.2}]", self.median, self.p10, self.p90)
    }

    pub fn of(samples: &[f64]) -> Spread {
        let mut sorted = samples.to_vec();
        sorted.sort_by(f64::total_cmp);
        let at = |q: f64| {
            if sorted.is_empty() {
                return f64::NAN;
            }
            let position = q * (sorted.len() - 1) as f64;
            let (lo, hi) = (position.floor() as usize, position.ceil() as usize);
            sorted[lo] + (sorted[hi] - sorted[lo]) * (position - lo as f64)
        };
        Spread {
            median: at(0.5),
            p10: at(0.1),
            p90: at(0.9),
        }
    }
}

/// One measured case. The `*_ms` fields are medians.
#[derive(Clone, Debug, Serialize)]
pub struct Case {
    pub characters: u32,
    pub lod: bool,
    pub mode: &'static str,
    pub generate_ms: f64,
    pub draw_ms: f64,
    pub frame_ms: f64,
    pub strands: u32,
    pub vertices: u64,
    pub strands_per_s: f64,
    pub vertices_per_s: f64,
    pub spread_ms: CaseSpread,
}

#[derive(Clone, Debug, Serialize)]
pub struct CaseSpread {
    pub generate: Spread,
    pub draw: Spread,
    pub frame: Spread,
}

/// The dynamics of one crowd (`crate::dynamics::scene`, on the CPU): the
/// median 60 Hz step of every character walking, and its share of a frame
/// that also generates and draws the crowd on the fly with LOD.
#[derive(Clone, Debug, Serialize)]
pub struct SimulationCase {
    pub characters: u32,
    /// Simulated hair mesh vertices in all.
    pub particles: u64,
    /// The CPU step (one thread).
    pub step_ms: Spread,
    /// The compute shader's step (`gpu::simulation`), from its submission
    /// to its end, waited for.
    pub gpu_step_ms: Spread,
    /// CPU step / (CPU step + the on-the-fly LOD frame of this crowd), when
    /// that frame was measured.
    pub share_of_frame: Option<f64>,
}

/// A case that could not run here, and why.
#[derive(Clone, Debug, Serialize)]
pub struct Skipped {
    pub characters: u32,
    pub lod: bool,
    pub mode: &'static str,
    pub reason: String,
}

#[derive(Clone, Debug, Serialize)]
pub struct Report {
    pub adapter: String,
    pub timer: &'static str,
    pub width: u32,
    pub height: u32,
    pub frames: u32,
    pub strands_per_character: u32,
    pub segments: u32,
    pub hair_mesh_bytes: u64,
    pub explicit_bytes: u64,
    /// `None` when one character's vertices do not fit one buffer here.
    pub write_limit_ms: Option<f64>,
    pub cases: Vec<Case>,
    pub skipped: Vec<Skipped>,
    /// Substeps of each simulated step (the preset's).
    pub substeps: u32,
    pub simulation: Vec<SimulationCase>,
}

/// `--quick`: lavapipe sets up every ribbon triangle on the CPU, so a run
/// under a minute there draws few, coarse strands.
const QUICK_STRANDS: u32 = 400;
const QUICK_SEGMENTS: u32 = 16;

struct Config {
    preset: Preset,
    frames: u32,
    size: (u32, u32),
}

/// GPU timestamps: 0-1 around generation, 2-3 around drawing.
struct Timer {
    queries: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    period_ns: f32,
}

impl Timer {
    fn new(ctx: &GpuContext, choice: TimerChoice) -> Option<Timer> {
        let wanted = match choice {
            TimerChoice::Auto => !ctx.is_cpu(),
            TimerChoice::Gpu => true,
            TimerChoice::Wall => false,
        };
        if !wanted || !ctx.has_timestamps() {
            return None;
        }
        Some(Timer {
            queries: ctx.device.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("bench timestamps"),
                ty: wgpu::QueryType::Timestamp,
                count: 4,
            }),
            resolve: ctx.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("timestamps"),
                size: 32,
                usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
                mapped_at_creation: false,
            }),
            period_ns: ctx.queue.get_timestamp_period(),
        })
    }

    fn resolve(&self, encoder: &mut wgpu::CommandEncoder, count: u32) {
        encoder.resolve_query_set(&self.queries, 0..count, &self.resolve, 0);
    }

    /// Milliseconds between queries (0, 1) and (2, 3).
    fn read(&self, ctx: &GpuContext) -> Result<(f64, f64), GpuError> {
        let bytes = crate::gpu::generator::read_buffer(ctx, &self.resolve, 32)?;
        let t: Vec<u64> = bytemuck::pod_collect_to_vec(&bytes);
        let ms = |a: u64, b: u64| b.wrapping_sub(a) as f64 * self.period_ns as f64 * 1e-6;
        Ok((ms(t[0], t[1]), ms(t[2], t[3])))
    }
}

fn wait(ctx: &GpuContext) -> Result<(), GpuError> {
    ctx.device
        .poll(wgpu::PollType::wait_indefinitely())
        .map(|_| ())
        .map_err(|e| GpuError::Readback(e.to_string()))
}

fn elapsed_ms(start: Instant) -> f64 {
    start.elapsed().as_secs_f64() * 1e3
}

/// Runs the benchmark and returns its report, as text or JSON.
pub fn run(args: &BenchArgs) -> Result<String, BenchError> {
    let report = measure(args)?;
    if args.json {
        let json = serde_json::to_string_pretty(&report).expect("plain numbers and names");
        Ok(json + "\n")
    } else {
        Ok(table(&report))
    }
}

/// Measures every case of `args`.
pub fn measure(args: &BenchArgs) -> Result<Report, BenchError> {
    let mut preset = crate::formats::resolve_preset(&args.preset)?;
    if let Some(strands) = args.strands.or(args.quick.then_some(QUICK_STRANDS)) {
        preset.strands.count = strands;
    }
    if args.quick {
        preset.strands.segments = QUICK_SEGMENTS;
    }
    let config = Config {
        frames: args.frames.unwrap_or(if args.quick { 3 } else { 20 }),
        size: if args.quick { (320, 180) } else { (1280, 720) },
        preset,
    };
    let ctx = pollster::block_on(GpuContext::headless())?;
    let timer = Timer::new(&ctx, args.timer);
    let generator = GpuGenerator::new(&ctx);
    let mut renderer = Renderer::new(&ctx, COLOR_FORMAT);
    let targets = FrameTargets::new(&ctx, &renderer, config.size.0, config.size.1);

    let one = {
        let mesh = crate::formats::preset_hair_mesh(&config.preset)?;
        SceneData::new(
            &ctx,
            &[CharacterInputs {
                inputs: GeneratorInputs::new(&mesh, &config.preset),
                shading: config.preset.shading,
                width: config.preset.strands.width,
                head_position: glam::Vec3::ZERO,
            }],
        )?
    };
    let write_limit_ms =
        match measure_write_limit(&ctx, &generator, &one, timer.as_ref(), config.frames) {
            Ok(ms) => Some(ms),
            Err(GpuError::TooLarge { .. }) => None,
            Err(e) => return Err(e.into()),
        };

    let mut cases = Vec::new();
    let mut skipped = Vec::new();
    let mut simulation = Vec::new();
    for &characters in &args.characters {
        let scene = Scene::crowd(characters, &config.preset)?;
        simulation.push(measure_simulation(&ctx, &scene, config.frames)?);
        for (lod, mode) in chosen_cases(args) {
            match measure_case(
                &ctx,
                &generator,
                &mut renderer,
                &targets,
                timer.as_ref(),
                &config,
                scene.clone(),
                lod,
                mode,
            ) {
                Ok(case) => cases.push(case),
                // Too big for this adapter's buffers: say so, measure the rest.
                Err(e @ (GpuError::TooLarge { .. } | GpuError::Scene(_) | GpuError::Plan(_))) => {
                    skipped.push(Skipped {
                        characters,
                        lod,
                        mode: mode.name(),
                        reason: e.to_string(),
                    })
                }
                Err(e) => return Err(e.into()),
            }
        }
    }
    Ok(Report {
        adapter: ctx.describe(),
        timer: if timer.is_some() {
            "gpu timestamp queries"
        } else {
            "wall clock (separate submissions, each waited for)"
        },
        width: config.size.0,
        height: config.size.1,
        frames: config.frames,
        strands_per_character: config.preset.strands.count,
        segments: config.preset.strands.segments,
        hair_mesh_bytes: one.hair_mesh_bytes,
        explicit_bytes: GpuStrands::stored_bytes(&one),
        write_limit_ms,
        substeps: config.preset.dynamics.substeps,
        simulation: with_shares(simulation, &cases),
        cases,
        skipped,
    })
}

/// Times `frames` 60 Hz steps of `scene` walking, after one untimed step,
/// on the CPU and with the compute shader.
fn measure_simulation(
    ctx: &GpuContext,
    scene: &Scene,
    frames: u32,
) -> Result<SimulationCase, GpuError> {
    use crate::dynamics::{scene::STEP_S, HeadMotion, Simulation};
    let clock = Instant::now();
    let samples = crate::dynamics::scene::time_walk_steps(scene, frames, || elapsed_ms(clock));
    let motion = HeadMotion::Walk;
    let (body, head) = motion.at(0.0);
    let simulations = (scene.characters.iter())
        .map(|c| Simulation::new(&c.mesh, c.preset.dynamics, head, body))
        .collect();
    let mut gpu = crate::gpu::simulation::GpuSimulation::new(ctx, simulations);
    let poses = |step: u32| {
        let (body, head) = motion.at(step as f32 * STEP_S);
        vec![(head, body); scene.characters.len()]
    };
    gpu.step(ctx, STEP_S, &poses(1));
    gpu.wait(ctx)?;
    let mut gpu_samples = Vec::with_capacity(frames as usize);
    for step in 2..frames + 2 {
        let poses = poses(step);
        let start = Instant::now();
        gpu.step(ctx, STEP_S, &poses);
        gpu.wait(ctx)?;
        gpu_samples.push(elapsed_ms(start));
    }
    Ok(SimulationCase {
        characters: scene.characters.len() as u32,
        particles: scene
            .characters
            .iter()
            .map(|c| c.mesh.vertex_count() as u64)
            .sum(),
        step_ms: Spread::of(&samples),
        gpu_step_ms: Spread::of(&gpu_samples),
        share_of_frame: None,
    })
}

/// Each simulation's share of its crowd's on-the-fly LOD frame.
fn with_shares(mut simulation: Vec<SimulationCase>, cases: &[Case]) -> Vec<SimulationCase> {
    for s in &mut simulation {
        let frame = cases
            .iter()
            .find(|c| c.characters == s.characters && c.lod && c.mode == "on_the_fly");
        s.share_of_frame = frame.map(|c| s.step_ms.median / (s.step_ms.median + c.frame_ms));
    }
    simulation
}

#[allow(clippy::too_many_arguments)]
fn measure_case(
    ctx: &GpuContext,
    generator: &GpuGenerator,
    renderer: &mut Renderer,
    targets: &FrameTargets,
    timer: Option<&Timer>,
    config: &Config,
    scene: Scene,
    lod: bool,
    mode: StrandMode,
) -> Result<Case, GpuError> {
    let characters = scene.characters.len() as u32;
    let settings = RenderSettings::new(
        config.size.0,
        config.size.1,
        scene_camera(&scene, 20.0, 12.0, 1.0),
        scene.bounds(),
    );
    let options = FrameOptions {
        time: 0.0,
        motion: Motion::STILL,
        lod: lod.then(LodSettings::default),
    };
    let mut frame = SceneFrame::new(ctx, generator, renderer, scene, mode)?;
    let (mut generate, mut draw, mut whole) = (Vec::new(), Vec::new(), Vec::new());
    for index in 0..=config.frames {
        let start = Instant::now();
        frame.prepare(ctx, generator, renderer, &settings, &options)?;
        let uniforms = renderer.frame_uniforms(&settings, false);
        let (generate_ms, draw_ms) = match timer {
            Some(timer) => {
                let mut encoder = ctx.device.create_command_encoder(&Default::default());
                frame.encode(
                    ctx,
                    generator,
                    renderer,
                    &mut encoder,
                    &uniforms,
                    targets,
                    true,
                    Some(&timer.queries),
                );
                timer.resolve(&mut encoder, 4);
                ctx.queue.submit([encoder.finish()]);
                wait(ctx)?;
                whole.push(elapsed_ms(start));
                timer.read(ctx)?
            }
            None => {
                // Generation alone, then drawing alone, each waited for.
                let generate_start = Instant::now();
                let mut encoder = ctx.device.create_command_encoder(&Default::default());
                generator.dispatch(&mut encoder, &frame.strands, None);
                ctx.queue.submit([encoder.finish()]);
                wait(ctx)?;
                let generate_ms = elapsed_ms(generate_start);
                let draw_start = Instant::now();
                let mut encoder = ctx.device.create_command_encoder(&Default::default());
                frame.encode_draw(ctx, renderer, &mut encoder, &uniforms, targets);
                ctx.queue.submit([encoder.finish()]);
                wait(ctx)?;
                whole.push(elapsed_ms(start));
                (generate_ms, elapsed_ms(draw_start))
            }
        };
        if index == 0 {
            // The warm-up frame (pipeline and buffer first use) is not counted.
            whole.clear();
            continue;
        }
        generate.push(generate_ms);
        draw.push(draw_ms);
    }
    let stats = frame.stats;
    let spread = CaseSpread {
        generate: Spread::of(&generate),
        draw: Spread::of(&draw),
        frame: Spread::of(&whole),
    };
    let per_second = |count: f64| count / (spread.generate.median * 1e-3);
    Ok(Case {
        characters,
        lod,
        mode: mode.name(),
        generate_ms: spread.generate.median,
        draw_ms: spread.draw.median,
        frame_ms: spread.frame.median,
        strands: stats.strands,
        vertices: stats.vertices,
        strands_per_s: per_second(stats.strands as f64),
        vertices_per_s: per_second(stats.vertices as f64),
        spread_ms: spread,
    })
}

/// Median time of the write-only kernel over one character's vertices.
fn measure_write_limit(
    ctx: &GpuContext,
    generator: &GpuGenerator,
    one: &SceneData,
    timer: Option<&Timer>,
    frames: u32,
) -> Result<f64, GpuError> {
    let mut strands = GpuStrands::new(ctx, generator, one, StrandMode::OnTheFly)?;
    let count = one.full_strands as u32;
    strands.prepare_write_limit(ctx, generator, one, count)?;
    let mut samples = Vec::new();
    for index in 0..=frames {
        let start = Instant::now();
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        generator.dispatch_write_limit(
            &mut encoder,
            &strands,
            count,
            timer.map(|t| wgpu::ComputePassTimestampWrites {
                query_set: &t.queries,
                beginning_of_pass_write_index: Some(0),
                end_of_pass_write_index: Some(1),
            }),
        );
        if let Some(timer) = timer {
            timer.resolve(&mut encoder, 2);
        }
        ctx.queue.submit([encoder.finish()]);
        wait(ctx)?;
        let ms = match timer {
            Some(timer) => timer.read(ctx)?.0,
            None => elapsed_ms(start),
        };
        if index > 0 {
            samples.push(ms);
        }
    }
    Ok(Spread::of(&samples).median)
}

/// The report as the table `hairmesh bench` prints.
fn table(report: &Report) -> String {
    use std::fmt::Write;
    // Writing to a String cannot fail: the results are dropped.
    let mut out = String::new();
    let _ = writeln!(out, "adapter          {}", report.adapter);
    let _ = writeln!(out, "timer            {}", report.timer);
    let _ = writeln!(
        out,
        "frame            {}x{}, {} timed frames per case (median, p10-p90 in brackets)",
        report.width, report.height, report.frames
    );
    let _ = writeln!(
        out,
        "per character    {} strands x {} segments",
        report.strands_per_character, report.segments
    );
    let _ = writeln!(
        out,
        "memory           hair mesh {:.1} KiB vs explicit strands {:.1} MiB ({:.0}x)",
        report.hair_mesh_bytes as f64 / 1024.0,
        report.explicit_bytes as f64 / (1024.0 * 1024.0),
        report.explicit_bytes as f64 / report.hair_mesh_bytes as f64
    );
    let _ = match report.write_limit_ms {
        Some(ms) => writeln!(
            out,
            "write limit      {ms:.3} ms to write one character's vertex bytes"
        ),
        None => writeln!(
            out,
            "write limit      not measured: one character's vertices exceed one buffer here"
        ),
    };
    let _ = writeln!(out);
    let _ = writeln!(
        out,
        "{:>5} {:>4} {:>10} {:>24} {:>24} {:>24} {:>9} {:>10} {:>9} {:>9}",
        "chars",
        "lod",
        "mode",
        "generate ms",
        "draw ms",
        "frame ms",
        "strands",
        "vertices",
        "Mstr/s",
        "Mvtx/s"
    );
    for c in &report.cases {
        let _ = writeln!(
            out,
            "{:>5} {:>4} {:>10} {:>24} {:>24} {:>24} {:>9} {:>10} {:>9.3} {:>9.3}",
            c.characters,
            if c.lod { "on" } else { "off" },
            c.mode,
            c.spread_ms.generate.cell(),
            c.spread_ms.draw.cell(),
            c.spread_ms.frame.cell(),
            c.strands,
            c.vertices,
            c.strands_per_s / 1e6,
            c.vertices_per_s / 1e6
        );
    }
    for s in &report.skipped {
        let _ = writeln!(
            out,
            "{:>5} {:>4} {:>10} skipped: {}",
            s.characters,
            if s.lod { "on" } else { "off" },
            s.mode,
            s.reason
        );
    }
    simulation_table(&mut out, report);
    out
}

/// The simulation's rows of [`table`].
fn simulation_table(out: &mut String, report: &Report) {
    use std::fmt::Write;
    let _ = writeln!(
        out,
        "\nsimulation: a 60 Hz step of {} substeps, every character walking (CPU: one thread; GPU: the compute shader, waited for)",
        report.substeps
    );
    let _ = writeln!(
        out,
        "{:>5} {:>9} {:>24} {:>24} {:>28}",
        "chars", "particles", "CPU step ms", "GPU step ms", "CPU share of an LOD frame"
    );
    for s in &report.simulation {
        let share = s
            .share_of_frame
            .map_or("not measured".to_string(), |f| format!("{:.1}%", 100.0 * f));
        let _ = writeln!(
            out,
            "{:>5} {:>9} {:>24} {:>24} {:>28}",
            s.characters,
            s.particles,
            s.step_ms.cell(),
            s.gpu_step_ms.cell(),
            share
        );
    }
}
