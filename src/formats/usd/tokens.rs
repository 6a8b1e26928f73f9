//! The `.usda` lexer: the layer's text as tokens with their line numbers
//! (comments dropped). Strings keep their escapes decoded; paths and asset
//! references (`<...>`, `@...@`) are one token without their text, which no
//! read attribute needs.

use super::super::groom::GroomError;

#[derive(Clone, Debug, PartialEq)]
pub(super) enum Token {
    Punct(char),
    Text(String),
    Word(String),
    Number(f64),
    /// `<...>` or `@...@`.
    Reference,
}

/// Splits the layer into tokens; comments are dropped.
pub(super) fn tokenize(text: &str) -> Result<Vec<(Token, usize)>, GroomError> {
    let mut lexer = Lexer {
        text,
        bytes: text.as_bytes(),
        i: 0,
        line: 1,
    };
    let mut tokens = Vec::new();
    while lexer.i < lexer.bytes.len() {
        if let Some(token) = lexer.token()? {
            tokens.push(token);
        }
    }
    Ok(tokens)
}

/// Where the lexer is: byte `i` of `text`, on `line`.
struct Lexer<'a> {
    text: &'a str,
    bytes: &'a [u8],
    i: usize,
    line: usize,
}

impl Lexer<'_> {
    /// The token at the cursor with the line it starts on, or `None` for
    /// whitespace and comments.
    fn token(&mut self) -> Result<Option<(Token, usize)>, GroomError> {
        let (c, line) = (self.bytes[self.i], self.line);
        let token = match c {
            b'\n' => {
                self.line += 1;
                self.i += 1;
                return Ok(None);
            }
            _ if c.is_ascii_whitespace() => {
                self.i += 1;
                return Ok(None);
            }
            b'#' => {
                while self.i < self.bytes.len() && self.bytes[self.i] != b'\n' {
                    self.i += 1;
                }
                return Ok(None);
            }
            b'(' | b')' | b'[' | b']' | b'{' | b'}' | b'=' | b',' | b':' | b';' => {
                self.i += 1;
                Token::Punct(c as char)
            }
            b'"' | b'\'' => self.string(c)?,
            b'<' | b'@' => self.reference(c)?,
            _ if c.is_ascii_digit() || c == b'-' || c == b'+' || c == b'.' => self.number()?,
            _ if c.is_ascii_alphabetic() || c == b'_' || c == b'!' => self.word(),
            _ => {
                return Err(format!(
                    "line {line}: unexpected character {:?}",
                    self.text[self.i..].chars().next().unwrap_or('?')
                )
                .into())
            }
        };
        Ok(Some((token, line)))
    }

    /// A string in `quote`s, single or triple (which may span lines).
    fn string(&mut self, quote: u8) -> Result<Token, GroomError> {
        let (bytes, text) = (self.bytes, self.text);
        let triple = bytes[self.i..].starts_with(&[quote, quote, quote]);
        let delimiter = if triple { 3 } else { 1 };
        let start_line = self.line;
        self.i += delimiter;
        let mut value = String::new();
        loop {
            let i = self.i;
            if i >= bytes.len() {
                return Err(format!("line {start_line}: a string is not closed").into());
            }
            if bytes[i] == quote && (!triple || bytes[i..].starts_with(&[quote, quote, quote])) {
                self.i += delimiter;
                return Ok(Token::Text(value));
            }
            if bytes[i] == b'\n' {
                if !triple {
                    return Err(format!("line {start_line}: a string is not closed").into());
                }
                self.line += 1;
            }
            if bytes[i] == b'\\' && i + 1 < bytes.len() {
                value.push(match bytes[i + 1] {
                    b'n' => '\n',
                    b't' => '\t',
                    other => other as char,
                });
                self.i += 2;
                continue;
            }
            // Copy one UTF-8 character.
            let width = utf8_width(bytes[i]);
            value.push_str(text.get(i..i + width).unwrap_or("\u{fffd}"));
            self.i += width;
        }
    }

    /// A path `<...>` or an asset `@...@` (`@@@...@@@`), on one line.
    fn reference(&mut self, open: u8) -> Result<Token, GroomError> {
        let (bytes, line) = (self.bytes, self.line);
        let close = if open == b'<' { b'>' } else { b'@' };
        let run = if open == b'@' && bytes[self.i..].starts_with(b"@@@") {
            3
        } else {
            1
        };
        self.i += run;
        while self.i < bytes.len()
            && !(bytes[self.i] == close && (run == 1 || bytes[self.i..].starts_with(b"@@@")))
        {
            if bytes[self.i] == b'\n' {
                return Err(format!("line {line}: a path or asset is not closed").into());
            }
            self.i += 1;
        }
        if self.i >= bytes.len() {
            return Err(format!("line {line}: a path or asset is not closed").into());
        }
        self.i += run;
        Ok(Token::Reference)
    }

    /// A number, with its sign and exponent.
    fn number(&mut self) -> Result<Token, GroomError> {
        let bytes = self.bytes;
        let start = self.i;
        self.i += 1;
        while self.i < bytes.len()
            && (bytes[self.i].is_ascii_alphanumeric()
                || bytes[self.i] == b'.'
                || ((bytes[self.i] == b'-' || bytes[self.i] == b'+')
                    && matches!(bytes[self.i - 1], b'e' | b'E')))
        {
            self.i += 1;
        }
        let word = &self.text[start..self.i];
        let value = word
            .parse::<f64>()
            .map_err(|_| format!("line {}: {word:?} is not a number", self.line))?;
        Ok(Token::Number(value))
    }

    /// A word: a keyword, a type or a namespaced name (`primvars:st`).
    fn word(&mut self) -> Token {
        let bytes = self.bytes;
        let start = self.i;
        while self.i < bytes.len()
            && (bytes[self.i].is_ascii_alphanumeric()
                || matches!(bytes[self.i], b'_' | b':' | b'.' | b'!'))
        {
            self.i += 1;
        }
        // A namespace ends in a name, not in ':' (a dictionary's "key: value").
        while self.text[start..self.i].ends_with(':') {
            self.i -= 1;
        }
        Token::Word(self.text[start..self.i].to_string())
    }
}

fn utf8_width(first: u8) -> usize {
    match first {
        0xF0..=0xFF => 4,
        0xE0..=0xEF => 3,
        0xC0..=0xDF => 2,
        _ => 1,
    }
}

/// A token as an error message names it.
pub(super) fn describe(token: &Token) -> String {
    match token {
        Token::Punct(c) => format!("{c:?}"),
        Token::Text(t) => format!("the string {t:?}"),
        Token::Word(w) => format!("{w:?}"),
        Token::Number(n) => format!("the number {n}"),
        Token::Reference => "a path".into(),
    }
}
