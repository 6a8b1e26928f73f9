//! The browser side: the wasm entry point, the page's JavaScript API
//! (`window.hairmesh.preset()`, `data-state` on the canvas) and the small
//! bits of DOM the viewer touches (URL hash, local storage, downloads,
//! clipboard). Everything else is in [`crate::app`].

use std::cell::{Cell, RefCell};
use wasm_bindgen::prelude::*;

thread_local! {
    static PRESET_JSON: RefCell<String> = const { RefCell::new(String::new()) };
    static STATS_JSON: RefCell<String> = const { RefCell::new(String::new()) };
    /// Files dropped or picked (name, bytes), for the viewer's next frame.
    static LOADED_FILES: RefCell<Vec<(String, Vec<u8>)>> = const { RefCell::new(Vec::new()) };
    /// Downloads asked for by the page's script (`window.hairmesh.download`).
    static REQUESTED_DOWNLOADS: RefCell<Vec<String>> = const { RefCell::new(Vec::new()) };
    /// "Fit hair mesh" asked for by the page's script (`window.hairmesh.fit`).
    static FIT_REQUESTED: Cell<bool> = const { Cell::new(false) };
    static CANVAS: RefCell<Option<web_sys::HtmlCanvasElement>> = const { RefCell::new(None) };
    static EGUI: RefCell<Option<egui::Context>> = const { RefCell::new(None) };
    /// The running viewer, so that a lost device can tear it down.
    static RUNNER: RefCell<Option<eframe::WebRunner>> = const { RefCell::new(None) };
    /// The current device, for `simulate_device_loss`.
    static DEVICE: RefCell<Option<wgpu::Device>> = const { RefCell::new(None) };
    /// Counts devices: a lost callback of an older one (dropped on purpose
    /// while recovering) is ignored.
    static DEVICE_GENERATION: Cell<u32> = const { Cell::new(0) };
    /// The notice a recovered viewer shows once it is back.
    static RECOVERY_NOTICE: RefCell<Option<String>> = const { RefCell::new(None) };
}

/// Lets page callbacks wake the viewer (egui repaints only on input).
pub(crate) fn set_egui_context(ctx: &egui::Context) {
    EGUI.with(|e| *e.borrow_mut() = Some(ctx.clone()));
}

const STORAGE_KEY: &str = "hairmesh.look";

fn window() -> web_sys::Window {
    web_sys::window().expect("a browser window")
}

/// Starts the viewer on `canvas`. The page calls this once WebGPU is known
/// to exist; failures are reported on the page and as `data-state="error"`.
#[wasm_bindgen]
pub async fn start(canvas: web_sys::HtmlCanvasElement) -> Result<(), JsValue> {
    CANVAS.with(|c| *c.borrow_mut() = Some(canvas.clone()));
    launch(canvas).await
}

/// Registers the viewer's device: when it is lost (a driver reset, a GPU
/// process crash, out of memory), the viewer is torn down and started
/// again on a new device. The look survives because every edit is already
/// in the URL hash and local storage, which a starting viewer reads.
pub(crate) fn watch_device(device: &wgpu::Device) {
    let generation = DEVICE_GENERATION.with(Cell::get);
    DEVICE.with(|d| *d.borrow_mut() = Some(device.clone()));
    device.set_device_lost_callback(move |reason, message| {
        device_lost(generation, format!("{reason:?}: {message}"));
    });
}

fn device_lost(generation: u32, message: String) {
    if DEVICE_GENERATION.with(Cell::get) != generation {
        return;
    }
    DEVICE_GENERATION.with(|g| g.set(generation + 1));
    let notice = format!("the GPU device was lost ({message}); the look was restored on a new one");
    set_state("lost", &notice);
    set_notice(Some(&notice));
    RECOVERY_NOTICE.with(|n| *n.borrow_mut() = Some(notice));
    wasm_bindgen_futures::spawn_local(async {
        if let Some(runner) = RUNNER.with(|r| r.borrow_mut().take()) {
            runner.destroy();
        }
        DEVICE.with(|d| d.borrow_mut().take());
        if let Some(canvas) = CANVAS.with(|c| c.borrow().clone()) {
            // `launch` reports its own failure on the page.
            let _ = launch(canvas).await;
        }
    });
}

