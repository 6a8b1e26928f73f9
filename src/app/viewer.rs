//! The eframe app of the web viewer: the overlay, camera input, and the
//! scene drawn by the CLI's renderer into a texture shown in the central
//! panel. The scene (one character or a crowd) is rebuilt when the look or
//! the scene's make-up changes; a frame is planned, generated and drawn
//! whenever the camera, the size or the look changes, and every frame while
//! the animation plays.

use super::downloads::{hair_mesh_file, DownloadKind, StrandJob};
use super::state::{Loaded, ViewerState};
use super::ui::{overlay, Stats};
use crate::camera::OrbitCamera;
use crate::gpu::frame::scene_camera;
use crate::gpu::groom::{groom_camera, groom_scene_bounds};
use crate::gpu::renderer::fallback::{FallbackRenderer, FallbackTargets, FALLBACK_STRAND_BUDGET};
use crate::gpu::renderer::FrameTargets;
use crate::gpu::{
    FrameOptions, GpuContext, GpuGenerator, GroomRenderer, RenderSettings, Renderer, SceneRenderer,
    StrandMode,
};
use crate::lod::LodSettings;
use crate::scene::{Motion, Scene};
use crate::web;
use glam::Vec3;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

/// The hair is drawn into a plain (non-sRGB) texture with the shaders
/// encoding sRGB themselves, because egui treats the texels of the textures
/// it shows as gamma-encoded values.
const WEB_COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// What a scene was built from: a change rebuilds it.
#[derive(Clone, Debug, PartialEq)]
struct SceneKey {
    look: crate::preset::Preset,
    crowd: Option<u32>,
    explicit: bool,
    /// The load that brought a hair mesh from a file (0: built in).
    mesh_load: u32,
}

/// Strands generated per frame for a download: about a frame's worth of
/// the CPU reference in wasm, so that the page stays responsive.
const DOWNLOAD_STRANDS_PER_FRAME: u32 = 4000;

/// How a viewer draws: with the WebGPU renderer (generation on the GPU,
/// shadows, LOD, motion), or, where the browser has no WebGPU, with the
/// WebGL2 fallback (strands from the CPU reference, drawn from vertex
/// buffers: [`crate::gpu::renderer::fallback`]).
enum Backend {
    WebGpu(Box<WebGpuBackend>),
    Fallback(Box<FallbackBackend>),
}

struct WebGpuBackend {
    generator: GpuGenerator,
    renderer: Renderer,
    frame: Option<SceneRenderer>,
    /// The groom shown instead of the look, with the load that brought it.
    groom: Option<(u32, GroomRenderer)>,
    targets: Option<FrameTargets>,
}

struct FallbackBackend {
    renderer: FallbackRenderer,
    targets: Option<FallbackTargets>,
    /// The scene drawn (for its camera and bounds).
    scene: Option<Scene>,
    /// The groom shown instead of the look: its load and its bounds.
    groom: Option<(u32, (Vec3, Vec3))>,
}

pub struct Viewer {
    /// Where this viewer is on the page (its canvas, its look's home).
    page: std::rc::Rc<web::Page>,
    state: ViewerState,
    render_state: eframe::egui_wgpu::RenderState,
    gpu: GpuContext,
    backend: Backend,
    scene_key: Option<SceneKey>,
    download: Option<StrandJob>,
    texture: Option<egui::TextureId>,
    /// Set when the scene must be rebuilt / the frame redrawn.
    dirty_scene: bool,
    dirty_frame: bool,
    /// Seconds of animation played, and the clock of the last frame.
    time: f32,
    last_ms: Option<f64>,
    last_hash: String,
    last_notice: Option<String>,
    last_settings: Option<RenderSettings>,
    /// Milliseconds from submitting the last frame to the GPU finishing it (f64 bits).
    gpu_ms: Arc<AtomicU64>,
    ready: bool,
    /// Set when the GPU has finished the first frame: the next frame says
    /// `ready` to the page (the GPU's callback may run on no thread of ours).
    first_frame_done: Arc<std::sync::atomic::AtomicBool>,
}

