//! Reading inputs and writing outputs so that nothing is lost.
//!
//! * **Reads are bounded**: a preset or hair mesh larger than
//!   [`MAX_INPUT_BYTES`] is refused with its size named, before it is read
//!   (`--preset /dev/zero` would otherwise read until memory runs out).
//! * **Outputs are checked before any work**: a supported extension, an
//!   existing directory to write into, and never one of the command's
//!   inputs (`export --preset look.json --out look.json`).
//! * **Writes are atomic**: into a temporary file beside the target, renamed
//!   over it only once complete and flushed. A failure part way (a full
//!   disk, a file size limit) removes the temporary file and leaves whatever
//!   was at the target untouched.

use std::io::{BufWriter, Read, Write};
use std::path::{Path, PathBuf};

/// The largest preset or hair mesh file read, bytes (64 MiB: a hair mesh
/// of a million vertices is about 50 MB of JSON).
pub const MAX_INPUT_BYTES: u64 = 64 << 20;

/// Reads `path` as UTF-8 text of at most [`MAX_INPUT_BYTES`].
pub fn read_text(path: &Path) -> Result<String, String> {
    let bytes = read_bytes(path, MAX_INPUT_BYTES)?;
    String::from_utf8(bytes).map_err(|e| format!("not UTF-8 text ({e})"))
}

/// Reads `path` whole if it holds at most `limit` bytes.
pub fn read_bytes(path: &Path, limit: u64) -> Result<Vec<u8>, String> {
    let file = std::fs::File::open(path).map_err(|e| e.to_string())?;
    // Reading one byte more than the limit tells an oversized input from
    // one exactly at it, also for files whose size metadata cannot be
    // trusted (pipes, /dev/zero).
    let mut bytes = Vec::new();
    file.take(limit + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| e.to_string())?;
    if bytes.len() as u64 > limit {
        return Err(format!(
            "larger than the {} MiB limit for an input file",
            limit >> 20
        ));
    }
    Ok(bytes)
}

/// Where `path` is or would be, made absolute (its directory resolved, so
/// that `./a.json` and `a.json` compare equal).
fn resolved(path: &Path) -> Option<PathBuf> {
    if let Ok(full) = path.canonicalize() {
        return Some(full);
    }
    let name = path.file_name()?;
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    Some(parent.canonicalize().ok()?.join(name))
}

/// Whether `a` and `b` are, or would be, the same file.
pub fn same_file(a: &Path, b: &Path) -> bool {
    let (a, b) = (resolved(a), resolved(b));
    a.is_some() && a == b
}

/// Checks, before any work, that `out` can be written as one of
/// `extensions` (lower case, without the dot) and is none of `inputs`.
pub fn check_output(out: &Path, extensions: &[&str], inputs: &[PathBuf]) -> Result<(), String> {
    let shown = out.display();
    let extension = out
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    if !extensions.contains(&extension.as_str()) {
        let accepted: Vec<String> = extensions.iter().map(|e| format!(".{e}")).collect();
        return Err(format!(
            "--out {shown}: unsupported extension {}; this command writes {}",
            if extension.is_empty() {
                "(none)".to_string()
            } else {
                format!(".{extension}")
            },
            accepted.join(" or ")
        ));
    }
    if out.is_dir() {
        return Err(format!("--out {shown}: is a directory"));
    }
    let directory = match out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    if !directory.is_dir() {
        return Err(format!(
            "--out {shown}: the directory {} does not exist",
            directory.display()
        ));
    }
    let target = resolved(out);
    for input in inputs {
        if target.is_some() && resolved(input) == target {
            return Err(format!(
                "--out {shown}: is an input of this command ({}); choose another output",
                input.display()
            ));
        }
    }
    Ok(())
}

/// Writes `out` through `write`, atomically (see the module docs).
pub fn write_atomically(
    out: &Path,
    write: impl FnOnce(&mut BufWriter<std::fs::File>) -> std::io::Result<()>,
) -> Result<(), String> {
    let name = out
        .file_name()
        .ok_or_else(|| format!("--out {}: not a file name", out.display()))?;
    let mut temporary_name = std::ffi::OsString::from(".");
    temporary_name.push(name);
    temporary_name.push(format!(".{}.partial", std::process::id()));
    let temporary = out.with_file_name(temporary_name);
    let result = (|| {
        let file = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&temporary)?;
        let mut writer = BufWriter::new(file);
        write(&mut writer)?;
        writer.flush()?;
        let file = writer.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        std::fs::rename(&temporary, out)
    })();
    result.map_err(|e| {
        let _ = std::fs::remove_file(&temporary);
        format!("cannot write {}: {e}", out.display())
    })
}
