//! Integer hashing for per-strand random numbers, bit-exact on CPU and GPU.
//!
//! Uses the PCG hash recommended by Jarzynski and Olano ("Hash Functions for
//! GPU Rendering", JCGT 2020): wrapping 32-bit integer arithmetic only, so
//! `shaders/shared/hash.wgsl` reproduces every bit. Floats are made from the
//! top 24 bits, which f32 represents exactly.

/// One round of the PCG-RXS-M-XS hash.
#[inline]
pub fn pcg_hash(input: u32) -> u32 {
    let state = input.wrapping_mul(747_796_405).wrapping_add(2_891_336_453);
    let word = ((state >> ((state >> 28) + 4)) ^ state).wrapping_mul(277_803_737);
    (word >> 22) ^ word
}

/// Hashes two words into one (order matters).
#[inline]
pub fn hash2(a: u32, b: u32) -> u32 {
    pcg_hash(pcg_hash(a) ^ b)
}

/// A float in [0, 1) from the top 24 bits of `bits`.
#[inline]
pub fn unit_float(bits: u32) -> f32 {
    (bits >> 8) as f32 * (1.0 / 16_777_216.0)
}

/// Streams of random numbers attached to a strand. Each stream is a separate
/// constant so that, for example, the fuzz angle and clump membership of a
/// strand are independent.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u32)]
pub enum Stream {
    FuzzAmplitude = 0x9E37_79B9,
    FuzzAngle = 0x85EB_CA6B,
    ClumpMembership = 0xC2B2_AE35,
    Shading = 0x27D4_EB2F,
}

/// The random number of `stream` for a strand identified by `strand_key`.
#[inline]
pub fn strand_random(strand_key: u32, stream: Stream) -> f32 {
    unit_float(hash2(strand_key, stream as u32))
}
