//! Style presets: the whole look as one JSON document.
//!
//! ```json
//! { "version": 1, "hair_mesh": "long",
//!   "strands": { "count": 100000, "segments": 32, "seed": 1, "width": 0.008 },
//!   "fuzz": { ... }, "frizz": { ... }, "kink": { ... }, "curl": { ... }, "clump": { ... },
//!   "shading": { "model": "physical", "melanin": 0.55, "melanin_redness": 0.3,
//!                "tint": [1, 1, 1], "roughness": 0.35, "cuticle_tilt": 2.0,
//!                "specular": 1.0, "variation": 0.3 } }
//! ```
//!
//! Keys are fixed and shared by preset files, `--set` on the CLI and the
//! viewer's URL and overlay; [`keys`] is their one table (name, field,
//! valid range, slider, symbol, tooltip). Every field has a default
//! (`#[serde(default)]`), so an older or partial file still loads; a key
//! this version does not know is an error that names it, never silently
//! dropped. Values are range-checked by [`Preset::validate`]
//! (`preset/validate.rs`), and the built-in looks are JSON overlays on the
//! default (`preset/builtins/*.json`). Nothing here reads files: callers
//! pass text.

mod builtins;
pub mod keys;
mod validate;

pub use builtins::{builtin_overlay, builtin_preset, builtin_presets, DEFAULT_PRESET};

use crate::hairmesh::builtin;
use crate::style::{Clump, Curl, Frizz, Fuzz, Kink};
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};
use thiserror::Error;

/// The preset format version this code writes and the newest it reads.
pub const PRESET_VERSION: u32 = 1;
/// The oldest preset format version this code reads (the first one).
pub const MIN_PRESET_VERSION: u32 = 1;

/// The largest strand count accepted (the paper's models are 100 000).
pub const MAX_STRANDS: u32 = 4_000_000;
/// The most segments per strand.
pub const MAX_SEGMENTS: u32 = 256;
/// Upper bound on strands x vertices, i.e. 4 GiB of generated vertices: past
/// this, neither the GPU buffers nor an export fit a machine.
pub const MAX_TOTAL_VERTICES: u64 = 1 << 27;
/// Largest clump grid (m x m texels in the tip texture).
pub const MAX_CLUMP_GRID: u32 = 256;
/// Largest length parameter, in cm: anything longer is a typo, not a look.
pub const MAX_LENGTH: f32 = 100.0;
/// Largest exponent and frequency accepted.
pub const MAX_EXPONENT: f32 = 64.0;
pub const MAX_FREQUENCY: f32 = 1000.0;
/// Narrowest highlight: below this the Gaussian lobes are narrower than a
/// real cuticle's scatter and alias.
pub const MIN_ROUGHNESS: f32 = 0.1;
/// Largest cuticle tilt, degrees (human hair: about 2 to 4).
pub const MAX_CUTICLE_TILT: f32 = 10.0;

/// Strand generation parameters.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Strands {
    /// Number of strands over the whole hair mesh.
    pub count: u32,
    /// Segments per strand (vertices = segments + 1); a power of two keeps
    /// vertex level of detail exact.
    pub segments: u32,
    /// Seed of root positions and per-strand random numbers.
    pub seed: u32,
    /// Strand width at the root, in cm (it tapers toward the tip).
    pub width: f32,
}

impl Default for Strands {
    fn default() -> Self {
        Strands {
            count: 100_000,
            segments: 32,
            seed: 1,
            width: 0.008,
        }
    }
}

/// Which fibre shading model draws the hair.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ShadingModel {
    /// R, TT and TRT lobes plus multiple scattering (src/shading.rs).
    #[default]
    Physical,
    /// Kajiya-Kay with Scheuermann's two shifted highlights, kept for comparison.
    KajiyaKay,
}

