//! Hair that moves: the hair mesh simulated, strands regenerated from it.
//!
//! The paper's promise is that a hair mesh is small enough to be simulated
//! per frame. Here it is: the root layer follows the head rigidly, and so
//! does what a tie gathers (a ponytail swings from its tie:
//! [`held_by_ties`]); every other layer vertex is a particle (unit mass;
//! held ones have an inverse mass of 0), stepped by XPBD (Macklin,
//! Müller and Chentanez, "XPBD: Position-Based Simulation of Compliant
//! Constrained Dynamics", MIG 2016) with many small substeps of one
//! Gauss-Seidel iteration each (Macklin et al., "Small Steps in Physics
//! Simulation", SCA 2019). A hair mesh has hundreds of particles where a
//! groom has millions of strand points, so a crowd's dynamics cost about
//! one strand's worth each.
//!
//! ```text
//!  per frame: head (and body) transforms at t + dt ── substeps ──┐
//!   per substep  v += h (gravity + wind); v *= damping; x += h v │
//!                roots, tied ← head · rest (interpolated)        │
//!                constraints, in a fixed order (one iteration):  │
//!                  column bending          layer edges (stiff)   │
//!                  shape toward the pose                         │
//!                  column stretch (hard; out and back in)       │
//!                  prism volume toward rest, then ≥ 25% (hard)   │
//!                  head, neck and shoulders (outside, friction)  │
//!                  prism volume again (contact folds thin ones)  │
//!                v = (x - x_prev) / h  ─────────────────────────-┘
//! ```
//!
//! Face edges and prisms share particles, so they are solved in colours
//! (no two constraints of a colour share a moving particle): the order is
//! then one a GPU can run a colour at a time and get the same answer as
//! the serial loop. Bends and column segments are solved column by
//! column, each column root to tip (and back): columns share nothing.
//! That is the compute shader's twin (`shaders/simulate.wgsl`,
//! [`crate::gpu::simulation`]): a workgroup a character, every substep of
//! a step in one dispatch, a barrier between phases and between colours;
//! [`packed`] lays a crowd's simulations out for it.
//!
//! * **Shape.** Each particle is pulled toward where the authored pose,
//!   carried by the head, puts it: a zero-length XPBD constraint of
//!   compliance α; under a constant acceleration a it settles α·a away.
//!   The styled pose is what gravity holds up, so gravity acts less the
//!   part the pose holds, as the head carries it (g - R g, R the head's
//!   rotation): at rest the look is exactly the authored one, a turn about
//!   the vertical settles on the rigidly turned pose, and a tilted head
//!   lets the hair fall toward the ground. α = 0.01 ((1 - s) / s)² s² at `stiffness` s,
//!   a swing of period 2π√α: 0.6 s at 0.5, 1.2 s at the default 0.35.
//! * **No inverted prisms.** Each face between two layers is a prism cut in
//!   three tetrahedra; a prism whose volume falls under a quarter of its
//!   rest volume is pushed back to that quarter (an inequality constraint),
//!   so a bundle's layers keep their orientation (strands inside depend on
//!   it).
//! * **No resting folds.** Columns, face edges and bends are distances,
//!   and distances have more than one way to be met: a layer's face can
//!   fold over, or a column kink the other way, and every length still
//!   holds. The shape term (a spring of a second or so) is about 10⁴ times
//!   softer than those, so a fold left by a swing was a place to rest: a
//!   turn of the character left `curly`'s mesh 1.2 cm and the ponytail's
//!   1 cm from the turned pose, still, with no contact anywhere. Each prism
//!   is therefore also pulled toward its rest volume (compliance
//!   [`PRISM_VOLUME_COMPLIANCE`]), as soft-body tetrahedra are: a fold
//!   squashes prisms, so it costs energy and springs back. (Raising the
//!   hard bound instead moved the folds around: at 50%, 60% and 70% a
//!   different look was left folded.) Measured over the turn with every
//!   built-in look: each settles within 0.8% of its size of the turned
//!   pose, where four did not.
//! * **Colliders.** The built-in head and neck (`crate::head`'s exact
//!   inside test, in the head's frame) and the shoulders (a capsule in the
//!   body's frame); a particle is kept [`CLEARANCE_CM`] outside, and its
//!   motion along the surface shrinks by `friction`.
//! * **Wind.** An acceleration toward `wind_direction` (degrees about +y,
//!   0 toward +z), of `wind_strength` cm/s², varied by Perlin's improved
//!   noise over space and time by `wind_turbulence`. Without turbulence the
//!   tips settle about α·strength downwind (the shape term holds them).
//!
//! **Deterministic**: a fixed step, serial loops in a fixed order, f32
//! arithmetic and no clock; the same inputs give the same bits.
//!
//! **Cost, measured.** In the browser's wasm (the motion docs page's
//! *Measure*, this 2-core machine, Chromium): 4.0 ms a 60 Hz step of 16
//! substeps for the wavy look's 360 particles, 26 ms for 10 characters,
//! 276 ms for a crowd of 100 (40 032 particles): about 0.4 µs a particle
//! and substep, so the CPU holds a character or a few in real time and a
//! crowd of 100 needs 16 times what a second holds. That is why the
//! compute shader exists (`gpu::simulation`, agreeing with this code
//! within 0.01 cm over a turn), which the viewer steps on WebGPU
//! ([`scene::SceneDynamics::plan_step`]); on the CPU the viewer plays
//! crowds over its step budget in slow motion
//! ([`scene::SceneDynamics::advance_to`]).

