//! The `hairmesh` command line: argument parsing (clap) and the commands.
//! Every failure is one line on stderr and a non-zero exit status.

use crate::camera::LightDirection;
use crate::formats::groom::Groom;
use crate::formats::{self, StrandExport};
use crate::gpu::frame::scene_camera;
use crate::gpu::{
    FrameOptions, GpuContext, GpuGenerator, RenderSettings, Renderer, SceneRenderer, StrandMode,
};
use crate::lod::LodSettings;
use crate::preset::{builtin_presets, Preset, PresetError, DEFAULT_PRESET};
use crate::scene::{Motion, Scene};
use crate::strands::{generate, GeneratorInputs};
use crate::{files, hairmesh::builtin};
use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "hairmesh",
    version,
    about = "Strand hair generated from hair meshes: presets, export and rendering",
    long_about = None
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// List the built-in presets, one per line: name, then a description.
    Presets,
    /// List the built-in hair meshes, one per line.
    Meshes,
    /// Print the resolved preset as JSON.
    Preset(LookArgs),
    /// Write the generated strands as a cyHair .hair file or a USD layer
    /// of BasisCurves (.usda), by the output's extension.
    Export {
        #[command(flatten)]
        look: LookArgs,
        /// Output file: .hair (cyHair) or .usda (text USD).
        #[arg(long)]
        out: PathBuf,
        /// Generate on the CPU (the reference) or the GPU (read back).
        #[arg(long, value_enum, default_value_t = Device::Cpu)]
        on: Device,
    },
    /// Render the look to a PNG, headless (any Vulkan adapter, lavapipe included).
    Render {
        #[command(flatten)]
        look: LookArgs,
        /// Image size in pixels, WIDTHxHEIGHT.
        #[arg(long, default_value = "960x960", value_parser = parse_size)]
        size: (u32, u32),
        /// A named view (front, three-quarter, side, back, top) or YAW,PITCH[,ZOOM]
        /// in degrees (yaw turns from the face toward the character's left).
        #[arg(long, default_value = "three-quarter", value_parser = parse_camera, allow_hyphen_values = true)]
        camera: CameraArg,
        /// Output file (.png).
        #[arg(long)]
        out: PathBuf,
        #[command(flatten)]
        scene: SceneArgs,
        #[command(flatten)]
        groom: GroomArgs,
    },
    /// Read a groom file (.hair or .usda) and report what it holds: strands,
    /// points, up axis, units and size as `render --groom` would place it.
    Groom {
        /// A cyHair .hair or text USD .usda file.
        file: PathBuf,
        /// The groom's up axis (default: what the file records).
        #[arg(long, value_enum)]
        up: Option<crate::formats::groom::UpAxis>,
        /// Centimetres per groom unit (default: the file's metersPerUnit; 1 for .hair).
        #[arg(long, value_parser = parse_scale)]
        scale: Option<f32>,
    },
    /// Fit a hair mesh and a preset to a groom (.hair or .usda): the preset,
    /// generated, gives back hair like the groom's; prints how close.
    Fit {
        /// A cyHair .hair or text USD .usda file.
        groom: PathBuf,
        /// The preset to write (.json); it names the hair mesh file.
        #[arg(long)]
        out: PathBuf,
        /// The hair mesh to write (.json or .obj); default: beside --out, NAME.hair-mesh.json.
        #[arg(long)]
        mesh_out: Option<PathBuf>,
        /// Layers after the root layer.
        #[arg(long, default_value_t = crate::fit::FitOptions::default().layers)]
        layers: u32,
        /// Root layer faces to aim for.
        #[arg(long, default_value_t = crate::fit::FitOptions::default().faces)]
        faces: u32,
        /// The groom's up axis (default: what the file records).
        #[arg(long, value_enum)]
        up: Option<crate::formats::groom::UpAxis>,
        /// Centimetres per groom unit (default: the file's metersPerUnit; 1 for .hair).
        #[arg(long, value_parser = parse_scale)]
        scale: Option<f32>,
        /// Push the hair mesh's columns outside the built-in head (for grooms
        /// made on it): on or off.
        #[arg(long, value_enum, default_value_t = Switch::Off)]
        head: Switch,
        /// Print the figures as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Convert a hair mesh (a built-in name, or a .json or .obj file) to
    /// hair mesh JSON or OBJ, by the output's extension.
    Mesh {
        /// A built-in hair mesh name (see `hairmesh meshes`) or a file.
        mesh: String,
        /// Output file: .json (hairmesh's format), .obj (one object per
        /// layer) or .png (a picture of the mesh: its columns and every
        /// layer's edges, on the head).
        #[arg(long)]
        out: PathBuf,
        /// For .png: image size in pixels, WIDTHxHEIGHT.
        #[arg(long, default_value = "960x960", value_parser = parse_size)]
        size: (u32, u32),
        /// For .png: the view, as for `render`.
        #[arg(long, default_value = "three-quarter", value_parser = parse_camera, allow_hyphen_values = true)]
        camera: CameraArg,
    },
    /// Time generation and drawing of 1, 10 and 100 characters, with and
    /// without LOD, on the fly and from stored (explicit) strands.
    Bench(crate::bench::BenchArgs),
    /// Print the hair mesh's size next to the size of the strands it generates.
    Info(LookArgs),
    /// Measure anti-aliasing: a SIZE x SIZE frame as the viewer draws it
    /// against the same scene rendered 4x larger and box-filtered down
    /// (mean error on hair pixels, brightness ratio, orbit-step shimmer).
    Aa {
        #[command(flatten)]
        look: LookArgs,
        /// Frame size in pixels (the reference is 4x that per side).
        #[arg(long, default_value_t = 256, value_parser = clap::value_parser!(u32).range(16..=2048))]
        size: u32,
        /// The view, as for `render`.
        #[arg(long, default_value = "three-quarter", value_parser = parse_camera, allow_hyphen_values = true)]
        camera: CameraArg,
        #[command(flatten)]
        scene: SceneArgs,
        /// Print the figures as JSON.
        #[arg(long)]
        json: bool,
    },
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Device {
    Cpu,
    Gpu,
}

/// Where the camera looks from, relative to the framed hair and head.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraArg {
    pub yaw: f32,
    pub pitch: f32,
    pub zoom: f32,
}

