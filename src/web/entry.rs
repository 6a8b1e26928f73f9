//! The wasm entry points (`#[wasm_bindgen]` functions, the page's
//! JavaScript API behind `window.hairmesh`): the viewers of the page, each
//! a [`Page`] named by the number its start returned, and the one WebGPU
//! device they share, started again when it is lost (see the
//! [module docs](crate::web)). Above the viewer and the page.

use super::page::{has_webgpu, Page};
use super::viewer::Viewer;
use std::cell::{Cell, RefCell};
use std::rc::Rc;
use wasm_bindgen::prelude::*;

/// Why the shared WebGPU device could not be made (the viewer then draws
/// with WebGL2).
#[derive(Debug, thiserror::Error)]
enum WebGpuError {
    #[error("this browser offers no WebGPU adapter ({0})")]
    NoAdapter(wgpu::RequestAdapterError),
    #[error("no WebGPU device ({0})")]
    NoDevice(wgpu::RequestDeviceError),
}

/// The device every viewer draws with.
struct SharedGpu {
    setup: eframe::egui_wgpu::WgpuSetupExisting,
}

thread_local! {
    static PAGES: RefCell<Vec<Rc<Page>>> = const { RefCell::new(Vec::new()) };
    static GPU: RefCell<Option<SharedGpu>> = const { RefCell::new(None) };
    /// Devices created so far (the browser test checks that three viewers
    /// share one).
    static DEVICES_CREATED: Cell<u32> = const { Cell::new(0) };
    /// Counts devices: a lost callback of an older one (dropped on purpose
    /// while recovering) is ignored.
    static DEVICE_GENERATION: Cell<u32> = const { Cell::new(0) };
}

fn page(id: u32) -> Option<Rc<Page>> {
    PAGES.with(|p| p.borrow().get(id as usize).cloned())
}

/// Starts the full viewer on `canvas` and returns its number. The page
/// calls this once WebGPU is known to exist; failures are reported on the
/// page and as `data-state="error"`.
#[wasm_bindgen]
pub async fn start(canvas: web_sys::HtmlCanvasElement) -> Result<u32, JsValue> {
    start_page(Page::full(canvas)).await
}

/// Starts an embedded viewer on `canvas` with the look `hash` (URL hash
/// form), reporting to `events` (`events(kind, a, b)`: `("state", state,
/// message)` and `("change", preset JSON, hash)`); `viewer_url` is the full
/// viewer's page. Returns its number.
#[wasm_bindgen]
pub async fn start_embedded(
    canvas: web_sys::HtmlCanvasElement,
    hash: String,
    viewer_url: String,
    events: js_sys::Function,
) -> Result<u32, JsValue> {
    start_page(Page::embedded(canvas, hash, viewer_url, events)).await
}

async fn start_page(page: Page) -> Result<u32, JsValue> {
    let page = Rc::new(page);
    let id = PAGES.with(|p| {
        let mut pages = p.borrow_mut();
        pages.push(page.clone());
        pages.len() as u32 - 1
    });
    launch(page).await?;
    Ok(id)
}

/// How many WebGPU devices the viewers of this page have created.
#[wasm_bindgen]
pub fn devices_created() -> u32 {
    DEVICES_CREATED.with(Cell::get)
}

/// The shared device, created on first use (see the [module docs](crate::web)).
async fn shared_gpu() -> Result<eframe::egui_wgpu::WgpuSetupExisting, WebGpuError> {
    if let Some(gpu) = GPU.with(|g| g.borrow().as_ref().map(|g| g.setup.clone())) {
        return Ok(gpu);
    }
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
        backends: wgpu::Backends::BROWSER_WEBGPU,
        ..wgpu::InstanceDescriptor::new_without_display_handle()
    });
    let adapter = instance
        .request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            ..Default::default()
        })
        .await
        .map_err(WebGpuError::NoAdapter)?;
    let supported = adapter.limits();
    let (device, queue) = adapter
        .request_device(&wgpu::DeviceDescriptor {
            label: Some("hairmesh"),
            required_limits: wgpu::Limits {
                max_texture_dimension_2d: supported.max_texture_dimension_2d.min(8192),
                max_storage_buffer_binding_size: supported.max_storage_buffer_binding_size,
                max_buffer_size: supported.max_buffer_size,
                ..wgpu::Limits::default()
            },
            ..Default::default()
        })
        .await
        .map_err(WebGpuError::NoDevice)?;
    DEVICES_CREATED.with(|d| d.set(d.get() + 1));
    let generation = DEVICE_GENERATION.with(Cell::get);
    device.set_device_lost_callback(move |reason, message| {
        device_lost(generation, format!("{reason:?}: {message}"));
    });
    let setup = eframe::egui_wgpu::WgpuSetupExisting {
        instance,
        adapter,
        device,
        queue,
    };
    GPU.with(|g| {
        *g.borrow_mut() = Some(SharedGpu {
            setup: setup.clone(),
        })
    });
    Ok(setup)
}

fn device_lost(generation: u32, message: String) {
    if DEVICE_GENERATION.with(Cell::get) != generation {
        return;
    }
    DEVICE_GENERATION.with(|g| g.set(generation + 1));
    let notice = format!("the GPU device was lost ({message}); the look was restored on a new one");
    GPU.with(|g| g.borrow_mut().take());
    let pages: Vec<Rc<Page>> = PAGES.with(|p| p.borrow().clone());
    for page in &pages {
        page.tear_down(&notice);
    }
    // One at a time: the first creates the device the others share.
    wasm_bindgen_futures::spawn_local(async move {
        for page in pages {
            // `launch` reports its own failure on the page.
            let _ = launch(page).await;
        }
    });
}

