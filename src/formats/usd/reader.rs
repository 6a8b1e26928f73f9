//! Reads the `BasisCurves` of a USD stage into a [`Groom`], through
//! openusd (text `.usda`, binary `.usdc`, packaged `.usdz`; sublayers,
//! references, payloads, inherits and variants composed with USD's LIVRPS
//! strength order). Layers come from [`super::resolver`], bounded there;
//! attribute values become [`Value`]s (`value.rs`), curve bases are
//! evaluated in `curves.rs`, transforms in `stage.rs`.
//!
//! What it reads:
//!
//! * stage metadata `upAxis` and `metersPerUnit` (USD's defaults: Y, 0.01);
//! * every active `BasisCurves` prim, at any depth (instance proxies too),
//!   with `curveVertexCounts`, `points`, `type` (`linear` or `cubic`),
//!   `basis` (`bezier`, `bspline`, `catmullRom`), `wrap` (`nonperiodic`,
//!   `periodic`, `pinned`) and `widths` in any interpolation (`constant`,
//!   `uniform`, `varying`, `vertex`, `faceVarying`);
//! * the transforms of their ancestors and their own (`xformOp:translate`,
//!   `scale`, `rotateX/Y/Z`, the six `rotateXYZ` orders, `orient`,
//!   `transform`, in `xformOpOrder`, with `!invert!` and
//!   `!resetXformStack!`);
//! * values at [`UsdOptions::time_code`] (USD's linear interpolation between
//!   samples), or, without one, each attribute's default, else its earliest
//!   time sample (said in a note).
//!
//! Cubic curves are evaluated: [`super::SAMPLES_PER_SEGMENT`] points per
//! segment on the curve itself (a B-spline does not pass through its
//! control points). Other curve prims (`NurbsCurves`, `HermiteCurves`) are
//! errors naming the prim.

use super::super::groom::{Groom, GroomError, UpAxis};
use super::curves::curves;
use super::quiet::quietly;
#[cfg(not(target_arch = "wasm32"))]
use super::resolver::DiskLayers;
use super::resolver::{file_name, parse_error_at, shown, Bounded, MemoryLayers, Seen};
use super::stage::{local_transform, Attribute, Prim, Reading};
use super::value::Value;
use glam::DMat4;
use openusd::{ar, sdf, usd};
use std::collections::HashMap;

/// The most prims a stage may compose (a groom has a few: Blender writes
/// one an object; a crowd export one a character).
pub const MAX_PRIMS: usize = 10_000;

/// What reading a stage of more than [`MAX_PRIMS`] prims says.
const TOO_MANY_PRIMS: &str =
    "the stage composes more than 10000 prims (nested references?): hairmesh reads at most 10000";

/// How a USD groom is read.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct UsdOptions {
    /// The time code animated attributes are read at; `None`: each
    /// attribute's default, else its earliest sample.
    pub time_code: Option<f64>,
}

/// The attributes of a curves prim that the groom needs.
const CURVE_ATTRIBUTES: &[&str] = &[
    "curveVertexCounts",
    "points",
    "type",
    "basis",
    "wrap",
    "widths",
];

/// Reads a text layer (no arcs to other files can be followed).
pub fn read_usda(text: &str) -> Result<Groom, GroomError> {
    read_usd_bytes(text.as_bytes().to_vec(), &UsdOptions::default())
}

/// Reads one USD file's bytes (text, binary or a package); arcs to other
/// files are errors naming them.
pub fn read_usd_bytes(bytes: Vec<u8>, options: &UsdOptions) -> Result<Groom, GroomError> {
    let text = bytes
        .strip_prefix(b"\xef\xbb\xbf")
        .unwrap_or(&bytes)
        .trim_ascii_start();
    if !(text.starts_with(b"#usda")
        || bytes.starts_with(b"PXR-USDC")
        || bytes.starts_with(b"PK\x03\x04"))
    {
        let first_line: String = String::from_utf8_lossy(&bytes[..bytes.len().min(40)])
            .lines()
            .next()
            .unwrap_or("")
            .to_string();
        return Err(format!(
            "not a USD layer: it starts with {first_line:?}, not \"#usda 1.0\", a usdc header or a usdz package"
        )
        .into());
    }
    let layers = MemoryLayers::new(bytes)?;
    let root = layers.root().to_string();
    let files = layers.files();
    let reread = move |layer: &ar::ResolvedPath| files.get(&layer.to_string()).map(|b| b.to_vec());
    read_stage(layers, &root, options, &reread)
}

