//! Mends openusd 0.6's binary (`.usdc`) output so that Pixar's USD reads it.
//!
//! openusd 0.6 has one value type for every list of tokens, and its crate
//! writer stores all of them as a `token[]` (type `Token`, array bit). Pixar's
//! USD keeps two: an attribute's `token[]` (`VtArray<TfToken>`) and the
//! `TfTokenVector` of the layer's bookkeeping fields (`primChildren`,
//! `propertyChildren`, ...), and refuses a layer whose child lists are the
//! former ("Invalid children found in primChildren field"). Fixed in openusd
//! 0.8, which needs a newer Rust than this project's.
//!
//! Both are written the same way on disk (a `u64` count, then one `u32`
//! token index each), so the mend changes only the field's value
//! representation: type `TokenVector`, no array bit, same payload offset.
//! Value representations live in the `FIELDS` section as one LZ4 block;
//! [`mend_child_lists`] rewrites that block and moves the sections after it
//! by the change in its size (no section holds a file offset of another;
//! the table of contents says where each starts).

use openusd::usdc::CrateFile;
use std::io::{self, Cursor};

/// Fields whose value Pixar's USD holds as a `TfTokenVector`.
const TOKEN_VECTOR_FIELDS: [&str; 6] = [
    "primChildren",
    "propertyChildren",
    "variantChildren",
    "variantSetChildren",
    "primOrder",
    "propertyOrder",
];

/// The crate format's type numbers (`pxr/usd/sdf/crateDataTypes.h`).
const TYPE_TOKEN: u64 = 11;
const TYPE_TOKEN_VECTOR: u64 = 41;
const TYPE_SHIFT: u32 = 48;
const TYPE_MASK: u64 = 0xFF << TYPE_SHIFT;
const ARRAY_BIT: u64 = 1 << 63;

/// Where the bootstrap header keeps the table of contents' offset.
const TOC_OFFSET_AT: usize = 16;
/// A table of contents entry: a 16-byte name, then start and size (`u64`).
const TOC_ENTRY_BYTES: usize = 32;

/// `crate_bytes` (a layer written by openusd's `CrateWriter`) with its child
/// lists stored as Pixar's USD expects them. Errors name what in the file is
/// not as openusd writes it.
pub fn mend_child_lists(crate_bytes: Vec<u8>) -> io::Result<Vec<u8>> {
    let file = CrateFile::open(Cursor::new(crate_bytes.as_slice())).map_err(|e| {
        malformed(format!(
            "the crate file just written does not read back: {e:#}"
        ))
    })?;
    let mut reps: Vec<u64> = file.fields.iter().map(|f| f.value_rep.0).collect();
    let mut mended = 0;
    for (rep, field) in reps.iter_mut().zip(&file.fields) {
        let name = file.tokens.get(field.token_index).map(String::as_str);
        let is_token_array =
            (*rep & TYPE_MASK) >> TYPE_SHIFT == TYPE_TOKEN && *rep & ARRAY_BIT != 0;
        if is_token_array && name.is_some_and(|n| TOKEN_VECTOR_FIELDS.contains(&n)) {
            *rep = (*rep & !(TYPE_MASK | ARRAY_BIT)) | (TYPE_TOKEN_VECTOR << TYPE_SHIFT);
            mended += 1;
        }
    }
    if mended == 0 {
        return Ok(crate_bytes);
    }
    let fields = file
        .sections
        .iter()
        .find(|s| s.name() == "FIELDS")
        .ok_or_else(|| malformed("the crate file has no FIELDS section"))?;
    let (start, size) = (to_usize(fields.start)?, to_usize(fields.size)?);
    let section = crate_bytes
        .get(start..start + size)
        .ok_or_else(|| malformed("the FIELDS section lies outside the file"))?;
    let new_section = fields_section_with(section, &reps)?;
    let shift = new_section.len() as i64 - size as i64;

    let mut out = Vec::with_capacity(crate_bytes.len() + new_section.len());
    out.extend_from_slice(&crate_bytes[..start]);
    out.extend_from_slice(&new_section);
    out.extend_from_slice(&crate_bytes[start + size..]);
    let toc_at = shifted(read_u64(&out, TOC_OFFSET_AT)?, start, shift)?;
    write_u64(&mut out, TOC_OFFSET_AT, toc_at);
    let toc_at = to_usize(toc_at)?;
    let entries = to_usize(read_u64(&out, toc_at)?)?;
    for entry in 0..entries {
        let entry_at = toc_at + 8 + entry * TOC_ENTRY_BYTES;
        let start_at = entry_at + 16;
        let section_start = read_u64(&out, start_at)?;
        write_u64(&mut out, start_at, shifted(section_start, start, shift)?);
        if section_start == fields.start {
            write_u64(&mut out, start_at + 8, new_section.len() as u64);
        }
    }
    Ok(out)
}

/// A `FIELDS` section (`u64` field count, the token indices' block, the
/// value representations' block; each block a `u64` size and its bytes)
/// with its value representations replaced by `reps`.
fn fields_section_with(section: &[u8], reps: &[u64]) -> io::Result<Vec<u8>> {
    let indices_size = to_usize(read_u64(section, 8)?)?;
    let reps_at = 16 + indices_size;
    if read_u64(section, 0)? != reps.len() as u64 || reps_at > section.len() {
        return Err(malformed("the FIELDS section does not match its fields"));
    }
    let raw: Vec<u8> = reps.iter().flat_map(|r| r.to_le_bytes()).collect();
    // The crate's compressed block: a chunk count of 0 (one chunk), then LZ4.
    let mut block = vec![0u8];
    block.extend_from_slice(&lz4_flex::compress(&raw));
    let mut out = section[..reps_at].to_vec();
    out.extend_from_slice(&(block.len() as u64).to_le_bytes());
    out.extend_from_slice(&block);
    Ok(out)
}

/// An offset after the section at `start` moves by `shift`.
fn shifted(offset: u64, start: usize, shift: i64) -> io::Result<u64> {
    if offset as usize <= start {
        return Ok(offset);
    }
    offset
        .checked_add_signed(shift)
        .ok_or_else(|| malformed("a section offset overflows"))
}

fn read_u64(bytes: &[u8], at: usize) -> io::Result<u64> {
    bytes
        .get(at..at + 8)
        .and_then(|b| b.try_into().ok())
        .map(u64::from_le_bytes)
        .ok_or_else(|| malformed(format!("the crate file ends before byte {}", at + 8)))
}

fn write_u64(bytes: &mut [u8], at: usize, value: u64) {
    bytes[at..at + 8].copy_from_slice(&value.to_le_bytes());
}

fn to_usize(value: u64) -> io::Result<usize> {
    usize::try_from(value).map_err(|_| malformed(format!("offset {value} is beyond this machine")))
}

fn malformed(message: impl Into<String>) -> io::Error {
    io::Error::new(io::ErrorKind::InvalidData, message.into())
}
