//! The eframe app of the web viewer: the overlay, camera input, and the
//! hair drawn by the CLI's renderer into a texture shown in the central
//! panel. Strands are regenerated when the look changes, shadow maps when
//! the strands change, and the camera pass whenever anything changes.

use super::state::ViewerState;
use super::ui::{overlay, Stats};
use crate::camera::OrbitCamera;
use crate::gpu::renderer::{DrawnStrands, FrameTargets};
use crate::gpu::{GpuContext, GpuGenerator, GpuStrands, RenderSettings, Renderer};
use crate::hairmesh::{builtin, HairMesh};
use crate::strands::GeneratorInputs;
use crate::web;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

/// The hair is drawn into a plain (non-sRGB) texture with the shaders
/// encoding sRGB themselves, because egui treats the texels of the textures
/// it shows as gamma-encoded values.
const WEB_COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

struct Generated {
    strands: GpuStrands,
    bind_group: wgpu::BindGroup,
    bounds: (glam::Vec3, glam::Vec3),
}

pub struct Viewer {
    state: ViewerState,
    render_state: eframe::egui_wgpu::RenderState,
    gpu: GpuContext,
    generator: GpuGenerator,
    renderer: Renderer,
    mesh: Option<HairMesh>,
    generated: Option<Generated>,
    targets: Option<FrameTargets>,
    texture: Option<egui::TextureId>,
    /// Set when the strands must be regenerated / the shadows redrawn / the frame redrawn.
    dirty_strands: bool,
    dirty_shadows: bool,
    dirty_frame: bool,
    last_hash: String,
    last_notice: Option<String>,
    last_uniforms_key: Option<(u32, u32, [u32; 4], [u32; 4])>,
    /// Milliseconds from submitting the last frame to the GPU finishing it (f64 bits).
    gpu_ms: Arc<AtomicU64>,
    ready: bool,
}

impl Viewer {
    pub fn new(cc: &eframe::CreationContext<'_>) -> Result<Self, String> {
        let render_state = cc
            .wgpu_render_state
            .clone()
            .ok_or("this browser gave no WebGPU device")?;
        web::set_egui_context(&cc.egui_ctx);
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
        let state = ViewerState::startup(&web::location_hash(), web::stored_look());
        web::set_preset_json(&state.preset_json());
        Ok(Viewer {
            state,
            render_state,
            gpu,
            generator,
            renderer,
            mesh: None,
            generated: None,
            targets: None,
            texture: None,
            dirty_strands: true,
            dirty_shadows: true,
            dirty_frame: true,
            last_hash: String::new(),
            last_notice: Some(String::new()),
            last_uniforms_key: None,
            gpu_ms: Arc::new(AtomicU64::new(0)),
            ready: false,
        })
    }

    /// Regenerates the strands of the current look; on failure the previous
    /// strands stay and the notice says why.
    fn regenerate(&mut self) {
        let preset = self.state.preset.clone();
        let mesh = match &self.mesh {
            Some(mesh) if mesh.name == preset.hair_mesh => mesh.clone(),
            _ => match builtin::builtin(&preset.hair_mesh) {
                Some(mesh) => {
                    self.renderer.set_scalp(&self.gpu, &mesh);
                    mesh
                }
                None => {
                    self.state.notice = Some(format!("unknown hair mesh {:?}", preset.hair_mesh));
                    return;
                }
            },
        };
        let inputs = GeneratorInputs::new(&mesh, &preset);
        match self.generator.generate(&self.gpu, &inputs) {
            Ok(strands) => {
                let bind_group = self.renderer.strands_bind_group(&self.gpu, &strands);
                self.generated = Some(Generated {
                    strands,
                    bind_group,
                    bounds: crate::camera::scene_bounds(&mesh),
                });
                self.mesh = Some(mesh);
                self.dirty_shadows = true;
                self.dirty_frame = true;
            }
            Err(e) => self.state.notice = Some(e.to_string()),
        }
    }

