//! The viewer's logic, natively: the URL codec, the start-up order (hash,
//! then local storage, then default), bad files and links leaving the look
//! as it was, per-section reset, and the overlay covering every parameter.

use hairmesh::app::params::{field_mut, sections, FieldMut, Kind};
use hairmesh::app::state::{ViewControls, ViewerState};
use hairmesh::app::ui::{overlay, Stats};
use hairmesh::app::url::{decode, encode};
use hairmesh::preset::{builtin_preset, builtin_presets, preset_keys, Preset};

#[test]
fn a_hash_holds_only_the_differences_and_reproduces_the_look_exactly() {
    let mut preset = builtin_preset("curly").unwrap();
    preset.curl.rotations = 7.0;
    preset.strands.count = 40_000;
    preset.fuzz.amplitude = 0.123_456_79; // not a round number: must survive exactly
    preset.shading.color = Some([0.5, 0.25, 0.125]);
    let hash = encode(&preset, "curly", false);
    assert!(hash.starts_with("preset=curly&"), "{hash}");
    assert!(hash.contains("curl.rotations=7"), "{hash}");
    assert!(hash.contains("strands.count=40000"), "{hash}");
    assert!(hash.contains("shading.color=0.5,0.25,0.125"), "{hash}");
    assert!(!hash.contains("clump."), "unchanged keys stay out: {hash}");
    let look = decode(&format!("#{hash}"));
    assert_eq!(look.preset, preset);
    assert_eq!(look.base, "curly");
    assert!(look.notices.is_empty(), "{:?}", look.notices);
    assert!(!look.embed);
    // Every built-in round-trips to just its name.
    for (name, _) in builtin_presets() {
        let preset = builtin_preset(name).unwrap();
        assert_eq!(encode(&preset, name, false), format!("preset={name}"));
        assert_eq!(decode(&format!("preset={name}")).preset, preset);
    }
}

#[test]
fn the_issue_example_link_decodes() {
    let look = decode("#preset=curly&curl.rotations=5&strands.count=40000");
    let mut expected = builtin_preset("curly").unwrap();
    expected.curl.rotations = 5.0; // curly's own value: the pair is redundant, and harmless
    expected.strands.count = 40_000;
    assert_eq!(look.preset, expected);
}

#[test]
fn malformed_pairs_are_skipped_with_a_notice_and_the_rest_applies() {
    let look = decode("#preset=coily&garbled&curl.rotations=abc&%ZZ=1&no.such.key=1&strands.count=-4&clump.grid=12&embed=1");
    let mut expected = builtin_preset("coily").unwrap();
    expected.clump.grid = 12;
    assert_eq!(look.preset, expected);
    assert!(look.embed);
    assert_eq!(look.notices.len(), 5, "{:?}", look.notices);
    let all = look.notices.join(" | ");
    for culprit in [
        "garbled",
        "curl.rotations",
        "%ZZ",
        "no.such.key",
        "strands.count",
    ] {
        assert!(all.contains(culprit), "{culprit} in {all}");
    }
    let unknown = decode("#preset=nonsense&curl.amplitude=0.3");
    assert_eq!(
        unknown.base, "wavy",
        "an unknown preset name falls back to the default"
    );
    assert_eq!(unknown.preset.curl.amplitude, 0.3);
    assert_eq!(unknown.notices.len(), 1);
}

#[test]
fn a_key_given_twice_takes_its_last_value_with_a_notice() {
    let look = decode("#preset=wavy&curl.rotations=2&strands.count=500&curl.rotations=3");
    assert_eq!(look.preset.curl.rotations, 3.0);
    assert_eq!(look.preset.strands.count, 500);
    assert_eq!(look.notices.len(), 1, "{:?}", look.notices);
    assert!(look.notices[0].contains("curl.rotations is given more than once"));
}

