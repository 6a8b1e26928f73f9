//! The dynamics' compute shader (`shaders/simulate.wgsl`) against its CPU
//! twin (`hairmesh::dynamics::Simulation`): the same crowd stepped through
//! the same motions on both, compared particle by particle.

use glam::Vec3;
use hairmesh::dynamics::{HeadMotion, Simulation};
use hairmesh::gpu::simulation::GpuSimulation;
use libtest_mimic::Failed;

/// Steps of 1/60 s compared: half a second, the whole of the turn.
const STEPS: u32 = 30;

/// Three looks, each in its own motion (a turn, the wind's gust with
/// turbulence, a walk), stepped on the CPU and on the GPU: every particle
/// stays within [`TOLERANCE_CM`] of its twin, and on average within a
/// tenth of that. The two are not bit for bit (WGSL's transcendental
/// functions are not Rust's, and a driver may fuse multiply-adds), and the
/// difference grows with contact, which is not smooth.
pub fn gpu_simulation_is_the_cpu_twin() -> Result<(), Failed> {
    let ctx = super::gpu();
    let cases = [
        ("straight", HeadMotion::Turn),
        ("wavy", HeadMotion::Wind),
        ("coily", HeadMotion::Walk),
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
    gpu.read_back(ctx)?;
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

/// How far a particle of the GPU's simulation may be from the CPU's after
/// [`STEPS`] steps, cm.
const TOLERANCE_CM: f32 = 0.05;