impl Viewer {
    pub(crate) fn new(
        cc: &eframe::CreationContext<'_>,
        page: std::rc::Rc<web::Page>,
    ) -> Result<Self, String> {
        let render_state = cc
            .wgpu_render_state
            .clone()
            .ok_or("this browser gave no WebGPU device")?;
        page.set_egui_context(&cc.egui_ctx);
        let adapter_info = render_state.adapter.get_info();
        let fallback = adapter_info.backend == wgpu::Backend::Gl;
        let gpu = GpuContext {
            device: render_state.device.clone(),
            queue: render_state.queue.clone(),
            adapter_info,
            limits: render_state.device.limits(),
            // WebGPU guarantees 4x MSAA for rgba8unorm-srgb and depth32float;
            // the fallback draws without.
            msaa_samples: if fallback { 1 } else { 4 },
        };
        let backend = if fallback {
            Backend::Fallback(Box::new(FallbackBackend {
                renderer: FallbackRenderer::new(&gpu, WEB_COLOR_FORMAT),
                targets: None,
                scene: None,
                groom: None,
            }))
        } else {
            Backend::WebGpu(Box::new(WebGpuBackend {
                generator: GpuGenerator::new(&gpu),
                renderer: Renderer::new(&gpu, WEB_COLOR_FORMAT),
                frame: None,
                groom: None,
                targets: None,
            }))
        };
        let mut state = ViewerState::startup(&page.startup_hash(), page.stored_look());
        if let Some(notice) = page.take_recovery_notice() {
            state.notice = Some(notice);
        }
        page.look_changed(&state.hash(), &state.base, &state.preset_json(), true);
        Ok(Viewer {
            page,
            state,
            render_state,
            gpu,
            backend,
            scene_key: None,
            download: None,
            texture: None,
            dirty_scene: true,
            dirty_frame: true,
            time: 0.0,
            last_ms: None,
            last_hash: String::new(),
            last_notice: Some(String::new()),
            last_settings: None,
            gpu_ms: Arc::new(AtomicU64::new(0)),
            ready: false,
            first_frame_done: Arc::default(),
        })
    }

    /// Rebuilds the scene when what it is made of changed; on failure the
    /// previous scene stays and the notice says why.
    fn rebuild_scene(&mut self) {
        let custom = self.state.custom_name() == Some(self.state.preset.hair_mesh.as_str());
        let key = SceneKey {
            look: self.state.preset.clone(),
            crowd: self.state.scene.crowd,
            explicit: self.state.scene.explicit,
            mesh_load: if custom { self.state.loads } else { 0 },
        };
        if self.scene_key.as_ref() == Some(&key) && self.has_scene() {
            return;
        }
        let scene = self.state.hair_mesh().and_then(|mesh| match key.crowd {
            None => Ok(Scene::single_with(&key.look, mesh)),
            Some(n) => Scene::crowd_with(n, &key.look, mesh),
        });
        let mode = if key.explicit {
            StrandMode::Explicit
        } else {
            StrandMode::OnTheFly
        };
        let built = scene.and_then(|scene| match &mut self.backend {
            Backend::WebGpu(web) => {
                SceneRenderer::new(&self.gpu, &web.generator, &mut web.renderer, scene, mode)
                    .map(|frame| web.frame = Some(frame))
                    .map_err(|e| e.to_string())
            }
            Backend::Fallback(fallback) => {
                fallback.renderer.set_scene(&self.gpu, &scene);
                fallback.scene = Some(scene);
                Ok(())
            }
        });
        match built {
            Ok(()) => {
                self.scene_key = Some(key);
                self.dirty_frame = true;
            }
            Err(e) => self.state.notice = Some(e),
        }
    }

