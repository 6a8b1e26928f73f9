//! The WebGL2 fallback renderer, drawn natively on the test's adapter: it
//! covers the pixels the main renderer covers, about as bright (within
//! 10%), for one look and a crowd
//! (the browser test runs it on WebGL2 itself).

use hairmesh::gpu::frame::scene_camera;
use hairmesh::gpu::renderer::fallback::FallbackRenderer;
use hairmesh::gpu::RenderSettings;
use hairmesh::headless::{parse_camera, render_scene, RenderOptions};
use hairmesh::preset::builtin_preset;
use hairmesh::scene::Scene;
use libtest_mimic::Failed;

/// Pixels of hair (or skin): redder than blue, which the grey backdrop is
/// not; low thresholds, so that hair in the main renderer's shadows counts.
fn hair(pixel: &[u8]) -> bool {
    pixel[0] as i32 - pixel[2] as i32 > 6 && pixel[0] > 16
}

pub fn covers_what_the_main_renderer_covers(characters: u32) -> Result<(), Failed> {
    let mut preset = builtin_preset("wavy").ok_or("no wavy")?;
    preset.strands.count = if characters == 1 { 6000 } else { 400 };
    let size = (160, 160);
    let camera = parse_camera("three-quarter")?;
    let options = RenderOptions {
        characters,
        ..RenderOptions::default()
    };
    let main = render_scene(&preset, size, camera, &options)?;
    let scene = if characters == 1 {
        Scene::single(&preset)?
    } else {
        Scene::crowd(characters, &preset)?
    };
    let ctx = super::gpu();
    let mut fallback = FallbackRenderer::new(ctx, wgpu::TextureFormat::Rgba8Unorm);
    fallback.set_scene(ctx, &scene);
    let settings = RenderSettings::new(
        size.0,
        size.1,
        scene_camera(&scene, camera.yaw, camera.pitch, camera.zoom),
        scene.bounds(),
    );
    let drawn = fallback.render_to_image(ctx, &settings)?;
    let (mut both, mut either, mut fallback_hair) = (0u32, 0u32, 0u32);
    // Summed brightness of the hair both draw (8-bit sRGB, summed channels).
    let (mut main_light, mut fallback_light) = (0u64, 0u64);
    for (a, b) in main.as_raw().chunks_exact(4).zip(drawn.chunks_exact(4)) {
        let (is_a, is_b) = (hair(a), hair(b));
        both += (is_a && is_b) as u32;
        either += (is_a || is_b) as u32;
        fallback_hair += is_b as u32;
        if is_a && is_b {
            main_light += a[..3].iter().map(|&c| c as u64).sum::<u64>();
            fallback_light += b[..3].iter().map(|&c| c as u64).sum::<u64>();
        }
    }
    let iou = both as f64 / either.max(1) as f64;
    let coverage = fallback_hair as f64 / (size.0 * size.1) as f64;
    let brightness = fallback_light as f64 / main_light.max(1) as f64;
    println!(
        "fallback, {characters} characters: IoU {iou:.3} with the main renderer, {:.1}% hair, its hair {brightness:.3}x as bright",
        coverage * 100.0
    );
    // Measured 0.97x for one look and 1.02x for the crowd, before and after
    // its blend and sky began to follow each character's head as the main
    // renderer's do.
    if !(0.9..=1.1).contains(&brightness) {
        return Err(format!(
            "the fallback's hair is {brightness:.3}x as bright as the main renderer's (within 10%)"
        )
        .into());
    }
    if coverage < 0.02 || iou < 0.75 {
        return Err(format!(
            "the fallback covers {:.1}% of the frame with hair, IoU {iou:.3} with the main renderer's (bound 0.75)",
            coverage * 100.0
        )
        .into());
    }
    Ok(())
}