/// Reads a USD file from disk, following its arcs to other files (relative
/// asset paths anchored at the layer that names them).
#[cfg(not(target_arch = "wasm32"))]
pub fn read_usd_file(path: &std::path::Path, options: &UsdOptions) -> Result<Groom, GroomError> {
    let absolute = std::path::absolute(path).map_err(|e| e.to_string())?;
    let reread = |layer: &ar::ResolvedPath| std::fs::read(layer).ok();
    read_stage(
        DiskLayers::new(),
        &absolute.to_string_lossy(),
        options,
        &reread,
    )
}

/// Reads a layer again (to find where a parse error is).
type Reread<'a> = &'a dyn Fn(&ar::ResolvedPath) -> Option<Vec<u8>>;

/// Opens the stage at `root` through `resolver` and reads its curves.
fn read_stage<R: ar::Resolver + 'static>(
    resolver: R,
    root: &str,
    options: &UsdOptions,
    reread: Reread,
) -> Result<Groom, GroomError> {
    let seen = std::rc::Rc::new(Seen::default());
    let read = quietly(|| compose_and_read(resolver, root, options, reread, &seen))
        .unwrap_or_else(|panic| Err(library_failed(&panic, &seen)));
    // Messages name the layer at fault; the root layer is the file the
    // caller already names ("groom F: ..."), so it is not named again.
    read.map_err(|e| {
        let message = e.to_string();
        let name = file_name(root);
        match message.strip_prefix(name) {
            Some(rest) if rest.starts_with(": ") => rest[2..].to_string().into(),
            Some(rest) if rest.starts_with(" line ") => rest[1..].to_string().into(),
            _ => e,
        }
    })
}

/// [`read_stage`]'s work, where openusd may panic.
fn compose_and_read<R: ar::Resolver + 'static>(
    resolver: R,
    root: &str,
    options: &UsdOptions,
    reread: Reread,
    seen: &std::rc::Rc<Seen>,
) -> Result<Groom, GroomError> {
    let stage = usd::Stage::builder()
        .resolver(Bounded::new(resolver, seen.clone()))
        .open(root)
        .map_err(|e| open_error(&e, seen, reread))?;
    let refusal = &seen.refusal;
    let (up_axis, meters_per_unit) = stage_units(&stage)?;
    check_layer_offsets(&stage)?;
    sort_time_samples(&stage);
    let mut reading = Reading::default();
    let mut paths = Vec::new();
    stage
        .traverse(usd::PrimPredicate::DEFAULT_PROXIES, |path| {
            // openusd's traversal cannot be stopped but by unwinding: a
            // stage that composes past the bound (internal references that
            // nest, each bringing its target's subtree, grow exponentially
            // from a few lines) stops here, caught by `quietly`.
            if paths.len() >= MAX_PRIMS {
                std::panic::panic_any(TOO_MANY_PRIMS.to_string());
            }
            paths.push(path.clone())
        })
        .map_err(|e| open_error(&e, seen, reread))?;
    walk(&stage, &paths, options, &mut reading).map_err(|e| match refusal.borrow().as_ref() {
        Some(refused) => GroomError::from(refused.clone()),
        None => e,
    })?;
    // Arcs are composed as prims are read: their errors are known now.
    if let Some(error) = stage.composition_errors().first() {
        return Err(one_line(&format!("the stage does not compose: {error}")).into());
    }
    let default_prim = stage
        .stage_metadata("defaultPrim")
        .ok()
        .flatten()
        .and_then(|v| Value::from_sdf(&v))
        .and_then(|v| v.text().map(str::to_string));
    if let Some(name) = default_prim {
        let named = format!("/{name}");
        if !paths.iter().any(|p| p.to_string() == named) {
            reading.notes.push(format!(
                "defaultPrim names {}, which the stage does not hold: every prim is read",
                crate::preset::echoed(&format!("{name:?}"))
            ));
        }
    }
    groom_of(reading, up_axis, meters_per_unit)
}

