//! Blender 5.0 (`bpy`, Blender as a Python module) on our USD and we on
//! Blender's: our `.usda`, `.usdc` and `.usdz` import into Blender as Curves with the
//! same curve count, points and radii; what Blender exports (`.usdc`, its
//! default, and `.usda`) reads back in `hairmesh groom` with the same
//! counts and bounds.
//!
//!
//! And the look beside a path tracer, small: `tests/cycles_reference.py`
//! rebuilds a `sun-sky` scene from `render --describe` in Cycles, and the
//! picture must agree with Cycles' within loose bounds (the goals, and the
//! table for every look, are on the shading docs page and come from that
//! script at 256 px; this case is 128 px and 32 samples, to catch a broken
//! contract or a shading regression in CI's minutes).
//!
//! `bpy` is a 1 GB install, so the test does not install it: `.ci/run`
//! makes `target/bpy-venv` (Python 3.11, `bpy==5.0.1`, scikit-image).
//! Without it the tests show as ignored, with the reason; the path tracer
//! case also needs a Vulkan adapter for our side of the picture.

mod common;

use common::{hairmesh, scratch, stderr, stdout};
use hairmesh::formats::{self, GroomReading};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The Blender release the test reads and writes with (`.ci/run` installs it).
const BPY_VERSION: &str = "5.0.1";

fn blender_python() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("target/bpy-venv/bin/python")
}

/// Why the test cannot run here, if it cannot.
fn missing_bpy() -> Option<String> {
    let python = blender_python();
    let version = Command::new(&python)
        .args(["-c", "import bpy, skimage; print(bpy.app.version_string)"])
        .output();
    match version {
        Ok(out) if out.status.success() => {
            let found = String::from_utf8_lossy(&out.stdout).trim().to_string();
            (found != BPY_VERSION)
                .then(|| format!("{} has bpy {found}, not {BPY_VERSION}", python.display()))
        }
        _ => Some(format!(
            "no bpy and scikit-image at {} (.ci/run installs bpy=={BPY_VERSION} with Python 3.11)",
            python.display()
        )),
    }
}

/// Runs tests/blender_usd.py in Blender.
fn blender(args: &[&Path], mode: &str) -> Vec<u8> {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/blender_usd.py");
    let out = Command::new(blender_python())
        .arg(script)
        .arg(mode)
        .args(args)
        .output()
        .expect("run Blender's Python");
    assert!(out.status.success(), "Blender {mode}: {}", stderr(&out));
    out.stdout
}