fn parse_size(text: &str) -> Result<(u32, u32), String> {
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
        return Err(format!("image size {w}x{h} is outside 16..=8192 per side"));
    }
    Ok((w, h))
}

/// Parses `--camera`: a named view or `YAW,PITCH[,ZOOM]`.
pub fn parse_camera(text: &str) -> Result<CameraArg, String> {
    let named = |yaw, pitch, zoom| Ok(CameraArg { yaw, pitch, zoom });
    match text {
        "front" => return named(0.0, 5.0, 1.0),
        "three-quarter" => return named(35.0, 10.0, 1.0),
        "side" => return named(90.0, 5.0, 1.0),
        "back" => return named(180.0, 10.0, 1.0),
        "top" => return named(20.0, 60.0, 1.0),
        "close" => return named(35.0, 15.0, 2.2),
        _ => {}
    }
    let numbers: Result<Vec<f32>, _> = text.split(',').map(|s| s.trim().parse::<f32>()).collect();
    match numbers.as_deref() {
        Ok([yaw, pitch]) if yaw.is_finite() && (-89.0..=89.0).contains(pitch) => named(*yaw, *pitch, 1.0),
        Ok([yaw, pitch, zoom]) if yaw.is_finite() && (-89.0..=89.0).contains(pitch) && (0.1..=20.0).contains(zoom) => {
            named(*yaw, *pitch, *zoom)
        }
        _ => Err(format!(
            "expected front, three-quarter, side, back, top, close or YAW,PITCH[,ZOOM] (pitch within ±89, zoom 0.1..20), got {text:?}"
        )),
    }
}