    fn camera(&self, bounds: (glam::Vec3, glam::Vec3)) -> OrbitCamera {
        let view = &self.state.view;
        let mut camera = OrbitCamera::focused(bounds, view.yaw, view.pitch, view.zoom);
        camera.pan(view.pan, bounds);
        camera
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
            let targets = FrameTargets::new(
                &self.gpu,
                width,
                height,
                self.renderer.sample_count,
                WEB_COLOR_FORMAT,
            );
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
        let (Some(generated), Some(targets)) = (&self.generated, &self.targets) else {
            return;
        };
        let settings = RenderSettings {
            width,
            height,
            camera: self.camera(generated.bounds),
            shading: self.state.preset.shading,
            strand_width: self.state.preset.strands.width,
            min_pixel_width: 0.75,
            scene_bounds: generated.bounds,
        };
        let uniforms = self
            .renderer
            .frame_uniforms(&settings, &generated.strands, true);
        let key = (
            width,
            height,
            uniforms.eye.to_array().map(f32::to_bits),
            uniforms.hair_color.to_array().map(f32::to_bits),
        );
        if self.last_uniforms_key != Some(key) {
            self.dirty_frame = true;
        }
        if self.dirty_frame {
            let start = web::now_ms();
            let mut encoder = self.gpu.device.create_command_encoder(&Default::default());
            let hair = DrawnStrands {
                strands: &generated.strands,
                bind_group: &generated.bind_group,
            };
            self.renderer.encode(
                &self.gpu,
                &mut encoder,
                hair,
                &uniforms,
                targets,
                self.dirty_shadows,
            );
            self.gpu.queue.submit([encoder.finish()]);
            let gpu_ms = self.gpu_ms.clone();
            let ctx = ui.ctx().clone();
            let first_frame = !self.ready;
            self.gpu.queue.on_submitted_work_done(move || {
                gpu_ms.store((web::now_ms() - start).to_bits(), Ordering::Relaxed);
                if first_frame {
                    web::set_state("ready", "");
                }
                ctx.request_repaint();
            });
            self.ready = true;
            self.dirty_shadows = false;
            self.dirty_frame = false;
            self.last_uniforms_key = Some(key);
        }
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
        for text in web::take_loaded_files() {
            if self.state.load_json(&text).is_ok() {
                self.dirty_strands = true;
            }
        }
        let stats = Stats {
            frame_ms: f64::from_bits(self.gpu_ms.load(Ordering::Relaxed)) as f32,
            strands: self
                .generated
                .as_ref()
                .map_or(0, |g| g.strands.strand_count),
            vertices: self.generated.as_ref().map_or(0, |g| {
                g.strands.strand_count as u64 * g.strands.vertices_per_strand as u64
            }),
            adapter: self.gpu.adapter_info.name.clone(),
        };
        egui::CentralPanel::default()
            .frame(egui::Frame::NONE)
            .show(ui, |ui| {
                let rect = ui.max_rect();
                let response = ui.allocate_rect(rect, egui::Sense::click_and_drag());
                self.handle_camera_input(ui, &response);
                if self.dirty_strands {
                    self.dirty_strands = false;
                    self.regenerate();
                }
                self.draw_hair(ui, rect);
                if self.state.embed {
                    let link = format!(
                        "index.html#{}",
                        super::url::encode(&self.state.preset, &self.state.base, false)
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
            if actions.look_changed {
                self.dirty_strands = true;
            }
            if actions.save {
                web::download("hairmesh-look.json", &self.state.preset_json());
            }
            if actions.load {
                web::pick_file();
            }
            if actions.copy_link {
                web::copy_link(&self.state.hash());
            }
        }
        if self.state.notice != self.last_notice {
            web::set_notice(self.state.notice.as_deref());
            self.last_notice = self.state.notice.clone();
        }
        let hash = self.state.hash();
        if hash != self.last_hash {
            let json = self.state.preset_json();
            web::replace_hash(&hash);
            web::store_look(&self.state.base, &json);
            web::set_preset_json(&json);
            self.last_hash = hash;
        }
    }
}
