//! The dynamics' compute shader (`shaders/simulate.wgsl`) against its CPU
//! twin (`hairmesh::dynamics::Simulation`): the same crowd stepped through
//! the same motions on both, compared particle by particle.

use glam::Vec3;
use hairmesh::dynamics::{HeadMotion, Simulation};
use hairmesh::gpu::simulation::GpuSimulation;
use libtest_mimic::Failed;

/// Steps of 1/60 s compared: half a second, the whole of the turn.
const STEPS: u32 = 30;

/// Four looks, each in its own motion (a turn, the wind's gust with
/// turbulence over long hair on the shoulders, a walk, the ponytail held
/// by its tie in the wind), stepped
/// on the CPU and on the GPU: every particle stays within
/// [`TOLERANCE_CM`] of its twin, and on average within a tenth of that. The two are not bit for bit (WGSL's transcendental
/// functions are not Rust's, and a driver may fuse multiply-adds), and the
/// difference grows with contact, which is not smooth.
pub fn gpu_simulation_is_the_cpu_twin() -> Result<(), Failed> {
    let ctx = super::gpu();
    let cases = [
        // Not long hair in the turn or the walk: dragged over the
        // shoulders it is chaotic (a 1e-5 cm nudge of the head moves the
        // CPU's own particles of `straight` up to 5.6e-2 cm in these 30
        // steps of the turn, 4.3e-2 of the walk, measured; `coily`'s turn
        // 7.6e-4).
        ("coily", HeadMotion::Turn),
        ("wavy", HeadMotion::Wind),
        ("bangs", HeadMotion::Walk),
        // Held by its tie: inverse masses of 0 past the roots. In the wind:
        // its tail's swing in a turn, against the neck, is chaotic (a
        // 1e-5 cm nudge of the head moves the CPU's own particles 2.2e-2
        // cm on average in these 30 steps, measured), which the twins'
        // rounding is too.
        ("ponytail", HeadMotion::Wind),
    ];
    let mut cpu = Vec::new();
    for (name, motion) in cases {
        let mut preset = hairmesh::preset::builtin_preset(name).ok_or("a built-in look")?;
        preset.dynamics.wind_turbulence = 0.5;
        let mesh = hairmesh::formats::preset_hair_mesh(&preset)?;
        let (body, head) = motion.at(0.0);
        cpu.push((
            Simulation::new(&mesh, motion.dynamics_at(preset.dynamics, 0.0), head, body),
            motion,
            preset.dynamics,
        ));
    }
    let mut gpu = GpuSimulation::new(ctx, cpu.iter().map(|(s, ..)| s.clone()).collect());
    let dt = 1.0 / 60.0;
    for step in 1..=STEPS {
        let t = step as f32 * dt;
        let mut poses = Vec::new();
        for (i, (simulation, motion, base)) in cpu.iter_mut().enumerate() {
            let params = motion.dynamics_at(*base, t);
            simulation.set_params(params);
            gpu.set_params(i, params);
            let (body, head) = motion.at(t);
            simulation.step(dt, head, body);
            poses.push((head, body));
        }
        gpu.step(ctx, dt, &poses);
    }
    // The browser's way back (no waiting), then the waiting one: the same.
    let pending = gpu.start_read_back(ctx);
    ctx.device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| e.to_string())?;
    let arrived = pending.take().ok_or("the read back never arrived")?;
    gpu.read_back(ctx)?;
    for (twin, particles) in gpu.simulations().iter().zip(gpu.per_character(&arrived)) {
        let mut copy = twin.clone();
        copy.set_state(particles);
        if copy.mesh() != twin.mesh() {
            return Err("the read back without waiting differs from the waited one".into());
        }
    }
    let (mut report, mut drifted) = (Vec::new(), false);
    for ((simulation, motion, _), twin) in cpu.iter().zip(gpu.simulations()) {
        let (a, b) = (simulation.mesh(), twin.mesh());
        let apart: Vec<f32> = a
            .layers
            .iter()
            .flat_map(|l| &l.positions)
            .zip(b.layers.iter().flat_map(|l| &l.positions))
            .map(|(p, q): (&Vec3, &Vec3)| p.distance(*q))
            .collect();
        let farthest = apart.iter().copied().fold(0.0, f32::max);
        let mean = apart.iter().sum::<f32>() / apart.len() as f32;
        report.push(format!(
            "{motion:?}: mean {mean:.2e} cm, farthest {farthest:.2e} cm"
        ));
        drifted |= !(farthest <= TOLERANCE_CM && mean <= TOLERANCE_CM / 10.0);
    }
    let report = report.join("; ");
    if drifted {
        return Err(format!("the GPU's simulation drifted from the CPU's: {report}").into());
    }
    println!("GPU against CPU after {STEPS} steps: {report}");
    Ok(())
}