impl ShadingModel {
    pub const NAMES: [&'static str; 2] = ["physical", "kajiya_kay"];
}

/// How the hair is shaded (rendering only: it never changes the strands).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Shading {
    /// `physical` (the default) or `kajiya_kay`.
    pub model: ShadingModel,
    /// Pigment: 0 white, about 0.25 blond, 0.5 light brown, 0.75 brown, 1 black.
    pub melanin: f32,
    /// Share of the melanin that is red pheomelanin, in [0, 1].
    pub melanin_redness: f32,
    /// A dye on top of the melanin, sRGB in [0, 1] (white: none).
    pub tint: [f32; 3],
    /// Longitudinal roughness: width of the highlights (β_R = roughness²).
    pub roughness: f32,
    /// Tilt of the cuticle scales, degrees: shifts the two highlights apart.
    pub cuticle_tilt: f32,
    /// A direct hair colour (sRGB), which replaces melanin and tint when
    /// set: older presets set it. It becomes the absorption that gives a
    /// volume of hair this colour (Chiang et al. 2016).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub color: Option<[f32; 3]>,
    /// Strength of the highlights (1 is natural, 0 is matte).
    pub specular: f32,
    /// Strand-to-strand colour variation in [0, 1].
    pub variation: f32,
}

impl Default for Shading {
    fn default() -> Self {
        Shading {
            model: ShadingModel::Physical,
            melanin: 0.55,
            melanin_redness: 0.3,
            tint: [1.0, 1.0, 1.0],
            roughness: 0.35,
            cuticle_tilt: 2.0,
            color: None,
            specular: 1.0,
            variation: 0.3,
        }
    }
}

impl Shading {
    /// The fibre's absorption per unit radius (linear RGB): from `color`
    /// when set, else melanin plus the dye.
    pub fn sigma_a(&self) -> glam::Vec3 {
        use crate::shading::{sigma_a_from_colour, sigma_a_from_melanin};
        let linear = |c: [f32; 3]| glam::Vec3::from_array(c.map(srgb_to_linear));
        match self.color {
            Some(colour) => sigma_a_from_colour(linear(colour)),
            None => {
                sigma_a_from_melanin(self.melanin, self.melanin_redness)
                    + sigma_a_from_colour(linear(self.tint))
            }
        }
    }

    /// The linear colour of a volume of this hair (the scalp's tint, the
    /// Kajiya-Kay albedo).
    pub fn albedo(&self) -> glam::Vec3 {
        crate::shading::colour_from_sigma_a(self.sigma_a())
    }
}

