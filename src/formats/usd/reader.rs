//! Reads the `BasisCurves` of a text USD layer into a [`Groom`].
//!
//! A small parser of the `.usda` grammar: layer metadata, prims (`def`,
//! with `over` and `class` skipped, since one layer alone does not compose
//! them), their properties and metadata. What it reads:
//!
//! * stage metadata `upAxis` and `metersPerUnit` (USD's defaults: Y, 0.01);
//! * every `BasisCurves` prim, at any depth, with `curveVertexCounts`,
//!   `points` (the earliest time sample when only samples are authored),
//!   `type` (`linear` or `cubic`), `basis` (`bezier`, `bspline`,
//!   `catmullRom`), `wrap` (`nonperiodic`, `periodic`, `pinned`) and
//!   `widths` in any interpolation (`constant`, `uniform`, `varying`,
//!   `vertex`, `faceVarying`);
//! * the transforms of their ancestors and their own (`xformOp:translate`,
//!   `scale`, `rotateX/Y/Z`, the six `rotateXYZ` orders, `orient`,
//!   `transform`, in `xformOpOrder`, with `!invert!` and
//!   `!resetXformStack!`).
//!
//! Cubic curves are evaluated: [`SAMPLES_PER_SEGMENT`] points per segment
//! on the curve itself (a B-spline does not pass through its control
//! points), widths through the same basis (vertex) or linearly along each
//! segment (varying). Other curve prims (`NurbsCurves`, `HermiteCurves`)
//! and unknown tokens are errors naming the prim; composition arcs
//! (references, payloads, variants) are not followed, and say so in a note.

use super::super::groom::{Groom, GroomError, UpAxis};
use glam::{DMat4, DQuat, DVec3, Vec3};

/// Points evaluated on each segment of a cubic curve.
pub const SAMPLES_PER_SEGMENT: usize = 4;

#[derive(Clone, Debug, PartialEq)]
enum Token {
    Punct(char),
    Text(String),
    Word(String),
    Number(f64),
    /// `<...>` or `@...@`.
    Reference,
}

/// Splits the layer into tokens; comments are dropped.
fn tokenize(text: &str) -> Result<Vec<(Token, usize)>, GroomError> {
    let bytes = text.as_bytes();
    let mut tokens = Vec::new();
    let (mut i, mut line) = (0usize, 1usize);
    while i < bytes.len() {
        let c = bytes[i];
        match c {
            b'\n' => {
                line += 1;
                i += 1;
            }
            _ if c.is_ascii_whitespace() => i += 1,
            b'#' => {
                while i < bytes.len() && bytes[i] != b'\n' {
                    i += 1;
                }
            }
            b'(' | b')' | b'[' | b']' | b'{' | b'}' | b'=' | b',' | b':' | b';' => {
                tokens.push((Token::Punct(c as char), line));
                i += 1;
            }
            b'"' | b'\'' => {
                let triple = bytes[i..].starts_with(&[c, c, c]);
                let delimiter = if triple { 3 } else { 1 };
                let start_line = line;
                i += delimiter;
                let mut value = String::new();
                loop {
                    if i >= bytes.len() {
                        return Err(format!("line {start_line}: a string is not closed").into());
                    }
                    if bytes[i] == c && (!triple || bytes[i..].starts_with(&[c, c, c])) {
                        i += delimiter;
                        break;
                    }
                    if bytes[i] == b'\n' {
                        if !triple {
                            return Err(format!("line {start_line}: a string is not closed").into());
                        }
                        line += 1;
                    }
                    if bytes[i] == b'\\' && i + 1 < bytes.len() {
                        i += 1;
                        value.push(match bytes[i] {
                            b'n' => '\n',
                            b't' => '\t',
                            other => other as char,
                        });
                        i += 1;
                        continue;
                    }
                    // Copy one UTF-8 character.
                    let width = utf8_width(bytes[i]);
                    value.push_str(text.get(i..i + width).unwrap_or("\u{fffd}"));
                    i += width;
                }
                tokens.push((Token::Text(value), start_line));
            }
            b'<' | b'@' => {
                let close = if c == b'<' { b'>' } else { b'@' };
                let run = if c == b'@' && bytes[i..].starts_with(b"@@@") {
                    3
                } else {
                    1
                };
                i += run;
                while i < bytes.len()
                    && !(bytes[i] == close && (run == 1 || bytes[i..].starts_with(b"@@@")))
                {
                    if bytes[i] == b'\n' {
                        return Err(format!("line {line}: a path or asset is not closed").into());
                    }
                    i += 1;
                }
                if i >= bytes.len() {
                    return Err(format!("line {line}: a path or asset is not closed").into());
                }
                i += run;
                tokens.push((Token::Reference, line));
            }
            _ if c.is_ascii_digit() || c == b'-' || c == b'+' || c == b'.' => {
                let start = i;
                i += 1;
                while i < bytes.len()
                    && (bytes[i].is_ascii_alphanumeric()
                        || bytes[i] == b'.'
                        || ((bytes[i] == b'-' || bytes[i] == b'+')
                            && matches!(bytes[i - 1], b'e' | b'E')))
                {
                    i += 1;
                }
                let word = &text[start..i];
                let value = word
                    .parse::<f64>()
                    .map_err(|_| format!("line {line}: {word:?} is not a number"))?;
                tokens.push((Token::Number(value), line));
            }
            _ if c.is_ascii_alphabetic() || c == b'_' || c == b'!' => {
                let start = i;
                while i < bytes.len()
                    && (bytes[i].is_ascii_alphanumeric()
                        || matches!(bytes[i], b'_' | b':' | b'.' | b'!'))
                {
                    i += 1;
                }
                // A namespace ends in a name, not in ':' (a dictionary's "key: value").
                while text[start..i].ends_with(':') {
                    i -= 1;
                }
                tokens.push((Token::Word(text[start..i].to_string()), line));
            }
            _ => {
                return Err(format!(
                    "line {line}: unexpected character {:?}",
                    text[i..].chars().next().unwrap_or('?')
                )
                .into())
            }
        }
    }
    Ok(tokens)
}