/// Destroys the shared device, as a driver reset would lose it (for the
/// browser test of recovery, and for trying it by hand from the console).
#[wasm_bindgen]
pub fn simulate_device_loss() {
    GPU.with(|g| {
        if let Some(gpu) = g.borrow().as_ref() {
            gpu.setup.device.destroy();
        }
    });
}

/// A device of wgpu's WebGL2 backend for one canvas (a WebGL2 context
/// belongs to its canvas, so the fallback's viewers share nothing).
fn webgl2_setup() -> eframe::egui_wgpu::WgpuSetup {
    let mut setup = eframe::egui_wgpu::WgpuSetupCreateNew::without_display_handle();
    setup.instance_descriptor.backends = wgpu::Backends::GL;
    setup.device_descriptor =
        std::sync::Arc::new(|adapter: &wgpu::Adapter| wgpu::DeviceDescriptor {
            label: Some("hairmesh (WebGL2)"),
            required_limits: wgpu::Limits {
                max_texture_dimension_2d: adapter.limits().max_texture_dimension_2d.min(8192),
                ..wgpu::Limits::downlevel_webgl2_defaults()
            },
            ..Default::default()
        });
    eframe::egui_wgpu::WgpuSetup::CreateNew(setup)
}

async fn launch(page: Rc<Page>) -> Result<(), JsValue> {
    page.set_state("loading", "");
    // WebGPU where the browser has it and gives an adapter; else WebGL2.
    let (setup, backend) = match has_webgpu() {
        true => match shared_gpu().await {
            Ok(setup) => (eframe::egui_wgpu::WgpuSetup::Existing(setup), "webgpu"),
            Err(_) => (webgl2_setup(), "webgl2"),
        },
        false => (webgl2_setup(), "webgl2"),
    };
    page.set_backend(backend);
    let mut options = eframe::WebOptions::default();
    options.wgpu_options.wgpu_setup = setup;
    let runner = eframe::WebRunner::new();
    let for_viewer = page.clone();
    let result = runner
        .start(
            page.canvas().clone(),
            options,
            Box::new(move |cc| {
                let viewer = Viewer::new(cc, for_viewer)?;
                Ok(Box::new(viewer) as Box<dyn eframe::App>)
            }),
        )
        .await;
    page.set_runner(runner);
    if let Err(error) = &result {
        let message = error.as_string().unwrap_or_else(|| format!("{error:?}"));
        page.set_state("error", &message);
    }
    result
}

/// The current resolved preset of viewer `id` as JSON (what `hairmesh
/// preset` prints); empty before it started.
#[wasm_bindgen]
pub fn current_preset(id: u32) -> String {
    page(id).map_or_else(String::new, |p| p.preset_json())
}

/// What the last frame of viewer `id` drew, as JSON: characters, strands,
/// vertices, hair draws per pass and the animation time.
#[wasm_bindgen]
pub fn frame_stats(id: u32) -> String {
    page(id).map_or_else(String::new, |p| p.stats_json())
}

/// Hands the text of a preset to viewer `id`.
#[wasm_bindgen]
pub fn load_preset_text(id: u32, text: String) {
    load_file(id, "preset.json".into(), text.into_bytes());
}

/// Hands a dropped or picked file to viewer `id`: a preset or hair mesh
/// (`.json`), a hair mesh (`.obj`; either gzip'd as `.gz`) or a groom (`.hair`, USD, `.tfx`, `.data`), by name.
#[wasm_bindgen]
pub fn load_file(id: u32, name: String, bytes: Vec<u8>) {
    if let Some(page) = page(id) {
        page.add_file(name, bytes);
    }
}

/// Asks viewer `id` for a download, as its button does: `usda`, `hair`,
/// `obj` or `mesh-json` (see [`crate::app::downloads::DownloadKind::ALL`]).
#[wasm_bindgen]
pub fn request_download(id: u32, kind: String) {
    if let Some(page) = page(id) {
        page.request_download(kind);
    }
}

/// Fits a hair mesh to the groom viewer `id` shows, as its button does.
#[wasm_bindgen]
pub fn request_fit(id: u32) {
    if let Some(page) = page(id) {
        page.request_fit();
    }
}

/// Times the hair's dynamics in this browser's wasm: `steps` 60 Hz steps
/// of a crowd of `characters` (1 to the crowd limit) in the default look,
/// walking, on this thread. Returns JSON: `{"characters", "particles",
/// "substeps", "steps", "step_ms": {"median", "p10", "p90"}}`, or an error
/// naming a count out of range. The motion docs page's "measure" button
/// and the browser test call it.
#[wasm_bindgen]
pub fn simulation_benchmark(characters: u32, steps: u32) -> Result<String, JsValue> {
    let preset = crate::preset::Preset::default();
    let scene = crate::scene::Scene::crowd(characters, &preset)
        .map_err(|e| JsValue::from_str(&e.to_string()))?;
    let steps = steps.clamp(1, 1000);
    let now = || {
        web_sys::window()
            .and_then(|w| w.performance())
            .map_or(0.0, |p| p.now())
    };
    let mut samples = crate::dynamics::scene::time_walk_steps(&scene, steps, now);
    samples.sort_by(f64::total_cmp);
    let at = |q: f64| samples[((samples.len() - 1) as f64 * q).round() as usize];
    let particles: usize = scene.characters.iter().map(|c| c.mesh.vertex_count()).sum();
    Ok(serde_json::json!({
        "characters": characters,
        "particles": particles,
        "substeps": preset.dynamics.substeps,
        "steps": steps,
        "step_ms": {"median": at(0.5), "p10": at(0.1), "p90": at(0.9)},
    })
    .to_string())
}
