//! The options that several commands share: the look (`--preset`,
//! `--set`), the scene `render` and `aa` draw, a groom's placement, and
//! their value parsers (each refusal says what was expected).

use super::error::CliError;
use crate::camera::{ArgumentError, LightDirection};
use crate::gpu::{FrameOptions, StrandMode};
use crate::hairmesh::builtin;
use crate::headless::RenderOptions;
use crate::lighting::{Lighting, LightingRig, ViewTransform};
use crate::lod::LodSettings;
use crate::preset::{Preset, PresetError, DEFAULT_PRESET};
use crate::scene::Motion;
use clap::Args;
use std::path::PathBuf;

/// Where `export` generates the strands.
#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Device {
    Cpu,
    Gpu,
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum SceneKind {
    Single,
    Crowd,
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Switch {
    On,
    Off,
}

/// Parses `--size WIDTHxHEIGHT`.
pub fn parse_size(text: &str) -> Result<(u32, u32), ArgumentError> {
    let (w, h) = text
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("expected WIDTHxHEIGHT, got {text:?}"))?;
    let parse = |s: &str| {
        s.trim()
            .parse::<u32>()
            .map_err(|_| format!("expected WIDTHxHEIGHT, got {text:?}"))
    };
    let (w, h) = (parse(w)?, parse(h)?);
    if !(16..=8192).contains(&w) || !(16..=8192).contains(&h) {
        return Err(format!("image size {w}x{h} is outside 16..=8192 per side").into());
    }
    Ok((w, h))
}

/// Parses `--scale`: centimetres per groom unit.
pub fn parse_scale(text: &str) -> Result<f32, ArgumentError> {
    match text.parse::<f32>() {
        Ok(v) if v.is_finite() && v > 0.0 && (1e-6..=1e6).contains(&v) => Ok(v),
        _ => Err(format!(
            "expected centimetres per unit, a positive number within 1e-6..=1e6, got {text:?}"
        )
        .into()),
    }
}

fn parse_lod_pixels(text: &str) -> Result<f32, ArgumentError> {
    match text.parse::<f32>() {
        Ok(v) if (0.5..=10_000.0).contains(&v) => Ok(v),
        _ => Err(format!("expected a number of pixels in 0.5..=10000, got {text:?}").into()),
    }
}

fn parse_ribbon_pixels(text: &str) -> Result<f32, ArgumentError> {
    match text.parse::<f32>() {
        Ok(v) if (0.25..=8.0).contains(&v) => Ok(v),
        _ => Err(format!("expected a width in pixels in 0.25..=8, got {text:?}").into()),
    }
}

fn parse_time(text: &str) -> Result<f32, ArgumentError> {
    match text.parse::<f32>() {
        Ok(v) if (0.0..=1.0e6).contains(&v) => Ok(v),
        _ => Err(format!("expected seconds from the start (0 to 1e6), got {text:?}").into()),
    }
}

/// What `render` puts in front of the camera.
#[derive(Args, Clone)]
pub struct SceneArgs {
    /// `single` (the look alone) or `crowd` (many characters, the look among them).
    #[arg(long, value_enum, default_value_t = SceneKind::Single)]
    pub scene: SceneKind,
    /// Characters in the crowd.
    #[arg(long, default_value_t = 100, value_parser = clap::value_parser!(u32).range(1..=crate::scene::MAX_CHARACTERS as i64), allow_hyphen_values = true)]
    pub characters: u32,
    /// Level of detail: `on` (the default) or `off` (every strand, every vertex).
    #[arg(long, value_enum, default_value_t = Switch::On)]
    pub lod: Switch,
    /// LOD's α: a bundle this many pixels across gets all its strands.
    #[arg(long, default_value_t = crate::lod::DEFAULT_LOD_PIXELS, value_parser = parse_lod_pixels, allow_hyphen_values = true)]
    pub lod_pixels: f32,
    /// Seconds into the animation (the scripted head turn and sway, or with
    /// --motion the simulated motion); 0 is at rest.
    #[arg(long, default_value_t = 0.0, value_parser = parse_time, allow_hyphen_values = true)]
    pub time: f32,
    /// Simulate the hair (`hairmesh simulate`) through this motion from 0
    /// to --time: still, turn, nod, walk (drawn in place) or wind.
    #[arg(long)]
    pub motion: Option<crate::dynamics::HeadMotion>,
    /// Where the key light comes from, YAW,PITCH in degrees: 0,0 is light
    /// from the front camera's position; yaw turns toward the character's
    /// left, pitch raises it.
    #[arg(long, default_value_t = LightDirection::default(), value_parser = LightDirection::parse, allow_hyphen_values = true)]
    pub light: LightDirection,
    /// The lights: `studio` (a key, a rim and a studio sky) or `sun-sky`
    /// (one white sun of irradiance π from --light and a uniform white sky
    /// of radiance 0.3, both shadowed: the scene a path tracer rebuilds) or
    /// `furnace` (a uniform white sky of radiance 1 alone).
    #[arg(long, default_value_t = LightingRig::Studio, value_parser = LightingRig::parse)]
    pub lighting: LightingRig,
    /// How radiance becomes pixels: `filmic` (ACES) or `standard` (the sRGB
    /// curve alone, clipped at 1: Blender's "Standard").
    #[arg(long, default_value_t = ViewTransform::Filmic, value_parser = ViewTransform::parse)]
    pub view: ViewTransform,
    /// Narrowest a strand's ribbon is drawn, in pixels; what it covers less
    /// than that is its alpha.
    #[arg(long, default_value_t = crate::gpu::renderer::DEFAULT_MIN_PIXEL_WIDTH, value_parser = parse_ribbon_pixels, allow_hyphen_values = true)]
    pub ribbon_pixels: f32,
    /// Draw strands stored once (the explicit baseline) instead of generating them.
    #[arg(long)]
    pub explicit: bool,
}

