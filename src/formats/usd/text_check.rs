//! What a text layer must say that openusd 0.6's parser does not check,
//! found in one pass over its tokens (openusd's own lexer) before the
//! parser sees the layer.
//!
//! * **Tuples of the wrong size.** openusd fills a `point3f` from whatever
//!   the parentheses hold: `(0, 1)` leaves its third number as memory left
//!   it (an unsound read, not an error). Every innermost numeric tuple of a
//!   typed value must hold the type's count (`float2` 2, `point3f` 3,
//!   `color4f` and `quatf` 4, a `matrix4d`'s rows 4), and a spline's loop
//!   and slope tuples 5 and 2.
//! * **Text where a number belongs.** openusd reads `"1"` as the number 1
//!   (`metersPerUnit = "1"`, `float[] widths = ["2"]`); USD does not.
//! * **A metadata key given twice** in one block (`upAxis` twice in the
//!   layer's header): openusd keeps the last without a word. List edits
//!   (`prepend references`, `append references`) may repeat.
//! * **A variant selection that is not a string** (`variants = { int
//!   shape = 1 }`): openusd drops it, and the default variant would be
//!   read instead of the one asked for.
//! * **A second `#usda` header** (two layers pasted into one file):
//!   openusd's parser refuses it in Rust's debug notation
//!   (`Unexpected prim specifier: Magic("1.0")`).
//!
//! The scan keeps a bracket stack and at most one value being checked, so
//! its memory does not grow with the layer, and it stops at the first
//! problem. It only refuses what is certainly wrong; any other oddity is
//! left for openusd's parser to report.

use logos::Logos;
use openusd::usda::token::Token;
use std::collections::HashSet;

/// What is wrong with a text layer, and where.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("line {line}: {message}")]
pub struct TextLayerProblem {
    pub line: usize,
    pub message: String,
}

/// The first problem in `text`.
pub fn check_text_layer(text: &str) -> Result<(), TextLayerProblem> {
    let mut scan = Scan::new(text);
    let mut lexer = Token::lexer(text);
    let mut first = true;
    while let Some(token) = lexer.next() {
        // A byte the lexer does not know is openusd's parser's to report.
        let Ok(token) = token else { continue };
        let span = lexer.span();
        scan.advance_line_to(span.start);
        if let Token::Magic(version) = token {
            if !first {
                return Err(TextLayerProblem {
                    line: scan.line,
                    message: format!(
                        "a second header (#usda {version}): a layer has one, on its first line"
                    ),
                });
            }
        }
        first = false;
        scan.token(&token, span.start, span.end)?;
        scan.previous = Previous::of(&token);
    }
    Ok(())
}

/// What a numeric USD type's tuples hold: `None` for a type that is not
/// numeric (bool, string, token, asset, dictionary) or not a type at all.
fn numeric_arity(type_name: &str) -> Option<usize> {
    match type_name {
        "uchar" | "int" | "uint" | "int64" | "uint64" | "half" | "float" | "double"
        | "timecode" => Some(1),
        "quath" | "quatf" | "quatd" | "frame4d" => Some(4),
        "matrix2d" => Some(2),
        "matrix3d" => Some(3),
        "matrix4d" => Some(4),
        _ => {
            let (base, role) = [
                "int", "half", "float", "double", "point", "normal", "vector", "color", "texCoord",
            ]
            .iter()
            .find_map(|base| Some((*base, type_name.strip_prefix(base)?)))?;
            let (count, suffix) = role.split_at_checked(1)?;
            let count: usize = count.parse().ok().filter(|n| (2..=4).contains(n))?;
            let suffix_ok = match base {
                "int" | "half" | "float" | "double" => suffix.is_empty(),
                _ => matches!(suffix, "h" | "f" | "d"),
            };
            suffix_ok.then_some(count)
        }
    }
}

/// Whether `name` is one of USD's value types (numeric or not).
fn is_type_name(name: &str) -> bool {
    numeric_arity(name).is_some()
        || matches!(name, "bool" | "string" | "token" | "asset" | "dictionary")
}

/// Layer metadata openusd reads as numbers.
const NUMERIC_LAYER_METADATA: [&str; 6] = [
    "metersPerUnit",
    "startTimeCode",
    "endTimeCode",
    "framesPerSecond",
    "timeCodesPerSecond",
    "framePrecision",
];

/// The kind of token before the current one, as far as the scan cares.
#[derive(Clone, Copy, PartialEq)]
enum Previous {
    /// `=`, `,`, `[`, `(` or `:`: what follows is a value (a `(` there
    /// opens a tuple, not metadata).
    ValuePosition,
    /// The magic `#usda 1.0` line: a `(` after it opens the layer's
    /// metadata.
    Magic,
    Other,
}

