//! A small tokenizer run before pest: it finds where items and statements start (so the parser
//! can recover after a mistake), catches the lexical mistakes that pest would only report as
//! "unexpected character" (unterminated strings and comments, bad colours and numbers), bounds
//! the bracket nesting so pest cannot overflow the stack, and gives error messages the extent of
//! the offending token.

use crate::lang::diag::Diagnostic;
use crate::lang::source::{FileId, Span};

/// Brackets nested deeper than this are rejected before pest sees the text.
pub const MAX_NESTING: usize = 256;

/// The keywords of the language (none of them can be a name).
pub const KEYWORDS: [&str; 10] = [
    "import", "shader", "let", "out", "test", "given", "expect", "within", "true", "false",
];

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tok {
    Ident,
    Keyword,
    Number,
    Str,
    Hex,
    /// Punctuation and operators (one or two characters).
    Punct,
    Newline,
    LineComment,
    DocComment,
    BlockComment,
    /// A character that starts no token.
    Other,
}

#[derive(Clone, Copy, Debug)]
pub struct Token {
    pub kind: Tok,
    pub start: usize,
    pub end: usize,
    /// The first token of its line (only blanks before it).
    pub line_head: bool,
    /// 0-based line of the token's start.
    pub line: usize,
}

impl Token {
    pub fn text<'t>(&self, text: &'t str) -> &'t str {
        &text[self.start..self.end]
    }

    pub fn is(&self, text: &str, s: &str) -> bool {
        self.text(text) == s
    }
}

/// The tokens of a file and the lexical mistakes found on the way.
pub struct Scan {
    pub tokens: Vec<Token>,
    /// Mistakes with the byte offset they start at.
    pub errors: Vec<Diagnostic>,
}

fn is_ident_start(c: u8) -> bool {
    c.is_ascii_alphabetic() || c == b'_'
}

fn is_ident_char(c: u8) -> bool {
    c.is_ascii_alphanumeric() || c == b'_'
}

const TWO_CHAR_OPS: [&[u8; 2]; 6] = [b"==", b"!=", b"<=", b">=", b"&&", b"||"];
const ONE_CHAR_PUNCT: &[u8] = b"(){},:;.=+-*/<>!";

