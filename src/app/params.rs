//! The overlay's view of the preset key table ([`crate::preset::keys`]):
//! each section with its sliders (label, Table 1 symbol, range, tooltip)
//! and the keys that have controls of their own, and typed access to the
//! field behind a key. Nothing here spells a key: the table does. Sections
//! are named like the preset sections and the files in `src/style/` (Fuzz
//! <-> `fuzz` <-> fuzz.rs <-> fuzz.wgsl).

use crate::preset::keys::{self, Key};
use crate::preset::Preset;

/// How a parameter is edited.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Kind {
    Real {
        min: f32,
        max: f32,
        logarithmic: bool,
    },
    Count {
        min: u32,
        max: u32,
        logarithmic: bool,
    },
}

/// One slider of the overlay.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamSpec {
    /// The preset key (`curl.rotations`), shared with files, `--set` and URLs.
    pub key: &'static str,
    pub label: &'static str,
    /// The symbol in the supplement's Table 1, if the parameter is one of its.
    pub symbol: &'static str,
    pub kind: Kind,
    pub tooltip: &'static str,
}

impl ParamSpec {
    /// The slider of `key`, if it is a number.
    pub fn of(key: &'static Key) -> Option<ParamSpec> {
        let kind = match &key.kind {
            keys::Kind::Real { slider, .. } => Kind::Real {
                min: slider.min,
                max: slider.max,
                logarithmic: slider.logarithmic,
            },
            keys::Kind::Count { slider, .. } => Kind::Count {
                min: slider.min,
                max: slider.max,
                logarithmic: slider.logarithmic,
            },
            _ => return None,
        };
        Some(ParamSpec {
            key: key.name,
            label: key.label,
            symbol: key.symbol,
            kind,
            tooltip: key.tooltip,
        })
    }
}

/// A section of the overlay: a heading, its sliders, and its keys with
/// controls of their own.
pub struct Section {
    /// The preset section (`curl`), also what "reset" restores.
    pub name: &'static str,
    pub title: &'static str,
    /// Open when the overlay first shows.
    pub open: bool,
    /// Applies to a stored groom too (shading): enabled while one is shown.
    pub rendering_only: bool,
    pub params: Vec<ParamSpec>,
    /// The model and the colours, drawn after the sliders.
    pub other_keys: Vec<&'static Key>,
}

/// Every section, in overlay order (the table's).
pub fn sections() -> Vec<Section> {
    keys::SECTIONS
        .iter()
        .map(|section| Section {
            name: section.name,
            title: section.title,
            open: section.open,
            rendering_only: section.rendering_only,
            params: section.keys.iter().filter_map(ParamSpec::of).collect(),
            other_keys: section.keys.iter().filter(|k| !k.is_slider()).collect(),
        })
        .collect()
}

/// Mutable access to the field behind a key.
pub enum FieldMut<'a> {
    Real(&'a mut f32),
    Count(&'a mut u32),
}

/// The field of `preset` that `key` names, if it is a number.
pub fn field_mut<'a>(preset: &'a mut Preset, key: &str) -> Option<FieldMut<'a>> {
    match &keys::key(key)?.kind {
        keys::Kind::Real { field, .. } => Some(FieldMut::Real((field.get_mut)(preset))),
        keys::Kind::Count { field, .. } => Some(FieldMut::Count((field.get_mut)(preset))),
        _ => None,
    }
}

/// Copies preset section `section` of `from` into `to` (the per-section reset).
pub fn copy_section(to: &mut Preset, from: &Preset, section: &str) {
    if let Some(section) = keys::section(section) {
        (section.copy)(to, from);
    }
}