#[test]
fn startup_prefers_the_hash_then_local_storage_then_the_default() {
    let stored = Some((
        "frizzy".to_string(),
        builtin_preset("frizzy").unwrap().to_json_pretty(),
    ));
    let from_hash = ViewerState::startup("#preset=coily", stored.clone());
    assert_eq!(from_hash.preset, builtin_preset("coily").unwrap());
    let from_storage = ViewerState::startup("", stored.clone());
    assert_eq!(from_storage.preset, builtin_preset("frizzy").unwrap());
    assert_eq!(from_storage.base, "frizzy");
    // embed=1 alone is not a look: the stored one still applies.
    let embedded = ViewerState::startup("#embed=1", stored);
    assert!(embedded.embed);
    assert_eq!(embedded.base, "frizzy");
    assert_eq!(ViewerState::startup("", None), ViewerState::default());
    let corrupt = ViewerState::startup("", Some(("wavy".into(), "{ corrupt".into())));
    assert_eq!(corrupt.preset, ViewerState::default().preset);
}

#[test]
fn a_bad_preset_file_or_link_leaves_the_look_as_it_was() {
    let mut state = ViewerState::default();
    state.choose_preset("curly");
    state.preset.curl.rotations = 7.0;
    let before = state.preset.clone();
    for bad in [
        "{ not json",
        r#"{"curl": {"rotations": "many"}}"#,
        r#"{"colour": 1}"#,
        r#"{"hair_mesh": "/etc/passwd"}"#,
    ] {
        let err = state.load_json(bad).unwrap_err();
        assert_eq!(state.preset, before, "{bad}");
        assert!(!err.contains('\n'));
        assert_eq!(state.notice.as_deref(), Some(&*err));
    }
    let link = ViewerState::startup("#preset=curly&hair_mesh=/etc/passwd", None);
    assert_eq!(link.preset, builtin_preset("curly").unwrap());
    assert!(link.notice.is_some());
    // A good file replaces the look and clears the notice.
    let good = builtin_preset("clumped").unwrap().to_json_pretty();
    state.load_json(&good).unwrap();
    assert_eq!(state.preset, builtin_preset("clumped").unwrap());
    assert!(state.notice.is_none());
}

#[test]
fn reset_restores_one_section_from_the_base_preset() {
    let mut state = ViewerState::default();
    state.choose_preset("coily");
    state.preset.curl.rotations = 1.0;
    state.preset.kink.amplitude = 2.0;
    state.reset_section("curl");
    assert_eq!(state.preset.curl, builtin_preset("coily").unwrap().curl);
    assert_eq!(state.preset.kink.amplitude, 2.0, "other sections untouched");
}

#[test]
fn every_numeric_preset_key_has_a_bounded_control_within_the_preset_ranges() {
    let mut preset = Preset::default();
    let mut covered = Vec::new();
    for section in sections() {
        for spec in section.params {
            assert!(
                spec.key.starts_with(section.name),
                "{} in section {}",
                spec.key,
                section.name
            );
            assert!(!spec.tooltip.is_empty() && !spec.label.is_empty());
            assert!(
                field_mut(&mut preset, spec.key).is_some(),
                "{} has no field",
                spec.key
            );
            // The slider's extremes are valid preset values.
            for extreme in 0..2 {
                let mut p = Preset::default();
                match (field_mut(&mut p, spec.key).unwrap(), spec.kind) {
                    (FieldMut::Real(v), Kind::Real { min, max, .. }) => {
                        *v = if extreme == 0 { min } else { max }
                    }
                    (FieldMut::Count(v), Kind::Count { min, max, .. }) => {
                        *v = if extreme == 0 { min } else { max }
                    }
                    _ => panic!("{}: control kind does not match the field", spec.key),
                }
                p.validate().unwrap_or_else(|e| panic!("{}: {e}", spec.key));
            }
            covered.push(spec.key);
        }
    }
    // The hair mesh, the shading model, the two colour pickers and the
    // dynamics switch have controls of their own (not sliders).
    let editable_elsewhere = [
        "version",
        "hair_mesh",
        "shading.model",
        "shading.tint",
        "shading.color",
        "dynamics.enabled",
    ];
    for key in preset_keys() {
        if editable_elsewhere.contains(&key.as_str()) {
            continue;
        }
        assert!(covered.contains(&key.as_str()), "no control for {key}");
    }
    // Every parameter of Table 1 carries its symbol.
    let symbols: Vec<&str> = sections()
        .iter()
        .flat_map(|s| s.params.iter().map(|p| p.symbol))
        .filter(|s| !s.is_empty())
        .collect();
    assert_eq!(symbols.len(), 22, "Table 1 has 22 parameters");
}

