//! Where the stage's layers come from, and the bounds every layer is read
//! under.
//!
//! openusd composes a stage by asking a [`Resolver`] for each layer: the
//! root, its sublayers, references and payloads. Two sources:
//!
//! * [`DiskLayers`]: files, relative asset paths anchored at the layer that
//!   names them (openusd's own [`ar::DefaultResolver`]); the CLI's reads;
//! * [`MemoryLayers`]: one file's bytes (a `.usdz`'s entries included), for
//!   a file dropped on the viewer, which has no disk; an arc to another
//!   file is an error naming it.
//!
//! Both go through [`Bounded`], which reads each layer whole and refuses it
//! before openusd parses it when the layers together pass
//! [`MAX_GROOM_BYTES`], when there are more than [`MAX_LAYERS`], or when a
//! text layer nests brackets or prims deeper than [`MAX_NESTING`] (openusd's
//! text parser recurses once per level, so a hostile file would overflow
//! the stack: an abort, not an error), or when a binary layer's counts
//! claim more than its bytes hold ([`super::crate_check`]), or when a text
//! layer says what openusd's parser would misread
//! ([`super::text_check`]: tuples of the wrong size, quoted numbers,
//! metadata given twice, variant selections that are not strings).

use super::super::groom::{GroomError, MAX_GROOM_BYTES};
use openusd::ar::{self, Asset, ResolvedPath, Resolver};
use std::cell::{Cell, RefCell};
use std::collections::HashMap;
use std::io::{self, Cursor, Read};
use std::rc::Rc;

/// The deepest nesting of `(`, `[`, `{` a text layer may have (a groom
/// layer nests about six deep).
pub const MAX_NESTING: usize = 256;

/// The most layers one stage may compose.
pub const MAX_LAYERS: usize = 256;

/// What [`Bounded`] saw, for the error message: openusd's own error only
/// says an asset could not be opened, or a text layer not parsed (without
/// the layer or the line).
#[derive(Default)]
pub struct Seen {
    /// The first layer refused, and why.
    pub refusal: RefCell<Option<String>>,
    /// The text layer read last (the one a parse error is in).
    pub last_text_layer: RefCell<Option<ResolvedPath>>,
}

/// Any resolver, with every layer read whole and checked first.
pub struct Bounded<R> {
    inner: R,
    bytes_read: Cell<u64>,
    layers_read: Cell<usize>,
    opened: RefCell<std::collections::HashSet<String>>,
    seen: Rc<Seen>,
}

impl<R: Resolver> Bounded<R> {
    pub fn new(inner: R, seen: Rc<Seen>) -> Self {
        Bounded {
            inner,
            bytes_read: Cell::new(0),
            layers_read: Cell::new(0),
            opened: RefCell::default(),
            seen,
        }
    }

    fn refuse(&self, message: String) -> io::Error {
        self.seen
            .refusal
            .borrow_mut()
            .get_or_insert(message.clone());
        io::Error::new(io::ErrorKind::InvalidData, message)
    }
}

impl<R: Resolver> Resolver for Bounded<R> {
    fn create_identifier(&self, asset_path: &str, anchor: Option<&ResolvedPath>) -> String {
        self.inner.create_identifier(asset_path, anchor)
    }

    fn resolve(&self, asset_path: &str) -> Option<ResolvedPath> {
        self.inner.resolve(asset_path)
    }

    fn resolve_for_new_asset(&self, asset_path: &str) -> Option<ResolvedPath> {
        self.inner.resolve_for_new_asset(asset_path)
    }

