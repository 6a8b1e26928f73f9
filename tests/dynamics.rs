//! The hair mesh simulated (`hairmesh::dynamics`): at rest it stays the
//! authored look; a turn makes the tips lag and then settle on the turned
//! pose; no strand enters the head and none stretches; wind pushes the tips
//! downwind as far as the module docs state; two runs give the same bits.

mod common;

use glam::{Affine3A, Vec3};
use hairmesh::dynamics::{HeadMotion, Simulation};
use hairmesh::generate::{generate, GeneratorInputs};
use hairmesh::hairmesh::HairMesh;
use hairmesh::preset::{Dynamics, Preset};

const FPS: f32 = 60.0;

fn look(name: &str) -> (Preset, HairMesh) {
    let preset = common::small(name, 1500);
    let mesh = hairmesh::formats::preset_hair_mesh(&preset).unwrap();
    (preset, mesh)
}

/// Strands of `preset` generated from `mesh`: each a polyline.
fn strands(preset: &Preset, mesh: &HairMesh) -> Vec<Vec<Vec3>> {
    polylines(GeneratorInputs::new(mesh, preset))
}

/// Strands of `preset` generated from `now`, its hair mesh `rest` as the
/// dynamics moved it with the head at `head` and the body at `body`
/// (styled on `rest`, carried onto `now`, kept outside the bust).
fn moved_strands(
    preset: &Preset,
    rest: &HairMesh,
    now: &HairMesh,
    (head, body): (Affine3A, Affine3A),
) -> Vec<Vec<Vec3>> {
    polylines(GeneratorInputs::deformed(rest, now, head, body, preset))
}

/// Where `simulation`'s head and body are now.
fn bust(simulation: &Simulation) -> (Affine3A, Affine3A) {
    (simulation.head(), simulation.body())
}

/// The strands of `simulation` (of `preset`'s hair mesh `rest`) now.
fn simulated_strands(preset: &Preset, rest: &HairMesh, simulation: &Simulation) -> Vec<Vec<Vec3>> {
    moved_strands(preset, rest, &simulation.mesh(), bust(simulation))
}

/// How many points of `strands` are inside the bust (its head at `head`,
/// its body at `body`).
fn points_inside(strands: &[Vec<Vec3>], (head, body): (Affine3A, Affine3A)) -> usize {
    let (to_head, to_body) = (head.inverse(), body.inverse());
    let inside = |p: Vec3| {
        hairmesh::head::bust_distance(to_head.transform_point3(p), to_body.transform_point3(p))
            < 0.0
    };
    strands.iter().flatten().filter(|p| inside(**p)).count()
}

fn polylines(inputs: GeneratorInputs) -> Vec<Vec<Vec3>> {
    let per = inputs.vertices_per_strand();
    generate(&inputs)
        .chunks(per)
        .map(|s| s.iter().map(|v| Vec3::from(v.position)).collect())
        .collect()
}

fn farthest(a: &[Vec<Vec3>], b: &[Vec<Vec3>]) -> f32 {
    a.iter()
        .flatten()
        .zip(b.iter().flatten())
        .map(|(p, q)| p.distance(*q))
        .fold(0.0, f32::max)
}

fn length(strand: &[Vec3]) -> f32 {
    strand.windows(2).map(|p| p[0].distance(p[1])).sum()
}

/// Still for 5 s, every built-in look keeps its authored strands within
/// 1% of the hair's size.
#[test]
fn at_rest_the_hair_keeps_the_authored_look() {
    for (name, _) in hairmesh::preset::builtin_presets() {
        let (preset, mesh) = look(name);
        let run = Simulation::run(
            &mesh,
            preset.dynamics,
            HeadMotion::Still,
            5.0,
            FPS,
            |_, _| {},
        );
        // The authored look as the dynamics draw it: kept outside the head
        // (the module docs of `generate`, "Deformed hair").
        let authored = moved_strands(
            &preset,
            &mesh,
            &mesh,
            (Affine3A::IDENTITY, Affine3A::IDENTITY),
        );
        let off = farthest(&authored, &simulated_strands(&preset, &mesh, &run));
        let size = mesh.bounding_box_diagonal();
        println!(
            "{name}: {:.3}% of its size from the authored look",
            100.0 * off / size
        );
        assert!(
            off <= 0.01 * size,
            "{name}: a strand point {off} cm from the authored look (size {size} cm)"
        );
    }
}

