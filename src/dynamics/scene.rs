//! A scene's hair in motion: one [`Simulation`] per character, stepped at
//! a fixed 60 Hz, for the viewer's *play*, `render --motion` and
//! `simulate --frames`.
//!
//! Each character plays the same scripted [`HeadMotion`] from its own
//! start: a crowd's character `i` starts `phase / 2π` seconds late (its
//! [`crate::scene::Character::phase`]), so the crowd does not move in step
//! and a periodic motion (nod, walk) is out of phase. A character is
//! simulated in its own frame (the motion's head and body, unplaced) and
//! drawn where its placement puts it, the wind turned into that frame so
//! that it blows the same way across the crowd.
//!
//! **Walking in place.** The walk moves the body forward 1.2 m a second;
//! drawn as it is, a character would leave the picture in a second. The
//! body's forward travel is taken out of what is drawn (the camera follows
//! the walk) while the hair still feels it: the simulation runs in the
//! walking frame, so inertia, the bob and the sway of the hips are all
//! there.
//!
//! **Time.** [`SceneDynamics::advance_to`] steps up to a given time in
//! whole steps and never more than `max_steps` character-steps a call,
//! the character furthest behind first: a viewer whose frame budget does
//! not cover a crowd's steps slows the motion down (evenly) rather than
//! spending ever longer frames catching up. Each character keeps its own
//! count of steps, so its motion is the same bits however the steps were
//! spread over calls.

use super::{HeadMotion, Simulation, NECK_PIVOT};
use crate::scene::{CharacterPose, Scene};
use glam::{Affine3A, Quat, Vec2, Vec3};

/// The fixed step, seconds (60 steps a second, as `simulate`'s default).
pub const STEP_S: f32 = 1.0 / 60.0;

/// One character of the scene in motion.
#[derive(Clone, Debug)]
struct Simulated {
    simulation: Simulation,
    /// Where the character is drawn (its placement).
    placement: Affine3A,
    /// Seconds the character's motion starts after the scene's.
    delay: f32,
    /// The preset's dynamics with the wind turned into the character's frame.
    params: crate::preset::Dynamics,
    /// Steps taken.
    steps: u64,
    /// Steps the simulation's positions are at: `steps`, but for an
    /// engine elsewhere ([`SceneDynamics::plan_step`]) whose positions
    /// arrive later.
    shown: u64,
}

impl Simulated {
    /// Seconds simulated, as `Simulation::run` counts its frames' times
    /// (the same bits).
    fn time(&self) -> f32 {
        self.steps as f32 * STEP_S
    }

    /// Counts the next step and gives its head and body transforms and
    /// parameters.
    fn next_step(&mut self, motion: HeadMotion, push: Affine3A) -> StepPlan {
        self.steps += 1;
        let t = (self.time() - self.delay).max(0.0);
        let (body, head) = motion.at(t);
        let plan = StepPlan {
            head: head * push,
            body,
            params: motion.dynamics_at(self.params, t),
        };
        self.simulation.set_params(plan.params);
        plan
    }

    fn step(&mut self, motion: HeadMotion, push: Affine3A) {
        let plan = self.next_step(motion, push);
        self.simulation.step(STEP_S, plan.head, plan.body);
        self.shown = self.steps;
    }
}

/// One character's next step, for an engine that takes it elsewhere: the
/// head's and body's transforms at its end and the parameters it runs
/// with (a gust's wind).
#[derive(Clone, Copy, Debug)]
pub struct StepPlan {
    pub head: Affine3A,
    pub body: Affine3A,
    pub params: crate::preset::Dynamics,
}

/// Every character of a scene simulated through one motion.
#[derive(Clone, Debug)]
pub struct SceneDynamics {
    motion: HeadMotion,
    characters: Vec<Simulated>,
    /// How the user holds the heads turned on top of the motion (the
    /// viewer's modifier-drag): yaw and pitch about the neck, degrees.
    held: Vec2,
    /// When a shake began (scene seconds), if one was asked for.
    shaken_at: Option<f32>,
}