    fn open_asset(&self, resolved_path: &ResolvedPath) -> io::Result<Box<dyn Asset>> {
        // A named pipe or a device as a layer would block the open or never
        // end: only regular files are layers (a path inside a package, or
        // in memory, is not on disk and passes).
        if let Ok(metadata) = std::fs::metadata(&**resolved_path) {
            if !metadata.is_file() && !metadata.is_dir() {
                return Err(self.refuse(format!("{}: not a regular file", shown(resolved_path))));
            }
        }
        let mut asset = self.inner.open_asset(resolved_path)?;
        // openusd 0.6 opens the root layer twice (once for its expression
        // variables): a layer read again is not counted again.
        let first_read = self.opened.borrow_mut().insert(resolved_path.to_string());
        let size = asset.size()?;
        let layers = self.layers_read.get() + usize::from(first_read);
        self.layers_read.set(layers);
        if layers > MAX_LAYERS {
            return Err(self.refuse(format!("the stage composes more than {MAX_LAYERS} layers")));
        }
        let total = self
            .bytes_read
            .get()
            .saturating_add(if first_read { size } else { 0 });
        if total > MAX_GROOM_BYTES {
            return Err(self.refuse(format!(
                "its layers are {total} bytes together, over the {MAX_GROOM_BYTES}-byte limit of a groom"
            )));
        }
        self.bytes_read.set(total);
        let mut bytes = Vec::with_capacity(size as usize);
        asset.read_to_end(&mut bytes)?;
        if bytes.starts_with(b"PK\x03\x04") {
            if let Err(problem) = check_package(&bytes) {
                return Err(self.refuse(format!("{}: {problem}", shown(resolved_path))));
            }
        }
        if bytes.starts_with(b"PXR-USDC") {
            if let Err(problem) = super::crate_check::check_crate(&bytes) {
                return Err(self.refuse(format!("{}: {problem}", shown(resolved_path))));
            }
        }
        // A UTF-8 byte order mark (some editors write one) is not content.
        if bytes.starts_with(b"\xef\xbb\xbf") {
            bytes.drain(..3);
        }
        // Anything that is not a crate file or a package may be parsed as
        // text (openusd skips leading whitespace): all of it is checked.
        let text = !bytes.starts_with(b"PXR-USDC") && !bytes.starts_with(b"PK\x03\x04");
        if text {
            *self.seen.last_text_layer.borrow_mut() = Some(resolved_path.clone());
            if let Some(line) = unnamed_prim(&bytes) {
                return Err(self.refuse(format!(
                    "{}: line {line} defines a prim with an empty name",
                    shown(resolved_path)
                )));
            }
            if let Some(line) = too_deep(&bytes, MAX_NESTING) {
                return Err(self.refuse(format!(
                    "{}: line {line} nests brackets or prims deeper than {MAX_NESTING} levels",
                    shown(resolved_path)
                )));
            }
            // Not UTF-8: openusd's parser refuses it, naming the encoding.
            if let Ok(text) = std::str::from_utf8(&bytes) {
                if let Err(problem) = super::text_check::check_text_layer(text) {
                    return Err(self.refuse(format!("{}: {problem}", shown(resolved_path))));
                }
            }
        }
        Ok(Box::new(Cursor::new(bytes)))
    }

    fn get_modification_timestamp(
        &self,
        _asset_path: &str,
        _resolved_path: &ResolvedPath,
    ) -> Option<std::time::SystemTime> {
        // Layers are read once; no reload needs their time (and a browser
        // has no file system clock to ask).
        None
    }
}

/// The line of a `def`, `over` or `class` statement whose prim name is
/// `""` (openusd loops forever on one at the root).
pub fn unnamed_prim(text: &[u8]) -> Option<usize> {
    let text = String::from_utf8_lossy(text);
    text.lines()
        .position(|line| {
            let mut words = line.split_whitespace();
            matches!(words.next(), Some("def" | "over" | "class"))
                && words.take(2).any(|w| w == "\"\"" || w.starts_with("\"\"("))
        })
        .map(|index| index + 1)
}

/// Where in `text` openusd's text parser stops: "line L column C".
pub fn parse_error_at(text: &[u8]) -> Option<String> {
    let text = std::str::from_utf8(text).ok()?;
    let mut parser = openusd::usda::parser::Parser::new(text);
    parser.parse().err()?;
    let at = parser.last_error_highlight()?;
    Some(format!("line {} column {}", at.line, at.column))
}

