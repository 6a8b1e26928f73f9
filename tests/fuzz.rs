//! Fuzzing the parsers a user feeds by hand: presets, hair mesh files (JSON
//! and OBJ), viewer URLs, and grooms (text USD and cyHair `.hair`).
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
//! * a decoded URL gives a valid preset that survives encode and decode;
//! * an accepted groom has counts that add up and finite points, and places
//!   and resamples for drawing into finite vertices.
//!
//! The binary targets (`.hair`, TressFX `.tfx`, USC-HairSalon `.data`,
//! binary USD `.usdc` and packaged `.usdz`) mutate bytes: header fields,
//! array values, cuts; TressFX and USC-HairSalon files are also built from
//! their structure ([`structured_tfx`], [`structured_data`]): counts and
//! offsets that mostly agree with the data after them, sometimes zero,
//! one, one too many, past the file or overflowing, coordinates sometimes
//! not finite, files sometimes cut. The others mutate text, and USD text is
//! also generated from its grammar ([`structured_usda`]): prims nested to random
//! depths (past the reader's limit too), curves with random counts, bases,
//! wraps and width interpolations, time samples, arcs to files that do not
//! exist. Every refusal must be one line.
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
use hairmesh::formats::groom::Groom;
use hairmesh::formats::{cyhair, hairsalon, obj, tfx, usd, StrandExport};
use hairmesh::generate::{generate, GeneratorInputs};
use hairmesh::hairmesh::{builtin, file, HairMesh, MAX_COORDINATE};
use hairmesh::preset::{builtin_preset, builtin_presets, Preset};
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

fn obj_target(text: &str) -> Result<bool, String> {
    let Ok(mesh) = obj::from_obj(text, "fuzzed") else {
        return Ok(false);
    };
    mesh.validate()
        .map_err(|e| format!("accepted but invalid: {e}"))?;
    check_strands(&mesh, &builtin_preset("wavy").expect("built-in"))?;
    Ok(true)
}

/// An accepted groom keeps its promises: counts add up, points are finite,
/// and it places and resamples into finite vertices.
fn check_groom(
    parsed: Result<Groom, hairmesh::formats::groom::GroomError>,
) -> Result<bool, String> {
    let mut groom = match parsed {
        Ok(groom) => groom,
        Err(e) if e.contains('\n') => {
            return Err(format!("a refusal of more than one line: {e:?}"))
        }
        Err(_) => return Ok(false),
    };
    let total: u64 = groom.counts.iter().map(|&c| c as u64).sum();
    if total != groom.points.len() as u64 || groom.counts.iter().any(|&c| c < 2) {
        return Err("accepted with counts that do not add up".into());
    }
    if groom.points.iter().any(|p| !p.is_finite()) {
        return Err("accepted a point that is not finite".into());
    }
    // A groom that reads but cannot be placed (absurd units or widths) is
    // refused there, as every command that uses it places it first.
    if groom.place(None, None).is_err() {
        return Ok(false);
    }
    {
        let drawable = groom.drawable(0.01, 1 << 16);
        if drawable.vertices.iter().any(|v| {
            !glam::Vec3::from(v.position).is_finite()
                || !v.w.is_finite()
                || !glam::Vec3::from(v.tangent).is_finite()
        }) {
            return Err("resampled into a vertex that is not finite".into());
        }
        if drawable
            .root_widths
            .iter()
            .any(|w| !(w.is_finite() && *w >= 0.0))
        {
            return Err("a drawn width is not finite".into());
        }
    }
    Ok(true)
}

fn usda_target(text: &str) -> Result<bool, String> {
    check_groom(usd::read_usda(text))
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
        "obj" => ["bob", "bangs", "long", "ponytail"]
            .iter()
            .map(|name| obj::to_obj(&builtin::builtin(name).expect("built-in")))
            .collect(),
        "usda" => {
            let mut layers = vec![std::fs::read_to_string(
                Path::new(env!("CARGO_MANIFEST_DIR"))
                    .join("tests/data/fuzz/usda/cubic-transformed.usda"),
            )
            .expect("the cubic seed layer")];
            for (name, segments) in [("wavy", 4), ("curly", 6)] {
                let mut preset = builtin_preset(name).expect("built-in");
                preset.strands.count = 12;
                preset.strands.segments = segments;
                let mesh = hairmesh::formats::preset_hair_mesh(&preset).expect("built-in mesh");
                let inputs = GeneratorInputs::new(&mesh, &preset);
                let vertices = generate(&inputs);
                let mut text = Vec::new();
                usd::write_usda(&mut text, &[StrandExport::new(&preset, &inputs, &vertices)])
                    .expect("in memory");
                layers.push(String::from_utf8(text).expect("UTF-8"));
            }
            layers
        }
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
        "obj" => obj_target,
        "usda" => usda_target,
        _ => url_target,
    }
}