/// What `render` puts in front of the camera.
#[derive(Args, Clone)]
struct SceneArgs {
    /// `single` (the look alone) or `crowd` (many characters, the look among them).
    #[arg(long, value_enum, default_value_t = SceneKind::Single)]
    scene: SceneKind,
    /// Characters in the crowd.
    #[arg(long, default_value_t = 100, value_parser = clap::value_parser!(u32).range(1..=crate::scene::MAX_CHARACTERS as i64))]
    characters: u32,
    /// Level of detail: `on` (the default) or `off` (every strand, every vertex).
    #[arg(long, value_enum, default_value_t = Switch::On)]
    lod: Switch,
    /// LOD's α: a bundle this many pixels across gets all its strands.
    #[arg(long, default_value_t = crate::lod::DEFAULT_LOD_PIXELS, value_parser = parse_lod_pixels, allow_hyphen_values = true)]
    lod_pixels: f32,
    /// Seconds into the animation (head turn and sway); 0 is at rest.
    #[arg(long, default_value_t = 0.0, value_parser = parse_time, allow_hyphen_values = true)]
    time: f32,
    /// Where the key light comes from, YAW,PITCH in degrees: 0,0 is light
    /// from the front camera's position; yaw turns toward the character's
    /// left, pitch raises it.
    #[arg(long, default_value_t = LightDirection::default(), value_parser = LightDirection::parse, allow_hyphen_values = true)]
    light: LightDirection,
    /// Narrowest a strand's ribbon is drawn, in pixels; what it covers less
    /// than that is its alpha.
    #[arg(long, default_value_t = crate::gpu::renderer::DEFAULT_MIN_PIXEL_WIDTH, value_parser = parse_ribbon_pixels)]
    ribbon_pixels: f32,
    /// Draw strands stored once (the explicit baseline) instead of generating them.
    #[arg(long)]
    explicit: bool,
}

/// `render --groom`: strands read from a file instead of generated.
#[derive(Args, Clone)]
struct GroomArgs {
    /// Draw the strands of a groom file (cyHair .hair or text USD .usda)
    /// with the look's shading, instead of generating the look.
    #[arg(long)]
    groom: Option<PathBuf>,
    /// The groom's up axis (default: what the file records; Y for .hair,
    /// which records none).
    #[arg(long, value_enum, requires = "groom")]
    up: Option<crate::formats::groom::UpAxis>,
    /// Centimetres per groom unit (default: the file's metersPerUnit; 1 for .hair).
    #[arg(long, value_parser = parse_scale, requires = "groom")]
    scale: Option<f32>,
    /// Draw the built-in head with the groom: on or off.
    #[arg(long, value_enum, default_value_t = Switch::On)]
    head: Switch,
}

