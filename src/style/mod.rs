//! The five procedural styling operations of the supplement, one file each,
//! with the parameters of its Table 1 (field names are the preset keys).
//!
//! Each operation is a pure function of a strand point's texture-space
//! coordinates (u, v, w), the strand's random numbers and its parameters; it
//! returns a perturbation. Fuzz, frizz, kink and curl return it in the
//! styling frame (u-hat, v-hat, w-hat) of the point; clumping returns an
//! object-space offset toward the clump's reference strand. The generator
//! ([`crate::generate`]) calls them in the order clump, then the four
//! perturbations, and never for the root vertex.
//!
//! Mirrors `shaders/styling/*.wgsl` file for file and function for function.
//!
//! All amplitudes and the clump thickness are lengths in the hair mesh's unit
//! (centimetres); exponents and frequencies are unitless (frequencies count
//! noise cells per unit of uv or w).

pub mod clump;
pub mod curl;
pub mod frizz;
pub mod fuzz;
pub mod kink;

pub use clump::Clump;
pub use curl::Curl;
pub use frizz::Frizz;
pub use fuzz::Fuzz;
pub use kink::Kink;
