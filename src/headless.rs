//! The off-screen renderer: a device, the generator and the renderer,
//! drawing a look, a crowd or a groom into an image. The CLI's `render`,
//! `mesh` and `aa`, the benchmark and the snapshot tests all draw through
//! it, so that what a test checks is what a user gets.
//!
//! ```text
//!  Preset ─Scene::single / crowd─> SceneFrame ─┐
//!  Groom (placed) ─────────────> GroomFrame ───┴─ render_to_image ─> RgbaImage
//! ```

use crate::camera::{ArgumentError, LightDirection, OrbitCamera};
use crate::dynamics::scene::SceneDynamics;
use crate::dynamics::HeadMotion;
use crate::formats::groom::Groom;
use crate::gpu::frame::scene_camera;
use crate::gpu::{
    FrameOptions, GpuContext, GpuError, GpuGenerator, GroomFrame, RenderSettings, Renderer,
    SceneFrame, StrandMode,
};
use crate::lighting::Lighting;
use crate::preset::Preset;
use crate::scene::{Motion, Scene, SceneError};
use image::RgbaImage;

/// Why an off-screen render failed.
#[derive(Debug, thiserror::Error)]
pub enum HeadlessError {
    #[error(transparent)]
    Gpu(#[from] GpuError),
    #[error(transparent)]
    Scene(#[from] SceneError),
    #[error("renderer returned a short image")]
    ShortImage,
}

impl From<crate::preset::PresetError> for HeadlessError {
    fn from(error: crate::preset::PresetError) -> Self {
        HeadlessError::Scene(error.into())
    }
}

/// Where the camera looks from, relative to the framed hair and head.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraArg {
    pub yaw: f32,
    pub pitch: f32,
    pub zoom: f32,
}

/// Parses `--camera`: a named view or `YAW,PITCH[,ZOOM]`.
pub fn parse_camera(text: &str) -> Result<CameraArg, ArgumentError> {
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
    let pitch_ok = |pitch: &f32| (-89.0..=89.0).contains(pitch);
    match numbers.as_deref() {
        Ok([yaw, pitch]) if yaw.is_finite() && pitch_ok(pitch) => named(*yaw, *pitch, 1.0),
        Ok([yaw, pitch, zoom])
            if yaw.is_finite() && pitch_ok(pitch) && (0.1..=20.0).contains(zoom) =>
        {
            named(*yaw, *pitch, *zoom)
        }
        _ => Err(format!(
            "expected front, three-quarter, side, back, top, close or YAW,PITCH[,ZOOM] (pitch within ±89, zoom 0.1..20), got {text:?}"
        )
        .into()),
    }
}

/// What `render` draws besides the look and the camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderOptions {
    /// Characters: 1 is the look alone, more a crowd (see [`Scene::crowd`]).
    pub characters: u32,
    pub frame: FrameOptions,
    /// The hair simulated through this motion from 0 to `frame.time`
    /// (`crate::dynamics::scene`), instead of `frame.motion`'s scripted sway.
    pub simulated: Option<HeadMotion>,
    pub mode: StrandMode,
    pub light: LightDirection,
    /// Which lights, and the view transform.
    pub lighting: Lighting,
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
            simulated: None,
            mode: StrandMode::OnTheFly,
            light: LightDirection::default(),
            lighting: Lighting::default(),
            ribbon_pixels: crate::gpu::renderer::DEFAULT_MIN_PIXEL_WIDTH,
        }
    }
}

/// How `render --groom` draws a groom.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GroomRender {
    /// Draw the built-in head.
    pub head: bool,
    pub light: LightDirection,
    pub lighting: Lighting,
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
) -> Result<RgbaImage, HeadlessError> {
    render_scene(preset, size, camera, &RenderOptions::default())
}

/// Generates and renders a scene of `options.characters` wearing `preset`
/// (a crowd when more than one) headless.
pub fn render_scene(
    preset: &Preset,
    size: (u32, u32),
    camera: CameraArg,
    options: &RenderOptions,
) -> Result<RgbaImage, HeadlessError> {
    Headless::new()?.render(preset, size, camera, options)
}

fn scene_for(preset: &Preset, options: &RenderOptions) -> Result<Scene, SceneError> {
    if options.characters == 1 {
        Ok(Scene::single(preset)?)
    } else {
        Scene::crowd(options.characters, preset)
    }
}

