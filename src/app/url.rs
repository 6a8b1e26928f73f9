//! The look in the page's URL hash: readable `key=value` pairs joined by
//! `&`, with the preset keys of the CLI, e.g.
//! `#preset=curly&curl.rotations=5&strands.count=40000`.
//!
//! `preset=NAME` names the built-in the look starts from; only values that
//! differ from it follow, in preset key order. Numbers are written in their
//! shortest exact form, so decoding reproduces the look bit for bit. Unknown
//! or malformed pairs are skipped with a notice and the rest still applies.
//! Page options are not part of the look: `embed=1` (only the canvas),
//! `scene=crowd` with `characters=N`, `lod=0`, `lod_pixels=α`,
//! `animate=1`, `motion=turn`, `explicit=1`, `light=YAW,PITCH`, `lighting=sun-sky` and
//! `view=standard` (see [`SceneControls`]); only those that
//! differ from the defaults are written.

use crate::camera::LightDirection;
use crate::dynamics::HeadMotion;
use crate::hairmesh::builtin;
use crate::lighting::{Lighting, LightingRig, ViewTransform};
use crate::preset::keys::{self, Kind};
use crate::preset::{builtin_preset, flatten, Preset, DEFAULT_PRESET};
use serde_json::Value;
use thiserror::Error;

/// Why a page option's pair was skipped (the notice shown).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PageOptionError {
    #[error("ignored {key}={value}: expected 0 or 1")]
    NotAFlag { key: String, value: String },
    #[error("ignored scene={0}: expected single or crowd")]
    Scene(String),
    #[error("ignored characters={0}: expected 1..={MAX_CROWD}")]
    Characters(String),
    #[error("ignored lod_pixels={0}: expected 1..=1000")]
    LodPixels(String),
    #[error("ignored light={value}: {message}")]
    Light { value: String, message: String },
    #[error("ignored {key}={value}: {message}")]
    Value {
        key: &'static str,
        value: String,
        message: String,
    },
}

/// What the viewer shows besides the look: one character or a crowd, level
/// of detail, animation, and strands on the fly or stored (explicit).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SceneControls {
    /// `Some(n)`: a crowd of n characters.
    pub crowd: Option<u32>,
    pub lod: bool,
    /// LOD's α in pixels.
    pub lod_pixels: f32,
    /// Playing (the dynamics through `motion`, or where the look's
    /// dynamics are off the scripted head turn and sway); paused when false.
    pub animate: bool,
    /// The motion *play* simulates.
    pub motion: HeadMotion,
    pub explicit: bool,
    /// Where the key light comes from.
    pub light: LightDirection,
    /// The lighting rig and view transform.
    pub lighting: Lighting,
}

/// The motion *play* starts with: walking (drawn in place) keeps the hair
/// moving for as long as it plays.
pub const DEFAULT_MOTION: HeadMotion = HeadMotion::Walk;

/// Characters a crowd gets when none is asked for, and the most a page asks for.
pub const DEFAULT_CROWD: u32 = 100;
pub const MAX_CROWD: u32 = 256;

impl Default for SceneControls {
    fn default() -> Self {
        SceneControls {
            crowd: None,
            lod: true,
            lod_pixels: crate::lod::DEFAULT_LOD_PIXELS,
            animate: false,
            motion: DEFAULT_MOTION,
            explicit: false,
            light: LightDirection::default(),
            lighting: Lighting::default(),
        }
    }
}

/// Keys of page options (everything else in a hash is the look).
pub const PAGE_KEYS: [&str; 11] = [
    "embed",
    "scene",
    "characters",
    "lod",
    "lod_pixels",
    "animate",
    "motion",
    "explicit",
    "light",
    "lighting",
    "view",
];

impl SceneControls {
    fn pairs(&self) -> Vec<String> {
        let default = SceneControls::default();
        let mut pairs = Vec::new();
        if let Some(n) = self.crowd {
            pairs.push("scene=crowd".to_string());
            if n != DEFAULT_CROWD {
                pairs.push(format!("characters={n}"));
            }
        }
        if !self.lod {
            pairs.push("lod=0".into());
        }
        if self.lod_pixels != default.lod_pixels {
            pairs.push(format!("lod_pixels={}", self.lod_pixels));
        }
        if self.animate {
            pairs.push("animate=1".into());
        }
        if self.motion != default.motion {
            pairs.push(format!("motion={}", self.motion.name()));
        }
        if self.explicit {
            pairs.push("explicit=1".into());
        }
        if self.light != default.light {
            pairs.push(format!("light={}", self.light));
        }
        if self.lighting.rig != default.lighting.rig {
            pairs.push(format!("lighting={}", self.lighting.rig));
        }
        if self.lighting.view != default.lighting.view {
            pairs.push(format!("view={}", self.lighting.view));
        }
        pairs
    }

