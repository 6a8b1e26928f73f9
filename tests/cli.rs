//! The `hairmesh` binary end to end: listing, resolving, exporting (read
//! back by an independent .hair reader), info, and bad input.

mod common;

use common::{bash, hairmesh, scratch, stderr, stdout, usd_python};
use std::process::{Command, Output};

/// An independent reader of the cyHair format, written from its
/// specification (not from our writer): returns (segments per strand, points).
fn read_hair(bytes: &[u8]) -> (Vec<u32>, Vec<[f32; 3]>) {
    assert_eq!(&bytes[0..4], b"HAIR");
    let u32_at = |o: usize| u32::from_le_bytes(bytes[o..o + 4].try_into().unwrap());
    let (strands, points, flags, default_segments) = (u32_at(4), u32_at(8), u32_at(12), u32_at(16));
    let mut offset = 128;
    let segments: Vec<u32> = if flags & 1 != 0 {
        let s = (0..strands as usize)
            .map(|i| {
                u16::from_le_bytes(
                    bytes[offset + 2 * i..offset + 2 * i + 2]
                        .try_into()
                        .unwrap(),
                ) as u32
            })
            .collect();
        offset += 2 * strands as usize;
        s
    } else {
        vec![default_segments; strands as usize]
    };
    assert!(flags & 2 != 0, "points array present");
    let pts: Vec<[f32; 3]> = (0..points as usize)
        .map(|i| {
            let f = |k: usize| {
                f32::from_le_bytes(
                    bytes[offset + 12 * i + 4 * k..offset + 12 * i + 4 * k + 4]
                        .try_into()
                        .unwrap(),
                )
            };
            [f(0), f(1), f(2)]
        })
        .collect();
    offset += 12 * points as usize;
    for (flag, bytes_per_point) in [(4, 4), (8, 4), (16, 12)] {
        if flags & flag != 0 {
            offset += bytes_per_point * points as usize;
        }
    }
    assert_eq!(offset, bytes.len(), "no trailing bytes");
    assert_eq!(flags & (4 | 16), 4 | 16, "thickness and colour arrays");
    assert_eq!(segments.iter().map(|s| s + 1).sum::<u32>(), points);
    (segments, pts)
}

#[test]
fn presets_lists_every_builtin_name_first_on_its_line() {
    let out = hairmesh(&["presets"]);
    assert!(out.status.success());
    let names: Vec<String> = stdout(&out)
        .lines()
        .map(|l| l.split_whitespace().next().unwrap().to_string())
        .collect();
    for name in ["straight", "wavy", "curly", "coily", "clumped", "frizzy"] {
        assert!(
            names.iter().any(|n| n == name),
            "{name} missing from {names:?}"
        );
    }
}