fn round_trip() -> Result<(), libtest_mimic::Failed> {
    let dir = scratch("blender");
    let usda = dir.join("look.usda");
    let usdc = dir.join("look.usdc");
    let usdz = dir.join("look.usdz");
    for out in [&usda, &usdc, &usdz] {
        let out = hairmesh(&[
            "export",
            "--preset",
            "wavy",
            "--set",
            "strands.count=300",
            "--set",
            "strands.segments=8",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(out.status.success(), "{}", stderr(&out));
    }
    let (ours, _) = formats::read_groom_placed(&usda, &GroomReading::default())?;
    let (min, max) = ours.bounds();
    let tolerance = 1e-5 * (max - min).length();
    let widths = ours.widths.clone().expect("the export has widths");
    for file in [&usda, &usdc, &usdz] {
        let printed = String::from_utf8(blender(&[file], "import"))?;
        let last = printed.lines().last().unwrap_or_default();
        let report: serde_json::Value = serde_json::from_str(last)?;
        let objects = report.as_array().expect("a list");
        assert_eq!(objects.len(), 1, "{}: one Curves object", file.display());
        let object = &objects[0];
        assert_eq!(object["curves"], 300, "{}", file.display());
        let points: Vec<[f32; 3]> = serde_json::from_value(object["points"].clone())?;
        let radii: Vec<f32> = serde_json::from_value(object["radii"].clone())?;
        assert_eq!(points.len(), ours.points.len());
        // In the object's own space Blender keeps the file's points (Y-up
        // centimetres, as we wrote them); its transform turns them.
        for (p, q) in points.iter().zip(&ours.points) {
            let d = glam::Vec3::from_array(*p).distance(*q);
            assert!(d <= tolerance, "{}: a point moved {d} cm", file.display());
        }
        for (r, w) in radii.iter().zip(&widths) {
            assert!(
                (r - w / 2.0).abs() <= 1e-7,
                "{}: radius {r} for width {w}",
                file.display()
            );
        }
    }
    // Blender's exports, binary (its default) and text, read back.
    let back_usdc = dir.join("blender.usdc");
    let back_usda = dir.join("blender.usda");
    blender(&[&usda, &back_usdc, &back_usda], "export");
    for file in [&back_usdc, &back_usda] {
        let (theirs, _) = formats::read_groom_placed(file, &GroomReading::default())?;
        assert_eq!(theirs.counts, ours.counts, "{}", file.display());
        let (their_min, their_max) = theirs.bounds();
        assert!(
            (their_min - min).length() <= tolerance && (their_max - max).length() <= tolerance,
            "{}: bounds {their_min}..{their_max}, ours {min}..{max}",
            file.display()
        );
        let out = hairmesh(&["groom", file.to_str().unwrap()]);
        assert!(out.status.success(), "{}", stderr(&out));
        assert!(stdout(&out).contains("300 strands"), "{}", stdout(&out));
    }
    Ok(())
}

/// The small cases of `tests/cycles_reference.py`: the camera contract
/// holds (the two pictures' hair overlaps) and the look is within loose
/// bounds of Cycles' (at 256 px and 512 samples the goals are 15% and
/// ΔE 4; 128 px and 32 samples carry more noise). Front-lit, and lit
/// from behind seen from the front, where the blend decides what a pixel
/// shows (wavy measured 1.56x and ΔE 7.5 with weights falling from the
/// scene's nearest hair, 1.13x and 4.7 from the hair's shell).
fn beside_cycles(camera: &str, light: &str) -> Result<(), libtest_mimic::Failed> {
    let dir = scratch(&format!("cycles-{camera}"));
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/cycles_reference.py");
    let out = Command::new(blender_python())
        .arg(script)
        .args([
            "--hairmesh",
            env!("CARGO_BIN_EXE_hairmesh"),
            "--preset",
            "wavy",
            "--camera",
            camera,
            &format!("--light={light}"),
        ])
        .args(["--size", "128", "--strands", "20000", "--samples", "32"])
        .arg("--work")
        .arg(&dir)
        .output()
        .expect("run Blender's Python");
    assert!(
        out.status.success(),
        "cycles_reference.py: {}",
        stderr(&out)
    );
    let text = stdout(&out);
    let last = text.lines().last().unwrap_or_default();
    let report: serde_json::Value =
        serde_json::from_str(last).map_err(|e| format!("no JSON report ({e}) in: {last}"))?;
    let number = |key: &str| report[key].as_f64().unwrap_or(f64::NAN);
    let (iou, luminance, delta_e) = (
        number("silhouette_iou"),
        number("luminance_ratio"),
        number("delta_e"),
    );
    println!("beside Cycles ({camera}, light {light}): {last}");
    if iou < 0.85 {
        return Err(format!("hair silhouettes overlap {iou:.2} (IoU): the scenes differ").into());
    }
    if !(0.75..=1.33).contains(&luminance) || delta_e > 6.0 {
        return Err(format!(
            "hair luminance {luminance:.2}x Cycles', ΔE2000 {delta_e:.1}: outside 0.75-1.33x, 6"
        )
        .into());
    }
    Ok(())
}

fn main() {
    let args = libtest_mimic::Arguments::from_args();
    let mut trials = vec![
        libtest_mimic::Trial::test("blender::usd_round_trip", round_trip),
        libtest_mimic::Trial::test("blender::the_look_beside_cycles", || {
            beside_cycles("three-quarter", "-35,35")
        }),
        libtest_mimic::Trial::test("blender::backlit_hair_beside_cycles", || {
            beside_cycles("front", "180,10")
        }),
    ];
    if let Some(reason) = missing_bpy() {
        println!("Blender tests ignored: {reason}");
        trials = trials
            .into_iter()
            .map(|t| t.with_ignored_flag(true))
            .collect();
    } else if let Err(reason) = {
        if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
            std::env::set_var("XDG_RUNTIME_DIR", std::env::temp_dir());
        }
        pollster::block_on(hairmesh::gpu::GpuContext::headless())
    } {
        println!("the path tracer comparisons ignored: no GPU adapter ({reason})");
        trials = trials
            .into_iter()
            .map(|t| {
                let needs_gpu = t.name().contains("cycles");
                t.with_ignored_flag(needs_gpu)
            })
            .collect();
    }
    libtest_mimic::run(&args, trials).exit();
}