    /// Builds the renderer of the groom the state shows, once per load; on
    /// failure the groom is dropped and the notice says why.
    fn rebuild_groom(&mut self) {
        let Some(loaded) = &self.state.groom else {
            self.drop_groom();
            return;
        };
        let load = self.state.loads;
        let shading = &self.state.preset.shading;
        let width = self.state.preset.strands.width;
        let built = match &mut self.backend {
            Backend::WebGpu(web) => {
                if web.groom.as_ref().is_some_and(|(l, _)| *l == load) {
                    return;
                }
                GroomRenderer::new(
                    &self.gpu,
                    &web.generator,
                    &mut web.renderer,
                    &loaded.groom,
                    shading,
                    width,
                    true,
                )
                .map(|drawn| web.groom = Some((load, drawn)))
                .map_err(|e| e.to_string())
            }
            Backend::Fallback(fallback) => {
                if fallback.groom.as_ref().is_some_and(|(l, _)| *l == load) {
                    return;
                }
                // The fallback's budget of strand points.
                let budget = FALLBACK_STRAND_BUDGET as u64 * 33;
                let drawable = loaded.groom.drawable(width, budget);
                let roots: Vec<Vec3> = loaded.groom.strands().map(|s| s[0]).collect();
                fallback
                    .renderer
                    .set_groom(&self.gpu, &drawable, &roots, shading, true);
                fallback.groom = Some((load, loaded.groom.bounds()));
                Ok(())
            }
        };
        match built {
            Ok(()) => self.dirty_frame = true,
            Err(e) => {
                self.state.notice = Some(format!("{} not shown: {e}", loaded.name));
                self.state.groom = None;
                self.drop_groom();
            }
        }
    }

    /// Whether a scene of the look is built.
    fn has_scene(&self) -> bool {
        match &self.backend {
            Backend::WebGpu(web) => web.frame.is_some(),
            Backend::Fallback(fallback) => fallback.scene.is_some(),
        }
    }

    /// Whether a groom is drawn instead of the look.
    fn groom_drawn(&self) -> bool {
        match &self.backend {
            Backend::WebGpu(web) => web.groom.is_some(),
            Backend::Fallback(fallback) => fallback.groom.is_some(),
        }
    }

    fn drop_groom(&mut self) {
        match &mut self.backend {
            Backend::WebGpu(web) => web.groom = None,
            Backend::Fallback(fallback) => fallback.groom = None,
        }
    }

    /// Forgets the groom and the scene: the look's scene is built again
    /// (a groom replaced the heads and scalps it had set).
    fn drop_drawn(&mut self) {
        self.drop_groom();
        match &mut self.backend {
            Backend::WebGpu(web) => web.frame = None,
            Backend::Fallback(fallback) => fallback.scene = None,
        }
        self.dirty_scene = true;
    }

    /// Leaves the groom: the look's scene is rebuilt (the groom replaced
    /// the heads and scalps it had set).
    fn close_groom(&mut self) {
        self.state.close_groom();
        self.drop_drawn();
    }

    /// Fits the groom shown and draws the fitted look (see
    /// [`ViewerState::fit_groom`]); on failure the groom stays.
    fn fit_groom(&mut self) {
        if self.state.fit_groom().is_ok() {
            self.drop_drawn();
        }
    }

    /// Starts, or moves on, the download the user asked for.
    fn download(&mut self, kind: DownloadKind) {
        let mesh = match self.state.hair_mesh() {
            Ok(mesh) => mesh,
            Err(e) => {
                self.state.notice = Some(format!("no download: {e}"));
                return;
            }
        };
        match kind {
            DownloadKind::MeshObj | DownloadKind::MeshJson => {
                let mime = if kind == DownloadKind::MeshObj {
                    "model/obj"
                } else {
                    "application/json"
                };
                web::download_bytes(
                    &kind.file_name(&self.state.preset),
                    &hair_mesh_file(&mesh, kind),
                    mime,
                );
            }
            _ if self.download.is_none() => {
                self.download = Some(StrandJob::new(&self.state.preset, &mesh, kind));
            }
            _ => {}
        }
    }

