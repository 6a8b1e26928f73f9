//! Fuzzing the three parsers a user feeds by hand: presets, hair mesh files
//! and viewer URLs.
//!
//! A mutation fuzzer, deterministic and bounded so that it runs in
//! `cargo test`: each target starts from every built-in document (every
//! preset, every hair mesh, every preset's URL) and applies a few random
//! mutations per case: a number swapped for an extreme one, a span deleted
//! or repeated, a byte changed, the tail cut. Whatever a parser accepts must
//! then hold up:
//!
//! * nothing panics (checked with `catch_unwind`, so the failing input is
//!   reported instead of the whole test dying);
//! * an accepted preset validates, round-trips through its JSON, and
//!   generates finite strands of bounded size;
//! * an accepted hair mesh generates finite strands of bounded size;
//! * a decoded URL gives a valid preset that survives encode and decode.
//!
//! A failing input is written to `target/fuzz-failures/` and named in the
//! failure message; keep it under `tests/data/fuzz/<target>/`, where
//! [`regression_cases_stay_fixed`] replays every file on each run. Files
//! named `*.refused.*` must also be refused by their parser: they are the
//! bad inputs that were once accepted.
//!
//! `HAIRMESH_FUZZ_CASES` sets the cases per target (default 1500) and
//! `HAIRMESH_FUZZ_SEED` the seed, for a longer hunt.

use hairmesh::app::url::{decode, encode};
use hairmesh::hairmesh::{builtin, file, HairMesh, MAX_COORDINATE};
use hairmesh::preset::{builtin_preset, builtin_presets, Preset};
use hairmesh::strands::{generate, GeneratorInputs};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

/// SplitMix64: a tiny, well-mixed generator, so the cases are the same on
/// every machine.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// Values that break arithmetic: overflow, underflow, sign, integer edges.
const EXTREMES: &[&str] = &[
    "-1",
    "0",
    "1e40",
    "-1e40",
    "1e9",
    "2147483648",
    "4294967295",
    "18446744073709551615",
    "1e-45",
    "1e-7",
    "0.9999999",
    "-0.0",
    "null",
    "\"\"",
    "[]",
    "{}",
    "true",
    "1e308",
    "100000000000000000000000",
];

/// Ordinary values, so that mutated inputs also pass the parser and reach
/// validation and generation.
const PLAUSIBLE: &[&str] = &[
    "0.5", "2", "3", "0.01", "12", "0.3", "-0.5", "1", "7", "0.95",
];

/// Tokens that change a URL's structure.
const URL_PIECES: &[&str] = &[
    "&", "=", "%", "%zz", "%00", ",", "-", "nan", "inf", "1e40", "-1e40", "#", "preset=",
];