/// The fewest inputs a target must accept: one in this many. A fuzzer
/// whose inputs are all refused tests nothing past the first line; but the
/// rate sits near the old floors of 5% and 10% (grammar-built USD layers:
/// 297 of 6000 at seed 31337; mutated OBJ: 1998 of 20000 at seed
/// 20261223), and such a floor failed fresh seeds for nothing.
const ACCEPTED_ONE_IN: u64 = 50;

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
    let pieces = match target_name {
        "url" => URL_PIECES,
        // OBJ and USD text hold numbers where JSON holds values of any kind.
        "obj" | "usda" => &EXTREMES[..12],
        _ => EXTREMES,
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
        accepted * ACCEPTED_ONE_IN >= cases,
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

#[test]
fn mutated_obj_hair_meshes_are_refused_or_hold_up() {
    fuzz("obj", 0x44);
}

#[test]
fn mutated_usda_grooms_are_refused_or_hold_up() {
    fuzz("usda", 0x55);
}

/// A small `.hair` file: 12 strands of the wavy look, thickness and colour.
fn hair_seed() -> Vec<u8> {
    let mut preset = builtin_preset("wavy").expect("built-in");
    preset.strands.count = 12;
    preset.strands.segments = 5;
    let mesh = hairmesh::formats::preset_hair_mesh(&preset).expect("built-in mesh");
    let inputs = GeneratorInputs::new(&mesh, &preset);
    let vertices = generate(&inputs);
    let mut bytes = Vec::new();
    cyhair::write_hair(&mut bytes, &StrandExport::new(&preset, &inputs, &vertices))
        .expect("in memory");
    bytes
}

/// Byte mutations of a binary file: a header word set to an edge value, a
/// float set to NaN, infinity or a huge value, a flag flipped, a cut.
fn mutate_bytes(seed: &[u8], rng: &mut Rng) -> Vec<u8> {
    let mut bytes = seed.to_vec();
    for _ in 0..1 + rng.below(2) {
        if bytes.len() < 4 {
            return bytes;
        }
        let at = rng.below(bytes.len() - 3) & !3;
        let word: u32 = match rng.below(6) {
            0 => [0, 1, 2, u32::MAX, u16::MAX as u32, 0x8000_0000][rng.below(6)],
            1 => [f32::NAN, f32::INFINITY, -1.0, 1e30, 0.0, -0.0][rng.below(6)].to_bits(),
            2 => u32::from_le_bytes(bytes[at..at + 4].try_into().unwrap()) ^ (1 << rng.below(32)),
            3 => {
                // A header field: counts, flags, defaults.
                let field = 4 + 4 * rng.below(6);
                let value = [0u32, 1, 3, 31, u32::MAX, 0x7fff_ffff][rng.below(6)];
                if field + 4 <= bytes.len() {
                    bytes[field..field + 4].copy_from_slice(&value.to_le_bytes());
                }
                continue;
            }
            4 => {
                bytes.truncate(rng.below(bytes.len() + 1));
                continue;
            }
            _ => rng.next() as u32,
        };
        if at + 4 <= bytes.len() {
            bytes[at..at + 4].copy_from_slice(&word.to_le_bytes());
        }
    }
    bytes
}

/// Mutates `seeds` `cases` times and reads each with `read`: a panic, an
/// accepted groom that breaks its promises or a refusal of more than one
/// line fails, with the input kept.
fn fuzz_bytes(
    name: &str,
    seeds: &[Vec<u8>],
    read: fn(&[u8]) -> Result<Groom, hairmesh::formats::groom::GroomError>,
    seed_offset: u64,
) {
    fuzz_groom_files(name, "mutated", read, seed_offset, |rng| {
        mutate_bytes(&seeds[rng.below(seeds.len())], rng)
    });
}

/// The harness of [`fuzz_bytes`] and [`fuzz_built`]: `cases` inputs from
/// `input` (each `kind`: mutated or built), read by `read`, each accepted
/// one checked ([`check_groom`]), a failing one kept.
fn fuzz_groom_files(
    name: &str,
    kind: &str,
    read: fn(&[u8]) -> Result<Groom, hairmesh::formats::groom::GroomError>,
    seed_offset: u64,
    mut input: impl FnMut(&mut Rng) -> Vec<u8>,
) {
    let cases = env_number("HAIRMESH_FUZZ_CASES", 1500);
    let mut rng = Rng(env_number("HAIRMESH_FUZZ_SEED", 1) ^ seed_offset);
    let mut accepted = 0;
    for case in 0..cases {
        let input = input(&mut rng);
        let outcome = catch_unwind(AssertUnwindSafe(|| check_groom(read(&input))))
            .unwrap_or_else(|_| Err("panicked".into()));
        match outcome {
            Ok(true) => accepted += 1,
            Ok(false) => {}
            Err(problem) => {
                let case = if kind == "built" {
                    format!("built-{case}")
                } else {
                    format!("{case}")
                };
                keep_failure(name, &case, &input, &problem)
            }
        }
    }
    assert!(
        accepted * ACCEPTED_ONE_IN >= cases,
        "{name}: only {accepted} of {cases} {kind} files were accepted"
    );
}

/// Keeps a binary input that broke target `name` (case `case`) under
/// `target/fuzz-failures/` and fails, naming it.
fn keep_failure(name: &str, case: &str, input: &[u8], problem: &str) -> ! {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("fuzz-failures");
    std::fs::create_dir_all(&dir).expect("failure directory");
    let kept = dir.join(format!("{name}-{case}.bin"));
    std::fs::write(&kept, input).expect("keep the failing input");
    panic!(
        "{name} case {case}: {problem}\ninput kept in {}; add it to tests/data/fuzz/{name}/",
        kept.display()
    );
}

/// A groom file built from its format's structure by `build`, `cases`
/// times: whatever `read` accepts holds up ([`check_groom`]), whatever it
/// refuses it refuses in one line.
fn fuzz_built(
    name: &str,
    build: fn(&mut Rng) -> Vec<u8>,
    read: fn(&[u8]) -> Result<Groom, hairmesh::formats::groom::GroomError>,
    seed_offset: u64,
) {
    fuzz_groom_files(name, "built", read, seed_offset, build);
}

/// A coordinate: a plausible one, or in a damaged file sometimes one that
/// breaks arithmetic.
fn coordinate(rng: &mut Rng, damaged: bool) -> f32 {
    if !damaged {
        return (rng.below(2001) as f32 - 1000.0) / 100.0;
    }
    match rng.below(40) {
        0 => f32::NAN,
        1 => f32::INFINITY,
        2 => -3.0e38,
        3 => 1.0e-40,
        _ => (rng.below(2001) as f32 - 1000.0) / 100.0,
    }
}

/// A count: the one that fits the file, or in a damaged file sometimes an
/// edge.
fn count(rng: &mut Rng, fitting: u32, damaged: bool) -> u32 {
    if !damaged {
        return fitting;
    }
    match rng.below(12) {
        0 => 0,
        1 => 1,
        2 => u32::MAX,
        3 => i32::MAX as u32 + 1,
        4 => fitting.wrapping_add(1),
        5 => fitting.saturating_sub(1),
        6 => 1 << 20,
        _ => fitting,
    }
}

/// Ends a built file: whole, or a damaged one sometimes cut short or
/// padded.
fn ending(rng: &mut Rng, mut bytes: Vec<u8>, damaged: bool) -> Vec<u8> {
    if !damaged {
        return bytes;
    }
    match rng.below(10) {
        0 => {
            let keep = rng.below(bytes.len() + 1);
            bytes.truncate(keep);
        }
        1 => bytes.extend(std::iter::repeat_n(0xAB, rng.below(64))),
        _ => {}
    }
    bytes
}

/// A TressFX file from its header's structure: a version, counts and
/// offsets that mostly agree with the positions that follow, sometimes
/// not (zero, one, too many, past the file, overflowing).
fn structured_tfx(rng: &mut Rng) -> Vec<u8> {
    // Half the files whole and consistent (what a reader must accept),
    // half damaged somewhere.
    let damaged = rng.below(2) == 0;
    let strands = 1 + rng.below(20) as u32;
    let per_strand = [2, 3, 4, 16, 64][rng.below(5)];
    let header = tfx::HEADER_BYTES as u32;
    let version = if damaged && rng.below(4) == 0 {
        [3.0f32, 1.0, 0.0, f32::NAN, -1.0][rng.below(5)]
    } else {
        4.0
    };
    let offset = match if damaged { rng.below(10) } else { 9 } {
        0 => 0,
        1 => header + 4 * rng.below(8) as u32,
        2 => u32::MAX - rng.below(16) as u32,
        3 => header - 4,
        _ => header,
    };
    let mut bytes = Vec::new();
    let fields = [
        version.to_bits(),
        count(rng, strands, damaged),
        count(rng, per_strand, damaged),
        offset,
        rng.next() as u32,
        rng.next() as u32,
        rng.next() as u32,
        rng.next() as u32,
    ];
    for field in fields {
        bytes.extend_from_slice(&field.to_le_bytes());
    }
    bytes.resize(tfx::HEADER_BYTES, 0);
    for i in 0..strands * per_strand {
        let w = if i % per_strand == 0 { 0.0 } else { 1.0 };
        let mut c = || coordinate(rng, damaged);
        for c in [c(), c(), c(), w] {
            bytes.extend_from_slice(&c.to_le_bytes());
        }
    }
    ending(rng, bytes, damaged)
}

/// A USC-HairSalon file from its structure: a strand count, then per
/// strand a vertex count and its points, the counts mostly agreeing with
/// the points, sometimes not (negative, zero, one, past the file).
fn structured_data(rng: &mut Rng) -> Vec<u8> {
    let damaged = rng.below(2) == 0;
    let strands = rng.below(20) as u32;
    let mut bytes = Vec::new();
    bytes.extend_from_slice(&count(rng, strands, damaged).to_le_bytes());
    for _ in 0..strands {
        // Strands of one vertex are dropped with a note (the dataset's
        // padding): a file of only those holds no groom.
        let vertices = [1u32, 2, 3, 8, 33][rng.below(5)];
        let written = if damaged && rng.below(20) == 0 {
            -(rng.below(5) as i32) as u32
        } else {
            count(rng, vertices, damaged)
        };
        bytes.extend_from_slice(&written.to_le_bytes());
        for _ in 0..vertices {
            for _ in 0..3 {
                bytes.extend_from_slice(&coordinate(rng, damaged).to_le_bytes());
            }
        }
    }
    ending(rng, bytes, damaged)
}

#[test]
fn tressfx_files_built_from_the_header_are_refused_or_hold_up() {
    fuzz_built("tfx", structured_tfx, tfx::read_tfx, 0x99);
}

#[test]
fn hairsalon_files_built_from_the_format_are_refused_or_hold_up() {
    fuzz_built("data", structured_data, hairsalon::read_data, 0xbb);
}

/// Points and counts of a small look, for the binary seeds.
fn seed_strands() -> (Vec<glam::Vec3>, u32) {
    let mut preset = builtin_preset("wavy").expect("built-in");
    preset.strands.count = 12;
    preset.strands.segments = 5;
    let mesh = hairmesh::formats::preset_hair_mesh(&preset).expect("built-in mesh");
    let vertices = generate(&GeneratorInputs::new(&mesh, &preset));
    (
        vertices
            .iter()
            .map(|v| glam::Vec3::from(v.position))
            .collect(),
        6,
    )
}

fn read_usd(bytes: &[u8]) -> Result<Groom, hairmesh::formats::groom::GroomError> {
    usd::read_usd_bytes(bytes.to_vec(), &Default::default())
}

#[test]
fn mutated_hair_files_are_refused_or_hold_up() {
    fuzz_bytes("hair", &[hair_seed()], cyhair::read_hair, 0x66);
}

#[test]
fn mutated_tressfx_files_are_refused_or_hold_up() {
    let (points, per_strand) = seed_strands();
    fuzz_bytes(
        "tfx",
        &[tfx::write_tfx(&points, per_strand)],
        tfx::read_tfx,
        0x77,
    );
}

#[test]
fn mutated_hairsalon_files_are_refused_or_hold_up() {
    let (points, per_strand) = seed_strands();
    let counts = vec![per_strand; points.len() / per_strand as usize];
    fuzz_bytes(
        "data",
        &[hairsalon::write_data(&points, &counts)],
        hairsalon::read_data,
        0x88,
    );
}

/// Binary USD as Pixar's USD writes it (`tests/data/fuzz/seeds/`), and a
/// package of our text layer.
#[test]
fn mutated_binary_and_packaged_usd_is_refused_or_holds_up() {
    let seeds_dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/fuzz/seeds");
    let usdc = std::fs::read(seeds_dir.join("curly-8.usdc")).expect("the usdc seed");
    let mut preset = builtin_preset("curly").expect("built-in");
    preset.strands.count = 8;
    preset.strands.segments = 4;
    let mesh = hairmesh::formats::preset_hair_mesh(&preset).expect("built-in mesh");
    let inputs = GeneratorInputs::new(&mesh, &preset);
    let vertices = generate(&inputs);
    let mut usdz = Vec::new();
    usd::write_usd(
        &mut usdz,
        &[StrandExport::new(&preset, &inputs, &vertices)],
        usd::UsdFormat::Package,
    )
    .expect("in memory");
    fuzz_bytes("usd", &[usdc, usdz], read_usd, 0x99);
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
    for target_name in ["preset", "hair_mesh", "url", "obj", "usda"] {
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
    type Reader = fn(&[u8]) -> Result<Groom, hairmesh::formats::groom::GroomError>;
    let binary: [(&str, Reader); 4] = [
        ("hair", cyhair::read_hair),
        ("tfx", tfx::read_tfx),
        ("data", hairsalon::read_data),
        ("usd", read_usd),
    ];
    for (target_name, read) in binary {
        for path in regression_files(target_name) {
            let input = std::fs::read(&path).expect("regression case");
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            let outcome = catch_unwind(AssertUnwindSafe(|| check_groom(read(&input))))
                .unwrap_or_else(|_| Err("panicked".into()));
            match outcome {
                Err(problem) => panic!("{}: {problem}", path.display()),
                Ok(true) if name.contains(".refused.") => {
                    panic!("{}: accepted, but must be refused", path.display())
                }
                Ok(_) => checked += 1,
            }
        }
    }
    assert!(checked >= 20, "only {checked} regression cases found");
}

/// One of `items`.
fn pick<'a>(rng: &mut Rng, items: &[&'a str]) -> &'a str {
    items[rng.below(items.len())]
}

