//! Why a preset, a `--set` or a hair mesh reference was refused: one line
//! that names the key (or file) and what is wrong with it.

use super::look::{MIN_PRESET_VERSION, PRESET_VERSION};
use crate::hairmesh::builtin;
use thiserror::Error;

/// Why a preset, a `--set` or a hair mesh reference was refused.
#[derive(Debug, Error)]
pub enum PresetError {
    #[error("preset JSON is malformed: {0}")]
    Json(String),
    #[error("unknown preset key{} {}", if .0.len() > 1 { "s" } else { "" }, shown_keys(.0))]
    UnknownKeys(Vec<String>),
    #[error("{key} expects {expected}, got {}", echoed(got))]
    WrongType {
        key: String,
        expected: &'static str,
        got: String,
    },
    #[error("{key} = {} is out of range: {rule}", echoed(value))]
    OutOfRange {
        key: String,
        value: String,
        rule: String,
    },
    #[error("version = {0} is not supported: this hairmesh reads preset version {MIN_PRESET_VERSION}..={PRESET_VERSION}")]
    Version(u32),
    #[error("{} is not KEY=VALUE (e.g. curl.rotations=5; `hairmesh preset` shows every key)", echoed(&format!("{:?}", .0)))]
    SetSyntax(String),
    #[error("{0:?}: a dotted key belongs to --set and links; in a preset file, nest it ({{\"strands\": {{\"count\": ...}}}})")]
    DottedKey(String),
    #[error("unknown preset {} (try `hairmesh presets`)", echoed(&format!("{:?}", .0)))]
    UnknownPreset(String),
    #[error("cannot read preset file {path}: {message}")]
    Io { path: String, message: String },
    #[error("hair_mesh {} is neither a built-in ({}) nor a readable file: {message}", echoed(&format!("{name:?}")), builtin::NAMES.join(", "))]
    HairMesh { name: String, message: String },
    #[error("hair_mesh {}: {message}", echoed(&format!("{name:?}")))]
    InvalidHairMesh { name: String, message: String },
}

impl PresetError {
    /// The dotted key a wrong value was given for.
    pub fn key(&self) -> Option<&str> {
        match self {
            PresetError::WrongType { key, .. } | PresetError::OutOfRange { key, .. } => Some(key),
            _ => None,
        }
    }

    /// This error with the value of `key` shown as the user typed it
    /// (`raw`, from `--set`, a link or a preset file) rather than as JSON writes the
    /// number it parsed to (`1e-50`, not `9.999999999999999e-51`).
    pub fn written_as(self, key: &str, raw: &str) -> PresetError {
        match self {
            PresetError::WrongType {
                key: k, expected, ..
            } if k == key => PresetError::WrongType {
                key: k,
                expected,
                got: raw.to_string(),
            },
            PresetError::OutOfRange { key: k, rule, .. } if k == key => PresetError::OutOfRange {
                key: k,
                value: raw.to_string(),
                rule,
            },
            other => other,
        }
    }
}

/// The most characters of the user's input an error repeats.
pub const MAX_ECHOED_CHARS: usize = 200;

/// `text` as an error repeats it: whole when short, else its first
/// [`MAX_ECHOED_CHARS`] characters and its size (a 60 MB preset of unknown
/// keys gets one readable line, not a 44 MB one).
pub fn echoed(text: &str) -> String {
    match text.char_indices().nth(MAX_ECHOED_CHARS) {
        None => text.to_string(),
        Some((cut, _)) => format!("{}... ({} bytes)", &text[..cut], text.len()),
    }
}

/// Keys as an error names them: an empty one as `""`, so that it shows;
/// a long list cut as [`echoed`] cuts.
fn shown_keys(keys: &[String]) -> String {
    let shown: Vec<&str> = keys
        .iter()
        .map(|k| if k.is_empty() { "\"\"" } else { k.as_str() })
        .collect();
    echoed(&shown.join(", "))
}