/// How far the user may turn a head from its motion, degrees each way.
pub const MAX_HOLD_DEGREES: f32 = 40.0;
/// A shake, as one says no: 25 degrees side to side at 3 Hz, dying away
/// over about a second.
const SHAKE_DEGREES: f32 = 25.0;
const SHAKE_HZ: f32 = 3.0;
const SHAKE_DECAY_PER_S: f32 = 3.0;
const SHAKE_S: f32 = 1.5;

impl SceneDynamics {
    /// The scene at rest at time 0 of `motion`.
    pub fn new(scene: &Scene, motion: HeadMotion) -> SceneDynamics {
        let characters = scene
            .characters
            .iter()
            .map(|c| {
                let delay = c.phase.rem_euclid(std::f32::consts::TAU) / std::f32::consts::TAU;
                let mut params = c.preset.dynamics;
                // The character is simulated unturned: the wind turns the
                // other way so that it blows the same way for everyone.
                params.wind_direction -= c.placement.yaw.to_degrees();
                let (body, head) = motion.at(0.0);
                Simulated {
                    simulation: Simulation::new(
                        &c.mesh,
                        motion.dynamics_at(params, 0.0),
                        head,
                        body,
                    ),
                    placement: c.placement.transform(),
                    delay,
                    params,
                    steps: 0,
                    shown: 0,
                }
            })
            .collect();
        SceneDynamics {
            motion,
            characters,
            held: Vec2::ZERO,
            shaken_at: None,
        }
    }

    /// Holds the heads turned by `turn` (yaw and pitch about the neck,
    /// degrees, at most [`MAX_HOLD_DEGREES`] each) from where the motion
    /// puts them; the hair follows from the next step.
    pub fn hold(&mut self, turn: Vec2) {
        self.held = turn.clamp(
            Vec2::splat(-MAX_HOLD_DEGREES),
            Vec2::splat(MAX_HOLD_DEGREES),
        );
    }

    /// Shakes the heads side to side from now: the hair flies and settles.
    pub fn shake(&mut self) {
        self.shaken_at = Some(self.time());
    }

    /// The push on the heads at scene time `t`, about the top of the neck
    /// in the head's frame: the hold and the shake.
    fn push(&self, t: f32) -> Affine3A {
        let shake = self.shaken_at.map_or(0.0, |start| {
            let s = t - start;
            if (0.0..SHAKE_S).contains(&s) {
                SHAKE_DEGREES
                    * (std::f32::consts::TAU * SHAKE_HZ * s).sin()
                    * (-SHAKE_DECAY_PER_S * s).exp()
            } else {
                0.0
            }
        });
        let yaw = (self.held.x + shake).to_radians();
        let pitch = self.held.y.to_radians();
        Affine3A::from_translation(NECK_PIVOT)
            * Affine3A::from_quat(Quat::from_rotation_y(yaw) * Quat::from_rotation_x(pitch))
            * Affine3A::from_translation(-NECK_PIVOT)
    }

    pub fn motion(&self) -> HeadMotion {
        self.motion
    }

    /// Seconds simulated by every character (the one furthest behind).
    pub fn time(&self) -> f32 {
        self.characters
            .iter()
            .map(Simulated::time)
            .reduce(f32::min)
            .unwrap_or(0.0)
    }

    /// Steps the characters toward `time` in whole steps, at most
    /// `max_steps` character-steps in all, the one furthest behind first
    /// (so a crowd over budget advances evenly); returns the steps taken.
    pub fn advance_to(&mut self, time: f32, max_steps: u64) -> u64 {
        // The step whose time is `time`, to the nearest (f32 times of
        // whole steps land a few ulps either side).
        let target = (f64::from(time.max(0.0)) / f64::from(STEP_S) + 1e-3).floor() as u64;
        let mut taken = 0;
        while taken < max_steps {
            let behind = (self.characters.iter().enumerate())
                .filter(|(_, c)| c.steps < target)
                .min_by_key(|(_, c)| c.steps)
                .map(|(i, c)| (i, c.steps + 1));
            let Some((i, step)) = behind else {
                break;
            };
            let push = self.push(step as f32 * STEP_S);
            self.characters[i].step(self.motion, push);
            taken += 1;
        }
        taken
    }