    /// Generates the next slice of a strand download; offers the file when done.
    fn step_download(&mut self, ctx: &egui::Context) {
        let Some(job) = self.download.as_mut() else {
            return;
        };
        ctx.request_repaint();
        if let Some(done) = job.step(DOWNLOAD_STRANDS_PER_FRAME) {
            match done {
                Ok(bytes) => {
                    web::download_bytes(&job.file_name, &bytes, "application/octet-stream")
                }
                Err(e) => self.state.notice = Some(e),
            }
            self.download = None;
        }
    }

    /// Whether this viewer draws with the WebGL2 fallback.
    fn is_fallback(&self) -> bool {
        matches!(self.backend, Backend::Fallback(_))
    }

    /// Submits a recorded frame and, once the GPU has done it, stores its
    /// time and (for the first frame) says `ready` on the next frame.
    fn submit(&mut self, ctx: &egui::Context, encoder: wgpu::CommandEncoder, start: f64) {
        self.gpu.queue.submit([encoder.finish()]);
        let gpu_ms = self.gpu_ms.clone();
        let ctx = ctx.clone();
        let first_frame = !self.ready;
        let first_frame_done = self.first_frame_done.clone();
        self.gpu.queue.on_submitted_work_done(move || {
            gpu_ms.store((web::now_ms() - start).to_bits(), Ordering::Relaxed);
            if first_frame {
                first_frame_done.store(true, Ordering::Relaxed);
            }
            ctx.request_repaint();
        });
        self.ready = true;
        self.dirty_frame = false;
    }

    /// Draws the groom the state shows into the panel's texture.
    fn draw_groom(&mut self, ctx: &egui::Context, width: u32, height: u32) {
        let (bounds, head) = match &self.backend {
            Backend::WebGpu(web) => match &web.groom {
                Some((_, groom)) => (groom.bounds, groom.head),
                None => return,
            },
            Backend::Fallback(fallback) => match fallback.groom {
                Some((_, bounds)) => (bounds, true),
                None => return,
            },
        };
        let view = &self.state.view;
        let scene_bounds = groom_scene_bounds(bounds, head);
        let mut camera = groom_camera(bounds, head, view.yaw, view.pitch, view.zoom);
        camera.pan(view.pan, scene_bounds);
        let settings = RenderSettings {
            light: self.state.scene.light,
            ..RenderSettings::new(width, height, camera, scene_bounds)
        };
        if self.last_settings == Some(settings) && !self.dirty_frame {
            return;
        }
        let start = web::now_ms();
        let mut encoder = self.gpu.device.create_command_encoder(&Default::default());
        let (strands, vertices) = match &self.backend {
            Backend::WebGpu(web) => {
                let (Some((_, groom)), Some(targets)) = (&web.groom, &web.targets) else {
                    return;
                };
                let uniforms = web.renderer.frame_uniforms(&settings, true);
                groom.encode(
                    &self.gpu,
                    &web.renderer,
                    &mut encoder,
                    &uniforms,
                    targets,
                    true,
                );
                (groom.strands.strand_count, groom.strands.vertex_count)
            }
            Backend::Fallback(fallback) => {
                let Some(targets) = &fallback.targets else {
                    return;
                };
                fallback
                    .renderer
                    .encode(&self.gpu, &mut encoder, &settings, targets);
                let stats = fallback.renderer.stats;
                (stats.strands, stats.vertices as u64)
            }
        };
        self.submit(ctx, encoder, start);
        self.last_settings = Some(settings);
        self.page.set_stats_json(
            serde_json::json!({
                "characters": 1,
                "strands": strands,
                "vertices": vertices,
                "groom": self.state.groom.as_ref().map(|g| g.name.clone()),
                "time": self.time,
                "fallback": self.is_fallback(),
            })
            .to_string(),
        );
    }