/// A package's entries, as its directory declares them, within the limit of
/// a groom before any is inflated (a small zip can declare gigabytes).
fn check_package(bytes: &[u8]) -> Result<(), GroomError> {
    let mut archive = zip::ZipArchive::new(Cursor::new(bytes))
        .map_err(|e| format!("not a readable USDZ package: {e}"))?;
    if let Some(name) = entry_named_twice(bytes) {
        return Err(format!(
            "two of its entries are named {}: a package's entries have one name each",
            crate::preset::echoed(&format!("{name:?}"))
        )
        .into());
    }
    let mut total = 0u64;
    for index in 0..archive.len() {
        let entry = archive
            .by_index_raw(index)
            .map_err(|e| format!("USDZ entry {index}: {e}"))?;
        total = total.saturating_add(entry.size());
        let name = entry.name();
        // The specification: the first entry is the root layer.
        let is_layer = name.rsplit_once('.').is_some_and(|(_, e)| {
            matches!(e.to_ascii_lowercase().as_str(), "usda" | "usdc" | "usd")
        });
        if index == 0 && !is_layer {
            return Err(format!(
                "its first entry, {}, is not a USD layer: a USDZ package's first entry is its root layer",
                crate::preset::echoed(&format!("{name:?}"))
            )
            .into());
        }
    }
    if total > MAX_GROOM_BYTES {
        return Err(format!(
            "its entries inflate to {total} bytes, over the {MAX_GROOM_BYTES}-byte limit of a groom"
        )
        .into());
    }
    Ok(())
}

/// The first name that two entries of a zip's central directory share.
/// The zip crate keys entries by name, so the second would silently hide
/// the first: the directory is read here as it is written. (A zip64
/// directory, which a groom package never needs, is not read.)
fn entry_named_twice(bytes: &[u8]) -> Option<String> {
    const END_SIGNATURE: &[u8] = b"PK\x05\x06";
    const ENTRY_SIGNATURE: &[u8] = b"PK\x01\x02";
    let u16_at = |at: usize| Some(u16::from_le_bytes(bytes.get(at..at + 2)?.try_into().ok()?));
    let u32_at = |at: usize| Some(u32::from_le_bytes(bytes.get(at..at + 4)?.try_into().ok()?));
    // The end record is the last 22 bytes and a comment of at most 64 KiB.
    let search_from = bytes.len().saturating_sub(22 + usize::from(u16::MAX));
    let end = (search_from..=bytes.len().saturating_sub(22))
        .rev()
        .find(|&at| bytes[at..].starts_with(END_SIGNATURE))?;
    let entries = u16_at(end + 10)?;
    let mut at = usize::try_from(u32_at(end + 16)?).ok()?;
    let mut names = std::collections::HashSet::new();
    for _ in 0..entries {
        if !bytes.get(at..)?.starts_with(ENTRY_SIGNATURE) {
            return None;
        }
        let name_length = usize::from(u16_at(at + 28)?);
        let extra_length = usize::from(u16_at(at + 30)?);
        let comment_length = usize::from(u16_at(at + 32)?);
        let name = bytes.get(at + 46..at + 46 + name_length)?;
        if !names.insert(name) {
            return Some(String::from_utf8_lossy(name).into_owned());
        }
        at += 46 + name_length + extra_length + comment_length;
    }
    None
}

/// A layer's name as a message shows it: its file name.
pub fn shown(path: &ResolvedPath) -> String {
    file_name(&path.to_string()).to_string()
}

/// The file name of a layer identifier or path (the part after the last
/// `/` or `\`).
pub fn file_name(identifier: &str) -> &str {
    identifier.rsplit(['/', '\\']).next().unwrap_or(identifier)
}

/// The line where a text layer first nests `(`, `[` or `{` deeper than
/// `limit`; strings and comments skipped. One pass, no allocation.
pub fn too_deep(text: &[u8], limit: usize) -> Option<usize> {
    let (mut depth, mut line, mut i) = (0usize, 1usize, 0usize);
    while i < text.len() {
        match text[i] {
            b'\n' => line += 1,
            b'#' => {
                while i < text.len() && text[i] != b'\n' {
                    i += 1;
                }
                continue;
            }
            quote @ (b'"' | b'\'') => {
                let triple = text[i..].starts_with(&[quote; 3]);
                i += if triple { 3 } else { 1 };
                while i < text.len() {
                    match text[i] {
                        b'\\' => i += 1,
                        b'\n' => line += 1,
                        c if c == quote && (!triple || text[i..].starts_with(&[quote; 3])) => {
                            i += if triple { 2 } else { 0 };
                            break;
                        }
                        _ => {}
                    }
                    i += 1;
                }
            }
            b'(' | b'[' | b'{' => {
                depth += 1;
                if depth > limit {
                    return Some(line);
                }
            }
            b')' | b']' | b'}' => depth = depth.saturating_sub(1),
            _ => {}
        }
        i += 1;
    }
    None
}

