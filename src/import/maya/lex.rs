//! Maya ASCII as tokens: words (commands, flags, numbers, bare names), strings and the `;`
//! that ends a statement. Comments (`//`, `/* */`) and white space (line breaks included: a
//! MEL statement runs on until its `;`) are skipped; strings joined by `+` (how Maya writes a
//! long string over several lines, often inside parentheses) become one string.
//!
//! Tokens are read one at a time and borrow the text (a string is copied only when it has
//! escapes or joins), so reading a scene never holds more than the statement being parsed:
//! a scene of millions of tokens costs no more memory than its text.

use super::Error;
use std::borrow::Cow;

#[derive(Clone, Debug, PartialEq)]
pub enum Tok<'a> {
    Word(&'a str),
    Str(Cow<'a, str>),
    Semi,
}

/// A token and the byte range it came from.
#[derive(Clone, Debug, PartialEq)]
pub struct Token<'a> {
    pub tok: Tok<'a>,
    pub start: usize,
    pub end: usize,
}

impl Token<'_> {
    /// The word, the string's text, or `;`.
    pub fn text(&self) -> &str {
        match &self.tok {
            Tok::Word(w) => w,
            Tok::Str(s) => s,
            Tok::Semi => ";",
        }
    }
}

/// The tokens of a text, one at a time; an error (an unterminated string or comment) ends
/// the stream.
pub struct Lexer<'a> {
    text: &'a str,
    i: usize,
}

impl<'a> Lexer<'a> {
    pub fn new(text: &'a str) -> Lexer<'a> {
        Lexer { text, i: 0 }
    }

    /// The next token, `None` at the end of the text.
    pub fn next_token(&mut self) -> Result<Option<Token<'a>>, Error> {
        self.skip_space()?;
        let b = self.text.as_bytes();
        let Some(&c) = b.get(self.i) else {
            return Ok(None);
        };
        let start = self.i;
        match c {
            b';' => {
                self.i += 1;
                Ok(Some(Token {
                    tok: Tok::Semi,
                    start,
                    end: self.i,
                }))
            }
            b'"' => self.joined_string().map(Some),
            _ => {
                while self.i < b.len()
                    && !matches!(
                        b[self.i],
                        b' ' | b'\t' | b'\r' | b'\n' | b';' | b'"' | b'(' | b')'
                    )
                {
                    self.i += 1;
                }
                Ok(Some(Token {
                    tok: Tok::Word(&self.text[start..self.i]),
                    start,
                    end: self.i,
                }))
            }
        }
    }

    /// Skips white space, parentheses and comments.
    fn skip_space(&mut self) -> Result<(), Error> {
        let b = self.text.as_bytes();
        while let Some(&c) = b.get(self.i) {
            match c {
                b' ' | b'\t' | b'\r' | b'\n' | b'(' | b')' => self.i += 1,
                b'/' if b.get(self.i + 1) == Some(&b'/') => {
                    self.i += self.text[self.i..].find('\n').unwrap_or(b.len() - self.i);
                }
                b'/' if b.get(self.i + 1) == Some(&b'*') => {
                    let start = self.i;
                    match self.text[start + 2..].find("*/") {
                        Some(k) => self.i = start + 2 + k + 2,
                        None => {
                            return Err(Error::new(
                                start,
                                start + 2,
                                "a `/*` comment is never closed",
                            )
                            .hint("close it with `*/`; the file may be truncated"))
                        }
                    }
                }
                _ => break,
            }
        }
        Ok(())
    }

    /// The string at the quote under the cursor, with every string joined to it by `+`. A `+`
    /// after a string that is followed by something else is dropped, as MEL's concatenation
    /// of a string with nothing.
    fn joined_string(&mut self) -> Result<Token<'a>, Error> {
        let start = self.i;
        let (mut s, mut end) = string(self.text, start)?;
        self.i = end;
        loop {
            self.skip_space()?;
            if self.text.as_bytes().get(self.i) != Some(&b'+') {
                break;
            }
            self.i += 1;
            self.skip_space()?;
            if self.text.as_bytes().get(self.i) != Some(&b'"') {
                break;
            }
            let (more, e) = string(self.text, self.i)?;
            s.to_mut().push_str(&more);
            end = e;
            self.i = e;
        }
        Ok(Token {
            tok: Tok::Str(s),
            start,
            end,
        })
    }
}