    fn camera(&self, scene: &Scene) -> OrbitCamera {
        let view = &self.state.view;
        let mut camera = scene_camera(scene, view.yaw, view.pitch, view.zoom);
        camera.pan(view.pan, scene.bounds());
        camera
    }

    fn frame_options(&self) -> FrameOptions {
        let scene = &self.state.scene;
        FrameOptions {
            time: self.time,
            // Paused mid-motion keeps the pose; never played is at rest.
            motion: if scene.animate || self.time > 0.0 {
                Motion::DEFAULT
            } else {
                Motion::STILL
            },
            lod: scene.lod.then_some(LodSettings {
                pixels: scene.lod_pixels,
            }),
        }
    }

    /// Makes the targets `width` x `height` and shows them in egui.
    fn resize_targets(&mut self, width: u32, height: u32) {
        let view = match &mut self.backend {
            Backend::WebGpu(web) => {
                if web
                    .targets
                    .as_ref()
                    .is_some_and(|t| t.width == width && t.height == height)
                {
                    return;
                }
                let targets = FrameTargets::new(&self.gpu, &web.renderer, width, height);
                &web.targets.insert(targets).resolved_view
            }
            Backend::Fallback(fallback) => {
                if fallback
                    .targets
                    .as_ref()
                    .is_some_and(|t| t.width == width && t.height == height)
                {
                    return;
                }
                let targets = fallback.renderer.targets(&self.gpu, width, height);
                &fallback.targets.insert(targets).output_view
            }
        };
        let mut egui_renderer = self.render_state.renderer.write();
        match self.texture {
            Some(id) => egui_renderer.update_egui_texture_from_wgpu_texture(
                &self.gpu.device,
                view,
                wgpu::FilterMode::Linear,
                id,
            ),
            None => {
                self.texture = Some(egui_renderer.register_native_texture(
                    &self.gpu.device,
                    view,
                    wgpu::FilterMode::Linear,
                ))
            }
        }
        self.dirty_frame = true;
    }

