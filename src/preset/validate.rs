//! Range checks: every key against the valid range of its entry in the key
//! table ([`super::keys`]), plus the one limit that spans keys (strands x
//! vertices). The first offender is named, in a fixed order that the CLI's
//! messages depend on: the version, the whole numbers, the total vertex
//! count, the reals and colours (shading's first, then strands and styling
//! in table order), and last the hair mesh name.

use super::error::PresetError;
use super::keys::{key_of, keys, Kind, Section, SECTIONS};
use super::look::{Preset, MAX_TOTAL_VERTICES, MIN_PRESET_VERSION, PRESET_VERSION};
use std::ops::RangeInclusive;

fn out_of_range(key: &str, value: String, rule: String) -> PresetError {
    PresetError::OutOfRange {
        key: key.to_string(),
        value,
        rule,
    }
}

impl Preset {
    /// Checks every value against its range, naming the first offender.
    pub fn validate(&self) -> Result<(), PresetError> {
        self.check_version()?;
        self.check_counts()?;
        self.check_total_vertices()?;
        self.check_reals()?;
        self.check_hair_mesh()
    }

    fn check_version(&self) -> Result<(), PresetError> {
        for key in keys() {
            if let Kind::Version(field) = &key.kind {
                let version = *(field.get)(self);
                if !(MIN_PRESET_VERSION..=PRESET_VERSION).contains(&version) {
                    return Err(PresetError::Version(version));
                }
            }
        }
        Ok(())
    }

    fn check_counts(&self) -> Result<(), PresetError> {
        for key in keys() {
            if let Kind::Count {
                field,
                valid: Some(valid),
                ..
            } = &key.kind
            {
                let value = *(field.get)(self);
                if !valid.contains(&value) {
                    return Err(out_of_range(
                        key.name,
                        value.to_string(),
                        format!("must be in {}..={}", valid.start(), valid.end()),
                    ));
                }
            }
        }
        Ok(())
    }

    /// Strands x vertices must fit a machine; a look past it is named by
    /// its strand count.
    fn check_total_vertices(&self) -> Result<(), PresetError> {
        let strands = &self.strands;
        let total = strands.count as u64 * (strands.segments as u64 + 1);
        if total <= MAX_TOTAL_VERTICES {
            return Ok(());
        }
        Err(out_of_range(
            key_of(self, &strands.count).name,
            strands.count.to_string(),
            format!(
                "{} strands x {} vertices = {total} vertices exceeds the {MAX_TOTAL_VERTICES} a machine can hold",
                strands.count,
                strands.segments + 1
            ),
        ))
    }

    /// Reals and colour components, shading's first.
    fn check_reals(&self) -> Result<(), PresetError> {
        let rendering = SECTIONS.iter().filter(|s| s.rendering_only);
        let generation = SECTIONS.iter().filter(|s| !s.rendering_only);
        for section in rendering.chain(generation) {
            self.check_section_reals(section)?;
        }
        Ok(())
    }

    fn check_section_reals(&self, section: &Section) -> Result<(), PresetError> {
        for key in section.keys {
            match &key.kind {
                Kind::Real { field, valid, .. } => check_real(key.name, *(field.get)(self), valid)?,
                Kind::Rgb { field, valid } => check_rgb(key.name, (field.get)(self), valid)?,
                Kind::OptionalRgb { field, valid } => {
                    if let Some(colour) = (field.get)(self) {
                        check_rgb(key.name, colour, valid)?;
                    }
                }
                _ => {}
            }
        }
        Ok(())
    }

    fn check_hair_mesh(&self) -> Result<(), PresetError> {
        for key in keys() {
            if let Kind::HairMesh(field) = &key.kind {
                if (field.get)(self).trim().is_empty() {
                    return Err(out_of_range(
                        key.name,
                        "\"\"".into(),
                        "must name a built-in hair mesh or a file".into(),
                    ));
                }
            }
        }
        Ok(())
    }
}

fn check_real(name: &str, value: f32, valid: &RangeInclusive<f32>) -> Result<(), PresetError> {
    let (min, max) = (*valid.start(), *valid.end());
    if value.is_finite() && value >= min && value <= max {
        return Ok(());
    }
    Err(out_of_range(
        name,
        value.to_string(),
        format!("must be in [{min}, {max}]"),
    ))
}

/// Each component, named `shading.tint[0]` and so on.
fn check_rgb(
    name: &str,
    colour: &[f32; 3],
    valid: &RangeInclusive<f32>,
) -> Result<(), PresetError> {
    for (index, component) in colour.iter().enumerate() {
        check_real(&format!("{name}[{index}]"), *component, valid)?;
    }
    Ok(())
}