fn parse_scale(text: &str) -> Result<f32, String> {
    match text.parse::<f32>() {
        Ok(v) if v.is_finite() && v > 0.0 && (1e-6..=1e6).contains(&v) => Ok(v),
        _ => Err(format!(
            "expected centimetres per unit, a positive number within 1e-6..=1e6, got {text:?}"
        )),
    }
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum SceneKind {
    Single,
    Crowd,
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Switch {
    On,
    Off,
}

fn parse_lod_pixels(text: &str) -> Result<f32, String> {
    match text.parse::<f32>() {
        Ok(v) if (0.5..=10_000.0).contains(&v) => Ok(v),
        _ => Err(format!(
            "expected a number of pixels in 0.5..=10000, got {text:?}"
        )),
    }
}

fn parse_ribbon_pixels(text: &str) -> Result<f32, String> {
    match text.parse::<f32>() {
        Ok(v) if (0.25..=8.0).contains(&v) => Ok(v),
        _ => Err(format!(
            "expected a width in pixels in 0.25..=8, got {text:?}"
        )),
    }
}

fn parse_time(text: &str) -> Result<f32, String> {
    match text.parse::<f32>() {
        Ok(v) if v.is_finite() && v.abs() <= 1.0e6 => Ok(v),
        _ => Err(format!("expected seconds (a finite number), got {text:?}")),
    }
}

impl SceneArgs {
    fn options(&self) -> RenderOptions {
        RenderOptions {
            characters: match self.scene {
                SceneKind::Single => 1,
                SceneKind::Crowd => self.characters,
            },
            frame: FrameOptions {
                time: self.time,
                motion: if self.time == 0.0 {
                    Motion::STILL
                } else {
                    Motion::DEFAULT
                },
                lod: (self.lod == Switch::On).then_some(LodSettings {
                    pixels: self.lod_pixels,
                }),
            },
            mode: if self.explicit {
                StrandMode::Explicit
            } else {
                StrandMode::OnTheFly
            },
            light: self.light,
            ribbon_pixels: self.ribbon_pixels,
        }
    }
}

/// Selects a look: a preset, then `--set` overrides applied in order.
#[derive(Args, Clone)]
struct LookArgs {
    /// A built-in preset name (see `hairmesh presets`) or a preset JSON file.
    #[arg(long, default_value = DEFAULT_PRESET)]
    preset: String,
    /// Override one key, e.g. `--set curl.rotations=5` or `--set hair_mesh=bob`.
    /// The value is JSON; repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
}

impl LookArgs {
    fn resolve(&self) -> Result<Preset, String> {
        // Every error's first words name the argument that caused it.
        let mut preset = Preset::resolve(&self.preset).map_err(|e| match e {
            PresetError::UnknownPreset(_) | PresetError::Io { .. } => e.to_string(),
            _ => format!("--preset {}: {e}", self.preset),
        })?;
        for assignment in &self.set {
            preset = preset
                .with_assignment(assignment)
                .map_err(|e| format!("--set {assignment}: {e}"))?;
        }
        if let Some(note) = preset.memory_note() {
            eprintln!("{note}");
        }
        Ok(preset)
    }

    /// The files this look reads (its preset file, its hair mesh file): an
    /// output must not overwrite them.
    fn input_files(&self, preset: &Preset) -> Vec<PathBuf> {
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

/// Entry point of the binary.
pub fn main() -> ExitCode {
    // Mesa's Vulkan drivers complain on stderr when XDG_RUNTIME_DIR is unset
    // (as in containers and CI), although headless rendering never uses it.
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        std::env::set_var("XDG_RUNTIME_DIR", std::env::temp_dir());
    }
    // A write past a file size limit (`ulimit -f`) then fails with EFBIG,
    // which the atomic writer reports and cleans up after, instead of the
    // signal killing the process with a temporary file left behind.
    #[cfg(unix)]
    // SAFETY: setting a signal's disposition to "ignore" before any other
    // thread exists has no preconditions.
    unsafe {
        libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
    }
    let cli = Cli::parse();
    match run(cli.command).and_then(|text| print_stdout(&text)) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
    }
}

/// Writes a command's report to standard output. A reader that stopped
/// reading (`hairmesh preset | head -c 10`) is not an error: it has what it
/// wanted. Any other failure (a full disk) is one, named.
fn print_stdout(text: &str) -> Result<(), String> {
    use std::io::Write;
    let mut stdout = std::io::stdout().lock();
    match stdout
        .write_all(text.as_bytes())
        .and_then(|()| stdout.flush())
    {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(format!("cannot write to standard output: {e}"))
        }
        _ => Ok(()),
    }
}

/// Runs `command`; returns what it prints on standard output (progress and
/// notes go to standard error as they happen).
fn run(command: Command) -> Result<String, String> {
    use std::fmt::Write;
    // Writing to a String cannot fail: the results are dropped.
    let mut out = String::new();
    match command {
        Command::Presets => {
            for (name, description) in builtin_presets() {
                let _ = writeln!(out, "{name:<10} {description}");
            }
        }
        Command::Meshes => {
            for name in builtin::NAMES {
                let _ = writeln!(out, "{name:<10} {}", builtin::describe(name).unwrap_or(""));
            }
        }
        Command::Preset(look) => {
            let _ = writeln!(out, "{}", look.resolve()?.to_json_pretty());
        }
        Command::Export { look, out, on } => {
            let preset = look.resolve()?;
            files::check_output(&out, &["hair", "usda"], &look.input_files(&preset))?;
            let mesh = preset.load_hair_mesh().map_err(|e| e.to_string())?;
            let inputs = GeneratorInputs::new(&mesh, &preset);
            let vertices = match on {
                Device::Cpu => generate(&inputs),
                Device::Gpu => {
                    let ctx =
                        pollster::block_on(GpuContext::headless()).map_err(|e| e.to_string())?;
                    eprintln!("adapter: {}", ctx.describe());
                    let generator = GpuGenerator::new(&ctx);
                    generator
                        .generate_and_read_back(&ctx, &inputs, u64::MAX)
                        .map_err(|e| e.to_string())?
                }
            };
            let strands = StrandExport::new(&preset, &inputs, &vertices);
            let usd = out
                .extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("usda"));
            files::write_atomically(&out, |writer| {
                if usd {
                    formats::usd::write_usda(writer, std::slice::from_ref(&strands))
                } else {
                    formats::cyhair::write_hair(writer, &strands)
                }
            })?;
            eprintln!(
                "wrote {} strands x {} points to {}",
                preset.strands.count,
                preset.strands.segments + 1,
                out.display()
            );
        }
        Command::Render {
            look,
            size,
            camera,
            out,
            scene,
            groom,
        } => {
            let preset = look.resolve()?;
            let mut inputs = look.input_files(&preset);
            inputs.extend(groom.groom.clone());
            files::check_output(&out, &["png"], &inputs)?;
            let image = match &groom.groom {
                Some(path) => {
                    if scene.scene == SceneKind::Crowd || scene.explicit {
                        return Err(
                            "--groom draws one groom: --scene crowd and --explicit do not apply"
                                .into(),
                        );
                    }
                    let (strands, placement) = Groom::read_placed(path, groom.up, groom.scale)?;
                    eprintln!("{}", strands.describe(&placement));
                    for note in &strands.notes {
                        eprintln!("note: {note}");
                    }
                    let options = GroomRender {
                        head: groom.head == Switch::On,
                        light: scene.light,
                        ribbon_pixels: scene.ribbon_pixels,
                        framing: None,
                    };
                    Headless::new()?.render_groom(&strands, &preset, size, camera, &options)?
                }
                None if groom.head == Switch::Off => {
                    return Err(
                        "--head off applies to --groom; a generated look is drawn on its head"
                            .into(),
                    )
                }
                None => render_scene(&preset, size, camera, &scene.options())?,
            };
            files::write_atomically(&out, |writer| {
                image
                    .write_to(writer, image::ImageFormat::Png)
                    .map_err(std::io::Error::other)
            })?;
            eprintln!("rendered {}x{} to {}", size.0, size.1, out.display());
        }
        Command::Groom { file, up, scale } => {
            let (groom, placement) = Groom::read_placed(&file, up, scale)?;
            let _ = writeln!(out, "{}", groom.describe(&placement));
            let (min, max) = groom.bounds();
            let _ = writeln!(
                out,
                "bounds: ({:.2}, {:.2}, {:.2}) to ({:.2}, {:.2}, {:.2}) cm, Y up",
                min.x, min.y, min.z, max.x, max.y, max.z
            );
            for note in &groom.notes {
                let _ = writeln!(out, "note: {note}");
            }
        }
        Command::Fit {
            groom: groom_path,
            out: preset_path,
            mesh_out,
            layers,
            faces,
            up,
            scale,
            head,
            json,
        } => {
            let mesh_path = mesh_out.unwrap_or_else(|| {
                let stem = preset_path
                    .file_stem()
                    .map_or_else(|| "fit".into(), |s| s.to_string_lossy().into_owned());
                preset_path.with_file_name(format!("{stem}.hair-mesh.json"))
            });
            files::check_output(&preset_path, &["json"], std::slice::from_ref(&groom_path))?;
            files::check_output(
                &mesh_path,
                &["json", "obj"],
                std::slice::from_ref(&groom_path),
            )
            .map_err(|e| e.replacen("--out", "--mesh-out", 1))?;
            if files::same_file(&preset_path, &mesh_path) {
                return Err(format!(
                    "--mesh-out {}: is --out; give the hair mesh its own file",
                    mesh_path.display()
                ));
            }
            let options = crate::fit::FitOptions {
                layers,
                faces,
                head: head == Switch::On,
            };
            options.validate()?;
            let (groom, placement) = Groom::read_placed(&groom_path, up, scale)?;
            eprintln!("{}", groom.describe(&placement));
            let mesh_name = mesh_path.to_string_lossy().into_owned();
            let groom_bytes = std::fs::metadata(&groom_path).map_or(0, |m| m.len());
            let fitted = crate::fit::fit(&groom, &options, &mesh_name, groom_bytes)?;
            let mesh_text = formats::hair_mesh_text(&fitted.mesh, &mesh_path);
            files::write_atomically(&mesh_path, |w| {
                std::io::Write::write_all(w, mesh_text.as_bytes())
            })?;
            files::write_atomically(&preset_path, |w| {
                std::io::Write::write_all(w, fitted.preset.to_json_pretty().as_bytes())
            })?;
            let r = &fitted.report;
            if json {
                let _ = writeln!(
                    out,
                    "{}",
                    serde_json::to_string_pretty(r).expect("plain numbers")
                );
            } else {
                let _ = writeln!(
                    out,
                    "hair mesh      {} ({} faces, {} layers)",
                    mesh_path.display(),
                    r.faces,
                    r.layers
                );
                let _ = writeln!(
                    out,
                    "preset         {} ({} strands)",
                    preset_path.display(),
                    r.strands
                );
                let _ = writeln!(out, "error          {:.2}% of the {:.1} cm diagonal (symmetric mean closest-point distance)", r.error * 100.0, r.diagonal_cm);
                let _ = writeln!(out, "root error     {:.2}%", r.root_error * 100.0);
                let _ = writeln!(out, "size           {:.0}x smaller ({} bytes of groom file; {} of preset and hair mesh data)", r.size_ratio, r.groom_bytes, r.fitted_bytes);
                let _ = writeln!(
                    out,
                    "turning        {:.3} rad/cm in the groom, {:.3} in the fit",
                    r.groom_turning_per_cm, r.fitted_turning_per_cm
                );
                let _ = writeln!(
                    out,
                    "tips gathered  {:.1}% of nearby pairs in the groom, {:.1}% in the fit (clumping)",
                    r.groom_tip_gathering * 100.0,
                    r.fitted_tip_gathering * 100.0
                );
                let _ = writeln!(
                    out,
                    "tip spread     {:.2} in the groom, {:.2} in the fit (tip over root distance of nearby pairs; fuzz)",
                    r.groom_tip_spread, r.fitted_tip_spread
                );
                let p = &fitted.preset;
                let _ = writeln!(
                    out,
                    "styling        curl {:.2} cm x {:.1} turns, kink {:.2} cm, clump {:.0}% of {}x{} (tip {:.2} cm), fuzz {:.2} cm",
                    p.curl.amplitude,
                    p.curl.rotations,
                    p.kink.amplitude,
                    p.clump.percentage * 100.0,
                    p.clump.grid,
                    p.clump.grid,
                    p.clump.thickness,
                    p.fuzz.amplitude
                );
            }
        }
        Command::Mesh {
            mesh,
            out: path,
            size,
            camera,
        } => {
            let preset = Preset {
                hair_mesh: mesh.clone(),
                ..Preset::default()
            };
            let inputs: Vec<PathBuf> = builtin::builtin(&mesh)
                .is_none()
                .then(|| PathBuf::from(&mesh))
                .into_iter()
                .collect();
            files::check_output(&path, &["json", "obj", "png"], &inputs)?;
            let hair_mesh = preset.load_hair_mesh().map_err(|e| e.to_string())?;
            if formats::has_extension(&path, "png") {
                let wireframe = formats::groom::hair_mesh_wireframe(&hair_mesh, MESH_LINE_CM)?;
                // Pale lines, so that the mesh reads against the backdrop.
                let mut look = preset.clone();
                look.shading.melanin = 0.15;
                let options = GroomRender {
                    head: true,
                    light: LightDirection::default(),
                    ribbon_pixels: 1.0,
                    framing: None,
                };
                let image =
                    Headless::new()?.render_groom(&wireframe, &look, size, camera, &options)?;
                files::write_atomically(&path, |writer| {
                    image
                        .write_to(writer, image::ImageFormat::Png)
                        .map_err(std::io::Error::other)
                })?;
            } else {
                let text = formats::hair_mesh_text(&hair_mesh, &path);
                files::write_atomically(&path, |writer| {
                    std::io::Write::write_all(writer, text.as_bytes())
                })?;
            }
            eprintln!(
                "wrote hair mesh {} ({} layers, {} faces) to {}",
                hair_mesh.name,
                hair_mesh.layer_count(),
                hair_mesh.faces.len(),
                path.display()
            );
        }
        Command::Bench(args) => out = crate::bench::run(&args)?,
        Command::Aa {
            look,
            size,
            camera,
            scene,
            json,
        } => {
            let preset = look.resolve()?;
            let report = crate::aa::measure(&preset, size, camera, &scene.options())?;
            if json {
                let _ = writeln!(
                    out,
                    "{}",
                    serde_json::to_string_pretty(&report).expect("plain numbers")
                );
            } else {
                let _ = writeln!(out, "hair pixels  {}", report.hair_pixels);
                let _ = writeln!(
                    out,
                    "error        {:.2}/255 (mean absolute RGB on hair pixels)",
                    report.error
                );
                let _ = writeln!(
                    out,
                    "brightness   {:+.1}% (mean hair luminance vs the reference)",
                    (report.brightness - 1.0) * 100.0
                );
                let _ = writeln!(
                    out,
                    "shimmer      {:.2}x (orbit-step change vs the reference's)",
                    report.shimmer
                );
            }
        }
        Command::Info(look) => {
            let preset = look.resolve()?;
            let mesh = preset.load_hair_mesh().map_err(|e| e.to_string())?;
            let points = preset.strands.count as u64 * (preset.strands.segments as u64 + 1);
            let mesh_bytes = mesh.byte_size() as u64;
            let explicit_bytes = points * 12;
            let _ = writeln!(
                out,
                "hair mesh        {} ({} layers)",
                mesh.name,
                mesh.layer_count()
            );
            let _ = writeln!(out, "hair mesh vertices {}", mesh.vertex_count());
            let _ = writeln!(out, "hair mesh faces  {}", mesh.faces.len());
            let _ = writeln!(out, "hair mesh bytes  {mesh_bytes}");
            let _ = writeln!(out, "strands          {}", preset.strands.count);
            let _ = writeln!(out, "strand vertices  {points}");
            let _ = writeln!(
                out,
                "explicit bytes   {explicit_bytes} (positions only, 12 bytes a point; a .hair export adds 16 for thickness and colour)"
            );
            let ratio = explicit_bytes as f64 / mesh_bytes as f64;
            let _ = if ratio >= 1.0 {
                let digits = if ratio < 10.0 { 1 } else { 0 };
                writeln!(
                    out,
                    "ratio            {ratio:.digits$}x smaller as a hair mesh"
                )
            } else {
                writeln!(
                    out,
                    "ratio            {:.1}x larger as a hair mesh (it has more vertices than its strands)",
                    1.0 / ratio
                )
            };
        }
    }
    Ok(out)
}

