//! The web viewer end to end in headless Chromium (web/e2e.mjs): the page
//! reaches `ready` with hair on the canvas, URL hashes reproduce the looks
//! that `hairmesh preset` resolves for the same keys, a garbled hash still
//! reaches `ready` with a notice, the look survives a reload, a bad preset
//! file is refused, `embed.html`'s three `<hairmesh-viewer>` elements share
//! one module and one device and talk to the page, its iframe viewer is
//! ready, and without WebGPU the WebGL2 fallback draws the default look and
//! a crowd.
//!
//! It builds the wasm first (web/build.sh). Without Chromium or Node.js the
//! test shows as ignored with the reason, except under `CI`, where
//! `.ci/run` installs them and their absence is a failure.

use libtest_mimic::{Arguments, Failed, Trial};
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn chromium() -> String {
    std::env::var("CHROMIUM").unwrap_or_else(|_| "/usr/bin/chromium".into())
}

fn missing_prerequisite() -> Option<String> {
    if !Path::new(&chromium()).exists() {
        return Some(format!(
            "no Chromium at {} (apt-get install chromium)",
            chromium()
        ));
    }
    if Command::new("node").arg("--version").output().is_err() {
        return Some("no Node.js".into());
    }
    None
}

/// `hairmesh preset` for a look, as the JSON the page must report.
fn cli_preset(args: &[&str]) -> Result<serde_json::Value, Failed> {
    let out = Command::new(env!("CARGO_BIN_EXE_hairmesh"))
        .arg("preset")
        .args(args)
        .output()?;
    if !out.status.success() {
        return Err(format!(
            "hairmesh preset {args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        )
        .into());
    }
    Ok(serde_json::from_slice(&out.stdout)?)
}

fn viewer_end_to_end() -> Result<(), Failed> {
    // The development build (no wasm-opt): what `web/serve.sh` serves.
    let build = Command::new(root().join("web/build.sh")).status()?;
    if !build.success() {
        return Err("web/build.sh failed".into());
    }
    // The page driver (playwright-core, pngjs) from npm, once.
    if !root().join("web/node_modules/playwright-core").exists() {
        let install = Command::new("npm")
            .args(["install", "--no-audit", "--no-fund", "--loglevel=error"])
            .current_dir(root().join("web"))
            .status()?;
        if !install.success() {
            return Err("npm install in web/ failed".into());
        }
    }
    // Each hash and the look the CLI resolves for the same keys. The last
    // one is what the reload must restore. Strand counts are kept low: the
    // browser draws with a CPU implementation of WebGPU here.
    let expectations = serde_json::json!({
        "": cli_preset(&[])?,
        "preset=coily&garbled&curl.rotations=abc&strands.count=-4&no.such.key=1&%ZZ=1&clump.grid=12&strands.count=2500":
            cli_preset(&["--preset", "coily", "--set", "clump.grid=12", "--set", "strands.count=2500"])?,
        // Also what embed.html's curly <hairmesh-viewer> must show.
        "preset=curly&curl.rotations=5&strands.count=10000":
            cli_preset(&["--preset", "curly", "--set", "curl.rotations=5", "--set", "strands.count=10000"])?,
        "preset=frizzy&shading.color=0.5,0.3,0.2&strands.count=2000":
            cli_preset(&["--preset", "frizzy", "--set", "shading.color=[0.5,0.3,0.2]", "--set", "strands.count=2000"])?,
    });
    // Files the page drops on itself: a hair mesh, grooms, a broken groom.
    let files = root().join("target/site/test-files");
    std::fs::create_dir_all(&files)?;
    let hairmesh = |args: &[&str]| -> Result<(), Failed> {
        let out = Command::new(env!("CARGO_BIN_EXE_hairmesh"))
            .args(args)
            .output()?;
        if !out.status.success() {
            return Err(format!(
                "hairmesh {args:?}: {}",
                String::from_utf8_lossy(&out.stderr)
            )
            .into());
        }
        Ok(())
    };
    let file = |name: &str| files.join(name).to_string_lossy().into_owned();
    hairmesh(&["mesh", "bob", "--out", &file("bob.obj")])?;
    for name in ["look.hair", "look.usda"] {
        hairmesh(&[
            "export",
            "--preset",
            "wavy",
            "--set",
            "strands.count=3000",
            "--set",
            "strands.segments=16",
            "--out",
            &file(name),
        ])?;
    }
    let hair = std::fs::read(files.join("look.hair"))?;
    std::fs::write(files.join("broken.hair"), &hair[..hair.len() / 3])?;
    let dir = root().join("target/browser-test");
    std::fs::create_dir_all(&dir)?;
    let expectations_path = dir.join("expectations.json");
    std::fs::write(
        &expectations_path,
        serde_json::to_vec_pretty(&expectations)?,
    )?;
    let status = Command::new("node")
        .arg(root().join("web/e2e.mjs"))
        .arg(root().join("target/site"))
        .arg(&expectations_path)
        .arg(dir.join("viewer.png"))
        .env("CHROMIUM", chromium())
        .status()?;
    if !status.success() {
        return Err("the browser checks failed (see above)".into());
    }
    check_downloaded_usda(&dir.join("downloaded.usda"))
}

/// The viewer's "Download strands (.usda)" opens in Pixar's usd-core (the
/// venv `.ci/run` makes) with the look's 4000 curves.
fn check_downloaded_usda(path: &Path) -> Result<(), Failed> {
    let python = root().join("target/usd-venv/bin/python");
    if !python.exists() {
        if std::env::var_os("CI").is_some() {
            return Err("under CI the usd-core venv must exist (target/usd-venv)".into());
        }
        println!("usd-core check of the download skipped: no target/usd-venv (cargo test --test cli makes it)");
        return Ok(());
    }
    let out = Command::new(python)
        .arg(root().join("tests/read_usda.py"))
        .arg(path)
        .output()?;
    if !out.status.success() {
        return Err(format!(
            "usd-core cannot read the download: {}",
            String::from_utf8_lossy(&out.stderr)
        )
        .into());
    }
    let report: serde_json::Value = serde_json::from_slice(&out.stdout)?;
    let curves = &report["curves"][0];
    let counts = curves["counts"].as_array().map_or(0, Vec::len);
    let points = curves["points"].as_array().map_or(0, Vec::len);
    if counts != 4000 || points != 4000 * 33 || report["up_axis"] != "Y" {
        return Err(format!(
            "usd-core reads {counts} curves and {points} points (expected 4000 and 132000)"
        )
        .into());
    }
    println!("usd-core reads the downloaded .usda: {counts} curves, {points} points");
    Ok(())
}

fn main() {
    let args = Arguments::from_args();
    let mut trial = Trial::test("web_viewer_end_to_end", viewer_end_to_end);
    match missing_prerequisite() {
        Some(reason) if std::env::var_os("CI").is_some() => {
            trial = Trial::test("web_viewer_end_to_end", move || {
                Err(format!("under CI the browser test must run: {reason}").into())
            });
        }
        Some(reason) => {
            println!("browser test ignored: {reason}");
            trial = trial.with_ignored_flag(true);
        }
        None => {}
    }
    libtest_mimic::run(&args, vec![trial]).exit();
}