#[test]
fn the_overlay_draws_without_a_gpu_and_reports_no_change_when_untouched() {
    let ctx = egui::Context::default();
    let mut state = ViewerState::default();
    let before = state.clone();
    let mut actions = None;
    let mut output = ctx.run_pass(egui::RawInput::default(), |ctx| {
        actions = Some(overlay(
            ctx,
            &mut state,
            &Stats {
                frame_ms: 1.5,
                strands: 100,
                vertices: 3300,
                characters: 1,
                draws: 1,
                adapter: "test".into(),
                download_progress: None,
                fallback: false,
                detail: None,
                full_vertex_cap: None,
                simulation_ms: None,
                simulation_slowed: false,
            },
        ));
    });
    assert!(!output.shapes.is_empty(), "the overlay painted something");
    output.textures_delta.clear();
    let shown = actions.unwrap();
    assert_eq!(shown.actions, Default::default());
    assert!(
        shown.covers.is_some(),
        "the overlay starts open on a wide canvas"
    );
    assert_eq!(state, before);
}

#[test]
fn camera_controls_stay_in_range() {
    let mut view = ViewControls::default();
    view.orbit(10_000.0, 10_000.0);
    assert!((0.0..360.0).contains(&view.yaw));
    assert!(view.pitch <= 80.0);
    view.zoom_by(1e9);
    assert_eq!(view.zoom, 12.0);
    view.zoom_by(f32::NAN);
    assert_eq!(view.zoom, 12.0);
    view.pan_by(1e6, -1e6, 500.0);
    assert!(view.pan.iter().all(|p| p.abs() <= 2.0));
}

#[test]
fn scene_page_options_round_trip_and_bad_ones_are_named() {
    use hairmesh::app::url::{encode_page, SceneControls};
    let preset = builtin_preset("wavy").unwrap();
    let scene = SceneControls {
        crowd: Some(24),
        lod: false,
        lod_pixels: 40.0,
        animate: true,
        motion: hairmesh::dynamics::HeadMotion::Turn,
        explicit: true,
        light: hairmesh::camera::LightDirection {
            yaw_degrees: -120.5,
            pitch_degrees: -10.0,
        },
        lighting: hairmesh::lighting::Lighting {
            rig: hairmesh::lighting::LightingRig::SunSky,
            view: hairmesh::lighting::ViewTransform::Standard,
        },
    };
    let hash = encode_page(&preset, "wavy", false, &scene);
    assert_eq!(
        hash,
        "preset=wavy&scene=crowd&characters=24&lod=0&lod_pixels=40&animate=1&motion=turn&explicit=1\
         &light=-120.5,-10&lighting=sun-sky&view=standard"
    );
    let look = decode(&hash);
    assert_eq!(look.scene, scene);
    assert_eq!(look.preset, preset, "page options are not part of the look");
    assert!(look.notices.is_empty(), "{:?}", look.notices);
    // The defaults write nothing; `scene=crowd` alone is the default crowd.
    assert_eq!(
        encode_page(&preset, "wavy", false, &SceneControls::default()),
        "preset=wavy"
    );
    assert_eq!(decode("scene=crowd").scene.crowd, Some(100));

    let bad = decode(
        "#scene=mob&characters=100000&lod=maybe&lod_pixels=-3&light=10,95&animate=1\
         &lighting=moon&view=log&motion=dance",
    );
    assert_eq!(bad.notices.len(), 8, "{:?}", bad.notices);
    let all = bad.notices.join(" | ");
    for culprit in [
        "scene=mob",
        "characters=100000",
        "lod=maybe",
        "lod_pixels=-3",
        "light=10,95",
        "lighting=moon",
        "view=log",
        "motion=dance",
    ] {
        assert!(all.contains(culprit), "{culprit} not named in {all}");
    }
    assert_eq!(bad.scene.crowd, None);
    assert_eq!(
        bad.scene.lighting,
        Default::default(),
        "bad pairs keep the defaults"
    );
    assert!(bad.scene.animate, "good pairs still apply");
}

#[test]
fn page_options_alone_keep_the_stored_look() {
    let mut saved = builtin_preset("coily").unwrap();
    saved.curl.rotations = 3.5;
    let state = ViewerState::startup(
        "#scene=crowd&animate=1",
        Some(("coily".into(), saved.to_json_pretty())),
    );
    assert_eq!(state.preset, saved);
    assert_eq!(state.scene.crowd, Some(100));
    assert!(state.scene.animate);
    assert!(state.hash().contains("scene=crowd"));
}