/// What `render` draws besides the look and the camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderOptions {
    /// Characters: 1 is the look alone, more a crowd (see [`Scene::crowd`]).
    pub characters: u32,
    pub frame: FrameOptions,
    pub mode: StrandMode,
    pub light: LightDirection,
    /// Narrowest ribbon, pixels.
    pub ribbon_pixels: f32,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            characters: 1,
            frame: FrameOptions {
                time: 0.0,
                motion: Motion::STILL,
                lod: None,
            },
            mode: StrandMode::OnTheFly,
            light: LightDirection::default(),
            ribbon_pixels: crate::gpu::renderer::DEFAULT_MIN_PIXEL_WIDTH,
        }
    }
}

/// Width of the lines of a hair mesh's picture, cm.
const MESH_LINE_CM: f32 = 0.08;

/// How `render --groom` draws a groom.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GroomRender {
    /// Draw the built-in head.
    pub head: bool,
    pub light: LightDirection,
    pub ribbon_pixels: f32,
    /// The box the camera frames and the shadows cover; `None`: the groom's
    /// (and the head's). The tests give a look's, to compare like with like.
    pub framing: Option<(glam::Vec3, glam::Vec3)>,
}

/// Generates and renders `preset` headless at full detail, at rest; shared
/// by `render` and the snapshot tests.
pub fn render_preset(
    preset: &Preset,
    size: (u32, u32),
    camera: CameraArg,
) -> Result<image::RgbaImage, String> {
    render_scene(preset, size, camera, &RenderOptions::default())
}

