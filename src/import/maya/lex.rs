//! Maya ASCII as tokens: words (commands, flags, numbers, bare names), strings and the `;`
//! that ends a statement. Comments (`//`, `/* */`) and white space (line breaks included: a
//! MEL statement runs on until its `;`) are skipped; strings joined by `+` (how Maya writes a
//! long string over several lines, often inside parentheses) become one string.

use super::Error;

#[derive(Clone, Debug, PartialEq)]
pub enum Tok {
    Word(String),
    Str(String),
    Semi,
}

/// A token and the byte range it came from.
#[derive(Clone, Debug, PartialEq)]
pub struct Token {
    pub tok: Tok,
    pub start: usize,
    pub end: usize,
}

/// The tokens of `text`, or the first thing that is not Maya ASCII (an unterminated string or
/// comment, a stray character).
pub fn tokens(text: &str) -> Result<Vec<Token>, Error> {
    let b = text.as_bytes();
    let mut out: Vec<Token> = Vec::new();
    let mut i = 0;
    // Set after a `+` that follows a string: the next string joins it.
    let mut join = false;
    while i < b.len() {
        let c = b[i];
        match c {
            b' ' | b'\t' | b'\r' | b'\n' | b'(' | b')' => i += 1,
            b'/' if b.get(i + 1) == Some(&b'/') => {
                while i < b.len() && b[i] != b'\n' {
                    i += 1;
                }
            }
            b'/' if b.get(i + 1) == Some(&b'*') => {
                let start = i;
                i = match text[i + 2..].find("*/") {
                    Some(k) => i + 2 + k + 2,
                    None => {
                        return Err(
                            Error::new(start, start + 2, "a `/*` comment is never closed")
                                .hint("close it with `*/`; the file may be truncated"),
                        )
                    }
                }
            }
            b';' => {
                out.push(Token {
                    tok: Tok::Semi,
                    start: i,
                    end: i + 1,
                });
                join = false;
                i += 1;
            }
            b'+' if matches!(
                out.last(),
                Some(Token {
                    tok: Tok::Str(_),
                    ..
                })
            ) =>
            {
                join = true;
                i += 1;
            }
            b'"' => {
                let (s, end) = string(text, i)?;
                match out.last_mut() {
                    Some(Token {
                        tok: Tok::Str(prev),
                        end: e,
                        ..
                    }) if join => {
                        prev.push_str(&s);
                        *e = end;
                    }
                    _ => out.push(Token {
                        tok: Tok::Str(s),
                        start: i,
                        end,
                    }),
                }
                join = false;
                i = end;
            }
            _ => {
                let start = i;
                while i < b.len()
                    && !matches!(
                        b[i],
                        b' ' | b'\t' | b'\r' | b'\n' | b';' | b'"' | b'(' | b')'
                    )
                {
                    i += 1;
                }
                out.push(Token {
                    tok: Tok::Word(text[start..i].to_string()),
                    start,
                    end: i,
                });
                join = false;
            }
        }
    }
    Ok(out)
}

/// The string starting at the quote at `start`: its text with escapes resolved and the byte
/// after the closing quote. A line break inside quotes is an error (Maya escapes it), which
/// catches an unbalanced quote on its own line instead of swallowing the rest of the file.
fn string(text: &str, start: usize) -> Result<(String, usize), Error> {
    let mut s = String::new();
    let mut chars = text[start + 1..].char_indices();
    let unterminated = || {
        Error::new(start, start + 1, "this string is never closed")
            .hint("a `\"` is missing on this line; the file may be truncated")
    };
    while let Some((k, c)) = chars.next() {
        match c {
            '"' => return Ok((s, start + 1 + k + 1)),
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

    fn words(text: &str) -> Vec<Tok> {
        tokens(text).unwrap().into_iter().map(|t| t.tok).collect()
    }

    #[test]
    fn statements_comments_and_joined_strings() {
        let w = |s: &str| Tok::Word(s.into());
        assert_eq!(
            words(
                "//Maya ASCII\nsetAttr \".b\" -type \"string\" (\n\"ab\" /* c */\n+ \"c\\\"d\");"
            ),
            vec![
                w("setAttr"),
                Tok::Str(".b".into()),
                w("-type"),
                Tok::Str("string".into()),
                Tok::Str("abc\"d".into()),
                Tok::Semi
            ]
        );
        assert_eq!(
            words("a -0.5 1e-3;"),
            vec![w("a"), w("-0.5"), w("1e-3"), Tok::Semi]
        );
    }

    #[test]
    fn unbalanced_quotes_and_comments_are_errors() {
        let e = tokens("setAttr \".c\n 1;").unwrap_err();
        assert_eq!(
            (e.start, e.message.as_str()),
            (8, "this string is never closed")
        );
        assert!(tokens("a; /* b").is_err());
    }
}