#[cfg(not(target_arch = "wasm32"))]
/// Layers from disk: openusd's default resolver (relative asset paths
/// anchored at the layer that names them).
pub type DiskLayers = ar::DefaultResolver;

/// One file's bytes as the only layer (with a `.usdz`'s entries).
pub struct MemoryLayers {
    /// The root's identifier: `root.usda`, `root.usdc` or `root.usdz`, by
    /// what the bytes are (a `.usd` may be either).
    root: String,
    files: Rc<HashMap<String, Rc<Vec<u8>>>>,
}

impl MemoryLayers {
    /// `bytes` as the root layer; a zip (`.usdz`) is opened and its entries
    /// become `root.usdz[entry]`, as USD names a packaged layer.
    pub fn new(bytes: Vec<u8>) -> Result<Self, GroomError> {
        let extension = if bytes.starts_with(b"PK\x03\x04") {
            "usdz"
        } else if bytes.starts_with(b"PXR-USDC") {
            "usdc"
        } else {
            "usda"
        };
        let root = format!("root.{extension}");
        let mut files = HashMap::new();
        if extension == "usdz" {
            let mut archive = zip::ZipArchive::new(Cursor::new(&bytes[..]))
                .map_err(|e| format!("not a readable USDZ package: {e}"))?;
            for index in 0..archive.len() {
                let mut entry = archive
                    .by_index(index)
                    .map_err(|e| format!("USDZ entry {index}: {e}"))?;
                if entry.size() > MAX_GROOM_BYTES {
                    return Err(format!(
                        "USDZ entry {} is {} bytes, over the {MAX_GROOM_BYTES}-byte limit of a groom",
                        entry.name(),
                        entry.size()
                    )
                    .into());
                }
                let name = entry.name().to_string();
                let mut data = Vec::with_capacity(entry.size() as usize);
                (&mut entry)
                    .take(MAX_GROOM_BYTES + 1)
                    .read_to_end(&mut data)
                    .map_err(|e| format!("USDZ entry {name}: {e}"))?;
                files.insert(ar::join_package_relative_path(&root, &name), data.into());
            }
        }
        files.insert(root.clone(), bytes.into());
        Ok(MemoryLayers {
            root,
            files: Rc::new(files),
        })
    }

    /// The identifier to open the stage at.
    pub fn root(&self) -> &str {
        &self.root
    }

    /// The layers by identifier (shared: a parse error reads its layer
    /// again to find the line).
    pub fn files(&self) -> Rc<HashMap<String, Rc<Vec<u8>>>> {
        self.files.clone()
    }
}

impl Resolver for MemoryLayers {
    fn create_identifier(&self, asset_path: &str, anchor: Option<&ResolvedPath>) -> String {
        if self.files.contains_key(asset_path) {
            return asset_path.to_string();
        }
        let relative = asset_path.trim_start_matches("./");
        let Some(anchor) = anchor.map(|a| a.to_string()) else {
            return relative.to_string();
        };
        // Inside the package: relative to the packaged layer's folder.
        if let Some((package, inner)) = ar::split_package_relative_path_outer(&anchor) {
            let folder = inner.rsplit_once('/').map_or("", |(folder, _)| folder);
            let joined = if folder.is_empty() {
                relative.to_string()
            } else {
                format!("{folder}/{relative}")
            };
            return ar::join_package_relative_path(&package, &joined);
        }
        if anchor.ends_with(".usdz") {
            return ar::join_package_relative_path(&anchor, relative);
        }
        relative.to_string()
    }

    fn resolve(&self, asset_path: &str) -> Option<ResolvedPath> {
        self.files
            .contains_key(asset_path)
            .then(|| ResolvedPath::new(asset_path))
    }

    fn resolve_for_new_asset(&self, _asset_path: &str) -> Option<ResolvedPath> {
        None
    }

    fn open_asset(&self, resolved_path: &ResolvedPath) -> io::Result<Box<dyn Asset>> {
        let bytes = self
            .files
            .get(&resolved_path.to_string())
            .ok_or_else(|| io::Error::new(io::ErrorKind::NotFound, resolved_path.to_string()))?;
        Ok(Box::new(Cursor::new(bytes.as_ref().clone())))
    }

    fn get_modification_timestamp(
        &self,
        _asset_path: &str,
        _resolved_path: &ResolvedPath,
    ) -> Option<std::time::SystemTime> {
        None
    }
}
