//! The browser side: the wasm entry points, the page's JavaScript API and
//! the small bits of DOM the viewer touches (URL hash, local storage,
//! downloads, clipboard). Everything else is in [`crate::app`].
//!
//! **Viewers on a page.** One wasm module runs every viewer of a page:
//! the full viewer of `index.html` ([`start`]: its look lives in the URL
//! hash and local storage) and any number of embedded ones
//! ([`start_embedded`], what `<hairmesh-viewer>` elements of
//! `hairmesh-embed.js` call: the look comes from the element's attributes
//! and every change goes back to the element as an event, never into the
//! page's URL). Each is a [`Page`] (its canvas and what the page's script
//! and the viewer hand each other), named by the number the start returned,
//! which every other entry point takes.
//!
//! **One device.** The viewers share one WebGPU device (WebGPU lets one
//! device draw into many canvases): the first start creates it, the others
//! reuse it. When it is lost (a driver reset, a GPU process crash, out of
//! memory) every viewer is torn down and started again on a new one; the
//! looks survive because each viewer's look is where a starting viewer
//! reads it (the URL hash, or the element's last change).

use std::cell::{Cell, RefCell};
use std::rc::Rc;
use wasm_bindgen::prelude::*;

/// One viewer on the page (see the module docs).
pub(crate) struct Page {
    canvas: web_sys::HtmlCanvasElement,
    /// Set for an embedded viewer.
    embedded: Option<Embedded>,
    preset_json: RefCell<String>,
    stats_json: RefCell<String>,
    /// Files dropped or picked (name, bytes), for the viewer's next frame.
    loaded_files: RefCell<Vec<(String, Vec<u8>)>>,
    /// Downloads asked for by the page's script.
    requested_downloads: RefCell<Vec<String>>,
    /// "Fit hair mesh" asked for by the page's script.
    fit_requested: Cell<bool>,
    egui: RefCell<Option<egui::Context>>,
    /// The running viewer, so that a lost device can tear it down.
    runner: RefCell<Option<eframe::WebRunner>>,
    /// The notice a recovered viewer shows once it is back.
    recovery_notice: RefCell<Option<String>>,
}