pub mod packed;
pub mod scene;

use crate::hairmesh::{face_corners, HairMesh};
use crate::preset::Dynamics;
use glam::{Affine3A, Quat, Vec3};

/// How far outside the head, neck and shoulders a particle is kept, cm.
pub const CLEARANCE_CM: f32 = 0.3;
/// The least volume a prism's tetrahedron keeps, as a fraction of its rest
/// volume.
const MIN_VOLUME_FRACTION: f32 = 0.25;
/// Compliance of the layers' face edges (s²): stiff, not rigid.
const EDGE_COMPLIANCE: f32 = 1e-6;
/// Compliance of each prism's pull toward its rest volume (s² per cm⁶):
/// soft enough that bundles bend and swing much as before (the turn's lag
/// at 0.5 s went from 30.9 to 28.4 degrees on `straight`, 14.6 to 13.3 on
/// `wavy`), firm enough that no fold of a layer is a resting place (see
/// the module docs, "No resting folds").
const PRISM_VOLUME_COMPLIANCE: f32 = 1e-3;

/// Compliance (s²) of a stiffness in [0, 1]: 0 is free, 1 rigid, 0.5 gives
/// `at_half`; the square keeps the slider's middle where looks differ.
fn compliance(stiffness: f32, at_half: f32) -> f32 {
    let s = stiffness.clamp(0.0, 1.0);
    if s <= 0.0 {
        return f32::INFINITY;
    }
    at_half * ((1.0 - s) / s).powi(2)
}

/// A distance constraint between particles `a` and `b`.
#[derive(Clone, Copy, Debug)]
struct Distance {
    a: u32,
    b: u32,
    rest: f32,
}

/// The three tetrahedra a prism is cut in, as indices into its six
/// corners (the low triangle a, b, c, then the high one a', b', c'):
/// (a b c a'), (b c a' b'), (c a' b' c').
const PRISM_TETRAHEDRA: [[usize; 4]; 3] = [[0, 1, 2, 3], [1, 2, 3, 4], [2, 3, 4, 5]];

/// A triangular prism between two layers: its six particles (low
/// triangle, then the same corners one layer up) and its rest volume.
#[derive(Clone, Copy, Debug)]
struct Prism {
    corners: [u32; 6],
    rest: f32,
}

impl Prism {
    fn volume(&self, x: &[Vec3]) -> f32 {
        let [a, b, c, d, e, f] = self.corners.map(|i| i as usize);
        prism_volume([x[a], x[b], x[c], x[d], x[e], x[f]])
    }
}

fn prism_volume(p: [Vec3; 6]) -> f32 {
    // PRISM_TETRAHEDRA, spelled out: this runs for every prism twice a
    // substep, and the debug build does not see through the index arrays.
    signed_volume([p[0], p[1], p[2], p[3]])
        + signed_volume([p[1], p[2], p[3], p[4]])
        + signed_volume([p[2], p[3], p[4], p[5]])
}

/// Constraints in colours: each colour's constraints share no particle
/// that moves, so they can be solved in any order, or all at once (the
/// compute shader solves a colour per pass). `order` lists the
/// constraints colour by colour, in their order within each; `starts`
/// has each colour's first index and the total last. Greedy, in the
/// constraints' own order: the fewest colours is not the point, a fixed
/// order is.
fn colour<T: Copy>(
    items: &[T],
    particles: impl Fn(&T) -> Vec<u32>,
    fixed: u32,
) -> (Vec<T>, Vec<u32>) {
    // Per particle, the colours it is in (a bit each).
    let mut used: Vec<u64> = Vec::new();
    let mut colours: Vec<Vec<T>> = Vec::new();
    for item in items {
        let moving: Vec<usize> = (particles(item).into_iter())
            .filter(|&i| i >= fixed)
            .map(|i| i as usize)
            .collect();
        let taken = moving
            .iter()
            .fold(0u64, |m, &i| m | used.get(i).copied().unwrap_or(0));
        // A mesh whose vertex is in 64 faces' prisms would share the last.
        let c = (!taken).trailing_zeros().min(63) as usize;
        for i in moving {
            if used.len() <= i {
                used.resize(i + 1, 0);
            }
            used[i] |= 1 << c;
        }
        if colours.len() <= c {
            colours.resize_with(c + 1, Vec::new);
        }
        colours[c].push(*item);
    }
    let mut starts = vec![0u32];
    let mut order = Vec::with_capacity(items.len());
    for c in colours {
        order.extend(c);
        starts.push(order.len() as u32);
    }
    (order, starts)
}

