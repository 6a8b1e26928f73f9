//! The eframe app of the web viewer: the overlay, camera input, and the
//! scene drawn by the CLI's renderer into a texture shown in the central
//! panel. The scene (one character or a crowd) is rebuilt when the look or
//! the scene's make-up changes; a frame is planned, generated and drawn
//! whenever the camera, the size or the look changes, and every frame while
//! the animation plays. How a frame is drawn (WebGPU or the WebGL2
//! fallback) is the [`Backend`]'s business; where the viewer sits on the
//! page is its [`Page`]'s.

use super::backend::{self, Backend};
use super::page::{self, Page};
use crate::app::detail::{Detail, DetailControl};
use crate::app::downloads::{hair_mesh_file, DownloadKind, StrandJob};
use crate::app::state::{Loaded, ViewerState};
use crate::app::ui::{overlay, Actions, Framing, Stats};
use crate::app::url::encode_page;
use crate::dynamics::scene::{SceneDynamics, STEP_S};
use crate::gpu::frame::scene_camera;
use crate::gpu::groom::{groom_camera, groom_scene_bounds};
use crate::gpu::simulation::{GpuSimulation, SimulationKernel};
use crate::gpu::{FrameOptions, GpuContext, RenderSettings, StrandMode};
use crate::lod::LodSettings;
use crate::scene::{Motion, Scene};
use std::rc::Rc;
use std::sync::atomic::{AtomicBool, AtomicU32, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

/// Why a viewer did not start (the page shows it as the error).
#[derive(Debug, thiserror::Error)]
pub(crate) enum StartError {
    #[error("this browser gave no WebGPU device")]
    NoDevice,
}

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

/// Milliseconds of a frame the dynamics may take (or half the last
/// frame's GPU time, when more): a crowd whose steps do not fit plays
/// slower, evenly (see `crate::dynamics::scene`).
const SIMULATION_BUDGET_MS: f64 = 12.0;
/// How much of a held head's pull is left after each frame once the drag
/// ends: the head eases back to its motion in a few tenths of a second.
const HOLD_RELEASE_PER_FRAME: f32 = 0.85;
/// Most 60 Hz steps the compute shader takes in one frame (a frame of
/// 1/15 s or longer plays its motion slower rather than queue more).
const GPU_STEPS_PER_FRAME: u32 = 4;

/// The dynamics stepped by the compute shader (`gpu::simulation`): each
/// frame queues its steps (one dispatch a step for the whole crowd) and
/// asks for the particles back without waiting; the frame that finds them
/// arrived draws them (a frame or two behind the steps, with the heads as
/// of the same step). They come back because the rest of a frame's CPU
/// side (each layer's styling frames, LOD's bundle extents) is computed
/// from them.
struct GpuDynamics {
    engine: GpuSimulation,
    /// The particles on their way back, and each character's steps then.
    reading: Option<(crate::gpu::simulation::ReadBack, Vec<u64>)>,
}

pub(crate) struct Viewer {
    /// Where this viewer is on the page (its canvas, its look's home).
    page: Rc<Page>,
    state: ViewerState,
    render_state: eframe::egui_wgpu::RenderState,
    gpu: GpuContext,
    backend: Box<dyn Backend>,
    scene_key: Option<SceneKey>,
    download: Option<StrandJob>,
    texture: Option<egui::TextureId>,
    /// Set when the scene must be rebuilt / the frame redrawn.
    dirty_scene: bool,
    dirty_frame: bool,
    /// Seconds of animation played, and the clock of the last frame.
    time: f32,
    /// The hair in motion while the look's dynamics play, with the scene
    /// build it simulates (see [`Viewer::step_dynamics`]).
    dynamics: Option<(u32, SceneDynamics)>,
    /// The compute shader's engine for them, where the adapter runs
    /// compute shaders (the WebGPU path); else the CPU steps them.
    gpu_dynamics: Option<GpuDynamics>,
    /// The compute shader of the dynamics, compiled once for the device.
    simulation_kernel: Option<SimulationKernel>,
    /// Scenes built so far: a new one restarts the dynamics.
    scene_builds: u32,
    /// Milliseconds the last frame's simulation took, and the running
    /// cost of one character's step (for the frame's step budget).
    simulation_ms: f64,
    step_cost_ms: f64,
    simulation_slowed: bool,
    /// How a modifier-drag holds the heads turned (yaw and pitch about the
    /// neck, degrees), and whether one is on.
    hold: glam::Vec2,
    holding: bool,
    /// A shake asked for before the dynamics started (the press of
    /// *shake* also starts play).
    shake_pending: bool,
    last_ms: Option<f64>,
    last_hash: String,
    last_notice: Option<String>,
    last_settings: Option<RenderSettings>,
    /// Milliseconds from submitting the last frame to the GPU finishing it (f64 bits).
    gpu_ms: Arc<AtomicU64>,
    ready: bool,
    /// Set when the GPU has finished the first frame: the next frame says
    /// `ready` to the page (the GPU's callback may run on no thread of ours).
    first_frame_done: Arc<AtomicBool>,
    /// Each frame's detail on a slow adapter (see [`crate::app::detail`]).
    detail: DetailControl,
    /// Frames submitted and not yet finished by the GPU, and the last one
    /// finished (its detail, vertices and milliseconds), for `detail`.
    in_flight: Arc<AtomicU32>,
    finished: Arc<Mutex<Option<FinishedFrame>>>,
    /// The settings of the last pass, drawn or not: a change is a change
    /// of view even while the frame waits for the GPU.
    seen_settings: Option<RenderSettings>,
    /// The page's stats of the last frame submitted (`frame_stats`), and
    /// of the last one the GPU finished (its `finished` member).
    stats_json: serde_json::Value,
    finished_json: serde_json::Value,
    /// The canvas and the part of it the overlay covered last pass.
    canvas: egui::Rect,
    covered: Option<egui::Rect>,
}

/// A frame the GPU finished.
#[derive(Clone, Copy, Debug)]
struct FinishedFrame {
    detail: Detail,
    strands: u32,
    vertices: u64,
    ms: f64,
}

impl Viewer {
    pub(crate) fn new(
        cc: &eframe::CreationContext<'_>,
        page: Rc<Page>,
    ) -> Result<Self, StartError> {
        let render_state = cc.wgpu_render_state.clone().ok_or(StartError::NoDevice)?;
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
        let backend = backend::for_context(&gpu, fallback);
        // The fallback draws its own budget: its frames do not adapt.
        let detail = DetailControl::new(gpu.is_software() && !fallback);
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
            dynamics: None,
            scene_builds: 0,
            simulation_ms: 0.0,
            gpu_dynamics: None,
            simulation_kernel: None,
            step_cost_ms: 1.0,
            simulation_slowed: false,
            hold: glam::Vec2::ZERO,
            holding: false,
            shake_pending: false,
            last_ms: None,
            last_hash: String::new(),
            last_notice: Some(String::new()),
            last_settings: None,
            gpu_ms: Arc::new(AtomicU64::new(0)),
            ready: false,
            first_frame_done: Arc::default(),
            detail,
            in_flight: Arc::default(),
            finished: Arc::default(),
            seen_settings: None,
            stats_json: serde_json::Value::Null,
            finished_json: serde_json::Value::Null,
            canvas: egui::Rect::NOTHING,
            covered: None,
        })
    }

    /// Something the frame shows changed: redraw, and (on a slow adapter)
    /// draw previews until the view rests.
    fn invalidate(&mut self) {
        self.dirty_frame = true;
        self.detail.changed(page::now_ms());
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
        if self.scene_key.as_ref() == Some(&key) && self.backend.scene().is_some() {
            return;
        }
        let scene = self
            .state
            .hair_mesh()
            .map_err(|e| e.to_string())
            .and_then(|mesh| match key.crowd {
                None => Ok(Scene::single_with(&key.look, mesh)),
                Some(n) => Scene::crowd_with(n, &key.look, mesh).map_err(|e| e.to_string()),
            });
        let mode = if key.explicit {
            StrandMode::Explicit
        } else {
            StrandMode::OnTheFly
        };
        let built = scene.and_then(|scene| {
            self.backend
                .set_scene(&self.gpu, scene, mode)
                .map_err(|e| e.to_string())
        });
        match built {
            Ok(()) => {
                self.scene_key = Some(key);
                self.scene_builds += 1;
                self.invalidate();
            }
            Err(e) => self.state.notice = Some(e),
        }
    }

    /// Builds the groom the state shows, once per load; on failure the
    /// groom is dropped and the notice says why.
    fn rebuild_groom(&mut self) {
        let Some(loaded) = &self.state.groom else {
            self.backend.drop_groom();
            return;
        };
        let load = self.state.loads;
        if self.backend.groom_load() == Some(load) {
            return;
        }
        let preset = &self.state.preset;
        let built = self.backend.set_groom(
            &self.gpu,
            load,
            &loaded.groom,
            &preset.shading,
            preset.strands.width,
        );
        match built {
            Ok(()) => self.invalidate(),
            Err(e) => {
                self.state.notice = Some(format!("{} not shown: {e}", loaded.name));
                self.state.groom = None;
                self.backend.drop_groom();
            }
        }
    }

    /// The look changed while a groom is shown: the groom takes the look's
    /// shading, live; its strands stay.
    fn restyle_groom(&mut self) {
        if let Some(loaded) = &self.state.groom {
            let preset = &self.state.preset;
            self.backend.restyle_groom(
                &self.gpu,
                &loaded.groom,
                &preset.shading,
                preset.strands.width,
            );
        } else {
            self.backend.drop_groom();
        }
        self.invalidate();
    }

    /// Forgets the groom and the scene: the look's scene is built again
    /// (a groom replaced the heads and scalps it had set).
    fn drop_drawn(&mut self) {
        self.backend.drop_groom();
        self.backend.drop_scene();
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
                page::download_bytes(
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
                    page::download_bytes(&job.file_name, &bytes, "application/octet-stream")
                }
                Err(e) => self.state.notice = Some(e.to_string()),
            }
            self.download = None;
        }
    }

    /// Submits a recorded frame of `detail` and, once the GPU has done it,
    /// stores its time (for the overlay and [`DetailControl`]) and, for the
    /// first frame, says `ready` on the next frame.
    fn submit(
        &mut self,
        ctx: &egui::Context,
        encoder: wgpu::CommandEncoder,
        start: f64,
        detail: Detail,
    ) {
        self.gpu.queue.submit([encoder.finish()]);
        self.detail.submitted(detail);
        let counts = self.backend.stats();
        let (strands, vertices) = (counts.strands, counts.vertices);
        let gpu_ms = self.gpu_ms.clone();
        let ctx = ctx.clone();
        let first_frame = !self.ready;
        let first_frame_done = self.first_frame_done.clone();
        let in_flight = self.in_flight.clone();
        let finished = self.finished.clone();
        in_flight.fetch_add(1, Ordering::Relaxed);
        self.gpu.queue.on_submitted_work_done(move || {
            let ms = page::now_ms() - start;
            gpu_ms.store(ms.to_bits(), Ordering::Relaxed);
            if let Ok(mut finished) = finished.lock() {
                *finished = Some(FinishedFrame {
                    detail,
                    strands,
                    vertices,
                    ms,
                });
            }
            in_flight.fetch_sub(1, Ordering::Relaxed);
            if first_frame {
                first_frame_done.store(true, Ordering::Relaxed);
            }
            ctx.request_repaint();
        });
        self.ready = true;
        self.dirty_frame = false;
    }

    /// Tells [`DetailControl`] what the GPU finished since the last pass.
    fn take_finished_frame(&mut self) {
        let finished = self.finished.lock().ok().and_then(|mut f| f.take());
        if let Some(frame) = finished {
            // The fallback draws its own budget whatever the detail: its
            // frames do not make it adaptive.
            if !self.backend.is_fallback() {
                self.detail.finished(frame.detail, frame.vertices, frame.ms);
            }
            // What the page can wait for: what is on screen, done.
            self.finished_json = serde_json::json!({
                "detail": frame.detail.name(),
                "strands": frame.strands,
                "vertices": frame.vertices,
                "ms": frame.ms,
            });
            if self.stats_json.is_object() {
                self.stats_json["finished"] = self.finished_json.clone();
                self.page.set_stats_json(self.stats_json.to_string());
            }
        }
    }

    fn camera(&self, scene: &Scene) -> crate::camera::OrbitCamera {
        let view = &self.state.view;
        let mut camera = scene_camera(scene, view.yaw, view.pitch, view.zoom);
        camera.pan(view.pan, scene.bounds());
        camera
    }

    /// Puts `camera`'s picture in the part of the canvas the overlay
    /// leaves free (an embedded viewer has no overlay).
    fn frame_beside_overlay(&self, camera: &mut crate::camera::OrbitCamera) {
        let covered = if self.state.embed { None } else { self.covered };
        let framing = Framing::beside(self.canvas, covered);
        camera.lens_shift[0] = framing.lens_shift_x;
        camera.distance *= framing.distance_scale;
    }

    /// How the groom shown, else the scene, is seen at `width` x `height`;
    /// `None` when nothing is built.
    fn render_settings(&self, width: u32, height: u32) -> Option<RenderSettings> {
        let (camera, bounds) = if let Some((bounds, head)) = self.backend.groom_bounds() {
            let view = &self.state.view;
            let scene_bounds = groom_scene_bounds(bounds, head);
            let mut camera = groom_camera(bounds, head, view.yaw, view.pitch, view.zoom);
            camera.pan(view.pan, scene_bounds);
            (camera, scene_bounds)
        } else {
            let scene = self.backend.scene()?;
            (self.camera(scene), scene.bounds())
        };
        let mut camera = camera;
        self.frame_beside_overlay(&mut camera);
        Some(RenderSettings {
            light: self.state.scene.light,
            lighting: self.state.scene.lighting,
            ..RenderSettings::new(width, height, camera, bounds)
        })
    }

    /// Whether play runs the dynamics: the look's are on, a generated
    /// scene drawn on the fly (a groom, the stored strands and the WebGL2
    /// fallback stand still or sway).
    fn dynamics_on(&self) -> bool {
        self.state.preset.dynamics.enabled
            && !self.state.scene.explicit
            && self.state.groom.is_none()
            && !self.backend.is_fallback()
    }

    /// Steps the dynamics up to the clock within the frame's budget and
    /// poses the scene from them; hands the scene back to the scripted
    /// motion when they are off. A new scene, motion or reset starts them
    /// from rest.
    fn step_dynamics(&mut self) {
        let on = self.dynamics_on() && (self.state.scene.animate || self.dynamics.is_some());
        let Some(scene) = self.backend.scene().filter(|_| on) else {
            if self.dynamics.take().is_some() {
                self.backend.set_poses(&self.gpu, None);
            }
            self.gpu_dynamics = None;
            return;
        };
        let motion = self.state.scene.motion;
        let current = self
            .dynamics
            .as_ref()
            .map(|(build, d)| (*build, d.motion()));
        if current != Some((self.scene_builds, motion)) {
            let dynamics = SceneDynamics::new(scene, motion);
            let kernel = self
                .simulation_kernel
                .get_or_insert_with(|| SimulationKernel::new(&self.gpu));
            self.gpu_dynamics = Some(GpuDynamics {
                engine: GpuSimulation::with_kernel(&self.gpu, kernel, dynamics.simulations()),
                reading: None,
            });
            self.dynamics = Some((self.scene_builds, dynamics));
            self.time = 0.0;
        }
        let Some((_, dynamics)) = &mut self.dynamics else {
            return;
        };
        if std::mem::take(&mut self.shake_pending) {
            dynamics.shake();
        }
        dynamics.hold(self.hold);
        if !self.holding {
            self.hold *= HOLD_RELEASE_PER_FRAME;
            if self.hold.length() < 0.05 {
                self.hold = glam::Vec2::ZERO;
            }
        }
        if let (true, Some(engine)) = (self.state.scene.animate, &mut self.gpu_dynamics) {
            let start = page::now_ms();
            step_on_gpu(&self.gpu, engine, dynamics, self.time);
            self.simulation_ms = page::now_ms() - start;
            self.simulation_slowed = dynamics.time() + STEP_S < self.time;
            self.time = self.time.min(dynamics.time() + STEP_S);
        } else if self.state.scene.animate {
            let start = page::now_ms();
            // A slow adapter's frames leave the CPU waiting: the dynamics
            // may take up to half a frame there.
            let frame_ms = f64::from_bits(self.gpu_ms.load(Ordering::Relaxed));
            let budget_ms = SIMULATION_BUDGET_MS.max(0.5 * frame_ms);
            let budget = (budget_ms / self.step_cost_ms).floor().max(1.0) as u64;
            let taken = dynamics.advance_to(self.time, budget);
            self.simulation_ms = page::now_ms() - start;
            if taken > 0 {
                let cost = self.simulation_ms / taken as f64;
                self.step_cost_ms = 0.8 * self.step_cost_ms + 0.2 * cost.max(0.01);
            }
            // The clock never runs ahead of the character furthest behind:
            // over budget, the motion slows down instead of jumping.
            self.simulation_slowed = dynamics.time() + STEP_S < self.time;
            self.time = self.time.min(dynamics.time() + STEP_S);
        }
        let poses = dynamics.poses();
        self.backend.set_poses(&self.gpu, Some(&poses));
    }

    /// Starts the motion again from rest.
    fn reset_motion(&mut self) {
        self.gpu_dynamics = None;
        if self.dynamics.take().is_some() {
            self.backend.set_poses(&self.gpu, None);
        }
        self.time = 0.0;
        self.invalidate();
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
        let Some(view) = self.backend.resize(&self.gpu, width, height) else {
            return;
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
        drop(egui_renderer);
        self.invalidate();
    }

    /// Plays the animation on by the time since the last frame (the scene
    /// of the WebGPU backend only: a groom stands still, and the fallback
    /// draws the scene at rest).
    fn advance_time(&mut self, ctx: &egui::Context) {
        if self.state.scene.animate && !self.backend.is_fallback() {
            let now = page::now_ms();
            let step = self
                .last_ms
                .map_or(0.0, |last| ((now - last) / 1000.0) as f32);
            // A hidden tab or a slow frame does not jump the motion.
            self.time += step.clamp(0.0, 0.1);
            self.last_ms = Some(now);
            self.invalidate();
            ctx.request_repaint();
        } else {
            self.last_ms = None;
        }
    }

    /// Draws the hair (the groom shown, else the scene) into the panel's
    /// texture when something changed, and shows it in `rect`.
    fn draw_hair(&mut self, ui: &mut egui::Ui, rect: egui::Rect) {
        let pixels_per_point = ui.ctx().pixels_per_point();
        let width = ((rect.width() * pixels_per_point).round() as u32).clamp(16, 4096);
        let height = ((rect.height() * pixels_per_point).round() as u32).clamp(16, 4096);
        self.resize_targets(width, height);
        let ctx = ui.ctx().clone();
        let groom_drawn = self.backend.groom_load().is_some();
        let Some(settings) = self.render_settings(width, height) else {
            return;
        };
        if self.seen_settings != Some(settings) {
            self.seen_settings = Some(settings);
            self.invalidate();
        } else if self.last_settings != Some(settings) {
            self.dirty_frame = true;
        }
        if !groom_drawn {
            self.advance_time(&ctx);
        }
        let busy = self.in_flight.load(Ordering::Relaxed) > 0;
        // The full frame once the view rests, the preview is done and no
        // other viewer of the page still waits for its first frame.
        match self.detail.full_frame_due_in(page::now_ms()) {
            Some(wait) if wait > 0.0 => {
                ctx.request_repaint_after(std::time::Duration::from_secs_f64(wait / 1000.0))
            }
            Some(_) if self.page.others_starting() => {
                ctx.request_repaint_after(std::time::Duration::from_millis(250))
            }
            Some(_) if !busy => self.dirty_frame = true,
            _ => {}
        }
        // On a slow adapter one frame at a time: the next one draws the
        // latest view when the GPU is done (its callback repaints).
        let wait_for_gpu = busy && self.detail.adaptive();
        if self.dirty_frame && !wait_for_gpu && !self.draw_frame(&ctx, settings) && !groom_drawn {
            return;
        }
        self.paint(ui, rect);
    }

    /// Prepares, records and submits a frame, and tells the page what it
    /// drew; false when it drew nothing (a failed frame stops the
    /// animation and the notice says why).
    fn draw_frame(&mut self, ctx: &egui::Context, settings: RenderSettings) -> bool {
        let options = self.frame_options();
        let start = page::now_ms();
        let detail = if self.backend.groom_load().is_some() {
            Detail::Full // a groom is drawn as it is
        } else if self.detail.adaptive() && self.page.others_starting() {
            Detail::Preview // see Page::others_starting
        } else {
            self.detail.next(start)
        };
        self.detail.share_device(page::viewers_started());
        self.backend.cap_vertices(self.detail.vertex_cap(detail));
        self.step_dynamics();
        let mut encoder = self.gpu.device.create_command_encoder(&Default::default());
        if let Err(e) = self.backend.prepare(&self.gpu, &settings, &options) {
            self.state.notice = Some(e.to_string());
            self.state.scene.animate = false;
            self.dirty_frame = false;
            return false;
        }
        if !self.backend.draw(&self.gpu, &mut encoder, &settings) {
            return false;
        }
        self.submit(ctx, encoder, start, detail);
        self.last_settings = Some(settings);
        let groom = self.state.groom.as_ref().map(|g| g.name.as_str());
        let mut stats = self.backend.stats_json(self.time, groom);
        stats["detail"] = self.detail.adaptive().then_some(detail.name()).into();
        stats["overlay"] = (self.covered)
            .filter(|_| !self.state.embed)
            .map(|r| [r.left(), r.top(), r.width(), r.height()])
            .into();
        stats["finished"] = self.finished_json.clone();
        stats["simulation"] = match &self.dynamics {
            Some((_, dynamics)) => serde_json::json!({
                "motion": dynamics.motion().name(),
                "time": dynamics.time(),
                "ms": self.simulation_ms,
                "slowed": self.simulation_slowed,
                "engine": if self.gpu_dynamics.is_some() { "gpu" } else { "cpu" },
            }),
            None => serde_json::Value::Null,
        };
        self.page.set_stats_json(stats.to_string());
        self.stats_json = stats;
        true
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

    /// Ctrl- (or ⌘-) drag turns the heads while the dynamics play (the
    /// hair follows, and the head eases back when let go); true when it
    /// did (the camera stays).
    fn handle_hold_input(&mut self, ui: &egui::Ui, response: &egui::Response) -> bool {
        let pulling = response.dragged() && ui.input(|i| i.modifiers.command);
        let playing = self.dynamics.is_some() && self.state.scene.animate;
        self.holding = pulling && playing;
        if !self.holding {
            return false;
        }
        // The head turns toward the pointer: across the canvas's height
        // is 120 degrees.
        let degrees_per_point = 120.0 / response.rect.height().max(1.0);
        let delta = response.drag_delta() * degrees_per_point;
        let limit = crate::dynamics::scene::MAX_HOLD_DEGREES;
        self.hold = (self.hold + glam::Vec2::new(delta.x, delta.y))
            .clamp(glam::Vec2::splat(-limit), glam::Vec2::splat(limit));
        true
    }

    fn handle_camera_input(&mut self, ui: &egui::Ui, response: &egui::Response) {
        if self.handle_hold_input(ui, response) {
            return;
        }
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

    /// What the page's script handed over since the last frame: files,
    /// a fit, downloads.
    fn take_page_requests(&mut self) {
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
    }

    /// The figures the overlay shows.
    fn overlay_stats(&self) -> Stats {
        let counts = self.backend.stats();
        Stats {
            frame_ms: f64::from_bits(self.gpu_ms.load(Ordering::Relaxed)) as f32,
            strands: counts.strands,
            vertices: counts.vertices,
            characters: counts.characters,
            draws: counts.draws,
            adapter: self.gpu.adapter_info.name.clone(),
            download_progress: self.download.as_ref().map(StrandJob::progress),
            fallback: self.backend.is_fallback(),
            detail: self.detail.drawn().filter(|_| self.detail.adaptive()),
            full_vertex_cap: self.detail.vertex_cap(Detail::Full),
            simulation_ms: self.dynamics.as_ref().map(|_| self.simulation_ms as f32),
            simulation_slowed: self.simulation_slowed,
        }
    }

    /// The central panel: camera input, the hair, and an embedded viewer's
    /// "open in viewer" link.
    fn central_panel(&mut self, ui: &mut egui::Ui) {
        let rect = ui.max_rect();
        let response = ui.allocate_rect(rect, egui::Sense::click_and_drag());
        self.handle_camera_input(ui, &response);
        if self.dirty_scene {
            self.dirty_scene = false;
            self.rebuild_scene();
        }
        self.draw_hair(ui, rect);
        if self.state.embed {
            let state = &self.state;
            let link = format!(
                "{}#{}",
                self.page.viewer_url(),
                encode_page(&state.preset, &state.base, false, &state.scene)
            );
            egui::Area::new(egui::Id::unique("hairmesh-open"))
                .anchor(egui::Align2::RIGHT_BOTTOM, [-8.0, -8.0])
                .show(ui.ctx(), |ui| {
                    ui.hyperlink_to("open in viewer ↗", link)
                        .on_hover_text("Open this look in the full viewer.");
                });
        }
    }

    /// Does what the overlay's user asked for this frame.
    fn apply(&mut self, actions: Actions) {
        if actions.look_changed && self.backend.groom_load().is_some() {
            self.restyle_groom();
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
        if actions.reset_motion {
            self.reset_motion();
        }
        if actions.shake {
            self.shake_pending = true;
            self.invalidate();
        }
        if actions.view_changed {
            self.invalidate();
        }
        if actions.save {
            page::download("hairmesh-look.json", &self.state.preset_json());
        }
        if actions.load {
            page::pick_file();
        }
        if actions.copy_link {
            self.page.copy_link(&self.state.hash());
        }
    }

    /// Tells the page of a new notice and a changed look.
    fn report_to_page(&mut self) {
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

impl eframe::App for Viewer {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        if self.first_frame_done.swap(false, Ordering::Relaxed) {
            self.page.set_state("ready", "");
        }
        self.take_finished_frame();
        self.take_page_requests();
        self.step_download(&ctx);
        let stats = self.overlay_stats();
        // The overlay first: the hair is framed beside it in this pass.
        if !self.state.embed {
            let shown = overlay(&ctx, &mut self.state, &stats);
            self.covered = shown.covers;
            self.apply(shown.actions);
        }
        self.canvas = ctx.content_rect();
        egui::CentralPanel::default()
            .frame(egui::Frame::NONE)
            .show(ui, |ui| self.central_panel(ui));
        self.report_to_page();
    }
}

/// One frame of the compute shader's dynamics: takes the particles that
/// have arrived, then (when none are on their way) queues the steps up to
/// `time`, at most [`GPU_STEPS_PER_FRAME`], and asks for the particles.
fn step_on_gpu(
    gpu: &GpuContext,
    engine: &mut GpuDynamics,
    dynamics: &mut SceneDynamics,
    time: f32,
) {
    if let Some((pending, steps)) = engine.reading.as_ref().filter(|(r, _)| r.is_done()) {
        if let Some(particles) = pending.take() {
            dynamics.set_states(&engine.engine.per_character(&particles), steps);
        }
        engine.reading = None;
    }
    if engine.reading.is_some() {
        return;
    }
    let mut taken = 0;
    while taken < GPU_STEPS_PER_FRAME && dynamics.time() + STEP_S <= time + 1e-6 {
        let plans = dynamics.plan_step();
        for (i, plan) in plans.iter().enumerate() {
            engine.engine.set_params(i, plan.params);
        }
        let poses: Vec<_> = plans.iter().map(|p| (p.head, p.body)).collect();
        engine.engine.step(gpu, STEP_S, &poses);
        taken += 1;
    }
    if taken > 0 {
        engine.reading = Some((engine.engine.start_read_back(gpu), dynamics.steps()));
    }
}
