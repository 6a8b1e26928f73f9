//! What a frame of the renderer is asked for, apart from geometry: the
//! size, the camera, the light, the narrowest ribbon ([`RenderSettings`]),
//! and the generated strands it draws ([`DrawnStrands`]). The bottom of
//! the renderer: every pass and both renderers read these.

use crate::camera::{LightDirection, OrbitCamera};
use crate::gpu::GpuStrands;
use crate::lighting::Lighting;
use glam::Vec3;

/// The camera's view of one frame.
pub type Camera = OrbitCamera;

/// Narrowest a ribbon is drawn, in pixels: wide enough that a strand's
/// coverage is spread smoothly over the pixels it crosses (its alpha is
/// the rest), narrow enough to stay sharp.
pub const DEFAULT_MIN_PIXEL_WIDTH: f32 = 1.0;

/// Everything about a frame that is not geometry (the looks of the
/// characters are in the scene's data).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderSettings {
    pub width: u32,
    pub height: u32,
    pub camera: Camera,
    /// Narrowest a ribbon is drawn, in pixels.
    pub min_pixel_width: f32,
    /// The box the light's shadow map must cover (hair and head).
    pub scene_bounds: (Vec3, Vec3),
    /// Where the key light comes from.
    pub light: LightDirection,
    /// Which lights, and how radiance becomes pixels.
    pub lighting: Lighting,
}

impl RenderSettings {
    /// A frame of `width` x `height` of `scene_bounds` seen by `camera`,
    /// with the default ribbon width and key light.
    pub fn new(width: u32, height: u32, camera: Camera, scene_bounds: (Vec3, Vec3)) -> Self {
        RenderSettings {
            width,
            height,
            camera,
            min_pixel_width: DEFAULT_MIN_PIXEL_WIDTH,
            scene_bounds,
            light: LightDirection::default(),
            lighting: Lighting::default(),
        }
    }
}

/// Generated strands and the bind group that exposes them to the ribbons.
#[derive(Clone, Copy)]
pub struct DrawnStrands<'a> {
    pub strands: &'a GpuStrands,
    pub bind_group: &'a wgpu::BindGroup,
}