/// What a frame's state says about the simulation.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct FrameReport {
    /// Simulated time, s.
    pub time: f64,
    /// Kinetic energy of the particles, ½ Σ |v|² (unit masses, cm²/s²).
    pub kinetic_energy: f64,
    /// The deepest a hair mesh vertex is inside the head, neck or
    /// shoulders, cm (0 when none is).
    pub deepest_penetration_cm: f32,
    /// The largest relative change of a column segment's length.
    pub largest_stretch: f32,
    /// Prisms with a tetrahedron turned inside out.
    pub inverted_prisms: u32,
}

/// The hair mesh of one character in motion.
#[derive(Clone, Debug)]
pub struct Simulation {
    rest: HairMesh,
    params: Dynamics,
    per_layer: usize,
    /// Positions (world, cm), layer-major: `layer * per_layer + vertex`.
    x: Vec<Vec3>,
    /// Each particle's inverse mass: 1, or 0 where the head holds it (the
    /// roots, and what a tie gathers: [`held_by_ties`]).
    inverse_mass: Vec<f32>,
    v: Vec<Vec3>,
    /// The positions at the start of the substep (kept, not reallocated,
    /// from one substep to the next).
    previous: Vec<Vec3>,
    /// Each column's segments, root first, column by column (the layers
    /// of vertex 0, then of vertex 1, ...).
    columns: Vec<Distance>,
    /// Each column's bends (every other layer), column by column.
    bends: Vec<Distance>,
    /// The layers' face edges, in colours ([`colour`]).
    edges: Vec<Distance>,
    edge_colours: Vec<u32>,
    /// The prisms between layers, in colours.
    prisms: Vec<Prism>,
    prism_colours: Vec<u32>,
    head: Affine3A,
    body: Affine3A,
    time: f64,
    steps: u64,
}

impl Simulation {
    /// A simulation at rest: the authored pose carried by `head` (the
    /// head's world transform) on a body at `body`.
    pub fn new(rest: &HairMesh, params: Dynamics, head: Affine3A, body: Affine3A) -> Simulation {
        let per_layer = rest.vertices_per_layer();
        let layers = rest.layer_count();
        let index = |l: usize, v: usize| (l * per_layer + v) as u32;
        let rest_at = |i: u32| {
            let (l, v) = (i as usize / per_layer, i as usize % per_layer);
            rest.layers[l].positions[v]
        };
        let distance = |a: u32, b: u32| Distance {
            a,
            b,
            rest: rest_at(a).distance(rest_at(b)),
        };
        let mut columns = Vec::new();
        let mut bends = Vec::new();
        for v in 0..per_layer {
            for l in 1..layers {
                columns.push(distance(index(l - 1, v), index(l, v)));
                if l + 1 < layers {
                    bends.push(distance(index(l - 1, v), index(l + 1, v)));
                }
            }
        }
        // Each face edge once, in a fixed order.
        let mut face_edges = std::collections::BTreeSet::new();
        let mut triangles = Vec::new();
        for face in &rest.faces {
            let corners = face_corners(face);
            for k in 0..corners.len() {
                let (a, b) = (corners[k], corners[(k + 1) % corners.len()]);
                face_edges.insert((a.min(b), a.max(b)));
            }
            triangles.push([corners[0], corners[1], corners[2]]);
            if corners.len() == 4 {
                triangles.push([corners[0], corners[2], corners[3]]);
            }
        }
        let mut edges = Vec::new();
        for l in 1..layers {
            for &(a, b) in &face_edges {
                edges.push(distance(index(l, a as usize), index(l, b as usize)));
            }
        }
        let mut prisms = Vec::new();
        for l in 1..layers {
            for [a, b, c] in &triangles {
                let low = |k: u32| index(l - 1, k as usize);
                let high = |k: u32| index(l, k as usize);
                let corners = [low(*a), low(*b), low(*c), high(*a), high(*b), high(*c)];
                let rest = prism_volume(corners.map(rest_at));
                // Prisms flat at rest (columns lying in the layers, hair
                // combed flat) have no orientation to keep: one under a
                // fiftieth of its base times its height is left out.
                let [pa, pb, pc] = [*a, *b, *c].map(|k| rest_at(low(k)));
                let base = 0.5 * (pb - pa).cross(pc - pa).length();
                let height = [*a, *b, *c]
                    .map(|k| rest_at(low(k)).distance(rest_at(high(k))))
                    .iter()
                    .sum::<f32>()
                    / 3.0;
                if rest.abs() > 0.02 * base * height && rest.abs() > 1e-6 {
                    prisms.push(Prism { corners, rest });
                }
            }
        }
        let fixed = per_layer as u32;
        let (edges, edge_colours) = colour(&edges, |e| vec![e.a, e.b], fixed);
        let (prisms, prism_colours) = colour(&prisms, |p| p.corners.to_vec(), fixed);
        let x = (0..layers * per_layer)
            .map(|i| head.transform_point3(rest_at(i as u32)))
            .collect();
        let inverse_mass = inverse_masses(rest);
        Simulation {
            rest: rest.clone(),
            params,
            per_layer,
            x,
            inverse_mass,
            v: vec![Vec3::ZERO; layers * per_layer],
            previous: Vec::with_capacity(layers * per_layer),
            columns,
            bends,
            edges,
            edge_colours,
            prisms,
            prism_colours,
            head,
            body,
            time: 0.0,
            steps: 0,
        }
    }