/// How [`Headless::render`] sees `scene`: the framed camera, the lights.
fn scene_settings(
    scene: &Scene,
    size: (u32, u32),
    camera: CameraArg,
    options: &RenderOptions,
) -> RenderSettings {
    RenderSettings {
        light: options.light,
        lighting: options.lighting,
        min_pixel_width: options.ribbon_pixels,
        ..RenderSettings::new(
            size.0,
            size.1,
            scene_camera(scene, camera.yaw, camera.pitch, camera.zoom),
            scene.bounds(),
        )
    }
}

/// The scene [`render_scene`] draws, in numbers a path tracer can rebuild
/// it from (`render --describe`; `tests/cycles_reference.py` reads it):
/// the camera, the lights in the units of [`crate::lighting`], the skin.
/// Positions in the head's frame, cm, +Y up. ([`Headless::render_described`]
/// gives it beside the picture, from the scene it drew.)
pub fn describe_scene(
    preset: &Preset,
    size: (u32, u32),
    camera: CameraArg,
    options: &RenderOptions,
) -> Result<serde_json::Value, HeadlessError> {
    let scene = scene_for(preset, options)?;
    Ok(describe_settings(
        preset,
        &scene_settings(&scene, size, camera, options),
    ))
}

/// [`describe_scene`] for the settings of a frame of `preset`.
fn describe_settings(preset: &Preset, settings: &RenderSettings) -> serde_json::Value {
    use crate::lighting::{studio_rim_direction, LightingRig, STUDIO_RIM_RADIANCE};
    let size = (settings.width, settings.height);
    let view = settings.camera;
    let rig = settings.lighting.rig;
    let to_sun = settings.light.to_vector();
    let pi = std::f32::consts::PI;
    let (sky_up, sky_down) = (rig.sky_up(), rig.sky_down());
    let rim = (rig == LightingRig::Studio).then(|| {
        let direction = studio_rim_direction(to_sun);
        serde_json::json!({
            "toward_light": direction.to_array(),
            "irradiance": pi * STUDIO_RIM_RADIANCE,
        })
    });
    serde_json::json!({
        "units": "cm",
        "up": [0.0, 1.0, 0.0],
        "camera": {
            "eye": view.eye().to_array(),
            "target": view.target.to_array(),
            "up": [0.0, 1.0, 0.0],
            "fov_y_degrees": view.fov_y_degrees,
            "width": size.0,
            "height": size.1,
        },
        "lighting": rig.name(),
        "view": settings.lighting.view.name(),
        "sun": {
            "toward_light": to_sun.to_array(),
            "irradiance": pi * rig.sun_radiance(),
        },
        "sky": {
            "radiance_up": sky_up.to_array(),
            "radiance_down": sky_down.to_array(),
            "between": "(1 + y) / 2 of the way from down to up",
        },
        "rim": rim,
        "sun_angular_diameter_degrees": crate::lighting::SUN_ANGULAR_DIAMETER_DEGREES,
        "skin_albedo": crate::gpu::renderer::skin_albedo().to_array(),
        "hair": {
            "sigma_a_per_radius": preset.shading.sigma_a().to_array(),
            "longitudinal_width": preset.shading.roughness * preset.shading.roughness,
            "azimuthal_roughness": crate::shading::AZIMUTHAL_ROUGHNESS,
            "ior": crate::shading::ETA,
            "cuticle_tilt_degrees": preset.shading.cuticle_tilt,
            "variation": preset.shading.variation,
            "pigment_variation_scale": crate::shading::PIGMENT_VARIATION_SCALE,
            "tip_absorption": crate::shading::TIP_ABSORPTION,
            "tip_absorption_along": "sigma_a times 1 + (tip_absorption - 1) w², w from 0 at the root to 1 at the tip",
            "roughness_variation": preset.shading.roughness_variation,
            "cuticle_tilt_variation": preset.shading.cuticle_tilt_variation,
            "cuticle_tilt_variation_along": "each strand's tilt times 1 + (2 xi - 1) cuticle_tilt_variation, xi uniform in [0, 1) per strand",
            "specular": preset.shading.specular,
            "model": format!("{:?}", preset.shading.model),
            "melanin": preset.shading.melanin,
            "melanin_redness": preset.shading.melanin_redness,
            "tint_srgb": preset.shading.tint,
            "color_srgb": preset.shading.color,
        },
    })
}

