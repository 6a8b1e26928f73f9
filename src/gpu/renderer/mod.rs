//! The hair renderer: deep opacity shadows from a key light (and, under
//! the studio rig, from its rim), then the backdrop, the heads and
//! camera-facing hair ribbons, blended without sorting and composited per
//! MSAA sample.
//!
//! ```text
//!  pass 1  head shadow    heads from the light                   -> Depth32Float 1024²       shadows.rs
//!  pass 2  hair depth     hair ribbons facing the light          -> Depth32Float 1024²       (first hair)
//!  pass 3  deep opacity   hair ribbons, additive                 -> 2 Rgba16Float 1024², 8 layers
//!          (passes 1-3 again for the studio's rim: layer 1 of the same maps, its 256² corner)
//!  pass 4  opaque         backdrop, heads (4x MSAA)              -> colour, depth (per sample) head.rs
//!  pass 5  hair           ribbons, weighted blended OIT (4x MSAA) -> Rgba16Float sums, R16Float product  strands.rs
//!  pass 6  composite      hair over the opaque colour, per sample -> MSAA resolve -> final   composite.rs
//! ```
//!
//! Where things are: each file imports only files listed above it (in
//! brackets, those of this folder), and this one only declares and
//! re-exports them.
//!
//! ```text
//!  settings.rs   RenderSettings, Camera, DrawnStrands: what a frame is asked for
//!  readback.rs   read_texture: an image back from the GPU
//!  pipeline.rs   the phases, formats, bind group layouts, the one pipeline builder
//!  shadows.rs    the light's projection and maps                  (settings, pipeline)
//!  strands.rs    the ribbons, a pipeline per phase: strands.wgsl  (settings, pipeline)
//!  head.rs       the heads and the backdrop: head.wgsl            (pipeline)
//!  composite.rs  the camera's targets, the resolve: composite.wgsl (pipeline)
//!  uniforms.rs   frame_uniforms, the constants of the look        (settings, shadows, strands)
//!  objects.rs    the Renderer: its GPU objects, what a viewer sets (all of the above)
//!  passes.rs     impl Renderer: the six passes, the image read    (objects, composite, pipeline, ...)
//!  fallback.rs   the WebGL2 renderer: fallback.wgsl               (head, uniforms, pipeline, ...)
//! ```
//!
//! The shaders share their pieces the same way: Kajiya-Kay in
//! `shaders/shading/kajiya_kay.wgsl` and the fibre's lobes in
//! `shaders/shading/fibre.wgsl` (their Rust mirror in `crate::shading`),
//! the ribbon's expansion in `shaders/shared/ribbon.wgsl`, the full-screen
//! triangle in `shaders/shared/fullscreen.wgsl`; the structs shared with
//! WGSL are in `crate::layout`, the bindings in `crate::gpu::bindings`.
//!
//! Hair is a translucent mass of fibres far thinner than a pixel. Each
//! ribbon is drawn at least [`DEFAULT_MIN_PIXEL_WIDTH`] pixels wide and its
//! fragments carry the fraction of that width the strand really covers as
//! alpha; weighted blended order-independent transparency (McGuire and
//! Bavoil 2013) sums them in any order, with weights that fall off with
//! depth so the outer hair dominates. One pass, no sorting, cost linear in
//! the fragments drawn: the coverage of a pixel then matches a supersampled
//! render instead of every strand covering whole samples (see `hairmesh aa`).
//! The shadow passes weight each fragment by the width it really covers,
//! so opacity stays physically proportioned.
//!
//! Hair vertices are pulled from the generator's storage buffer; nothing is
//! copied through the CPU. Each pass draws the hair with one draw per level
//! of detail (at most [`crate::lod::MAX_LEVELS`]) and the heads with one
//! instanced draw, whatever the number of characters: per-character
//! colours, widths and head transforms come from storage and instance
//! buffers.

mod composite;
pub mod fallback;
mod head;
mod objects;
mod passes;
mod pipeline;
mod readback;
mod settings;
mod shadows;
mod strands;
mod uniforms;

pub use self::composite::FrameTargets;
pub use self::objects::Renderer;
pub use self::pipeline::COLOR_FORMAT;
pub use self::readback::read_texture;
pub use self::settings::{Camera, DrawnStrands, RenderSettings, DEFAULT_MIN_PIXEL_WIDTH};
pub use self::shadows::SHADOW_MAP_SIZE;
pub use self::strands::{level_shadow_stride, shadow_stride};
pub use self::uniforms::{frame_uniforms, skin_albedo};
pub use crate::camera::LightDirection;
pub use crate::layout::{DrawUniform, FrameUniforms, HeadInstance, HeadVertex};
pub use crate::shading::srgb_to_linear;