impl Previous {
    fn of(token: &Token) -> Previous {
        match token {
            Token::Punctuation('=' | ',' | '[' | '(' | ':') => Previous::ValuePosition,
            Token::Magic(_) => Previous::Magic,
            _ => Previous::Other,
        }
    }
}

/// An open bracket and what it holds.
enum Frame {
    /// `key = value` entries: the layer's header, a prim's or property's
    /// metadata, a layer offset.
    Metadata {
        layer: bool,
        keys: HashSet<String>,
        /// The key-like token last seen at this level, with a list-edit
        /// word before it (such keys may repeat).
        candidate: Option<(String, bool)>,
        list_edit: bool,
    },
    /// `variants = { string set = "name" ... }`.
    VariantSelections,
    /// Anything else (a prim's body, a dictionary, a value's brackets).
    Other,
}

/// A numeric value being checked: its tuples' size and its text.
struct Value {
    /// What the value is of, for the message (`points`, `metersPerUnit`).
    name: String,
    type_name: String,
    arity: usize,
    /// `{ ... }` bodies: time samples and splines end with their brace.
    braced: bool,
    spline: bool,
    depth: usize,
    tuples: Vec<Tuple>,
    /// The words last seen in a spline: they say what its next tuple holds.
    spline_word: SplineWord,
}

/// An open tuple of a checked value.
struct Tuple {
    numbers: usize,
    holds_tuple: bool,
    /// The count it must hold (0: not checked).
    expected: usize,
    opened_at: usize,
}

/// Where a spline's tuple stands: `loop: (5 numbers)`, `pre (slope,
/// width)`, `post MODE (slope, width)`; an extrapolation's `(slope)` and
/// anything else are left to openusd.
#[derive(Clone, Copy, PartialEq)]
enum SplineWord {
    Loop,
    Pre,
    Post,
    PostMode,
    Other,
}

/// What the scan expects after a type name: the property's name, then its
/// `=`.
enum Declaration {
    None,
    Name {
        type_name: String,
        array: bool,
    },
    Equals {
        type_name: String,
        name: String,
        time_samples: bool,
        spline: bool,
    },
}

struct Scan<'a> {
    text: &'a str,
    line: usize,
    line_counted_to: usize,
    previous: Previous,
    stack: Vec<Frame>,
    declaration: Declaration,
    value: Option<Value>,
    /// `variants` was the metadata key committed last: its `{` holds
    /// selections.
    variants_next: bool,
    /// A prim specifier (`def`, `over`, `class`) came last, maybe with its
    /// type name after it: the next string is the prim's name.
    prim_name_next: bool,
}

impl<'a> Scan<'a> {
    fn new(text: &'a str) -> Self {
        Scan {
            text,
            line: 1,
            line_counted_to: 0,
            previous: Previous::Other,
            stack: Vec::new(),
            declaration: Declaration::None,
            value: None,
            variants_next: false,
            prim_name_next: false,
        }
    }

    fn advance_line_to(&mut self, offset: usize) {
        let skipped = &self.text.as_bytes()[self.line_counted_to..offset];
        self.line += skipped.iter().filter(|&&b| b == b'\n').count();
        self.line_counted_to = offset;
    }

    fn refuse(&self, message: String) -> Result<(), TextLayerProblem> {
        Err(TextLayerProblem {
            line: self.line,
            message,
        })
    }

    fn token(&mut self, token: &Token, start: usize, end: usize) -> Result<(), TextLayerProblem> {
        self.prim_name_next = match token {
            Token::Def | Token::Over | Token::Class => true,
            Token::Identifier(_) | Token::NamespacedIdentifier(_) => self.prim_name_next,
            Token::String(name) if self.prim_name_next => {
                if !is_prim_name(name) {
                    return self.refuse(format!(
                        "the prim name {} is not a name (letters, digits and _, not starting with a digit)",
                        crate::preset::echoed(&format!("{name:?}"))
                    ));
                }
                false
            }
            _ => false,
        };
        if self.value.is_some() {
            self.value_token(token, start, end)?;
        }
        self.declaration_token(token);
        self.frame_token(token)
    }