/// Where the numbers are in `bytes`: runs of digits, signs, dots and
/// exponents that start with a digit or a minus outside a word.
fn number_spans(bytes: &[u8]) -> Vec<(usize, usize)> {
    let in_number = |b: u8| b.is_ascii_digit() || b"-+.eE".contains(&b);
    let mut spans = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let starts = (bytes[i].is_ascii_digit() || bytes[i] == b'-')
            && (i == 0 || !(bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_'));
        if starts {
            let start = i;
            while i < bytes.len() && in_number(bytes[i]) {
                i += 1;
            }
            spans.push((start, i));
        } else {
            i += 1;
        }
    }
    spans
}

fn mutate(text: &str, rng: &mut Rng, pieces: &[&str]) -> String {
    let mut bytes = text.as_bytes().to_vec();
    for _ in 0..1 + rng.below(2) {
        if bytes.is_empty() {
            break;
        }
        let at = rng.below(bytes.len());
        match rng.below(7) {
            // Swap the number (or word) at `at` for an extreme value, or
            // for a plausible one (which reaches past validation).
            0..=2 => {
                let numbers = number_spans(&bytes);
                let (start, end) = if numbers.is_empty() {
                    (at, at)
                } else {
                    numbers[rng.below(numbers.len())]
                };
                let piece = if rng.below(2) == 0 {
                    pieces[rng.below(pieces.len())]
                } else {
                    PLAUSIBLE[rng.below(PLAUSIBLE.len())]
                };
                bytes.splice(start..end, piece.bytes());
            }
            // Delete a span.
            3 => {
                let end = (at + 1 + rng.below(40)).min(bytes.len());
                bytes.drain(at..end);
            }
            // Repeat a span (duplicate keys, extra array items).
            4 => {
                let end = (at + 1 + rng.below(80)).min(bytes.len());
                let span: Vec<u8> = bytes[at..end].to_vec();
                bytes.splice(end..end, span);
            }
            // Change one byte.
            5 => {
                const REPLACEMENTS: &[u8] = b" ,:[]{}\"0-9e.x\\";
                bytes[at] = REPLACEMENTS[rng.below(REPLACEMENTS.len())];
            }
            // Cut the tail.
            _ => bytes.truncate(at),
        }
    }
    String::from_utf8_lossy(&bytes).into_owned()
}

/// Generated strands must be finite and stay within a bound that no valid
/// input exceeds (hair mesh coordinates plus every styling offset, with the
/// column spline's largest legal swing).
fn check_strands(mesh: &HairMesh, preset: &Preset) -> Result<(), String> {
    let mut preset = preset.clone();
    preset.strands.count = preset.strands.count.min(24);
    preset.strands.segments = preset.strands.segments.min(12);
    let inputs = GeneratorInputs::new(mesh, &preset);
    let vertices = generate(&inputs);
    let bound = MAX_COORDINATE * 1e4;
    for (i, v) in vertices.iter().enumerate() {
        let p = glam::Vec3::from(v.position);
        if !p.is_finite() || p.abs().max_element() > bound || !v.w.is_finite() {
            return Err(format!("strand vertex {i} is {:?} (w {})", v.position, v.w));
        }
    }
    Ok(())
}

/// What one input must satisfy; `Ok(true)` when its parser accepted it.
type Target = fn(&str) -> Result<bool, String>;

fn preset_target(text: &str) -> Result<bool, String> {
    let Ok(preset) = Preset::from_json(text) else {
        return Ok(false);
    };
    preset
        .validate()
        .map_err(|e| format!("accepted but invalid: {e}"))?;
    let again = Preset::from_json(&preset.to_json_pretty())
        .map_err(|e| format!("its own JSON is refused: {e}"))?;
    if again != preset {
        return Err("its JSON does not round-trip".into());
    }
    // Only built-in hair meshes: a mutated name must not read files.
    if let Some(mesh) = builtin::builtin(&preset.hair_mesh) {
        check_strands(&mesh, &preset)?;
    }
    Ok(true)
}

fn hair_mesh_target(text: &str) -> Result<bool, String> {
    let Ok(mesh) = file::from_json(text) else {
        return Ok(false);
    };
    mesh.validate()
        .map_err(|e| format!("accepted but invalid: {e}"))?;
    for name in ["wavy", "curly"] {
        check_strands(&mesh, &builtin_preset(name).expect("built-in"))?;
    }
    Ok(true)
}

fn url_target(text: &str) -> Result<bool, String> {
    let look = decode(text);
    look.preset
        .validate()
        .map_err(|e| format!("decoded an invalid preset: {e}"))?;
    let again = decode(&encode(&look.preset, &look.base, look.embed));
    if again.preset != look.preset {
        return Err("the decoded preset does not survive encode and decode".into());
    }
    Ok(look.notices.is_empty())
}

/// Runs `target` on `input`, turning a panic into an error.
fn run_target(target: Target, input: &str) -> Result<bool, String> {
    catch_unwind(AssertUnwindSafe(|| target(input))).unwrap_or_else(|panic| {
        let message = panic
            .downcast_ref::<String>()
            .cloned()
            .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
            .unwrap_or_default();
        Err(format!("panicked: {message}"))
    })
}

fn seeds(target: &str) -> Vec<String> {
    match target {
        "preset" => builtin_presets()
            .map(|(name, _)| builtin_preset(name).expect("built-in").to_json_pretty())
            .collect(),
        "hair_mesh" => builtin::NAMES
            .iter()
            .map(|name| file::to_json(&builtin::builtin(name).expect("built-in")))
            .collect(),
        _ => builtin_presets()
            .map(|(name, _)| {
                let mut preset = builtin_preset(name).expect("built-in");
                preset.curl.rotations += 0.5;
                preset.shading.tint = [0.9, 0.8, 0.7];
                format!("#{}", encode(&preset, name, false))
            })
            .collect(),
    }
}

fn target_of(name: &str) -> Target {
    match name {
        "preset" => preset_target,
        "hair_mesh" => hair_mesh_target,
        _ => url_target,
    }
}

fn env_number(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

fn fuzz(target_name: &str, seed_offset: u64) {
    let cases = env_number("HAIRMESH_FUZZ_CASES", 1500);
    let mut rng = Rng(env_number("HAIRMESH_FUZZ_SEED", 1) ^ seed_offset);
    let seeds = seeds(target_name);
    let pieces = if target_name == "url" {
        URL_PIECES
    } else {
        EXTREMES
    };
    let target = target_of(target_name);
    let mut accepted = 0;
    for case in 0..cases {
        let input = mutate(&seeds[rng.below(seeds.len())], &mut rng, pieces);
        match run_target(target, &input) {
            Ok(true) => accepted += 1,
            Ok(false) => {}
            Err(problem) => {
                let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("fuzz-failures");
                std::fs::create_dir_all(&dir).expect("failure directory");
                let kept = dir.join(format!("{target_name}-{case}.txt"));
                std::fs::write(&kept, &input).expect("keep the failing input");
                panic!(
                    "{target_name} case {case}: {problem}\ninput kept in {}; \
                     add it to tests/data/fuzz/{target_name}/",
                    kept.display()
                );
            }
        }
    }
    // A fuzzer that only produces refused inputs tests nothing past the
    // parser's first line.
    assert!(
        accepted * 10 >= cases,
        "{target_name}: only {accepted} of {cases} mutated inputs were accepted"
    );
}

#[test]
fn mutated_presets_are_refused_or_hold_up() {
    fuzz("preset", 0x11);
}

#[test]
fn mutated_hair_mesh_files_are_refused_or_hold_up() {
    fuzz("hair_mesh", 0x22);
}

#[test]
fn mutated_urls_decode_to_valid_presets() {
    fuzz("url", 0x33);
}

fn regression_files(target: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/fuzz")
        .join(target);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|entry| entry.expect("directory entry").path())
        .collect();
    files.sort();
    files
}

#[test]
fn regression_cases_stay_fixed() {
    let mut checked = 0;
    for target_name in ["preset", "hair_mesh", "url"] {
        for path in regression_files(target_name) {
            let input = std::fs::read_to_string(&path).expect("regression case");
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            let outcome = run_target(target_of(target_name), input.trim_end_matches('\n'));
            match outcome {
                Err(problem) => panic!("{}: {problem}", path.display()),
                Ok(true) if name.contains(".refused.") => {
                    panic!("{}: accepted, but must be refused", path.display())
                }
                Ok(_) => checked += 1,
            }
        }
    }
    assert!(checked >= 8, "only {checked} regression cases found");
}