    /// One step of `dt` seconds to the head and body transforms `head` and
    /// `body`, in the preset's substeps (the roots follow the head along
    /// the way, interpolated).
    pub fn step(&mut self, dt: f32, head: Affine3A, body: Affine3A) {
        let h = dt / self.substeps() as f32;
        let frames = self.substep_frames(dt, head, body);
        for pair in frames.windows(2) {
            let (before, (now, time)) = (pair[0].0, pair[1]);
            self.substep(h, now, before, time);
        }
        self.end_step(dt, head, body);
    }

    fn substeps(&self) -> u32 {
        self.params.substeps.max(1)
    }

    /// Where the colliders are at each substep's end of a step of `dt` to
    /// `head` and `body` (the first entry where the step starts), with the
    /// substep's time: the roots follow the head along the way,
    /// interpolated.
    fn substep_frames(&self, dt: f32, head: Affine3A, body: Affine3A) -> Vec<(Colliders, f32)> {
        let substeps = self.substeps();
        let (from_head, from_body) = (self.head, self.body);
        let mut frames = vec![(Colliders::new(from_head, from_body), self.time as f32)];
        for k in 1..=substeps {
            let t = k as f32 / substeps as f32;
            let now = Colliders::new(
                interpolate(from_head, head, t),
                interpolate(from_body, body, t),
            );
            let time = self.time + f64::from(dt * t);
            frames.push((now, time as f32));
        }
        frames
    }

    /// The head's world transform now (at the end of the last step).
    pub fn head(&self) -> Affine3A {
        self.head
    }

    /// The body's world transform now.
    pub fn body(&self) -> Affine3A {
        self.body
    }

    /// The clock and the colliders moved on by a step whose substeps ran.
    fn end_step(&mut self, dt: f32, head: Affine3A, body: Affine3A) {
        self.head = head;
        self.body = body;
        self.steps += 1;
        self.time = self.steps as f64 * f64::from(dt);
    }

    /// One substep of `h` seconds to the colliders `now` from `before`.
    fn substep(&mut self, h: f32, now: Colliders, before: Colliders, time: f32) {
        let Colliders { head, .. } = now;
        let p = self.params;
        let w = &self.inverse_mass;
        // Gravity less what the styled pose already holds up, as the head
        // carries it: nothing while the head is upright (or turns about
        // the vertical), a fall toward the ground as it tilts.
        let gravity = Vec3::new(0.0, -p.gravity, 0.0);
        let gravity = gravity - head.transform_vector3(gravity);
        let keep = (-p.damping.max(0.0) * h).exp();
        self.previous.clone_from(&self.x);
        for (i, &inverse_mass) in w.iter().enumerate() {
            if inverse_mass > 0.0 {
                let a = gravity + self.wind(self.x[i], time);
                self.v[i] = (self.v[i] + a * h) * keep;
                self.x[i] += self.v[i] * h;
            } else {
                // Held: the roots, and what a tie gathers, follow the head.
                self.x[i] = head.transform_point3(self.rest_position(i));
            }
        }
        let h2 = h * h;
        let bend = compliance(p.bending, 1e-4) / h2;
        if bend.is_finite() {
            for c in &self.bends {
                solve_distance(&mut self.x, c, bend, w);
            }
        }
        let edge = EDGE_COMPLIANCE / h2;
        for c in &self.edges {
            solve_distance(&mut self.x, c, edge, w);
        }
        let alpha = compliance(p.stiffness, 0.01);
        if alpha.is_finite() {
            // The pose moved by -α·g in the head's frame (see the module docs).
            let weight = alpha / h2;
            for i in (0..self.x.len()).filter(|&i| w[i] > 0.0) {
                let target = head.transform_point3(self.rest_position(i));
                let d = self.x[i] - target;
                self.x[i] -= d / (1.0 + weight);
            }
        }
        // Columns last, in a sweep out from the root and one back in
        // (symmetric Gauss-Seidel): near inextensible, as hair is.
        for c in self.columns.iter().chain(self.columns.iter().rev()) {
            solve_distance(&mut self.x, c, 0.0, w);
        }
        // Prisms after the columns, so that nothing undoes them but contact.
        let volume = PRISM_VOLUME_COMPLIANCE / h2;
        for prism in &self.prisms {
            solve_volume(&mut self.x, prism, w, Some(volume));
        }
        let friction = p.friction.clamp(0.0, 1.0);
        let moving = (self.x.iter_mut().zip(&self.previous).zip(w)).filter(|(_, &w)| w > 0.0);
        for ((x, &before_step), _) in moving {
            *x = collide(*x, before_step, now, before, friction);
        }
        // Contact can fold a thin prism against the head: once more.
        for prism in &self.prisms {
            solve_volume(&mut self.x, prism, w, None);
        }
        let moving = (self
            .x
            .iter()
            .zip(self.v.iter_mut())
            .zip(&self.previous)
            .zip(w))
        .filter(|(_, &w)| w > 0.0);
        for (((x, v), &before_step), _) in moving {
            *v = (*x - before_step) / h;
        }
    }

