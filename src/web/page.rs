//! One viewer's place on the page ([`Page`]: its canvas and what the
//! page's script and the viewer hand each other) and the small bits of DOM
//! the viewer touches (URL hash, local storage, downloads, clipboard, the
//! file picker). Below the viewer and the entry points: it knows neither.

use std::cell::{Cell, RefCell};
use wasm_bindgen::prelude::*;

/// One viewer on the page (see the [module docs](crate::web)).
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

const STORAGE_KEY: &str = "hairmesh.look";

/// How long a starting viewer holds back the full frames of the others on
/// its page (one that never shows a frame must not hold them forever).
const STARTING_HOLD_MS: f64 = 60_000.0;

thread_local! {
    /// The viewers of this page that are loading (not yet showing their
    /// first frame), and since when: on a slow adapter the others' full
    /// frames wait for them (see [`Page::others_starting`]).
    static STARTING: std::cell::RefCell<Vec<(usize, f64)>> = const { std::cell::RefCell::new(Vec::new()) };
}

thread_local! {
    /// Viewers this page has started (a page each): on WebGPU they share
    /// one device, and on a software adapter its full-frame budget.
    static VIEWERS_STARTED: std::cell::Cell<u32> = const { std::cell::Cell::new(0) };
}

/// How many viewers this page has started (a removed element still
/// counts): see [`crate::app::detail::DetailControl::share_device`].
pub(crate) fn viewers_started() -> u32 {
    VIEWERS_STARTED.with(std::cell::Cell::get)
}

fn window() -> web_sys::Window {
    web_sys::window().expect("a browser window")
}

impl Page {
    /// The full viewer on `canvas`: its look lives in the URL hash and
    /// local storage.
    pub(crate) fn full(canvas: web_sys::HtmlCanvasElement) -> Self {
        Self::new(canvas, None)
    }

    /// An embedded viewer on `canvas` with the look `hash` (URL hash form),
    /// reporting to `events` (see [`Embedded::events`]); `viewer_url` is
    /// the full viewer's page.
    pub(crate) fn embedded(
        canvas: web_sys::HtmlCanvasElement,
        hash: String,
        viewer_url: String,
        events: js_sys::Function,
    ) -> Self {
        let embedded = Embedded {
            hash: RefCell::new(hash),
            viewer_url,
            events,
        };
        Self::new(canvas, Some(embedded))
    }

    fn new(canvas: web_sys::HtmlCanvasElement, embedded: Option<Embedded>) -> Self {
        VIEWERS_STARTED.with(|n| n.set(n.get() + 1));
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

    pub(crate) fn canvas(&self) -> &web_sys::HtmlCanvasElement {
        &self.canvas
    }

    /// Says on the canvas which backend draws (`data-backend`).
    pub(crate) fn set_backend(&self, backend: &str) {
        let _ = self.canvas.set_attribute("data-backend", backend);
    }

    /// Keeps the running viewer, so that a lost device can tear it down.
    pub(crate) fn set_runner(&self, runner: eframe::WebRunner) {
        *self.runner.borrow_mut() = Some(runner);
    }

    /// Tears the running viewer down (its device was lost): `notice` is
    /// shown on the page now and by the viewer started again.
    pub(crate) fn tear_down(&self, notice: &str) {
        self.set_state("lost", notice);
        self.set_notice(Some(notice));
        *self.recovery_notice.borrow_mut() = Some(notice.to_string());
        if let Some(runner) = self.runner.borrow_mut().take() {
            runner.destroy();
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

    /// The current resolved preset as JSON; empty before the viewer started.
    pub(crate) fn preset_json(&self) -> String {
        self.preset_json.borrow().clone()
    }

    /// What the last frame drew, as JSON; empty before the first.
    pub(crate) fn stats_json(&self) -> String {
        self.stats_json.borrow().clone()
    }

    pub(crate) fn set_stats_json(&self, json: String) {
        *self.stats_json.borrow_mut() = json;
    }

    /// A dropped or picked file, for the viewer's next frame.
    pub(crate) fn add_file(&self, name: String, bytes: Vec<u8>) {
        self.loaded_files.borrow_mut().push((name, bytes));
        self.request_repaint();
    }

    /// A download asked for by the page's script (by its name).
    pub(crate) fn request_download(&self, kind: String) {
        self.requested_downloads.borrow_mut().push(kind);
        self.request_repaint();
    }

    /// "Fit hair mesh" asked for by the page's script.
    pub(crate) fn request_fit(&self) {
        self.fit_requested.set(true);
        self.request_repaint();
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

    /// Sets `data-state` on the canvas and tells the page: for the full
    /// viewer `window.hairmeshStatus(state, message)` (which shows an error),
    /// for an embedded one its element's `events`.
    pub(crate) fn set_state(&self, state: &str, message: &str) {
        let me = self as *const Page as usize;
        STARTING.with(|starting| {
            let mut starting = starting.borrow_mut();
            starting.retain(|(page, _)| *page != me);
            if state == "loading" {
                starting.push((me, now_ms()));
            }
        });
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

    /// Whether another viewer of this page is still loading (for at most
    /// [`STARTING_HOLD_MS`]). Viewers share one device, whose queue draws
    /// frames in turn: on a slow adapter a full frame of one (tens of
    /// seconds on SwiftShader) would hold back the first preview of the
    /// next, so full frames wait until every viewer shows something.
    pub(crate) fn others_starting(&self) -> bool {
        let me = self as *const Page as usize;
        let now = now_ms();
        STARTING.with(|starting| {
            starting
                .borrow()
                .iter()
                .any(|&(page, since)| page != me && now - since < STARTING_HOLD_MS)
        })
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

/// Whether the browser offers WebGPU at all (`navigator.gpu`).
pub(crate) fn has_webgpu() -> bool {
    js_sys::Reflect::has(&window().navigator(), &"gpu".into()).unwrap_or(false)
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