/// The notice of a recovery, once: a viewer started after a lost device
/// shows it.
pub(crate) fn take_recovery_notice() -> Option<String> {
    RECOVERY_NOTICE.with(|n| n.borrow_mut().take())
}

/// Destroys the current device, as a driver reset would lose it (for the
/// browser test of recovery, and for trying it by hand from the console).
#[wasm_bindgen]
pub fn simulate_device_loss() {
    DEVICE.with(|d| {
        if let Some(device) = d.borrow().as_ref() {
            device.destroy();
        }
    });
}

async fn launch(canvas: web_sys::HtmlCanvasElement) -> Result<(), JsValue> {
    set_state("loading", "");
    let mut options = eframe::WebOptions::default();
    let mut setup = eframe::egui_wgpu::WgpuSetupCreateNew::without_display_handle();
    setup.instance_descriptor.backends = wgpu::Backends::BROWSER_WEBGPU;
    setup.device_descriptor = std::sync::Arc::new(|adapter: &wgpu::Adapter| {
        let supported = adapter.limits();
        wgpu::DeviceDescriptor {
            label: Some("hairmesh"),
            required_limits: wgpu::Limits {
                max_texture_dimension_2d: supported.max_texture_dimension_2d.min(8192),
                max_storage_buffer_binding_size: supported.max_storage_buffer_binding_size,
                max_buffer_size: supported.max_buffer_size,
                ..wgpu::Limits::default()
            },
            ..Default::default()
        }
    });
    options.wgpu_options.wgpu_setup = eframe::egui_wgpu::WgpuSetup::CreateNew(setup);
    let runner = eframe::WebRunner::new();
    let result = runner
        .start(
            canvas,
            options,
            Box::new(|cc| {
                let viewer = crate::app::viewer::Viewer::new(cc)?;
                Ok(Box::new(viewer) as Box<dyn eframe::App>)
            }),
        )
        .await;
    RUNNER.with(|r| *r.borrow_mut() = Some(runner));
    if let Err(error) = &result {
        let message = error.as_string().unwrap_or_else(|| format!("{error:?}"));
        set_state("error", &message);
    }
    result
}

/// The current resolved preset as JSON (what `hairmesh preset` prints).
#[wasm_bindgen]
pub fn current_preset() -> String {
    PRESET_JSON.with(|p| p.borrow().clone())
}

/// What the last frame drew, as JSON: characters, strands, vertices, hair
/// draws per pass and the animation time.
#[wasm_bindgen]
pub fn frame_stats() -> String {
    STATS_JSON.with(|p| p.borrow().clone())
}

pub(crate) fn set_stats_json(json: String) {
    STATS_JSON.with(|p| *p.borrow_mut() = json);
}

/// Hands the text of a preset to the viewer (`window.hairmesh.load`).
#[wasm_bindgen]
pub fn load_preset_text(text: String) {
    load_file("preset.json".into(), text.into_bytes());
}

/// Hands a dropped or picked file to the viewer: a preset or hair mesh
/// (`.json`), a hair mesh (`.obj`) or a groom (`.hair`, `.usda`), by name.
#[wasm_bindgen]
pub fn load_file(name: String, bytes: Vec<u8>) {
    LOADED_FILES.with(|f| f.borrow_mut().push((name, bytes)));
    request_repaint();
}

/// Asks for a download, as its button does: `usda`, `hair`, `obj` or
/// `mesh-json` (see [`crate::app::downloads::DownloadKind::ALL`]).
#[wasm_bindgen]
pub fn request_download(kind: String) {
    REQUESTED_DOWNLOADS.with(|d| d.borrow_mut().push(kind));
    request_repaint();
}

/// Fits a hair mesh to the groom shown, as its button does.
#[wasm_bindgen]
pub fn request_fit() {
    FIT_REQUESTED.with(|f| f.set(true));
    request_repaint();
}

pub(crate) fn take_fit_request() -> bool {
    FIT_REQUESTED.with(|f| f.replace(false))
}

pub(crate) fn take_requested_downloads() -> Vec<String> {
    REQUESTED_DOWNLOADS.with(|d| std::mem::take(&mut *d.borrow_mut()))
}

fn request_repaint() {
    EGUI.with(|e| {
        if let Some(ctx) = e.borrow().as_ref() {
            ctx.request_repaint();
        }
    });
}