fn utf8_width(first: u8) -> usize {
    match first {
        0xF0..=0xFF => 4,
        0xE0..=0xEF => 3,
        0xC0..=0xDF => 2,
        _ => 1,
    }
}

/// A parsed value.
#[derive(Clone, Debug, PartialEq)]
enum Value {
    Number(f64),
    Text(String),
    Word(String),
    /// A list or tuple of numbers, or of tuples of `arity` numbers, flat.
    Numbers {
        values: Vec<f64>,
        arity: usize,
    },
    List(Vec<Value>),
    /// `{ key: value, ... }` (time samples) or a dictionary.
    Samples(Vec<(Value, Value)>),
    Reference,
}

impl Value {
    fn text(&self) -> Option<&str> {
        match self {
            Value::Text(t) | Value::Word(t) => Some(t),
            _ => None,
        }
    }

    /// The numbers of a list (an empty list is one too).
    fn numbers(&self) -> Option<(&[f64], usize)> {
        match self {
            Value::Numbers { values, arity } => Some((values, *arity)),
            Value::List(items) if items.is_empty() => Some((&[], 1)),
            _ => None,
        }
    }
}

struct Parser {
    tokens: Vec<(Token, usize)>,
    at: usize,
}

impl Parser {
    fn peek(&self) -> Option<&Token> {
        self.tokens.get(self.at).map(|t| &t.0)
    }

    fn line(&self) -> usize {
        self.tokens
            .get(self.at.min(self.tokens.len().saturating_sub(1)))
            .map_or(0, |t| t.1)
    }

    fn next(&mut self) -> Result<Token, GroomError> {
        let token = self
            .tokens
            .get(self.at)
            .map(|t| t.0.clone())
            .ok_or_else(|| {
                "the layer ends in the middle of a statement (truncated?)".to_string()
            })?;
        self.at += 1;
        Ok(token)
    }

    fn error<T>(&self, message: impl std::fmt::Display) -> Result<T, GroomError> {
        Err(format!("line {}: {message}", self.line()).into())
    }

    fn expect(&mut self, punct: char) -> Result<(), GroomError> {
        match self.next()? {
            Token::Punct(c) if c == punct => Ok(()),
            other => {
                self.at -= 1;
                self.error(format!("expected {punct:?}, found {}", describe(&other)))
            }
        }
    }