    /// Type names, property names and their `=`: where a checked value
    /// starts.
    fn declaration_token(&mut self, token: &Token) {
        let declaration = std::mem::replace(&mut self.declaration, Declaration::None);
        self.declaration = match (declaration, token) {
            // A type name starts a declaration unless it is itself a value.
            (_, Token::Identifier(name))
                if self.previous != Previous::ValuePosition && is_type_name(name) =>
            {
                Declaration::Name {
                    type_name: name.to_string(),
                    array: false,
                }
            }
            (Declaration::Name { type_name, .. }, Token::Punctuation('[')) => Declaration::Name {
                type_name,
                array: true,
            },
            (Declaration::Name { type_name, array }, Token::Punctuation(']')) => {
                Declaration::Name { type_name, array }
            }
            (
                Declaration::Name { type_name, .. },
                Token::Identifier(name) | Token::NamespacedIdentifier(name) | Token::String(name),
            ) => Declaration::Equals {
                type_name,
                name: name.to_string(),
                time_samples: false,
                spline: false,
            },
            (
                Declaration::Equals {
                    type_name, name, ..
                },
                Token::Punctuation('.'),
            ) => Declaration::Equals {
                type_name,
                name,
                time_samples: false,
                spline: false,
            },
            (
                Declaration::Equals {
                    type_name, name, ..
                },
                Token::TimeSamples,
            ) => Declaration::Equals {
                type_name,
                name,
                time_samples: true,
                spline: false,
            },
            (
                Declaration::Equals {
                    type_name, name, ..
                },
                Token::Spline,
            ) => Declaration::Equals {
                type_name,
                name,
                time_samples: false,
                spline: true,
            },
            (
                Declaration::Equals {
                    type_name,
                    name,
                    time_samples,
                    spline,
                },
                Token::Punctuation('='),
            ) => {
                if let Some(arity) = numeric_arity(&type_name) {
                    self.value = Some(Value {
                        name,
                        type_name,
                        arity,
                        braced: time_samples || spline,
                        spline,
                        depth: 0,
                        tuples: Vec::new(),
                        spline_word: SplineWord::Other,
                    });
                }
                Declaration::None
            }
            _ => Declaration::None,
        };
    }

    /// One token of the value being checked.
    fn value_token(
        &mut self,
        token: &Token,
        start: usize,
        end: usize,
    ) -> Result<(), TextLayerProblem> {
        let Some(value) = self.value.as_mut() else {
            return Ok(());
        };
        let mut complete = false;
        match token {
            Token::Punctuation('(') => {
                if let Some(parent) = value.tuples.last_mut() {
                    parent.holds_tuple = true;
                }
                let expected = match (value.spline, value.spline_word) {
                    (false, _) => value.arity,
                    (true, SplineWord::Loop) => 5,
                    (true, SplineWord::Pre | SplineWord::PostMode) => 2,
                    (true, _) => 0,
                };
                value.tuples.push(Tuple {
                    numbers: 0,
                    holds_tuple: false,
                    expected,
                    opened_at: start,
                });
                value.depth += 1;
            }
            Token::Punctuation(')') => {
                if let Some(tuple) = value.tuples.pop() {
                    let (numbers, expected) = (tuple.numbers, tuple.expected);
                    if !tuple.holds_tuple && expected > 1 && numbers != expected {
                        let what = if value.spline {
                            format!("a tuple of {}'s spline", value.name)
                        } else {
                            format!("a {} of {}", value.type_name, value.name)
                        };
                        let written = &self.text[tuple.opened_at..end];
                        let one_line: Vec<&str> = written.split_whitespace().collect();
                        let tuple = crate::preset::echoed(&one_line.join(" "));
                        let message = format!(
                            "{what} is {tuple}, {numbers} number{}: it takes {expected}",
                            if numbers == 1 { "" } else { "s" }
                        );
                        return self.refuse(message);
                    }
                }
                value.depth = value.depth.saturating_sub(1);
                complete = value.depth == 0 && !value.braced;
            }
            Token::Punctuation('[' | '{') => value.depth += 1,
            Token::Punctuation(']' | '}') => {
                value.depth = value.depth.saturating_sub(1);
                complete = value.depth == 0;
            }
            Token::Number(_) | Token::Inf | Token::Identifier(_) | Token::None => {
                if let Some(tuple) = value.tuples.last_mut() {
                    tuple.numbers += 1;
                }
                if let Token::Identifier(word) = token {
                    value.spline_word = match (*word, value.spline_word) {
                        ("loop", _) => SplineWord::Loop,
                        ("pre", _) => SplineWord::Pre,
                        ("post", _) => SplineWord::Post,
                        (_, SplineWord::Post) => SplineWord::PostMode,
                        _ => SplineWord::Other,
                    };
                }
                complete = value.depth == 0 && !value.braced;
            }
            Token::NamespacedIdentifier(word) => {
                value.spline_word = if *word == "loop:" {
                    SplineWord::Loop
                } else {
                    SplineWord::Other
                };
            }
            Token::String(text) if !value.spline => {
                let message = format!(
                    "{} is {}, text where a {} belongs: write the number without quotes",
                    value.name,
                    crate::preset::echoed(&format!("{text:?}")),
                    value.type_name
                );
                return self.refuse(message);
            }
            _ => {}
        }
        if complete {
            self.value = None;
        }
        Ok(())
    }

