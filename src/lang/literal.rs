//! String literals: the one decoder of their escapes.

/// A string literal's inside with its escapes decoded: `\n`, `\t`, and `\c` for any other
/// `c`. The grammar accepts no trailing backslash; text being typed may end in one, and it
/// is kept, so a half-typed path still shows what was typed.
pub fn unescape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let mut chars = s.chars();
    while let Some(c) = chars.next() {
        if c != '\\' {
            out.push(c);
            continue;
        }
        match chars.next() {
            Some('n') => out.push('\n'),
            Some('t') => out.push('\t'),
            Some(e) => out.push(e),
            None => out.push('\\'),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_decode_and_a_trailing_backslash_stays() {
        assert_eq!(unescape(r#"a\"b\\c\nd\te"#), "a\"b\\c\nd\te");
        assert_eq!(unescape(r"tones\"), r"tones\");
    }
}