/// What an embedded viewer has instead of the page's URL.
struct Embedded {
    /// Its look, as a URL hash: the element's attributes at first, then
    /// each change (so that a viewer started again after a lost device
    /// comes back with the look it had).
    hash: RefCell<String>,
    /// The full viewer's page, for the "open in viewer" link.
    viewer_url: String,
    /// `events(kind, a, b)`: `("state", state, message)` and
    /// `("change", preset JSON, hash)`.
    events: js_sys::Function,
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

const STORAGE_KEY: &str = "hairmesh.look";

fn window() -> web_sys::Window {
    web_sys::window().expect("a browser window")
}

fn page(id: u32) -> Option<Rc<Page>> {
    PAGES.with(|p| p.borrow().get(id as usize).cloned())
}

/// Starts the full viewer on `canvas` and returns its number. The page
/// calls this once WebGPU is known to exist; failures are reported on the
/// page and as `data-state="error"`.
#[wasm_bindgen]
pub async fn start(canvas: web_sys::HtmlCanvasElement) -> Result<u32, JsValue> {
    start_page(Page::new(canvas, None)).await
}

/// Starts an embedded viewer on `canvas` with the look `hash` (URL hash
/// form), reporting to `events` (see [`Embedded::events`]); `viewer_url`
/// is the full viewer's page. Returns its number.
#[wasm_bindgen]
pub async fn start_embedded(
    canvas: web_sys::HtmlCanvasElement,
    hash: String,
    viewer_url: String,
    events: js_sys::Function,
) -> Result<u32, JsValue> {
    let embedded = Embedded {
        hash: RefCell::new(hash),
        viewer_url,
        events,
    };
    start_page(Page::new(canvas, Some(embedded))).await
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

/// The shared device, created on first use (see the module docs).
async fn shared_gpu() -> Result<eframe::egui_wgpu::WgpuSetupExisting, String> {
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
        .map_err(|e| format!("this browser offers no WebGPU adapter ({e})"))?;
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
        .map_err(|e| format!("no WebGPU device ({e})"))?;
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
        page.set_state("lost", &notice);
        page.set_notice(Some(&notice));
        *page.recovery_notice.borrow_mut() = Some(notice.clone());
        if let Some(runner) = page.runner.borrow_mut().take() {
            runner.destroy();
        }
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

/// Whether the browser offers WebGPU at all (`navigator.gpu`).
fn has_webgpu() -> bool {
    js_sys::Reflect::has(&window().navigator(), &"gpu".into()).unwrap_or(false)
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
    let _ = page.canvas.set_attribute("data-backend", backend);
    let mut options = eframe::WebOptions::default();
    options.wgpu_options.wgpu_setup = setup;
    let runner = eframe::WebRunner::new();
    let for_viewer = page.clone();
    let result = runner
        .start(
            page.canvas.clone(),
            options,
            Box::new(move |cc| {
                let viewer = crate::app::viewer::Viewer::new(cc, for_viewer)?;
                Ok(Box::new(viewer) as Box<dyn eframe::App>)
            }),
        )
        .await;
    *page.runner.borrow_mut() = Some(runner);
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
    page(id).map_or_else(String::new, |p| p.preset_json.borrow().clone())
}

/// What the last frame of viewer `id` drew, as JSON: characters, strands,
/// vertices, hair draws per pass and the animation time.
#[wasm_bindgen]
pub fn frame_stats(id: u32) -> String {
    page(id).map_or_else(String::new, |p| p.stats_json.borrow().clone())
}

/// Hands the text of a preset to viewer `id`.
#[wasm_bindgen]
pub fn load_preset_text(id: u32, text: String) {
    load_file(id, "preset.json".into(), text.into_bytes());
}

/// Hands a dropped or picked file to viewer `id`: a preset or hair mesh
/// (`.json`), a hair mesh (`.obj`) or a groom (`.hair`, `.usda`), by name.
#[wasm_bindgen]
pub fn load_file(id: u32, name: String, bytes: Vec<u8>) {
    if let Some(page) = page(id) {
        page.loaded_files.borrow_mut().push((name, bytes));
        page.request_repaint();
    }
}

/// Asks viewer `id` for a download, as its button does: `usda`, `hair`,
/// `obj` or `mesh-json` (see [`crate::app::downloads::DownloadKind::ALL`]).
#[wasm_bindgen]
pub fn request_download(id: u32, kind: String) {
    if let Some(page) = page(id) {
        page.requested_downloads.borrow_mut().push(kind);
        page.request_repaint();
    }
}

/// Fits a hair mesh to the groom viewer `id` shows, as its button does.
#[wasm_bindgen]
pub fn request_fit(id: u32) {
    if let Some(page) = page(id) {
        page.fit_requested.set(true);
        page.request_repaint();
    }
}

impl Page {
    fn new(canvas: web_sys::HtmlCanvasElement, embedded: Option<Embedded>) -> Self {
        Page {
            canvas,
            embedded,
            preset_json: RefCell::default(),
            stats_json: RefCell::default(),
            loaded_files: RefCell::default(),
            requested_downloads: RefCell::default(),
            fit_requested: Cell::new(false),
            egui: RefCell::default(),
            runner: RefCell::default(),
            recovery_notice: RefCell::default(),
        }
    }

    /// Lets page callbacks wake the viewer (egui repaints only on input).
    pub(crate) fn set_egui_context(&self, ctx: &egui::Context) {
        *self.egui.borrow_mut() = Some(ctx.clone());
    }

    fn request_repaint(&self) {
        if let Some(ctx) = self.egui.borrow().as_ref() {
            ctx.request_repaint();
        }
    }

    /// The notice of a recovery, once: a viewer started after a lost
    /// device shows it.
    pub(crate) fn take_recovery_notice(&self) -> Option<String> {
        self.recovery_notice.borrow_mut().take()
    }

    pub(crate) fn take_fit_request(&self) -> bool {
        self.fit_requested.replace(false)
    }

    pub(crate) fn take_requested_downloads(&self) -> Vec<String> {
        std::mem::take(&mut *self.requested_downloads.borrow_mut())
    }

    pub(crate) fn take_loaded_files(&self) -> Vec<(String, Vec<u8>)> {
        std::mem::take(&mut *self.loaded_files.borrow_mut())
    }

    pub(crate) fn set_stats_json(&self, json: String) {
        *self.stats_json.borrow_mut() = json;
    }

    /// Sets `data-state` on the canvas and tells the page: for the full
    /// viewer `window.hairmeshStatus(state, message)` (which shows an error),
    /// for an embedded one its element's `events`.
    pub(crate) fn set_state(&self, state: &str, message: &str) {
        let _ = self.canvas.set_attribute("data-state", state);
        let _ = match &self.embedded {
            Some(embedded) => embedded.events.call3(
                &JsValue::NULL,
                &"state".into(),
                &state.into(),
                &message.into(),
            ),
            None => js_sys::Reflect::get(&window(), &"hairmeshStatus".into())
                .and_then(|f| f.dyn_into::<js_sys::Function>())
                .and_then(|f| f.call2(&JsValue::NULL, &state.into(), &message.into())),
        };
    }

    /// Mirrors the viewer's notice into `data-notice` on the canvas (empty
    /// when none), so that page scripts and tests can read it.
    pub(crate) fn set_notice(&self, notice: Option<&str>) {
        let _ = self
            .canvas
            .set_attribute("data-notice", notice.unwrap_or(""));
    }

    /// The look a starting viewer reads, as a URL hash.
    pub(crate) fn startup_hash(&self) -> String {
        match &self.embedded {
            Some(embedded) => embedded.hash.borrow().clone(),
            None => window().location().hash().unwrap_or_default(),
        }
    }

    /// The look of the last visit (the full viewer only).
    pub(crate) fn stored_look(&self) -> Option<(String, String)> {
        if self.embedded.is_some() {
            return None;
        }
        let storage = window().local_storage().ok()??;
        let base = storage.get_item(&format!("{STORAGE_KEY}.base")).ok()??;
        let json = storage.get_item(STORAGE_KEY).ok()??;
        Some((base, json))
    }

    /// The look changed (or is first known, `first`): the full viewer
    /// replaces the URL hash (without a history entry: edits are many) and
    /// stores it; an embedded one tells its element (not for `first`).
    pub(crate) fn look_changed(&self, hash: &str, base: &str, json: &str, first: bool) {
        *self.preset_json.borrow_mut() = json.to_string();
        match &self.embedded {
            Some(embedded) => {
                *embedded.hash.borrow_mut() = hash.to_string();
                if !first {
                    let _ = embedded.events.call3(
                        &JsValue::NULL,
                        &"change".into(),
                        &json.into(),
                        &hash.into(),
                    );
                }
            }
            None => {
                if let Ok(history) = window().history() {
                    let _ = history.replace_state_with_url(
                        &JsValue::NULL,
                        "",
                        Some(&format!("#{hash}")),
                    );
                }
                if let Ok(Some(storage)) = window().local_storage() {
                    let _ = storage.set_item(STORAGE_KEY, json);
                    let _ = storage.set_item(&format!("{STORAGE_KEY}.base"), base);
                }
            }
        }
    }

    /// The full viewer's page, for "open in viewer" and copied links.
    pub(crate) fn viewer_url(&self) -> String {
        match &self.embedded {
            Some(embedded) => embedded.viewer_url.clone(),
            None => {
                let location = window().location();
                format!(
                    "{}{}",
                    location.origin().unwrap_or_default(),
                    location.pathname().unwrap_or_default()
                )
            }
        }
    }

    /// Copies the full viewer's link to the look `hash` to the clipboard.
    pub(crate) fn copy_link(&self, hash: &str) {
        let _ = window()
            .navigator()
            .clipboard()
            .write_text(&format!("{}#{hash}", self.viewer_url()));
    }
}

pub(crate) fn now_ms() -> f64 {
    window().performance().map_or(0.0, |p| p.now())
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
