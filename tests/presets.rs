//! Presets: built-ins, JSON round trip, defaults for old files, unknown keys,
//! `--set`, range checks and determinism.

mod common;

use glam::Vec3;
use hairmesh::preset::{builtin_preset, builtin_presets, preset_keys, Preset};

const REQUIRED: [&str; 6] = ["straight", "wavy", "curly", "coily", "clumped", "frizzy"];

#[test]
fn the_required_presets_exist_and_round_trip() {
    let names: Vec<&str> = builtin_presets().map(|(n, _)| n).collect();
    for name in REQUIRED {
        assert!(names.contains(&name), "missing {name}");
    }
    for name in names {
        let preset = builtin_preset(name).unwrap();
        preset.validate().unwrap();
        let back = Preset::from_json(&preset.to_json_pretty()).unwrap();
        assert_eq!(back, preset, "{name}");
        assert_eq!(back.version, 1);
    }
}

#[test]
fn the_preset_keys_are_the_documented_ones() {
    let keys = preset_keys();
    for key in [
        "version",
        "hair_mesh",
        "strands.count",
        "strands.segments",
        "strands.seed",
        "strands.width",
        "fuzz.amplitude",
        "fuzz.amplitude_exponent",
        "fuzz.distribution_exponent",
        "frizz.amplitude",
        "frizz.amplitude_exponent",
        "frizz.frequency",
        "kink.amplitude",
        "kink.amplitude_exponent",
        "kink.frequency_uv",
        "kink.frequency_w",
        "curl.amplitude",
        "curl.amplitude_exponent",
        "curl.distribution_exponent",
        "curl.frequency",
        "curl.rotations",
        "clump.thickness",
        "clump.exponent",
        "clump.noise_amount",
        "clump.noise_frequency",
        "clump.grid",
        "clump.percentage",
        "clump.variation",
        "shading.model",
        "shading.melanin",
        "shading.melanin_redness",
        "shading.tint",
        "shading.roughness",
        "shading.cuticle_tilt",
        "shading.color",
    ] {
        assert!(keys.iter().any(|k| k == key), "missing key {key}");
    }
}

#[test]
fn shading_keys_parse_check_and_keep_old_colour_presets() {
    use hairmesh::preset::ShadingModel;
    let default = Preset::default();
    assert_eq!(
        default.shading.model,
        ShadingModel::Physical,
        "physical by default"
    );
    assert_eq!(default.shading.color, None);
    let set = default
        .with_assignment("shading.model=kajiya_kay")
        .and_then(|p| p.with_assignment("shading.melanin=0.8"))
        .and_then(|p| p.with_assignment("shading.tint=[1, 0.5, 0.5]"))
        .and_then(|p| p.with_assignment("shading.cuticle_tilt=3"))
        .unwrap();
    assert_eq!(set.shading.model, ShadingModel::KajiyaKay);
    assert_eq!(set.shading.melanin, 0.8);
    assert_eq!(set.shading.tint, [1.0, 0.5, 0.5]);
    // Every bad value is named.
    for (assignment, named) in [
        ("shading.model=phong", "shading.model"),
        ("shading.melanin=1.5", "shading.melanin"),
        ("shading.melanin_redness=-0.1", "shading.melanin_redness"),
        ("shading.roughness=0", "shading.roughness"),
        ("shading.cuticle_tilt=45", "shading.cuticle_tilt"),
        ("shading.tint=[2, 1, 1]", "shading.tint[0]"),
        ("shading.color=[0.5, 0.5]", "shading.color"),
    ] {
        let err = default.with_assignment(assignment).unwrap_err().to_string();
        assert!(err.contains(named), "{assignment}: {err}");
    }
    // An older preset with a direct colour loads and keeps it: the colour
    // is the albedo of the hair volume, so it maps to absorption and back.
    let old = Preset::from_json(
        r#"{"version": 1, "shading": {"color": [0.24, 0.15, 0.09], "specular": 1.0, "variation": 0.3}}"#,
    )
    .unwrap();
    assert_eq!(old.shading.color, Some([0.24, 0.15, 0.09]));
    let albedo = old
        .shading
        .albedo()
        .to_array()
        .map(hairmesh::preset::linear_to_srgb);
    for (a, b) in albedo.iter().zip([0.24, 0.15, 0.09]) {
        assert!((a - b).abs() < 1e-3, "{albedo:?}");
    }
    // It round-trips through JSON, and `null` removes it again.
    assert_eq!(Preset::from_json(&old.to_json_pretty()).unwrap(), old);
    let cleared = old.with_assignment("shading.color=null").unwrap();
    assert_eq!(cleared.shading.color, None);
    assert!(!Preset::default().to_json_pretty().contains("color"));
}

