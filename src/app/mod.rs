//! The viewer: its state and the egui overlay (compiled and tested
//! natively), and on the web the eframe app that draws the hair with the
//! same renderer as the CLI.
//!
//! ```text
//!  URL hash / local storage / dropped file ─> ViewerState ─> ui::overlay (egui)
//!                                               │ changed look       │ camera drag, wheel, pinch
//!                                               ▼                    ▼
//!                                    GpuGenerator (strands)    Renderer (texture in the panel)
//! ```

pub mod downloads;
pub mod params;
pub mod state;
pub mod ui;
pub mod url;

#[cfg(target_arch = "wasm32")]
pub mod viewer;