    /// Opens and closes the frames of brackets.
    fn bracket_token(&mut self, token: &Token) {
        let previous = self.previous;
        match token {
            Token::Punctuation('(') => {
                let frame = if previous == Previous::ValuePosition {
                    Frame::Other
                } else {
                    Frame::Metadata {
                        layer: previous == Previous::Magic && self.stack.is_empty(),
                        keys: HashSet::new(),
                        candidate: None,
                        list_edit: false,
                    }
                };
                self.stack.push(frame);
            }
            Token::Punctuation('[') => self.stack.push(Frame::Other),
            Token::Punctuation('{') => {
                let frame = if std::mem::take(&mut self.variants_next) {
                    Frame::VariantSelections
                } else {
                    Frame::Other
                };
                self.stack.push(frame);
            }
            Token::Punctuation(')' | ']' | '}') => {
                self.stack.pop();
            }
            _ => {}
        }
    }

    /// Brackets, metadata keys and variant selections.
    fn frame_token(&mut self, token: &Token) -> Result<(), TextLayerProblem> {
        let previous = self.previous;
        self.bracket_token(token);
        if !matches!(token, Token::Punctuation('=' | '{')) {
            self.variants_next = false;
        }
        let line = self.line;
        match self.stack.last_mut() {
            Some(Frame::Metadata {
                layer,
                keys,
                candidate,
                list_edit,
            }) => match token {
                Token::Add | Token::Append | Token::Prepend | Token::Delete | Token::Reorder => {
                    *list_edit = true;
                    *candidate = None;
                }
                Token::Punctuation('=') => {
                    if let Some((key, edited)) = candidate.take() {
                        if !edited && !keys.insert(key.clone()) {
                            let block = if *layer {
                                "the layer's metadata"
                            } else {
                                "one metadata block"
                            };
                            return Err(TextLayerProblem {
                                line,
                                message: format!("{key} is given twice in {block}"),
                            });
                        }
                        if *layer && NUMERIC_LAYER_METADATA.contains(&key.as_str()) {
                            self.value = Some(Value {
                                name: key.clone(),
                                type_name: "double".into(),
                                arity: 1,
                                braced: false,
                                spline: false,
                                depth: 0,
                                tuples: Vec::new(),
                                spline_word: SplineWord::Other,
                            });
                        }
                        self.variants_next = key == "variants";
                    }
                    *list_edit = false;
                }
                Token::Punctuation(_)
                | Token::String(_)
                | Token::Number(_)
                | Token::PathRef(_)
                | Token::AssetRef(_)
                | Token::Magic(_) => *candidate = None,
                // The word before `=` is the key (a word inside a nested
                // bracket is that bracket's frame's).
                other => *candidate = word_of(other).map(|word| (word, *list_edit)),
            },
            Some(Frame::VariantSelections) => {
                if let Token::Identifier(type_name) = token {
                    if previous != Previous::ValuePosition
                        && is_type_name(type_name)
                        && *type_name != "string"
                    {
                        return Err(TextLayerProblem {
                            line,
                            message: format!(
                                "a variant selection is typed {type_name}: a selection is a string (string set = \"variant\")"
                            ),
                        });
                    }
                }
            }
            _ => {}
        }
        Ok(())
    }
}

/// Whether `name` can name a prim: not empty, no leading digit, and of
/// ASCII only letters, digits and `_` (USD's UTF-8 identifiers keep their
/// other characters). openusd 0.6 overflows its stack on a prim named
/// `characte}_0`.
fn is_prim_name(name: &str) -> bool {
    !name.is_empty()
        && !name.starts_with(|c: char| c.is_ascii_digit())
        && name
            .chars()
            .all(|c| !c.is_ascii() || c.is_ascii_alphanumeric() || c == '_')
}

