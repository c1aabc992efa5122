//! Shared text scanning: lines ending in `\n`, `\r\n` or `\r`, whitespace tokens with
//! line numbers, and number parsing that reports where it failed.

use std::path::Path;

use crate::error::{snippet, Location, ReadError, ReadErrorKind};

/// Splits bytes into lines; accepts `\n`, `\r\n` and lone `\r` terminators (mixed too).
pub(crate) struct Lines<'a> {
    bytes: &'a [u8],
    pos: usize,
    line: usize,
}

impl<'a> Lines<'a> {
    pub(crate) fn new(bytes: &'a [u8]) -> Self {
        Self {
            bytes,
            pos: 0,
            line: 0,
        }
    }

    /// Byte offset of the next unread line.
    pub(crate) fn offset(&self) -> usize {
        self.pos
    }

    /// Number (1-based) of the line last returned; 0 before the first.
    pub(crate) fn line(&self) -> usize {
        self.line
    }

    /// Bytes not yet returned.
    pub(crate) fn remaining(&self) -> usize {
        self.bytes.len() - self.pos
    }

    /// The next line without its terminator.
    pub(crate) fn next_line(&mut self) -> Option<&'a [u8]> {
        if self.pos >= self.bytes.len() {
            return None;
        }
        let rest = &self.bytes[self.pos..];
        let end = rest
            .iter()
            .position(|&b| b == b'\n' || b == b'\r')
            .unwrap_or(rest.len());
        let line = &rest[..end];
        let mut advance = end;
        if end < rest.len() {
            advance += 1;
            if rest[end] == b'\r' && rest.get(end + 1) == Some(&b'\n') {
                advance += 1;
            }
        }
        self.pos += advance;
        self.line += 1;
        Some(line)
    }

    /// The next line as text; an error naming the line if it is not UTF-8.
    pub(crate) fn next_str(&mut self, path: &Path) -> Result<Option<&'a str>, ReadError> {
        match self.next_line() {
            None => Ok(None),
            Some(l) => std::str::from_utf8(l).map(Some).map_err(|_| {
                ReadError::new(path, Location::Line(self.line), ReadErrorKind::NotUtf8)
            }),
        }
    }
}

/// Whitespace-separated tokens across lines, with an optional comment character that hides
/// the rest of its line.
pub(crate) struct Tokens<'a> {
    lines: Lines<'a>,
    current: &'a str,
    comment: Option<char>,
    path: &'a Path,
}

impl<'a> Tokens<'a> {
    pub(crate) fn new(bytes: &'a [u8], path: &'a Path, comment: Option<char>) -> Self {
        Self::new_at(bytes, path, comment, 0)
    }

    /// Like [`Tokens::new`] for data that starts after `lines_before` lines of the file.
    pub(crate) fn new_at(
        bytes: &'a [u8],
        path: &'a Path,
        comment: Option<char>,
        lines_before: usize,
    ) -> Self {
        let mut lines = Lines::new(bytes);
        lines.line = lines_before;
        Self {
            lines,
            current: "",
            comment,
            path,
        }
    }

    /// Line of the last token returned (1-based).
    pub(crate) fn line(&self) -> usize {
        self.lines.line().max(1)
    }

    pub(crate) fn loc(&self) -> Location {
        Location::Line(self.line())
    }

    /// Bytes left after the current line.
    pub(crate) fn remaining(&self) -> usize {
        self.lines.remaining() + self.current.len()
    }