#[test]
fn dropped_files_load_by_kind_and_a_broken_one_changes_nothing() {
    use hairmesh::app::state::Loaded;
    use hairmesh::formats::{cyhair, obj, StrandExport};
    let mut state = ViewerState::default();
    // A hair mesh as OBJ: chosen under its file name, generating from it.
    let bob = hairmesh::hairmesh::builtin::builtin("bob").unwrap();
    assert_eq!(
        state.load_file("scalp.obj", obj::to_obj(&bob).as_bytes()),
        Ok(Loaded::HairMesh)
    );
    assert_eq!(state.preset.hair_mesh, "scalp.obj");
    assert_eq!(state.hair_mesh().unwrap().faces, bob.faces);
    // A hair mesh as JSON is told from a preset by its format.
    let json = hairmesh::hairmesh::file::to_json(&bob);
    assert_eq!(
        state.load_file("m.json", json.as_bytes()),
        Ok(Loaded::HairMesh)
    );
    // Saved with a UTF-8 byte order mark, by some editor: the same mesh.
    let with_bom = format!("\u{feff}{json}");
    assert_eq!(
        state.load_file("bom.json", with_bom.as_bytes()),
        Ok(Loaded::HairMesh)
    );
    // A preset keeps working on the loaded mesh only when it names it.
    let curly = hairmesh::preset::builtin_preset("curly").unwrap();
    assert_eq!(
        state.load_file("curly.json", curly.to_json_pretty().as_bytes()),
        Ok(Loaded::Preset)
    );
    assert_eq!(state.preset, curly);
    // A groom: shown, with its report; styling stays as it was.
    let mut preset = curly.clone();
    preset.strands.count = 50;
    let mesh = hairmesh::formats::preset_hair_mesh(&preset).unwrap();
    let inputs = hairmesh::generate::GeneratorInputs::new(&mesh, &preset);
    let vertices = hairmesh::generate::generate(&inputs);
    let mut hair = Vec::new();
    cyhair::write_hair(&mut hair, &StrandExport::new(&preset, &inputs, &vertices)).unwrap();
    assert_eq!(state.load_file("look.hair", &hair), Ok(Loaded::Groom));
    let shown = state.groom.as_ref().unwrap();
    assert_eq!(shown.groom.strand_count(), 50);
    assert!(
        shown.report.contains("cyHair groom: 50 strands"),
        "{}",
        shown.report
    );
    // Broken files: one line naming the file, and nothing else changes.
    let before = state.clone();
    for (name, bytes) in [
        ("cut.hair", &hair[..100]),
        ("bad.obj", b"o a\nv 1 2\n".as_slice()),
        ("bad.json", b"{\"format\": \"hairmesh/preset\", ".as_slice()),
        ("notes.txt", b"hello".as_slice()),
        ("bad.usda", b"#usda 1.0\ndef BasisCurves \"c\" {".as_slice()),
    ] {
        let error = state.load_file(name, bytes).unwrap_err();
        assert!(error.contains(name) && !error.contains('\n'), "{error}");
        assert_eq!(state.notice.as_deref(), Some(&*error));
        let mut without_notice = state.clone();
        without_notice.notice = before.notice.clone();
        assert_eq!(without_notice, before, "{name} changed the state");
    }
    state.close_groom();
    assert!(state.groom.is_none());
}

#[test]
fn the_overlay_draws_a_groom_with_styling_greyed_out() {
    let ctx = egui::Context::default();
    let mut state = ViewerState::default();
    let usda = exported(&state.base, 20, true);
    state.load_file("look.usda", &usda).unwrap();
    let before = state.clone();
    // The first pass sizes the window; the second paints it.
    let mut text = String::new();
    for _ in 0..2 {
        let mut output = ctx.run_pass(egui::RawInput::default(), |ctx| {
            let actions = overlay(
                ctx,
                &mut state,
                &Stats {
                    download_progress: Some(0.5),
                    fallback: false,
                    ..Default::default()
                },
            );
            assert_eq!(actions.actions, Default::default());
        });
        output.textures_delta.clear();
        text = format!("{:?}", output.shapes);
    }
    assert_eq!(state, before);
    // The note that explains the greyed-out styling is on the page.
    assert!(
        text.contains("Styling does not apply"),
        "the styling note is shown"
    );
}