    /// Where each character's hair mesh and head are drawn now (world
    /// space, the walk's forward travel taken out): as of the steps its
    /// positions are at.
    pub fn poses(&self) -> Vec<CharacterPose> {
        self.characters
            .iter()
            .map(|c| {
                let shown = c.shown as f32 * STEP_S;
                let (body, head) = self.motion.at((shown - c.delay).max(0.0));
                let forward = self.motion.forward_travel(body);
                let travel = Affine3A::from_translation(Vec3::new(0.0, 0.0, -forward));
                let drawn = c.placement * travel;
                CharacterPose {
                    mesh: c.simulation.mesh().transformed(drawn),
                    head: drawn * head * self.push(shown),
                    body: drawn * body,
                }
            })
            .collect()
    }

    /// One step of every character, planned and not simulated, for an
    /// engine that steps them all at once elsewhere (the compute shader,
    /// `gpu::simulation`): the characters' clocks move on; their positions
    /// wait for [`SceneDynamics::set_states`]. In character order.
    pub fn plan_step(&mut self) -> Vec<StepPlan> {
        let pushes: Vec<Affine3A> = (self.characters.iter())
            .map(|c| self.push((c.steps + 1) as f32 * STEP_S))
            .collect();
        (self.characters.iter_mut().zip(pushes))
            .map(|(c, push)| {
                let plan = c.next_step(self.motion, push);
                c.simulation.end_gpu_step(STEP_S, plan.head, plan.body);
                plan
            })
            .collect()
    }

    /// Steps each character has taken (planned ones included).
    pub fn steps(&self) -> Vec<u64> {
        self.characters.iter().map(|c| c.steps).collect()
    }

    /// The engine's positions and velocities for every character, as of
    /// `steps` steps each (what [`SceneDynamics::steps`] said when they
    /// were asked for).
    pub fn set_states(&mut self, states: &[&[crate::layout::SimParticle]], steps: &[u64]) {
        for ((c, state), &steps) in self.characters.iter_mut().zip(states).zip(steps) {
            c.simulation.set_state(state);
            c.shown = steps;
        }
    }

    /// Every character's simulation (to hand to an engine elsewhere).
    pub fn simulations(&self) -> Vec<Simulation> {
        self.characters
            .iter()
            .map(|c| c.simulation.clone())
            .collect()
    }

    /// The simulation of character `i` (its report, its mesh unplaced).
    pub fn simulation(&self, i: usize) -> &Simulation {
        &self.characters[i].simulation
    }
}

