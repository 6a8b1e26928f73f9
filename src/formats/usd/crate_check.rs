//! A binary USD (crate) file checked before openusd parses it.
//!
//! openusd 0.6 trusts a crate file's counts: it allocates what a section or
//! an array says it holds before reading it, so a count of 2^40 aborts the
//! process (an allocation no machine has) where it should be an error, and
//! crate versions before 0.4 reach a `todo!()`. This pass reads the
//! structure openusd will read, with nothing allocated from the file:
//!
//! * the bootstrap (magic, a version openusd reads: 0.4 to 0.12) and the
//!   table of sections (at most 64, each inside the file);
//! * each structural section's counts and compressed sizes against the
//!   section's bytes (LZ4 expands at most 255 times, the integer coding
//!   4 integers a byte);
//! * then, with openusd's own structural reader (its tables are small),
//!   every array value's element count against the bytes after it.
//!
//! [`MAX_EXPANSION`] bounds what a compressed count may claim, so that what
//! openusd allocates stays within that multiple of the file's size.

use super::quiet::quietly;
use openusd::usdc::CrateFile;
use std::io::Cursor;

crate::message_error!(
    /// What in a crate file openusd must not be given, on one line.
    CrateProblem
);

/// How many elements a compressed byte may stand for: LZ4's largest ratio
/// (255) times the integer coding's 4 integers a byte, rounded up.
pub const MAX_EXPANSION: u64 = 1024;

/// Why a crate file is refused, or `None` when openusd may read it.
pub fn check_crate(bytes: &[u8]) -> Result<(), CrateProblem> {
    let len = bytes.len() as u64;
    let word = |at: u64| -> Result<u64, CrateProblem> {
        let at_usize =
            usize::try_from(at).map_err(|_| CrateProblem::from("an offset past the file"))?;
        bytes
            .get(at_usize..at_usize.saturating_add(8))
            .map(|b| u64::from_le_bytes(b.try_into().expect("8 bytes")))
            .ok_or_else(|| format!("an offset ({at}) past the file's {len} bytes").into())
    };
    if bytes.len() < 32 {
        return Err(format!("{len} bytes: shorter than a crate file's header").into());
    }
    let (major, minor) = (bytes[8], bytes[9]);
    if major != 0 || !(4..=12).contains(&minor) {
        return Err(format!(
            "crate version {major}.{minor}.{}: openusd reads 0.4 to 0.12",
            bytes[10]
        )
        .into());
    }
    let toc = word(16)?;
    let sections = word(toc)?;
    if !(1..64).contains(&sections) {
        return Err(format!("the table of contents lists {sections} sections").into());
    }
    for index in 0..sections {
        let at = toc + 8 + index * 32;
        let name_bytes = bytes
            .get(at as usize..(at + 16) as usize)
            .ok_or(CrateProblem::from(
                "the table of contents runs past the file",
            ))?;
        let name: String = name_bytes
            .iter()
            .take_while(|&&b| b != 0)
            .map(|&b| b as char)
            .collect();
        let (start, size) = (word(at + 16)?, word(at + 24)?);
        if start.checked_add(size).is_none_or(|end| end > len) {
            return Err(format!(
                "section {name} ({size} bytes at {start}) runs past the file's {len} bytes"
            )
            .into());
        }
        check_section(&name, start, size, &word)
            .map_err(|problem| CrateProblem(format!("section {name}: {problem}")))?;
    }
    check_arrays(bytes)
}

/// The counts and compressed blocks at the start of one structural section.
fn check_section(
    name: &str,
    start: u64,
    size: u64,
    word: &dyn Fn(u64) -> Result<u64, CrateProblem>,
) -> Result<(), CrateProblem> {
    let end = start + size;
    let count = |at: u64, what: &str| -> Result<u64, CrateProblem> {
        let n = word(at)?;
        if n > size.saturating_mul(MAX_EXPANSION) {
            return Err(format!("{what} is {n}, more than {size} bytes can hold").into());
        }
        Ok(n)
    };
    // A compressed block: its size, then that many bytes, inside the section.
    let block = |at: u64| -> Result<u64, CrateProblem> {
        let compressed = word(at)?;
        let next = (at + 8)
            .checked_add(compressed)
            .filter(|&next| next <= end)
            .ok_or_else(|| {
                format!("a compressed block of {compressed} bytes runs past the section")
            })?;
        Ok(next)
    };
    match name {
        "TOKENS" => {
            count(start, "the token count")?;
            count(start + 8, "the tokens' size")?;
            block(start + 16)?;
        }
        "STRINGS" => {
            let n = word(start)?;
            if n.saturating_mul(4) > size {
                return Err(format!("{n} strings do not fit in {size} bytes").into());
            }
        }
        "FIELDS" => {
            count(start, "the field count")?;
            let reps = block(start + 8)?;
            block(reps)?;
        }
        "FIELDSETS" => {
            count(start, "the fieldset count")?;
            block(start + 8)?;
        }
        "PATHS" => {
            count(start, "the path count")?;
            count(start + 8, "the encoded path count")?;
            let mut at = start + 16;
            for _ in 0..3 {
                at = block(at)?;
            }
        }
        "SPECS" => {
            count(start, "the spec count")?;
            let mut at = start + 8;
            for _ in 0..3 {
                at = block(at)?;
            }
        }
        _ => {}
    }
    Ok(())
}