pub(crate) fn set_preset_json(json: &str) {
    PRESET_JSON.with(|p| *p.borrow_mut() = json.to_string());
}

pub(crate) fn take_loaded_files() -> Vec<(String, Vec<u8>)> {
    LOADED_FILES.with(|f| std::mem::take(&mut *f.borrow_mut()))
}

/// Sets `data-state` on the canvas; for "error" also shows the message.
pub(crate) fn set_state(state: &str, message: &str) {
    CANVAS.with(|c| {
        if let Some(canvas) = c.borrow().as_ref() {
            let _ = canvas.set_attribute("data-state", state);
        }
    });
    let _ = js_sys::Reflect::get(&window(), &"hairmeshStatus".into())
        .ok()
        .and_then(|f| f.dyn_into::<js_sys::Function>().ok())
        .map(|f| f.call2(&JsValue::NULL, &state.into(), &message.into()));
}

/// Mirrors the viewer's notice into `data-notice` on the canvas (empty when
/// none), so that page scripts and tests can read it.
pub(crate) fn set_notice(notice: Option<&str>) {
    CANVAS.with(|c| {
        if let Some(canvas) = c.borrow().as_ref() {
            let _ = canvas.set_attribute("data-notice", notice.unwrap_or(""));
        }
    });
}

pub(crate) fn now_ms() -> f64 {
    window().performance().map_or(0.0, |p| p.now())
}

pub(crate) fn location_hash() -> String {
    window().location().hash().unwrap_or_default()
}

/// Replaces the hash without adding a history entry (edits are many).
pub(crate) fn replace_hash(hash: &str) {
    if let Ok(history) = window().history() {
        let _ = history.replace_state_with_url(&JsValue::NULL, "", Some(&format!("#{hash}")));
    }
}

pub(crate) fn stored_look() -> Option<(String, String)> {
    let storage = window().local_storage().ok()??;
    let base = storage.get_item(&format!("{STORAGE_KEY}.base")).ok()??;
    let json = storage.get_item(STORAGE_KEY).ok()??;
    Some((base, json))
}

pub(crate) fn store_look(base: &str, json: &str) {
    if let Ok(Some(storage)) = window().local_storage() {
        let _ = storage.set_item(STORAGE_KEY, json);
        let _ = storage.set_item(&format!("{STORAGE_KEY}.base"), base);
    }
}

/// Offers `text` as a file download.
pub(crate) fn download(name: &str, text: &str) {
    download_bytes(name, text.as_bytes(), "application/json");
}

/// Offers `bytes` as a file download of type `mime`.
pub(crate) fn download_bytes(name: &str, bytes: &[u8], mime: &str) {
    let parts = js_sys::Array::of1(&js_sys::Uint8Array::from(bytes));
    let options = web_sys::BlobPropertyBag::new();
    options.set_type(mime);
    let Ok(blob) = web_sys::Blob::new_with_u8_array_sequence_and_options(&parts, &options) else {
        return;
    };
    let Ok(url) = web_sys::Url::create_object_url_with_blob(&blob) else {
        return;
    };
    if let Some(anchor) = window()
        .document()
        .and_then(|d| d.create_element("a").ok())
        .and_then(|a| a.dyn_into::<web_sys::HtmlAnchorElement>().ok())
    {
        anchor.set_href(&url);
        anchor.set_download(name);
        anchor.click();
    }
    // Revoked later, not now: the browser reads the blob after the click.
    let revoke =
        js_sys::Function::new_with_args("url", "setTimeout(() => URL.revokeObjectURL(url), 60000)");
    let _ = revoke.call1(&JsValue::NULL, &JsValue::from_str(&url));
}

/// Opens the page's file picker (defined in index.html).
pub(crate) fn pick_file() {
    let _ = js_sys::Reflect::get(&window(), &"hairmeshPickFile".into())
        .ok()
        .and_then(|f| f.dyn_into::<js_sys::Function>().ok())
        .map(|f| f.call0(&JsValue::NULL));
}

/// Copies the page's URL with `hash` to the clipboard.
pub(crate) fn copy_link(hash: &str) {
    let location = window().location();
    let base = format!(
        "{}{}",
        location.origin().unwrap_or_default(),
        location.pathname().unwrap_or_default()
    );
    let _ = window()
        .navigator()
        .clipboard()
        .write_text(&format!("{base}#{hash}"));
}
