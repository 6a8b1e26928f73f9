//! How a viewer draws, behind one trait ([`Backend`]: build, `prepare`,
//! `draw`, `stats`), with its two implementations side by side: the
//! WebGPU renderer (generation on the GPU, shadows, LOD, motion) and, where
//! the browser has no WebGPU, the WebGL2 fallback (strands from the CPU
//! reference, drawn from vertex buffers: [`crate::gpu::renderer::fallback`]).
//!
//! A backend draws a groom when one is set (instead of the look), else the
//! look's scene, into its own targets, which the viewer shows in egui.

use crate::formats::groom::Groom;
use crate::gpu::renderer::fallback::{FallbackRenderer, FallbackTargets};
use crate::gpu::renderer::FrameTargets;
use crate::gpu::{
    FrameOptions, GpuContext, GpuError, GpuGenerator, GroomFrame, RenderSettings, Renderer,
    SceneFrame, StrandMode,
};
use crate::preset::Shading;
use crate::scene::{CharacterPose, Scene};
use glam::Vec3;

/// The hair is drawn into a plain (non-sRGB) texture with the shaders
/// encoding sRGB themselves, because egui treats the texels of the textures
/// it shows as gamma-encoded values.
const WEB_COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// What the overlay shows of the hair drawn.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Counts {
    pub strands: u32,
    pub vertices: u64,
    pub characters: u32,
    /// Hair draws per pass.
    pub draws: u32,
}

/// A way of drawing the viewer's hair (see the module docs).
pub(super) trait Backend {
    /// Whether this is the WebGL2 fallback (it draws the scene at rest).
    fn is_fallback(&self) -> bool;

    /// Draws `scene` from now on (a groom set still goes first).
    fn set_scene(
        &mut self,
        gpu: &GpuContext,
        scene: Scene,
        mode: StrandMode,
    ) -> Result<(), GpuError>;

    /// The scene drawn, when one is built.
    fn scene(&self) -> Option<&Scene>;

    fn drop_scene(&mut self);

    /// Draws `groom` (from the file of load `load`) instead of the scene,
    /// with `shading`; strands without a width get `width`.
    fn set_groom(
        &mut self,
        gpu: &GpuContext,
        load: u32,
        groom: &Groom,
        shading: &Shading,
        width: f32,
    ) -> Result<(), GpuError>;

    /// The load of the groom drawn, when one is.
    fn groom_load(&self) -> Option<u32>;

    /// The groom drawn's bounds, and whether its head is drawn.
    fn groom_bounds(&self) -> Option<((Vec3, Vec3), bool)>;

    /// A new look's shading (and width) for the groom drawn.
    fn restyle_groom(&mut self, gpu: &GpuContext, groom: &Groom, shading: &Shading, width: f32);

    fn drop_groom(&mut self);

    /// Makes the targets `width` x `height`: the view to show when they
    /// are new, `None` when they already were that size.
    fn resize(&mut self, gpu: &GpuContext, width: u32, height: u32) -> Option<&wgpu::TextureView>;

    /// Caps the vertices the scene's next frames draw (LOD's α rises until
    /// a frame fits; `None`: no cap). The fallback draws its own budget.
    fn cap_vertices(&mut self, _cap: Option<u64>) {}

    /// Poses the scene's characters from outside (the dynamics) until
    /// `None` gives them back to the scripted motion. The fallback draws
    /// the scene at rest.
    fn set_poses(&mut self, _gpu: &GpuContext, _poses: Option<&[CharacterPose]>) {}

    /// Readies the next frame (poses and plans the scene).
    fn prepare(
        &mut self,
        gpu: &GpuContext,
        settings: &RenderSettings,
        options: &FrameOptions,
    ) -> Result<(), GpuError>;

    /// Records the frame into `encoder`; false when there is nothing to
    /// draw (no targets, nothing set).
    fn draw(
        &mut self,
        gpu: &GpuContext,
        encoder: &mut wgpu::CommandEncoder,
        settings: &RenderSettings,
    ) -> bool;

    /// What the overlay shows of the hair drawn.
    fn stats(&self) -> Counts;

    /// What the last frame drew, for the page (`frame_stats`): `time` is
    /// the animation's, `groom` the name of the groom drawn.
    fn stats_json(&self, time: f32, groom: Option<&str>) -> serde_json::Value;
}

/// The backend for `gpu`: the fallback when it is WebGL2.
pub(super) fn for_context(gpu: &GpuContext, fallback: bool) -> Box<dyn Backend> {
    if fallback {
        Box::new(FallbackBackend {
            renderer: FallbackRenderer::new(gpu, WEB_COLOR_FORMAT),
            targets: None,
            scene: None,
            groom: None,
        })
    } else {
        Box::new(WebGpuBackend {
            generator: GpuGenerator::new(gpu),
            renderer: Renderer::new(gpu, WEB_COLOR_FORMAT),
            frame: None,
            groom: None,
            targets: None,
        })
    }
}