/// A headless device with its generator and renderer, for several renders
/// (the pipelines are built once).
pub struct Headless {
    ctx: GpuContext,
    generator: GpuGenerator,
    renderer: Renderer,
}

impl Headless {
    pub fn new() -> Result<Self, HeadlessError> {
        let ctx = pollster::block_on(GpuContext::headless())?;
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
    ) -> Result<RgbaImage, HeadlessError> {
        Ok(self.render_described(preset, size, camera, options)?.0)
    }

    /// [`Headless::render`], and the scene it drew in numbers
    /// ([`describe_scene`]).
    pub fn render_described(
        &mut self,
        preset: &Preset,
        size: (u32, u32),
        camera: CameraArg,
        options: &RenderOptions,
    ) -> Result<(RgbaImage, serde_json::Value), HeadlessError> {
        let mut image = None;
        let time = [options.frame.time];
        let settings = self.render_times(preset, size, camera, options, &time, |_, frame| {
            image = Some(frame);
            Ok::<(), HeadlessError>(())
        })?;
        let image = image.ok_or(HeadlessError::ShortImage)?;
        Ok((image, describe_settings(preset, &settings)))
    }

    /// Renders the scene at each of `times` (seconds, increasing), handing
    /// each picture to `each`: one scene on the GPU, and with
    /// `options.simulated` one simulation stepped through them all
    /// (`simulate --frames`). Returns the settings it drew with.
    pub fn render_times<E: From<HeadlessError>>(
        &mut self,
        preset: &Preset,
        size: (u32, u32),
        camera: CameraArg,
        options: &RenderOptions,
        times: &[f32],
        mut each: impl FnMut(f32, RgbaImage) -> Result<(), E>,
    ) -> Result<RenderSettings, E> {
        let scene = scene_for(preset, options).map_err(HeadlessError::from)?;
        let settings = scene_settings(&scene, size, camera, options);
        let mut dynamics = options
            .simulated
            .map(|motion| SceneDynamics::new(&scene, motion));
        let (ctx, generator, renderer) = (&self.ctx, &self.generator, &mut self.renderer);
        let mut frame = SceneFrame::new(ctx, generator, renderer, scene, options.mode)
            .map_err(HeadlessError::from)?;
        for &time in times {
            let mut frame_options = FrameOptions {
                time,
                ..options.frame
            };
            if let Some(dynamics) = &mut dynamics {
                dynamics.advance_to(time, u64::MAX);
                frame.set_poses(ctx, &dynamics.poses());
                frame_options.motion = Motion::STILL;
            }
            let pixels = frame
                .render_to_image(ctx, generator, renderer, &settings, &frame_options)
                .map_err(HeadlessError::from)?;
            let image =
                RgbaImage::from_raw(size.0, size.1, pixels).ok_or(HeadlessError::ShortImage)?;
            each(time, image)?;
        }
        Ok(settings)
    }

    /// Draws `groom` (placed) with `preset`'s shading and width.
    pub fn render_groom(
        &mut self,
        groom: &Groom,
        preset: &Preset,
        size: (u32, u32),
        camera: CameraArg,
        options: &GroomRender,
    ) -> Result<RgbaImage, HeadlessError> {
        let (ctx, generator, renderer) = (&self.ctx, &self.generator, &mut self.renderer);
        let drawn = GroomFrame::new(
            ctx,
            generator,
            renderer,
            groom,
            &preset.shading,
            preset.strands.width,
            options.head,
        )?;
        let bounds = options.framing.unwrap_or_else(|| drawn.scene_bounds());
        let view = match options.framing {
            Some(framing) => OrbitCamera::focused(framing, camera.yaw, camera.pitch, camera.zoom),
            None => drawn.camera(camera.yaw, camera.pitch, camera.zoom),
        };
        let settings = RenderSettings {
            light: options.light,
            lighting: options.lighting,
            min_pixel_width: options.ribbon_pixels,
            ..RenderSettings::new(size.0, size.1, view, bounds)
        };
        let pixels = drawn.render_to_image(ctx, renderer, &settings)?;
        RgbaImage::from_raw(size.0, size.1, pixels).ok_or(HeadlessError::ShortImage)
    }
}