/// A `BasisCurves` prim from USD's grammar with random structure: curve
/// counts, type, basis, wrap, widths in a random interpolation with a
/// count that may or may not match, points as a default or time samples.
fn structured_curves(rng: &mut Rng, name: &str) -> String {
    let curves = rng.below(5);
    let counts: Vec<usize> = (0..curves)
        .map(|_| {
            if rng.below(10) == 0 {
                rng.below(2)
            } else {
                4 + 3 * rng.below(3)
            }
        })
        .collect();
    let total: usize = counts.iter().sum();
    let point = |rng: &mut Rng| {
        let c = |rng: &mut Rng| (rng.below(2001) as f64 - 1000.0) / 100.0;
        format!("({}, {}, {})", c(rng), c(rng), c(rng))
    };
    let extra = usize::from(rng.below(10) == 0);
    let points: Vec<String> = (0..total + extra).map(|_| point(rng)).collect();
    let points = format!("[{}]", points.join(", "));
    let mut body = String::new();
    body.push_str(&format!(
        "        uniform token type = \"{}\"\n",
        pick(
            rng,
            &["linear", "linear", "cubic", "cubic", "cubic", "quadratic"]
        )
    ));
    body.push_str(&format!(
        "        uniform token basis = \"{}\"\n",
        pick(
            rng,
            &[
                "bezier",
                "bspline",
                "bspline",
                "catmullRom",
                "catmullRom",
                "hermite"
            ]
        )
    ));
    body.push_str(&format!(
        "        uniform token wrap = \"{}\"\n",
        pick(
            rng,
            &["nonperiodic", "periodic", "pinned", "pinned", "closed"]
        )
    ));
    let counts_text: Vec<String> = counts.iter().map(|c| c.to_string()).collect();
    body.push_str(&format!(
        "        int[] curveVertexCounts = [{}]\n",
        counts_text.join(", ")
    ));
    if rng.below(4) == 0 {
        body.push_str(&format!("        point3f[] points.timeSamples = {{\n            0: {points},\n            {}: {points},\n        }}\n", rng.below(20)));
    } else {
        body.push_str(&format!("        point3f[] points = {points}\n"));
    }
    if rng.below(3) > 0 {
        let interpolation = pick(
            rng,
            &[
                "constant",
                "uniform",
                "varying",
                "vertex",
                "faceVarying",
                "bogus",
            ],
        );
        let n = match interpolation {
            "constant" => 1,
            "uniform" => curves,
            "vertex" => total,
            _ => total.saturating_sub(curves),
        } + usize::from(rng.below(10) == 0);
        let widths: Vec<String> = (0..n)
            .map(|i| format!("{}", (i % 5) as f32 * 0.01))
            .collect();
        body.push_str(&format!(
            "        float[] widths = [{}] (interpolation = \"{interpolation}\")\n",
            widths.join(", ")
        ));
    }
    format!("    def BasisCurves \"{name}\"\n    {{\n{body}    }}\n")
}

