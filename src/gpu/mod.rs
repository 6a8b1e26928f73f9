//! The GPU side, on wgpu: the same code natively (Vulkan; lavapipe on a
//! machine without a GPU) and in the browser (WebGPU).
//!
//! ```text
//!  Scene ──upload──> SceneData [characters, mesh_vertices, faces, first_strand, tip_texture]
//!  per frame: pose + LOD plan ──> bundles[]
//!                                   │  generate.wgsl, one invocation per drawn strand, all characters
//!                                   ▼
//!                          strand_vertices (storage)  ──readback──> Vec<StrandVertex> (export, tests)
//!                                   │  pulled by the vertex shader, never copied
//!                                   ▼
//!  light view:  opacity pass (strands.wgsl) ──> deep opacity map (4 layers)
//!  camera view: head (head.wgsl) + ribbons (strands.wgsl), MSAA 4x ──> image
//! ```

pub mod bindings;
pub mod context;
pub mod frame;
pub mod generator;
pub mod groom;
pub mod renderer;
pub mod shaders;
pub mod simulation;

pub use context::{GpuContext, GpuError};
pub use frame::{FrameOptions, FrameStats, SceneFrame};
pub use generator::{GpuGenerator, GpuStrands, StrandMode};
pub use groom::GroomFrame;
pub use renderer::{Camera, RenderSettings, Renderer};