#[test]
fn fit_hair_mesh_replaces_a_groom_with_its_fitted_look() {
    let mut state = ViewerState::default();
    assert!(state.fit_groom().is_err(), "nothing to fit without a groom");
    let hair = exported("wavy", 1500, false);
    state.load_file("look.hair", &hair).unwrap();
    let report = state.fit_groom().unwrap();
    assert!(report.contains("look.hair fitted"), "{report}");
    assert!(state.groom.is_none());
    assert_eq!(state.preset.hair_mesh, "look-fit.obj");
    assert_eq!(state.preset.strands.count, 1500);
    let fitted = state.hair_mesh().unwrap();
    assert!(fitted.validate().is_ok() && fitted.faces.len() > 50);
    // Its link is short: the look's differences, not the mesh.
    assert!(state.hash().len() < 400, "{}", state.hash());
}

/// `strands` strands of a built-in look, exported as `.hair` or `.usda` bytes.
fn exported(look: &str, strands: u32, usda: bool) -> Vec<u8> {
    let mut preset = hairmesh::preset::builtin_preset(look).unwrap();
    preset.strands.count = strands;
    let mesh = hairmesh::formats::preset_hair_mesh(&preset).unwrap();
    let inputs = hairmesh::generate::GeneratorInputs::new(&mesh, &preset);
    let vertices = hairmesh::generate::generate(&inputs);
    let export = hairmesh::formats::StrandExport::new(&preset, &inputs, &vertices);
    let mut bytes = Vec::new();
    if usda {
        hairmesh::formats::usd::write_usda(&mut bytes, std::slice::from_ref(&export)).unwrap();
    } else {
        hairmesh::formats::cyhair::write_hair(&mut bytes, &export).unwrap();
    }
    bytes
}

/// A software adapter: a preview first, the full frame once the view has
/// rested, a preview again while it moves; the preview's cap follows the
/// measured speed but never drops below the first one's.
#[test]
fn a_slow_adapter_previews_while_moving_and_draws_full_detail_at_rest() {
    use hairmesh::app::detail::*;
    let mut detail = DetailControl::new(true);
    assert!(detail.adaptive());
    assert_eq!(
        detail.next(0.0),
        Detail::Preview,
        "the first frame is a preview"
    );
    assert_eq!(detail.vertex_cap(Detail::Preview), Some(PREVIEW_VERTICES));
    assert_eq!(
        detail.vertex_cap(Detail::Full),
        Some(SOFTWARE_FIRST_FULL_VERTICES)
    );
    detail.changed(0.0);
    detail.submitted(Detail::Preview);
    assert_eq!(detail.full_frame_due_in(100.0), Some(REST_DELAY_MS - 100.0));
    assert_eq!(detail.next(100.0), Detail::Preview, "not yet at rest");
    // SwiftShader's pace: 50 000 vertices in 5 s.
    detail.finished(Detail::Preview, 50_000, 5_000.0);
    assert_eq!(detail.vertex_cap(Detail::Preview), Some(PREVIEW_VERTICES));
    // A preview's pace is mostly its fixed costs: no guide for the full
    // frame, whose first one is SOFTWARE_FIRST_FULL_VERTICES.
    assert_eq!(
        detail.vertex_cap(Detail::Full),
        Some(SOFTWARE_FIRST_FULL_VERTICES)
    );
    assert_eq!(detail.full_frame_due_in(REST_DELAY_MS + 1.0), Some(0.0));
    assert_eq!(detail.next(REST_DELAY_MS + 1.0), Detail::Full);
    detail.submitted(Detail::Full);
    assert_eq!(
        detail.full_frame_due_in(1e6),
        None,
        "nothing owed after the full frame"
    );
    // A slower day: the full frame took twice its budget, the next one
    // draws half as much.
    detail.finished(Detail::Full, 300_000, 2.0 * SOFTWARE_FULL_FRAME_MS);
    assert_eq!(detail.vertex_cap(Detail::Full), Some(150_000));
    // A faster one: the next full frame gets what the budget draws.
    detail.finished(Detail::Full, 150_000, SOFTWARE_FULL_FRAME_MS / 2.0);
    assert_eq!(detail.vertex_cap(Detail::Full), Some(300_000));
    detail.changed(50_000.0);
    assert_eq!(
        detail.next(50_100.0),
        Detail::Preview,
        "a drag draws previews"
    );
    // A faster adapter's previews hold more, up to the full frame's cap,
    // which never passes SOFTWARE_FULL_VERTICES.
    detail.finished(Detail::Full, 100_000, 1.0);
    detail.finished(Detail::Preview, 100_000, 1.0);
    assert_eq!(
        detail.vertex_cap(Detail::Preview),
        Some(SOFTWARE_FULL_VERTICES)
    );
    assert_eq!(
        detail.vertex_cap(Detail::Full),
        Some(SOFTWARE_FULL_VERTICES)
    );
    // Nonsense timings change nothing.
    detail.finished(Detail::Full, 1, f64::NAN);
    assert!(detail.adaptive());
}

