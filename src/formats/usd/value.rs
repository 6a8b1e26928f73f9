//! The values the reader keeps of an attribute, converted from the
//! composed stage's [`sdf::Value`]s: lists and tuples of numbers flat (a
//! groom has millions of them), tokens and strings as text. Errors quote a
//! value as a `.usda` file spells it.

use openusd::sdf;

/// A parsed value.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum Value {
    Number(f64),
    Text(String),
    /// A list or tuple of numbers, or of tuples of `arity` numbers, flat.
    Numbers {
        values: Vec<f64>,
        arity: usize,
    },
    List(Vec<Value>),
}

/// A value as a `.usda` file spells it (errors quote what the file says):
/// long lists are cut after a few items, with their length.
impl std::fmt::Display for Value {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        const SHOWN: usize = 6;
        match self {
            Value::Number(n) => write!(f, "{n}"),
            Value::Text(t) => write!(f, "{t:?}"),
            Value::Numbers { values, arity } => {
                let items: Vec<String> = values
                    .chunks((*arity).max(1))
                    .take(SHOWN)
                    .map(|c| match c {
                        [n] => n.to_string(),
                        tuple => {
                            let inner: Vec<String> = tuple.iter().map(f64::to_string).collect();
                            format!("({})", inner.join(", "))
                        }
                    })
                    .collect();
                let count = values.len() / (*arity).max(1);
                let more = if count > SHOWN {
                    format!(", ... ({count} items)")
                } else {
                    String::new()
                };
                write!(f, "[{}{more}]", items.join(", "))
            }
            Value::List(items) => {
                let shown: Vec<String> = items.iter().take(SHOWN).map(|v| v.to_string()).collect();
                let more = if items.len() > SHOWN {
                    format!(", ... ({} items)", items.len())
                } else {
                    String::new()
                };
                write!(f, "[{}{more}]", shown.join(", "))
            }
        }
    }
}

impl Value {
    pub(super) fn text(&self) -> Option<&str> {
        match self {
            Value::Text(t) => Some(t),
            _ => None,
        }
    }

    /// The numbers of a list (an empty list is one too).
    pub(super) fn numbers(&self) -> Option<(&[f64], usize)> {
        match self {
            Value::Numbers { values, arity } => Some((values, *arity)),
            Value::List(items) if items.is_empty() => Some((&[], 1)),
            _ => None,
        }
    }
}

/// Numbers of a list of `arity`-tuples, flat.
fn flat<const N: usize, T: Copy + Into<f64>>(items: impl Iterator<Item = [T; N]>) -> Value {
    Value::Numbers {
        values: items.flat_map(|a| a.map(Into::into)).collect(),
        arity: N,
    }
}

impl Value {
    /// What the reader keeps of a composed value; `None` for kinds no read
    /// attribute has (dictionaries, list ops, paths).
    pub(super) fn from_sdf(value: &sdf::Value) -> Option<Value> {
        use sdf::Value as V;
        let scalar = |n: f64| Some(Value::Number(n));
        let list = |values: Vec<f64>| Some(Value::Numbers { values, arity: 1 });
        match value {
            V::Bool(b) => scalar(f64::from(u8::from(*b))),
            V::Uchar(n) => scalar((*n).into()),
            V::Int(n) => scalar((*n).into()),
            V::Uint(n) => scalar((*n).into()),
            V::Int64(n) => scalar(*n as f64),
            V::Uint64(n) => scalar(*n as f64),
            V::Half(n) => scalar(n.to_f64()),
            V::Float(n) => scalar((*n).into()),
            V::Double(n) => scalar(*n),
            V::TimeCode(t) => scalar(t.0),
            V::IntVec(v) => list(v.iter().map(|&n| n.into()).collect()),
            V::UintVec(v) => list(v.iter().map(|&n| n.into()).collect()),
            V::Int64Vec(v) => list(v.iter().map(|&n| n as f64).collect()),
            V::Uint64Vec(v) => list(v.iter().map(|&n| n as f64).collect()),
            V::UcharVec(v) => list(v.iter().map(|&n| n.into()).collect()),
            V::HalfVec(v) => list(v.iter().map(|n| n.to_f64()).collect()),
            V::FloatVec(v) => list(v.iter().map(|&n| n.into()).collect()),
            V::DoubleVec(v) => list(v.clone()),
            V::String(s) => Some(Value::Text(s.clone())),
            V::Token(t) => Some(Value::Text(t.to_string())),
            V::StringVec(v) => Some(Value::List(v.iter().cloned().map(Value::Text).collect())),
            V::TokenVec(v) => Some(Value::List(
                v.iter().map(|t| Value::Text(t.to_string())).collect(),
            )),
            V::Vec2f(v) => Some(flat([[v.x, v.y]].into_iter())),
            V::Vec2d(v) => Some(flat([[v.x, v.y]].into_iter())),
            V::Vec3f(v) => Some(flat([[v.x, v.y, v.z]].into_iter())),
            V::Vec3d(v) => Some(flat([[v.x, v.y, v.z]].into_iter())),
            V::Vec3h(v) => Some(flat(
                [[v.x.to_f64(), v.y.to_f64(), v.z.to_f64()]].into_iter(),
            )),
            V::Vec3fVec(v) => Some(flat(v.iter().map(|p| [p.x, p.y, p.z]))),
            V::Vec3dVec(v) => Some(flat(v.iter().map(|p| [p.x, p.y, p.z]))),
            V::Vec3hVec(v) => Some(flat(
                v.iter().map(|p| [p.x.to_f64(), p.y.to_f64(), p.z.to_f64()]),
            )),
            V::Quatf(q) => Some(flat([[q.w, q.x, q.y, q.z]].into_iter())),
            V::Quatd(q) => Some(flat([[q.w, q.x, q.y, q.z]].into_iter())),
            V::Quath(q) => Some(flat(
                [[q.w.to_f64(), q.x.to_f64(), q.y.to_f64(), q.z.to_f64()]].into_iter(),
            )),
            V::Matrix4d(m) => Some(Value::Numbers {
                values: m.0.to_vec(),
                arity: 1,
            }),
            _ => None,
        }
    }
}