/// Generates and renders a scene of `options.characters` wearing `preset`
/// (a crowd when more than one) headless.
pub fn render_scene(
    preset: &Preset,
    size: (u32, u32),
    camera: CameraArg,
    options: &RenderOptions,
) -> Result<image::RgbaImage, String> {
    Headless::new()?.render(preset, size, camera, options)
}

/// A headless device with its generator and renderer, for several renders
/// (the pipelines are built once).
pub struct Headless {
    ctx: GpuContext,
    generator: GpuGenerator,
    renderer: Renderer,
}

impl Headless {
    pub fn new() -> Result<Self, String> {
        let ctx = pollster::block_on(GpuContext::headless()).map_err(|e| e.to_string())?;
        let generator = GpuGenerator::new(&ctx);
        let renderer = Renderer::new(&ctx, crate::gpu::renderer::COLOR_FORMAT);
        Ok(Headless {
            ctx,
            generator,
            renderer,
        })
    }

    /// Generates and renders `options.characters` wearing `preset`.
    pub fn render(
        &mut self,
        preset: &Preset,
        size: (u32, u32),
        camera: CameraArg,
        options: &RenderOptions,
    ) -> Result<image::RgbaImage, String> {
        let scene = if options.characters == 1 {
            Scene::single(preset).map_err(|e| e.to_string())?
        } else {
            Scene::crowd(options.characters, preset)?
        };
        let settings = RenderSettings {
            light: options.light,
            min_pixel_width: options.ribbon_pixels,
            ..RenderSettings::new(
                size.0,
                size.1,
                scene_camera(&scene, camera.yaw, camera.pitch, camera.zoom),
                scene.bounds(),
            )
        };
        let (ctx, generator, renderer) = (&self.ctx, &self.generator, &mut self.renderer);
        let mut frame = SceneRenderer::new(ctx, generator, renderer, scene, options.mode)
            .map_err(|e| e.to_string())?;
        let pixels = frame
            .render_to_image(ctx, generator, renderer, &settings, &options.frame)
            .map_err(|e| e.to_string())?;
        image::RgbaImage::from_raw(size.0, size.1, pixels)
            .ok_or_else(|| "renderer returned a short image".to_string())
    }