    fn eat(&mut self, punct: char) -> bool {
        if self.peek() == Some(&Token::Punct(punct)) {
            self.at += 1;
            true
        } else {
            false
        }
    }

    fn value(&mut self) -> Result<Value, GroomError> {
        match self.next()? {
            Token::Number(n) => Ok(Value::Number(n)),
            Token::Text(t) => Ok(Value::Text(t)),
            Token::Word(w) => Ok(match w.as_str() {
                "inf" => Value::Number(f64::INFINITY),
                "nan" => Value::Number(f64::NAN),
                _ => Value::Word(w),
            }),
            Token::Reference => Ok(Value::Reference),
            Token::Punct(open @ ('[' | '(')) => self.sequence(if open == '[' { ']' } else { ')' }),
            Token::Punct('{') => {
                let mut entries = Vec::new();
                while !self.eat('}') {
                    // A dictionary entry may start with a type name: `string key = "v"`.
                    let mut key = self.value()?;
                    if self.eat('[') {
                        self.expect(']')?;
                    }
                    if matches!(self.peek(), Some(Token::Word(_) | Token::Text(_))) {
                        key = self.value()?;
                    }
                    if !self.eat(':') {
                        self.expect('=')?;
                    }
                    let value = self.value()?;
                    entries.push((key, value));
                    if !self.eat(',') {
                        self.eat(';');
                    }
                }
                Ok(Value::Samples(entries))
            }
            other => {
                self.at -= 1;
                self.error(format!("expected a value, found {}", describe(&other)))
            }
        }
    }

    /// The items of a list or tuple up to `close`; numbers (and tuples of
    /// numbers) are kept flat, since a groom has millions of them.
    fn sequence(&mut self, close: char) -> Result<Value, GroomError> {
        let mut numbers: Vec<f64> = Vec::new();
        let mut arity = 0usize;
        let mut items: Vec<Value> = Vec::new();
        let mut numeric = true;
        loop {
            if self.eat(close) {
                break;
            }
            let item = self.value()?;
            match (&item, numeric) {
                (Value::Number(n), true) if arity <= 1 => {
                    numbers.push(*n);
                    arity = 1;
                }
                (
                    Value::Numbers {
                        values,
                        arity: inner,
                    },
                    true,
                ) if (arity == 0 || arity == values.len()) && *inner == 1 => {
                    numbers.extend_from_slice(values);
                    arity = values.len();
                }
                _ => {
                    if numeric {
                        numeric = false;
                        items = rebuild(&numbers, arity);
                    }
                    items.push(item);
                }
            }
            if !self.eat(',') && self.peek() != Some(&Token::Punct(close)) {
                let found = self.peek().map_or("the end".to_string(), describe);
                return self.error(format!(
                    "expected ',' or {close:?} in a list, found {found}"
                ));
            }
        }
        Ok(if numeric && !numbers.is_empty() {
            Value::Numbers {
                values: numbers,
                arity,
            }
        } else {
            Value::List(items)
        })
    }

    /// Skips a `( ... )` metadata block, returning its `key = value` pairs.
    fn metadata(&mut self) -> Result<Vec<(String, Value)>, GroomError> {
        let mut pairs = Vec::new();
        self.expect('(')?;
        while !self.eat(')') {
            match self.next()? {
                Token::Text(_) => {} // a doc string on its own
                Token::Word(w) => {
                    // `prepend references = ...`, `add apiSchemas = ...`
                    let key = match (w.as_str(), self.peek()) {
                        (
                            "prepend" | "append" | "add" | "delete" | "reorder",
                            Some(Token::Word(_)),
                        ) => match self.next()? {
                            Token::Word(k) => k,
                            _ => unreachable!("peeked a word"),
                        },
                        _ => w,
                    };
                    if self.eat('=') {
                        let value = self.value()?;
                        pairs.push((key, value));
                    }
                }
                other => {
                    self.at -= 1;
                    return self.error(format!("unexpected {} in metadata", describe(&other)));
                }
            }
            self.eat(';');
        }
        Ok(pairs)
    }
}

/// Rebuilds generic items from flat numbers (when a list turns out mixed).
fn rebuild(numbers: &[f64], arity: usize) -> Vec<Value> {
    if arity <= 1 {
        numbers.iter().map(|&n| Value::Number(n)).collect()
    } else {
        numbers
            .chunks(arity)
            .map(|c| Value::Numbers {
                values: c.to_vec(),
                arity: 1,
            })
            .collect()
    }
}