    fn draw_hair(&mut self, ui: &mut egui::Ui, rect: egui::Rect) {
        let pixels_per_point = ui.ctx().pixels_per_point();
        let width = ((rect.width() * pixels_per_point).round() as u32).clamp(16, 4096);
        let height = ((rect.height() * pixels_per_point).round() as u32).clamp(16, 4096);
        self.resize_targets(width, height);
        let ctx = ui.ctx().clone();
        if self.groom_drawn() {
            self.draw_groom(&ctx, width, height);
            self.paint(ui, rect);
            return;
        }
        let scene = match &self.backend {
            Backend::WebGpu(web) => web.frame.as_ref().map(|f| &f.scene),
            Backend::Fallback(fallback) => fallback.scene.as_ref(),
        };
        let Some(scene) = scene else {
            return;
        };
        let settings = RenderSettings {
            light: self.state.scene.light,
            ..RenderSettings::new(width, height, self.camera(scene), scene.bounds())
        };
        if self.last_settings != Some(settings) {
            self.dirty_frame = true;
        }
        // The fallback draws the scene at rest: it has no motion.
        if self.state.scene.animate && !self.is_fallback() {
            let now = web::now_ms();
            let step = self
                .last_ms
                .map_or(0.0, |last| ((now - last) / 1000.0) as f32);
            // A hidden tab or a slow frame does not jump the motion.
            self.time += step.clamp(0.0, 0.1);
            self.last_ms = Some(now);
            self.dirty_frame = true;
            ui.ctx().request_repaint();
        } else {
            self.last_ms = None;
        }
        if self.dirty_frame {
            let options = self.frame_options();
            let start = web::now_ms();
            let mut encoder = self.gpu.device.create_command_encoder(&Default::default());
            let stats = match &mut self.backend {
                Backend::WebGpu(web) => {
                    let (Some(frame), Some(targets)) = (web.frame.as_mut(), web.targets.as_ref())
                    else {
                        return;
                    };
                    if let Err(e) = frame.prepare(
                        &self.gpu,
                        &web.generator,
                        &mut web.renderer,
                        &settings,
                        &options,
                    ) {
                        self.state.notice = Some(e.to_string());
                        self.state.scene.animate = false;
                        self.dirty_frame = false;
                        return;
                    }
                    let uniforms = web.renderer.frame_uniforms(&settings, true);
                    frame.encode(
                        &self.gpu,
                        &web.generator,
                        &web.renderer,
                        &mut encoder,
                        &uniforms,
                        targets,
                        true,
                        None,
                    );
                    let stats = frame.stats;
                    serde_json::json!({
                        "characters": frame.scene.characters.len(),
                        "strands": stats.strands,
                        "vertices": stats.vertices,
                        "draws_per_pass": stats.hair_draws_per_pass,
                        "hair_draws": stats.hair_draws,
                        "head_draws": stats.head_draws,
                        "dispatches": stats.dispatches,
                        "time": self.time,
                        "fallback": false,
                    })
                }
                Backend::Fallback(fallback) => {
                    let (Some(scene), Some(targets)) = (&fallback.scene, &fallback.targets) else {
                        return;
                    };
                    fallback
                        .renderer
                        .encode(&self.gpu, &mut encoder, &settings, targets);
                    let stats = fallback.renderer.stats;
                    serde_json::json!({
                        "characters": scene.characters.len(),
                        "strands": stats.strands,
                        "vertices": stats.vertices,
                        "strands_per_character": stats.strands_per_character,
                        "draws_per_pass": 1,
                        "time": 0.0,
                        "fallback": true,
                    })
                }
            };
            self.submit(&ctx, encoder, start);
            self.last_settings = Some(settings);
            self.page.set_stats_json(stats.to_string());
        }
        self.paint(ui, rect);
    }

    /// Shows the drawn texture in `rect`.
    fn paint(&self, ui: &mut egui::Ui, rect: egui::Rect) {
        if let Some(texture) = self.texture {
            ui.painter().image(
                texture,
                rect,
                egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0)),
                egui::Color32::WHITE,
            );
        }
    }

    fn handle_camera_input(&mut self, ui: &egui::Ui, response: &egui::Response) {
        let view = &mut self.state.view;
        let delta = response.drag_delta();
        let panning = response.dragged_by(egui::PointerButton::Secondary)
            || response.dragged_by(egui::PointerButton::Middle)
            || ui.input(|i| i.modifiers.shift);
        if response.dragged() && delta != egui::Vec2::ZERO {
            if panning {
                view.pan_by(delta.x, delta.y, response.rect.height());
            } else {
                view.orbit(delta.x, delta.y);
            }
        }
        if response.hovered() || response.dragged() {
            let (scroll, pinch) = ui.input(|i| (i.smooth_scroll_delta.y, i.zoom_delta()));
            view.zoom_by(pinch * (scroll * 0.002).exp());
        }
    }
}