#[test]
fn an_old_partial_file_loads_with_defaults() {
    let preset = Preset::from_json(r#"{"version": 1, "curl": {"amplitude": 0.5}}"#).unwrap();
    assert_eq!(preset.curl.amplitude, 0.5);
    assert_eq!(preset.curl.rotations, Preset::default().curl.rotations);
    assert_eq!(preset.strands, Preset::default().strands);
    // No version at all is read as the current one.
    assert_eq!(Preset::from_json("{}").unwrap(), Preset::default());
}

#[test]
fn unknown_keys_are_reported_by_name() {
    let err = Preset::from_json(r#"{"curl": {"amplitude": 0.5, "rotation": 3}, "colour": 1}"#)
        .unwrap_err()
        .to_string();
    assert!(err.contains("curl.rotation"), "{err}");
    assert!(err.contains("colour"), "{err}");
}

#[test]
fn bad_documents_and_values_are_one_line_errors() {
    let cases = [
        ("{", "malformed"),
        ("[1, 2]", "top level must be an object"),
        (r#"{"version": 2}"#, "version = 2 is not supported"),
        (r#"{"version": 0}"#, "version = 0 is not supported"),
        (
            r#"{"version": 1, "curl": {"amplitude": 0.5}, "curl": {}}"#,
            "duplicate key \"curl\"",
        ),
        (
            r#"{"curl": {"amplitude": 0.5, "amplitude": 0.1}}"#,
            "duplicate key \"amplitude\"",
        ),
        (
            r#"{"strands": {"count": -3}}"#,
            "strands.count expects a non-negative integer",
        ),
        (
            r#"{"strands": {"count": 1.5}}"#,
            "strands.count expects a non-negative integer",
        ),
        (
            r#"{"strands": {"count": 0}}"#,
            "strands.count = 0 is out of range",
        ),
        (
            r#"{"strands": {"count": 99999999}}"#,
            "strands.count = 99999999 is out of range",
        ),
        (
            r#"{"strands": {"count": 4000000, "segments": 255}}"#,
            "exceeds",
        ),
        (
            r#"{"fuzz": {"amplitude": "big"}}"#,
            "fuzz.amplitude expects a number",
        ),
        (
            r#"{"fuzz": {"amplitude": -1}}"#,
            "fuzz.amplitude = -1 is out of range",
        ),
        (
            r#"{"clump": {"percentage": 1.5}}"#,
            "clump.percentage = 1.5 is out of range",
        ),
        (
            r#"{"clump": {"grid": 0}}"#,
            "clump.grid = 0 is out of range",
        ),
        (r#"{"curl": {"amplitude": 1e39}}"#, "curl.amplitude"),
        (r#"{"hair_mesh": 3}"#, "hair_mesh expects a string"),
        (r#"{"curl": 3}"#, "curl expects an object"),
    ];
    for (text, expected) in cases {
        let err = Preset::from_json(text).expect_err(text).to_string();
        assert!(
            err.contains(expected),
            "{text}: {err:?} should mention {expected:?}"
        );
        assert!(!err.contains('\n'), "{err:?}");
    }
}

#[test]
fn set_assignments_apply_and_are_checked() {
    let base = builtin_preset("curly").unwrap();
    let p = base.with_assignment("curl.rotations=7.5").unwrap();
    assert_eq!(p.curl.rotations, 7.5);
    assert_eq!(
        p.curl.amplitude, base.curl.amplitude,
        "other keys untouched"
    );
    assert_eq!(
        base.with_assignment("hair_mesh=long").unwrap().hair_mesh,
        "long"
    );
    assert_eq!(
        base.with_assignment("hair_mesh=\"bob\"").unwrap().hair_mesh,
        "bob"
    );
    assert_eq!(
        base.with_assignment("strands.count=1234")
            .unwrap()
            .strands
            .count,
        1234
    );
    for (assignment, expected) in [
        ("curl.rotatons=3", "unknown preset key curl.rotatons"),
        ("curl=3", "curl expects an object"),
        ("strands.count=-5", "non-negative integer"),
        ("strands.count=lots", "non-negative integer"),
        ("strands.count=5000000000", "non-negative integer"),
        ("fuzz.amplitude=[1]", "expects a number"),
        ("no-equals-sign", "KEY=VALUE"),
        ("=5", "\"=5\" is not KEY=VALUE"),
        (" =5", "is not KEY=VALUE"),
        ("clump.variation=2", "out of range"),
    ] {
        let err = base
            .with_assignment(assignment)
            .expect_err(assignment)
            .to_string();
        assert!(err.contains(expected), "{assignment}: {err:?}");
    }
}

#[test]
fn generation_is_deterministic_bit_for_bit() {
    for name in ["coily", "clumped"] {
        let preset = common::small(name, 2000);
        let (_, a) = common::strands_of(&preset);
        let (_, b) = common::strands_of(&preset);
        assert_eq!(
            bytemuck::cast_slice::<_, u8>(&a),
            bytemuck::cast_slice::<_, u8>(&b)
        );
        // One strand at a time (as a GPU invocation would) gives the same bits
        // as the threaded generator.
        let mesh = hairmesh::formats::preset_hair_mesh(&preset).unwrap();
        let inputs = hairmesh::generate::GeneratorInputs::new(&mesh, &preset);
        let n = inputs.vertices_per_strand();
        let mut one = vec![hairmesh::generate::StrandVertex::default(); n];
        for strand in [0usize, 777, 1999] {
            hairmesh::generate::generate_strand(&inputs, strand as u32, &mut one);
            assert_eq!(&one[..], &a[strand * n..(strand + 1) * n]);
        }
    }
}

#[test]
fn roots_depend_only_on_mesh_count_and_seed() {
    let wavy = common::small("wavy", 1500);
    let mut clumped = common::small("clumped", 1500);
    clumped.hair_mesh = wavy.hair_mesh.clone();
    let (inputs, a) = common::strands_of(&wavy);
    let (_, b) = common::strands_of(&clumped);
    let n = inputs.vertices_per_strand();
    for strand in 0..1500 {
        assert_eq!(a[strand * n].position, b[strand * n].position);
    }
    let mut reseeded = wavy.clone();
    reseeded.strands.seed = 2;
    let (_, c) = common::strands_of(&reseeded);
    assert_ne!(a[0].position, c[0].position, "the seed moves the roots");
}

#[test]
fn built_in_presets_look_clearly_different() {
    // Mean vertex distance between each pair of looks on a shared mesh, or
    // a different mesh outright.
    let names: Vec<&str> = builtin_presets().map(|(n, _)| n).collect();
    let strands: Vec<(String, Vec<Vec3>)> = names
        .iter()
        .map(|name| {
            let (_, v) = common::strands_of(&common::small(name, 500));
            (
                builtin_preset(name).unwrap().hair_mesh,
                v.iter().map(|x| Vec3::from(x.position)).collect(),
            )
        })
        .collect();
    for i in 0..names.len() {
        for j in 0..i {
            if strands[i].0 != strands[j].0 {
                continue;
            }
            let mean: f32 = strands[i]
                .1
                .iter()
                .zip(&strands[j].1)
                .map(|(a, b)| a.distance(*b))
                .sum::<f32>()
                / strands[i].1.len() as f32;
            assert!(
                mean > 0.1,
                "{} and {} differ by only {mean} cm on average",
                names[i],
                names[j]
            );
        }
    }
}

#[test]
fn built_in_presets_are_json_overlays_of_their_differences_from_the_default() {
    use hairmesh::preset::{builtin_overlay, flatten};
    let default = Preset::default();
    let default_leaves = flatten(&default.to_value());
    let keys = preset_keys();
    for (name, _) in builtin_presets() {
        let text = builtin_overlay(name).unwrap();
        let overlay: serde_json::Value = serde_json::from_str(text).expect(name);
        let overlay_keys: Vec<String> = flatten(&overlay).into_iter().map(|(k, _)| k).collect();
        for key in &overlay_keys {
            assert!(keys.contains(key), "{name}: {key} is not a preset key");
        }
        // Read as a user's file is: overlaid on the default.
        let preset = builtin_preset(name).unwrap();
        assert_eq!(
            preset,
            Preset::from_value(&default, &overlay).unwrap(),
            "{name}"
        );
        assert_eq!(preset, Preset::from_json(text).unwrap(), "{name}");
        // The overlay names exactly the keys where the look differs from
        // the default: nothing missing, nothing restated.
        let mut differing: Vec<String> = flatten(&preset.to_value())
            .into_iter()
            .filter(|leaf| !default_leaves.contains(leaf))
            .map(|(k, _)| k)
            .collect();
        let mut named = overlay_keys.clone();
        differing.sort();
        named.sort();
        assert_eq!(differing, named, "{name}");
    }
}

#[test]
fn the_key_table_names_every_field_once_and_reaches_it() {
    use hairmesh::preset::keys::{key, key_of, keys, Kind, SECTIONS, TOP_LEVEL};
    use hairmesh::preset::{flatten, key_template, ShadingModel};
    // One entry per leaf of the JSON document, no more, no fewer.
    let mut names: Vec<String> = keys().map(|k| k.name.to_string()).collect();
    names.sort();
    let mut leaves: Vec<String> = flatten(&key_template())
        .into_iter()
        .map(|(k, _)| k)
        .collect();
    leaves.sort();
    assert_eq!(names, leaves);
    assert_eq!(names, preset_keys());
    for top in TOP_LEVEL {
        assert!(!top.name.contains('.'), "{}", top.name);
    }
    for section in SECTIONS {
        assert!(!section.title.is_empty());
        for k in section.keys {
            assert!(
                k.name.starts_with(&format!("{}.", section.name)),
                "{}",
                k.name
            );
        }
    }
    // Each accessor reaches the field its name says: writing through it
    // changes that leaf of the document and no other.
    let default = Preset::default();
    let before = flatten(&default.to_value());
    for spec in keys() {
        assert!(
            !spec.label.is_empty() && !spec.tooltip.is_empty(),
            "{}",
            spec.name
        );
        assert!(std::ptr::eq(key(spec.name).unwrap(), spec));
        let mut p = default.clone();
        match &spec.kind {
            Kind::Version(f) => *(f.get_mut)(&mut p) += 7,
            Kind::HairMesh(f) => *(f.get_mut)(&mut p) = "elsewhere".into(),
            Kind::Real { field, .. } => *(field.get_mut)(&mut p) += 0.5,
            Kind::Count { field, .. } => *(field.get_mut)(&mut p) += 7,
            Kind::Rgb { field, .. } => *(field.get_mut)(&mut p) = [0.25, 0.5, 0.75],
            Kind::OptionalRgb { field, .. } => *(field.get_mut)(&mut p) = Some([0.25, 0.5, 0.75]),
            Kind::Model(f) => *(f.get_mut)(&mut p) = ShadingModel::KajiyaKay,
            Kind::Switch(f) => *(f.get_mut)(&mut p) ^= true,
        }
        let changed: Vec<String> = flatten(&p.to_value())
            .into_iter()
            .filter(|leaf| !before.contains(leaf))
            .map(|(k, _)| k)
            .collect();
        assert_eq!(changed, [spec.name], "{}", spec.name);
        // And the field leads back to its key.
        let found = match &spec.kind {
            Kind::Version(f) => key_of(&p, (f.get)(&p)),
            Kind::HairMesh(f) => key_of(&p, (f.get)(&p)),
            Kind::Real { field, .. } => key_of(&p, (field.get)(&p)),
            Kind::Count { field, .. } => key_of(&p, (field.get)(&p)),
            Kind::Rgb { field, .. } => key_of(&p, (field.get)(&p)),
            Kind::OptionalRgb { field, .. } => key_of(&p, (field.get)(&p)),
            Kind::Model(f) => key_of(&p, (f.get)(&p)),
            Kind::Switch(f) => key_of(&p, (f.get)(&p)),
        };
        assert_eq!(found.name, spec.name);
    }
}

/// An object where a value belongs is an error naming the key, in a file
/// and through `--set`; an empty section changes nothing; a dotted key in a
/// file is refused, so no key can be given twice in two spellings.
#[test]
fn empty_objects_and_dotted_keys_are_named() {
    let refused = [
        (r#"{"strands":{"count":{}}}"#, "strands.count expects"),
        (r#"{"shading":{"tint":{}}}"#, "shading.tint expects"),
        (r#"{"version":{}}"#, "version expects"),
        (r#"{"hair_mesh":{}}"#, "hair_mesh expects"),
        (
            r#"{"strands":{"count":5},"strands.count":6}"#,
            "\"strands.count\": a dotted key",
        ),
        (
            r#"{"curl":{"rotations.x":1}}"#,
            "\"rotations.x\": a dotted key",
        ),
    ];
    for (text, expected) in refused {
        let err = Preset::from_json(text).expect_err(text).to_string();
        assert!(err.contains(expected), "{text}: {err}");
    }
    assert_eq!(
        Preset::from_json(r#"{"curl":{}}"#).unwrap(),
        Preset::default()
    );
    let err = Preset::default()
        .with_assignment("strands.count={}")
        .unwrap_err()
        .to_string();
    assert!(err.contains("strands.count expects"), "{err}");
}

/// An error repeats at most 200 characters of the input, then its size.
#[test]
fn errors_cut_what_they_echo() {
    let keys: serde_json::Map<String, serde_json::Value> =
        (0..5000).map(|i| (format!("k{i}"), 1.into())).collect();
    let text = serde_json::Value::Object(keys).to_string();
    let err = Preset::from_json(&text).unwrap_err().to_string();
    assert!(err.starts_with("unknown preset keys k0, k1"), "{err}");
    assert!(
        err.len() < 300 && err.ends_with(" bytes)"),
        "{} bytes: {err}",
        err.len()
    );
    let long = format!("curl.rotations={}", "9".repeat(500));
    let err = Preset::default()
        .with_assignment(&long)
        .unwrap_err()
        .to_string();
    assert!(err.len() < 300 && err.contains("(500 bytes)"), "{err}");
    assert_eq!(hairmesh::preset::echoed("short"), "short");
}

/// A count may be written as any JSON number that is an integer (`1e3`,
/// `2000.0`); a fraction or a count past u32 is still refused, naming the key.
#[test]
fn counts_take_integers_in_any_json_spelling() {
    let base = Preset::default();
    for (text, count) in [("1e3", 1000), ("2000.0", 2000), ("1.5e3", 1500)] {
        let preset = base
            .with_assignment(&format!("strands.count={text}"))
            .unwrap_or_else(|e| panic!("strands.count={text}: {e}"));
        assert_eq!(preset.strands.count, count, "{text}");
    }
    let document = Preset::from_json(r#"{"strands":{"count":3e3}}"#).unwrap();
    assert_eq!(document.strands.count, 3000);
    for text in ["2.5", "1e10", "-1e3"] {
        let error = base
            .with_assignment(&format!("strands.count={text}"))
            .unwrap_err()
            .to_string();
        assert!(error.contains("strands.count"), "{text}: {error}");
    }
}

/// A non-zero number a 32-bit float would flush to zero (or keep only as a
/// subnormal) is refused, naming the key, instead of silently becoming 0.
#[test]
fn numbers_too_close_to_zero_for_f32_are_refused() {
    let base = Preset::default();
    for assignment in ["strands.width=1e-50", "shading.color=[1e-45,0.5,0.5]"] {
        let error = base.with_assignment(assignment).unwrap_err().to_string();
        let key = assignment.split('=').next().unwrap();
        assert!(
            error.contains(key) && error.contains("32-bit"),
            "{assignment}: {error}"
        );
        // The value as it was typed, not as JSON writes the f64 it became.
        let typed = assignment.split_once('=').unwrap().1;
        assert!(error.contains(typed), "{assignment}: {error}");
    }
    assert!(base.with_assignment("strands.width=0").is_ok());
}

/// A preset file's bad value is quoted as the file writes it (`1E40`,
/// `-1.50`), not as JSON writes the number it parsed to, and on one line.
#[test]
fn a_files_bad_value_is_quoted_as_the_file_writes_it() {
    for (text, shown) in [
        (
            r#"{"curl": {"rotations": 1E40}}"#,
            "curl.rotations = 1E40 is out of range",
        ),
        (
            r#"{"strands": {"width": -1.50}}"#,
            "strands.width = -1.50 is out of range",
        ),
        (
            "{\"shading\": {\"tint\": [0.5,\n      \"red\",  0.5]}}",
            "shading.tint expects",
        ),
    ] {
        let error = Preset::from_json(text).unwrap_err().to_string();
        assert!(error.contains(shown), "{text}: {error}");
        assert!(!error.contains('\n'), "{text}: {error}");
    }
    let error = Preset::from_json("{\"shading\": {\"tint\": [0.5,\n  \"red\", 0.5]}}")
        .unwrap_err()
        .to_string();
    assert!(error.ends_with("[0.5, \"red\", 0.5]"), "{error}");
}
