//! USC-HairSalon `.data` grooms (binary, little-endian), the format of the
//! dataset of Hu et al. 2015 ("Single-view hair modeling using a hairstyle
//! database") and of the hundreds of hairstyles published in it:
//!
//! ```text
//! i32 strand count
//! per strand: i32 vertex count, then f32 x, y, z per vertex
//! ```
//!
//! The dataset's hairstyles are Y-up metres around its own head model, so
//! a `.data` groom is taken as Y-up, 100 cm per unit (`--up`, `--scale`
//! say otherwise). Its strands of a single vertex (the dataset pads bald
//! regions with them) are dropped with a note, as every reader does. Every
//! count is checked against the bytes left before anything is allocated.

use super::groom::{Groom, GroomError};
use glam::Vec3;

/// Centimetres per unit the dataset's files are in (metres).
pub const CM_PER_UNIT: f32 = 100.0;

/// Reads a `.data` file.
pub fn read_data(bytes: &[u8]) -> Result<Groom, GroomError> {
    let mut at = 0usize;
    let int = |at: &mut usize, what: &dyn Fn() -> String| -> Result<i32, GroomError> {
        let field = bytes.get(*at..*at + 4).ok_or_else(|| {
            format!(
                "the file ends at byte {} in {} (truncated?)",
                bytes.len(),
                what()
            )
        })?;
        *at += 4;
        Ok(i32::from_le_bytes(field.try_into().expect("4 bytes")))
    };
    let strands = int(&mut at, &|| "the strand count".into())?;
    // A strand takes at least its 4-byte count.
    if strands <= 0 || strands as u64 * 4 > (bytes.len() - at) as u64 {
        return Err(format!(
            "the strand count is {strands}, but {} bytes follow (a strand takes at least 4): not a USC-HairSalon .data file",
            bytes.len() - at
        )
        .into());
    }
    let mut counts = Vec::with_capacity(strands as usize);
    let mut points = Vec::new();
    for strand in 0..strands {
        let n = int(&mut at, &|| format!("strand {strand}'s vertex count"))?;
        let left = (bytes.len() - at) as u64;
        if n < 0 || n as u64 * 12 > left {
            return Err(format!(
                "strand {strand} has {n} vertices, but {left} bytes are left (12 a vertex)"
            )
            .into());
        }
        let floats = &bytes[at..at + 12 * n as usize];
        at += floats.len();
        points.extend(floats.chunks_exact(12).map(|v| {
            let f = |k: usize| f32::from_le_bytes(v[4 * k..4 * k + 4].try_into().expect("4"));
            Vec3::new(f(0), f(1), f(2))
        }));
        counts.push(n as u32);
    }
    if at != bytes.len() {
        return Err(format!(
            "{} bytes follow the last of {strands} strands: not a USC-HairSalon .data file",
            bytes.len() - at
        )
        .into());
    }
    let empty = counts.iter().filter(|&&c| c == 0).count();
    let kept: Vec<u32> = counts.into_iter().filter(|&c| c > 0).collect();
    let mut groom = Groom::new("USC-HairSalon", points, kept, None)?;
    groom.assumed_meters_per_unit = Some(f64::from(CM_PER_UNIT) / 100.0);
    if empty > 0 {
        groom
            .notes
            .push(format!("{empty} strands of no vertices dropped"));
    }
    Ok(groom)
}

/// Writes strands as a `.data` file (for tests, and for tools that read
/// the dataset's format).
pub fn write_data(points: &[Vec3], counts: &[u32]) -> Vec<u8> {
    let mut bytes = Vec::with_capacity(4 + 4 * counts.len() + 12 * points.len());
    bytes.extend_from_slice(&(counts.len() as i32).to_le_bytes());
    let mut first = 0usize;
    for &n in counts {
        bytes.extend_from_slice(&(n as i32).to_le_bytes());
        for p in &points[first..first + n as usize] {
            for c in [p.x, p.y, p.z] {
                bytes.extend_from_slice(&c.to_le_bytes());
            }
        }
        first += n as usize;
    }
    bytes
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_what_it_writes_and_refuses_what_does_not_fit() {
        let points: Vec<Vec3> = (0..6)
            .map(|i| Vec3::new(0.1 * i as f32, -0.2, 0.0))
            .collect();
        let bytes = write_data(&points, &[3, 1, 2]);
        let groom = read_data(&bytes).unwrap();
        // The single-vertex strand is dropped, as Groom::new drops them.
        assert_eq!(groom.counts, vec![3, 2]);
        assert_eq!(groom.points.len(), 5);
        assert_eq!(groom.points[3], points[4]);
        let cases: Vec<(Vec<u8>, &str)> = vec![
            (vec![1, 0], "the file ends at byte 2 in the strand count"),
            (
                bytes[..bytes.len() - 1].to_vec(),
                "strand 2 has 2 vertices, but 23 bytes are left",
            ),
            (
                [&bytes[..], &[0u8]].concat(),
                "1 bytes follow the last of 3 strands",
            ),
            (
                {
                    let mut b = bytes.clone();
                    b[0..4].copy_from_slice(&i32::MAX.to_le_bytes());
                    b
                },
                "the strand count is 2147483647",
            ),
            (
                {
                    let mut b = bytes.clone();
                    b[4..8].copy_from_slice(&(-3i32).to_le_bytes());
                    b
                },
                "strand 0 has -3 vertices",
            ),
        ];
        for (bytes, expected) in cases {
            let e = read_data(&bytes).unwrap_err();
            assert!(e.contains(expected), "{e:?} should say {expected:?}");
        }
    }
}
