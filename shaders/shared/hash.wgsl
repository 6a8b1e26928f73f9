// Integer hashing for per-strand random numbers. Mirrors src/hash.rs bit for bit.

fn pcg_hash(input: u32) -> u32 {
    let state = input * 747796405u + 2891336453u;
    let word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

fn hash2(a: u32, b: u32) -> u32 {
    return pcg_hash(pcg_hash(a) ^ b);
}

fn unit_float(bits: u32) -> f32 {
    return f32(bits >> 8u) * (1.0 / 16777216.0);
}

// Random streams: keep in sync with `Stream` in src/hash.rs.
const STREAM_FUZZ_AMPLITUDE: u32 = 0x9E3779B9u;
const STREAM_FUZZ_ANGLE: u32 = 0x85EBCA6Bu;
const STREAM_CLUMP_MEMBERSHIP: u32 = 0xC2B2AE35u;
const STREAM_SHADING: u32 = 0x27D4EB2Fu;

fn strand_random(strand_key: u32, stream: u32) -> f32 {
    return unit_float(hash2(strand_key, stream));
}
