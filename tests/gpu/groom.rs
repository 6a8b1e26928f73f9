//! Grooms drawn from files (`render --groom`): the `.hair` and the `.usda`
//! of one look draw the same picture, and a look exported and drawn back as
//! a groom covers the pixels the look covers.

use super::{render_with_cli, scratch_dir};
use hairmesh::formats::{cyhair, StrandExport};
use hairmesh::generate::{generate, GeneratorInputs};
use hairmesh::headless::{parse_camera, GroomRender, Headless};
use hairmesh::preset::{builtin_preset, Preset};
use hairmesh::scene::Scene;
use libtest_mimic::Failed;

fn look() -> Preset {
    let mut preset = builtin_preset("wavy").unwrap();
    preset.strands.count = 8000;
    preset.hair_mesh = "bob".into();
    preset
}

pub fn hair_and_usda_of_one_look_draw_the_same_picture() -> Result<(), Failed> {
    let dir = scratch_dir("groom-formats");
    let bin = env!("CARGO_BIN_EXE_hairmesh");
    let mut pictures = Vec::new();
    for extension in ["hair", "usda"] {
        let file = dir.join(format!("look.{extension}"));
        let status = std::process::Command::new(bin)
            .args([
                "export",
                "--preset",
                "wavy",
                "--set",
                "strands.count=3000",
                "--out",
            ])
            .arg(&file)
            .status()?;
        if !status.success() {
            return Err(format!("export to .{extension} failed").into());
        }
        let path = file.to_string_lossy().into_owned();
        pictures.push(render_with_cli(
            &["--groom", &path, "--size", "96x96"],
            (96, 96),
        )?);
    }
    let differing = pictures[0]
        .pixels()
        .zip(pictures[1].pixels())
        .filter(|(a, b)| a != b)
        .count();
    if differing > 0 {
        return Err(
            format!("{differing} pixels differ between the .hair and the .usda groom").into(),
        );
    }
    // And the picture holds hair, drawn with the head.
    let hair = pictures[0]
        .pixels()
        .filter(|p| p.0[0] as i32 - p.0[2] as i32 > 20)
        .count();
    if hair < 400 {
        return Err(format!("only {hair} hair-coloured pixels").into());
    }
    Ok(())
}

pub fn an_exported_look_drawn_as_a_groom_covers_the_looks_pixels() -> Result<(), Failed> {
    let preset = look();
    let mesh = hairmesh::formats::preset_hair_mesh(&preset)?;
    let inputs = GeneratorInputs::new(&mesh, &preset);
    let vertices = generate(&inputs);
    let mut bytes = Vec::new();
    cyhair::write_hair(&mut bytes, &StrandExport::new(&preset, &inputs, &vertices))?;
    let mut groom = hairmesh::formats::groom_from_bytes(
        hairmesh::formats::FileKind::CyHair,
        bytes.clone(),
        &Default::default(),
    )?;
    groom.place(None, None)?;

    let size = (200, 200);
    let camera = parse_camera("three-quarter")?;
    let mut headless = Headless::new()?;
    let drawn_look = headless.render(&preset, size, camera, &Default::default())?;
    let options = GroomRender {
        head: true,
        light: Default::default(),
        lighting: Default::default(),
        ribbon_pixels: hairmesh::gpu::renderer::DEFAULT_MIN_PIXEL_WIDTH,
        // The look's framing, so that both pictures share one camera.
        framing: Some(Scene::single(&preset)?.bounds()),
    };
    let drawn_groom = headless.render_groom(&groom, &preset, size, camera, &options)?;
    // The head alone (a look of one strand, hidden under a bald head's
    // worth of skin): pixels that differ from it are hair.
    let mut bald = preset.clone();
    bald.strands.count = 1;
    let head_only = headless.render(&bald, size, camera, &Default::default())?;
    let is_hair = |image: &image::RgbaImage, i: usize| {
        let (a, b) = (image.as_raw(), head_only.as_raw());
        (0..3).any(|c| (a[4 * i + c] as i32 - b[4 * i + c] as i32).abs() > 12)
    };
    let pixels = (size.0 * size.1) as usize;
    let (mut both, mut either, mut look_pixels) = (0, 0, 0);
    for i in 0..pixels {
        let (l, g) = (is_hair(&drawn_look, i), is_hair(&drawn_groom, i));
        both += (l && g) as u32;
        either += (l || g) as u32;
        look_pixels += l as u32;
    }
    let overlap = both as f64 / either.max(1) as f64;
    println!("hair pixels: look {look_pixels}, intersection over union {overlap:.3}");
    if look_pixels < 2000 {
        return Err(format!("the look covers only {look_pixels} pixels").into());
    }
    if overlap < 0.9 {
        return Err(format!("the groom covers the look's hair pixels with an intersection over union of {overlap:.3} (< 0.9)").into());
    }
    Ok(())
}

/// `hairmesh mesh NAME --out F.png` draws the hair mesh itself: its
/// columns start at the root layer's vertices and end at the last layer's,
/// and the picture holds its pale lines over the head.
pub fn a_hair_mesh_picture_shows_its_columns_and_layers() -> Result<(), Failed> {
    let mesh = hairmesh::hairmesh::builtin::builtin("bob").ok_or("no bob")?;
    let wireframe = hairmesh::formats::groom::hair_mesh_wireframe(&mesh, 0.08)?;
    let columns: Vec<&[glam::Vec3]> = wireframe
        .strands()
        .take(mesh.vertices_per_layer())
        .collect();
    let last = mesh.layers.last().ok_or("no layers")?;
    for (v, column) in columns.iter().enumerate() {
        let (root, tip) = (column[0], column[column.len() - 1]);
        if root.distance(mesh.layers[0].positions[v]) > 1e-4
            || tip.distance(last.positions[v]) > 1e-4
        {
            return Err(format!("column {v} runs {root} to {tip}, not along its vertex").into());
        }
    }
    let dir = scratch_dir("mesh-picture");
    let file = dir.join("bob.png");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_hairmesh"))
        .args(["mesh", "bob", "--size", "128x128", "--out"])
        .arg(&file)
        .output()?;
    if !out.status.success() {
        return Err(format!(
            "mesh --out .png failed: {}",
            String::from_utf8_lossy(&out.stderr)
        )
        .into());
    }
    let image = image::open(&file)?.to_rgba8();
    // The lines are pale blond: clearly yellower than the grey backdrop and
    // brighter than the skin's shadowed sides.
    let lines = image
        .pixels()
        .filter(|p| p.0[0] as i32 - p.0[2] as i32 > 30 && p.0[1] as i32 - p.0[2] as i32 > 15)
        .count() as f64
        / (128.0 * 128.0);
    if !(0.02..0.6).contains(&lines) {
        return Err(format!("{:.1}% of the picture is the mesh's lines", lines * 100.0).into());
    }
    Ok(())
}