impl SceneArgs {
    /// `--lighting` and `--view`.
    pub fn lighting(&self) -> Lighting {
        Lighting {
            rig: self.lighting,
            view: self.view,
        }
    }

    /// The headless renderer's options for these arguments.
    pub fn options(&self) -> RenderOptions {
        RenderOptions {
            characters: match self.scene {
                SceneKind::Single => 1,
                SceneKind::Crowd => self.characters,
            },
            frame: FrameOptions {
                time: self.time,
                motion: if self.time == 0.0 || self.motion.is_some() {
                    Motion::STILL
                } else {
                    Motion::DEFAULT
                },
                lod: (self.lod == Switch::On).then_some(LodSettings {
                    pixels: self.lod_pixels,
                }),
            },
            simulated: self.motion,
            mode: if self.explicit {
                StrandMode::Explicit
            } else {
                StrandMode::OnTheFly
            },
            light: self.light,
            lighting: self.lighting(),
            ribbon_pixels: self.ribbon_pixels,
        }
    }
}

/// How a groom file is read: `groom`, `fit` and `render --groom`.
#[derive(Args, Clone)]
pub struct GroomFileArgs {
    /// The groom's up axis (default: what the file records; Y for .hair,
    /// which records none).
    #[arg(long, value_enum)]
    pub up: Option<crate::formats::groom::UpAxis>,
    /// Centimetres per groom unit (default: the file's metersPerUnit; 1 for .hair).
    #[arg(long, value_parser = parse_scale, allow_hyphen_values = true)]
    pub scale: Option<f32>,
    /// The time code an animated USD groom is read at (default: each
    /// attribute's default value, else its earliest time sample).
    #[arg(long, value_parser = parse_time_code, allow_hyphen_values = true)]
    pub time_code: Option<f64>,
}

impl GroomFileArgs {
    pub fn reading(&self) -> crate::formats::GroomReading {
        crate::formats::GroomReading {
            up: self.up,
            scale: self.scale,
            time_code: self.time_code,
        }
    }

    /// Whether any option was given (they only apply to a groom file).
    pub fn any(&self) -> bool {
        self.up.is_some() || self.scale.is_some() || self.time_code.is_some()
    }
}

/// Parses `--time-code`: a finite number.
fn parse_time_code(text: &str) -> Result<f64, ArgumentError> {
    match text.parse::<f64>() {
        Ok(t) if t.is_finite() => Ok(t),
        _ => Err(format!("expected a time code (a finite number), got {text:?}").into()),
    }
}

/// `render --groom`: strands read from a file instead of generated.
#[derive(Args, Clone)]
pub struct GroomArgs {
    /// Draw the strands of a groom file (see `hairmesh groom`) with the
    /// look's shading, instead of generating the look.
    #[arg(long)]
    pub groom: Option<PathBuf>,
    #[command(flatten)]
    pub file: GroomFileArgs,
    /// Draw the built-in head with the groom: on or off.
    #[arg(long, value_enum, default_value_t = Switch::On)]
    pub head: Switch,
}

/// Selects a look: a preset, then `--set` overrides applied in order.
#[derive(Args, Clone)]
pub struct LookArgs {
    /// A built-in preset name (see `hairmesh presets`) or a preset JSON file.
    #[arg(long, default_value = DEFAULT_PRESET)]
    pub preset: String,
    /// Override one key, e.g. `--set curl.rotations=5` or `--set hair_mesh=bob`.
    /// The value is JSON; repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

impl LookArgs {
    /// The look these arguments select. Every error's first words name the
    /// argument that caused it.
    pub fn resolve(&self) -> Result<Preset, CliError> {
        let mut preset = crate::formats::resolve_preset(&self.preset).map_err(|e| match e {
            PresetError::UnknownPreset(_) | PresetError::Io { .. } => CliError::Preset(e),
            _ => CliError::Look {
                argument: format!("--preset {}", crate::preset::echoed(&self.preset)),
                source: e,
            },
        })?;
        for assignment in &self.set {
            preset = preset
                .with_assignment(assignment)
                .map_err(|source| CliError::Look {
                    argument: format!("--set {}", crate::preset::echoed(assignment)),
                    source,
                })?;
        }
        if let Some(note) = preset.memory_note() {
            eprintln!("{note}");
        }
        Ok(preset)
    }

    /// The files this look reads (its preset file, its hair mesh file): an
    /// output must not overwrite them.
    pub fn input_files(&self, preset: &Preset) -> Vec<PathBuf> {
        let mut files = Vec::new();
        if crate::preset::builtin_preset(&self.preset).is_none() {
            files.push(PathBuf::from(&self.preset));
        }
        if builtin::builtin(&preset.hair_mesh).is_none() {
            files.push(PathBuf::from(&preset.hair_mesh));
        }
        files
    }
}