/// Every prim in traversal order (parents first): transforms composed,
/// curves evaluated, the rest named.
fn walk(
    stage: &usd::Stage,
    paths: &[sdf::Path],
    options: &UsdOptions,
    reading: &mut Reading,
) -> Result<(), GroomError> {
    let mut transforms: HashMap<String, DMat4> = HashMap::new();
    let mut inherited = Inherited::default();
    for path in paths {
        let text = path.to_string();
        if text.len() > MAX_PATH_BYTES {
            return Err(format!(
                "{}: a prim path of {} bytes, over the {MAX_PATH_BYTES} a groom's prims may have",
                crate::preset::echoed(&text),
                text.len()
            )
            .into());
        }
        let name = text.rsplit('/').next().unwrap_or_default();
        if !is_identifier(name) {
            return Err(format!(
                "{}: a prim name is a letter or _ then letters, digits or _",
                crate::preset::echoed(&format!("{text:?}"))
            )
            .into());
        }
        let parent = text
            .rsplit_once('/')
            .and_then(|(parent, _)| transforms.get(parent))
            .copied()
            .unwrap_or(DMat4::IDENTITY);
        let prim = stage.prim(path.clone());
        let type_name = prim
            .type_name()
            .map_err(|e| openusd_message(&e))?
            .map(|t| t.to_string())
            .unwrap_or_default();
        // The order first: it names the other transform attributes read.
        let order = [
            "xformOpOrder".to_string(),
            "visibility".to_string(),
            "purpose".to_string(),
        ];
        let mut authored = read_prim(&prim, &text, &order, options, &mut reading.notes)?;
        let mut names = xform_ops(&authored, &text)?;
        if type_name == "BasisCurves" {
            names.extend(CURVE_ATTRIBUTES.iter().map(|n| n.to_string()));
        }
        let rest = read_prim(&prim, &text, &names, options, &mut reading.notes)?;
        authored.attributes.extend(rest.attributes);
        let transform = local_transform(&authored, parent)?;
        transforms.insert(text.clone(), transform);
        note_unrendered(&authored, &type_name, &mut inherited, &mut reading.notes);
        match type_name.as_str() {
            "BasisCurves" => curves(&authored, transform, reading)?,
            "NurbsCurves" | "HermiteCurves" => {
                return Err(format!(
                    "{text} is a {type_name} prim: only BasisCurves are read (export the groom as basis curves)"
                )
                .into())
            }
            "" => reading.other_prims.push(text),
            other => reading.other_prims.push(format!("{other} {text}")),
        }
    }
    Ok(())
}

/// The longest prim path read, bytes: names of hundreds of kilobytes are a
/// broken file, and every message names its prim.
const MAX_PATH_BYTES: usize = 4096;

/// Whether `name` is a USD identifier (a prim name): a letter or `_`, then
/// letters, digits or `_` (USD takes Unicode letters and digits too).
fn is_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    chars.next().is_some_and(|c| c.is_alphabetic() || c == '_')
        && chars.all(|c| c.is_alphanumeric() || c == '_')
}

/// Visibility and purpose, which USD inherits: the prims made invisible,
/// and the purposes other than default, set on a prim or an ancestor.
#[derive(Default)]
struct Inherited {
    invisible: std::collections::HashSet<String>,
    purposes: HashMap<String, String>,
}

/// Curves a renderer would not draw as hair (invisible, or of a purpose
/// such as guide) are read all the same, and the groom says so.
fn note_unrendered(
    prim: &Prim,
    type_name: &str,
    inherited: &mut Inherited,
    notes: &mut Vec<String>,
) {
    let text = &prim.path;
    let parent = text.rsplit_once('/').map(|(parent, _)| parent);
    let token = |name: &str| prim.attribute(name).and_then(|a| a.value.text());
    let hidden = token("visibility") == Some("invisible")
        || parent.is_some_and(|p| inherited.invisible.contains(p));
    let curves = type_name == "BasisCurves";
    if hidden {
        inherited.invisible.insert(text.clone());
        if curves {
            notes.push(format!(
                "{text} is invisible (visibility = \"invisible\", on it or above): read as hair"
            ));
        }
    }
    let purpose = token("purpose")
        .filter(|p| *p != "default")
        .map(str::to_string)
        .or_else(|| inherited.purposes.get(parent?).cloned());
    if let Some(purpose) = purpose {
        if curves && purpose != "render" {
            notes.push(format!(
                "{text} has purpose {purpose:?} (not render hair; guide curves often are): read as hair"
            ));
        }
        inherited.purposes.insert(text.clone(), purpose);
    }
}

