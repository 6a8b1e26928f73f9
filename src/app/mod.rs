//! The viewer: its state, the egui overlay, its URL form and its
//! downloads, compiled and tested natively. On the web the eframe app that
//! draws the hair with the same renderer as the CLI (`crate::web`, built
//! for wasm only) sits on top of these.
//!
//! ```text
//!  URL hash / local storage / dropped file ─> ViewerState ─> ui::overlay (egui)
//!                                               │ changed look       │ camera drag, wheel, pinch
//!                                               ▼                    ▼
//!                                    GpuGenerator (strands)    Renderer (texture in the panel)
//! ```

pub mod detail;
pub mod downloads;
pub mod params;
pub mod state;
pub mod ui;
pub mod url;
