//! Text from files somebody else wrote (node names, paths, doc comments), made safe for where
//! it is shown: a terminal, or one line of generated source. A name is data: a line break in
//! it must not end a comment, an escape sequence must not drive the terminal, and a
//! bidirectional override must not make a line read other than it runs.

use std::borrow::Cow;

/// Names for an error message: each in single quotes, comma-separated, or `none`.
pub fn listing<'a>(names: impl Iterator<Item = &'a str>) -> String {
    let v: Vec<String> = names.map(|n| format!("'{n}'")).collect();
    if v.is_empty() {
        "none".into()
    } else {
        v.join(", ")
    }
}

/// Whether `c` changes how the text around it is shown rather than being shown itself:
/// control characters (C0, DEL, C1; line breaks among them), the Unicode line and paragraph
/// separators, and the bidirectional marks, embeddings, overrides and isolates.
pub fn is_unsafe(c: char) -> bool {
    c.is_control()
        || matches!(
            c,
            '\u{061c}' | '\u{200e}' | '\u{200f}' | '\u{2028}' | '\u{2029}' | '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}'
        )
}

/// `s` on one line, every [`is_unsafe`] character written as an escape (`\n`, `\r`, `\t`,
/// else `\u{202e}`), for a terminal message or a `//` comment. A backslash is kept as it
/// is (paths read better), so the result is for people, not to be parsed back.
pub fn escape_line(s: &str) -> Cow<'_, str> {
    if !s.chars().any(is_unsafe) {
        return Cow::Borrowed(s);
    }
    let mut out = String::with_capacity(s.len() + 8);
    for c in s.chars() {
        match c {
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            c if is_unsafe(c) => out.extend(c.escape_unicode()),
            c => out.push(c),
        }
    }
    Cow::Owned(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_breaks_escapes_and_bidi_overrides_are_written_out() {
        assert!(matches!(escape_line("plain C:\\x é"), Cow::Borrowed(_)));
        assert_eq!(
            escape_line("a`\nimport \"x\"\r\t\u{1b}[31m\u{202e}b\u{2066}\u{7f}\u{85}\u{2028}"),
            "a`\\nimport \"x\"\\r\\t\\u{1b}[31m\\u{202e}b\\u{2066}\\u{7f}\\u{85}\\u{2028}"
        );
    }
}