/// A whole text layer from USD's grammar: stage metadata (some of it
/// wrong), prims nested to a random depth (now and then past the reader's
/// nesting limit), transforms, curves, and arcs to files that are not there.
fn structured_usda(rng: &mut Rng) -> String {
    let mut text = String::from("#usda 1.0\n(\n");
    text.push_str(&format!(
        "    upAxis = \"{}\"\n",
        pick(rng, &["Y", "Z", "Y", "Z", "Y", "Z", "Y", "Z", "Y", "X"])
    ));
    text.push_str(&format!(
        "    metersPerUnit = {}\n",
        pick(
            rng,
            &["0.01", "1", "0.001", "0.01", "1", "0.001", "0.01", "1", "0.01", "0", "-1", "1e-30"]
        )
    ));
    text.push_str(")\n");
    let depth = if rng.below(50) == 0 {
        300
    } else {
        rng.below(6)
    };
    for level in 0..depth {
        let arc = if rng.below(20) == 0 {
            " (\n    references = @./missing.usda@</a>\n)"
        } else {
            ""
        };
        text.push_str(&format!(
            "def {} \"p{level}\"{arc}\n{{\n",
            pick(rng, &["Xform", "Scope", ""])
        ));
        if rng.below(3) == 0 {
            text.push_str(&format!(
                "    double3 xformOp:translate = ({}, 0, 0)\n    float3 xformOp:scale = ({}, 1, 1)\n    uniform token[] xformOpOrder = [\"xformOp:translate\", \"{}\"]\n",
                rng.below(10),
                pick(rng, &["1", "1", "1", "2", "0", "-2", "1e30"]),
                pick(rng, &["xformOp:scale", "!invert!xformOp:scale", "xformOp:rotateX"]),
            ));
        }
    }
    for k in 0..1 + rng.below(2) {
        text.push_str(&structured_curves(rng, &format!("c{k}")));
    }
    for _ in 0..depth {
        text.push_str("}\n");
    }
    text
}

/// USD text built from its grammar: every layer read holds up or is
/// refused in one line, whatever its structure.
#[test]
fn usd_layers_built_from_the_grammar_are_refused_or_hold_up() {
    let cases = env_number("HAIRMESH_FUZZ_CASES", 1500);
    let mut rng = Rng(env_number("HAIRMESH_FUZZ_SEED", 1) ^ 0xaa);
    let mut accepted = 0;
    for case in 0..cases {
        let input = structured_usda(&mut rng);
        match run_target(usda_target, &input) {
            Ok(true) => accepted += 1,
            Ok(false) => {}
            Err(problem) => {
                let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("fuzz-failures");
                std::fs::create_dir_all(&dir).expect("failure directory");
                let kept = dir.join(format!("usda-structured-{case}.usda"));
                std::fs::write(&kept, &input).expect("keep the failing input");
                panic!(
                    "structured usda case {case}: {problem}\ninput kept in {}",
                    kept.display()
                );
            }
        }
    }
    assert!(
        accepted * ACCEPTED_ONE_IN >= cases,
        "only {accepted} of {cases} layers were accepted"
    );
}