fn describe(token: &Token) -> String {
    match token {
        Token::Punct(c) => format!("{c:?}"),
        Token::Text(t) => format!("the string {t:?}"),
        Token::Word(w) => format!("{w:?}"),
        Token::Number(n) => format!("the number {n}"),
        Token::Reference => "a path".into(),
    }
}

/// One attribute as authored.
struct Attribute {
    name: String,
    value: Value,
    interpolation: Option<String>,
    line: usize,
}

/// A prim's path and attributes.
struct Prim {
    path: String,
    attributes: Vec<Attribute>,
}

impl Prim {
    fn attribute(&self, name: &str) -> Option<&Attribute> {
        // An authored default wins over time samples of the same name.
        self.attributes.iter().find(|a| a.name == name).or_else(|| {
            let sampled = format!("{name}.timeSamples");
            self.attributes.iter().find(|a| a.name == sampled)
        })
    }
}

/// What the walk over the layer collects.
struct Reading {
    groom_points: Vec<Vec3>,
    counts: Vec<u32>,
    widths: Vec<Option<f32>>,
    curves_prims: Vec<String>,
    other_prims: Vec<String>,
    notes: Vec<String>,
}

/// Reads every `BasisCurves` prim of a `.usda` layer (see the module docs).
pub fn read_usda(text: &str) -> Result<Groom, GroomError> {
    let first_line = text.lines().next().unwrap_or("");
    if !first_line.starts_with("#usda ") {
        return Err(format!(
            "not a text USD layer: the first line is {:?}, expected \"#usda 1.0\"",
            first_line.chars().take(40).collect::<String>()
        )
        .into());
    }
    let mut parser = Parser {
        tokens: tokenize(text)?,
        at: 0,
    };
    let mut up_axis = UpAxis::Y;
    let mut meters_per_unit = 0.01;
    if parser.peek() == Some(&Token::Punct('(')) {
        for (key, value) in parser.metadata()? {
            match key.as_str() {
                "upAxis" => {
                    up_axis = match value.text() {
                        Some("Y") => UpAxis::Y,
                        Some("Z") => UpAxis::Z,
                        _ => return Err(format!("upAxis is {value:?}: USD's up axis is \"Y\" or \"Z\"").into()),
                    }
                }
                "metersPerUnit" => match value {
                    Value::Number(m) if m.is_finite() && m > 0.0 => meters_per_unit = m,
                    other => return Err(format!("metersPerUnit is {other:?}: it must be a positive number").into()),
                },
                "subLayers" => return Err("the layer has subLayers, which are not followed: flatten it first (`usdcat --flatten IN -o OUT.usda`)".into()),
                _ => {}
            }
        }
    }
    let mut reading = Reading {
        groom_points: Vec::new(),
        counts: Vec::new(),
        widths: Vec::new(),
        curves_prims: Vec::new(),
        other_prims: Vec::new(),
        notes: Vec::new(),
    };
    while parser.peek().is_some() {
        prim(&mut parser, "", DMat4::IDENTITY, &mut reading)?;
    }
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
        return Err(format!("no BasisCurves prim in the layer ({seen})").into());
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
    groom.up_axis = Some(up_axis);
    groom.meters_per_unit = Some(meters_per_unit);
    reading.notes.insert(
        0,
        format!("BasisCurves read: {}", reading.curves_prims.join(", ")),
    );
    groom.notes.extend(reading.notes);
    Ok(groom)
}

