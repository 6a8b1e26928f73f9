//! Grooms in every format hairmesh reads: USD text, binary and packaged
//! (ours, and what Pixar's USD reads back), USD composition (a layer that
//! references another, sublayers, payloads), time samples, TressFX `.tfx`
//! and USC-HairSalon `.data`, each read as the same strands as the `.usda`
//! of the same groom; and the bound on memory reading a large layer.

mod common;

use common::{hairmesh, scratch, stderr, stdout, usd_python};
use glam::Vec3;
use hairmesh::formats::{self, groom::Groom, GroomReading};
use std::path::{Path, PathBuf};
use std::process::Command;

/// Exports `look` (`count` strands) to `out`.
fn export(look: &str, count: u32, out: &Path) {
    let out = hairmesh(&[
        "export",
        "--preset",
        look,
        "--set",
        &format!("strands.count={count}"),
        "--set",
        "strands.segments=8",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
}

/// A groom file read and placed in Y-up centimetres as `hairmesh` does.
fn placed(path: &Path, reading: &GroomReading) -> Groom {
    let (groom, _) = formats::read_groom_placed(path, reading)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    groom
}

/// Asserts two grooms hold the same strands: counts equal, points within
/// 1e-5 of the groom's size.
fn assert_same_strands(a: &Groom, b: &Groom, what: &str) {
    assert_eq!(a.counts, b.counts, "{what}: counts");
    let (min, max) = a.bounds();
    let tolerance = 1e-5 * (max - min).length();
    let worst = a
        .points
        .iter()
        .zip(&b.points)
        .map(|(p, q)| p.distance(*q))
        .fold(0.0f32, f32::max);
    assert!(worst <= tolerance, "{what}: points differ by {worst} cm");
}

#[test]
fn every_groom_format_reads_as_the_same_strands() {
    let dir = scratch("grooms");
    let usda = dir.join("look.usda");
    export("wavy", 300, &usda);
    let reading = GroomReading::default();
    let reference = placed(&usda, &reading);
    assert_eq!(reference.strand_count(), 300);
    let mut files: Vec<(PathBuf, GroomReading)> = Vec::new();
    let usdz = dir.join("look.usdz");
    export("wavy", 300, &usdz);
    files.push((usdz, reading));
    // A layer that references the export, one that sublayers it, one
    // that loads it as a payload: composition, followed from disk.
    let layers = [
        (
            "referencing.usda",
            "def \"hair\" (\n    references = @./look.usda@</hair>\n)\n{\n}\n",
        ),
        (
            "payload.usda",
            "def \"hair\" (\n    payload = @./look.usdz@</hair>\n)\n{\n}\n",
        ),
    ];
    for (name, body) in layers {
        let path = dir.join(name);
        std::fs::write(
            &path,
            format!("#usda 1.0\n(\n    metersPerUnit = 0.01\n    upAxis = \"Y\"\n)\n\n{body}"),
        )
        .unwrap();
        files.push((path, reading));
    }
    let sublayer = dir.join("sublayer.usda");
    std::fs::write(
        &sublayer,
        "#usda 1.0\n(\n    subLayers = [@./look.usdz@]\n)\n",
    )
    .unwrap();
    files.push((sublayer, reading));
    // TressFX (no units: taken as cm) and USC-HairSalon (metres).
    let strands = reference.counts[0];
    let tfx = dir.join("look.tfx");
    std::fs::write(&tfx, formats::tfx::write_tfx(&reference.points, strands)).unwrap();
    files.push((tfx, reading));
    let data = dir.join("look.data");
    let metres: Vec<Vec3> = reference.points.iter().map(|p| *p / 100.0).collect();
    std::fs::write(
        &data,
        formats::hairsalon::write_data(&metres, &reference.counts),
    )
    .unwrap();
    files.push((data, reading));
    for (path, reading) in &files {
        let groom = placed(path, reading);
        assert_same_strands(&reference, &groom, &path.display().to_string());
        // And the command line reads it too.
        let out = hairmesh(&["groom", path.to_str().unwrap()]);
        assert!(out.status.success(), "{}: {}", path.display(), stderr(&out));
        assert!(stdout(&out).contains("300 strands"), "{}", stdout(&out));
    }
    // An arc to a file that is not there names it.
    let dangling = dir.join("dangling.usda");
    std::fs::write(
        &dangling,
        "#usda 1.0\ndef \"hair\" (\n    references = @./missing.usda@</hair>\n)\n{\n}\n",
    )
    .unwrap();
    let out = hairmesh(&["groom", dangling.to_str().unwrap()]);
    assert!(!out.status.success());
    assert!(stderr(&out).contains("missing.usda"), "{}", stderr(&out));
    assert_eq!(
        stderr(&out).trim_end().lines().count(),
        1,
        "{}",
        stderr(&out)
    );
}

#[test]
fn pixars_usd_reads_the_binary_and_packaged_exports_as_the_text_one() {
    let dir = scratch("usd-binary");
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/read_usda.py");
    let report = |path: &Path| -> serde_json::Value {
        let read = Command::new(usd_python())
            .arg(&script)
            .arg(path)
            .output()
            .expect("run usd-core");
        assert!(
            read.status.success(),
            "{}: {}",
            path.display(),
            stderr(&read)
        );
        serde_json::from_slice(&read.stdout).expect("JSON report")
    };
    let text = dir.join("look.usda");
    export("curly", 200, &text);
    let expected = report(&text);
    assert_eq!(
        expected["curves"][0]["counts"].as_array().unwrap().len(),
        200
    );
    let path = dir.join("look.usdz");
    export("curly", 200, &path);
    assert_eq!(
        report(&path),
        expected,
        "usd-core reads the package as the text layer"
    );
    // Our binary layer: Pixar's USD reads it as the text layer, and so do we.
    let ours = dir.join("ours.usdc");
    export("curly", 200, &ours);
    assert!(std::fs::read(&ours).unwrap().starts_with(b"PXR-USDC"));
    assert_eq!(
        report(&ours),
        expected,
        "usd-core reads our .usdc as the .usda"
    );
    let reading = GroomReading::default();
    assert_same_strands(
        &placed(&text, &reading),
        &placed(&ours, &reading),
        "our .usdc",
    );
    let usdc = dir.join("look.usdc");
    // What Pixar's USD writes as binary reads as the same strands.
    let convert = Command::new(usd_python())
        .args([
            "-c",
            "import sys; from pxr import Sdf; Sdf.Layer.FindOrOpen(sys.argv[1]).Export(sys.argv[2])",
        ])
        .arg(&text)
        .arg(&usdc)
        .output()
        .expect("run usd-core");
    assert!(convert.status.success(), "{}", stderr(&convert));
    assert!(std::fs::read(&usdc).unwrap().starts_with(b"PXR-USDC"));
    assert_same_strands(
        &placed(&text, &reading),
        &placed(&usdc, &reading),
        "usd-core's .usdc",
    );
}

#[test]
fn animated_curves_are_read_at_the_time_code_asked() {
    let dir = scratch("time-code");
    let path = dir.join("animated.usda");
    std::fs::write(
        &path,
        "#usda 1.0\n(\n    metersPerUnit = 0.01\n    upAxis = \"Y\"\n)\ndef BasisCurves \"hair\"\n{\n    uniform token type = \"linear\"\n    int[] curveVertexCounts = [2]\n    point3f[] points.timeSamples = {\n        0: [(0, 0, 0), (0, -10, 0)],\n        10: [(0, 0, 0), (10, 0, 0)],\n    }\n}\n",
    )
    .unwrap();
    let tip = |time_code: Option<f64>| {
        let groom = placed(
            &path,
            &GroomReading {
                time_code,
                ..Default::default()
            },
        );
        (groom.points[1], groom.notes)
    };
    let (earliest, notes) = tip(None);
    assert_eq!(earliest, Vec3::new(0.0, -10.0, 0.0));
    assert!(
        notes
            .iter()
            .any(|n| n.contains("points has time samples; the one at time 0 is read")),
        "{notes:?}"
    );
    assert_eq!(tip(Some(10.0)).0, Vec3::new(10.0, 0.0, 0.0));
    // USD interpolates linearly between samples.
    assert_eq!(tip(Some(5.0)).0, Vec3::new(5.0, -5.0, 0.0));
    let out = hairmesh(&["groom", path.to_str().unwrap(), "--time-code", "10"]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        stdout(&out).contains("to (10.00, 0.00, 0.00) cm"),
        "{}",
        stdout(&out)
    );
    // Samples written out of time order are read in time order, as USD
    // reads them (openusd kept the file's order and misread them).
    std::fs::write(
        &path,
        "#usda 1.0\ndef BasisCurves \"hair\"\n{\n    uniform token type = \"linear\"\n    int[] curveVertexCounts = [2]\n    point3f[] points.timeSamples = {\n        10: [(0, 0, 0), (10, 0, 0)],\n        0: [(0, 0, 0), (0, -10, 0)],\n    }\n}\n",
    )
    .unwrap();
    assert_eq!(tip(None).0, Vec3::new(0.0, -10.0, 0.0));
    assert_eq!(tip(Some(10.0)).0, Vec3::new(10.0, 0.0, 0.0));
    assert_eq!(tip(Some(5.0)).0, Vec3::new(5.0, -5.0, 0.0));
    let out = hairmesh(&["groom", path.to_str().unwrap(), "--time-code", "soon"]);
    assert!(
        stderr(&out).contains("expected a time code (a finite number), got \"soon\""),
        "{}",
        stderr(&out)
    );
}

/// Reading a text layer takes at most 2.5 times its size in memory (the
/// figure the formats page states; 2.2x measured at 900 MB), plus the
/// program's own 64 MB. Measured by the kernel for the child process.
#[test]
fn reading_a_large_layer_stays_within_its_memory_bound() {
    let dir = scratch("usd-memory");
    let path = dir.join("large.usda");
    let out = hairmesh(&[
        "export",
        "--preset",
        "straight",
        "--set",
        "strands.count=12000",
        "--out",
        path.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let size = std::fs::metadata(&path).unwrap().len();
    assert!(size > 10_000_000, "{size} bytes");
    let out = Command::new("/usr/bin/time")
        .args(["-f", "peak %M KB"])
        .arg(env!("CARGO_BIN_EXE_hairmesh"))
        .arg("groom")
        .arg(&path)
        .output()
        .expect("/usr/bin/time (Debian's `time`, which .ci/run installs)");
    assert!(out.status.success(), "{}", stderr(&out));
    let peak_kb: u64 = stderr(&out)
        .lines()
        .find_map(|l| l.strip_prefix("peak ")?.strip_suffix(" KB")?.parse().ok())
        .expect("the peak");
    let peak = peak_kb * 1024;
    let bound = size * 5 / 2 + (64 << 20);
    assert!(
        peak <= bound,
        "{peak} bytes read {size} bytes: over {bound}"
    );
}

/// Strands hanging 10 cm down (-y) from roots on a grid in the xz plane,
/// `n` x `n` of them, 1 cm apart, as a `.data` file (read with --scale 1).
fn patch(n: usize, waves: bool) -> (Vec<Vec3>, Vec<u32>) {
    let mut points = Vec::new();
    for i in 0..n * n {
        let root = Vec3::new((i % n) as f32, 0.0, (i / n) as f32);
        for k in 0..12 {
            let t = k as f32 / 11.0;
            let wave = if waves { (t * 12.0).sin() * 0.3 } else { 0.0 };
            points.push(root + Vec3::new(wave, -10.0 * t, 0.0));
        }
    }
    (points, vec![12; n * n])
}

fn fit(dir: &Path, name: &str, points: &[Vec3], counts: &[u32]) -> std::process::Output {
    let groom = dir.join(format!("{name}.data"));
    std::fs::write(&groom, formats::hairsalon::write_data(points, counts)).unwrap();
    let out = dir.join(format!("{name}.json"));
    hairmesh(&[
        "fit",
        groom.to_str().unwrap(),
        "--scale",
        "1",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ])
}

/// Without `--faces` the fit chooses a face count that works: small grooms,
/// flat patches and grooms with every strand twice fit (at 300 faces they
/// failed on a degenerate face); a groom with nothing to fit is refused
/// with the reason, and nothing is written.
#[test]
fn fit_works_on_small_and_flat_grooms_and_refuses_empty_ones() {
    let dir = scratch("fit-small");
    let (points, counts) = patch(10, false);
    let (wavy, wavy_counts) = patch(10, true);
    let twice: Vec<Vec3> = wavy.chunks(12).flat_map(|s| [s, s].concat()).collect();
    for (name, points, counts) in [
        ("patch", points.clone(), counts.clone()),
        ("wavy", wavy.clone(), wavy_counts.clone()),
        ("twice", twice, vec![12; 200]),
    ] {
        let out = fit(&dir, name, &points, &counts);
        assert!(out.status.success(), "{name}: {}", stderr(&out));
        let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let faces = report["faces"].as_u64().unwrap();
        assert!((4..300).contains(&faces), "{name}: {faces} faces");
        assert!(report["error"].as_f64().unwrap() < 0.05, "{name}: {report}");
    }
    let root = Vec3::new(1.0, 2.0, 3.0);
    let refused = [
        (
            "no-length",
            vec![root; 3 * 50],
            vec![3; 50],
            "every point of the groom is at one position",
        ),
        (
            "some-length",
            (0..150)
                .map(|i| Vec3::new(i as f32 / 3.0, 0.0, 0.0).floor())
                .collect(),
            vec![3; 50],
            "every strand of the groom has no length",
        ),
        (
            "single-points",
            points[..100].to_vec(),
            vec![1; 100],
            "no strand of two points or more",
        ),
    ];
    for (name, points, counts, expected) in refused {
        let out = fit(&dir, name, &points, &counts);
        assert!(!out.status.success(), "{name} should be refused");
        // The groom's description, then one line of error.
        let err = stderr(&out);
        let last = err.trim_end().lines().last().unwrap_or_default();
        assert!(
            last.starts_with("error: ") && last.contains(expected),
            "{name}: {err}"
        );
        assert_eq!(err.matches("error").count(), 1, "{name}: {err}");
        assert!(!dir.join(format!("{name}.json")).exists());
    }
    // The preset names its hair mesh beside it: it loads from anywhere.
    let preset = dir.join("patch.json");
    let out = Command::new(env!("CARGO_BIN_EXE_hairmesh"))
        .args(["preset", "--preset", preset.to_str().unwrap()])
        .current_dir("/")
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
}

/// A groom as a hairdresser leaves wavy hair: 8 000 strands of 24-32 cm
/// from the back and top of a 9 cm head, falling down and back, grouped in
/// `locks` locks; each lock waves in a plane of its own (1 cm amplitude, a
/// period along its axis of `period` cm plus up to `spread` cm, its own
/// phase), its strands with it (a little phase and amplitude of their
/// own). Deterministic (a fixed integer hash).
fn locks_of_waves(locks: usize, period: f32, spread: f32) -> (Vec<Vec3>, Vec<u32>) {
    const STRANDS: usize = 8000;
    const POINTS: usize = 48;
    let unit = |seed: u32| -> f32 {
        let mut x = seed.wrapping_mul(0x9E37_79B9) ^ 0x85EB_CA6B;
        x ^= x >> 15;
        x = x.wrapping_mul(0x2C1B_3C6D);
        x ^= x >> 12;
        (x & 0xFF_FFFF) as f32 / 16_777_216.0
    };
    // Roots on the cap of the head above and behind its equator.
    let root_of = |seed: u32| -> Vec3 {
        let azimuth = std::f32::consts::PI * (0.15 + 0.7 * unit(seed));
        let elevation = 0.1 + 1.3 * unit(seed ^ 0x5555);
        let (sa, ca) = azimuth.sin_cos();
        let (se, ce) = elevation.sin_cos();
        9.0 * Vec3::new(ca * ce, se, -sa * ce)
    };
    let lock_roots: Vec<Vec3> = (0..locks as u32).map(|l| root_of(l * 7 + 1)).collect();
    let mut points = Vec::with_capacity(STRANDS * POINTS);
    for s in 0..STRANDS as u32 {
        let root = root_of(s * 13 + 100_003);
        let lock = (0..locks)
            .min_by(|&a, &b| {
                root.distance_squared(lock_roots[a])
                    .total_cmp(&root.distance_squared(lock_roots[b]))
            })
            .unwrap() as u32;
        let length = 24.0 + 8.0 * unit(lock * 3 + 11);
        let wavelength = period + spread * unit(lock * 5 + 17);
        let phase = std::f32::consts::TAU * unit(lock * 11 + 23) + 0.3 * unit(s * 3 + 5);
        let amplitude = 1.0 * (0.9 + 0.2 * unit(s * 7 + 9));
        let normal = root.normalize();
        // The wave's plane: across the fall, turned per lock.
        let side = normal.cross(Vec3::Y).normalize_or(Vec3::X);
        let turn = std::f32::consts::PI * (unit(lock * 13 + 29) - 0.5);
        for k in 0..POINTS {
            let t = k as f32 / (POINTS - 1) as f32;
            let along = length * t;
            // Out along the normal for the first few cm, then down.
            let fall =
                normal * 3.0 * (1.0 - (-along / 3.0).exp()) - Vec3::Y * (along - 3.0).max(0.0);
            let down = (Vec3::Y * -1.0 + normal * 0.2).normalize();
            let across = (side * turn.cos() + down.cross(side) * turn.sin()).normalize();
            let ramp = (along / 4.0).min(1.0);
            let wave =
                amplitude * ramp * (std::f32::consts::TAU * along / wavelength + phase).sin();
            points.push(root + fall + across * wave);
        }
    }
    (points, vec![POINTS as u32; STRANDS])
}

/// A fit of locks that wave together keeps their waves: amplitude and
/// wavelength within 25% of the groom's, neighbours waving together as in
/// the groom (within 0.05). Large locks (80, several faces of the fitted
/// hair mesh wide: its columns could carry the waves) and small ones (600,
/// about a face: curl and its phase noise must), waves of 7-9 cm, and
/// tight 5 cm waves, shorter than two of the hair mesh's layer spacings
/// (they must not alias into its layers).
#[test]
fn fit_keeps_the_waves_of_large_locks() {
    fit_keeps_the_waves_of(80, 7.0, 2.0);
}

#[test]
fn fit_keeps_the_waves_of_small_locks() {
    fit_keeps_the_waves_of(600, 7.0, 2.0);
}

#[test]
fn fit_keeps_tight_waves() {
    fit_keeps_the_waves_of(80, 5.0, 0.0);
}

fn fit_keeps_the_waves_of(locks: usize, period: f32, spread: f32) {
    let dir = scratch(&format!("fit-locks-{locks}-{period}"));
    let (points, counts) = locks_of_waves(locks, period, spread);
    let out = fit(&dir, "locks", &points, &counts);
    assert!(out.status.success(), "{}", stderr(&out));
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    println!("{report}");
    common::assert_waves_kept(&report, &format!("{locks} locks, {period} cm"));
    assert!(report["error"].as_f64().unwrap() < 0.02, "{report}");
    // The paper's hair mesh is about 13 KB: ours of about 300 faces at
    // most 30 KB on disk (gzip'd compact JSON).
    let mesh = std::fs::metadata(dir.join("locks.hair-mesh.json.gz"))
        .unwrap()
        .len();
    let faces = report["faces"].as_u64().unwrap();
    assert!(
        (250..=350).contains(&faces) && mesh <= 30_000,
        "{faces} faces in {mesh} bytes"
    );
}

/// A named pipe given as a layer (or referenced by one) is refused, not
/// waited on.
#[test]
fn a_named_pipe_is_not_a_layer() {
    let dir = scratch("fifo");
    let pipe = dir.join("pipe.usda");
    let made = Command::new("mkfifo").arg(&pipe).status().expect("mkfifo");
    assert!(made.success());
    let layer = dir.join("layer.usda");
    std::fs::write(&layer, "#usda 1.0\n(\n    subLayers = [@./pipe.usda@]\n)\n").unwrap();
    for (file, expected) in [
        (&layer, "pipe.usda: not a regular file"),
        (&pipe, "a named pipe"),
    ] {
        let out = hairmesh(&["groom", file.to_str().unwrap()]);
        assert!(!out.status.success());
        assert!(stderr(&out).contains(expected), "{}", stderr(&out));
    }
}

/// A long read shows a spinner on a terminal (`script` gives the command
/// one), none when piped, none with `--quiet`.
#[test]
fn progress_shows_on_a_terminal_only() {
    let dir = scratch("progress");
    let path = dir.join("look.usda");
    export("wavy", 2000, &path);
    let on_terminal = |quiet: &str| {
        let command = format!(
            "{} {quiet} groom {}",
            env!("CARGO_BIN_EXE_hairmesh"),
            path.display()
        );
        let out = Command::new("script")
            .args(["-qec", &command, "/dev/null"])
            .output()
            .expect("script (util-linux) gives the command a terminal");
        assert!(out.status.success(), "{}", stderr(&out));
        stdout(&out)
    };
    assert!(on_terminal("").contains("reading the groom"));
    assert!(!on_terminal("--quiet").contains("reading the groom"));
    let piped = hairmesh(&["groom", path.to_str().unwrap()]);
    assert!(!stderr(&piped).contains("reading the groom") && !stdout(&piped).contains('\x1b'));
}