impl eframe::App for Viewer {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        if self.first_frame_done.swap(false, Ordering::Relaxed) {
            self.page.set_state("ready", "");
        }
        for (name, bytes) in self.page.take_loaded_files() {
            match self.state.load_file(&name, &bytes) {
                Ok(Loaded::Groom) => self.rebuild_groom(),
                Ok(Loaded::Preset | Loaded::HairMesh) => self.drop_drawn(),
                Err(_) => {}
            }
        }
        if self.page.take_fit_request() {
            self.fit_groom();
        }
        for name in self.page.take_requested_downloads() {
            match DownloadKind::from_name(&name) {
                Some(kind) if self.state.groom.is_none() => self.download(kind),
                Some(_) => {
                    self.state.notice =
                        Some("no download while a groom is shown: go back to the look".into())
                }
                None => self.state.notice = Some(format!("unknown download {name:?}")),
            }
        }
        self.step_download(&ctx);
        let (strands, vertices, characters, draws) = match &self.backend {
            Backend::WebGpu(web) => match (&web.groom, &web.frame) {
                (Some((_, groom)), _) => {
                    (groom.strands.strand_count, groom.strands.vertex_count, 1, 1)
                }
                (None, Some(frame)) => (
                    frame.stats.strands,
                    frame.stats.vertices,
                    frame.scene.characters.len() as u32,
                    frame.stats.hair_draws_per_pass,
                ),
                (None, None) => (0, 0, 0, 0),
            },
            Backend::Fallback(fallback) => {
                let stats = fallback.renderer.stats;
                (stats.strands, stats.vertices as u64, stats.characters, 1)
            }
        };
        let stats = Stats {
            frame_ms: f64::from_bits(self.gpu_ms.load(Ordering::Relaxed)) as f32,
            strands,
            vertices,
            characters,
            draws,
            adapter: self.gpu.adapter_info.name.clone(),
            download_progress: self.download.as_ref().map(StrandJob::progress),
            fallback: self.is_fallback(),
        };
        egui::CentralPanel::default()
            .frame(egui::Frame::NONE)
            .show(ui, |ui| {
                let rect = ui.max_rect();
                let response = ui.allocate_rect(rect, egui::Sense::click_and_drag());
                self.handle_camera_input(ui, &response);
                if self.dirty_scene {
                    self.dirty_scene = false;
                    self.rebuild_scene();
                }
                self.draw_hair(ui, rect);
                if self.state.embed {
                    let link = format!(
                        "{}#{}",
                        self.page.viewer_url(),
                        super::url::encode_page(
                            &self.state.preset,
                            &self.state.base,
                            false,
                            &self.state.scene
                        )
                    );
                    egui::Area::new(egui::Id::unique("hairmesh-open"))
                        .anchor(egui::Align2::RIGHT_BOTTOM, [-8.0, -8.0])
                        .show(&ctx, |ui| {
                            ui.hyperlink_to("open in viewer ↗", link)
                                .on_hover_text("Open this look in the full viewer.");
                        });
                }
            });
        if !self.state.embed {
            let actions = overlay(&ctx, &mut self.state, &stats);
            if actions.look_changed && self.groom_drawn() {
                // A groom takes the look's shading, live; its strands stay.
                match &mut self.backend {
                    Backend::WebGpu(web) => {
                        if let Some((_, groom)) = &web.groom {
                            groom.set_shading(
                                &self.gpu,
                                &mut web.renderer,
                                &self.state.preset.shading,
                            );
                        }
                    }
                    Backend::Fallback(fallback) => {
                        fallback.groom = None;
                        self.rebuild_groom();
                    }
                }
                self.dirty_frame = true;
            } else if actions.look_changed || actions.scene_changed {
                self.dirty_scene = true;
            }
            if actions.close_groom {
                self.close_groom();
            }
            if actions.fit_groom {
                self.fit_groom();
            }
            if let Some(kind) = actions.download {
                self.download(kind);
            }
            if actions.view_changed {
                self.dirty_frame = true;
            }
            if actions.save {
                web::download("hairmesh-look.json", &self.state.preset_json());
            }
            if actions.load {
                web::pick_file();
            }
            if actions.copy_link {
                self.page.copy_link(&self.state.hash());
            }
        }
        if self.state.notice != self.last_notice {
            self.page.set_notice(self.state.notice.as_deref());
            self.last_notice = self.state.notice.clone();
        }
        let hash = self.state.hash();
        if hash != self.last_hash {
            let json = self.state.preset_json();
            let first = self.last_hash.is_empty();
            self.page
                .look_changed(&hash, &self.state.base, &json, first);
            self.last_hash = hash;
        }
    }
}
