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
use thiserror::Error;

/// Why an input file could not be read.
#[derive(Debug, Error)]
pub enum ReadError {
    #[error("{0}")]
    Io(#[from] std::io::Error),
    #[error("larger than the {limit_mib} MiB limit for an input file")]
    TooLarge { limit_mib: u64 },
    #[error("not UTF-8 text ({0})")]
    NotUtf8(#[from] std::string::FromUtf8Error),
    #[error("UTF-16 text ({order}-endian byte order mark): save it as UTF-8")]
    Utf16 { order: &'static str },
    #[error("UTF-32 text ({order}-endian byte order mark): save it as UTF-8")]
    Utf32 { order: &'static str },
    #[error("UTF-16 or UTF-32 text (NUL bytes, no byte order mark): save it as UTF-8")]
    NulBytes,
    #[error("a named pipe, not a file (it would wait for a writer)")]
    Pipe,
    #[error("not a readable gzip file ({0})")]
    Gzip(std::io::Error),
    #[error("inflates to more than the {limit_mib} MiB limit for an input file")]
    InflatesTooLarge { limit_mib: u64 },
}

/// Refuses a named pipe before opening it: opening one blocks until
/// something writes to it. (Devices such as `/dev/zero` open, and are
/// bounded by the size limits.)
pub fn refuse_pipe(path: &Path) -> Result<(), ReadError> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if std::fs::metadata(path).is_ok_and(|m| m.file_type().is_fifo()) {
            return Err(ReadError::Pipe);
        }
    }
    let _ = path;
    Ok(())
}

/// Why an output cannot be, or was not, written. `option` is the command
/// line option that named it (`--out`, `--mesh-out`).
#[derive(Debug, Error)]
pub enum OutputError {
    #[error("{option} {shown}: unsupported extension {extension}; this command writes {accepted}")]
    UnsupportedExtension {
        option: &'static str,
        shown: String,
        extension: String,
        accepted: String,
    },
    #[error("{option} {shown}: is a directory")]
    IsDirectory { option: &'static str, shown: String },
    #[error("{option} {shown}: the directory {directory} does not exist")]
    NoDirectory {
        option: &'static str,
        shown: String,
        directory: String,
    },
    #[error("{option} {shown}: is an input of this command ({input}); choose another output")]
    IsInput {
        option: &'static str,
        shown: String,
        input: String,
    },
    #[error("--out {0}: not a file name")]
    NotAFileName(String),
    #[error("cannot write {path}: {source}")]
    Write {
        path: String,
        source: std::io::Error,
    },
}

/// The largest preset or hair mesh file read, bytes (64 MiB: a hair mesh
/// of a million vertices is about 50 MB of JSON).
pub const MAX_INPUT_BYTES: u64 = 64 << 20;

/// Reads `path` as UTF-8 text of at most [`MAX_INPUT_BYTES`].
/// A UTF-8 byte order mark (which some editors write) is dropped; UTF-16
/// text is refused with its encoding named.
pub fn read_text(path: &Path) -> Result<String, ReadError> {
    text_of(inflated(
        read_bytes(path, MAX_INPUT_BYTES)?,
        MAX_INPUT_BYTES,
    )?)
}

/// The text of a preset or hair mesh file's bytes (see [`read_text`]).
pub fn text_of(mut bytes: Vec<u8>) -> Result<String, ReadError> {
    // UTF-32's marks first: little-endian UTF-32's begins with UTF-16's.
    if bytes.starts_with(&[0xFF, 0xFE, 0, 0]) || bytes.starts_with(&[0, 0, 0xFE, 0xFF]) {
        let order = if bytes[0] == 0xFF { "little" } else { "big" };
        return Err(ReadError::Utf32 { order });
    }
    if bytes.starts_with(&[0xFF, 0xFE]) || bytes.starts_with(&[0xFE, 0xFF]) {
        let order = if bytes[0] == 0xFF { "little" } else { "big" };
        return Err(ReadError::Utf16 { order });
    }
    if bytes.starts_with(&[0xEF, 0xBB, 0xBF]) {
        bytes.drain(..3);
    }
    // Text in JSON or OBJ holds no NUL: UTF-16 or UTF-32 without a mark
    // (ASCII in them is every other, or every fourth, byte 0).
    if bytes.iter().take(64).any(|&b| b == 0) {
        return Err(ReadError::NulBytes);
    }
    Ok(String::from_utf8(bytes)?)
}

/// gzip's magic number, the first two bytes of every gzip file.
const GZIP_MAGIC: [u8; 2] = [0x1f, 0x8b];

/// `bytes` inflated when they are gzip (a hair mesh file named `.gz`, as
/// `fit` writes them), refused past `limit` inflated bytes (a small file
/// can inflate to gigabytes); other bytes as they are.
pub fn inflated(bytes: Vec<u8>, limit: u64) -> Result<Vec<u8>, ReadError> {
    if !bytes.starts_with(&GZIP_MAGIC) {
        return Ok(bytes);
    }
    // Every member, as `gzip -d` reads them (bytes after the last that
    // are not a member are an error, not ignored).
    let mut out = Vec::new();
    flate2::read::MultiGzDecoder::new(bytes.as_slice())
        .take(limit + 1)
        .read_to_end(&mut out)
        .map_err(ReadError::Gzip)?;
    if out.len() as u64 > limit {
        return Err(ReadError::InflatesTooLarge {
            limit_mib: limit >> 20,
        });
    }
    Ok(out)
}

/// `text` gzip'd, the same bytes every time (no time stamp or name in
/// the header).
pub fn gzipped(text: &[u8]) -> Vec<u8> {
    let mut encoder = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::best());
    encoder
        .write_all(text)
        .and_then(|()| encoder.finish())
        .expect("writing to memory cannot fail")
}

/// Reads `path` whole if it holds at most `limit` bytes.
pub fn read_bytes(path: &Path, limit: u64) -> Result<Vec<u8>, ReadError> {
    refuse_pipe(path)?;
    let file = std::fs::File::open(path)?;
    // Reading one byte more than the limit tells an oversized input from
    // one exactly at it, also for files whose size metadata cannot be
    // trusted (pipes, /dev/zero).
    let mut bytes = Vec::new();
    file.take(limit + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(ReadError::TooLarge {
            limit_mib: limit >> 20,
        });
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

/// Checks, before any work, that `out` (named by command line option
/// `option`) can be written as one of `extensions` (lower case, without the
/// dot) and is none of `inputs`.
pub fn check_output(
    option: &'static str,
    out: &Path,
    extensions: &[&str],
    inputs: &[PathBuf],
) -> Result<(), OutputError> {
    let shown = out.display().to_string();
    let extension = out
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    if !extensions.contains(&extension.as_str()) {
        let accepted: Vec<String> = extensions.iter().map(|e| format!(".{e}")).collect();
        return Err(OutputError::UnsupportedExtension {
            option,
            shown,
            extension: if extension.is_empty() {
                "(none)".to_string()
            } else {
                format!(".{extension}")
            },
            accepted: accepted.join(" or "),
        });
    }
    if out.is_dir() {
        return Err(OutputError::IsDirectory { option, shown });
    }
    let directory = match out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    if !directory.is_dir() {
        return Err(OutputError::NoDirectory {
            option,
            shown,
            directory: directory.display().to_string(),
        });
    }
    let target = resolved(out);
    for input in inputs {
        if target.is_some() && resolved(input) == target {
            return Err(OutputError::IsInput {
                option,
                shown,
                input: input.display().to_string(),
            });
        }
    }
    Ok(())
}

/// Writes `out` through `write`, atomically (see the module docs).
pub fn write_atomically(
    out: &Path,
    write: impl FnOnce(&mut BufWriter<std::fs::File>) -> std::io::Result<()>,
) -> Result<(), OutputError> {
    let staged = stage(out, write)?;
    commit(out, &staged)
}

/// Writes every `(path, bytes)` of a command's outputs, or none: each is
/// written and flushed to its temporary file first, and only when all are
/// complete are they renamed into place. The files they replace are moved
/// aside first, so that a rename that fails half-way (a target that cannot
/// be replaced) puts every earlier one back: every target is left as it
/// was.
pub fn write_all_atomically(outputs: &[(&Path, &[u8])]) -> Result<(), OutputError> {
    let mut staged: Vec<PathBuf> = Vec::with_capacity(outputs.len());
    for (out, bytes) in outputs {
        match stage(out, |writer| writer.write_all(bytes)) {
            Ok(temporary) => staged.push(temporary),
            Err(e) => {
                remove_all(&staged);
                return Err(e);
            }
        }
    }
    // The previous files, moved aside (None where there was none).
    let mut previous: Vec<Option<PathBuf>> = Vec::with_capacity(outputs.len());
    for (out, _) in outputs {
        if !out.exists() {
            previous.push(None);
            continue;
        }
        let aside = beside(out, "previous");
        if let Err(source) = std::fs::rename(out, &aside) {
            restore(outputs, &previous, 0);
            remove_all(&staged);
            return Err(OutputError::Write {
                path: out.display().to_string(),
                source,
            });
        }
        previous.push(Some(aside));
    }
    for (index, ((out, _), temporary)) in outputs.iter().zip(&staged).enumerate() {
        if let Err(e) = commit(out, temporary) {
            remove_all(&staged[index + 1..]);
            restore(outputs, &previous, index);
            return Err(e);
        }
    }
    remove_all(&previous.into_iter().flatten().collect::<Vec<_>>());
    Ok(())
}

/// Undoes a half-done [`write_all_atomically`]: the first `committed`
/// outputs removed, every previous file moved back.
fn restore(outputs: &[(&Path, &[u8])], previous: &[Option<PathBuf>], committed: usize) {
    for (out, _) in &outputs[..committed] {
        let _ = std::fs::remove_file(out);
    }
    for ((out, _), aside) in outputs.iter().zip(previous) {
        if let Some(aside) = aside {
            let _ = std::fs::rename(aside, out);
        }
    }
}

fn remove_all(paths: &[PathBuf]) {
    for path in paths {
        let _ = std::fs::remove_file(path);
    }
}

/// A hidden name beside `out` for this process: `.NAME.PID.WHAT`.
fn beside(out: &Path, what: &str) -> PathBuf {
    let mut name = std::ffi::OsString::from(".");
    name.push(out.file_name().unwrap_or_default());
    name.push(format!(".{}.{what}", std::process::id()));
    out.with_file_name(name)
}

/// Writes `out`'s content into a temporary file beside it, flushed to disk;
/// returns the temporary's path (removed again on failure).
fn stage(
    out: &Path,
    write: impl FnOnce(&mut BufWriter<std::fs::File>) -> std::io::Result<()>,
) -> Result<PathBuf, OutputError> {
    out.file_name()
        .ok_or_else(|| OutputError::NotAFileName(out.display().to_string()))?;
    let temporary = beside(out, "partial");
    let result = (|| {
        let file = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&temporary)?;
        let mut writer = BufWriter::new(file);
        write(&mut writer)?;
        writer.flush()?;
        let file = writer.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()
    })();
    match result {
        Ok(()) => Ok(temporary),
        Err(source) => {
            let _ = std::fs::remove_file(&temporary);
            Err(OutputError::Write {
                path: out.display().to_string(),
                source,
            })
        }
    }
}

/// Renames a staged temporary over `out`.
fn commit(out: &Path, temporary: &Path) -> Result<(), OutputError> {
    std::fs::rename(temporary, out).map_err(|source| {
        let _ = std::fs::remove_file(temporary);
        OutputError::Write {
            path: out.display().to_string(),
            source,
        }
    })
}
