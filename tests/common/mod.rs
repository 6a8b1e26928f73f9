//! Helpers shared by the integration tests.
#![allow(dead_code)]

use hairmesh::generate::{generate, GeneratorInputs, StrandVertex};
use hairmesh::preset::Preset;
use std::process::{Command, Output};

/// A preset with a small strand count, for fast tests.
pub fn small(preset: &str, count: u32) -> Preset {
    let mut p = hairmesh::preset::builtin_preset(preset).expect("built-in preset");
    p.strands.count = count;
    p
}

/// Generates the strands of `preset` on the CPU.
pub fn strands_of(preset: &Preset) -> (GeneratorInputs, Vec<StrandVertex>) {
    let mesh = hairmesh::formats::preset_hair_mesh(preset).expect("hair mesh");
    let inputs = GeneratorInputs::new(&mesh, preset);
    let vertices = generate(&inputs);
    (inputs, vertices)
}

/// The same look with every amplitude 0 and no clumping.
pub fn unstyled(preset: &Preset) -> Preset {
    let mut p = preset.clone();
    p.fuzz.amplitude = 0.0;
    p.frizz.amplitude = 0.0;
    p.kink.amplitude = 0.0;
    p.curl.amplitude = 0.0;
    p.clump.percentage = 0.0;
    p
}

/// The `hairmesh` binary with `args`.
pub fn hairmesh(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_hairmesh"))
        .args(args)
        .output()
        .expect("run hairmesh")
}

pub fn stdout(output: &Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned()
}

pub fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// Runs `script` in bash with `$HAIRMESH` set to the binary (for pipes,
/// redirections and `ulimit`).
pub fn bash(script: &str) -> Output {
    Command::new("bash")
        .arg("-c")
        .arg(script)
        .env("HAIRMESH", env!("CARGO_BIN_EXE_hairmesh"))
        .output()
        .expect("run bash")
}

/// A fresh, empty directory for one test.
pub fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("hairmesh-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A Python with Pixar's `usd-core`: `.ci/run` makes it in
/// `target/usd-venv`; made here the same way when missing.
pub fn usd_python() -> std::path::PathBuf {
    let venv = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/usd-venv");
    let python = venv.join("bin/python");
    let has_usd = |python: &std::path::Path| {
        Command::new(python)
            .args(["-c", "import pxr.Usd"])
            .output()
            .is_ok_and(|o| o.status.success())
    };
    if !has_usd(&python) {
        let made = bash(&format!(
            "python3 -m venv {0} && {0}/bin/pip install -q usd-core=={1}",
            venv.display(),
            USD_CORE_VERSION
        ));
        assert!(
            made.status.success() && has_usd(&python),
            "cannot set up usd-core in {}: {}",
            venv.display(),
            stderr(&made)
        );
    }
    python
}

/// The `usd-core` release the USD test reads with (`.ci/run` installs it).
pub const USD_CORE_VERSION: &str = "26.11";

/// A `fit --json` report keeps the groom's waves (the grooms issue's
/// bounds): amplitude and wavelength within 25%, neighbours waving
/// together within 0.05. `what` names the case in the failure.
pub fn assert_waves_kept(report: &serde_json::Value, what: &str) {
    let wave = |who: &str, key: &str| report[format!("{who}_waves")][key].as_f64().unwrap();
    for key in ["amplitude_cm", "wavelength_cm"] {
        let (groom, fitted) = (wave("groom", key), wave("fitted", key));
        assert!(
            (fitted / groom - 1.0).abs() <= 0.25,
            "{what}: {key} {fitted} against the groom's {groom}"
        );
    }
    let (groom, fitted) = (
        wave("groom", "neighbour_correlation"),
        wave("fitted", "neighbour_correlation"),
    );
    assert!(
        (fitted - groom).abs() <= 0.05,
        "{what}: neighbours correlate {fitted}, in the groom {groom}"
    );
}
