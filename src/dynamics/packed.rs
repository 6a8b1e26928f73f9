//! A crowd's simulations laid out for the compute shader
//! (`shaders/simulate.wgsl`, run by [`crate::gpu::simulation`]): one array
//! of particles, the rest pose, the distance constraints, the prisms and
//! the colours' starts for every character together, and per step each
//! character's parameters and its substeps' collider frames.
//!
//! Everything here is computed as [`Simulation::substep`] computes it (the
//! same f32 operations on the same values), so the kernel starts each
//! phase from the numbers the CPU would use.

use super::{compliance, Colliders, Simulation, EDGE_COMPLIANCE, PRISM_VOLUME_COMPLIANCE};
use crate::layout::{SimCharacter, SimDistance, SimFrame, SimParticle, SimPrism};
use crate::preset::Dynamics;
use glam::{Affine3A, Mat4};

/// The arrays that do not change from step to step.
#[derive(Clone, Debug, Default)]
pub struct PackedCrowd {
    pub particles: Vec<SimParticle>,
    /// Each particle where the authored pose puts it in its head's frame.
    pub rest: Vec<[f32; 4]>,
    pub distances: Vec<SimDistance>,
    pub prisms: Vec<SimPrism>,
    pub colour_starts: Vec<u32>,
    /// Where each character's data is (the step's parameters are filled
    /// in by [`step_inputs`]).
    pub characters: Vec<SimCharacter>,
}

impl PackedCrowd {
    pub fn new(simulations: &[Simulation]) -> PackedCrowd {
        let mut packed = PackedCrowd::default();
        for s in simulations {
            let first_particle = packed.particles.len() as u32;
            let to_particle = |i: u32| first_particle + i;
            packed
                .particles
                .extend(s.x.iter().zip(&s.v).map(|(x, v)| SimParticle {
                    x: x.extend(0.0).to_array(),
                    v: v.extend(0.0).to_array(),
                    previous: x.extend(0.0).to_array(),
                }));
            // The rest pose, each particle's inverse mass in w (0: held).
            let rest = s.rest.layers.iter().flat_map(|l| &l.positions);
            packed.rest.extend(
                rest.zip(&s.inverse_mass)
                    .map(|(p, &w)| p.extend(w).to_array()),
            );
            let distance = |c: &super::Distance| SimDistance {
                a: to_particle(c.a),
                b: to_particle(c.b),
                rest: c.rest,
                _pad: 0,
            };
            let first_bend = packed.distances.len() as u32;
            packed.distances.extend(s.bends.iter().map(distance));
            let first_column = packed.distances.len() as u32;
            packed.distances.extend(s.columns.iter().map(distance));
            let first_edge = packed.distances.len() as u32;
            packed.distances.extend(s.edges.iter().map(distance));
            let first_prism = packed.prisms.len() as u32;
            packed.prisms.extend(s.prisms.iter().map(|p| SimPrism {
                corners: p.corners.map(to_particle),
                rest: p.rest,
                _pad: 0,
            }));
            let first_edge_colour = packed.colour_starts.len() as u32;
            packed
                .colour_starts
                .extend(s.edge_colours.iter().map(|i| first_edge + i));
            let first_prism_colour = packed.colour_starts.len() as u32;
            packed
                .colour_starts
                .extend(s.prism_colours.iter().map(|i| first_prism + i));
            packed.characters.push(SimCharacter {
                first_particle,
                particle_count: s.x.len() as u32,
                per_layer: s.per_layer as u32,
                layers: s.rest.layer_count() as u32,
                first_bend,
                first_column,
                first_edge_colour,
                edge_colours: s.edge_colours.len() as u32 - 1,
                first_prism_colour,
                prism_colours: s.prism_colours.len() as u32 - 1,
                ..Default::default()
            });
        }
        packed
    }
}

/// A step's inputs for the kernel: each character's parameters (from
/// `layout`, [`PackedCrowd::characters`]) for a step of `dt` seconds of
/// `simulations` to `poses` (head, body), and the collider frames of
/// every substep (the step's start first), character by character.
pub fn step_inputs(
    layout: &[SimCharacter],
    simulations: &[Simulation],
    dt: f32,
    poses: &[(Affine3A, Affine3A)],
) -> (Vec<SimCharacter>, Vec<SimFrame>) {
    let mut characters = Vec::with_capacity(layout.len());
    let mut frames = Vec::new();
    for ((placed, s), &(head, body)) in layout.iter().zip(simulations).zip(poses) {
        let substeps = s.substeps();
        let h = dt / substeps as f32;
        let first_frame = frames.len() as u32;
        frames.extend(s.substep_frames(dt, head, body).iter().map(frame));
        characters.push(SimCharacter {
            first_frame,
            substeps,
            h,
            ..parameters(*placed, &s.params, h)
        });
    }
    (characters, frames)
}

/// The per-substep constants of `params` at substep `h`, as the CPU's
/// substep computes them (a negative compliance turns a constraint off).
fn parameters(placed: SimCharacter, p: &Dynamics, h: f32) -> SimCharacter {
    let h2 = h * h;
    let off_if_infinite = |alpha: f32| if alpha.is_finite() { alpha / h2 } else { -1.0 };
    let (s, c) = p.wind_direction.to_radians().sin_cos();
    SimCharacter {
        bend_alpha: off_if_infinite(compliance(p.bending, 1e-4)),
        edge_alpha: EDGE_COMPLIANCE / h2,
        shape_alpha: off_if_infinite(compliance(p.stiffness, 0.01)),
        volume_alpha: PRISM_VOLUME_COMPLIANCE / h2,
        keep: (-p.damping.max(0.0) * h).exp(),
        friction: p.friction.clamp(0.0, 1.0),
        gravity: p.gravity,
        wind_strength: p.wind_strength,
        wind_x: s,
        wind_z: c,
        wind_turbulence: p.wind_turbulence,
        ..placed
    }
}

fn frame((colliders, time): &(Colliders, f32)) -> SimFrame {
    SimFrame {
        head: Mat4::from(colliders.head),
        body: Mat4::from(colliders.body),
        to_head: Mat4::from(colliders.to_head),
        to_body: Mat4::from(colliders.to_body),
        time: *time,
        _pad: [0.0; 3],
    }
}

impl Simulation {
    /// The clock and colliders moved on by a step the kernel took.
    pub fn end_gpu_step(&mut self, dt: f32, head: Affine3A, body: Affine3A) {
        self.end_step(dt, head, body);
    }

    /// Positions and velocities as the kernel left them (this character's
    /// particles, in order).
    pub fn set_state(&mut self, particles: &[SimParticle]) {
        for ((x, v), p) in self.x.iter_mut().zip(&mut self.v).zip(particles) {
            *x = glam::Vec3::from_slice(&p.x[..3]);
            *v = glam::Vec3::from_slice(&p.v[..3]);
        }
    }
}