/// The text of a word-like token (an identifier or a keyword).
fn word_of(token: &Token) -> Option<String> {
    match token {
        Token::Identifier(word) | Token::NamespacedIdentifier(word) => Some(word.to_string()),
        keyword => keyword.keyword_lexeme().map(str::to_string),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn layer(body: &str) -> String {
        format!("#usda 1.0\n(\n    upAxis = \"Z\"\n    metersPerUnit = 0.01\n)\n\ndef BasisCurves \"c\"\n{{\n{body}\n}}\n")
    }

    #[test]
    fn type_arities() {
        for (name, arity) in [
            ("float", 1),
            ("int64", 1),
            ("point3f", 3),
            ("texCoord2d", 2),
            ("color4h", 4),
            ("quatf", 4),
            ("matrix3d", 3),
            ("double2", 2),
        ] {
            assert_eq!(numeric_arity(name), Some(arity), "{name}");
        }
        for name in [
            "string",
            "bool",
            "point3",
            "float5",
            "floatx",
            "BasisCurves",
            "int3f",
        ] {
            assert_eq!(numeric_arity(name), None, "{name}");
        }
    }

    #[test]
    fn well_formed_layers_pass() {
        let good = [
            layer("    int[] curveVertexCounts = [2]\n    point3f[] points = [(0, 0, 0), (0, -1e0, -.5)] (interpolation = \"vertex\")\n    float[] widths = [1, 2]"),
            layer("    point3f[] points.timeSamples = {\n        0: [(0, 0, 0)],\n        1: None,\n    }\n    matrix4d xformOp:transform = ( (1, 0, 0, 0), (0, 1, 0, 0), (0, 0, 1, 0), (0, 0, 0, 1) )"),
            layer("    double a.spline = {\n        pre: sloped (1.5),\n        loop: (1, 2, 3, 4, 5),\n        1: 5; pre (0, 0); post curve (1, 2),\n    }\n    quatf q = (1, 0, 0, -inf)"),
            "#usda 1.0\n(\n    prepend subLayers = [@a.usda@ (offset = 1; scale = 2)]\n)\ndef \"x\" (\n    prepend references = @a.usda@\n    append references = @b.usda@\n    variants = { string shape = \"long\" }\n    customData = { float3 tint = (1, 1, 1) double2 uv = (0, 1) }\n)\n{\n    texCoord2f[] st = [(0, 1)]\n    token t = \"float\"\n    color3f c = (1, 0.5, 0.25)\n}\n".to_string(),
        ];
        for text in good {
            assert_eq!(check_text_layer(&text), Ok(()), "{text}");
        }
    }

    #[test]
    fn what_openusd_misses_is_refused_naming_the_line() {
        let cases = [
            (
                layer("    point3f[] points = [(0, 0, 0), (0, -1)]"),
                "line 9: a point3f of points is (0, -1), 2 numbers: it takes 3",
            ),
            (
                layer("    point3f[] points.timeSamples = { 0: [(0, 0)] }"),
                "line 9: a point3f of points is (0, 0), 2 numbers: it takes 3",
            ),
            (
                layer("    matrix4d xformOp:transform = ( (1, 0, 0), (0, 1, 0, 0), (0, 0, 1, 0), (0, 0, 0, 1) )"),
                "line 9: a matrix4d of xformOp:transform is (1, 0, 0), 3 numbers: it takes 4",
            ),
            (
                layer("    double a.spline = { loop: (1, 2) }"),
                "line 9: a tuple of a's spline is (1, 2), 2 numbers: it takes 5",
            ),
            (
                layer("    float[] widths = [1, \"2\"]"),
                "line 9: widths is \"2\", text where a float belongs: write the number without quotes",
            ),
            (
                "#usda 1.0\n(\n    metersPerUnit = \"1\"\n)\n".to_string(),
                "line 3: metersPerUnit is \"1\", text where a double belongs: write the number without quotes",
            ),
            (
                "#usda 1.0\n(\n    upAxis = \"Z\"\n    upAxis = \"Y\"\n)\n".to_string(),
                "line 4: upAxis is given twice in the layer's metadata",
            ),
            (
                layer("    float[] widths = [1] (\n        interpolation = \"vertex\"\n        interpolation = \"constant\"\n    )"),
                "line 11: interpolation is given twice in one metadata block",
            ),
            (
                "#usda 1.0\ndef \"x\"\n{\n}\n#usda 1.0\ndef \"y\"\n{\n}\n".to_string(),
                "line 5: a second header (#usda 1.0): a layer has one, on its first line",
            ),
            (
                "#usda 1.0\ndef \"x\" (\n    variants = { int shape = 1 }\n)\n{\n}\n".to_string(),
                "line 3: a variant selection is typed int: a selection is a string (string set = \"variant\")",
            ),
        ];
        for (text, expected) in cases {
            assert_eq!(
                check_text_layer(&text).map_err(|e| e.to_string()),
                Err(expected.to_string()),
                "{text}"
            );
        }
    }
}