/// The ops `xformOpOrder` names (without `!invert!`), each a property
/// name: openusd 0.6 walks the parents of a malformed property path
/// forever (`xformOp:rotate}YZ` hung the reader), so a name that is not
/// one is refused before it is looked up.
fn xform_ops(prim: &Prim, path: &str) -> Result<Vec<String>, GroomError> {
    let ops: Vec<String> = match prim.attribute("xformOpOrder").map(|a| &a.value) {
        Some(Value::List(items)) => items
            .iter()
            .filter_map(|v| v.text())
            .map(|op| op.strip_prefix("!invert!").unwrap_or(op).to_string())
            .filter(|op| op != "!resetXformStack!")
            .collect(),
        _ => Vec::new(),
    };
    if let Some(bad) = ops.iter().find(|op| !is_xform_op_name(op)) {
        return Err(format!(
            "{path}: xformOpOrder names {}, which is not a transform op's name (xformOp:KIND[:SUFFIX], each part letters, digits and _)",
            crate::preset::echoed(&format!("{bad:?}"))
        )
        .into());
    }
    Ok(ops)
}

/// Whether `name` is `xformOp:` and identifiers joined by `:`.
fn is_xform_op_name(name: &str) -> bool {
    let Some(rest) = name.strip_prefix("xformOp:") else {
        return false;
    };
    rest.split(':').all(|part| {
        let mut chars = part.chars();
        chars
            .next()
            .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
            && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
    })
}

/// The named attributes of `prim` that are authored, at the time code read.
fn read_prim(
    prim: &usd::Prim,
    path: &str,
    names: &[String],
    options: &UsdOptions,
    notes: &mut Vec<String>,
) -> Result<Prim, GroomError> {
    let mut attributes = Vec::new();
    for name in names {
        let attribute = prim.attribute(name.as_str());
        let Some(value) = value_at(&attribute, path, name, options, notes)? else {
            continue;
        };
        let interpolation = match attribute
            .get_metadata::<sdf::Value>("interpolation")
            .ok()
            .flatten()
        {
            None => None,
            Some(authored) => match Value::from_sdf(&authored) {
                Some(Value::Text(token)) if !token.is_empty() => Some(token),
                other => {
                    let shown = other.map_or_else(|| "not a token".to_string(), |v| v.to_string());
                    return Err(format!("{path}.{name}: its interpolation is {shown}, not a token such as \"vertex\"").into());
                }
            },
        };
        attributes.push(Attribute {
            name: name.clone(),
            value,
            interpolation,
        });
    }
    Ok(Prim {
        path: path.to_string(),
        attributes,
    })
}

/// One attribute's value: at the time code, or its default, else its
/// earliest sample (with a note). `None` when unauthored or blocked.
fn value_at(
    attribute: &usd::Attribute,
    path: &str,
    name: &str,
    options: &UsdOptions,
    notes: &mut Vec<String>,
) -> Result<Option<Value>, GroomError> {
    let read = |time: Option<f64>| {
        attribute
            .get_at::<sdf::Value>(time.map(usd::TimeCode::new))
            .map_err(|e| format!("{path}.{name}: {}", openusd_message(&e)))
    };
    let times = attribute.time_sample_times().unwrap_or_default();
    if let Some(t) = times.iter().find(|t| !t.is_finite()) {
        return Err(format!(
            "{path}.{name}: a time sample is at time {t} (a layer offset or scale that is not finite?)"
        )
        .into());
    }
    if let Some(pair) = times.windows(2).find(|pair| pair[0] == pair[1]) {
        return Err(format!("{path}.{name}: two time samples at time {}", pair[0]).into());
    }
    let raw = match options.time_code {
        Some(time) => read(Some(time))?,
        None => match read(None)? {
            Some(value) => Some(value),
            None => match times.first().copied() {
                Some(earliest) => {
                    notes.push(format!(
                        "{path}: {name} has time samples; the one at time {earliest} is read (--time-code picks another)"
                    ));
                    read(Some(earliest))?
                }
                None => None,
            },
        },
    };
    match raw {
        None | Some(sdf::Value::ValueBlock) => Ok(None),
        // Counts are int[] in the schema; a list of reals is a mistake
        // (Pixar's USD then finds no counts), not counts to round.
        Some(sdf::Value::FloatVec(_) | sdf::Value::DoubleVec(_) | sdf::Value::HalfVec(_))
            if name == "curveVertexCounts" =>
        {
            Err(format!("{path}.{name} is a list of reals: curve vertex counts are int[]").into())
        }
        Some(value) => Value::from_sdf(&value).map(Some).ok_or_else(|| {
            format!("{path}.{name} holds a value of a kind no groom attribute has").into()
        }),
    }
}