/// Parses one prim statement (and its children), collecting its curves.
fn prim(
    parser: &mut Parser,
    parent: &str,
    parent_transform: DMat4,
    reading: &mut Reading,
) -> Result<(), GroomError> {
    let specifier = match parser.next()? {
        Token::Word(w) if matches!(w.as_str(), "def" | "over" | "class") => w,
        other => {
            parser.at -= 1;
            return parser.error(format!(
                "expected a prim (def, over or class), found {}",
                describe(&other)
            ));
        }
    };
    let type_name = match parser.peek() {
        Some(Token::Word(_)) => match parser.next()? {
            Token::Word(w) => w,
            _ => unreachable!("peeked a word"),
        },
        _ => String::new(),
    };
    let name = match parser.next()? {
        Token::Text(name) => name,
        other => {
            parser.at -= 1;
            return parser.error(format!(
                "expected the prim's name in quotes, found {}",
                describe(&other)
            ));
        }
    };
    let path = format!("{parent}/{name}");
    let mut active = true;
    if parser.peek() == Some(&Token::Punct('(')) {
        for (key, value) in parser.metadata()? {
            match key.as_str() {
                "active" if value == Value::Word("false".into()) => active = false,
                "references" | "payload" | "inherits" | "specializes" | "variantSets" => {
                    reading.notes.push(format!(
                        "{path}: {key} are not followed (flatten the stage with usdcat --flatten)"
                    ))
                }
                _ => {}
            }
        }
    }
    parser.expect('{')?;
    let mut current = Prim {
        path: path.clone(),
        attributes: Vec::new(),
    };
    let mut children_at = Vec::new();
    // Properties first (their transform applies to the children), children after.
    loop {
        match parser.peek() {
            None => return parser.error(format!("prim {path} is not closed (truncated?)")),
            Some(Token::Punct('}')) => {
                parser.at += 1;
                break;
            }
            Some(Token::Word(w)) if matches!(w.as_str(), "def" | "over" | "class") => {
                children_at.push(parser.at);
                skip_prim(parser)?;
            }
            Some(Token::Word(w)) if w == "variantSet" => {
                reading
                    .notes
                    .push(format!("{path}: variant sets are not read"));
                parser.at += 1;
                parser.next()?; // its name
                parser.expect('=')?;
                skip_balanced(parser)?;
            }
            Some(_) => property(parser, &mut current)?,
        }
    }
    let end = parser.at;
    if specifier != "def" || !active {
        if specifier != "def" {
            reading
                .notes
                .push(format!("{path}: an {specifier} is not composed; skipped"));
        }
        return Ok(());
    }
    let transform = local_transform(&current, parent_transform)?;
    match type_name.as_str() {
        "BasisCurves" => curves(&current, transform, reading)?,
        "NurbsCurves" | "HermiteCurves" => {
            return Err(format!(
                "{path} is a {type_name} prim: only BasisCurves are read (export the groom as basis curves)"
            ).into())
        }
        "" => reading.other_prims.push(path.clone()),
        other => reading.other_prims.push(format!("{other} {path}")),
    }
    for at in children_at {
        parser.at = at;
        prim(parser, &path, transform, reading)?;
    }
    parser.at = end;
    Ok(())
}

/// Skips a prim statement without reading it (its children are read later).
fn skip_prim(parser: &mut Parser) -> Result<(), GroomError> {
    while !matches!(parser.peek(), Some(Token::Punct('{'))) {
        if parser.peek() == Some(&Token::Punct('(')) {
            skip_balanced(parser)?;
        } else {
            parser.next()?;
        }
    }
    skip_balanced(parser)
}

/// Skips one bracketed group (`(...)`, `[...]` or `{...}`), or one token.
fn skip_balanced(parser: &mut Parser) -> Result<(), GroomError> {
    let mut depth = 0usize;
    loop {
        match parser.next()? {
            Token::Punct('(' | '[' | '{') => depth += 1,
            Token::Punct(')' | ']' | '}') => depth = depth.saturating_sub(1),
            _ => {}
        }
        if depth == 0 {
            return Ok(());
        }
    }
}

/// Parses one property statement into `prim`'s attributes.
fn property(parser: &mut Parser, prim: &mut Prim) -> Result<(), GroomError> {
    let line = parser.line();
    let mut words = Vec::new();
    while let Some(Token::Word(_)) = parser.peek() {
        if let Token::Word(w) = parser.next()? {
            words.push(w);
        }
        if parser.eat('[') {
            parser.expect(']')?;
        }
    }
    // `[custom] [uniform|varying|config] TYPE NAME` or `rel NAME`.
    let name = match words.last() {
        Some(name) if words.len() >= 2 => name.clone(),
        _ => {
            let found = parser.peek().map_or("the end".to_string(), describe);
            return parser.error(format!(
                "in prim {}: expected a property (type and name), found {found}",
                prim.path
            ));
        }
    };
    let mut value = None;
    if parser.eat('=') {
        value = Some(parser.value()?);
    }
    let mut interpolation = None;
    if parser.peek() == Some(&Token::Punct('(')) {
        for (key, value) in parser.metadata()? {
            if key == "interpolation" {
                interpolation = value.text().map(str::to_string);
            }
        }
    }
    parser.eat(';');
    if let Some(value) = value {
        prim.attributes.push(Attribute {
            name,
            value,
            interpolation,
            line,
        });
    }
    Ok(())
}

