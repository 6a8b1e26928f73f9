//! `hairmesh render`: the look, a crowd or a groom file, drawn headless to
//! a PNG.

use super::args::{parse_size, GroomArgs, LookArgs, SceneArgs, SceneKind, Switch};
use super::error::CliError;
use crate::formats::read_groom_placed;
use crate::headless::{parse_camera, CameraArg, GroomRender, Headless};
use clap::Args;
use std::path::PathBuf;

#[derive(Args)]
pub struct RenderArgs {
    #[command(flatten)]
    look: LookArgs,
    /// Image size in pixels, WIDTHxHEIGHT.
    #[arg(long, default_value = "960x960", value_parser = parse_size, allow_hyphen_values = true)]
    size: (u32, u32),
    /// A named view (front, three-quarter, side, back, top) or YAW,PITCH[,ZOOM]
    /// in degrees (yaw turns from the face toward the character's left).
    #[arg(long, default_value = "three-quarter", value_parser = parse_camera, allow_hyphen_values = true)]
    camera: CameraArg,
    /// Output file (.png).
    #[arg(long)]
    out: PathBuf,
    /// Also write the scene in numbers (camera, lights, skin) as JSON, for a
    /// path tracer to rebuild it (tests/cycles_reference.py).
    #[arg(long)]
    describe: Option<PathBuf>,
    #[command(flatten)]
    scene: SceneArgs,
    #[command(flatten)]
    groom: GroomArgs,
}

pub fn run(args: RenderArgs) -> Result<String, CliError> {
    let RenderArgs {
        look,
        size,
        camera,
        out,
        describe,
        scene,
        groom,
    } = args;
    let preset = look.resolve()?;
    let mut inputs = look.input_files(&preset);
    inputs.extend(groom.groom.clone());
    crate::files::check_output("--out", &out, &["png"], &inputs)?;
    if let Some(path) = &describe {
        crate::files::check_output("--describe", path, &["json"], &inputs)?;
        if groom.groom.is_some() {
            return Err(CliError::Usage(
                "--describe describes a generated look's scene, not a --groom".into(),
            ));
        }
    }
    if groom.groom.is_none() && groom.file.any() {
        return Err(CliError::Usage(
            "--up, --scale and --time-code describe a groom file: give it with --groom".into(),
        ));
    }
    if scene.motion.is_some() {
        if groom.groom.is_some() {
            return Err(CliError::Usage(
                "--motion moves a generated look's hair mesh, not a --groom".into(),
            ));
        }
        super::simulate::check_moment(scene.time)?;
    }
    let mut description = None;
    let image = match &groom.groom {
        Some(path) => {
            if scene.scene == SceneKind::Crowd || scene.explicit {
                return Err(CliError::Usage(
                    "--groom draws one groom: --scene crowd and --explicit do not apply".into(),
                ));
            }
            let progress = super::progress::Progress::start("reading the groom");
            let (strands, placement) = read_groom_placed(path, &groom.file.reading())?;
            drop(progress);
            eprintln!("{}", strands.describe(&placement));
            for note in &strands.notes {
                eprintln!("note: {note}");
            }
            let options = GroomRender {
                head: groom.head == Switch::On,
                light: scene.light,
                lighting: scene.lighting(),
                ribbon_pixels: scene.ribbon_pixels,
                framing: None,
            };
            Headless::new()?.render_groom(&strands, &preset, size, camera, &options)?
        }
        None if groom.head == Switch::Off => {
            return Err(CliError::Usage(
                "--head off applies to --groom; a generated look is drawn on its head".into(),
            ))
        }
        None => {
            let (image, described) =
                Headless::new()?.render_described(&preset, size, camera, &scene.options())?;
            description = Some(described);
            image
        }
    };
    super::output::write_png(&out, &image)?;
    if let (Some(path), Some(description)) = (&describe, &description) {
        let text = serde_json::to_string_pretty(description).unwrap_or_default();
        super::output::write_bytes(path, text.as_bytes())?;
    }
    eprintln!("rendered {}x{} to {}", size.0, size.1, out.display());
    Ok(String::new())
}