/// Viewers sharing a software adapter's device share its full-frame
/// budget (their full frames queue on the one device), never below a
/// preview's; a hardware adapter's full frames stay uncapped.
#[test]
fn viewers_on_one_software_device_share_the_full_frame_budget() {
    use hairmesh::app::detail::*;
    let mut detail = DetailControl::new(true);
    detail.share_device(2);
    assert_eq!(
        detail.vertex_cap(Detail::Full),
        Some(SOFTWARE_FIRST_FULL_VERTICES / 2)
    );
    detail.share_device(1_000);
    assert_eq!(detail.vertex_cap(Detail::Full), Some(PREVIEW_VERTICES));
    assert_eq!(detail.vertex_cap(Detail::Preview), Some(PREVIEW_VERTICES));
    detail.share_device(0);
    assert_eq!(
        detail.vertex_cap(Detail::Full),
        Some(SOFTWARE_FIRST_FULL_VERTICES),
        "no viewer counted is one viewer"
    );
    // Two viewers at a pace whose budget holds 150 000 vertices: 75 000
    // each; at a slower one, a preview's worth each.
    detail.share_device(2);
    detail.finished(Detail::Full, 50_000, SOFTWARE_FULL_FRAME_MS / 3.0);
    assert_eq!(detail.vertex_cap(Detail::Full), Some(75_000));
    detail.finished(Detail::Full, 50_000, SOFTWARE_FULL_FRAME_MS);
    assert_eq!(detail.vertex_cap(Detail::Full), Some(PREVIEW_VERTICES));
    let mut hardware = DetailControl::new(false);
    hardware.share_device(6);
    assert_eq!(hardware.vertex_cap(Detail::Full), None);
}

/// A hardware adapter draws every frame full until one takes over
/// SLOW_FRAME_MS; then it previews while moving, with no cap at rest; a
/// fast full frame makes it plain again.
#[test]
fn a_hardware_adapter_adapts_only_after_a_slow_frame() {
    use hairmesh::app::detail::*;
    let mut detail = DetailControl::new(false);
    assert!(!detail.adaptive());
    assert_eq!(detail.next(0.0), Detail::Full);
    assert_eq!(detail.vertex_cap(Detail::Full), None);
    detail.submitted(Detail::Full);
    detail.finished(Detail::Full, 3_000_000, 30.0);
    assert!(!detail.adaptive());
    detail.finished(Detail::Full, 3_000_000, 300.0);
    assert!(detail.adaptive());
    detail.changed(1000.0);
    assert_eq!(detail.next(1010.0), Detail::Preview);
    // 3 M vertices in 300 ms: a 50 ms preview holds 500 000.
    assert_eq!(detail.vertex_cap(Detail::Preview), Some(500_000));
    assert_eq!(detail.vertex_cap(Detail::Full), None);
    detail.finished(Detail::Full, 3_000_000, 40.0);
    assert!(!detail.adaptive());
}