    /// The next token, or `None` at the end of the data.
    pub(crate) fn next(&mut self) -> Result<Option<&'a str>, ReadError> {
        loop {
            let t = self
                .current
                .trim_start_matches(|c: char| c.is_ascii_whitespace());
            if !t.is_empty() {
                let end = t.find(|c: char| c.is_ascii_whitespace()).unwrap_or(t.len());
                let (tok, rest) = t.split_at(end);
                self.current = rest;
                return Ok(Some(tok));
            }
            match self.lines.next_str(self.path)? {
                None => {
                    self.current = "";
                    return Ok(None);
                }
                Some(l) => {
                    self.current = match self.comment {
                        Some(c) => l.split(c).next().unwrap_or(""),
                        None => l,
                    };
                }
            }
        }
    }

    /// The next token; `UnexpectedEof` naming `expected` at the end of the data.
    pub(crate) fn expect_any(&mut self, expected: &str) -> Result<&'a str, ReadError> {
        match self.next()? {
            Some(t) => Ok(t),
            None => Err(self.err(ReadErrorKind::UnexpectedEof {
                expected: expected.to_string(),
            })),
        }
    }

    /// The next token, which must equal `word` (ASCII case-insensitive).
    pub(crate) fn expect_word(&mut self, word: &str) -> Result<(), ReadError> {
        let t = self.expect_any(&format!("'{word}'"))?;
        if t.eq_ignore_ascii_case(word) {
            Ok(())
        } else {
            Err(self.err(ReadErrorKind::Syntax {
                found: snippet(t),
                expected: format!("'{word}'"),
            }))
        }
    }

    /// The rest of the current line (after the last token), consuming it.
    pub(crate) fn rest_of_line(&mut self) -> &'a str {
        let r = self.current.trim();
        self.current = "";
        r
    }

    pub(crate) fn err(&self, kind: ReadErrorKind) -> ReadError {
        ReadError::new(self.path, self.loc(), kind)
    }
}

/// Parses a float token; `BadNumber` otherwise. NaN/inf parse and are checked by the caller.
pub(crate) fn parse_f64(tok: &str, expected: &str) -> Result<f64, ReadErrorKind> {
    tok.parse::<f64>().map_err(|_| ReadErrorKind::BadNumber {
        token: snippet(tok),
        expected: expected.to_string(),
    })
}

/// Parses a float token as f32 (STL's number type) and widens it.
pub(crate) fn parse_f32(tok: &str, expected: &str) -> Result<f64, ReadErrorKind> {
    tok.parse::<f32>()
        .map(f64::from)
        .map_err(|_| ReadErrorKind::BadNumber {
            token: snippet(tok),
            expected: expected.to_string(),
        })
}

/// Parses an integer token; `BadNumber` otherwise.
pub(crate) fn parse_i64(tok: &str, expected: &str) -> Result<i64, ReadErrorKind> {
    tok.parse::<i64>().map_err(|_| ReadErrorKind::BadNumber {
        token: snippet(tok),
        expected: expected.to_string(),
    })
}

/// Parses a non-negative count token.
pub(crate) fn parse_count(tok: &str, expected: &str) -> Result<u64, ReadErrorKind> {
    tok.parse::<u64>().map_err(|_| ReadErrorKind::BadNumber {
        token: snippet(tok),
        expected: expected.to_string(),
    })
}

/// Checks a 0-based index against the vertex count (`shown` is the index as written).
pub(crate) fn check_index(
    index: i64,
    shown: i64,
    count: usize,
    valid: impl FnOnce() -> String,
) -> Result<u32, ReadErrorKind> {
    if index >= 0 && (index as u64) < count as u64 {
        Ok(index as u32)
    } else {
        Err(ReadErrorKind::IndexOutOfRange {
            index: shown,
            count,
            valid: valid(),
        })
    }
}

/// Appends the fan triangulation of a polygon whose corners arrive one by one.
pub(crate) struct Fan {
    first: u32,
    prev: u32,
    n: u64,
}

impl Fan {
    pub(crate) fn new() -> Self {
        Self {
            first: 0,
            prev: 0,
            n: 0,
        }
    }

    pub(crate) fn push(&mut self, v: u32, faces: &mut Vec<[u32; 3]>) {
        match self.n {
            0 => self.first = v,
            1 => {}
            _ => faces.push([self.first, self.prev, v]),
        }
        self.prev = v;
        self.n += 1;
    }

    /// Number of corners pushed.
    pub(crate) fn corners(&self) -> u64 {
        self.n
    }
}
