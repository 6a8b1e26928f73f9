//! `hairmesh mesh`: a hair mesh converted (JSON, OBJ) or pictured (PNG:
//! its columns and every layer's edges, on the head).

use super::args::parse_size;
use super::error::CliError;
use crate::camera::LightDirection;
use crate::formats::{self, FileKind};
use crate::hairmesh::builtin;
use crate::headless::{parse_camera, CameraArg, GroomRender, Headless};
use crate::preset::Preset;
use clap::Args;
use std::path::PathBuf;

/// Width of the lines of a hair mesh's picture, cm.
const MESH_LINE_CM: f32 = 0.08;

#[derive(Args)]
pub struct MeshArgs {
    /// A built-in hair mesh name (see `hairmesh meshes`) or a file.
    mesh: String,
    /// Output file: .json (hairmesh's format), .obj (one object per
    /// layer), either gzip'd as .json.gz or .obj.gz, or .png (a picture of
    /// the mesh: its columns and every layer's edges, on the head).
    #[arg(long)]
    out: PathBuf,
    /// For .png: image size in pixels, WIDTHxHEIGHT.
    #[arg(long, default_value = "960x960", value_parser = parse_size, allow_hyphen_values = true)]
    size: (u32, u32),
    /// For .png: the view, as for `render`.
    #[arg(long, default_value = "three-quarter", value_parser = parse_camera, allow_hyphen_values = true)]
    camera: CameraArg,
}

pub fn run(args: MeshArgs) -> Result<String, CliError> {
    let MeshArgs {
        mesh,
        out: path,
        size,
        camera,
    } = args;
    let preset = Preset {
        hair_mesh: mesh.clone(),
        ..Preset::default()
    };
    let inputs: Vec<PathBuf> = builtin::builtin(&mesh)
        .is_none()
        .then(|| PathBuf::from(&mesh))
        .into_iter()
        .collect();
    crate::files::check_output("--out", &path, &["json", "obj", "gz", "png"], &inputs)?;
    let hair_mesh = formats::preset_hair_mesh(&preset)?;
    if FileKind::of(&path) == Some(FileKind::Png) {
        let wireframe = formats::groom::hair_mesh_wireframe(&hair_mesh, MESH_LINE_CM)?;
        // Pale lines, so that the mesh reads against the backdrop.
        let mut look = preset.clone();
        look.shading.melanin = 0.15;
        let options = GroomRender {
            head: true,
            light: LightDirection::default(),
            lighting: Default::default(),
            ribbon_pixels: 1.0,
            framing: None,
        };
        let image = Headless::new()?.render_groom(&wireframe, &look, size, camera, &options)?;
        super::output::write_png(&path, &image)?;
    } else {
        let bytes = formats::hair_mesh_bytes(&hair_mesh, &path);
        super::output::write_bytes(&path, &bytes)?;
    }
    eprintln!(
        "wrote hair mesh {} ({} layers, {} faces) to {}",
        crate::preset::echoed(&format!("{:?}", hair_mesh.name)),
        hair_mesh.layer_count(),
        hair_mesh.faces.len(),
        path.display()
    );
    Ok(String::new())
}