/// Every layer offset of every layer the stage composed (on sublayers,
/// references and payloads) has a finite offset and a finite, non-zero
/// scale: openusd reads any other as no offset at all, which would move an
/// animated groom's samples without a word.
fn check_layer_offsets(stage: &usd::Stage) -> Result<(), GroomError> {
    fn items<T: Default + Clone + PartialEq>(op: &sdf::ListOp<T>) -> impl Iterator<Item = &T> {
        op.explicit_items
            .iter()
            .chain(&op.added_items)
            .chain(&op.prepended_items)
            .chain(&op.appended_items)
            .chain(&op.ordered_items)
    }
    let root = stage.root_layer().identifier().to_owned();
    for id in stage.layer_identifiers() {
        let Some(layer) = stage.layer(&id) else {
            continue;
        };
        let data = layer.data();
        for path in data.spec_paths() {
            for field in ["subLayerOffsets", "references", "payload"] {
                let Ok(Some(value)) = data.try_field(&path, field) else {
                    continue;
                };
                let offsets: Vec<sdf::LayerOffset> = match value.as_ref() {
                    sdf::Value::LayerOffsetVec(v) => v.clone(),
                    sdf::Value::ReferenceListOp(op) => items(op).map(|r| r.layer_offset).collect(),
                    sdf::Value::PayloadListOp(op) => {
                        items(op).filter_map(|p| p.layer_offset).collect()
                    }
                    sdf::Value::Payload(p) => p.layer_offset.into_iter().collect(),
                    _ => Vec::new(),
                };
                if let Some(bad) = offsets
                    .iter()
                    .find(|o| !(o.offset.is_finite() && o.scale.is_finite() && o.scale != 0.0))
                {
                    // USD spells them nan and inf.
                    let spelt = |x: f64| format!("{x}").to_lowercase();
                    let layer = if id == root {
                        String::new()
                    } else {
                        format!("{}: ", file_name(&id))
                    };
                    let arc = match field {
                        "subLayerOffsets" => "a sublayer".to_string(),
                        arc => format!("{path} {arc}"),
                    };
                    return Err(format!(
                        "{layer}{arc} has a layer offset of offset = {}, scale = {}: both must be finite, the scale not 0",
                        spelt(bad.offset),
                        spelt(bad.scale)
                    )
                    .into());
                }
            }
        }
    }
    Ok(())
}

/// Time samples in time order in every layer: USD orders them by time
/// whatever order a text layer writes them in, while openusd keeps the
/// file's order and looks a time up as if it were sorted (it then reads
/// the wrong sample). Stable, so that two samples at one time stay in the
/// file's order for [`value_at`] to refuse.
fn sort_time_samples(stage: &usd::Stage) {
    for id in stage.layer_identifiers() {
        let unsorted: Vec<(sdf::Path, sdf::TimeSampleMap)> = {
            let Some(layer) = stage.layer(&id) else {
                continue;
            };
            let data = layer.data();
            data.spec_paths()
                .into_iter()
                .filter_map(|path| match data.try_field(&path, "timeSamples") {
                    Ok(Some(value)) => match value.as_ref() {
                        sdf::Value::TimeSamples(samples)
                            if samples.windows(2).any(|pair| pair[0].0 > pair[1].0) =>
                        {
                            let mut sorted = samples.clone();
                            sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
                            Some((path, sorted))
                        }
                        _ => None,
                    },
                    _ => None,
                })
                .collect()
        };
        if unsorted.is_empty() {
            continue;
        }
        if let Some(mut layer) = stage.layer_mut(&id) {
            // Only fields of existing specs change: this edit cannot fail.
            let _ = layer.edit(|edit| {
                for (path, sorted) in unsorted {
                    edit.data_mut().set_field(
                        &path,
                        "timeSamples",
                        sdf::Value::TimeSamples(sorted),
                    );
                }
                Ok(())
            });
        }
    }
}