/// How far (degrees, about the vertical through the neck) the tips of
/// `now` trail where the head, turned by `head`, carries the tips of
/// `rest`: the mean over the tips more than 3 cm from that axis, each
/// angle wrapped to (-180, 180].
fn tip_lag(rest: &HairMesh, now: &HairMesh, head: glam::Affine3A) -> f32 {
    let axis = Vec3::new(0.0, 0.0, -1.0);
    let yaw = |p: Vec3| (p.x - axis.x).atan2(p.z - axis.z);
    let tips = rest.layers.last().unwrap().positions.iter();
    let lags: Vec<f32> = tips
        .zip(&now.layers.last().unwrap().positions)
        .map(|(r, n)| (head.transform_point3(*r), *n))
        .filter(|(carried, _)| {
            Vec3::new(carried.x - axis.x, 0.0, carried.z - axis.z).length() > 3.0
        })
        .map(|(carried, n)| {
            let d = (yaw(carried) - yaw(n)).to_degrees();
            (d + 540.0).rem_euclid(360.0) - 180.0
        })
        .collect();
    lags.iter().sum::<f32>() / lags.len().max(1) as f32
}

#[test]
fn every_motion_keeps_the_mesh_and_strands_outside_and_unstretched() {
    let (preset, mesh) = look("wavy");
    for motion in HeadMotion::ALL {
        let mut worst = hairmesh::dynamics::FrameReport::default();
        let mut strands_inside = 0;
        Simulation::run(&mesh, preset.dynamics, motion, 2.0, FPS, |frame, sim| {
            if frame % 15 == 0 {
                let now = simulated_strands(&preset, &mesh, sim);
                strands_inside = strands_inside.max(points_inside(&now, bust(sim)));
            }
            let r = sim.report();
            worst.deepest_penetration_cm =
                worst.deepest_penetration_cm.max(r.deepest_penetration_cm);
            worst.largest_stretch = worst.largest_stretch.max(r.largest_stretch);
            worst.inverted_prisms = worst.inverted_prisms.max(r.inverted_prisms);
        });
        assert!(
            worst.deepest_penetration_cm <= 0.05,
            "{motion:?}: a vertex {} cm inside",
            worst.deepest_penetration_cm
        );
        assert!(worst.largest_stretch <= 0.025, "{motion:?}: {worst:?}");
        assert_eq!(worst.inverted_prisms, 0, "{motion:?}: {worst:?}");
        assert_eq!(
            strands_inside, 0,
            "{motion:?}: strand points inside the head"
        );
    }
}

/// Without turbulence the tips settle about α·strength downwind, α the
/// shape term's compliance, 0.01 ((1 - s) / s)² s² at stiffness s (the
/// module docs): 3.4 cm for 100 cm/s² at the default 0.35.
#[test]
fn wind_pushes_the_tips_downwind_as_stated() {
    let (preset, mesh) = look("wavy");
    let dynamics = Dynamics {
        wind_strength: 100.0,
        wind_turbulence: 0.0,
        wind_direction: 90.0,
        ..preset.dynamics
    };
    let s = dynamics.stiffness;
    let stated = 0.01 * ((1.0 - s) / s).powi(2) * dynamics.wind_strength;
    let run = Simulation::run(&mesh, dynamics, HeadMotion::Still, 4.0, FPS, |_, _| {});
    let tips = |m: &HairMesh| m.layers.last().unwrap().positions.clone();
    let moved: Vec<f32> = tips(&run.mesh())
        .iter()
        .zip(tips(&mesh))
        .map(|(p, q)| (*p - q).dot(Vec3::X))
        .collect();
    let mean = moved.iter().sum::<f32>() / moved.len() as f32;
    println!("the tips moved {mean} cm downwind on average, stated {stated}");
    assert!(
        (mean - stated).abs() <= 0.35 * stated,
        "the tips moved {mean} cm downwind on average, stated {stated}"
    );
}

#[test]
fn two_runs_give_the_same_bits() {
    let (preset, mesh) = look("curly");
    let dynamics = Dynamics {
        wind_strength: 200.0,
        ..preset.dynamics
    };
    let once = || {
        Simulation::run(&mesh, dynamics, HeadMotion::Walk, 1.0, FPS, |_, _| {})
            .mesh()
            .layers
            .iter()
            .flat_map(|l| {
                l.positions
                    .iter()
                    .flat_map(|p| p.to_array().map(f32::to_bits))
            })
            .collect::<Vec<u32>>()
    };
    assert_eq!(once(), once());
}