/// Tokenizes `text` (spans in `file`). Never fails: mistakes become diagnostics and the token
/// stream continues after them.
pub fn scan(file: FileId, text: &str) -> Scan {
    let b = text.as_bytes();
    let mut tokens = Vec::new();
    let mut errors = Vec::new();
    let mut i = 0;
    let mut line = 0;
    let mut line_head = true;
    let span = |s: usize, e: usize| Span::new(file, s, e);
    while i < b.len() {
        let c = b[i];
        let start = i;
        let kind = match c {
            b' ' | b'\t' | b'\r' => {
                i += 1;
                continue;
            }
            b'\n' => {
                i += 1;
                Tok::Newline
            }
            b'/' if b.get(i + 1) == Some(&b'/') => {
                while i < b.len() && b[i] != b'\n' {
                    i += 1;
                }
                let doc = text[start..].starts_with("///") && !text[start..].starts_with("////");
                if doc {
                    Tok::DocComment
                } else {
                    Tok::LineComment
                }
            }
            b'/' if b.get(i + 1) == Some(&b'*') => {
                match text[i + 2..].find("*/") {
                    Some(k) => i += 2 + k + 2,
                    None => {
                        i = b.len();
                        errors.push(
                            Diagnostic::error("E0003", "unterminated block comment")
                                .at(span(start, start + 2), "this comment is never closed")
                                .hint("close it with `*/` (comments do not nest)"),
                        );
                    }
                }
                Tok::BlockComment
            }
            b'"' => {
                i += 1;
                let mut closed = false;
                while i < b.len() && b[i] != b'\n' {
                    match b[i] {
                        b'"' => {
                            i += 1;
                            closed = true;
                            break;
                        }
                        b'\\' => {
                            let esc = text[i + 1..].chars().next();
                            match esc {
                                Some('"' | '\\' | 'n' | 't') => i += 2,
                                Some('\n') | None => i += 1,
                                Some(e) => {
                                    let end = i + 1 + e.len_utf8();
                                    errors.push(
                                        Diagnostic::error(
                                            "E0009",
                                            format!(
                                                "unknown escape `{}` in a string",
                                                &text[i..end]
                                            ),
                                        )
                                        .at(span(i, end), "not an escape")
                                        .hint(r#"the escapes are \" \\ \n \t"#),
                                    );
                                    i = end;
                                }
                            }
                        }
                        _ => i += 1,
                    }
                }
                if !closed {
                    let end = if b[i.saturating_sub(1)] == b'\r' {
                        i - 1
                    } else {
                        i
                    };
                    errors.push(
                        Diagnostic::error("E0002", "unterminated string")
                            .at(
                                span(start, end.max(start + 1)),
                                "this string is never closed",
                            )
                            .hint(
                                r#"end it with `"` on the same line (write \n for a line break)"#,
                            ),
                    );
                }
                Tok::Str
            }
            b'#' => {
                i += 1;
                while i < b.len() && is_ident_char(b[i]) {
                    i += 1;
                }
                let digits = &text[start + 1..i];
                let ok = (digits.len() == 6 || digits.len() == 3)
                    && digits.bytes().all(|d| d.is_ascii_hexdigit());
                if !ok {
                    let label = match digits.bytes().position(|d| !d.is_ascii_hexdigit()) {
                        Some(k) => format!(
                            "`{}` is not a hex digit",
                            &digits[k..]
                                .chars()
                                .next()
                                .map_or(String::new(), String::from)
                        ),
                        None if digits.is_empty() => "no digits after `#`".to_string(),
                        None => format!("{} digits", digits.len()),
                    };
                    errors.push(
                        Diagnostic::error(
                            "E0006",
                            format!(
                                "`{}` is not a colour: write #rrggbb or #rgb",
                                &text[start..i]
                            ),
                        )
                        .at(span(start, i), label)
                        .hint("a colour is `#` and 6 (or 3) hex digits 0-9 a-f, e.g. #f4f1ea"),
                    );
                }
                Tok::Hex
            }
            b'0'..=b'9' => {
                i = number(file, text, i, &mut errors);
                Tok::Number
            }
            b'.' if b.get(i + 1).is_some_and(u8::is_ascii_digit) => {
                i = number(file, text, i, &mut errors);
                Tok::Number
            }
            c if is_ident_start(c) => {
                while i < b.len() && is_ident_char(b[i]) {
                    i += 1;
                }
                if KEYWORDS.contains(&&text[start..i]) {
                    Tok::Keyword
                } else {
                    Tok::Ident
                }
            }
            _ if i + 1 < b.len() && TWO_CHAR_OPS.iter().any(|op| op[..] == b[i..i + 2]) => {
                i += 2;
                Tok::Punct
            }
            _ if ONE_CHAR_PUNCT.contains(&c) => {
                i += 1;
                Tok::Punct
            }
            _ => {
                let ch = text[i..].chars().next().unwrap_or('\u{fffd}');
                i += ch.len_utf8();
                let hint = match ch {
                    '\'' => "strings are written in double quotes: \"...\"",
                    '[' | ']' => "vectors are calls: vec2(x, y), vec3(x, y, z)",
                    '\u{feff}' => "remove the byte order mark (save the file as UTF-8 without BOM)",
                    _ => "remove it",
                };
                errors.push(
                    Diagnostic::error(
                        "E0010",
                        format!("unexpected character `{}`", ch.escape_debug()),
                    )
                    .at(span(start, i), "not part of the language")
                    .hint(hint),
                );
                Tok::Other
            }
        };
        tokens.push(Token {
            kind,
            start,
            end: i,
            line_head,
            line,
        });
        if kind == Tok::Newline {
            line += 1;
            line_head = true;
        } else {
            line += text[start..i].matches('\n').count();
            line_head = false;
        }
    }
    Scan { tokens, errors }
}

/// Scans a number starting at `i` (a digit or `.digit`); returns the end. Reports `2.`, `1e`,
/// and values that do not fit.
fn number(file: FileId, text: &str, mut i: usize, errors: &mut Vec<Diagnostic>) -> usize {
    let b = text.as_bytes();
    let start = i;
    let digits = |i: &mut usize| {
        while *i < b.len() && b[*i].is_ascii_digit() {
            *i += 1;
        }
    };
    digits(&mut i);
    let mut float = false;
    if i < b.len() && b[i] == b'.' {
        float = true;
        if b.get(i + 1).is_some_and(u8::is_ascii_digit) {
            i += 1;
            digits(&mut i);
        } else {
            let whole = &text[start..i];
            errors.push(
                Diagnostic::error("E0007", "numbers cannot end in `.`")
                    .at(Span::new(file, start, i + 1), "add a digit after the point")
                    .hint(format!("write `{whole}.0` (or `{whole}`)")),
            );
            return i + 1;
        }
    }
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        let mut j = i + 1;
        if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
            j += 1;
        }
        if b.get(j).is_some_and(u8::is_ascii_digit) {
            float = true;
            i = j;
            digits(&mut i);
        } else if j > i + 1 || !b.get(j).is_some_and(|&c| is_ident_char(c)) {
            errors.push(
                Diagnostic::error("E0007", "the exponent of this number has no digits")
                    .at(Span::new(file, start, j), "digits expected after this")
                    .hint("write an exponent like `1e-3` or `2.5e4`"),
            );
            return j;
        }
    }
    let s = &text[start..i];
    let fits = if float {
        s.parse::<f64>().is_ok_and(f64::is_finite)
    } else {
        s.parse::<i64>().is_ok()
    };
    if !fits {
        let (what, hint) = if float {
            (
                "too large for a number",
                "numbers must stay below about 1.8e308".to_string(),
            )
        } else {
            (
                "too large for an integer",
                format!("integers must fit in 64 bits; write `{s}.0` for a float"),
            )
        };
        errors.push(
            Diagnostic::error("E0008", format!("`{s}` is {what}"))
                .at(Span::new(file, start, i), "out of range")
                .hint(hint),
        );
    }
    i
}