/// The character is centred in the part of the canvas the overlay leaves
/// free, moved back to fit its width; centred when nothing covers it.
#[test]
fn the_character_is_framed_beside_the_overlay() {
    use egui::{pos2, Rect};
    use hairmesh::app::ui::Framing;
    let canvas = Rect::from_min_max(pos2(0.0, 0.0), pos2(800.0, 600.0));
    let overlay = Rect::from_min_max(pos2(12.0, 12.0), pos2(354.0, 590.0));
    let framing = Framing::beside(canvas, Some(overlay));
    // The free part is 354..800: its middle, 577, is 177 px right of the
    // canvas's, 0.4425 of its half width.
    assert!((framing.lens_shift_x - 0.4425).abs() < 1e-4, "{framing:?}");
    assert!(
        (framing.distance_scale - (600.0f32 / 446.0).sqrt()).abs() < 1e-4,
        "{framing:?}"
    );
    assert_eq!(Framing::beside(canvas, None), Framing::CENTRED);
    // An overlay on the right: the character goes left.
    let right = Rect::from_min_max(pos2(500.0, 12.0), pos2(790.0, 590.0));
    assert!(Framing::beside(canvas, Some(right)).lens_shift_x < 0.0);
    // Too little left free: centred (the overlay starts collapsed there).
    let wide = Rect::from_min_max(pos2(0.0, 0.0), pos2(700.0, 600.0));
    assert_eq!(Framing::beside(canvas, Some(wide)), Framing::CENTRED);
    // The shift moves the picture and not the camera: the target lands at
    // the shifted point of the image.
    let bounds = (glam::Vec3::splat(-10.0), glam::Vec3::splat(10.0));
    let mut camera = hairmesh::camera::OrbitCamera::framing(bounds, 30.0, 10.0, 1.0);
    let eye = camera.eye();
    camera.lens_shift = [framing.lens_shift_x, 0.0];
    let clip = camera.projection(800.0 / 600.0) * camera.view() * camera.target.extend(1.0);
    assert!((clip.x / clip.w - framing.lens_shift_x).abs() < 1e-5);
    assert!((clip.y / clip.w).abs() < 1e-5);
    assert_eq!(camera.eye(), eye);
}

/// On a narrow canvas the overlay starts collapsed, covering nothing.
#[test]
fn the_overlay_starts_collapsed_on_a_narrow_canvas() {
    let ctx = egui::Context::default();
    let mut state = ViewerState::default();
    let narrow = egui::RawInput {
        screen_rect: Some(egui::Rect::from_min_size(
            egui::Pos2::ZERO,
            egui::vec2(hairmesh::app::ui::NARROW_CANVAS_POINTS - 100.0, 800.0),
        )),
        ..Default::default()
    };
    let mut covers = Some(egui::Rect::NOTHING);
    let mut output = ctx.run_pass(narrow, |ctx| {
        covers = overlay(ctx, &mut state, &Stats::default()).covers;
    });
    output.textures_delta.clear();
    assert_eq!(covers, None);
}

/// The corner's figures read one a line, value first, and say what detail
/// a slow adapter drew and its cap.
#[test]
fn the_corner_reads_value_then_label_a_line_each() {
    use hairmesh::app::detail::Detail;
    use hairmesh::app::ui::stats_lines;
    let lines = stats_lines(&Stats {
        frame_ms: 5123.4,
        strands: 1515,
        vertices: 49_995,
        characters: 1,
        draws: 2,
        adapter: "SwiftShader Device (Subzero)".into(),
        detail: Some(Detail::Preview),
        full_vertex_cap: Some(400_000),
        simulation_ms: None,
        simulation_slowed: false,
        ..Default::default()
    });
    assert_eq!(
        lines,
        [
            "5123.4 ms/frame",
            "1 characters",
            "1515 strands",
            "49995 vertices",
            "2 draws/pass",
            "preview detail (full when still)",
            "SwiftShader Device (Subzero)",
            "400000 vertices at most (software)",
        ]
    );
}

/// While the dynamics play, the corner shows the simulation's time apart
/// from the frame's, and says when a crowd's steps run over budget.
#[test]
fn the_corner_shows_simulation_time_apart_from_frame_time() {
    use hairmesh::app::ui::stats_lines;
    let lines = stats_lines(&Stats {
        frame_ms: 16.0,
        simulation_ms: Some(3.4),
        simulation_slowed: true,
        ..Default::default()
    });
    assert_eq!(lines[0], "16.0 ms/frame");
    let at = lines.iter().position(|l| l == "3.4 ms/simulation");
    let at = at.expect("a simulation line");
    assert_eq!(lines[at + 1], "slow motion (over budget)");
    let still = stats_lines(&Stats::default());
    assert!(!still.iter().any(|l| l.contains("simulation")));
}