/// The prim's value of a time-sampled or default attribute: a default as
/// is, samples at their earliest time.
fn authored<'a>(prim: &'a Prim, name: &str, notes: &mut Vec<String>) -> Option<&'a Attribute> {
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
fn sampled(attribute: &Attribute) -> &Value {
    earliest_sample(attribute).map_or(&attribute.value, |(_, v)| v)
}

/// The earliest time sample (time, value) of a time-sampled attribute.
fn earliest_sample(attribute: &Attribute) -> Option<(f64, &Value)> {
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
fn local_transform(prim: &Prim, parent: DMat4) -> Result<DMat4, GroomError> {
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

/// Basis matrices' weights at `t` for a cubic segment.
fn cubic_weights(basis: &str, t: f64) -> [f64; 4] {
    let (t2, t3) = (t * t, t * t * t);
    let s = 1.0 - t;
    match basis {
        "bezier" => [s * s * s, 3.0 * t * s * s, 3.0 * t2 * s, t3],
        "bspline" => [
            s * s * s / 6.0,
            (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0,
            (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) / 6.0,
            t3 / 6.0,
        ],
        _ => [
            0.5 * (-t3 + 2.0 * t2 - t),
            0.5 * (3.0 * t3 - 5.0 * t2 + 2.0),
            0.5 * (-3.0 * t3 + 4.0 * t2 + t),
            0.5 * (t3 - t2),
        ],
    }
}

/// How one curve's control points make its segments, as Hydra expands
/// them: pinned B-splines repeat each end point twice, pinned Catmull-Rom
/// curves once (so they start and end on their end points); periodic curves
/// wrap around. Segment s uses `expanded[s * vstep ..][..4]` (cubic) or
/// `[s..s + 2]` (linear).
struct CurveLayout {
    expanded: Vec<usize>,
    step: usize,
    width: usize,
    segments: usize,
    /// Varying values authored for the curve (USD's count: a pinned
    /// curve's are a nonperiodic curve's).
    varying_authored: usize,
    /// Varying values the expansion adds before the first authored one.
    pad: usize,
    periodic: bool,
}

impl CurveLayout {
    fn new(n: usize, cubic: bool, basis: &str, wrap: &str) -> Result<Self, &'static str> {
        let periodic = wrap == "periodic";
        let (step, width) = match (cubic, basis) {
            (false, _) => (1, 2),
            (true, "bezier") => (3, 4),
            (true, _) => (1, 4),
        };
        let pad = match (cubic, basis, wrap) {
            (true, "bspline", "pinned") => 2,
            (true, "catmullRom", "pinned") => 1,
            _ => 0,
        };
        if n < 2 || (cubic && periodic && n < 3) {
            return Err("too few points");
        }
        let mut expanded: Vec<usize> = Vec::with_capacity(n + 4);
        expanded.extend(std::iter::repeat_n(0, pad));
        expanded.extend(0..n);
        expanded.extend(std::iter::repeat_n(n - 1, pad));
        if periodic {
            if cubic && basis == "bezier" && !n.is_multiple_of(3) {
                return Err("periodic bezier needs a multiple of 3");
            }
            expanded.extend((0..width - step).map(|i| i % n));
        }
        let len = expanded.len();
        if len < width || !(len - width).is_multiple_of(step) {
            return Err(if basis == "bezier" && cubic {
                "bezier needs 4 + 3k points"
            } else {
                "too few points"
            });
        }
        let segments = (len - width) / step + 1;
        let varying_authored = if periodic {
            segments
        } else {
            segments + 1 - 2 * pad
        };
        Ok(CurveLayout {
            expanded,
            step,
            width,
            segments,
            varying_authored,
            pad,
            periodic,
        })
    }

    /// The curve's own indices of segment `segment`'s control points.
    fn control_points(&self, segment: usize) -> &[usize] {
        &self.expanded[segment * self.step..segment * self.step + self.width]
    }

    /// The authored varying value at the end `j` of the expanded segments.
    fn varying_index(&self, j: usize) -> usize {
        if self.periodic {
            j % self.varying_authored
        } else {
            j.saturating_sub(self.pad).min(self.varying_authored - 1)
        }
    }
}

/// Evaluates one `BasisCurves` prim into `reading`.
fn curves(prim: &Prim, transform: DMat4, reading: &mut Reading) -> Result<(), GroomError> {
    let path = &prim.path;
    let token = |name: &str, default: &str, allowed: &[&str]| -> Result<String, GroomError> {
        match prim.attribute(name) {
            None => Ok(default.to_string()),
            Some(a) => match a.value.text() {
                Some(t) if allowed.contains(&t) => Ok(t.to_string()),
                _ => Err(format!(
                    "line {}: {path}: {name} is {:?}; expected one of {}",
                    a.line,
                    a.value.text().unwrap_or("(not a token)"),
                    allowed.join(", ")
                )
                .into()),
            },
        }
    };
    let kind = token("type", "cubic", &["linear", "cubic"])?;
    let basis = token("basis", "bezier", &["bezier", "bspline", "catmullRom"])?;
    let wrap = token(
        "wrap",
        "nonperiodic",
        &["nonperiodic", "periodic", "pinned"],
    )?;
    let counts_attribute = authored(prim, "curveVertexCounts", &mut reading.notes)
        .ok_or_else(|| format!("{path}: no curveVertexCounts"))?;
    let counts: Vec<usize> = match sampled(counts_attribute).numbers() {
        Some((values, 1)) => values
            .iter()
            .map(|&c| {
                if c >= 0.0 && c.fract() == 0.0 && c < u32::MAX as f64 {
                    Ok(c as usize)
                } else {
                    Err(c)
                }
            })
            .collect::<Result<_, _>>()
            .map_err(|c| format!("{path}: curveVertexCounts holds {c}, not a count"))?,
        _ => {
            return Err(format!(
                "line {}: {path}: curveVertexCounts is not a list of integers",
                counts_attribute.line
            )
            .into())
        }
    };
    let points_attribute =
        authored(prim, "points", &mut reading.notes).ok_or_else(|| format!("{path}: no points"))?;
    let points: Vec<DVec3> = match sampled(points_attribute).numbers() {
        Some((values, 3)) => values
            .chunks_exact(3)
            .map(|c| DVec3::new(c[0], c[1], c[2]))
            .collect(),
        Some(([], _)) => Vec::new(),
        _ => {
            return Err(format!(
                "line {}: {path}: points is not a list of (x, y, z)",
                points_attribute.line
            )
            .into())
        }
    };
    let total: usize = counts.iter().sum();
    if total != points.len() {
        return Err(format!(
            "{path}: curveVertexCounts add up to {total}, but there are {} points",
            points.len()
        )
        .into());
    }
    if let Some(k) = points.iter().position(|p| !p.is_finite()) {
        return Err(format!(
            "{path}: point {k} is {:?}: every point must be finite",
            points[k].to_array()
        )
        .into());
    }
    let cubic = kind == "cubic";
    let layouts: Vec<CurveLayout> = counts
        .iter()
        .map(|&n| {
            CurveLayout::new(n, cubic, &basis, &wrap).map_err(|need| {
                format!("{path}: a {kind} {basis} {wrap} curve of {n} points: {need}")
            })
        })
        .collect::<Result<_, _>>()?;
    // Widths, checked against their interpolation.
    let widths_attribute = authored(prim, "widths", &mut reading.notes);
    let widths: Option<(Vec<f64>, String)> = match widths_attribute {
        None => None,
        Some(a) => {
            let values: Vec<f64> = match sampled(a) {
                Value::Number(n) => vec![*n],
                other => match other.numbers() {
                    Some((v, 1)) => v.to_vec(),
                    _ => {
                        return Err(format!(
                            "line {}: {path}: widths is not a list of numbers",
                            a.line
                        )
                        .into())
                    }
                },
            };
            let varying: usize = layouts.iter().map(|l| l.varying_authored).sum();
            let expected = |interpolation: &str| match interpolation {
                "constant" => Some(1),
                "uniform" => Some(counts.len()),
                "vertex" => Some(total),
                "varying" | "faceVarying" => Some(varying),
                _ => None,
            };
            let interpolation = match &a.interpolation {
                Some(i) => i.clone(),
                // Unauthored: USD's default is vertex; a lone value is meant for all.
                None => ["vertex", "constant", "uniform", "varying"]
                    .into_iter()
                    .find(|i| expected(i) == Some(values.len()))
                    .unwrap_or("vertex")
                    .to_string(),
            };
            match expected(&interpolation) {
                None => return Err(format!("line {}: {path}: widths interpolation {interpolation:?} is unknown", a.line).into()),
                Some(n) if n != values.len() => {
                    return Err(format!(
                        "line {}: {path}: widths has {} values, but {interpolation} interpolation over these curves needs {n}",
                        a.line,
                        values.len()
                    ).into())
                }
                _ => {}
            }
            if let Some(w) = values.iter().find(|w| !(w.is_finite() && **w >= 0.0)) {
                return Err(format!(
                    "line {}: {path}: a width is {w}: widths must be finite and not negative",
                    a.line
                )
                .into());
            }
            Some((values, interpolation))
        }
    };
    // A uniform scale of the transform scales widths too.
    let width_scale = transform.transform_vector3(DVec3::X).length();
    let (mut first, mut first_varying) = (0usize, 0usize);
    for (curve, (&n, layout)) in counts.iter().zip(&layouts).enumerate() {
        let cvs = &points[first..first + n];
        // The width at parameter t of segment `segment`, whose control
        // points are `indices` (into the curve's own points) with `weights`.
        let width_at =
            |segment: usize, t: f64, indices: &[usize], weights: &[f64]| -> Option<f32> {
                let (values, interpolation) = widths.as_ref()?;
                let w = match interpolation.as_str() {
                    "constant" => values[0],
                    "uniform" => values[curve],
                    "vertex" => indices
                        .iter()
                        .zip(weights)
                        .map(|(&i, k)| values[first + i] * k)
                        .sum::<f64>()
                        .max(0.0),
                    _ => {
                        let end = |j: usize| values[first_varying + layout.varying_index(j)];
                        end(segment) + (end(segment + 1) - end(segment)) * t
                    }
                };
                Some((w * width_scale) as f32)
            };
        let mut out_points = Vec::new();
        let mut out_widths = Vec::new();
        for segment in 0..layout.segments {
            let last = segment + 1 == layout.segments;
            let samples = if !cubic { 1 } else { SAMPLES_PER_SEGMENT };
            for s in 0..samples + last as usize {
                let t = s as f64 / samples as f64;
                let indices = layout.control_points(segment);
                let cubic_weights_at;
                let weights: &[f64] = if cubic {
                    cubic_weights_at = cubic_weights(&basis, t);
                    &cubic_weights_at
                } else {
                    cubic_weights_at = [1.0 - t, t, 0.0, 0.0];
                    &cubic_weights_at[..2]
                };
                let p: DVec3 = indices.iter().zip(weights).map(|(&i, k)| cvs[i] * *k).sum();
                out_points.push(p);
                out_widths.push(width_at(segment, t, indices, weights));
            }
        }
        reading.counts.push(out_points.len() as u32);
        reading.groom_points.extend(
            out_points
                .iter()
                .map(|p| transform.transform_point3(*p).as_vec3()),
        );
        reading.widths.extend(out_widths);
        first += n;
        first_varying += layout.varying_authored;
    }
    reading.curves_prims.push(format!(
        "{path} ({} {}{})",
        counts.len(),
        kind,
        if cubic {
            format!(" {basis}")
        } else {
            String::new()
        }
    ));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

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
            (good[..good.len() / 2].to_string(), "truncated"),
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
                "no BasisCurves prim in the layer (prims: Xform /groom, Mesh /groom/a)",
            ),
            ("PLY\n".to_string(), "not a text USD layer"),
            (good.replace("upAxis = \"Z\"", "upAxis = \"X\""), "upAxis"),
        ];
        for (text, expected) in cases {
            let e = read_usda(&text).unwrap_err();
            assert!(e.contains(expected), "{e:?} should say {expected:?}");
            assert!(!e.contains('\n'), "one line: {e:?}");
        }
    }
}