/// Converts an sRGB component to linear.
pub fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Converts a linear component to sRGB.
pub fn linear_to_srgb(c: f32) -> f32 {
    if c <= 0.0031308 {
        c * 12.92
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

/// A complete look: hair mesh, strands, the five styling operations and shading.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Preset {
    pub version: u32,
    /// A built-in hair mesh name or a path to a hair mesh JSON file.
    pub hair_mesh: String,
    pub strands: Strands,
    pub fuzz: Fuzz,
    pub frizz: Frizz,
    pub kink: Kink,
    pub curl: Curl,
    pub clump: Clump,
    pub shading: Shading,
}

impl Default for Preset {
    fn default() -> Self {
        Preset {
            version: PRESET_VERSION,
            hair_mesh: "long".into(),
            strands: Strands::default(),
            fuzz: Fuzz::default(),
            frizz: Frizz::default(),
            kink: Kink::default(),
            curl: Curl::default(),
            clump: Clump::default(),
            shading: Shading::default(),
        }
    }
}

/// Why a preset, a `--set` or a hair mesh reference was refused.
#[derive(Debug, Error)]
pub enum PresetError {
    #[error("preset JSON is malformed: {0}")]
    Json(String),
    #[error("unknown preset key{} {}", if .0.len() > 1 { "s" } else { "" }, .0.join(", "))]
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
    #[error("unknown preset {0:?} (try `hairmesh presets`)")]
    UnknownPreset(String),
    #[error("cannot read preset file {path}: {message}")]
    Io { path: String, message: String },
    #[error("hair_mesh {name:?} is neither a built-in ({}) nor a readable file: {message}", builtin::NAMES.join(", "))]
    HairMesh { name: String, message: String },
    #[error("hair_mesh {name:?}: {message}")]
    InvalidHairMesh { name: String, message: String },
}

/// Flattens a JSON object into `(dotted key, value)` leaves.
pub fn flatten(value: &Value) -> Vec<(String, Value)> {
    fn walk(prefix: &str, value: &Value, out: &mut Vec<(String, Value)>) {
        match value {
            Value::Object(map) => {
                for (key, child) in map {
                    let path = if prefix.is_empty() {
                        key.clone()
                    } else {
                        format!("{prefix}.{key}")
                    };
                    walk(&path, child, out);
                }
            }
            leaf => out.push((prefix.to_string(), leaf.clone())),
        }
    }
    let mut out = Vec::new();
    walk("", value, &mut out);
    out
}

/// The default preset as JSON with every optional key present: what the
/// type of a key is checked against.
pub fn key_template() -> Value {
    let mut template = Preset::default();
    for key in keys::keys() {
        if let keys::Kind::OptionalRgb { field, .. } = &key.kind {
            *(field.get_mut)(&mut template) = Some([0.0; 3]);
        }
    }
    template.to_value()
}

/// Every key a preset has, dotted, sorted by name: the order of a JSON
/// object's keys here, and of a URL's pairs.
pub fn preset_keys() -> Vec<String> {
    let mut names: Vec<String> = keys::keys().map(|key| key.name.to_string()).collect();
    names.sort();
    names
}

fn describe_type(value: &Value) -> &'static str {
    match value {
        Value::String(_) => "a string",
        Value::Bool(_) => "true or false",
        Value::Number(n) if n.is_u64() => "a non-negative integer",
        Value::Number(_) => "a number",
        Value::Array(items) if items.len() == 3 => "an array of 3 numbers",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object of keys (set them one by one, e.g. section.key=value)",
        _ => "a value",
    }
}

/// Whether `value` may stand where the default has `template`.
fn type_matches(template: &Value, value: &Value) -> bool {
    match (template, value) {
        (Value::Number(t), Value::Number(v)) if t.is_u64() => {
            v.is_u64() && v.as_u64().unwrap() <= u32::MAX as u64
        }
        (Value::Number(_), Value::Number(_)) => true,
        (Value::String(_), Value::String(_)) => true,
        (Value::Bool(_), Value::Bool(_)) => true,
        (Value::Array(t), Value::Array(v)) => {
            t.len() == v.len() && t.iter().zip(v).all(|(t, v)| type_matches(t, v))
        }
        _ => false,
    }
}

fn get_path<'a>(root: &'a Value, key: &str) -> Option<&'a Value> {
    key.split('.').try_fold(root, |node, part| node.get(part))
}

fn set_path(root: &mut Value, key: &str, value: Value) {
    let mut node = root;
    let parts: Vec<&str> = key.split('.').collect();
    for part in &parts[..parts.len() - 1] {
        if !node.get(*part).is_some_and(Value::is_object) {
            node[*part] = Value::Object(Map::new());
        }
        node = node.get_mut(*part).expect("just inserted");
    }
    node[parts[parts.len() - 1]] = value;
}

/// Generated strands larger than this get a note on their memory.
pub const LARGE_STRAND_BYTES: u64 = 1 << 30;

impl Preset {
    /// Bytes the generated strands take in memory, on the CPU (export) and
    /// on the GPU (one frame's vertex buffer) alike: 32 bytes per vertex
    /// (position, w, tangent, shade), `segments + 1` vertices per strand.
    pub fn strand_bytes(&self) -> u64 {
        self.strands.count as u64
            * (self.strands.segments as u64 + 1)
            * std::mem::size_of::<crate::layout::StrandVertex>() as u64
    }

