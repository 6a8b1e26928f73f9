//! hairmesh: real-time strand hair generated from hair meshes.
//!
//! Modules are layered: each imports only modules in the rows below it
//! (`tests/structure.rs` checks that no two files import each other, at any
//! depth):
//!
//! ```text
//!  cli                 a file per subcommand
//!  aa                  anti-aliasing against a supersampled render
//!  headless  bench  web   the off-screen renderer (cli, aa, bench, tests);
//!                      the benchmark; the browser's page, viewer, entry points
//!  gpu  app            wgpu: generation kernel, renderer, frames; the viewer's
//!                      state, overlay, URL, downloads
//!  scene  fit          characters and crowds, animation; a hair mesh fitted to a groom
//!  formats             every file read or written, one extension table
//!  generate            the CPU generator, twin of shaders/generate.wgsl
//!  preset  lighting    the look as data and JSON (no file I/O), the one key
//!                      table; the lights and view transform of a frame
//!  camera  lod  style  views; level of detail; the five styling operations
//!  hairmesh  head      the hair mesh model and its evaluation; the built-in head
//!  error files hash json layout math noise shading   (import nothing of ours)
//! ```
//!
//! Data flows hairmesh -> generate -> style: a [`hairmesh::HairMesh`] and a
//! [`preset::Preset`] make [`generate::GeneratorInputs`] (flat arrays, the
//! tip texture, parameters), which [`generate::generate`] (the CPU
//! reference) and `shaders/generate.wgsl` (the GPU, [`gpu::GpuGenerator`])
//! turn into the same strand vertices, bit for bit up to float contraction.
//! Those go to the renderer ([`gpu::Renderer`]) or to a file
//! ([`formats::StrandExport`]).
//!
//! Errors are types, one per module ([`error`] says how).

pub mod app;
pub mod camera;
pub mod dynamics;
pub mod error;
pub mod files;
pub mod fit;
pub mod formats;
pub mod generate;
pub mod hairmesh;
pub mod hash;
pub mod head;
pub mod json;
pub mod layout;
pub mod lighting;
pub mod lod;
pub mod math;
pub mod noise;
pub mod preset;
pub mod scene;
pub mod shading;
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
