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
    #[error("{key} expects {expected}, got {got}")]
    WrongType {
        key: String,
        expected: &'static str,
        got: String,
    },
    #[error("{key} = {value} is out of range: {rule}")]
    OutOfRange {
        key: String,
        value: String,
        rule: String,
    },
    #[error("version = {0} is not supported: this hairmesh reads preset version {MIN_PRESET_VERSION}..={PRESET_VERSION}")]
    Version(u32),
    #[error("{0:?} is not KEY=VALUE (e.g. curl.rotations=5; `hairmesh preset` shows every key)")]
    SetSyntax(String),
    #[error("{0:?}: a dotted key belongs to --set and links; in a preset file, nest it ({{\"strands\": {{\"count\": ...}}}})")]
    DottedKey(String),
    #[error("unknown preset {0:?} (try `hairmesh presets`)")]
    UnknownPreset(String),
    #[error("cannot read preset file {path}: {message}")]
    Io { path: String, message: String },
    #[error("hair_mesh {name:?} is neither a built-in ({}) nor a readable file: {message}", builtin::NAMES.join(", "))]
    HairMesh { name: String, message: String },
    #[error("hair_mesh {name:?}: {message}")]
    InvalidHairMesh { name: String, message: String },
}

/// Keys as an error names them: an empty one as `""`, so that it shows.
fn shown_keys(keys: &[String]) -> String {
    let shown: Vec<&str> = keys
        .iter()
        .map(|k| if k.is_empty() { "\"\"" } else { k.as_str() })
        .collect();
    shown.join(", ")
}