    /// Particle `i`'s authored position (the head's frame).
    fn rest_position(&self, i: usize) -> Vec3 {
        self.rest.layers[i / self.per_layer].positions[i % self.per_layer]
    }

    /// The wind's acceleration at `x` and `time`.
    fn wind(&self, x: Vec3, time: f32) -> Vec3 {
        let p = self.params;
        if p.wind_strength == 0.0 {
            return Vec3::ZERO;
        }
        let (s, c) = p.wind_direction.to_radians().sin_cos();
        let direction = Vec3::new(s, 0.0, c);
        let gust = if p.wind_turbulence > 0.0 {
            let q = x / 25.0 + direction * time * 0.7;
            Vec3::new(
                crate::noise::noise(q),
                crate::noise::noise(q + Vec3::new(31.4, 7.1, 2.7)),
                crate::noise::noise(q + Vec3::new(-5.3, 19.9, 11.3)),
            ) * (2.0 * p.wind_turbulence)
        } else {
            Vec3::ZERO
        };
        (direction + gust) * p.wind_strength
    }

    /// The hair mesh as it is now (world space).
    pub fn mesh(&self) -> HairMesh {
        let mut mesh = self.rest.clone();
        for (l, layer) in mesh.layers.iter_mut().enumerate() {
            let start = l * self.per_layer;
            layer
                .positions
                .copy_from_slice(&self.x[start..start + self.per_layer]);
        }
        mesh
    }

    /// Where the authored pose, rigidly carried by the head, puts the mesh.
    pub fn rest_pose(&self) -> HairMesh {
        self.rest.transformed(self.head)
    }

    /// The figures of the current state.
    pub fn report(&self) -> FrameReport {
        let kinetic_energy = self
            .v
            .iter()
            .map(|v| 0.5 * f64::from(v.length_squared()))
            .sum();
        let colliders = Colliders::new(self.head, self.body);
        let deepest = (self.x.iter().zip(&self.inverse_mass))
            .filter(|(_, &w)| w > 0.0)
            .map(|(&x, _)| -colliders.distance(x))
            .fold(0.0f32, f32::max);
        let largest_stretch = self
            .columns
            .iter()
            .filter(|c| c.rest > 0.0)
            .map(|c| (self.x[c.a as usize].distance(self.x[c.b as usize]) / c.rest - 1.0).abs())
            .fold(0.0f32, f32::max);
        let inverted_prisms = self
            .prisms
            .iter()
            .filter(|p| p.volume(&self.x) * p.rest.signum() <= 0.0)
            .count() as u32;
        FrameReport {
            time: self.time,
            kinetic_energy,
            deepest_penetration_cm: deepest,
            largest_stretch,
            inverted_prisms,
        }
    }
}

/// Each particle's inverse mass, layer-major: 0 for the roots and what a
/// tie holds ([`held_by_ties`]), 1 for the rest.
fn inverse_masses(rest: &HairMesh) -> Vec<f32> {
    let per_layer = rest.vertices_per_layer();
    let positions = rest.layers.iter().flat_map(|l| &l.positions);
    positions
        .enumerate()
        .map(|(i, &p)| {
            if i < per_layer || held_by_ties(rest, p) {
                0.0
            } else {
                1.0
            }
        })
        .collect()
}

/// How far along its axis a tie holds the hair it gathers, either side of
/// its centre, cm (a band is about a centimetre wide, and the hair mesh's
/// layer through it need not be exactly at its centre).
pub const TIE_HOLD_CM: f32 = 1.0;

