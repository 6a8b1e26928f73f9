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
use crate::gpu::renderer::FrameTargets;
use crate::gpu::{
    FrameOptions, GpuContext, GpuGenerator, GroomRenderer, RenderSettings, Renderer, SceneRenderer,
    StrandMode,
};
use crate::lod::LodSettings;
use crate::scene::{Motion, Scene};
use crate::web;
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

pub struct Viewer {
    /// Where this viewer is on the page (its canvas, its look's home).
    page: std::rc::Rc<web::Page>,
    state: ViewerState,
    render_state: eframe::egui_wgpu::RenderState,
    gpu: GpuContext,
    generator: GpuGenerator,
    renderer: Renderer,
    frame: Option<SceneRenderer>,
    scene_key: Option<SceneKey>,
    /// The groom shown instead of the look, with the load that brought it.
    groom: Option<(u32, GroomRenderer)>,
    download: Option<StrandJob>,
    targets: Option<FrameTargets>,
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
        let gpu = GpuContext {
            device: render_state.device.clone(),
            queue: render_state.queue.clone(),
            adapter_info: render_state.adapter.get_info(),
            limits: render_state.device.limits(),
            // WebGPU guarantees 4x MSAA for rgba8unorm-srgb and depth32float.
            msaa_samples: 4,
        };
        let generator = GpuGenerator::new(&gpu);
        let renderer = Renderer::new(&gpu, WEB_COLOR_FORMAT);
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
            generator,
            renderer,
            frame: None,
            scene_key: None,
            groom: None,
            download: None,
            targets: None,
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
        if self.scene_key.as_ref() == Some(&key) && self.frame.is_some() {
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
        let built = scene.and_then(|scene| {
            SceneRenderer::new(&self.gpu, &self.generator, &mut self.renderer, scene, mode)
                .map_err(|e| e.to_string())
        });
        match built {
            Ok(frame) => {
                self.frame = Some(frame);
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
            self.groom = None;
            return;
        };
        if self
            .groom
            .as_ref()
            .is_some_and(|(load, _)| *load == self.state.loads)
        {
            return;
        }
        match GroomRenderer::new(
            &self.gpu,
            &self.generator,
            &mut self.renderer,
            &loaded.groom,
            &self.state.preset.shading,
            self.state.preset.strands.width,
            true,
        ) {
            Ok(drawn) => {
                self.groom = Some((self.state.loads, drawn));
                self.dirty_frame = true;
            }
            Err(e) => {
                self.state.notice = Some(format!("{} not shown: {e}", loaded.name));
                self.state.groom = None;
                self.groom = None;
            }
        }
    }

    /// Leaves the groom: the look's scene is rebuilt (the groom replaced
    /// the heads and scalps it had set).
    fn close_groom(&mut self) {
        self.state.close_groom();
        self.groom = None;
        self.frame = None;
        self.dirty_scene = true;
    }

    /// Fits the groom shown and draws the fitted look (see
    /// [`ViewerState::fit_groom`]); on failure the groom stays.
    fn fit_groom(&mut self) {
        if self.state.fit_groom().is_ok() {
            self.groom = None;
            self.frame = None;
            self.dirty_scene = true;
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

    /// Draws the groom the state shows into the panel's texture.
    fn draw_groom(&mut self, width: u32, height: u32) {
        let Some((_, groom)) = self.groom.as_ref() else {
            return;
        };
        let view = &self.state.view;
        let mut camera = groom.camera(view.yaw, view.pitch, view.zoom);
        camera.pan(view.pan, groom.scene_bounds());
        let settings = RenderSettings {
            light: self.state.scene.light,
            ..RenderSettings::new(width, height, camera, groom.scene_bounds())
        };
        if self.last_settings == Some(settings) && !self.dirty_frame {
            return;
        }
        let Some(targets) = self.targets.as_ref() else {
            return;
        };
        let start = web::now_ms();
        let uniforms = self.renderer.frame_uniforms(&settings, true);
        let mut encoder = self.gpu.device.create_command_encoder(&Default::default());
        groom.encode(
            &self.gpu,
            &self.renderer,
            &mut encoder,
            &uniforms,
            targets,
            true,
        );
        self.gpu.queue.submit([encoder.finish()]);
        let gpu_ms = self.gpu_ms.clone();
        self.gpu.queue.on_submitted_work_done(move || {
            gpu_ms.store((web::now_ms() - start).to_bits(), Ordering::Relaxed);
        });
        self.dirty_frame = false;
        self.last_settings = Some(settings);
        self.page.set_stats_json(
            serde_json::json!({
                "characters": 1,
                "strands": groom.strands.strand_count,
                "vertices": groom.strands.vertex_count,
                "groom": self.state.groom.as_ref().map(|g| g.name.clone()),
                "time": self.time,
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

    fn draw_hair(&mut self, ui: &mut egui::Ui, rect: egui::Rect) {
        let pixels_per_point = ui.ctx().pixels_per_point();
        let width = ((rect.width() * pixels_per_point).round() as u32).clamp(16, 4096);
        let height = ((rect.height() * pixels_per_point).round() as u32).clamp(16, 4096);
        if self
            .targets
            .as_ref()
            .is_none_or(|t| t.width != width || t.height != height)
        {
            let targets = FrameTargets::new(&self.gpu, &self.renderer, width, height);
            let mut egui_renderer = self.render_state.renderer.write();
            match self.texture {
                Some(id) => egui_renderer.update_egui_texture_from_wgpu_texture(
                    &self.gpu.device,
                    &targets.resolved_view,
                    wgpu::FilterMode::Linear,
                    id,
                ),
                None => {
                    self.texture = Some(egui_renderer.register_native_texture(
                        &self.gpu.device,
                        &targets.resolved_view,
                        wgpu::FilterMode::Linear,
                    ))
                }
            }
            self.targets = Some(targets);
            self.dirty_frame = true;
        }
        if self.groom.is_some() {
            self.draw_groom(width, height);
            self.paint(ui, rect);
            return;
        }
        let Some(scene) = self.frame.as_ref().map(|f| &f.scene) else {
            return;
        };
        let settings = RenderSettings {
            light: self.state.scene.light,
            ..RenderSettings::new(width, height, self.camera(scene), scene.bounds())
        };
        if self.last_settings != Some(settings) {
            self.dirty_frame = true;
        }
        if self.state.scene.animate {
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
            let (Some(frame), Some(targets)) = (self.frame.as_mut(), self.targets.as_ref()) else {
                return;
            };
            let start = web::now_ms();
            if let Err(e) = frame.prepare(
                &self.gpu,
                &self.generator,
                &mut self.renderer,
                &settings,
                &options,
            ) {
                self.state.notice = Some(e.to_string());
                self.state.scene.animate = false;
                self.dirty_frame = false;
                return;
            }
            let uniforms = self.renderer.frame_uniforms(&settings, true);
            let mut encoder = self.gpu.device.create_command_encoder(&Default::default());
            frame.encode(
                &self.gpu,
                &self.generator,
                &self.renderer,
                &mut encoder,
                &uniforms,
                targets,
                true,
                None,
            );
            self.gpu.queue.submit([encoder.finish()]);
            let gpu_ms = self.gpu_ms.clone();
            let ctx = ui.ctx().clone();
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
            self.last_settings = Some(settings);
            let stats = frame.stats;
            self.page.set_stats_json(
                serde_json::json!({
                    "characters": frame.scene.characters.len(),
                    "strands": stats.strands,
                    "vertices": stats.vertices,
                    "draws_per_pass": stats.hair_draws_per_pass,
                    "hair_draws": stats.hair_draws,
                    "head_draws": stats.head_draws,
                    "dispatches": stats.dispatches,
                    "time": self.time,
                })
                .to_string(),
            );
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
                Ok(Loaded::Preset | Loaded::HairMesh) => {
                    self.groom = None;
                    self.frame = None;
                    self.dirty_scene = true;
                }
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
        let mut drawn = self.frame.as_ref().map(|f| f.stats).unwrap_or_default();
        let mut characters = self
            .frame
            .as_ref()
            .map_or(0, |f| f.scene.characters.len() as u32);
        if let Some((_, groom)) = &self.groom {
            drawn.strands = groom.strands.strand_count;
            drawn.vertices = groom.strands.vertex_count;
            drawn.hair_draws_per_pass = 1;
            characters = 1;
        }
        let stats = Stats {
            frame_ms: f64::from_bits(self.gpu_ms.load(Ordering::Relaxed)) as f32,
            strands: drawn.strands,
            vertices: drawn.vertices,
            characters,
            draws: drawn.hair_draws_per_pass,
            adapter: self.gpu.adapter_info.name.clone(),
            download_progress: self.download.as_ref().map(StrandJob::progress),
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
            if let Some((_, groom)) = self.groom.as_ref().filter(|_| actions.look_changed) {
                // A groom takes the look's shading, live; its strands stay.
                groom.set_shading(&self.gpu, &mut self.renderer, &self.state.preset.shading);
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
