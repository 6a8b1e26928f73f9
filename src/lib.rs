//! hairmesh: real-time strand hair generated from hair meshes.
//!
//! Data flow (each box a module):
//!
//! ```text
//!  hairmesh (HairMesh: root layer + L layers, uv, w)      preset (Preset JSON)
//!        │                                                    │
//!        └──────────────► strands::GeneratorInputs ◄──────────┘
//!                         (flat arrays, tip texture, params)
//!                                   │
//!           strands::generate (CPU reference, mirrors the WGSL kernel)
//!                                   │
//!                          StrandVertex buffer ──► formats (.hair, .usda export)
//!   formats (.hair, .usda grooms in; .obj hair meshes in and out)
//! ```
//!
//! * [`hairmesh`]: the hair mesh model, its validation, its JSON format, its
//!   evaluation (corner curves through the layers, points inside a bundle) and
//!   the built-in hair meshes fitted to the built-in [`head`]. It depends on
//!   neither strands nor styling: data flows hairmesh -> strands -> style.
//! * [`style`]: the five styling operations of the paper's supplement.
//! * [`noise`] and [`hash`]: Improved Noise and integer hashing, bit-for-bit
//!   the same as the WGSL in `shaders/shared/`.
//! * [`strands`]: root sampling, interpolation through the layers, styling
//!   frame, styling and tangents.
//! * [`preset`]: the look as JSON, with the keys shared by the CLI and the URL.
//! * [`scene`]: one character or a crowd, and the animation of hair meshes.
//! * [`shading`]: fibre shading (R, TT, TRT, multiple scattering) and hair colour
//!   from melanin, the CPU twin of `shaders/shading/fibre.wgsl`.
//! * [`lod`]: which strands of which bundle a frame draws, with how many vertices.
//! * [`formats`]: grooms out and in (cyHair `.hair`, USD `.usda`), hair meshes as OBJ.
//! * [`fit`]: a hair mesh and a preset fitted to an existing groom.

pub mod app;
pub mod camera;
pub mod error;
pub mod files;
pub mod fit;
pub mod formats;
pub mod hairmesh;
pub mod hash;
pub mod head;
pub mod json;
pub mod layout;
pub mod lod;
pub mod math;
pub mod noise;
pub mod preset;
pub mod scene;
pub mod shading;
pub mod strands;
pub mod style;

pub mod gpu;
#[cfg(not(target_arch = "wasm32"))]
pub mod headless;

#[cfg(not(target_arch = "wasm32"))]
pub mod aa;
#[cfg(not(target_arch = "wasm32"))]
pub mod bench;
#[cfg(not(target_arch = "wasm32"))]
pub mod cli;
#[cfg(target_arch = "wasm32")]
pub mod web;