/// Steps the crowd is compared over (see above).
const CROWD_STEPS: u32 = 10;

/// How far a particle of the GPU's simulation may be from the CPU's after
/// [`STEPS`] steps (a crowd: [`CROWD_STEPS`]), cm.
const TOLERANCE_CM: f32 = 0.05;

/// A crowd's scene dynamics stepped by the compute shader, as the viewer
/// steps them ([`SceneDynamics::plan_step`], one dispatch a step, the
/// particles read back without waiting), against the same crowd stepped on
/// the CPU: the poses drawn agree within [`TOLERANCE_CM`] after
/// [`CROWD_STEPS`], and the drawn heads are the very same. Over a crowd's
/// mixed looks contact amplifies the twins' rounding: a look resting on
/// the head drifts 3e-5 cm in a step, 1e-2 cm in 10 and 0.7 cm in 20
/// (measured), each plausible, no longer the same.
pub fn scene_dynamics_on_the_gpu_draw_what_the_cpu_draws() -> Result<(), Failed> {
    use hairmesh::dynamics::scene::{SceneDynamics, STEP_S};
    let ctx = super::gpu();
    let preset = hairmesh::preset::builtin_preset("wavy").ok_or("a built-in look")?;
    let scene = hairmesh::scene::Scene::crowd(4, &preset)?;
    let mut cpu = SceneDynamics::new(&scene, HeadMotion::Walk);
    let mut planned = SceneDynamics::new(&scene, HeadMotion::Walk);
    let mut engine = GpuSimulation::new(ctx, planned.simulations());
    for step in 1..=CROWD_STEPS {
        cpu.advance_to(step as f32 * STEP_S, u64::MAX);
        let plans = planned.plan_step();
        for (i, plan) in plans.iter().enumerate() {
            engine.set_params(i, plan.params);
        }
        let poses: Vec<_> = plans.iter().map(|p| (p.head, p.body)).collect();
        engine.step(ctx, STEP_S, &poses);
    }
    let pending = engine.start_read_back(ctx);
    ctx.device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| e.to_string())?;
    let particles = pending.take().ok_or("the read back never arrived")?;
    planned.set_states(&engine.per_character(&particles), &planned.steps());
    let mut farthest = 0.0f32;
    for (a, b) in cpu.poses().iter().zip(planned.poses()) {
        if a.head != b.head {
            return Err("the GPU's crowd draws its heads elsewhere".into());
        }
        let points = |m: &hairmesh::hairmesh::HairMesh| -> Vec<Vec3> {
            m.layers.iter().flat_map(|l| l.positions.clone()).collect()
        };
        for (p, q) in points(&a.mesh).iter().zip(points(&b.mesh)) {
            farthest = farthest.max(p.distance(q));
        }
    }
    println!("a crowd of 4 walking, GPU against CPU after {CROWD_STEPS} steps: farthest {farthest:.2e} cm");
    if farthest > TOLERANCE_CM {
        return Err(format!("the GPU's crowd is {farthest} cm from the CPU's").into());
    }
    Ok(())
}