/// The command line: `simulate --json` reports every frame and gives the
/// same bytes twice; `export --time --motion` writes the moment; `head`
/// writes the colliders as OBJ; bad timings are one-line errors.
#[test]
fn the_command_line_simulates_exports_a_moment_and_writes_the_head() {
    let dir = common::scratch("simulate");
    let run = || {
        common::hairmesh(&[
            "simulate",
            "--preset",
            "curly",
            "--motion",
            "nod",
            "--seconds",
            "1",
            "--fps",
            "30",
            "--json",
        ])
    };
    let (a, b) = (run(), run());
    assert!(a.status.success(), "{}", common::stderr(&a));
    assert_eq!(a.stdout, b.stdout, "two runs, the same report");
    let report: serde_json::Value = serde_json::from_slice(&a.stdout).unwrap();
    assert_eq!(report["frames"].as_array().unwrap().len(), 31);
    assert!(report["summary"]["peak_kinetic_energy"].as_f64().unwrap() > 0.0);
    let moment = dir.join("moment.hair");
    let still = dir.join("still.hair");
    for (out, extra) in [
        (&moment, &["--time", "0.3", "--motion", "turn"][..]),
        (&still, &[][..]),
    ] {
        let mut args = vec![
            "export",
            "--preset",
            "wavy",
            "--set",
            "strands.count=500",
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        let out = common::hairmesh(&args);
        assert!(out.status.success(), "{}", common::stderr(&out));
    }
    assert_ne!(
        std::fs::read(&moment).unwrap(),
        std::fs::read(&still).unwrap()
    );
    let head = dir.join("head.obj");
    let out = common::hairmesh(&["head", "--out", head.to_str().unwrap()]);
    assert!(out.status.success(), "{}", common::stderr(&out));
    let obj = std::fs::read_to_string(&head).unwrap();
    assert!(obj.contains("o head") && obj.lines().filter(|l| l.starts_with("f ")).count() > 20_000);
    for (args, expected) in [
        (&["simulate", "--seconds", "-1"][..], "--seconds -1"),
        (&["simulate", "--fps", "0"][..], "--fps 0"),
        (
            &["simulate", "--motion", "dance"][..],
            "unknown motion \"dance\"",
        ),
        (
            &["export", "--time", "1", "--out", "x.hair"][..],
            "--time and --motion go together",
        ),
    ] {
        let out = common::hairmesh(args);
        assert!(!out.status.success(), "{args:?}");
        let err = common::stderr(&out);
        assert!(err.contains(expected), "{args:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
    }
}

/// What a turn of a look did: the tips' lag (degrees) every frame, the
/// kinetic energy at the end over its peak, how far the strands are from
/// the rigidly turned rest pose at the end over the hair's size, and every
/// sixth of a second the largest change of a strand's length and the most strand
/// points inside the bust.
struct Turned {
    lags: Vec<f32>,
    energy: f64,
    settled: f32,
    stretch: f32,
    inside: usize,
}

/// The turn (the character turning 90 degrees on the spot in 0.5 s, then
/// holding) of `name` for `seconds`.
fn turn(name: &str, seconds: f32) -> Turned {
    let (preset, mesh) = look(name);
    let rest_strands = strands(&preset, &mesh);
    let mut lags = Vec::new();
    let (mut peak, mut stretch, mut inside) = (0.0f64, 0.0f32, 0);
    let run = Simulation::run(
        &mesh,
        preset.dynamics,
        HeadMotion::Turn,
        seconds,
        FPS,
        |frame, sim| {
            let (_, head) = HeadMotion::Turn.at(frame as f32 / FPS);
            lags.push(tip_lag(&mesh, &sim.mesh(), head));
            peak = peak.max(sim.report().kinetic_energy);
            if frame % 10 == 0 {
                let now = simulated_strands(&preset, &mesh, sim);
                inside = inside.max(points_inside(&now, bust(sim)));
                for (strand, rest) in now.iter().zip(&rest_strands) {
                    stretch = stretch.max((length(strand) / length(rest) - 1.0).abs());
                }
            }
        },
    );
    // The rigidly turned rest pose, drawn as the dynamics draw it.
    let turned = moved_strands(&preset, &mesh, &run.rest_pose(), bust(&run));
    let settled =
        farthest(&turned, &simulated_strands(&preset, &mesh, &run)) / mesh.bounding_box_diagonal();
    Turned {
        lags,
        energy: run.report().kinetic_energy / peak,
        settled,
        stretch,
        inside,
    }
}

/// Seconds from the end of the turn (0.5 s) to the tips' first swing past
/// the turned pose and back: the swing's period.
fn swing_period(lags: &[f32]) -> f32 {
    let held = (0.5 * FPS) as usize;
    let crossings: Vec<usize> = (held + 1..lags.len())
        .filter(|&i| lags[i - 1].signum() != lags[i].signum())
        .collect();
    match crossings.as_slice() {
        [first, _, third, ..] => (third - first) as f32 / FPS,
        _ => f32::INFINITY,
    }
}

/// Every built-in look moves like its hair type (the `dynamics` of its
/// preset) in the turn: long straight and wavy hair and the ponytail swing
/// (their tips lag 10 degrees or more as the turn ends at 0.5 s), coils
/// and the afro hold their shape and bounce back fast (less lag, a shorter
/// swing). And every look meets the turn's bounds: by 4 s the energy is
/// under 1% of its peak and the strands are within 1% of the hair's size
/// of the rigidly turned rest pose; no strand point enters the bust and no
/// strand's length changes by 2% on the way. Styled hair is styled on the
/// rest mesh and carried (plain styling of the moved mesh changed lengths
/// by up to 12% and put 81 points more than the authored 78 inside the
/// head). Before the prisms were pulled toward their rest volume, four
/// looks came to rest folded, 1.4-8.7% of their size from the turned pose
/// (`hairmesh::dynamics`, "No resting folds").
#[test]
fn every_look_moves_like_its_hair_type_and_settles_on_the_turned_pose() {
    let mut measured = Vec::new();
    for (name, _) in hairmesh::preset::builtin_presets() {
        let Turned {
            lags,
            energy,
            settled,
            stretch,
            inside,
        } = turn(name, 4.0);
        let (lag, period) = (lags[(0.5 * FPS) as usize], swing_period(&lags));
        println!(
            "{name}: lag {lag:.1} degrees at 0.5 s, swing {period:.2} s, energy at 4 s {energy:.1e} of its peak, {:.2}% of its size from the turned pose, strands {:.2}% longer or shorter at most, {inside} points inside the bust",
            settled * 100.0,
            stretch * 100.0
        );
        assert_eq!(inside, 0, "{name}: strand points inside the bust");
        assert!(energy < 0.01, "{name}: {energy} of its peak energy at 4 s");
        assert!(
            settled <= 0.01,
            "{name}: {settled} of its size from the turned pose at 4 s"
        );
        assert!(
            stretch <= 0.02,
            "{name}: a strand's length changed by {stretch}"
        );
        measured.push((name, lag, period));
    }
    let of = |name: &str| *measured.iter().find(|m| m.0 == name).unwrap();
    for swinging in ["straight", "wavy", "ponytail"] {
        let (_, lag, period) = of(swinging);
        assert!(lag >= 10.0, "{swinging} lags {lag} degrees");
        for springy in ["coily", "afro"] {
            let (_, spring_lag, spring_period) = of(springy);
            assert!(
                spring_lag < lag && spring_period < period,
                "{springy} (lag {spring_lag}, swing {spring_period} s) against {swinging} (lag {lag}, swing {period} s)"
            );
        }
    }
}

/// A ponytail swings from its tie: the hair mesh's vertices inside the
/// tie's band are held there, carried by the head as the roots are (at
/// the head's turn they are exactly where the turned head puts them),
/// while the tail below them lags the turn.
#[test]
fn a_ponytail_swings_from_its_tie() {
    let (preset, mesh) = look("ponytail");
    let held: Vec<(usize, usize)> = (1..mesh.layer_count())
        .flat_map(|l| (0..mesh.vertices_per_layer()).map(move |v| (l, v)))
        .filter(|&(l, v)| hairmesh::dynamics::held_by_ties(&mesh, mesh.layers[l].positions[v]))
        .collect();
    let per_layer = mesh.vertices_per_layer();
    assert!(
        held.len() >= per_layer,
        "the tie holds {} vertices, fewer than a layer ({per_layer})",
        held.len()
    );
    let (mut off, mut lag) = (0.0f32, 0.0);
    Simulation::run(
        &mesh,
        preset.dynamics,
        HeadMotion::Turn,
        0.5,
        FPS,
        |frame, sim| {
            let now = sim.mesh();
            for &(l, v) in &held {
                let carried = sim.head().transform_point3(mesh.layers[l].positions[v]);
                off = off.max(carried.distance(now.layers[l].positions[v]));
            }
            if frame == 30 {
                lag = tip_lag(&mesh, &now, sim.head());
            }
        },
    );
    println!("{} vertices held by the tie, at most {off} cm from the turned head's; tips lag {lag} degrees", held.len());
    assert!(
        off <= 1e-4,
        "a held vertex is {off} cm from where the head puts it"
    );
    assert!(
        lag >= 10.0,
        "the tail lags the head by {lag} degrees at 0.5 s"
    );
}