/// The stage's `upAxis` and `metersPerUnit`, `None` where not authored
/// (the groom then says so, and USD's defaults, Y and 0.01, apply).
fn stage_units(stage: &usd::Stage) -> Result<(Option<UpAxis>, Option<f64>), GroomError> {
    let metadata = |key: &str| {
        stage
            .stage_metadata(key)
            .ok()
            .flatten()
            .and_then(|v| Value::from_sdf(&v))
    };
    let up_axis = match metadata("upAxis") {
        None => None,
        Some(value) => match value.text() {
            Some("Y") => Some(UpAxis::Y),
            Some("Z") => Some(UpAxis::Z),
            _ => return Err(format!("upAxis is {value}: USD's up axis is \"Y\" or \"Z\"").into()),
        },
    };
    let meters_per_unit = match metadata("metersPerUnit") {
        None => None,
        Some(Value::Number(m)) if (1e-8..=1e6).contains(&m) => Some(m),
        Some(other) => {
            return Err(
                format!("metersPerUnit is {other}: it must be a number within 1e-8..=1e6").into(),
            )
        }
    };
    Ok((up_axis, meters_per_unit))
}

/// The groom the walk found, or an error naming what the stage holds.
fn groom_of(
    mut reading: Reading,
    up_axis: Option<UpAxis>,
    meters_per_unit: Option<f64>,
) -> Result<Groom, GroomError> {
    if reading.curves_prims.is_empty() {
        let seen = if reading.other_prims.is_empty() {
            "no prims".to_string()
        } else {
            format!(
                "prims: {}",
                reading
                    .other_prims
                    .iter()
                    .take(6)
                    .cloned()
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        };
        return Err(format!("no BasisCurves prim in the stage ({seen})").into());
    }
    let widths = if reading.widths.iter().all(Option::is_some) {
        Some(reading.widths.into_iter().flatten().collect())
    } else {
        if reading.widths.iter().any(Option::is_some) {
            reading
                .notes
                .push("some curves have no widths: all are drawn with the look's width".into());
        }
        None
    };
    let mut groom = Groom::new("USD", reading.groom_points, reading.counts, widths)?;
    groom.up_axis = up_axis;
    groom.meters_per_unit = meters_per_unit;
    // USD's own fallback: centimetres, where a layer records no unit.
    groom.assumed_meters_per_unit = Some(0.01);
    // A note is one line: a stage of many curves prims names six.
    let shown: Vec<String> = reading.curves_prims.iter().take(6).cloned().collect();
    let more = match reading.curves_prims.len() {
        n if n > 6 => format!(", ... ({n} prims)"),
        _ => String::new(),
    };
    reading
        .notes
        .insert(0, format!("BasisCurves read: {}{more}", shown.join(", ")));
    groom.notes.extend(reading.notes);
    Ok(groom)
}

/// openusd panicked: what the bounds refused if they did, else the panic.
fn library_failed(panic: &super::quiet::Panicked, seen: &Seen) -> GroomError {
    let panic: &str = panic;
    if panic == TOO_MANY_PRIMS {
        return panic.to_string().into();
    }
    match seen.refusal.borrow().as_ref() {
        Some(refused) => refused.clone().into(),
        None => one_line(&format!(
            "the USD library failed on this file ({panic}): it is damaged or not a layer it can read"
        ))
        .into(),
    }
}

/// Why the stage did not open: what the bounds refused, or openusd's
/// error chain on one line, with the layer and line of a parse error.
fn open_error(error: &impl std::fmt::Display, seen: &Seen, reread: Reread) -> GroomError {
    if let Some(refused) = seen.refusal.borrow().as_ref() {
        return refused.clone().into();
    }
    let mut message = openusd_message(error);
    if message.contains("USDA") {
        if let Some(layer) = seen.last_text_layer.borrow().as_ref() {
            if let Some(at) = reread(layer).and_then(|text| parse_error_at(&text)) {
                message = format!("{} {at}: {message}", shown(layer));
            }
        }
        if message.contains("end of tokens") {
            message.push_str(" (truncated?)");
        }
    }
    message.into()
}

/// An error chain as one line of at most 300 characters, openusd's
/// tokens as the file spells them.
fn openusd_message(error: &impl std::fmt::Display) -> String {
    one_line(&as_spelled(&format!("{error:#}")))
}

/// openusd's parser names tokens as Rust debugs them (`Number("5")`,
/// `String("Y")`, `Punctuation('(')`): written as a `.usda` file spells
/// them (`5`, `"Y"`, `'('`).
fn as_spelled(message: &str) -> String {
    let message = message
        .replace(
            "Logos error: ()",
            "a token it cannot read (an unclosed string, path or asset?)",
        )
        .replace(": ParseIntError { kind: PosOverflow }", ": too large")
        .replace(": ParseIntError { kind: NegOverflow }", ": too small")
        .replace(": ParseIntError { kind: InvalidDigit }", ": not an integer")
        .replace(": ParseFloatError { kind: Invalid }", ": not a number")
        .replace("zip::spec::", "");
    let message = match (message.find("Some(Ok("), message.rfind("))")) {
        (Some(start), Some(end)) if end > start => format!(
            "{}{}{}",
            &message[..start],
            &message[start + 8..end],
            &message[end + 2..]
        ),
        _ => message,
    };
    let message = message.as_str();
    const KINDS: &[(&str, &str, &str)] = &[
        ("NamespacedIdentifier(\"", "", ""),
        ("Identifier(\"", "", ""),
        ("Number(\"", "", ""),
        ("String(\"", "\"", "\""),
        ("PathRef(\"", "<", ">"),
        ("AssetRef(\"", "@", "@"),
    ];
    let mut out = String::with_capacity(message.len());
    let mut rest = message;
    'scan: while !rest.is_empty() {
        for (kind, open, close) in KINDS {
            if let Some(after) = rest.strip_prefix(kind) {
                if let Some(end) = after.find("\")") {
                    out.push_str(&format!("{open}{}{close}", &after[..end]));
                    rest = &after[end + 2..];
                    continue 'scan;
                }
            }
        }
        if let Some(after) = rest.strip_prefix("Punctuation(") {
            if let Some(end) = after.find(')') {
                out.push_str(&after[..end]);
                rest = &after[end + 1..];
                continue;
            }
        }
        let c = rest.chars().next().expect("not empty");
        out.push(c);
        rest = &rest[c.len_utf8()..];
    }
    out
}

