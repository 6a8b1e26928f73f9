//! Writer for Cem Yuksel's cyHair `.hair` format (little-endian).
//!
//! Header (128 bytes): `"HAIR"`, u32 strand count, u32 total point count,
//! u32 array flags, u32 default segments, f32 default thickness, f32 default
//! transparency, f32 x3 default colour, 88-byte info string. The arrays
//! follow in flag order (1 segments, 2 points, 4 thickness, 8 transparency,
//! 16 colour), each only when its flag is set. All our strands have the same
//! segment count, so we write the default segment count and the points array
//! only; points are root first, at uniform steps of w.

use std::io::{self, Write};

pub const FLAG_SEGMENTS: u32 = 1;
pub const FLAG_POINTS: u32 = 2;
pub const HEADER_BYTES: usize = 128;
const INFO_BYTES: usize = 88;

/// Writes `strand_count` strands of `segments` segments each; `points` yields
/// their `(segments + 1) * strand_count` points strand by strand.
pub fn write_hair(
    out: &mut impl Write,
    strand_count: u32,
    segments: u32,
    thickness: f32,
    colour: [f32; 3],
    info: &str,
    points: impl Iterator<Item = [f32; 3]>,
) -> io::Result<()> {
    let total_points = strand_count as u64 * (segments as u64 + 1);
    let total_points = u32::try_from(total_points)
        .map_err(|_| io::Error::new(io::ErrorKind::InvalidInput, "too many points for .hair"))?;
    let mut header = Vec::with_capacity(HEADER_BYTES);
    header.extend_from_slice(b"HAIR");
    header.extend_from_slice(&strand_count.to_le_bytes());
    header.extend_from_slice(&total_points.to_le_bytes());
    header.extend_from_slice(&FLAG_POINTS.to_le_bytes());
    header.extend_from_slice(&segments.to_le_bytes());
    header.extend_from_slice(&thickness.to_le_bytes());
    header.extend_from_slice(&1.0f32.to_le_bytes());
    for c in colour {
        header.extend_from_slice(&c.to_le_bytes());
    }
    let mut info_bytes = [0u8; INFO_BYTES];
    let text = info.as_bytes();
    let n = text.len().min(INFO_BYTES - 1);
    info_bytes[..n].copy_from_slice(&text[..n]);
    header.extend_from_slice(&info_bytes);
    debug_assert_eq!(header.len(), HEADER_BYTES);
    out.write_all(&header)?;
    let mut written = 0u64;
    let mut buffer = Vec::with_capacity(1 << 16);
    for point in points {
        for c in point {
            buffer.extend_from_slice(&c.to_le_bytes());
        }
        written += 1;
        if buffer.len() >= 1 << 16 {
            out.write_all(&buffer)?;
            buffer.clear();
        }
    }
    out.write_all(&buffer)?;
    if written != total_points as u64 {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            format!("expected {total_points} points, got {written}"),
        ));
    }
    Ok(())
}
