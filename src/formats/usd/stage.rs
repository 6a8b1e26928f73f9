//! What the reader keeps of a prim (its path and authored attributes), what
//! the walk over the layer collects, and how an attribute's value and a
//! prim's transform are read from it.

use super::super::groom::GroomError;
use super::parser::Value;
use glam::{DMat4, DQuat, DVec3, Vec3};

/// One attribute as authored.
pub(super) struct Attribute {
    pub(super) name: String,
    pub(super) value: Value,
    pub(super) interpolation: Option<String>,
    pub(super) line: usize,
}

/// A prim's path and attributes.
pub(super) struct Prim {
    pub(super) path: String,
    pub(super) attributes: Vec<Attribute>,
}

impl Prim {
    pub(super) fn attribute(&self, name: &str) -> Option<&Attribute> {
        // An authored default wins over time samples of the same name.
        self.attributes.iter().find(|a| a.name == name).or_else(|| {
            let sampled = format!("{name}.timeSamples");
            self.attributes.iter().find(|a| a.name == sampled)
        })
    }
}

/// What the walk over the layer collects.
#[derive(Default)]
pub(super) struct Reading {
    pub(super) groom_points: Vec<Vec3>,
    pub(super) counts: Vec<u32>,
    pub(super) widths: Vec<Option<f32>>,
    pub(super) curves_prims: Vec<String>,
    pub(super) other_prims: Vec<String>,
    pub(super) notes: Vec<String>,
}

/// The prim's value of a time-sampled or default attribute: a default as
/// is, samples at their earliest time.
pub(super) fn authored<'a>(
    prim: &'a Prim,
    name: &str,
    notes: &mut Vec<String>,
) -> Option<&'a Attribute> {
    let attribute = prim.attribute(name)?;
    if attribute.name.ends_with(".timeSamples") && matches!(attribute.value, Value::Samples(_)) {
        let earliest = earliest_sample(attribute).map_or(f64::INFINITY, |(t, _)| t);
        notes.push(format!(
            "{}: {name} has time samples; the one at time {earliest} is read",
            prim.path
        ));
    }
    Some(attribute)
}

/// The value of an attribute, taking the earliest time sample.
pub(super) fn sampled(attribute: &Attribute) -> &Value {
    earliest_sample(attribute).map_or(&attribute.value, |(_, v)| v)
}

/// The earliest time sample (time, value) of a time-sampled attribute.
pub(super) fn earliest_sample(attribute: &Attribute) -> Option<(f64, &Value)> {
    let Value::Samples(samples) = &attribute.value else {
        return None;
    };
    if !attribute.name.ends_with(".timeSamples") {
        return None;
    }
    samples
        .iter()
        .filter_map(|(k, v)| match k {
            Value::Number(t) => Some((*t, v)),
            _ => None,
        })
        .min_by(|a, b| a.0.total_cmp(&b.0))
}

/// `parent` times the prim's own `xformOpOrder`.
pub(super) fn local_transform(prim: &Prim, parent: DMat4) -> Result<DMat4, GroomError> {
    let Some(order) = prim.attribute("xformOpOrder") else {
        return Ok(parent);
    };
    let ops: Vec<String> = match &order.value {
        Value::List(items) => items
            .iter()
            .filter_map(|v| v.text().map(str::to_string))
            .collect(),
        _ => Vec::new(),
    };
    let mut matrix = parent;
    for op in ops {
        if op == "!resetXformStack!" {
            matrix = DMat4::IDENTITY;
            continue;
        }
        let (inverted, name) = match op.strip_prefix("!invert!") {
            Some(name) => (true, name),
            None => (false, op.as_str()),
        };
        let attribute = prim.attribute(name).ok_or_else(|| {
            format!(
                "{}: xformOpOrder names {name}, which is not authored",
                prim.path
            )
        })?;
        let numbers = sampled(attribute)
            .numbers()
            .map(|(v, _)| v.to_vec())
            .or_else(|| match sampled(attribute) {
                Value::Number(n) => Some(vec![*n]),
                _ => None,
            });
        let kind = name.strip_prefix("xformOp:").unwrap_or(name);
        let kind = kind.split(':').next().unwrap_or(kind);
        let bad = || {
            format!(
                "line {}: {} of {} is not {kind}'s numbers",
                attribute.line, name, prim.path
            )
        };
        let v = numbers.ok_or_else(bad)?;
        let vec3 = |v: &[f64]| {
            if v.len() == 3 {
                Ok(DVec3::new(v[0], v[1], v[2]))
            } else {
                Err(bad())
            }
        };
        let op_matrix = match kind {
            "translate" => DMat4::from_translation(vec3(&v)?),
            "scale" => DMat4::from_scale(vec3(&v)?),
            "rotateX" | "rotateY" | "rotateZ" if v.len() == 1 => {
                let angle = v[0].to_radians();
                match kind {
                    "rotateX" => DMat4::from_rotation_x(angle),
                    "rotateY" => DMat4::from_rotation_y(angle),
                    _ => DMat4::from_rotation_z(angle),
                }
            }
            _ if kind.len() == 9 && kind.starts_with("rotate") => {
                // rotateXYZ: X applied first, then Y, then Z.
                let angles = vec3(&v)?;
                let mut m = DMat4::IDENTITY;
                for axis in kind[6..].chars() {
                    let r = match axis {
                        'X' => DMat4::from_rotation_x(angles.x.to_radians()),
                        'Y' => DMat4::from_rotation_y(angles.y.to_radians()),
                        'Z' => DMat4::from_rotation_z(angles.z.to_radians()),
                        _ => {
                            return Err(format!("{}: unknown transform op {name}", prim.path).into())
                        }
                    };
                    m = r * m;
                }
                m
            }
            "orient" if v.len() == 4 => {
                DMat4::from_quat(DQuat::from_xyzw(v[1], v[2], v[3], v[0]).normalize())
            }
            // USD matrices are row-major with row vectors: the transpose of glam's.
            "transform" if v.len() == 16 => DMat4::from_cols_array(&v.try_into().expect("16")),
            _ => return Err(format!("{}: transform op {name} is not supported", prim.path).into()),
        };
        let op_matrix = if inverted {
            op_matrix.inverse()
        } else {
            op_matrix
        };
        matrix *= op_matrix;
    }
    if !matrix.is_finite() {
        return Err(format!("{}: its transform is not finite", prim.path).into());
    }
    Ok(matrix)
}
