//! Cem Yuksel's cyHair `.hair` format (little-endian): writer and reader.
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
//!
//! The reader ([`read_hair`]) takes any valid file: the segments array or
//! the default segment count, the thickness array or the default
//! thickness, and skips (with a note) the transparency and colour arrays,
//! since the look's shading colours a drawn groom.

use super::export::StrandExport;
use super::groom::{Groom, GroomError};
use glam::Vec3;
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

/// Reads a `.hair` file (see the module docs).
pub fn read_hair(bytes: &[u8]) -> Result<Groom, GroomError> {
    if bytes.len() < HEADER_BYTES {
        return Err(format!(
            "truncated: {} bytes, shorter than the {HEADER_BYTES}-byte cyHair header",
            bytes.len()
        )
        .into());
    }
    if &bytes[0..4] != b"HAIR" {
        return Err("not a cyHair file: it does not start with \"HAIR\"".into());
    }
    let word = |at: usize| u32::from_le_bytes(bytes[at..at + 4].try_into().expect("4 bytes"));
    let (strands, points, flags, default_segments) = (word(4), word(8), word(12), word(16));
    let default_thickness = f32::from_bits(word(20));
    let known = FLAG_SEGMENTS | FLAG_POINTS | FLAG_THICKNESS | FLAG_TRANSPARENCY | FLAG_COLOR;
    if flags & !known != 0 {
        return Err(format!("unknown array flags {:#x} in the header", flags & !known).into());
    }
    if flags & FLAG_POINTS == 0 {
        return Err("the file has no points array (flag 2 is not set)".into());
    }
    // Array sizes in bytes, in file order; checked before anything is allocated.
    let (n, p) = (strands as u64, points as u64);
    let arrays = [
        (FLAG_SEGMENTS, "segments", 2 * n),
        (FLAG_POINTS, "points", 12 * p),
        (FLAG_THICKNESS, "thickness", 4 * p),
        (FLAG_TRANSPARENCY, "transparency", 4 * p),
        (FLAG_COLOR, "colour", 12 * p),
    ];
    let mut at = HEADER_BYTES as u64;
    let mut offsets = [None; 5];
    for (slot, &(flag, name, size)) in arrays.iter().enumerate() {
        if flags & flag == 0 {
            continue;
        }
        if at + size > bytes.len() as u64 {
            return Err(format!(
                "truncated: the {name} array of {strands} strands and {points} points needs bytes {at}..{}, the file has {}",
                at + size,
                bytes.len()
            ).into());
        }
        offsets[slot] = Some(at as usize);
        at += size;
    }
    let floats = |offset: usize, count: usize| {
        bytes[offset..offset + 4 * count]
            .chunks_exact(4)
            .map(|c| f32::from_le_bytes(c.try_into().expect("4 bytes")))
    };
    if offsets[0].is_none() && n * (default_segments as u64 + 1) != p {
        return Err(format!(
            "the strands' point counts add up to {} ({strands} strands of {} points), but there are {points} points",
            n * (default_segments as u64 + 1),
            default_segments as u64 + 1
        ).into());
    }
    let counts: Vec<u32> = match offsets[0] {
        Some(offset) => bytes[offset..offset + 2 * strands as usize]
            .chunks_exact(2)
            .map(|c| u16::from_le_bytes([c[0], c[1]]) as u32 + 1)
            .collect(),
        None => vec![default_segments.saturating_add(1); strands as usize],
    };
    let mut point_values = floats(offsets[1].expect("points are present"), 3 * points as usize);
    let positions: Vec<Vec3> = (0..points)
        .map(|_| {
            let mut next = || point_values.next().expect("sized above");
            Vec3::new(next(), next(), next())
        })
        .collect();
    let widths = Some(match offsets[2] {
        Some(offset) => floats(offset, points as usize).collect(),
        None => vec![default_thickness; points as usize],
    });
    let mut groom = Groom::new("cyHair", positions, counts, widths)?;
    if at < bytes.len() as u64 {
        groom.notes.push(format!(
            "{} bytes after the last array ignored",
            bytes.len() as u64 - at
        ));
    }
    for (flag, what) in [(FLAG_TRANSPARENCY, "transparency"), (FLAG_COLOR, "colour")] {
        if flags & flag != 0 {
            groom.notes.push(format!(
                "the file's {what} array is not drawn: the look's shading colours the strands"
            ));
        }
    }
    Ok(groom)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A file of `counts` strands (segments array when `with_segments`),
    /// straight down from x = strand index.
    fn file(counts: &[u16], with_segments: bool, thickness: Option<f32>) -> Vec<u8> {
        let points: u32 = counts.iter().map(|&s| s as u32 + 1).sum();
        let mut flags = FLAG_POINTS;
        if with_segments {
            flags |= FLAG_SEGMENTS;
        }
        if thickness.is_some() {
            flags |= FLAG_THICKNESS;
        }
        let mut out = b"HAIR".to_vec();
        for word in [counts.len() as u32, points, flags, counts[0] as u32] {
            out.extend_from_slice(&word.to_le_bytes());
        }
        for f in [0.02f32, 0.0, 0.1, 0.1, 0.1] {
            out.extend_from_slice(&f.to_le_bytes());
        }
        out.resize(HEADER_BYTES, 0);
        if with_segments {
            for s in counts {
                out.extend_from_slice(&s.to_le_bytes());
            }
        }
        for (strand, &s) in counts.iter().enumerate() {
            for k in 0..=s {
                for f in [strand as f32, -(k as f32), 0.0] {
                    out.extend_from_slice(&f.to_le_bytes());
                }
            }
        }
        if let Some(t) = thickness {
            for _ in 0..points {
                out.extend_from_slice(&t.to_le_bytes());
            }
        }
        out
    }

    #[test]
    fn reads_the_segments_array_or_the_default_and_the_default_thickness() {
        let groom = read_hair(&file(&[3, 1, 2], true, None)).unwrap();
        assert_eq!(groom.counts, vec![4, 2, 3]);
        assert_eq!(groom.points[4], Vec3::new(1.0, 0.0, 0.0));
        assert_eq!(groom.widths.as_ref().unwrap()[0], 0.02);
        let groom = read_hair(&file(&[2, 2], false, Some(0.5))).unwrap();
        assert_eq!(groom.counts, vec![3, 3]);
        assert_eq!(groom.widths.unwrap(), vec![0.5; 6]);
    }

    #[test]
    fn broken_files_get_one_clear_error_each() {
        let good = file(&[3, 1, 2], true, None);
        let mut nan = good.clone();
        nan[HEADER_BYTES + 6 + 4..HEADER_BYTES + 6 + 8].copy_from_slice(&f32::NAN.to_le_bytes());
        let mut counts = good.clone();
        counts[8..12].copy_from_slice(&10u32.to_le_bytes());
        let mut no_points = good.clone();
        no_points[12..16].copy_from_slice(&FLAG_SEGMENTS.to_le_bytes());
        let cases: [(&[u8], &str); 6] = [
            (&good[..good.len() - 3], "truncated: the points array"),
            (&good[..40], "shorter than the 128-byte cyHair header"),
            (b"HAIX-not-a-hair-file-but-long-enough-for-a-header-of-128-bytes-xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx", "does not start with \"HAIR\""),
            (&nan, "point 0 of strand 0 is [0.0, NaN, 0.0]"),
            (&counts[..], "truncated"),
            (&no_points, "no points array"),
        ];
        for (bytes, expected) in cases {
            let e = read_hair(bytes).unwrap_err();
            assert!(e.contains(expected), "{e:?} should say {expected:?}");
        }
        // Counts that do not add up, in a file long enough for its header's totals.
        let mut short_counts = good.clone();
        short_counts[HEADER_BYTES..HEADER_BYTES + 2].copy_from_slice(&1u16.to_le_bytes());
        let e = read_hair(&short_counts).unwrap_err();
        assert!(e.contains("add up to 7, but there are 9 points"), "{e}");
    }
}