/// Every array value's element count against the bytes after it, and a
/// compressed array's block (and a float array's lookup table) inside the
/// file.
fn check_arrays(bytes: &[u8]) -> Result<(), CrateProblem> {
    let file = quietly(|| CrateFile::open(Cursor::new(bytes)))
        .map_err(|panic| CrateProblem(format!("openusd fails on its structure ({panic})")))?
        .map_err(|e| CrateProblem(format!("{e:#}")))?;
    let len = bytes.len() as u64;
    let word = |at: u64, width: usize| -> Result<u64, CrateProblem> {
        let start =
            usize::try_from(at).map_err(|_| CrateProblem::from("an offset past the file"))?;
        let field = bytes
            .get(start..start.saturating_add(width))
            .ok_or_else(|| CrateProblem(format!("an array runs past the file's {len} bytes")))?;
        let mut le = [0u8; 8];
        le[..width].copy_from_slice(field);
        Ok(u64::from_le_bytes(le))
    };
    // Crate files before 0.5 put a 4-byte shape before an array's count.
    let shape = if bytes[9] < 5 { 4 } else { 0 };
    for field in &file.fields {
        let rep = field.value_rep;
        if rep.is_inlined() || rep.payload() == 0 {
            continue;
        }
        if !rep.is_array() {
            check_counted(
                rep.ty().map(|t| format!("{t:?}")).unwrap_or_default(),
                rep.payload(),
                len,
                &word,
            )?;
            continue;
        }
        let at = rep.payload() + shape;
        let count = word(at, 8)?;
        let left = len.saturating_sub(at + 8);
        if !rep.is_compressed() {
            if count > left {
                return Err(format!(
                    "an array at byte {at} claims {count} elements, more than the {left} bytes after it hold"
                ).into());
            }
            continue;
        }
        if count > left.saturating_mul(MAX_EXPANSION) {
            return Err(format!(
                "a compressed array at byte {at} claims {count} elements, more than {left} bytes can hold"
            ).into());
        }
        // Floats: a code byte, for 't' a lookup table; then the compressed
        // integers (their block size first), as for integer arrays.
        let element = match rep.ty().map(|t| format!("{t:?}")).as_deref() {
            Ok("Half") => Some(2),
            Ok("Float") => Some(4),
            Ok("Double") => Some(8),
            _ => None,
        };
        let mut block = at + 8;
        if let Some(element) = element {
            let code = word(block, 1)?;
            block += 1;
            if code == u64::from(b't') {
                let table = word(block, 4)?;
                block = block
                    .saturating_add(4)
                    .saturating_add(table.saturating_mul(element));
            }
        }
        let compressed = word(block, 8)?;
        if block.saturating_add(8).saturating_add(compressed) > len {
            return Err(format!(
                "a compressed array at byte {at} has a block of {compressed} bytes, past the file's {len} bytes"
            ).into());
        }
    }
    Ok(())
}

/// The leading count of a value that is not an array but is stored as a
/// count and its items (index vectors, maps, list ops' first list):
/// at most the bytes after it, at 4 bytes an item or more.
fn check_counted(
    type_name: String,
    at: u64,
    len: u64,
    word: &dyn Fn(u64, usize) -> Result<u64, CrateProblem>,
) -> Result<(), CrateProblem> {
    let count_at = match type_name.as_str() {
        "PathVector"
        | "TokenVector"
        | "StringVector"
        | "DoubleVector"
        | "LayerOffsetVector"
        | "Dictionary"
        | "VariantSelectionMap"
        | "Relocates" => at,
        // A header byte, then the first list present.
        name if name.ends_with("ListOp") => at + 1,
        _ => return Ok(()),
    };
    let count = word(count_at, 8)?;
    let left = len.saturating_sub(count_at + 8);
    if count.saturating_mul(4) > left {
        return Err(format!(
            "a {type_name} at byte {at} claims {count} items, more than the {left} bytes after it hold"
        ).into());
    }
    Ok(())
}