#[test]
fn preset_prints_the_resolved_json() {
    let out = hairmesh(&[
        "preset",
        "--preset",
        "curly",
        "--set",
        "curl.rotations=9",
        "--set",
        "strands.count=321",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let preset = hairmesh::preset::Preset::from_json(&stdout(&out)).unwrap();
    assert_eq!(preset.curl.rotations, 9.0);
    assert_eq!(preset.strands.count, 321);
    assert_eq!(preset.hair_mesh, "bob");
}

#[test]
fn a_preset_file_is_accepted() {
    let dir = std::env::temp_dir().join(format!("hairmesh-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("look.json");
    std::fs::write(
        &path,
        r#"{"version": 1, "hair_mesh": "volume", "kink": {"amplitude": 0.2}}"#,
    )
    .unwrap();
    let out = hairmesh(&["preset", "--preset", path.to_str().unwrap()]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(stdout(&out).contains("\"volume\""));
}

#[test]
fn export_writes_strands_that_an_independent_reader_reads_back() {
    let dir = std::env::temp_dir().join(format!("hairmesh-export-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("coily.hair");
    let out = hairmesh(&[
        "export",
        "--preset",
        "coily",
        "--set",
        "strands.count=700",
        "--set",
        "strands.segments=16",
        "--out",
        path.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let (segments, points) = read_hair(&std::fs::read(&path).unwrap());
    assert_eq!(segments.len(), 700);
    assert!(segments.iter().all(|&s| s == 16));
    // The same strands as the library generates, root first.
    let mut preset = common::small("coily", 700);
    preset.strands.segments = 16;
    let (_, vertices) = common::strands_of(&preset);
    assert_eq!(points.len(), vertices.len());
    for (p, v) in points.iter().zip(&vertices) {
        assert_eq!(*p, v.position);
    }
    // Strand order and roots do not depend on the style.
    let straight = dir.join("straight.hair");
    let out = hairmesh(&[
        "export",
        "--preset",
        "straight",
        "--set",
        "hair_mesh=volume",
        "--set",
        "strands.count=700",
        "--set",
        "strands.segments=16",
        "--out",
        straight.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let (_, plain) = read_hair(&std::fs::read(&straight).unwrap());
    for strand in 0..700 {
        assert_eq!(plain[strand * 17], points[strand * 17]);
        assert_ne!(plain[strand * 17 + 16], points[strand * 17 + 16]);
    }
}

#[test]
fn info_compares_hair_mesh_and_explicit_sizes() {
    let out = hairmesh(&["info", "--preset", "straight"]);
    assert!(out.status.success());
    let text = stdout(&out);
    let value = |label: &str| -> u64 {
        let line = text
            .lines()
            .find(|l| l.starts_with(label))
            .unwrap_or_else(|| panic!("{label} in {text}"));
        line[label.len()..]
            .split_whitespace()
            .next()
            .unwrap()
            .parse()
            .unwrap()
    };
    let mesh = hairmesh::hairmesh::builtin::builtin("long").unwrap();
    assert_eq!(value("hair mesh vertices"), mesh.vertex_count() as u64);
    assert_eq!(value("hair mesh bytes"), mesh.byte_size() as u64);
    assert_eq!(value("explicit bytes"), 100_000 * 33 * 12);
}

#[test]
fn bad_input_is_a_one_line_error_and_a_failing_exit() {
    let dir = std::env::temp_dir().join(format!("hairmesh-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let broken_preset = dir.join("broken.json");
    std::fs::write(&broken_preset, "{\"curl\": {\"amplitude\": }").unwrap();
    let broken_mesh = dir.join("mesh.json");
    std::fs::write(&broken_mesh, "{\"format\": \"hairmesh/hair-mesh\", \"version\": 1, \"faces\": [[0, 1, 9]], \"uv\": [], \"layers\": []}").unwrap();
    let out_file = dir.join("x.hair");
    let out_path = out_file.to_str().unwrap();
    let mesh_arg = format!("hair_mesh={}", broken_mesh.display());
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["preset", "--set", "strands.count=-5"], "strands.count"),
        (
            vec!["preset", "--set", "strands.count=100000000"],
            "strands.count",
        ),
        (vec!["preset", "--set", "nonsense.key=1"], "nonsense.key"),
        (
            vec!["preset", "--set", "curl.amplitude=\"a lot\""],
            "curl.amplitude",
        ),
        (
            vec!["preset", "--preset", "no-such-preset"],
            "no-such-preset",
        ),
        (
            vec!["preset", "--preset", broken_preset.to_str().unwrap()],
            "malformed",
        ),
        (
            vec!["export", "--set", &mesh_arg, "--out", out_path],
            "invalid hair mesh",
        ),
        (
            vec![
                "export",
                "--set",
                "hair_mesh=/missing.json",
                "--out",
                out_path,
            ],
            "/missing.json",
        ),
        (
            vec![
                "export",
                "--set",
                "strands.count=10",
                "--out",
                "/nonexistent-dir/x.hair",
            ],
            "/nonexistent-dir/x.hair",
        ),
        (vec!["info", "--set", "fuzz.amplitude=-1"], "fuzz.amplitude"),
    ];
    for (args, expected) in cases {
        assert_one_line_error(&hairmesh(&args), expected, &format!("{args:?}"));
    }
}

#[test]
fn help_describes_the_commands() {
    let out = hairmesh(&["--help"]);
    assert!(out.status.success());
    for command in ["presets", "preset", "export", "info"] {
        assert!(stdout(&out).contains(command));
    }
}

#[test]
fn render_without_any_vulkan_driver_says_what_to_install() {
    let out = Command::new(env!("CARGO_BIN_EXE_hairmesh"))
        .args(["render", "--out", "/tmp/hairmesh-never-written.png"])
        .env("VK_ICD_FILENAMES", "/nonexistent/icd.json")
        .env("VK_DRIVER_FILES", "/nonexistent/icd.json")
        .output()
        .unwrap();
    let err = stderr(&out);
    assert!(!out.status.success());
    assert!(err.contains("no GPU adapter found"), "{err}");
    assert!(err.contains("mesa-vulkan-drivers"), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
}

#[test]
fn render_rejects_bad_sizes_and_cameras() {
    for args in [
        ["--size", "0x0"],
        ["--size", "big"],
        ["--camera", "sideways"],
        ["--camera", "10,95"],
        ["--scene", "mob"],
        ["--characters", "0"],
        ["--characters", "5000"],
        ["--lod", "maybe"],
        ["--lod-pixels", "-3"],
        ["--time", "NaN"],
        ["--time", "-1"],
        ["--light", "10,95"],
        ["--light", "-10"],
        ["--ribbon-pixels", "0"],
    ] {
        let out = hairmesh(&[
            "render",
            args[0],
            args[1],
            "--out",
            "/tmp/hairmesh-never-written.png",
        ]);
        assert!(!out.status.success(), "{args:?}");
        assert!(stderr(&out).contains(args[1]), "{args:?}: {}", stderr(&out));
        assert!(!stderr(&out).contains("panicked"));
    }
}

#[test]
fn negative_numbers_are_values_not_flags() {
    // An unknown preset fails after the arguments parse and before any GPU
    // work: the error must be about the preset, not "unexpected argument".
    for command in ["render", "aa"] {
        let out = hairmesh(
            &[
                command,
                "--preset",
                "no-such-look",
                "--camera",
                "-30,8",
                "--time",
                "0.5",
                "--light",
                "-20,-5",
                "--out",
                "/tmp/hairmesh-never-written.png",
            ][..if command == "aa" { 9 } else { 11 }],
        );
        assert!(!out.status.success());
        let err = stderr(&out);
        assert!(
            err.contains("no-such-look") && !err.contains("unexpected"),
            "{command}: {err}"
        );
    }
}

#[test]
fn bench_rejects_bad_arguments_before_touching_the_gpu() {
    for args in [
        ["--characters", "0"],
        ["--characters", "1,x"],
        ["--frames", "0"],
        ["--strands", "-1"],
        ["--timer", "sundial"],
    ] {
        let out = hairmesh(&["bench", args[0], args[1]]);
        assert!(!out.status.success(), "{args:?}");
        let err = stderr(&out);
        assert!(
            err.contains(args[1]) || err.contains(args[0]),
            "{args:?}: {err}"
        );
        assert!(!err.contains("panicked"));
    }
    let out = hairmesh(&["bench", "--preset", "no-such-look"]);
    assert!(!out.status.success());
    assert!(stderr(&out).contains("no-such-look"), "{}", stderr(&out));
}

/// Files in `dir` (temporary files of an atomic write included).
fn listing(dir: &std::path::Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

fn assert_one_line_error(out: &Output, expected: &str, what: &str) {
    let err = stderr(out);
    assert!(!out.status.success(), "{what} should fail");
    assert_ne!(out.status.code(), Some(101), "{what} panicked: {err}");
    assert!(!err.contains("panicked"), "{what} panicked: {err}");
    assert!(err.contains(expected), "{what}: {err:?} lacks {expected:?}");
    assert_eq!(err.trim_end().lines().count(), 1, "{what}: {err:?}");
}

#[test]
fn a_closed_pipe_is_not_an_error_and_a_full_disk_is_named() {
    let out = bash("set -o pipefail; \"$HAIRMESH\" preset --preset curly | head -c 10 >/dev/null");
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(stderr(&out), "");
    let out = bash("\"$HAIRMESH\" meshes > /dev/full");
    assert_one_line_error(
        &out,
        "cannot write to standard output",
        "meshes > /dev/full",
    );
}

#[test]
fn reads_are_bounded_before_they_are_whole() {
    let out = hairmesh(&["preset", "--preset", "/dev/zero"]);
    assert_one_line_error(&out, "larger than the 64 MiB limit", "--preset /dev/zero");
    let out = hairmesh(&["info", "--set", "hair_mesh=/dev/zero"]);
    assert_one_line_error(&out, "larger than the 64 MiB limit", "hair_mesh=/dev/zero");
}

#[test]
fn outputs_are_checked_before_work_and_never_overwrite_an_input() {
    let dir = scratch("outputs");
    let look = dir.join("look.json");
    let look_text = "{\"version\": 1, \"strands\": {\"count\": 10}}";
    std::fs::write(&look, look_text).unwrap();
    let mesh = dir.join("mesh.hair");
    let mesh_text =
        hairmesh::hairmesh::file::to_json(&hairmesh::hairmesh::builtin::builtin("bob").unwrap());
    std::fs::write(&mesh, &mesh_text).unwrap();
    let look_arg = look.to_str().unwrap();
    let mesh_set = format!("hair_mesh={}", mesh.display());
    let in_dir = |name: &str| dir.join(name).to_str().unwrap().to_string();
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            vec!["export".into(), "--out".into(), in_dir("x.jpg")],
            "unsupported extension .jpg; this command writes .hair or .usda",
        ),
        (
            vec!["export".into(), "--out".into(), in_dir("x.obj")],
            "unsupported extension .obj; this command writes .hair or .usda",
        ),
        (
            vec!["render".into(), "--out".into(), in_dir("x.jpg")],
            "unsupported extension .jpg; this command writes .png",
        ),
        (
            vec!["export".into(), "--out".into(), in_dir("noextension")],
            "unsupported extension (none)",
        ),
        (
            vec![
                "export".into(),
                "--out".into(),
                dir.to_str().unwrap().into(),
            ],
            "unsupported extension",
        ),
        (
            vec![
                "export".into(),
                "--preset".into(),
                look_arg.into(),
                "--out".into(),
                look_arg.into(),
            ],
            "unsupported extension .json",
        ),
        (
            vec![
                "export".into(),
                "--preset".into(),
                look_arg.into(),
                "--set".into(),
                mesh_set.clone(),
                "--out".into(),
                mesh.to_str().unwrap().into(),
            ],
            "is an input of this command",
        ),
        (
            vec![
                "export".into(),
                "--set".into(),
                "strands.count=4000000".into(),
                "--out".into(),
                in_dir("missing/x.hair"),
            ],
            "does not exist",
        ),
    ];
    for (args, expected) in cases {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let out = hairmesh(&args);
        // The memory note of a 4M-strand look may precede the error.
        let out = Output {
            stderr: stderr(&out)
                .lines()
                .filter(|l| !l.starts_with("note:"))
                .collect::<Vec<_>>()
                .join("\n")
                .into_bytes(),
            ..out
        };
        assert_one_line_error(&out, expected, &format!("{args:?}"));
    }
    // Nothing was written, and the inputs are as they were.
    assert_eq!(listing(&dir), ["look.json", "mesh.hair"]);
    assert_eq!(std::fs::read_to_string(&look).unwrap(), look_text);
    assert_eq!(std::fs::read_to_string(&mesh).unwrap(), mesh_text);
}

#[test]
fn a_write_that_fails_part_way_leaves_the_previous_file_and_no_partial_one() {
    let dir = scratch("partial");
    let target = dir.join("strands.hair");
    std::fs::write(&target, "the previous export").unwrap();
    // 64 KiB file size limit: the export (10 000 strands, about 4 MB) fails
    // part way with EFBIG.
    let out = bash(&format!(
        "ulimit -f 64; \"$HAIRMESH\" export --set strands.count=10000 --out {}",
        target.display()
    ));
    assert_one_line_error(&out, "File too large", "export past ulimit -f");
    assert_eq!(
        std::fs::read_to_string(&target).unwrap(),
        "the previous export"
    );
    assert_eq!(listing(&dir), ["strands.hair"]);
    // Without the limit, the same command replaces the file whole.
    let out = hairmesh(&[
        "export",
        "--set",
        "strands.count=10000",
        "--out",
        target.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(&std::fs::read(&target).unwrap()[..4], b"HAIR");
    assert_eq!(listing(&dir), ["strands.hair"]);
}

#[test]
fn nonsense_in_presets_and_hair_mesh_files_is_named() {
    let fuzz_case = |name: &str| {
        format!(
            "hair_mesh={}/tests/data/fuzz/hair_mesh/{name}",
            env!("CARGO_MANIFEST_DIR")
        )
    };
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            vec!["preset".into(), "--set".into(), "=5".into()],
            "--set =5: \"=5\" is not KEY=VALUE",
        ),
        (
            vec!["preset".into(), "--set".into(), "curl.rotations=1e40".into()],
            "--set curl.rotations=1e40: curl.rotations = 1e40 is out of range: must be in [-1000, 1000]",
        ),
        (
            vec!["preset".into(), "--set".into(), "version=0".into()],
            "version = 0 is not supported",
        ),
        (
            vec!["info".into(), "--set".into(), fuzz_case("tiny-w-step.refused.json")],
            "steps by 1e-7 from layer 0 to layer 1: each step must be at least 0.001",
        ),
        (
            vec!["info".into(), "--set".into(), fuzz_case("quad-with-no-corner-marker.refused.json")],
            "face 0 refers to vertex 4294967295, but layers have only 4 vertices",
        ),
        (
            vec!["info".into(), "--set".into(), fuzz_case("a-million-cm-wide.refused.json")],
            "coordinates must lie within ±10000 cm",
        ),
        (
            vec!["info".into(), "--set".into(), fuzz_case("version-0.refused.json")],
            "version 0 is not supported",
        ),
        (
            vec!["info".into(), "--set".into(), fuzz_case("duplicate-key.refused.json")],
            "duplicate field `version`",
        ),
    ];
    for (args, expected) in cases {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        assert_one_line_error(&hairmesh(&args), expected, &format!("{args:?}"));
    }
    // A read but invalid hair mesh file is not called unreadable.
    let out = hairmesh(&["info", "--set", &fuzz_case("tiny-w-step.refused.json")]);
    assert!(
        !stderr(&out).contains("neither a built-in"),
        "{}",
        stderr(&out)
    );
    // A preset file's errors name the file.
    let dir = scratch("nonsense");
    let look = dir.join("dup.json");
    std::fs::write(&look, "{\"version\": 1, \"version\": 1}").unwrap();
    let out = hairmesh(&["preset", "--preset", look.to_str().unwrap()]);
    assert_one_line_error(
        &out,
        &format!(
            "--preset {}: preset JSON is malformed: duplicate key \"version\"",
            look.display()
        ),
        "duplicate key",
    );
}

#[test]
fn info_says_larger_when_the_hair_mesh_outweighs_its_strands() {
    let out = hairmesh(&["info", "--set", "strands.count=1"]);
    assert!(out.status.success());
    assert!(
        stdout(&out).contains("larger as a hair mesh"),
        "{}",
        stdout(&out)
    );
    let out = hairmesh(&["info"]);
    assert!(stdout(&out).contains("smaller as a hair mesh"));
}

#[test]
fn the_documented_maxima_come_with_a_note_on_their_memory() {
    let out = hairmesh(&[
        "preset",
        "--set",
        "strands.count=4000000",
        "--set",
        "strands.segments=32",
    ]);
    assert!(out.status.success());
    assert!(
        stderr(&out).contains("note: 4000000 strands x 33 vertices take 3.9 GiB"),
        "{}",
        stderr(&out)
    );
    assert_eq!(stderr(&hairmesh(&["preset"])), "");
}

/// The thickness array of a `.hair` file with points, thickness and colour
/// arrays (the export's layout), read from the specification's offsets.
fn hair_thickness(bytes: &[u8]) -> Vec<f32> {
    let points = u32::from_le_bytes(bytes[8..12].try_into().unwrap()) as usize;
    let start = 128 + 12 * points;
    bytes[start..start + 4 * points]
        .chunks(4)
        .map(|b| f32::from_le_bytes(b.try_into().unwrap()))
        .collect()
}

#[test]
fn usd_core_reads_the_usda_export_and_its_points_equal_the_hair_export() {
    let dir = scratch("usd");
    let (hair, usda) = (dir.join("look.hair"), dir.join("look.usda"));
    for out in [&hair, &usda] {
        let out = hairmesh(&[
            "export",
            "--preset",
            "curly",
            "--set",
            "strands.count=400",
            "--set",
            "strands.segments=12",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(out.status.success(), "{}", stderr(&out));
    }
    let hair_bytes = std::fs::read(&hair).unwrap();
    let (segments, points) = read_hair(&hair_bytes);
    let thickness = hair_thickness(&hair_bytes);
    let script = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/read_usda.py");
    let read = Command::new(usd_python())
        .arg(script)
        .arg(&usda)
        .output()
        .expect("run the USD reader");
    assert!(read.status.success(), "{}", stderr(&read));
    let report: serde_json::Value = serde_json::from_slice(&read.stdout).expect("JSON report");
    assert_eq!(report["up_axis"], "Y");
    assert_eq!(report["meters_per_unit"], 0.01);
    let prims = report["curves"].as_array().unwrap();
    assert_eq!(prims.len(), 1, "one BasisCurves prim per character");
    let curves = &prims[0];
    assert_eq!(curves["path"], "/hair/character_0");
    assert_eq!(curves["type"], "linear");
    assert_eq!(curves["wrap"], "nonperiodic");
    let counts: Vec<u64> = serde_json::from_value(curves["counts"].clone()).unwrap();
    assert_eq!(
        counts,
        segments.iter().map(|s| *s as u64 + 1).collect::<Vec<_>>()
    );
    let usd_points: Vec<[f32; 3]> = serde_json::from_value(curves["points"].clone()).unwrap();
    assert_eq!(
        usd_points, points,
        "USD points equal the .hair points, bit for bit"
    );
    let widths: Vec<f32> = serde_json::from_value(curves["widths"].clone()).unwrap();
    assert_eq!(curves["widths_interpolation"], "vertex");
    assert_eq!(widths, thickness, "USD widths equal the .hair thickness");
    // Tapering: root 0.008 cm, tip 35% of it.
    assert_eq!(widths[0], 0.008);
    assert!((widths[12] - 0.0028).abs() < 1e-6, "{}", widths[12]);
    let extent: Vec<[f32; 3]> = serde_json::from_value(curves["extent"].clone()).unwrap();
    let computed: Vec<[f32; 3]> =
        serde_json::from_value(curves["computed_extent"].clone()).unwrap();
    for (a, b) in extent.iter().flatten().zip(computed.iter().flatten()) {
        assert!(
            (a - b).abs() < 1e-5,
            "extent {extent:?} vs USD's {computed:?}"
        );
    }
    assert_eq!(curves["st_interpolation"], "uniform");
    assert_eq!(curves["st_count"], 400);
    assert_eq!(curves["color_interpolation"], "uniform");
    let colours: Vec<[f32; 3]> = serde_json::from_value(curves["colors"].clone()).unwrap();
    assert_eq!(colours.len(), 400);
    assert!(colours.iter().flatten().all(|c| (0.0..=1.0).contains(c)));
}

#[test]
fn an_atomic_write_that_fails_part_way_keeps_the_previous_file() {
    // The writer `render` and `export` share, failing after some bytes as a
    // full disk would (render's PNG path cannot run under `ulimit -f`:
    // lavapipe itself needs to write files to start).
    let dir = scratch("atomic");
    let target = dir.join("picture.png");
    std::fs::write(&target, "the previous picture").unwrap();
    let result = hairmesh::files::write_atomically(&target, |writer| {
        use std::io::Write;
        writer.write_all(&[0u8; 100_000])?;
        Err(std::io::Error::other("disk full"))
    });
    let err = result.expect_err("the writer failed").to_string();
    assert!(
        err.contains("cannot write") && err.contains("disk full"),
        "{err}"
    );
    assert_eq!(
        std::fs::read_to_string(&target).unwrap(),
        "the previous picture"
    );
    assert_eq!(listing(&dir), ["picture.png"]);
    // And a write that succeeds replaces the file whole.
    hairmesh::files::write_atomically(&target, |writer| {
        std::io::Write::write_all(writer, b"a new picture")
    })
    .unwrap();
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "a new picture");
    assert_eq!(listing(&dir), ["picture.png"]);
}

#[test]
fn a_builtin_hair_mesh_converted_to_obj_and_back_generates_the_same_strands() {
    let dir = scratch("obj");
    let (obj, json) = (dir.join("bob.obj"), dir.join("bob.json"));
    let out = hairmesh(&["mesh", "bob", "--out", obj.to_str().unwrap()]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = std::fs::read_to_string(&obj).unwrap();
    assert_eq!(
        text.lines().filter(|l| l.starts_with("o ")).count(),
        5,
        "one object per layer"
    );
    assert!(text.contains("\nvt "), "root uv as vt");
    // OBJ back to JSON equals the built-in mesh's JSON.
    let out = hairmesh(&[
        "mesh",
        obj.to_str().unwrap(),
        "--out",
        json.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let direct = dir.join("direct.json");
    assert!(
        hairmesh(&["mesh", "bob", "--out", direct.to_str().unwrap()])
            .status
            .success()
    );
    assert_eq!(
        std::fs::read(&json).unwrap(),
        std::fs::read(&direct).unwrap()
    );
    // gzip'd: under half the size, the same JSON inside, read as it is.
    let zipped = dir.join("bob.json.gz");
    let out = hairmesh(&["mesh", "bob", "--out", zipped.to_str().unwrap()]);
    assert!(out.status.success(), "{}", stderr(&out));
    let gz = std::fs::read(&zipped).unwrap();
    assert!(gz.starts_with(&[0x1f, 0x8b]), "gzip");
    assert!(
        gz.len() * 2 < std::fs::read(&direct).unwrap().len(),
        "{} bytes",
        gz.len()
    );
    let unzipped = dir.join("unzipped.json");
    let out = hairmesh(&[
        "mesh",
        zipped.to_str().unwrap(),
        "--out",
        unzipped.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(
        std::fs::read(&unzipped).unwrap(),
        std::fs::read(&direct).unwrap()
    );
    // The strands of hair_mesh=F.obj are the strands of the built-in, bit for bit.
    let export = |mesh: &str, name: &str| {
        let file = dir.join(name);
        let out = hairmesh(&[
            "export",
            "--preset",
            "wavy",
            "--set",
            &format!("hair_mesh={mesh:?}"),
            "--set",
            "strands.count=2000",
            "--out",
            file.to_str().unwrap(),
        ]);
        assert!(out.status.success(), "{}", stderr(&out));
        std::fs::read(file).unwrap()
    };
    let (from_obj, builtin) = (
        export(obj.to_str().unwrap(), "obj.hair"),
        export("bob", "builtin.hair"),
    );
    // Past the header (whose info line names the hair mesh).
    assert_eq!(from_obj.len(), builtin.len());
    assert!(from_obj[128..] == builtin[128..], "strands differ");
}

#[test]
fn broken_hair_mesh_and_groom_files_get_one_clear_error_each() {
    let dir = scratch("broken-files");
    let write = |name: &str, bytes: &[u8]| {
        let path = dir.join(name);
        std::fs::write(&path, bytes).unwrap();
        path.to_str().unwrap().to_string()
    };
    // OBJ hair meshes, through hair_mesh=F.obj.
    let obj = {
        let out = dir.join("bob.obj");
        assert!(hairmesh(&["mesh", "bob", "--out", out.to_str().unwrap()])
            .status
            .success());
        std::fs::read_to_string(out).unwrap()
    };
    let second_layer = obj.find("o layer_01").unwrap();
    let obj_cases = [
        (
            "missing-vertex.obj",
            obj.replacen("\nv ", "\n# v ", 1),
            "vertex index 72 is out of range",
        ),
        (
            "garbage.obj",
            obj.replacen("\nv ", "\nv x ", 1),
            "is not a finite number",
        ),
        (
            "unknown.obj",
            format!("curv 1 2\n{obj}"),
            "unknown OBJ statement \"curv\"",
        ),
        ("no-objects.obj", String::from("# nothing\n"), "no objects"),
        (
            "truncated.obj",
            obj[..second_layer + 40].to_string(),
            "vertices, but the root layer has 72",
        ),
    ];
    for (name, text, expected) in obj_cases {
        let path = write(name, text.as_bytes());
        let out = hairmesh(&[
            "preset",
            "--set",
            &format!("hair_mesh={path:?}"),
            "--set",
            "strands.count=10",
        ]);
        let out = if out.status.success() {
            hairmesh(&["info", "--set", &format!("hair_mesh={path:?}")])
        } else {
            out
        };
        assert_one_line_error(&out, expected, name);
    }
    // Grooms: every reader's failure is named before any GPU work.
    let hair = dir.join("look.hair");
    let usda = dir.join("look.usda");
    for file in [&hair, &usda] {
        let out = hairmesh(&[
            "export",
            "--set",
            "strands.count=20",
            "--set",
            "strands.segments=4",
            "--out",
            file.to_str().unwrap(),
        ]);
        assert!(out.status.success(), "{}", stderr(&out));
    }
    let hair_bytes = std::fs::read(&hair).unwrap();
    let usda_text = std::fs::read_to_string(&usda).unwrap();
    let mut nan_hair = hair_bytes.clone();
    nan_hair[128..132].copy_from_slice(&f32::NAN.to_le_bytes());
    let first_point = usda_text.find("points = [(").unwrap() + "points = [(".len();
    let groom_cases: Vec<(&str, Vec<u8>, &str)> = vec![
        (
            "truncated.hair",
            hair_bytes[..hair_bytes.len() / 2].to_vec(),
            "truncated: the thickness array",
        ),
        (
            "short.hair",
            hair_bytes[..60].to_vec(),
            "shorter than the 128-byte cyHair header",
        ),
        ("nan.hair", nan_hair, "point 0 of strand 0 is [NaN"),
        (
            "truncated.usda",
            usda_text.as_bytes()[..usda_text.len() / 2].to_vec(),
            "truncated",
        ),
        (
            "counts.usda",
            usda_text.replacen("[5, 5", "[5, 6", 1).into_bytes(),
            "add up to 101, but there are 100 points",
        ),
        (
            "nan.usda",
            format!(
                "{}nan, {}",
                &usda_text[..first_point],
                &usda_text[first_point..]
            )
            .into_bytes(),
            "nan.usda: line 17: a point3f of points is (nan, ",
        ),
        (
            "nurbs.usda",
            usda_text.replace("BasisCurves", "NurbsCurves").into_bytes(),
            "only BasisCurves are read",
        ),
        (
            "binary.usdc",
            b"PXR-USDC\0\0\0\0".to_vec(),
            "12 bytes: shorter than a crate file's header",
        ),
        (
            "hair.obj",
            hair_bytes[..200].to_vec(),
            "unsupported extension",
        ),
    ];
    for (name, bytes, expected) in groom_cases {
        let path = write(name, &bytes);
        let out = hairmesh(&["groom", &path]);
        assert_one_line_error(&out, expected, name);
        let png = dir.join("out.png");
        let out = hairmesh(&["render", "--groom", &path, "--out", png.to_str().unwrap()]);
        assert_one_line_error(&out, expected, &format!("render --groom {name}"));
        assert!(!png.exists());
    }
    // A good groom is reported with its placement.
    let out = hairmesh(&[
        "groom",
        hair.to_str().unwrap(),
        "--up",
        "z",
        "--scale",
        "10",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let report = stdout(&out);
    assert!(
        report.contains(
            "cyHair groom: 20 strands, 100 points; up axis Z (--up); 10 cm per unit (--scale)"
        ),
        "{report}"
    );
}

#[test]
fn the_usda_reader_reads_what_usd_core_writes() {
    let dir = scratch("usd-in");
    let file = dir.join("groom.usda");
    let script = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/write_usda.py");
    let written = Command::new(usd_python())
        .arg(script)
        .arg(&file)
        .output()
        .expect("run usd-core");
    assert!(written.status.success(), "{}", stderr(&written));
    let report: serde_json::Value = serde_json::from_slice(&written.stdout).expect("JSON");
    let roots: Vec<[f64; 3]> = serde_json::from_value(report["roots"].clone()).unwrap();
    let mut groom = hairmesh::formats::read_groom(&file, &Default::default()).unwrap();
    assert_eq!(groom.counts.len(), 3);
    // Pinned B-splines of 5 and 4 points (each end repeated twice, as Hydra
    // expands them): 6 and 5 segments of 4 samples, plus the end; the
    // periodic triangle closes on its first point.
    assert_eq!(groom.counts, vec![25, 21, 4]);
    let placement = groom.place(None, None).unwrap();
    assert_eq!(placement.up_axis, hairmesh::formats::groom::UpAxis::Z);
    assert!(placement.up_from_file);
    assert!((placement.cm_per_unit - 0.1).abs() < 1e-7);
    // USD's own transform of each curve's first point, Z-up mm to Y-up cm.
    let firsts = [0usize, 25, 46];
    for (root, &first) in roots.iter().zip(&firsts) {
        let expected = glam::Vec3::new(root[0] as f32, root[2] as f32, -root[1] as f32) * 0.1;
        let got = groom.points[first];
        assert!(
            (got - expected).length() < 1e-4,
            "root {got} vs USD's {expected}"
        );
    }
    let widths = groom.widths.as_ref().unwrap();
    // Varying widths, 0.2 at the first root (x 0.1 cm per mm), 0.05 at its tip.
    assert!(
        (widths[0] - 0.02).abs() < 1e-6 && (widths[24] - 0.005).abs() < 1e-6,
        "{:?}",
        &widths[..25]
    );
    assert!(widths[46..].iter().all(|w| (w - 0.05).abs() < 1e-6));
    // The scalp mesh is seen, not drawn.
    let out = hairmesh(&["groom", file.to_str().unwrap()]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(stdout(&out).contains("USD groom: 3 strands, 50 points; up axis Z (from the file); 0.1 cm per unit (the file)"), "{}", stdout(&out));
}

/// `hairmesh fit` on grooms exported from the built-in looks (20 000
/// strands, the issue's known answers): the fitted preset, generated,
/// gives back hair close to the groom, with its roots, its turning and a
/// fraction of its size; and what it writes is a valid hair mesh and preset.
#[test]
fn fit_gives_back_the_known_looks() {
    let dir = scratch("fit");
    // (look, hair mesh, error bound): 1% for straight looks, 1.5% styled.
    let cases = [
        ("straight", "bob", 0.01),
        ("wavy", "long", 0.015),
        ("curly", "bob", 0.015),
        ("clumped", "long", 0.015),
    ];
    for (look, mesh, bound) in cases {
        let groom = dir.join(format!("{look}.hair"));
        let out = hairmesh(&[
            "export",
            "--preset",
            look,
            "--set",
            &format!("hair_mesh={mesh}"),
            "--set",
            "strands.count=20000",
            "--out",
            groom.to_str().unwrap(),
        ]);
        assert!(out.status.success(), "{}", stderr(&out));
        let preset = dir.join(format!("{look}-fit.json"));
        let out = hairmesh(&[
            "fit",
            groom.to_str().unwrap(),
            "--out",
            preset.to_str().unwrap(),
            "--json",
        ]);
        assert!(out.status.success(), "{look}: {}", stderr(&out));
        let report: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON report");
        let figure = |key: &str| report[key].as_f64().unwrap_or(f64::NAN);
        println!("{look} on {mesh}: {report}");
        assert!(
            figure("error") < bound,
            "{look}: error {} of the diagonal (bound {bound})",
            figure("error")
        );
        assert!(
            figure("root_error") < 0.02,
            "{look}: root error {}",
            figure("root_error")
        );
        let (groom_turning, fitted_turning) = (
            figure("groom_turning_per_cm"),
            figure("fitted_turning_per_cm"),
        );
        assert!(
            (fitted_turning / groom_turning - 1.0).abs() < 0.25,
            "{look}: turning {fitted_turning} rad/cm against the groom's {groom_turning}"
        );
        // Clumping from the convergence of nearby tips: the fit gathers
        // tips as much as the groom does (within 30%), or neither gathers.
        let (groom_gathering, fitted_gathering) = (
            figure("groom_tip_gathering"),
            figure("fitted_tip_gathering"),
        );
        if look == "clumped" || look == "curly" {
            assert!(
                (fitted_gathering / groom_gathering - 1.0).abs() < 0.3,
                "{look}: tips gathered {fitted_gathering} against the groom's {groom_gathering}"
            );
        } else {
            assert!(
                groom_gathering < 0.06 && fitted_gathering < 0.06,
                "{look}: tips gathered {fitted_gathering}, the groom's {groom_gathering}"
            );
        }
        // Waves and curls kept: the strands' deviation from their own
        // smoothed paths, its wavelength, and neighbours waving together.
        if look == "wavy" || look == "curly" {
            common::assert_waves_kept(&report, look);
        }
        // What it wrote: a preset that names a valid hair mesh, and resolves.
        let mesh_file = dir.join(format!("{look}-fit.hair-mesh.json.gz"));
        // The size the report states is the files' bytes on disk.
        let preset_file = dir.join(format!("{look}-fit.json"));
        let on_disk = std::fs::metadata(&mesh_file).unwrap().len()
            + std::fs::metadata(&preset_file).unwrap().len();
        assert_eq!(figure("fitted_bytes"), on_disk as f64, "{look}");
        assert!(
            figure("size_ratio") >= 200.0,
            "{look}: only {}x smaller",
            figure("size_ratio")
        );
        assert!(
            mesh_file.exists(),
            "the hair mesh is written beside the preset"
        );
        let info = hairmesh(&["info", "--preset", preset.to_str().unwrap()]);
        assert!(
            info.status.success(),
            "{look}: the fitted preset does not load: {}",
            stderr(&info)
        );
        assert!(
            stdout(&info).contains("strands          20000"),
            "{}",
            stdout(&info)
        );
    }
    // The curled looks get curl, the straight one none.
    let curl = |look: &str| -> f64 {
        let text = std::fs::read_to_string(dir.join(format!("{look}-fit.json"))).unwrap();
        let preset: serde_json::Value = serde_json::from_str(&text).unwrap();
        preset["curl"]["amplitude"].as_f64().unwrap()
    };
    assert_eq!(curl("straight"), 0.0);
    let clumping = |look: &str| -> f64 {
        let text = std::fs::read_to_string(dir.join(format!("{look}-fit.json"))).unwrap();
        let preset: serde_json::Value = serde_json::from_str(&text).unwrap();
        preset["clump"]["percentage"].as_f64().unwrap()
    };
    assert_eq!(
        clumping("straight"),
        0.0,
        "a straight groom gets no clumping"
    );
    assert!(
        clumping("clumped") > 0.2,
        "clumped: {}",
        clumping("clumped")
    );
    assert!(
        curl("curly") > 0.2 && curl("wavy") > 0.2,
        "curly {} wavy {}",
        curl("curly"),
        curl("wavy")
    );
}

#[test]
fn fit_refuses_bad_arguments_and_files_with_one_line() {
    let dir = scratch("fit-bad");
    let groom = dir.join("look.hair");
    let out = hairmesh(&[
        "export",
        "--set",
        "strands.count=200",
        "--out",
        groom.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let g = groom.to_str().unwrap();
    let look = dir.join("look.json");
    let l = look.to_str().unwrap();
    for (args, expected) in [
        (vec!["fit", g, "--out", l, "--layers", "1"], "--layers 1"),
        (vec!["fit", g, "--out", l, "--faces", "2"], "--faces 2"),
        (vec!["fit", g, "--out", g], "unsupported extension .hair"),
        (vec!["fit", g, "--out", l, "--mesh-out", g], "--mesh-out"),
        (vec!["fit", g, "--out", l, "--mesh-out", l], "is --out"),
        (
            vec!["fit", "/nonexistent/groom.hair", "--out", l],
            "cannot read groom",
        ),
    ] {
        let out = hairmesh(&args);
        assert_one_line_error(&out, expected, &args.join(" "));
    }
    assert!(!look.exists(), "nothing written on failure");
}

/// A negative number for any numeric option is refused naming the option
/// (not clap's "unexpected argument '-1'").
#[test]
fn negative_values_are_refused_naming_their_option() {
    let cases: [(&[&str], &str); 7] = [
        (&["render", "--size", "-1x5", "--out", "a.png"], "--size"),
        (
            &["render", "--ribbon-pixels", "-1", "--out", "a.png"],
            "--ribbon-pixels",
        ),
        (
            &[
                "render",
                "--scene",
                "crowd",
                "--characters",
                "-1",
                "--out",
                "a.png",
            ],
            "--characters",
        ),
        (&["aa", "--size", "-1"], "--size"),
        (
            &["fit", "x.hair", "--out", "a.json", "--layers", "-1"],
            "--layers",
        ),
        (
            &["fit", "x.hair", "--out", "a.json", "--faces", "-3"],
            "--faces",
        ),
        (&["groom", "x.hair", "--scale", "-1"], "--scale"),
    ];
    for (args, option) in cases {
        let out = hairmesh(args);
        let what = args.join(" ");
        let err = stderr(&out);
        assert!(
            !out.status.success() && out.status.code() != Some(101),
            "{what}: {err}"
        );
        // clap's first line names the option and the value; a hint follows.
        let first = err.lines().next().unwrap_or_default();
        assert!(
            first.contains(&format!("for '{option} <")),
            "{what}: {err:?}"
        );
        assert!(!err.contains("unexpected argument"), "{what}: {err}");
    }
}

/// Encodings: a UTF-8 byte order mark is read past, UTF-16 is named; an
/// empty key is shown as `""`.
#[test]
fn preset_files_name_their_encoding_and_empty_keys() {
    let dir = scratch("encodings");
    let bom = dir.join("bom.json");
    std::fs::write(
        &bom,
        b"\xef\xbb\xbf{\"version\": 1, \"curl\": {\"rotations\": 3}}",
    )
    .unwrap();
    let out = hairmesh(&["preset", "--preset", bom.to_str().unwrap()]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(String::from_utf8_lossy(&out.stdout).contains("\"rotations\": 3.0"));
    let utf16 = dir.join("utf16.json");
    std::fs::write(&utf16, b"\xff\xfe{\x00}\x00").unwrap();
    let out = hairmesh(&["preset", "--preset", utf16.to_str().unwrap()]);
    assert_one_line_error(&out, "UTF-16 text (little-endian", "a UTF-16 preset");
    let empty = dir.join("empty-key.json");
    std::fs::write(&empty, "{\"\": 1}").unwrap();
    let out = hairmesh(&["preset", "--preset", empty.to_str().unwrap()]);
    assert_one_line_error(&out, "unknown preset key \"\"", "an empty key");
    // An empty object under the empty key, too (it named the whole preset).
    std::fs::write(&empty, "{\"\": {}}").unwrap();
    let out = hairmesh(&["preset", "--preset", empty.to_str().unwrap()]);
    assert_one_line_error(
        &out,
        "unknown preset key \"\"",
        "an empty key's empty object",
    );
    // UTF-32 (its mark begins with UTF-16's) and UTF-16 without a mark.
    let utf32 = dir.join("utf32.json");
    std::fs::write(&utf32, b"\xff\xfe\x00\x00{\x00\x00\x00}\x00\x00\x00").unwrap();
    let out = hairmesh(&["preset", "--preset", utf32.to_str().unwrap()]);
    assert_one_line_error(&out, "UTF-32 text (little-endian", "a UTF-32 preset");
    std::fs::write(&utf16, b"{\x00}\x00").unwrap();
    let out = hairmesh(&["preset", "--preset", utf16.to_str().unwrap()]);
    assert_one_line_error(
        &out,
        "NUL bytes, no byte order mark",
        "UTF-16 without a mark",
    );
    // A look names a hair mesh that exists.
    let out = hairmesh(&["preset", "--set", "hair_mesh=no-such-mesh"]);
    assert_one_line_error(&out, "no-such-mesh", "a hair mesh that is not there");
}

/// Outputs written together (fit's hair mesh and preset) are all written
/// or none: when one cannot be, the other target keeps what it held and no
/// temporary file stays behind.
#[test]
fn outputs_written_together_are_all_or_nothing() {
    let dir = scratch("together");
    let first = dir.join("mesh.json");
    std::fs::write(&first, "the previous mesh").unwrap();
    let missing = dir.join("no-such-directory").join("look.json");
    let result = hairmesh::files::write_all_atomically(&[
        (first.as_path(), b"the new mesh".as_slice()),
        (missing.as_path(), b"the new look".as_slice()),
    ]);
    let err = result
        .expect_err("the second output cannot be written")
        .to_string();
    assert!(
        err.contains("cannot write") && err.contains("look.json"),
        "{err}"
    );
    assert_eq!(
        std::fs::read_to_string(&first).unwrap(),
        "the previous mesh"
    );
    assert_eq!(listing(&dir), ["mesh.json"]);
    // Both writable: both land.
    let second = dir.join("look.json");
    hairmesh::files::write_all_atomically(&[
        (first.as_path(), b"the new mesh".as_slice()),
        (second.as_path(), b"the new look".as_slice()),
    ])
    .unwrap();
    assert_eq!(std::fs::read_to_string(&first).unwrap(), "the new mesh");
    assert_eq!(std::fs::read_to_string(&second).unwrap(), "the new look");
    assert_eq!(listing(&dir), ["look.json", "mesh.json"]);
}