/// Whether a tie of `mesh` holds the particle whose authored position is
/// `p`: within [`TIE_HOLD_CM`] of a tie's plane, and inside its band (its
/// radius, and as much again for the band's give). Such a particle
/// follows the head as the roots do, and the hair beyond it swings from
/// the tie.
pub fn held_by_ties(mesh: &HairMesh, p: Vec3) -> bool {
    mesh.ties.iter().any(|tie| {
        let axis = tie.axis.normalize_or_zero();
        let d = p - tie.centre;
        let along = d.dot(axis);
        along.abs() <= TIE_HOLD_CM && (d - axis * along).length() <= 2.0 * tie.radius
    })
}

fn signed_volume([a, b, c, d]: [Vec3; 4]) -> f32 {
    (b - a).cross(c - a).dot(d - a) / 6.0
}

/// Moves the particles of `c` (by their inverse masses `inverse_mass`:
/// held ones do not move) toward its rest length, with compliance `alpha`
/// already divided by h².
fn solve_distance(x: &mut [Vec3], c: &Distance, alpha: f32, inverse_mass: &[f32]) {
    let (a, b) = (c.a as usize, c.b as usize);
    let (wa, wb) = (inverse_mass[a], inverse_mass[b]);
    let w = wa + wb;
    if w == 0.0 {
        return;
    }
    let d = x[b] - x[a];
    let length = d.length();
    if length <= 1e-9 {
        return;
    }
    let n = d / length;
    let lambda = (length - c.rest) / (w + alpha);
    x[a] += n * (wa * lambda);
    x[b] -= n * (wb * lambda);
}

/// A prism's volume kept: toward its rest volume, softly, with compliance
/// `toward_rest` (s² over h², XPBD's α̃) when given; then, hard, at least
/// [`MIN_VOLUME_FRACTION`] of it (an inequality: larger volumes are left).
/// The volume's gradient at each corner sums its tetrahedra's.
fn solve_volume(x: &mut [Vec3], prism: &Prism, inverse_mass: &[f32], toward_rest: Option<f32>) {
    let rest = prism.rest.abs();
    if let Some(alpha) = toward_rest {
        correct_volume(x, prism, inverse_mass, |volume| (rest - volume, alpha));
    }
    let least = MIN_VOLUME_FRACTION * rest;
    correct_volume(x, prism, inverse_mass, |volume| {
        ((least - volume).max(0.0), 0.0)
    });
}

/// One XPBD correction of a prism's (rest-oriented) volume: `error` maps
/// the volume to how much it should grow (negative: shrink) and the
/// constraint's α̃; a growth of 0 changes nothing.
fn correct_volume(
    x: &mut [Vec3],
    prism: &Prism,
    inverse_mass: &[f32],
    error: impl Fn(f32) -> (f32, f32),
) {
    let sign = prism.rest.signum();
    let (growth, alpha) = error(prism.volume(x) * sign);
    if growth == 0.0 {
        return;
    }
    let p = prism.corners.map(|i| x[i as usize]);
    let mut gradients = [Vec3::ZERO; 6];
    for t in PRISM_TETRAHEDRA {
        let [a, b, c, d] = t.map(|k| p[k]);
        let g = [
            (d - b).cross(c - b),
            (c - a).cross(d - a),
            (d - a).cross(b - a),
            (b - a).cross(c - a),
        ];
        for (&k, g) in t.iter().zip(g) {
            gradients[k] += g * (sign / 6.0);
        }
    }
    let weight = |k: usize| inverse_mass[prism.corners[k] as usize];
    let denominator: f32 = (0..6)
        .map(|k| weight(k) * gradients[k].length_squared())
        .sum();
    if denominator <= 1e-12 {
        return;
    }
    let lambda = growth / (denominator + alpha);
    for (k, g) in gradients.iter().enumerate() {
        x[prism.corners[k] as usize] += *g * (weight(k) * lambda);
    }
}

/// Where the colliders are: the head (and neck) and the body (shoulders),
/// with their inverses (a particle is tested in each one's frame).
#[derive(Clone, Copy, Debug)]
struct Colliders {
    head: Affine3A,
    body: Affine3A,
    to_head: Affine3A,
    to_body: Affine3A,
}

impl Colliders {
    fn new(head: Affine3A, body: Affine3A) -> Colliders {
        Colliders {
            head,
            body,
            to_head: head.inverse(),
            to_body: body.inverse(),
        }
    }

    /// Whether `x` (world) is certainly `clearance` outside them, by the
    /// head's cheap bound (most particles, every substep).
    fn clear_of(&self, x: Vec3, clearance: f32) -> bool {
        crate::head::bust_distance_bound(
            self.to_head.transform_point3(x),
            self.to_body.transform_point3(x),
        ) >= clearance
    }

