//! What the reader keeps of a prim (its path and the attributes a groom
//! needs, resolved at the time code read), what the walk over the stage
//! collects, and a prim's transform.

use super::super::groom::GroomError;
use super::value::Value;
use glam::{DMat4, DQuat, DVec3, Vec3};

/// One attribute's value at the time code read.
pub(super) struct Attribute {
    pub(super) name: String,
    pub(super) value: Value,
    pub(super) interpolation: Option<String>,
}

/// A prim's path and attributes.
pub(super) struct Prim {
    pub(super) path: String,
    pub(super) attributes: Vec<Attribute>,
}

impl Prim {
    pub(super) fn attribute(&self, name: &str) -> Option<&Attribute> {
        self.attributes.iter().find(|a| a.name == name)
    }
}

/// What the walk over the stage collects.
#[derive(Default)]
pub(super) struct Reading {
    pub(super) groom_points: Vec<Vec3>,
    pub(super) counts: Vec<u32>,
    pub(super) widths: Vec<Option<f32>>,
    pub(super) curves_prims: Vec<String>,
    pub(super) other_prims: Vec<String>,
    pub(super) notes: Vec<String>,
}

/// `xformOpOrder` as USD allows it: `!resetXformStack!` first if at
/// all, no op twice (USD would apply it twice; it is a mistake).
fn check_op_order(path: &str, ops: &[String]) -> Result<(), GroomError> {
    if let Some(k) = ops.iter().skip(1).position(|op| op == "!resetXformStack!") {
        return Err(format!(
            "{path}: xformOpOrder has !resetXformStack! at position {}: it may only come first",
            k + 1
        )
        .into());
    }
    if let Some(op) = ops
        .iter()
        .enumerate()
        .find_map(|(k, op)| ops[..k].contains(op).then_some(op))
    {
        return Err(format!("{path}: xformOpOrder names {op} twice").into());
    }
    Ok(())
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
    check_op_order(&prim.path, &ops)?;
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
        let numbers =
            attribute
                .value
                .numbers()
                .map(|(v, _)| v.to_vec())
                .or_else(|| match &attribute.value {
                    Value::Number(n) => Some(vec![*n]),
                    _ => None,
                });
        let kind = name.strip_prefix("xformOp:").unwrap_or(name);
        let kind = kind.split(':').next().unwrap_or(kind);
        let bad = || {
            format!(
                "{}: {name} is {}, not {kind}'s numbers",
                prim.path, attribute.value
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