    /// Applies one page pair; an error names what is wrong.
    fn apply(&mut self, key: &str, value: &str) -> Result<(), PageOptionError> {
        let lighting = |key: &'static str| {
            move |e: crate::camera::ArgumentError| PageOptionError::Value {
                key,
                value: crate::preset::echoed(value),
                message: e.to_string(),
            }
        };
        let flag = |value: &str| match value {
            "1" | "true" => Ok(true),
            "0" | "false" => Ok(false),
            _ => Err(PageOptionError::NotAFlag {
                key: key.to_string(),
                value: value.to_string(),
            }),
        };
        match key {
            "scene" => match value {
                "crowd" => self.crowd = Some(self.crowd.unwrap_or(DEFAULT_CROWD)),
                "single" => self.crowd = None,
                _ => return Err(PageOptionError::Scene(value.to_string())),
            },
            "characters" => match value.parse::<u32>() {
                Ok(n) if (1..=MAX_CROWD).contains(&n) => {
                    self.crowd = Some(n);
                }
                _ => return Err(PageOptionError::Characters(value.to_string())),
            },
            "lod" => self.lod = flag(value)?,
            "lod_pixels" => match value.parse::<f32>() {
                Ok(v) if (1.0..=1000.0).contains(&v) => self.lod_pixels = v,
                _ => return Err(PageOptionError::LodPixels(value.to_string())),
            },
            "animate" => self.animate = flag(value)?,
            "motion" => {
                self.motion = value.parse().map_err(|message| PageOptionError::Value {
                    key: "motion",
                    value: crate::preset::echoed(value),
                    message,
                })?
            }
            "explicit" => self.explicit = flag(value)?,
            "light" => {
                self.light = LightDirection::parse(value).map_err(|e| PageOptionError::Light {
                    value: value.to_string(),
                    message: e.to_string(),
                })?
            }
            "lighting" => {
                self.lighting.rig = LightingRig::parse(value).map_err(lighting("lighting"))?
            }
            "view" => self.lighting.view = ViewTransform::parse(value).map_err(lighting("view"))?,
            _ => {}
        }
        Ok(())
    }
}

/// What a hash decodes to.
#[derive(Clone, Debug, PartialEq)]
pub struct UrlLook {
    /// The built-in preset named by `preset=` (or the default).
    pub base: String,
    pub preset: Preset,
    /// `embed=1`: show only the canvas.
    pub embed: bool,
    pub scene: SceneControls,
    /// One line per pair that could not be applied.
    pub notices: Vec<String>,
}

fn percent_encode(text: &str) -> String {
    let mut out = String::new();
    for byte in text.bytes() {
        if byte.is_ascii_alphanumeric() || b"-._~,/".contains(&byte) {
            out.push(byte as char);
        } else {
            out.push_str(&format!("%{byte:02X}"));
        }
    }
    out
}

fn percent_decode(text: &str) -> Option<String> {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'%' => {
                let hex = std::str::from_utf8(bytes.get(i + 1..i + 3)?).ok()?;
                out.push(u8::from_str_radix(hex, 16).ok()?);
                i += 3;
            }
            b'+' => {
                out.push(b' ');
                i += 1;
            }
            byte => {
                out.push(byte);
                i += 1;
            }
        }
    }
    String::from_utf8(out).ok()
}

/// A leaf value as it appears in the URL.
fn format_value(value: &Value) -> String {
    match value {
        Value::String(s) => percent_encode(s),
        Value::Array(items) => items.iter().map(format_value).collect::<Vec<_>>().join(","),
        // Preset reals are f32: print the shortest text that reads back as
        // the same f32, not the f64 widening (0.1f32 is "0.1", not
        // "0.10000000149011612").
        Value::Number(n) if n.is_f64() => format!("{}", n.as_f64().unwrap_or(0.0) as f32),
        other => other.to_string(),
    }
}