/// The page's stats of a frame that drew a groom.
fn groom_json(
    strands: u32,
    vertices: u64,
    groom: Option<&str>,
    time: f32,
    fallback: bool,
) -> serde_json::Value {
    serde_json::json!({
        "characters": 1,
        "strands": strands,
        "vertices": vertices,
        "groom": groom,
        "time": time,
        "fallback": fallback,
    })
}

struct WebGpuBackend {
    generator: GpuGenerator,
    renderer: Renderer,
    frame: Option<SceneFrame>,
    /// The groom shown instead of the look, with the load that brought it.
    groom: Option<(u32, GroomFrame)>,
    targets: Option<FrameTargets>,
}

impl Backend for WebGpuBackend {
    fn is_fallback(&self) -> bool {
        false
    }

    fn set_scene(
        &mut self,
        gpu: &GpuContext,
        scene: Scene,
        mode: StrandMode,
    ) -> Result<(), GpuError> {
        let frame = SceneFrame::new(gpu, &self.generator, &mut self.renderer, scene, mode)?;
        self.frame = Some(frame);
        Ok(())
    }

    fn scene(&self) -> Option<&Scene> {
        self.frame.as_ref().map(|f| &f.scene)
    }

    fn drop_scene(&mut self) {
        self.frame = None;
    }

    fn set_groom(
        &mut self,
        gpu: &GpuContext,
        load: u32,
        groom: &Groom,
        shading: &Shading,
        width: f32,
    ) -> Result<(), GpuError> {
        let drawn = GroomFrame::new(
            gpu,
            &self.generator,
            &mut self.renderer,
            groom,
            shading,
            width,
            true,
        )?;
        self.groom = Some((load, drawn));
        Ok(())
    }

    fn groom_load(&self) -> Option<u32> {
        self.groom.as_ref().map(|(load, _)| *load)
    }

    fn groom_bounds(&self) -> Option<((Vec3, Vec3), bool)> {
        self.groom.as_ref().map(|(_, g)| (g.bounds, g.head))
    }

    /// The strands stay: only the shading changes, live.
    fn restyle_groom(&mut self, gpu: &GpuContext, _: &Groom, shading: &Shading, _: f32) {
        if let Some((_, groom)) = &self.groom {
            groom.set_shading(gpu, &mut self.renderer, shading);
        }
    }

    fn drop_groom(&mut self) {
        self.groom = None;
    }

    fn resize(&mut self, gpu: &GpuContext, width: u32, height: u32) -> Option<&wgpu::TextureView> {
        if self
            .targets
            .as_ref()
            .is_some_and(|t| t.width == width && t.height == height)
        {
            return None;
        }
        let targets = FrameTargets::new(gpu, &self.renderer, width, height);
        Some(&self.targets.insert(targets).resolved_view)
    }

    fn cap_vertices(&mut self, cap: Option<u64>) {
        if let Some(frame) = &mut self.frame {
            frame.cap_vertices(cap.unwrap_or(u64::MAX));
        }
    }

    fn set_poses(&mut self, gpu: &GpuContext, poses: Option<&[CharacterPose]>) {
        if let Some(frame) = &mut self.frame {
            match poses {
                Some(poses) => frame.set_poses(gpu, poses),
                None => frame.clear_poses(),
            }
        }
    }

    fn prepare(
        &mut self,
        gpu: &GpuContext,
        settings: &RenderSettings,
        options: &FrameOptions,
    ) -> Result<(), GpuError> {
        match (&self.groom, &mut self.frame) {
            (None, Some(frame)) => frame
                .prepare(gpu, &self.generator, &mut self.renderer, settings, options)
                .map(|_| ()),
            _ => Ok(()),
        }
    }

    fn draw(
        &mut self,
        gpu: &GpuContext,
        encoder: &mut wgpu::CommandEncoder,
        settings: &RenderSettings,
    ) -> bool {
        let Some(targets) = &self.targets else {
            return false;
        };
        let uniforms = self.renderer.frame_uniforms(settings, true);
        match (&self.groom, &mut self.frame) {
            (Some((_, groom)), _) => {
                groom.encode(gpu, &self.renderer, encoder, &uniforms, targets, true);
            }
            (None, Some(frame)) => frame.encode(
                gpu,
                &self.generator,
                &self.renderer,
                encoder,
                &uniforms,
                targets,
                true,
                None,
            ),
            (None, None) => return false,
        }
        true
    }

    fn stats(&self) -> Counts {
        match (&self.groom, &self.frame) {
            (Some((_, groom)), _) => Counts {
                strands: groom.strands.strand_count,
                vertices: groom.strands.vertex_count,
                characters: 1,
                draws: 1,
            },
            (None, Some(frame)) => Counts {
                strands: frame.stats.strands,
                vertices: frame.stats.vertices,
                characters: frame.scene.characters.len() as u32,
                draws: frame.stats.hair_draws_per_pass,
            },
            (None, None) => Counts::default(),
        }
    }