    /// How far `x` (world) is outside the bust, cm; negative inside.
    fn distance(&self, x: Vec3) -> f32 {
        crate::head::bust_distance(
            self.to_head.transform_point3(x),
            self.to_body.transform_point3(x),
        )
    }
}

/// `x` kept [`CLEARANCE_CM`] outside the colliders (at `now`), pushed out
/// along the distance's gradient; its motion from `previous` along the
/// surface, relative to the surface's own (from `before`), shrunk by
/// `friction`.
fn collide(x: Vec3, previous: Vec3, now: Colliders, before: Colliders, friction: f32) -> Vec3 {
    if now.clear_of(x, CLEARANCE_CM) {
        return x;
    }
    let distance = |p: Vec3| now.distance(p);
    let d = distance(x);
    if d >= CLEARANCE_CM {
        return x;
    }
    let e = 0.01;
    let gradient = Vec3::new(
        distance(x + Vec3::X * e) - distance(x - Vec3::X * e),
        distance(x + Vec3::Y * e) - distance(x - Vec3::Y * e),
        distance(x + Vec3::Z * e) - distance(x - Vec3::Z * e),
    );
    let normal = gradient.normalize_or(Vec3::Y);
    let mut out = x + normal * (CLEARANCE_CM - d);
    // A few steps more where the distance is not linear (ears, the jaw).
    for _ in 0..3 {
        let d = distance(out);
        if d >= CLEARANCE_CM * 0.99 {
            break;
        }
        out += normal * (CLEARANCE_CM - d);
    }
    // The surface point under `out` a substep ago: on whichever collider
    // is nearer.
    let on_head = crate::head::head_and_neck_distance(now.to_head.transform_point3(out))
        <= crate::head::torso_distance(now.to_body.transform_point3(out));
    let (was, to_is) = if on_head {
        (before.head, now.to_head)
    } else {
        (before.body, now.to_body)
    };
    let surface_moved = out - was.transform_point3(to_is.transform_point3(out));
    let slid = out - previous - surface_moved;
    let along = slid - normal * slid.dot(normal);
    out - along * friction
}

/// The transform a fraction `t` of the way from `a` to `b` (rotation by
/// slerp, translation linear).
fn interpolate(a: Affine3A, b: Affine3A, t: f32) -> Affine3A {
    if t >= 1.0 {
        return b;
    }
    let (sa, ra, ta) = a.to_scale_rotation_translation();
    let (sb, rb, tb) = b.to_scale_rotation_translation();
    Affine3A::from_scale_rotation_translation(sa.lerp(sb, t), ra.slerp(rb, t), ta.lerp(tb, t))
}

/// The scripted motions `simulate`, `render --motion` and the viewer play.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum HeadMotion {
    /// The head holds still.
    Still,
    /// The character turns 90 degrees to the left on the spot in 0.5 s,
    /// body and head together, then holds. (The head turning alone on
    /// still shoulders would have no rest pose for long hair: its rigidly
    /// turned rest pose lies inside the shoulders. `nod` turns the head on
    /// the neck.)
    Turn,
    /// Nodding, 20 degrees down and up, a nod a second.
    Nod,
    /// Walking forward, up to 1.2 m/s over the first second, the head
    /// bobbing 2 cm a step.
    Walk,
    /// The head still in a gust: the preset's wind (or 400 cm/s² where it
    /// has none) rising and falling every 2 s.
    Wind,
}

/// Walking speed, cm/s.
const WALK_SPEED: f32 = 120.0;

/// The top of the neck, which the head turns and nods about (head frame, cm).
pub use crate::head::NECK_PIVOT;

impl HeadMotion {
    pub const ALL: [HeadMotion; 5] = [
        HeadMotion::Still,
        HeadMotion::Turn,
        HeadMotion::Nod,
        HeadMotion::Walk,
        HeadMotion::Wind,
    ];

