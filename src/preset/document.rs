//! The preset as a JSON document: written pretty, read strictly (unknown
//! keys, wrong types and duplicates are errors that name the key), merged
//! over a base look (`from_value`: a partial file or a built-in overlay),
//! and one `KEY=VALUE` at a time (`--set`, the URL).

use super::error::PresetError;
use super::keys;
use super::look::{Preset, ShadingModel, LARGE_STRAND_BYTES};
use serde_json::{Map, Value};

/// Flattens a JSON object into `(dotted key, value)` leaves. An empty
/// object below the top is a leaf of its own (`{"strands": {"count": {}}}`
/// names `strands.count`), so that it is checked, never silently dropped.
pub fn flatten(value: &Value) -> Vec<(String, Value)> {
    // `root`: the document itself (an empty one is no leaf; an empty
    // object under any key, the empty key "" included, is).
    fn walk(prefix: &str, value: &Value, out: &mut Vec<(String, Value)>, root: bool) {
        match value {
            Value::Object(map) if map.is_empty() && !root => {
                out.push((prefix.to_string(), value.clone()))
            }
            Value::Object(map) => {
                for (key, child) in map {
                    let path = if prefix.is_empty() {
                        key.clone()
                    } else {
                        format!("{prefix}.{key}")
                    };
                    walk(&path, child, out, false);
                }
            }
            leaf => out.push((prefix.to_string(), leaf.clone())),
        }
    }
    let mut out = Vec::new();
    walk("", value, &mut out, true);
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

/// The first object key with a dot in it, at any depth, as written.
fn dotted_key(value: &Value) -> Option<String> {
    let map = value.as_object()?;
    map.iter().find_map(|(key, child)| {
        if key.contains('.') {
            Some(key.clone())
        } else {
            dotted_key(child)
        }
    })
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

/// `value` as a count (a key whose default is a non-negative integer):
/// an integer, or a number written with a fraction or exponent that is one
/// (`1e3`, `2000.0`), at most `u32::MAX`.
fn as_count(value: &Value) -> Option<u64> {
    let count = value.as_u64().or_else(|| {
        value
            .as_f64()
            .filter(|f| f.fract() == 0.0 && (0.0..=u32::MAX as f64).contains(f))
            .map(|f| f as u64)
    })?;
    (count <= u32::MAX as u64).then_some(count)
}

/// `value` with every count written as an integer (see [`as_count`]), so
/// that it deserializes where the default has `template`.
fn with_counts_as_integers(template: &Value, value: Value) -> Value {
    match (template, value) {
        (Value::Number(t), value) if t.is_u64() => as_count(&value).map_or(value, Value::from),
        (Value::Array(t), Value::Array(items)) if t.len() == items.len() => Value::Array(
            t.iter()
                .zip(items)
                .map(|(t, v)| with_counts_as_integers(t, v))
                .collect(),
        ),
        (_, value) => value,
    }
}

/// A number that a 32-bit float cannot hold apart from zero: it would
/// silently become 0 (or lose all precision as a subnormal).
fn underflows_f32(value: &Value) -> bool {
    value.as_f64().is_some_and(|v| {
        let single = v as f32;
        v != 0.0 && (single == 0.0 || single.is_subnormal())
    })
}

/// Whether `value` may stand where the default has `template`.
fn type_matches(template: &Value, value: &Value) -> bool {
    match (template, value) {
        (Value::Number(t), Value::Number(_)) if t.is_u64() => as_count(value).is_some(),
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

impl Preset {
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
        Preset::from_value(&Preset::default(), &value).map_err(|error| {
            // The value as the file writes it (`1.50`, `1E3`), not as JSON
            // writes the number it parsed to.
            let written = error
                .key()
                .and_then(|key| Some((key.to_string(), value_as_written(text, key)?)));
            match written {
                Some((key, written)) => error.written_as(&key, &written),
                None => error,
            }
        })
    }

    /// Overlays the keys present in `value` on `base`. Keys nest as the
    /// sections do: a dotted key (`strands.count` as one name) is the spelling of
    /// `--set` and links, and in a document it is refused, so that no key
    /// can be given twice in two spellings.
    pub fn from_value(base: &Preset, value: &Value) -> Result<Preset, PresetError> {
        if let Some(key) = dotted_key(value) {
            return Err(PresetError::DottedKey(key));
        }
        let template = key_template();
        let mut unknown = Vec::new();
        let is_empty_section = |expected: &Value, leaf: &Value| {
            expected.is_object() && leaf == &Value::Object(Map::new())
        };
        let leaves = flatten(value);
        for (key, leaf) in &leaves {
            let spec = keys::key(key);
            // `{"": {}}` would otherwise name the whole preset: an empty
            // key (or an empty part of one) is no key.
            let path = (!key.split('.').any(str::is_empty)).then(|| get_path(&template, key));
            match path.flatten() {
                None => unknown.push(key.clone()),
                // `"curl": {}`: a section that changes nothing.
                Some(expected) if is_empty_section(expected, leaf) => {}
                Some(_) if leaf.is_null() && spec.is_some_and(keys::Key::is_optional) => {}
                Some(_)
                    if spec.is_some_and(|k| matches!(k.kind, keys::Kind::Model(_)))
                        && !leaf
                            .as_str()
                            .is_some_and(|m| ShadingModel::NAMES.contains(&m)) =>
                {
                    return Err(PresetError::OutOfRange {
                        key: key.clone(),
                        value: leaf.to_string(),
                        rule: format!("must be one of {}", ShadingModel::NAMES.join(", ")),
                    })
                }
                Some(expected) if !type_matches(expected, leaf) => {
                    return Err(PresetError::WrongType {
                        key: key.clone(),
                        expected: describe_type(expected),
                        got: leaf.to_string(),
                    })
                }
                Some(_)
                    if underflows_f32(leaf)
                        || leaf
                            .as_array()
                            .is_some_and(|a| a.iter().any(underflows_f32)) =>
                {
                    return Err(PresetError::OutOfRange {
                        key: key.clone(),
                        value: leaf.to_string(),
                        rule: "is too close to 0 for a 32-bit float (write 0, or at least 1.2e-38)"
                            .into(),
                    })
                }
                Some(_) => {}
            }
        }
        if !unknown.is_empty() {
            return Err(PresetError::UnknownKeys(unknown));
        }
        let mut merged = base.to_value();
        for (key, leaf) in leaves {
            let Some(expected) = get_path(&template, &key) else {
                continue;
            };
            if is_empty_section(expected, &leaf) {
                continue;
            }
            set_path(&mut merged, &key, with_counts_as_integers(expected, leaf));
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
        Preset::from_value(self, &overlay).map_err(|e| e.written_as(key, raw.trim()))
    }
}

/// The text of the value at dotted `key` in a preset document, on one line
/// (runs of white space as one space); `None` where the document has no
/// such value.
fn value_as_written(text: &str, key: &str) -> Option<String> {
    use serde_json::value::RawValue;
    let mut raw: &RawValue = serde_json::from_str(text).ok()?;
    for part in key.split('.') {
        let object: std::collections::HashMap<String, &RawValue> =
            serde_json::from_str(raw.get()).ok()?;
        raw = object.get(part)?;
    }
    Some(raw.get().split_whitespace().collect::<Vec<_>>().join(" "))
}