    fn stats_json(&self, time: f32, groom: Option<&str>) -> serde_json::Value {
        match (&self.groom, &self.frame) {
            (Some((_, drawn)), _) => groom_json(
                drawn.strands.strand_count,
                drawn.strands.vertex_count,
                groom,
                time,
                false,
            ),
            (None, frame) => {
                let stats = frame.as_ref().map(|f| f.stats).unwrap_or_default();
                serde_json::json!({
                    "characters": frame.as_ref().map_or(0, |f| f.scene.characters.len()),
                    "strands": stats.strands,
                    "vertices": stats.vertices,
                    "draws_per_pass": stats.hair_draws_per_pass,
                    "hair_draws": stats.hair_draws,
                    "head_draws": stats.head_draws,
                    "dispatches": stats.dispatches,
                    "time": time,
                    "fallback": false,
                })
            }
        }
    }
}

struct FallbackBackend {
    renderer: FallbackRenderer,
    targets: Option<FallbackTargets>,
    /// The scene drawn (for its camera and bounds).
    scene: Option<Scene>,
    /// The groom shown instead of the look: its load and its bounds.
    groom: Option<(u32, (Vec3, Vec3))>,
}

impl Backend for FallbackBackend {
    fn is_fallback(&self) -> bool {
        true
    }

    fn set_scene(&mut self, gpu: &GpuContext, scene: Scene, _: StrandMode) -> Result<(), GpuError> {
        self.renderer.set_scene(gpu, &scene);
        self.scene = Some(scene);
        Ok(())
    }

    fn scene(&self) -> Option<&Scene> {
        self.scene.as_ref()
    }

    fn drop_scene(&mut self) {
        self.scene = None;
    }

    fn set_groom(
        &mut self,
        gpu: &GpuContext,
        load: u32,
        groom: &Groom,
        shading: &Shading,
        width: f32,
    ) -> Result<(), GpuError> {
        // The fallback's budget of strand points.
        let budget = self.renderer.strand_budget() as u64 * 33;
        let drawable = groom.drawable(width, budget);
        let roots: Vec<Vec3> = groom.strands().map(|s| s[0]).collect();
        self.renderer
            .set_groom(gpu, &drawable, &roots, shading, true);
        self.groom = Some((load, groom.bounds()));
        Ok(())
    }

    fn groom_load(&self) -> Option<u32> {
        self.groom.as_ref().map(|(load, _)| *load)
    }

    fn groom_bounds(&self) -> Option<((Vec3, Vec3), bool)> {
        self.groom.map(|(_, bounds)| (bounds, true))
    }

    /// The fallback bakes shading into its strands: they are built again.
    fn restyle_groom(&mut self, gpu: &GpuContext, groom: &Groom, shading: &Shading, width: f32) {
        if let Some(load) = self.groom_load() {
            // Infallible here (the fallback's `set_groom` always is).
            let _ = self.set_groom(gpu, load, groom, shading, width);
        }
    }

    fn drop_groom(&mut self) {
        self.groom = None;
    }

    fn resize(&mut self, gpu: &GpuContext, width: u32, height: u32) -> Option<&wgpu::TextureView> {
        if self
            .targets
            .as_ref()
            .is_some_and(|t| t.width == width && t.height == height)
        {
            return None;
        }
        let targets = self.renderer.targets(gpu, width, height);
        Some(&self.targets.insert(targets).output_view)
    }

    /// Nothing to ready: the fallback's strands are built when set.
    fn prepare(
        &mut self,
        _: &GpuContext,
        _: &RenderSettings,
        _: &FrameOptions,
    ) -> Result<(), GpuError> {
        Ok(())
    }

    fn draw(
        &mut self,
        gpu: &GpuContext,
        encoder: &mut wgpu::CommandEncoder,
        settings: &RenderSettings,
    ) -> bool {
        let Some(targets) = &self.targets else {
            return false;
        };
        if self.groom.is_none() && self.scene.is_none() {
            return false;
        }
        self.renderer.encode(gpu, encoder, settings, targets);
        true
    }

    fn stats(&self) -> Counts {
        let stats = self.renderer.stats;
        Counts {
            strands: stats.strands,
            vertices: stats.vertices as u64,
            characters: stats.characters,
            draws: 1,
        }
    }

    fn stats_json(&self, time: f32, groom: Option<&str>) -> serde_json::Value {
        let stats = self.renderer.stats;
        if self.groom.is_some() {
            return groom_json(stats.strands, stats.vertices as u64, groom, time, true);
        }
        serde_json::json!({
            "characters": self.scene.as_ref().map_or(0, |s| s.characters.len()),
            "strands": stats.strands,
            "vertices": stats.vertices,
            "strands_per_character": stats.strands_per_character,
            "draws_per_pass": 1,
            "time": 0.0,
            "fallback": true,
        })
    }
}