/// The first bracket in `tokens` that opens a level deeper than [`MAX_NESTING`] (counting from
/// the first token; unmatched closers do not count below zero).
pub fn too_deep(tokens: &[Token], text: &str) -> Option<Token> {
    let mut depth = 0usize;
    for t in tokens.iter().filter(|t| t.kind == Tok::Punct) {
        match t.text(text) {
            "(" | "{" => {
                depth += 1;
                if depth > MAX_NESTING {
                    return Some(*t);
                }
            }
            ")" | "}" => depth = depth.saturating_sub(1),
            _ => {}
        }
    }
    None
}

/// The innermost bracket still open at byte `pos` (scanning `tokens`, which start outside any
/// bracket), with the index of its token.
pub fn open_bracket(tokens: &[Token], text: &str, pos: usize) -> Option<usize> {
    let mut stack: Vec<usize> = Vec::new();
    for (k, t) in tokens.iter().enumerate() {
        if t.start >= pos {
            break;
        }
        if t.kind != Tok::Punct {
            continue;
        }
        match t.text(text) {
            "(" | "{" => stack.push(k),
            ")" | "}" => {
                stack.pop();
            }
            _ => {}
        }
    }
    stack.pop()
}

/// Index of the token at or after byte `pos`, skipping comments.
pub fn token_at(tokens: &[Token], pos: usize) -> Option<usize> {
    let k = tokens.partition_point(|t| t.end <= pos);
    (k..tokens.len()).find(|&k| {
        !matches!(
            tokens[k].kind,
            Tok::LineComment | Tok::DocComment | Tok::BlockComment
        )
    })
}
