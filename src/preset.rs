//! Style presets: the whole look as one JSON document.
//!
//! ```json
//! { "version": 1, "hair_mesh": "long",
//!   "strands": { "count": 100000, "segments": 32, "seed": 1, "width": 0.008 },
//!   "fuzz": { ... }, "frizz": { ... }, "kink": { ... }, "curl": { ... }, "clump": { ... },
//!   "shading": { "model": "physical", "melanin": 0.55, "melanin_redness": 0.3,
//!                "tint": [1, 1, 1], "roughness": 0.35, "cuticle_tilt": 2.0,
//!                "specular": 1.0, "variation": 0.3 } }
//! ```
//!
//! Keys are fixed and shared by preset files, `--set` on the CLI and the
//! viewer's URL and overlay; [`keys`] is their one table (name, field,
//! valid range, slider, symbol, tooltip). Every field has a default
//! (`#[serde(default)]`), so an older or partial file still loads; a key
//! this version does not know is an error that names it, never silently
//! dropped. Values are range-checked by [`Preset::validate`]
//! (`preset/validate.rs`), and the built-in looks are JSON overlays on the
//! default (`preset/builtins/*.json`). Nothing here reads files: callers
//! pass text.

mod builtins;
mod document;
mod error;
pub mod keys;
mod look;
mod validate;

pub use crate::shading::{linear_to_srgb, srgb_to_linear};
pub use builtins::{builtin_overlay, builtin_preset, builtin_presets, DEFAULT_PRESET};
pub use document::{flatten, key_template, preset_keys};
pub use error::{echoed, PresetError, MAX_ECHOED_CHARS};
pub use look::{
    Dynamics, Preset, Shading, ShadingModel, Strands, LARGE_STRAND_BYTES, MAX_CLUMP_GRID,
    MAX_CUTICLE_TILT, MAX_EXPONENT, MAX_FREQUENCY, MAX_LENGTH, MAX_SEGMENTS, MAX_STRANDS,
    MAX_SUBSTEPS, MAX_TOTAL_VERTICES, MIN_PRESET_VERSION, MIN_ROUGHNESS, PRESET_VERSION,
};
