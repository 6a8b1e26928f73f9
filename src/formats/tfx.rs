//! AMD TressFX `.tfx` grooms (binary, little-endian), as AMD's
//! `TressFXFileFormat.h` (`TressFXTFXFileHeader`) lays them out, and the
//! real-time pipelines that ship their hair in it (TressFX samples,
//! frostbitten-hair-webgpu) write them:
//!
//! ```text
//! f32 version
//! u32 strand count            (guide strands; every strand is read)
//! u32 vertices per strand     (the same for every strand; 4..64 in AMD's tools)
//! u32 offset of positions     f32x4 [strands x vertices]: x, y, z, w (w: 0 pins the vertex)
//! u32 offset of strand uv     (not read)
//! u32 offset of vertex uv     (not read)
//! u32 offset of thickness     f32 [strands]: a relative scale, not a width (not read)
//! u32 offset of vertex colour (not read)
//! u32 reserved [32]
//! ```
//!
//! TressFX records no units or up axis: a groom is taken as Y-up
//! centimetres (`--up`, `--scale` say otherwise). Every size is checked
//! against the file's length before anything is allocated.

use super::groom::{Groom, GroomError};
use glam::Vec3;

/// The header's size: eight 4-byte fields and 32 reserved.
pub const HEADER_BYTES: usize = 4 * (8 + 32);
/// Most vertices per strand read (AMD's tools write 4 to 64).
pub const MAX_VERTICES_PER_STRAND: u32 = 1024;

/// Reads a `.tfx` file.
pub fn read_tfx(bytes: &[u8]) -> Result<Groom, GroomError> {
    if bytes.len() < HEADER_BYTES {
        return Err(format!(
            "{} bytes: shorter than the {HEADER_BYTES}-byte TressFX header",
            bytes.len()
        )
        .into());
    }
    let word = |i: usize| u32::from_le_bytes(bytes[4 * i..4 * i + 4].try_into().expect("4 bytes"));
    let version = f32::from_bits(word(0));
    let (strands, per_strand, offset) = (word(1), word(2), word(3) as usize);
    if !(version.is_finite() && (0.1..100.0).contains(&version)) {
        return Err(format!(
            "the version is {version}: not a TressFX file (the first 4 bytes are a small version number)"
        )
        .into());
    }
    if version >= 5.0 {
        return Err(
            format!("TressFX version {version}: this reads the layout of versions 1 to 4").into(),
        );
    }
    if !(2..=MAX_VERTICES_PER_STRAND).contains(&per_strand) {
        return Err(format!(
            "{per_strand} vertices per strand: TressFX strands have 2 to {MAX_VERTICES_PER_STRAND}"
        )
        .into());
    }
    if strands == 0 {
        return Err("the header says 0 strands".into());
    }
    let points = strands as u64 * per_strand as u64;
    let end = offset as u64 + points * 16;
    if offset < HEADER_BYTES {
        return Err(format!(
            "the positions' offset is {offset}: inside the {HEADER_BYTES}-byte header, where no positions are"
        )
        .into());
    }
    if end > bytes.len() as u64 {
        return Err(format!(
            "{strands} strands of {per_strand} vertices need {} bytes of positions at offset {offset}, but the file has {} bytes",
            points * 16,
            bytes.len()
        )
        .into());
    }
    let positions = &bytes[offset..end as usize];
    let float = |i: usize| f32::from_le_bytes(positions[4 * i..4 * i + 4].try_into().expect("4"));
    let points: Vec<Vec3> = (0..points as usize)
        .map(|p| Vec3::new(float(4 * p), float(4 * p + 1), float(4 * p + 2)))
        .collect();
    let counts = vec![per_strand; strands as usize];
    let mut groom = Groom::new("TressFX", points, counts, None)?;
    groom.notes.push(format!(
        "TressFX {version}: {strands} strands of {per_strand} vertices; uv, thickness and colour arrays are not read"
    ));
    Ok(groom)
}

/// Writes strands of equal vertex counts as a `.tfx` file (for tests and
/// for pipelines that read TressFX): positions with w = 0 at roots, 1 elsewhere.
pub fn write_tfx(points: &[Vec3], per_strand: u32) -> Vec<u8> {
    let strands = points.len() as u32 / per_strand.max(1);
    let mut bytes = Vec::with_capacity(HEADER_BYTES + points.len() * 16);
    for field in [4.0f32.to_bits(), strands, per_strand, HEADER_BYTES as u32] {
        bytes.extend_from_slice(&field.to_le_bytes());
    }
    bytes.resize(HEADER_BYTES, 0);
    for (i, p) in points.iter().enumerate() {
        let w = if (i as u32).is_multiple_of(per_strand) {
            0.0f32
        } else {
            1.0
        };
        for c in [p.x, p.y, p.z, w] {
            bytes.extend_from_slice(&c.to_le_bytes());
        }
    }
    bytes
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_what_it_writes_and_refuses_what_does_not_fit() {
        let points: Vec<Vec3> = (0..8)
            .map(|i| Vec3::new(i as f32, -(i % 4) as f32, 0.5))
            .collect();
        let bytes = write_tfx(&points, 4);
        let groom = read_tfx(&bytes).unwrap();
        assert_eq!(groom.counts, vec![4, 4]);
        assert_eq!(groom.points, points);
        assert_eq!(groom.format, "TressFX");
        let cases: Vec<(Vec<u8>, &str)> = vec![
            (
                bytes[..100].to_vec(),
                "shorter than the 160-byte TressFX header",
            ),
            (
                bytes[..bytes.len() - 1].to_vec(),
                "need 128 bytes of positions at offset 160",
            ),
            (
                {
                    let mut b = bytes.clone();
                    b[8..12].copy_from_slice(&1u32.to_le_bytes());
                    b
                },
                "1 vertices per strand",
            ),
            (
                {
                    let mut b = bytes.clone();
                    b[4..8].copy_from_slice(&u32::MAX.to_le_bytes());
                    b
                },
                "4294967295 strands of 4 vertices need",
            ),
            (
                {
                    let mut b = bytes.clone();
                    b[12..16].copy_from_slice(&8u32.to_le_bytes());
                    b
                },
                "the positions' offset is 8: inside the 160-byte header",
            ),
            (
                {
                    let mut b = bytes.clone();
                    b[0..4].copy_from_slice(b"HAIR");
                    b
                },
                "not a TressFX file",
            ),
        ];
        for (bytes, expected) in cases {
            let e = read_tfx(&bytes).unwrap_err();
            assert!(e.contains(expected), "{e:?} should say {expected:?}");
        }
    }
}