    pub fn name(self) -> &'static str {
        match self {
            HeadMotion::Still => "still",
            HeadMotion::Turn => "turn",
            HeadMotion::Nod => "nod",
            HeadMotion::Walk => "walk",
            HeadMotion::Wind => "wind",
        }
    }

    /// The body's and the head's world transforms at `time` (s).
    pub fn at(self, time: f32) -> (Affine3A, Affine3A) {
        let about_neck = |rotation: Quat| {
            Affine3A::from_translation(NECK_PIVOT)
                * Affine3A::from_quat(rotation)
                * Affine3A::from_translation(-NECK_PIVOT)
        };
        match self {
            HeadMotion::Still | HeadMotion::Wind => (Affine3A::IDENTITY, Affine3A::IDENTITY),
            HeadMotion::Turn => {
                let s = (time / 0.5).clamp(0.0, 1.0);
                let eased = s * s * (3.0 - 2.0 * s);
                let yaw = std::f32::consts::FRAC_PI_2 * eased;
                let turned = about_neck(Quat::from_rotation_y(yaw));
                (turned, turned)
            }
            HeadMotion::Nod => {
                let pitch = 20f32.to_radians() * 0.5 * (1.0 - (std::f32::consts::TAU * time).cos());
                (Affine3A::IDENTITY, about_neck(Quat::from_rotation_x(pitch)))
            }
            HeadMotion::Walk => {
                // Setting off: up to speed over the first second.
                let start = (time.min(1.0)).powi(2) * 0.5 + (time - 1.0).max(0.0);
                // 1.8 steps a second, the head rising and falling once a
                // step and turning a little with the hips every two.
                let phase = std::f32::consts::TAU * 1.8 * time;
                let pace = time.min(1.0);
                let body = Affine3A::from_translation(Vec3::new(
                    0.0,
                    2.0 * pace * phase.sin(),
                    WALK_SPEED * start,
                )) * Affine3A::from_quat(Quat::from_rotation_y(
                    0.05 * pace * (0.5 * phase).sin(),
                ));
                (body, body)
            }
        }
    }

    /// How far forward (+z, cm) `body`, this motion's body transform at
    /// some time ([`HeadMotion::at`]), has travelled: the walk's travel,
    /// which a viewer following the walk takes out of what it draws
    /// (`scene::SceneDynamics::poses`); nothing for the others (the turn's
    /// body moves too, but on the spot).
    pub fn forward_travel(self, body: Affine3A) -> f32 {
        match self {
            HeadMotion::Walk => body.translation.z,
            _ => 0.0,
        }
    }

    /// The dynamics this motion runs with: the wind gust raises the wind.
    pub fn dynamics_at(self, base: Dynamics, time: f32) -> Dynamics {
        if self != HeadMotion::Wind {
            return base;
        }
        let strength = if base.wind_strength > 0.0 {
            base.wind_strength
        } else {
            400.0
        };
        let gust = 0.5 * (1.0 - (std::f32::consts::PI * time).cos());
        Dynamics {
            wind_strength: strength * gust,
            ..base
        }
    }
}

impl std::str::FromStr for HeadMotion {
    type Err = String;
    fn from_str(text: &str) -> Result<Self, Self::Err> {
        HeadMotion::ALL
            .into_iter()
            .find(|m| m.name() == text)
            .ok_or_else(|| format!("unknown motion {text:?}: still, turn, nod, walk or wind"))
    }
}

impl Simulation {
    /// Sets the parameters (the wind of a gust changes over time).
    pub fn set_params(&mut self, params: Dynamics) {
        self.params = params;
    }

    /// `motion` simulated from 0 to `seconds` at `fps` steps a second,
    /// `each` seeing every frame after its step (frame 0 is the rest pose).
    pub fn run(
        rest: &HairMesh,
        params: Dynamics,
        motion: HeadMotion,
        seconds: f32,
        fps: f32,
        mut each: impl FnMut(u64, &Simulation),
    ) -> Simulation {
        let (body, head) = motion.at(0.0);
        let mut simulation = Simulation::new(rest, motion.dynamics_at(params, 0.0), head, body);
        each(0, &simulation);
        let dt = 1.0 / fps;
        let frames = (seconds * fps).round() as u64;
        for frame in 1..=frames {
            let t = frame as f32 * dt;
            simulation.set_params(motion.dynamics_at(params, t));
            let (body, head) = motion.at(t);
            simulation.step(dt, head, body);
            each(frame, &simulation);
        }
        simulation
    }
}

/// The bust as Wavefront OBJ (cm, +Y up, at rest): what is drawn and
/// what the dynamics collide with, one object named `head`.
pub fn colliders_obj() -> String {
    use std::fmt::Write;
    let mut out = String::from(
        "# hairmesh bust: head, neck and shoulders, drawn and collided with (cm, +Y up)\n",
    );
    let bust = crate::head::head_mesh();
    let _ = writeln!(out, "o head");
    for p in &bust.positions {
        let _ = writeln!(out, "v {} {} {}", p.x, p.y, p.z);
    }
    for t in bust.indices.chunks_exact(3) {
        let _ = writeln!(out, "f {} {} {}", t[0] + 1, t[1] + 1, t[2] + 1);
    }
    out
}

#[cfg(test)]
mod tests {
    /// The colliders leave every built-in hair mesh at rest outside by
    /// the clearance, so that a look at rest stays as authored.
    #[test]
    fn built_in_hair_meshes_rest_clear_of_the_colliders() {
        for name in crate::hairmesh::builtin::NAMES {
            let mesh = crate::hairmesh::builtin::builtin(name).unwrap();
            for layer in mesh.layers.iter().skip(1) {
                for p in &layer.positions {
                    let d = crate::head::outside_distance(*p);
                    assert!(d >= super::CLEARANCE_CM, "{name}: {p} is {d} cm outside");
                }
            }
        }
    }
}