    /// A one-line note on the memory a look needs, when it is large enough
    /// to matter (the documented maxima take gigabytes).
    pub fn memory_note(&self) -> Option<String> {
        let bytes = self.strand_bytes();
        (bytes > LARGE_STRAND_BYTES).then(|| {
            format!(
                "note: {} strands x {} vertices take {:.1} GiB of memory once generated ({} bytes per vertex)",
                self.strands.count,
                self.strands.segments + 1,
                bytes as f64 / (1u64 << 30) as f64,
                std::mem::size_of::<crate::layout::StrandVertex>()
            )
        })
    }
    pub fn to_value(&self) -> Value {
        serde_json::to_value(self).expect("presets always serialize")
    }

    pub fn to_json_pretty(&self) -> String {
        serde_json::to_string_pretty(self).expect("presets always serialize")
    }

    /// Parses a preset document: unknown keys and wrong types are reported by
    /// their dotted key, missing keys take defaults, and the result is validated.
    pub fn from_json(text: &str) -> Result<Preset, PresetError> {
        let value =
            crate::json::parse_strict(text).map_err(|e| PresetError::Json(e.to_string()))?;
        if !value.is_object() {
            return Err(PresetError::Json("the top level must be an object".into()));
        }
        Preset::from_value(&Preset::default(), &value)
    }

    /// Overlays the keys present in `value` on `base`.
    pub fn from_value(base: &Preset, value: &Value) -> Result<Preset, PresetError> {
        let template = key_template();
        let mut unknown = Vec::new();
        for (key, leaf) in flatten(value) {
            let spec = keys::key(&key);
            match get_path(&template, &key) {
                None => unknown.push(key),
                Some(_) if leaf.is_null() && spec.is_some_and(keys::Key::is_optional) => {}
                Some(_)
                    if spec.is_some_and(|k| matches!(k.kind, keys::Kind::Model(_)))
                        && !leaf
                            .as_str()
                            .is_some_and(|m| ShadingModel::NAMES.contains(&m)) =>
                {
                    return Err(PresetError::OutOfRange {
                        key,
                        value: leaf.to_string(),
                        rule: format!("must be one of {}", ShadingModel::NAMES.join(", ")),
                    })
                }
                Some(expected) if !type_matches(expected, &leaf) => {
                    return Err(PresetError::WrongType {
                        key,
                        expected: describe_type(expected),
                        got: leaf.to_string(),
                    })
                }
                Some(_) => {}
            }
        }
        if !unknown.is_empty() {
            return Err(PresetError::UnknownKeys(unknown));
        }
        let mut merged = base.to_value();
        for (key, leaf) in flatten(value) {
            set_path(&mut merged, &key, leaf);
        }
        let preset: Preset =
            serde_json::from_value(merged).map_err(|e| PresetError::Json(e.to_string()))?;
        preset.validate()?;
        Ok(preset)
    }

    /// Applies one `KEY=VALUE` assignment. VALUE is JSON; for string keys a
    /// bare word is accepted too (`hair_mesh=bob`).
    pub fn with_assignment(&self, assignment: &str) -> Result<Preset, PresetError> {
        let (key, raw) = assignment
            .split_once('=')
            .ok_or_else(|| PresetError::SetSyntax(assignment.to_string()))?;
        let key = key.trim();
        if key.is_empty() {
            return Err(PresetError::SetSyntax(assignment.to_string()));
        }
        let template = key_template();
        let expected = match get_path(&template, key) {
            None => return Err(PresetError::UnknownKeys(vec![key.to_string()])),
            Some(expected) => expected,
        };
        let value = match crate::json::parse_strict(raw.trim()) {
            Ok(value) => value,
            Err(_) if expected.is_string() => Value::String(raw.to_string()),
            Err(_) => {
                return Err(PresetError::WrongType {
                    key: key.to_string(),
                    expected: describe_type(expected),
                    got: raw.to_string(),
                })
            }
        };
        let mut overlay = Value::Object(Map::new());
        set_path(&mut overlay, key, value);
        Preset::from_value(self, &overlay)
    }
}
