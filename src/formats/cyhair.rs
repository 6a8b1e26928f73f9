//! Writer for Cem Yuksel's cyHair `.hair` format (little-endian).
//!
//! Header (128 bytes): `"HAIR"`, u32 strand count, u32 total point count,
//! u32 array flags, u32 default segments, f32 default thickness, f32 default
//! transparency, f32 x3 default colour, 88-byte info string. The arrays
//! follow in flag order (1 segments, 2 points, 4 thickness, 8 transparency,
//! 16 colour), each only when its flag is set. All our strands have the same
//! segment count, so we write the default segment count and no segments
//! array; then the points (root first, at uniform steps of w), the
//! thickness of every point (the taper) and the colour of every point
//! (linear RGB), as [`super::StrandExport`] defines them.

use super::StrandExport;
use std::io::{self, Write};

pub const FLAG_SEGMENTS: u32 = 1;
pub const FLAG_POINTS: u32 = 2;
pub const FLAG_THICKNESS: u32 = 4;
pub const FLAG_TRANSPARENCY: u32 = 8;
pub const FLAG_COLOR: u32 = 16;
pub const HEADER_BYTES: usize = 128;
const INFO_BYTES: usize = 88;

/// Writes `strands` as a `.hair` file.
pub fn write_hair(out: &mut impl Write, strands: &StrandExport) -> io::Result<()> {
    let total_points = strands.strand_count as u64 * strands.points_per_strand() as u64;
    if total_points != strands.vertices.len() as u64 {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            format!(
                "expected {total_points} points, got {}",
                strands.vertices.len()
            ),
        ));
    }
    let total_points = u32::try_from(total_points)
        .map_err(|_| io::Error::new(io::ErrorKind::InvalidInput, "too many points for .hair"))?;
    let mut header = Vec::with_capacity(HEADER_BYTES);
    header.extend_from_slice(b"HAIR");
    header.extend_from_slice(&strands.strand_count.to_le_bytes());
    header.extend_from_slice(&total_points.to_le_bytes());
    header.extend_from_slice(&(FLAG_POINTS | FLAG_THICKNESS | FLAG_COLOR).to_le_bytes());
    header.extend_from_slice(&strands.segments.to_le_bytes());
    header.extend_from_slice(&strands.root_width.to_le_bytes());
    // Default transparency (no transparency array) and colour (overridden
    // by the colour array).
    header.extend_from_slice(&0.0f32.to_le_bytes());
    for c in [0.3f32, 0.2, 0.1] {
        header.extend_from_slice(&c.to_le_bytes());
    }
    let mut info_bytes = [0u8; INFO_BYTES];
    let text = strands.info.as_bytes();
    let n = text.len().min(INFO_BYTES - 1);
    info_bytes[..n].copy_from_slice(&text[..n]);
    header.extend_from_slice(&info_bytes);
    debug_assert_eq!(header.len(), HEADER_BYTES);
    out.write_all(&header)?;
    write_floats(out, strands.vertices.iter().flat_map(|v| v.position))?;
    write_floats(out, strands.vertices.iter().map(|v| strands.width(v)))?;
    write_floats(out, strands.vertices.iter().flat_map(|v| strands.colour(v)))
}

/// Writes `values` little-endian, in blocks.
fn write_floats(out: &mut impl Write, values: impl Iterator<Item = f32>) -> io::Result<()> {
    let mut buffer = Vec::with_capacity(1 << 16);
    for value in values {
        buffer.extend_from_slice(&value.to_le_bytes());
        if buffer.len() >= 1 << 16 {
            out.write_all(&buffer)?;
            buffer.clear();
        }
    }
    out.write_all(&buffer)
}
