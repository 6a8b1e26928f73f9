//! The `hairmesh` command line: argument parsing (clap) and the commands.
//! Every failure is one line on stderr and a non-zero exit status.

use crate::gpu::{GpuContext, GpuGenerator, RenderSettings, Renderer};
use crate::preset::{builtin_presets, Preset, DEFAULT_PRESET};
use crate::strands::{generate, GeneratorInputs};
use crate::{camera::OrbitCamera, cyhair, hairmesh::builtin};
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
    /// Write the generated strands as a cyHair .hair file.
    Export {
        #[command(flatten)]
        look: LookArgs,
        /// Output file (.hair).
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
        #[arg(long, default_value = "three-quarter", value_parser = parse_camera)]
        camera: CameraArg,
        /// Output file (.png).
        #[arg(long)]
        out: PathBuf,
    },
    /// Print the hair mesh's size next to the size of the strands it generates.
    Info(LookArgs),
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
        let mut preset = Preset::resolve(&self.preset).map_err(|e| e.to_string())?;
        for assignment in &self.set {
            preset = preset
                .with_assignment(assignment)
                .map_err(|e| e.to_string())?;
        }
        Ok(preset)
    }
}

/// Entry point of the binary.
pub fn main() -> ExitCode {
    // Mesa's Vulkan drivers complain on stderr when XDG_RUNTIME_DIR is unset
    // (as in containers and CI), although headless rendering never uses it.
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        std::env::set_var("XDG_RUNTIME_DIR", std::env::temp_dir());
    }
    let cli = Cli::parse();
    match run(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
    }
}

fn run(command: Command) -> Result<(), String> {
    match command {
        Command::Presets => {
            for (name, description) in builtin_presets() {
                println!("{name:<10} {description}");
            }
        }
        Command::Meshes => {
            for name in builtin::NAMES {
                println!("{name:<10} {}", builtin::describe(name).unwrap_or(""));
            }
        }
        Command::Preset(look) => println!("{}", look.resolve()?.to_json_pretty()),
        Command::Export { look, out, on } => {
            let preset = look.resolve()?;
            let mesh = preset.load_hair_mesh().map_err(|e| e.to_string())?;
            let inputs = GeneratorInputs::new(&mesh, &preset);
            let vertices = match on {
                Device::Cpu => generate(&inputs),
                Device::Gpu => {
                    let ctx =
                        pollster::block_on(GpuContext::headless()).map_err(|e| e.to_string())?;
                    eprintln!("adapter: {}", ctx.describe());
                    let generator = GpuGenerator::new(&ctx);
                    let strands = generator
                        .generate(&ctx, &inputs)
                        .map_err(|e| e.to_string())?;
                    strands.read_back(&ctx).map_err(|e| e.to_string())?
                }
            };
            let file = std::fs::File::create(&out)
                .map_err(|e| format!("cannot create {}: {e}", out.display()))?;
            let mut writer = std::io::BufWriter::new(file);
            cyhair::write_hair(
                &mut writer,
                preset.strands.count,
                preset.strands.segments,
                preset.strands.width,
                [0.3, 0.2, 0.1],
                &format!(
                    "hairmesh {} on {}",
                    env!("CARGO_PKG_VERSION"),
                    preset.hair_mesh
                ),
                vertices.iter().map(|v| v.position),
            )
            .and_then(|()| std::io::Write::flush(&mut writer))
            .map_err(|e| format!("cannot write {}: {e}", out.display()))?;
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
        } => {
            let preset = look.resolve()?;
            let image = render_preset(&preset, size, camera)?;
            image
                .save(&out)
                .map_err(|e| format!("cannot write {}: {e}", out.display()))?;
            eprintln!("rendered {}x{} to {}", size.0, size.1, out.display());
        }
        Command::Info(look) => {
            let preset = look.resolve()?;
            let mesh = preset.load_hair_mesh().map_err(|e| e.to_string())?;
            let points = preset.strands.count as u64 * (preset.strands.segments as u64 + 1);
            let mesh_bytes = mesh.byte_size() as u64;
            let explicit_bytes = points * 12;
            println!(
                "hair mesh        {} ({} layers)",
                mesh.name,
                mesh.layer_count()
            );
            println!("hair mesh vertices {}", mesh.vertex_count());
            println!("hair mesh faces  {}", mesh.faces.len());
            println!("hair mesh bytes  {mesh_bytes}");
            println!("strands          {}", preset.strands.count);
            println!("strand vertices  {points}");
            println!("explicit bytes   {explicit_bytes} (positions only, as in a .hair file)");
            println!(
                "ratio            {:.0}x smaller as a hair mesh",
                explicit_bytes as f64 / mesh_bytes as f64
            );
        }
    }
    Ok(())
}

/// Generates and renders `preset` headless; shared by `render` and the tests.
pub fn render_preset(
    preset: &Preset,
    size: (u32, u32),
    camera: CameraArg,
) -> Result<image::RgbaImage, String> {
    let mesh = preset.load_hair_mesh().map_err(|e| e.to_string())?;
    let inputs = GeneratorInputs::new(&mesh, preset);
    let ctx = pollster::block_on(GpuContext::headless()).map_err(|e| e.to_string())?;
    let generator = GpuGenerator::new(&ctx);
    let strands = generator
        .generate(&ctx, &inputs)
        .map_err(|e| e.to_string())?;
    let renderer = Renderer::new(&ctx, crate::gpu::renderer::COLOR_FORMAT);
    renderer.set_scalp(&ctx, &mesh);
    let bounds = crate::camera::scene_bounds(&mesh);
    let settings = RenderSettings {
        width: size.0,
        height: size.1,
        camera: OrbitCamera::focused(bounds, camera.yaw, camera.pitch, camera.zoom),
        shading: preset.shading,
        strand_width: preset.strands.width,
        min_pixel_width: 0.75,
        scene_bounds: bounds,
    };
    let pixels = renderer
        .render_to_image(&ctx, &strands, &settings)
        .map_err(|e| e.to_string())?;
    image::RgbaImage::from_raw(size.0, size.1, pixels)
        .ok_or_else(|| "renderer returned a short image".to_string())
}