    /// Draws `groom` (placed) with `preset`'s shading and width.
    pub fn render_groom(
        &mut self,
        groom: &Groom,
        preset: &Preset,
        size: (u32, u32),
        camera: CameraArg,
        options: &GroomRender,
    ) -> Result<image::RgbaImage, String> {
        let (ctx, generator, renderer) = (&self.ctx, &self.generator, &mut self.renderer);
        let drawn = crate::gpu::GroomRenderer::new(
            ctx,
            generator,
            renderer,
            groom,
            &preset.shading,
            preset.strands.width,
            options.head,
        )
        .map_err(|e| e.to_string())?;
        let bounds = options.framing.unwrap_or_else(|| drawn.scene_bounds());
        let view = match options.framing {
            Some(framing) => {
                crate::camera::OrbitCamera::focused(framing, camera.yaw, camera.pitch, camera.zoom)
            }
            None => drawn.camera(camera.yaw, camera.pitch, camera.zoom),
        };
        let settings = RenderSettings {
            light: options.light,
            min_pixel_width: options.ribbon_pixels,
            ..RenderSettings::new(size.0, size.1, view, bounds)
        };
        let pixels = drawn
            .render_to_image(ctx, renderer, &settings)
            .map_err(|e| e.to_string())?;
        image::RgbaImage::from_raw(size.0, size.1, pixels)
            .ok_or_else(|| "renderer returned a short image".to_string())
    }
}
