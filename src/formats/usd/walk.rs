//! The walk over a layer's prims: each prim statement parsed (properties
//! first, since their transform applies to the children; children after),
//! `BasisCurves` handed to [`super::curves`], everything else named in a
//! note or skipped.

use super::super::groom::GroomError;
use super::curves::curves;
use super::parser::{Parser, Value};
use super::stage::{local_transform, Attribute, Prim, Reading};
use super::tokens::{describe, Token};
use glam::DMat4;

/// Parses one prim statement (and its children), collecting its curves.
pub(super) fn prim(
    parser: &mut Parser,
    parent: &str,
    parent_transform: DMat4,
    reading: &mut Reading,
) -> Result<(), GroomError> {
    let header = prim_header(parser, parent, reading)?;
    let path = header.path;
    parser.expect('{')?;
    let mut current = Prim {
        path: path.clone(),
        attributes: Vec::new(),
    };
    let children_at = prim_body(parser, &mut current, reading)?;
    let end = parser.at;
    if header.specifier != "def" || !header.active {
        if header.specifier != "def" {
            reading.notes.push(format!(
                "{path}: an {} is not composed; skipped",
                header.specifier
            ));
        }
        return Ok(());
    }
    let transform = local_transform(&current, parent_transform)?;
    let type_name = header.type_name;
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

/// What a prim statement says before its body.
struct PrimHeader {
    /// `def`, `over` or `class`.
    specifier: String,
    type_name: String,
    path: String,
    /// False where its metadata says `active = false`.
    active: bool,
}

/// Parses `def TYPE "name" ( metadata )`, noting composition arcs that
/// are not followed.
fn prim_header(
    parser: &mut Parser,
    parent: &str,
    reading: &mut Reading,
) -> Result<PrimHeader, GroomError> {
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
    Ok(PrimHeader {
        specifier,
        type_name,
        path,
        active,
    })
}

/// Parses a prim's body up to its `}`: properties into `current`; child
/// prims skipped, their token positions returned (they are read after the
/// prim's own transform is known).
fn prim_body(
    parser: &mut Parser,
    current: &mut Prim,
    reading: &mut Reading,
) -> Result<Vec<usize>, GroomError> {
    let path = current.path.clone();
    let mut children_at = Vec::new();
    loop {
        match parser.peek() {
            None => return parser.error(format!("prim {path} is not closed (truncated?)")),
            Some(Token::Punct('}')) => {
                parser.at += 1;
                return Ok(children_at);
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
            Some(_) => property(parser, current)?,
        }
    }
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