/// The hash (without `#`) for `preset`, relative to built-in `base`.
pub fn encode(preset: &Preset, base: &str, embed: bool) -> String {
    encode_page(preset, base, embed, &SceneControls::default())
}

/// [`encode`] with the scene's page options.
pub fn encode_page(preset: &Preset, base: &str, embed: bool, scene: &SceneControls) -> String {
    let base_preset = builtin_preset(base).unwrap_or_default();
    let base_leaves = flatten(&base_preset.to_value());
    let leaves = flatten(&preset.to_value());
    let mut pairs = vec![format!("preset={}", percent_encode(base))];
    // In preset key order; an optional key the base sets and the look does
    // not (e.g. `shading.color`) travels as `null`.
    for key in crate::preset::preset_keys() {
        let value = leaves.iter().find(|(k, _)| *k == key).map(|(_, v)| v);
        let base_value = base_leaves.iter().find(|(k, _)| *k == key).map(|(_, v)| v);
        match (value, base_value) {
            (Some(value), base_value) if Some(value) != base_value => {
                pairs.push(format!("{key}={}", format_value(value)))
            }
            (None, Some(_)) => pairs.push(format!("{key}=null")),
            _ => {}
        }
    }
    pairs.extend(scene.pairs());
    if embed {
        pairs.push("embed=1".into());
    }
    pairs.join("&")
}

/// Decodes a hash (with or without the leading `#`).
pub fn decode(hash: &str) -> UrlLook {
    let hash = hash.strip_prefix('#').unwrap_or(hash);
    let mut notices = Vec::new();
    let pairs: Vec<(String, String)> = hash
        .split('&')
        .filter(|pair| !pair.is_empty())
        .filter_map(|pair| {
            let decoded = pair
                .split_once('=')
                .and_then(|(k, v)| Some((percent_decode(k)?, percent_decode(v)?)));
            if decoded.is_none() {
                notices.push(format!("ignored {pair:?}: expected key=value"));
            }
            decoded
        })
        .collect();
    // A key given twice is probably a link edited by hand: the last value
    // applies, as in a browser's own query parsing, and the notice says so.
    for (index, (key, _)) in pairs.iter().enumerate() {
        if pairs[..index].iter().any(|(earlier, _)| earlier == key)
            && !pairs[index + 1..].iter().any(|(later, _)| later == key)
        {
            notices.push(format!(
                "{key} is given more than once; the last value applies"
            ));
        }
    }
    let mut base = DEFAULT_PRESET.to_string();
    let mut embed = false;
    let mut scene = SceneControls::default();
    for (key, value) in &pairs {
        if PAGE_KEYS.contains(&key.as_str()) && key != "embed" {
            if let Err(notice) = scene.apply(key, value) {
                notices.push(notice.to_string());
            }
            continue;
        }
        match key.as_str() {
            "preset" if builtin_preset(value).is_some() => base = value.clone(),
            "preset" => notices.push(format!(
                "ignored preset={value}: no built-in preset by that name"
            )),
            "embed" => embed = value == "1" || value == "true",
            _ => {}
        }
    }
    let mut preset = builtin_preset(&base).expect("base is a built-in");
    for (key, value) in &pairs {
        if key == "preset" || PAGE_KEYS.contains(&key.as_str()) {
            continue;
        }
        let spec = keys::key(key);
        // A page cannot read files: only built-in hair meshes.
        let names_a_file = spec.is_some_and(|k| matches!(k.kind, Kind::HairMesh(_)))
            && builtin::builtin(value).is_none();
        if names_a_file {
            notices.push(format!(
                "ignored {key}={value}: not a built-in hair mesh ({})",
                builtin::NAMES.join(", ")
            ));
            continue;
        }
        // Arrays travel as comma-separated numbers.
        let is_array = spec.is_some_and(keys::Key::is_array);
        let json = if is_array && value != "null" {
            format!("[{value}]")
        } else {
            value.clone()
        };
        match preset.with_assignment(&format!("{key}={json}")) {
            Ok(next) => preset = next,
            Err(e) => notices.push(format!("ignored {key}={value}: {e}")),
        }
    }
    UrlLook {
        base,
        preset,
        embed,
        scene,
        notices,
    }
}
