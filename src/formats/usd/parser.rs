//! The `.usda` grammar's values and the cursor over the tokens: lists and
//! tuples of numbers are kept flat (a groom has millions of them), metadata
//! blocks are read as `key = value` pairs.

use super::super::groom::GroomError;
use super::tokens::{describe, Token};

/// A parsed value.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum Value {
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

/// A value as a `.usda` file spells it (errors quote what the file says):
/// long lists are cut after a few items, with their length.
impl std::fmt::Display for Value {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        const SHOWN: usize = 6;
        match self {
            Value::Number(n) => write!(f, "{n}"),
            Value::Text(t) => write!(f, "{t:?}"),
            Value::Word(w) => write!(f, "{w}"),
            Value::Reference => write!(f, "<...>"),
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
            Value::Samples(entries) => write!(f, "{{ {} entries }}", entries.len()),
        }
    }
}

impl Value {
    pub(super) fn text(&self) -> Option<&str> {
        match self {
            Value::Text(t) | Value::Word(t) => Some(t),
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

/// A cursor over the layer's tokens.
pub(super) struct Parser {
    pub(super) tokens: Vec<(Token, usize)>,
    pub(super) at: usize,
}

impl Parser {
    pub(super) fn peek(&self) -> Option<&Token> {
        self.tokens.get(self.at).map(|t| &t.0)
    }

    pub(super) fn line(&self) -> usize {
        self.tokens
            .get(self.at.min(self.tokens.len().saturating_sub(1)))
            .map_or(0, |t| t.1)
    }

    pub(super) fn next(&mut self) -> Result<Token, GroomError> {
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

    pub(super) fn error<T>(&self, message: impl std::fmt::Display) -> Result<T, GroomError> {
        Err(format!("line {}: {message}", self.line()).into())
    }

    pub(super) fn expect(&mut self, punct: char) -> Result<(), GroomError> {
        match self.next()? {
            Token::Punct(c) if c == punct => Ok(()),
            other => {
                self.at -= 1;
                self.error(format!("expected {punct:?}, found {}", describe(&other)))
            }
        }
    }

    pub(super) fn eat(&mut self, punct: char) -> bool {
        if self.peek() == Some(&Token::Punct(punct)) {
            self.at += 1;
            true
        } else {
            false
        }
    }

    pub(super) fn value(&mut self) -> Result<Value, GroomError> {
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
    pub(super) fn sequence(&mut self, close: char) -> Result<Value, GroomError> {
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
    pub(super) fn metadata(&mut self) -> Result<Vec<(String, Value)>, GroomError> {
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
