//! The browser side: the wasm entry points, the page's JavaScript API, the
//! eframe app that draws a viewer, and the small bits of DOM it touches
//! (URL hash, local storage, downloads, clipboard). The viewer's state and
//! overlay are in [`crate::app`] (compiled and tested natively).
//!
//! **Viewers on a page.** One wasm module runs every viewer of a page:
//! the full viewer of `index.html` ([`start`]: its look lives in the URL
//! hash and local storage) and any number of embedded ones
//! ([`start_embedded`], what `<hairmesh-viewer>` elements of
//! `hairmesh-embed.js` call: the look comes from the element's attributes
//! and every change goes back to the element as an event, never into the
//! page's URL). Each is a `Page` (its canvas and what the page's script
//! and the viewer hand each other), named by the number the start returned,
//! which every other entry point takes.
//!
//! **One device.** The viewers share one WebGPU device (WebGPU lets one
//! device draw into many canvases): the first start creates it, the others
//! reuse it. When it is lost (a driver reset, a GPU process crash, out of
//! memory) every viewer is torn down and started again on a new one; the
//! looks survive because each viewer's look is where a starting viewer
//! reads it (the URL hash, or the element's last change).
//!
//! **Layers.** Each file imports only files below it (besides
//! [`crate::app`] and [`crate::gpu`]); this one only declares them:
//!
//! ```text
//!  entry ──────────┐    the #[wasm_bindgen] functions, the page's viewers, the shared device
//!    │             │
//!  viewer ───┐     │    the eframe app: state, overlay, camera input, frames
//!    │       │     │
//!  backend   page ◄┘    how a frame is drawn (WebGPU or the WebGL2 fallback, one trait);
//!                       a viewer's canvas and what it and the page's script hand each other
//! ```

mod backend;
mod entry;
mod page;
mod viewer;

pub use entry::{
    current_preset, devices_created, frame_stats, load_file, load_preset_text, request_download,
    request_fit, simulate_device_loss, start, start_embedded,
};
