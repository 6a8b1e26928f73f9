//! Files in and out, and the one table that tells them apart.
//!
//! * grooms (explicit strands) out and in: cyHair `.hair` ([`cyhair`]) and
//!   USD `BasisCurves` ([`usd`]: `.usda`, `.usdc`, `.usdz`), written from a
//!   [`StrandExport`] ([`export`]) and read into a [`groom::Groom`]; in
//!   only: TressFX `.tfx` ([`tfx`]) and USC-HairSalon `.data`
//!   ([`hairsalon`]);
//! * hair meshes in and out as Wavefront OBJ ([`obj`]), beside the JSON of
//!   [`crate::hairmesh::file`];
//! * presets from files ([`resolve_preset`]) and the hair mesh a preset
//!   names ([`preset_hair_mesh`]): the preset module itself owns no I/O.
//!
//! Every choice by file name goes through [`FileKind::of_name`] and its
//! table [`EXTENSIONS`]: the CLI, the viewer's drops and its downloads.
//! The formats' modules parse and write bytes; this one reads files.

pub mod cyhair;
pub mod export;
pub mod groom;
pub mod hairsalon;
pub mod obj;
pub mod tfx;
pub mod usd;

pub use export::StrandExport;

use crate::hairmesh::file::FileError;
use crate::hairmesh::{builtin, HairMesh};
use crate::preset::{builtin_preset, Preset, PresetError};
use groom::{Groom, GroomError, GroomPlacement, UpAxis, MAX_GROOM_BYTES};
use std::path::Path;

/// What a file holds, as its extension says.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FileKind {
    /// JSON: a preset, or a hair mesh (its `format` says which).
    Json,
    /// A hair mesh as Wavefront OBJ.
    Obj,
    /// A groom as cyHair `.hair`.
    CyHair,
    /// A groom as USD: text, binary or a package.
    Usd,
    /// A groom as AMD TressFX `.tfx`.
    TressFx,
    /// A groom as a USC-HairSalon `.data` file.
    HairSalon,
    /// A picture.
    Png,
}

/// Every extension hairmesh knows (lower case, without the dot).
pub const EXTENSIONS: &[(&str, FileKind)] = &[
    ("json", FileKind::Json),
    ("obj", FileKind::Obj),
    ("hair", FileKind::CyHair),
    ("usda", FileKind::Usd),
    ("usd", FileKind::Usd),
    ("usdc", FileKind::Usd),
    ("usdz", FileKind::Usd),
    ("tfx", FileKind::TressFx),
    ("data", FileKind::HairSalon),
    ("png", FileKind::Png),
];

impl FileKind {
    /// The kind of a file named `name` (a path or a bare file name). A
    /// hair mesh or preset may be gzip'd: `NAME.json.gz` is JSON.
    pub fn of_name(name: &str) -> Option<FileKind> {
        let (stem, extension) = name.rsplit_once('.')?;
        if extension.eq_ignore_ascii_case("gz") {
            return Self::of_name(stem).filter(|k| matches!(k, FileKind::Json | FileKind::Obj));
        }
        Self::of_extension(extension)
    }

    /// The kind of `path`, by its extension (see [`FileKind::of_name`]).
    pub fn of(path: &Path) -> Option<FileKind> {
        Self::of_name(&path.file_name()?.to_string_lossy())
    }

    /// Whether a file named `name` is gzip'd, by its extension.
    pub fn is_gzipped(name: &str) -> bool {
        name.rsplit_once('.')
            .is_some_and(|(_, e)| e.eq_ignore_ascii_case("gz"))
    }

    /// The kind an extension (without the dot, any case) names.
    fn of_extension(extension: &str) -> Option<FileKind> {
        EXTENSIONS
            .iter()
            .find(|(e, _)| e.eq_ignore_ascii_case(extension))
            .map(|&(_, kind)| kind)
    }

    /// Whether this kind holds a groom.
    pub fn is_groom(self) -> bool {
        matches!(
            self,
            FileKind::CyHair | FileKind::Usd | FileKind::TressFx | FileKind::HairSalon
        )
    }
}

/// Resolves `--preset NAME|FILE`: a built-in name, else a JSON file path.
pub fn resolve_preset(name_or_path: &str) -> Result<Preset, PresetError> {
    if let Some(preset) = builtin_preset(name_or_path) {
        return Ok(preset);
    }
    let path = Path::new(name_or_path);
    if !path.exists() && !name_or_path.ends_with(".json") {
        return Err(PresetError::UnknownPreset(name_or_path.to_string()));
    }
    let text = crate::files::read_text(path).map_err(|e| PresetError::Io {
        path: name_or_path.to_string(),
        message: e.to_string(),
    })?;
    let mut preset = Preset::from_json(&text)?;
    // A hair mesh file named relative to the preset (as `fit` writes it)
    // is found beside the preset, wherever the command runs.
    let named = Path::new(&preset.hair_mesh);
    if builtin::builtin(&preset.hair_mesh).is_none() && named.is_relative() {
        if let Some(beside) = path.parent().map(|dir| dir.join(named)) {
            if beside.is_file() {
                preset.hair_mesh = beside.to_string_lossy().into_owned();
            }
        }
    }
    Ok(preset)
}