/// Times `steps` 60 Hz steps of every character of `scene` walking, after
/// one untimed step, each by `clock` (milliseconds): what `hairmesh bench`
/// reports natively and `simulation_benchmark` in the browser's wasm (whose
/// clock is the page's).
pub fn time_walk_steps(scene: &Scene, steps: u32, mut clock: impl FnMut() -> f64) -> Vec<f64> {
    let mut dynamics = SceneDynamics::new(scene, HeadMotion::Walk);
    dynamics.advance_to(STEP_S, u64::MAX);
    (2..steps as u64 + 2)
        .map(|step| {
            let start = clock();
            dynamics.advance_to(step as f32 * STEP_S, u64::MAX);
            clock() - start
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::preset::builtin_preset;

    /// A single character's scene dynamics are `Simulation::run`'s, bit
    /// for bit: the viewer and `simulate` show the same motion.
    #[test]
    fn one_character_matches_simulation_run() {
        let preset = builtin_preset("straight").unwrap();
        let scene = Scene::single(&preset).unwrap();
        let mut dynamics = SceneDynamics::new(&scene, HeadMotion::Turn);
        assert_eq!(dynamics.advance_to(0.5, 1000), 30);
        let run = Simulation::run(
            &scene.characters[0].mesh,
            preset.dynamics,
            HeadMotion::Turn,
            0.5,
            60.0,
            |_, _| {},
        );
        assert_eq!(dynamics.simulation(0).mesh(), run.mesh());
        // Drawn where the head is: the turn's mesh, unplaced at the origin.
        assert_eq!(dynamics.poses()[0].mesh, run.mesh());
    }

    /// A step budget holds the simulation back instead of jumping.
    #[test]
    fn advance_is_bounded_by_the_step_budget() {
        let preset = builtin_preset("wavy").unwrap();
        let scene = Scene::single(&preset).unwrap();
        let mut dynamics = SceneDynamics::new(&scene, HeadMotion::Nod);
        assert_eq!(dynamics.advance_to(1.0, 4), 4);
        assert!((dynamics.time() - 4.0 * STEP_S).abs() < 1e-6);
        assert_eq!(dynamics.advance_to(0.01, 100), 0, "never steps back");
        // A crowd over budget advances evenly: nobody two steps ahead.
        let crowd = Scene::crowd(5, &preset).unwrap();
        let mut dynamics = SceneDynamics::new(&crowd, HeadMotion::Nod);
        assert_eq!(dynamics.advance_to(1.0, 12), 12);
        let steps: Vec<u64> = dynamics.characters.iter().map(|c| c.steps).collect();
        assert_eq!(steps, [3, 3, 2, 2, 2]);
    }

    /// A shake moves the hair, and it settles back where it was (a tip
    /// may stay caught half a centimetre away, 0.52 cm measured since the
    /// prisms are solved in colours: a column folded the other way keeps
    /// every length, and the shape term's pull on it is weak; and long
    /// hair lying on the shoulders stays a little where friction holds it:
    /// 0.064 cm on average, measured).
    #[test]
    fn a_shake_moves_the_hair_and_it_settles() {
        let preset = builtin_preset("straight").unwrap();
        let scene = Scene::single(&preset).unwrap();
        let mut dynamics = SceneDynamics::new(&scene, HeadMotion::Still);
        let tips = |d: &SceneDynamics| d.poses()[0].mesh.layers.last().unwrap().positions.clone();
        let rest = tips(&dynamics);
        let away = |a: &[Vec3]| -> (f32, f32) {
            let d: Vec<f32> = a.iter().zip(&rest).map(|(p, q)| p.distance(*q)).collect();
            let mean = d.iter().sum::<f32>() / d.len() as f32;
            (mean, d.iter().copied().fold(0.0, f32::max))
        };
        dynamics.shake();
        dynamics.advance_to(0.3, u64::MAX);
        let (_, shaken) = away(&tips(&dynamics));
        assert!(shaken > 2.0, "the shake moves the tips {shaken} cm");
        let peak = dynamics.simulation(0).report().kinetic_energy;
        dynamics.advance_to(5.0, u64::MAX);
        let (mean, farthest) = away(&tips(&dynamics));
        assert!(
            mean < 0.1 && farthest < 0.75,
            "the tips settle: {mean} cm on average, {farthest} at most"
        );
        assert!(dynamics.simulation(0).report().kinetic_energy < 1e-3 * peak);
    }

    /// The walk is drawn in place: the head's forward travel is taken out,
    /// and a crowd's characters start their motion at different times.
    #[test]
    fn walk_is_drawn_in_place_and_a_crowd_is_out_of_step() {
        let preset = builtin_preset("straight").unwrap();
        let scene = Scene::crowd(3, &preset).unwrap();
        let mut dynamics = SceneDynamics::new(&scene, HeadMotion::Walk);
        dynamics.advance_to(2.0, 1000);
        let poses = dynamics.poses();
        for (c, pose) in scene.characters.iter().zip(&poses) {
            let travelled = pose.head.translation.z - c.placement.position.z;
            assert!(travelled.abs() < 5.0, "drawn {travelled} cm forward");
        }
        let moved: Vec<f32> = (0..3)
            .map(|i| {
                let rest = &scene.characters[i].mesh.layers.last().unwrap().positions[0];
                let now = dynamics
                    .simulation(i)
                    .mesh()
                    .layers
                    .last()
                    .unwrap()
                    .positions[0];
                now.z - rest.z
            })
            .collect();
        assert!(
            moved[0] != moved[1] && moved[1] != moved[2],
            "characters in step: {moved:?}"
        );
    }
}