fn one_line(text: &str) -> String {
    let flat: String = text.split_whitespace().collect::<Vec<_>>().join(" ");
    match flat.char_indices().nth(300) {
        Some((cut, _)) => format!("{}...", &flat[..cut]),
        None => flat,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    fn layer(body: &str) -> String {
        format!("#usda 1.0\n(\n    upAxis = \"Z\"\n    metersPerUnit = 1\n)\n\ndef Xform \"groom\"\n{{\n{body}\n}}\n")
    }

    const LINEAR: &str = r#"
    def BasisCurves "a" (
        doc = "two strands"
    )
    {
        uniform token type = "linear"
        int[] curveVertexCounts = [3, 2]
        point3f[] points = [(0, 0, 0), (0, -1, 0), (0, -2, 0), (1, 0, 0), (1, -1e0, 0)]
        float[] widths = [0.5, 0.25] (interpolation = "uniform")
        color3f[] primvars:displayColor = [(0.1, 0.1, 0.1)] (interpolation = "constant")
    }"#;

    #[test]
    fn reads_linear_curves_their_widths_and_the_stage_metadata() {
        let groom = read_usda(&layer(LINEAR)).unwrap();
        assert_eq!(groom.counts, vec![3, 2]);
        assert_eq!(groom.points[4], Vec3::new(1.0, -1.0, 0.0));
        assert_eq!(
            groom.widths.as_ref().unwrap(),
            &vec![0.5, 0.5, 0.5, 0.25, 0.25]
        );
        assert_eq!(groom.up_axis, Some(UpAxis::Z));
        assert_eq!(groom.meters_per_unit, Some(1.0));
    }

    #[test]
    fn evaluates_cubic_bases_on_the_curve() {
        // A straight line of 4 control points: every basis stays on it,
        // and catmullRom/bezier end on their end points.
        for (basis, wrap, ends) in [
            ("bezier", "nonperiodic", (0.0, -3.0)),
            ("catmullRom", "pinned", (0.0, -3.0)),
            ("bspline", "pinned", (0.0, -3.0)),
            ("catmullRom", "nonperiodic", (-1.0, -2.0)),
            ("bspline", "nonperiodic", (-1.0, -2.0)),
        ] {
            let body = format!(
                "def BasisCurves \"c\" {{\n uniform token basis = \"{basis}\"\n uniform token wrap = \"{wrap}\"\n int[] curveVertexCounts = [4]\n point3f[] points = [(0,0,0),(0,-1,0),(0,-2,0),(0,-3,0)]\n float[] widths = [1, 1, 1, 1] (interpolation = \"vertex\")\n}}"
            );
            let groom = read_usda(&layer(&body)).unwrap();
            assert!(
                groom.points.iter().all(|p| p.x == 0.0 && p.z == 0.0),
                "{basis}: on the line"
            );
            let (first, last) = ends;
            let end = groom.points.last().unwrap().y;
            assert!(
                (groom.points[0].y - first).abs() < 1e-6,
                "{basis} {wrap} starts at {}",
                groom.points[0].y
            );
            assert!((end - last).abs() < 1e-6, "{basis} {wrap} ends at {end}");
            assert!(
                groom.widths.unwrap().iter().all(|w| (w - 1.0).abs() < 1e-6),
                "{basis}"
            );
        }
    }

    #[test]
    fn transforms_of_ancestors_apply() {
        let text = "#usda 1.0\ndef Xform \"root\" {\n double3 xformOp:translate = (10, 0, 0)\n uniform token[] xformOpOrder = [\"xformOp:translate\"]\n def BasisCurves \"c\" {\n uniform token type = \"linear\"\n int[] curveVertexCounts = [2]\n point3f[] points = [(0,0,0),(0,-1,0)]\n }\n}\n";
        let groom = read_usda(text).unwrap();
        assert_eq!(groom.points[1], Vec3::new(10.0, -1.0, 0.0));
        assert_eq!(groom.widths, None);
    }

    #[test]
    fn broken_layers_get_one_clear_error_each() {
        let good = layer(LINEAR);
        let cases = [
            (good[..good.len() / 2].to_string(), "(truncated?)"),
            (
                good.replace("[3, 2]", "[3, 3]"),
                "add up to 6, but there are 5 points",
            ),
            (
                good.replace("(0, -2, 0)", "(0, nan, 0)"),
                "point 2 is [0.0, NaN, 0.0]",
            ),
            (
                good.replace("BasisCurves", "NurbsCurves"),
                "only BasisCurves are read",
            ),
            (
                good.replace("\"linear\"", "\"quadratic\""),
                "type is \"quadratic\"",
            ),
            (
                good.replace("[0.5, 0.25]", "[0.5, 0.25, 1]"),
                "widths has 3 values",
            ),
            (
                good.replace("def BasisCurves \"a\"", "def Mesh \"a\""),
                "no BasisCurves prim in the stage (prims: Xform /groom, Mesh /groom/a)",
            ),
            ("PLY\n".to_string(), "not a USD layer: it starts with \"PLY\""),
            (
                good.replace("upAxis = \"Z\"", "upAxis = \"X\""),
                "upAxis is \"X\": USD's up axis",
            ),
            // Values are quoted as USD spells them, not as Rust debugs them.
            (
                good.replace("upAxis = \"Z\"", "upAxis = 5"),
                "line 3 column 14: failed to parse USDA layer: Unable to parse pseudo root: Unable to parse value for upAxis: Unexpected token 5 (want String)",
            ),
        ];
        let mut failures = Vec::new();
        for (text, expected) in cases {
            let e = read_usda(&text).unwrap_err();
            if !e.contains(expected) {
                failures.push(format!("{e:?} should say {expected:?}"));
            }
            assert!(!e.contains('\n'), "one line: {e:?}");
        }
        assert!(failures.is_empty(), "{}", failures.join("\n"));
    }
}