/// The hair mesh `preset` names: a built-in name, else a hair mesh file.
pub fn preset_hair_mesh(preset: &Preset) -> Result<HairMesh, PresetError> {
    if let Some(mesh) = builtin::builtin(&preset.hair_mesh) {
        return Ok(mesh);
    }
    let name = preset.hair_mesh.clone();
    load_hair_mesh(Path::new(&preset.hair_mesh)).map_err(|e| match e {
        // Not there or not readable: perhaps a misspelt built-in.
        FileError::Io { message, .. } => PresetError::HairMesh { name, message },
        // Read, but not a valid hair mesh: say what is wrong with it.
        invalid => PresetError::InvalidHairMesh {
            name,
            message: invalid.to_string(),
        },
    })
}

/// Reads and validates a hair mesh file: OBJ when the name ends in `.obj`,
/// else the JSON format.
pub fn load_hair_mesh(path: &Path) -> Result<HairMesh, FileError> {
    let text = crate::files::read_text(path).map_err(|e| FileError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    let name = path
        .file_name()
        .map_or_else(String::new, |s| s.to_string_lossy().into_owned());
    hair_mesh_from_text(&name, &text)
}

/// Parses the text of a hair mesh file named `name`: OBJ when the name
/// ends in `.obj` (its stem names the mesh unless the file does), else the
/// JSON format.
pub fn hair_mesh_from_text(name: &str, text: &str) -> Result<HairMesh, FileError> {
    if FileKind::of_name(name) == Some(FileKind::Obj) {
        let name = name.strip_suffix(".gz").unwrap_or(name);
        let stem = name.rsplit_once('.').map_or(name, |(stem, _)| stem);
        obj::from_obj(text, stem)
    } else {
        crate::hairmesh::file::from_json(text)
    }
}

/// `mesh` as the bytes of a file named `path`: OBJ when the name ends in
/// `.obj` (or `.obj.gz`), else the JSON format; gzip'd when it ends in
/// `.gz` (the counterpart of [`load_hair_mesh`]).
pub fn hair_mesh_bytes(mesh: &HairMesh, path: &Path) -> Vec<u8> {
    let text = if FileKind::of(path) == Some(FileKind::Obj) {
        obj::to_obj(mesh)
    } else {
        crate::hairmesh::file::to_json(mesh)
    };
    if FileKind::is_gzipped(&path.to_string_lossy()) {
        crate::files::gzipped(text.as_bytes())
    } else {
        text.into_bytes()
    }
}

/// How a groom file is read and placed: its up axis and scale (default:
/// what the file records), and the time code of an animated USD groom.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GroomReading {
    pub up: Option<UpAxis>,
    pub scale: Option<f32>,
    pub time_code: Option<f64>,
}

/// Reads a groom file, choosing the reader by extension. A USD stage's
/// arcs to other files are followed from the file's folder.
pub fn read_groom(path: &Path, reading: &GroomReading) -> Result<Groom, GroomError> {
    let shown = path.display();
    let kind = FileKind::of(path).filter(|kind| kind.is_groom());
    let Some(kind) = kind else {
        return Err(format!(
            "groom {shown}: unsupported extension; a groom is {}",
            groom_extensions()
        )
        .into());
    };
    let options = usd::UsdOptions {
        time_code: reading.time_code,
    };
    #[cfg(not(target_arch = "wasm32"))]
    if kind == FileKind::Usd {
        let unreadable = |e: std::io::Error| {
            format!(
                "cannot read groom {shown}: {}",
                crate::files::ReadError::from(e)
            )
        };
        crate::files::refuse_pipe(path).map_err(|e| format!("cannot read groom {shown}: {e}"))?;
        let size = std::fs::File::open(path)
            .and_then(|file| file.metadata())
            .map_err(unreadable)?
            .len();
        if size > MAX_GROOM_BYTES {
            return Err(format!(
                "groom {shown}: {size} bytes, over the {MAX_GROOM_BYTES}-byte limit of a groom"
            )
            .into());
        }
        return usd::read_usd_file(path, &options)
            .map_err(|e| format!("groom {shown}: {e}").into());
    }
    let bytes = crate::files::read_bytes(path, MAX_GROOM_BYTES)
        .map_err(|e| format!("cannot read groom {shown}: {e}"))?;
    groom_from_bytes(kind, bytes, &options).map_err(|e| format!("groom {shown}: {e}").into())
}

/// The groom formats, for messages: "a cyHair .hair, ... file".
fn groom_extensions() -> String {
    let names: Vec<String> = EXTENSIONS
        .iter()
        .filter(|(_, kind)| kind.is_groom())
        .map(|(extension, _)| format!(".{extension}"))
        .collect();
    format!("a {} file", names.join(", "))
}

/// [`read_groom`], then [`Groom::place`]: the groom in Y-up centimetres,
/// and how it got there. Errors name the file.
pub fn read_groom_placed(
    path: &Path,
    reading: &GroomReading,
) -> Result<(Groom, GroomPlacement), GroomError> {
    let mut groom = read_groom(path, reading)?;
    let placement = groom
        .place(reading.up, reading.scale)
        .map_err(|e| format!("groom {}: {e}", path.display()))?;
    Ok((groom, placement))
}

/// Parses a groom of `kind` from `bytes` (a USD file's arcs to other files
/// cannot be followed: there are none to read).
pub fn groom_from_bytes(
    kind: FileKind,
    bytes: Vec<u8>,
    options: &usd::UsdOptions,
) -> Result<Groom, GroomError> {
    match kind {
        FileKind::CyHair => cyhair::read_hair(&bytes),
        FileKind::TressFx => tfx::read_tfx(&bytes),
        FileKind::HairSalon => hairsalon::read_data(&bytes),
        _ => usd::read_usd_bytes(bytes, options),
    }
}