impl<'a> Iterator for Lexer<'a> {
    type Item = Result<Token<'a>, Error>;

    fn next(&mut self) -> Option<Self::Item> {
        match self.next_token() {
            Ok(t) => t.map(Ok),
            Err(e) => {
                // Nothing follows an error.
                self.i = self.text.len();
                Some(Err(e))
            }
        }
    }
}

/// Every token of `text` (for tests and small texts; the parser reads a [`Lexer`]).
pub fn tokens(text: &str) -> Result<Vec<Token<'_>>, Error> {
    Lexer::new(text).collect()
}

/// The string starting at the quote at `start`: its text with escapes resolved (borrowed when
/// it has none) and the byte after the closing quote. A line break inside quotes is an error
/// (Maya escapes it), which catches an unbalanced quote on its own line instead of swallowing
/// the rest of the file.
fn string(text: &str, start: usize) -> Result<(Cow<'_, str>, usize), Error> {
    let unterminated = || {
        Error::new(start, start + 1, "this string is never closed")
            .hint("a `\"` is missing on this line; the file may be truncated")
    };
    let body = &text[start + 1..];
    let plain = body.find(['"', '\\', '\n']).ok_or_else(unterminated)?;
    match body.as_bytes()[plain] {
        b'"' => return Ok((Cow::Borrowed(&body[..plain]), start + 1 + plain + 1)),
        b'\n' => return Err(unterminated()),
        _ => {}
    }
    let mut s = String::from(&body[..plain]);
    let mut chars = body[plain..].char_indices();
    while let Some((k, c)) = chars.next() {
        match c {
            '"' => return Ok((Cow::Owned(s), start + 1 + plain + k + 1)),
            '\n' => return Err(unterminated()),
            '\\' => match chars.next() {
                Some((_, 'n')) => s.push('\n'),
                Some((_, 't')) => s.push('\t'),
                // A backslash before the line break continues the string on the next line.
                Some((_, '\n')) => {}
                Some((_, '\r')) => {
                    chars.next();
                }
                Some((_, other)) => s.push(other),
                None => return Err(unterminated()),
            },
            _ => s.push(c),
        }
    }
    Err(unterminated())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn words(text: &str) -> Vec<Tok<'_>> {
        tokens(text).unwrap().into_iter().map(|t| t.tok).collect()
    }

    #[test]
    fn statements_comments_and_joined_strings() {
        let s = |x: &'static str| Tok::Str(Cow::Borrowed(x));
        assert_eq!(
            words(
                "//Maya ASCII\nsetAttr \".b\" -type \"string\" (\n\"ab\" /* c */\n+ \"c\\\"d\");"
            ),
            vec![
                Tok::Word("setAttr"),
                s(".b"),
                Tok::Word("-type"),
                s("string"),
                s("abc\"d"),
                Tok::Semi
            ]
        );
        assert_eq!(
            words("a -0.5 1e-3;"),
            vec![
                Tok::Word("a"),
                Tok::Word("-0.5"),
                Tok::Word("1e-3"),
                Tok::Semi
            ]
        );
        // A `+` that joins nothing is dropped; a `+` not after a string is part of a word.
        assert_eq!(
            words("\"a\" + b +c;"),
            vec![s("a"), Tok::Word("b"), Tok::Word("+c"), Tok::Semi]
        );
    }

    #[test]
    fn strings_borrow_the_text_unless_escaped_or_joined() {
        let t = tokens("\"plain\" \"es\\tc\" \"a\" + \"b\"").unwrap();
        assert!(matches!(&t[0].tok, Tok::Str(Cow::Borrowed("plain"))));
        assert!(matches!(&t[1].tok, Tok::Str(Cow::Owned(s)) if s == "es\tc"));
        assert!(matches!(&t[2].tok, Tok::Str(Cow::Owned(s)) if s == "ab"));
        assert_eq!((t[2].start, t[2].end), (16, 25));
    }

    #[test]
    fn unbalanced_quotes_and_comments_are_errors() {
        let e = tokens("setAttr \".c\n 1;").unwrap_err();
        assert_eq!(
            (e.start, e.message.as_str()),
            (8, "this string is never closed")
        );
        assert!(tokens("a; /* b").is_err());
        assert!(tokens("\"a\" + /* b").is_err());
    }
}
