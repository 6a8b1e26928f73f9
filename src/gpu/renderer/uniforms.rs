//! The frame's uniforms (`FrameUniforms`, `shaders/shared/camera.wgsl`'s
//! `frame`), which both renderers upload once a frame: the camera, the
//! light's view, and the constants of the look.

use super::settings::RenderSettings;
use super::shadows::{LightView, KEY_LIGHT, RIM_MAP_SIZE, SHADOW_MAP_SIZE};
use super::strands::STRAND_OPACITY;
use crate::layout::{FrameUniforms, TIP_WIDTH_FRACTION};
use crate::lighting::studio_rim_direction;
use crate::shading::srgb_to_linear;
use glam::Vec3;

/// Depth over which the hair's blend weights fall by e, cm: about the
/// depth into a head of hair that a viewer sees.
const OIT_DEPTH_SCALE_CM: f32 = 1.5;
/// The skin's albedo, sRGB.
const SKIN_SRGB: [f32; 3] = [0.80, 0.60, 0.50];

/// The skin's linear albedo.
pub fn skin_albedo() -> Vec3 {
    Vec3::from_array(SKIN_SRGB.map(srgb_to_linear))
}

/// The frame's uniforms for `settings` (the camera, the light's view,
/// the constants of the look); `encode_srgb` where the target format does
/// not encode sRGB itself (the web canvas).
pub fn frame_uniforms(settings: &RenderSettings, encode_srgb: bool) -> FrameUniforms {
    let camera = &settings.camera;
    let aspect = settings.width as f32 / settings.height as f32;
    let (min, max) = settings.scene_bounds;
    let radius = (max - min).length() * 0.5;
    let to_key = settings.light.to_vector();
    let rim_dir = studio_rim_direction(to_key);
    let light = LightView::toward(settings, to_key, SHADOW_MAP_SIZE);
    // Same bounds, so the same depth layers as the key's.
    let rim = LightView::toward(settings, rim_dir, RIM_MAP_SIZE);
    FrameUniforms {
        view_proj: camera.projection(aspect) * camera.view(),
        light_view_proj: light.view_proj,
        rim_view_proj: rim.view_proj,
        eye: camera.eye(),
        encode_srgb: encode_srgb as u32,
        light_dir: to_key,
        light_intensity: settings.lighting.rig.sun_radiance(),
        skin_color: skin_albedo(),
        nearest_hair_distance: (camera.eye().distance((min + max) * 0.5) - radius).max(0.0),
        opacity_layers: light.opacity_layers[0],
        opacity_layers_far: light.opacity_layers[1],
        pixel_size: camera.pixel_size_at_unit_distance(settings.height),
        light_texel_size: light.texel_size,
        tip_width_fraction: TIP_WIDTH_FRACTION,
        strand_opacity: STRAND_OPACITY,
        min_pixel_width: settings.min_pixel_width,
        oit_depth_scale: OIT_DEPTH_SCALE_CM,
        light_depth_range: light.depth_range,
        view_transform: settings.lighting.view.code(),
        sky_radiance: settings.lighting.rig.sky_up(),
        lighting: settings.lighting.rig.code(),
        rim_dir,
        light_layer: KEY_LIGHT as u32,
        rim_texel_size: rim.texel_size,
        _pad: [0; 3],
    }
}
