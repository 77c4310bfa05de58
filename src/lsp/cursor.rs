//! What the cursor is on or after, from the outline's tokens: the word under it, and the
//! call whose argument list it is in (which argument, by position or by name).

use crate::lang::parse::scan::{Tok, Token};

/// The index of the token under `offset` (a cursor just after a word is on it). Names win
/// over punctuation they touch: in `ramp(|` the cursor is after `(`, in `lit|)` on `lit`.
pub fn token_at(code: &[Token], offset: usize) -> Option<usize> {
    let n = code.partition_point(|t| t.start <= offset);
    let touching = |i: usize| code[i].start <= offset && offset <= code[i].end;
    let word = |i: usize| matches!(code[i].kind, Tok::Ident | Tok::Keyword | Tok::Str);
    let candidates = [n.checked_sub(1), n.checked_sub(2)];
    let mut found = None;
    for i in candidates.into_iter().flatten() {
        if touching(i) {
            if word(i) {
                return Some(i);
            }
            found.get_or_insert(i);
        }
    }
    found
}

/// The call argument list the cursor is in.
#[derive(Clone, Debug, PartialEq)]
pub struct CallSite {
    /// The token of the called name (`ramp` in `ramp(lit, |`).
    pub callee: usize,
    /// The name of the call this call is an argument of (`layeredTexture` for `layer(|`).
    pub outer: Option<usize>,
    /// A shader's parameter list (`shader toon(|`), not a call.
    pub header: bool,
    /// The cursor starts an argument: only blanks (or the name being typed) since `(`/`,`.
    pub at_start: bool,
    /// The port named by the argument the cursor is in (`interpolation` in
    /// `ramp(t, interpolation: |`).
    pub named: Option<String>,
    /// The cursor is right after that argument's `:`.
    pub value_start: bool,
    /// How many positional arguments come before the cursor's.
    pub positional: usize,
    /// The ports already given by name.
    pub given: Vec<String>,
}

/// The tokens before the cursor: those that end at or before it, without the word being
/// typed (a name the cursor is inside or at the end of).
fn before(code: &[Token], text: &str, offset: usize) -> Option<usize> {
    let n = code.partition_point(|t| t.start < offset);
    match n.checked_sub(1).map(|i| &code[i]) {
        Some(t) if t.end >= offset && matches!(t.kind, Tok::Ident | Tok::Keyword) => Some(n - 1),
        // Inside a string or a number: no argument starts here.
        Some(t) if t.end > offset && t.kind != Tok::Punct => None,
        Some(t) if t.end > offset && !t.is(text, "(") && !t.is(text, ",") => None,
        _ => Some(n),
    }
}

/// The unclosed `(` before token `upto`, within the statement.
fn open_paren(code: &[Token], text: &str, upto: usize) -> Option<usize> {
    let mut depth = 0usize;
    for j in (0..upto).rev() {
        let t = &code[j];
        if t.kind == Tok::Keyword
            && matches!(
                t.text(text),
                "let" | "out" | "shader" | "import" | "test" | "given" | "expect"
            )
        {
            return None;
        }
        if t.kind != Tok::Punct {
            continue;
        }
        match t.text(text) {
            ")" | "}" => depth += 1,
            "(" if depth == 0 => return Some(j),
            "{" if depth == 0 => return None,
            "(" | "{" => depth -= 1,
            _ => {}
        }
    }
    None
}

/// The call whose argument list holds `offset`, if any.
pub fn call_at(code: &[Token], text: &str, offset: usize) -> Option<CallSite> {
    let upto = before(code, text, offset)?;
    let p = open_paren(code, text, upto)?;
    let callee = p.checked_sub(1).filter(|&c| code[c].kind == Tok::Ident)?;
    let header = callee >= 1 && code[callee - 1].is(text, "shader");
    let outer = open_paren(code, text, callee)
        .and_then(|q| q.checked_sub(1))
        .filter(|&c| code[c].kind == Tok::Ident);
    let segs = crate::lsp::outline::split_commas(&code[p + 1..upto], text);
    let named_of = |seg: &[Token]| match seg {
        [n, colon, ..] if n.kind == Tok::Ident && colon.is(text, ":") => {
            Some(n.text(text).to_string())
        }
        _ => None,
    };
    let (current, done) = segs.split_last()?;
    let given: Vec<String> = done.iter().filter_map(|s| named_of(s)).collect();
    let positional = done.iter().filter(|s| named_of(s).is_none()).count();
    Some(CallSite {
        callee,
        outer,
        header,
        at_start: current.is_empty(),
        named: named_of(current),
        value_start: named_of(current).is_some() && current.len() == 2,
        positional,
        given,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lsp::outline::Outline;

    fn site(text_with_cursor: &str) -> Option<(String, CallSite)> {
        let offset = text_with_cursor.find('|').unwrap();
        let text = text_with_cursor.replacen('|', "", 1);
        let o = Outline::new(&text);
        call_at(&o.code, &text, offset).map(|s| (o.code[s.callee].text(&text).to_string(), s))
    }

    #[test]
    fn finds_the_call_and_the_argument() {
        let (name, s) = site("shader a() {\n  let x = ramp(|").unwrap();
        assert_eq!(name, "ramp");
        assert!(s.at_start && s.named.is_none() && s.positional == 0 && !s.header);
        let (_, s) = site("shader a() {\n  let x = ramp(lit, interp|").unwrap();
        assert!(s.at_start);
        assert_eq!(s.positional, 1);
        let (_, s) = site("shader a() {\n  let x = ramp(t: lit, interpolation: |)").unwrap();
        assert_eq!(s.named.as_deref(), Some("interpolation"));
        assert!(s.value_start && !s.at_start);
        assert_eq!(s.given, ["t"]);
        let (name, s) = site("shader a() { let x = ramp(clamp(a, b), rgb(1, 0, 0),\n |").unwrap();
        assert_eq!(name, "ramp");
        assert_eq!(s.positional, 2);
        let (name, s) = site("let y = layered(layer(|").unwrap();
        assert_eq!(name, "layer");
        assert!(s.outer.is_some());
        let (name, s) = site("shader toon(float a, |").unwrap();
        assert_eq!(name, "toon");
        assert!(s.header);
    }

    #[test]
    fn no_call_outside_argument_lists() {
        assert_eq!(site("shader a() {\n  let x = |"), None);
        assert_eq!(site("shader a() {\n  let x = ramp(t) { 0: |"), None);
        assert_eq!(site("shader a() {\n  let x = f(a)\n  let y = |"), None);
        assert_eq!(site("shader a() {\n  let x = f(\"a|b\")"), None);
    }

    #[test]
    fn the_token_under_the_cursor() {
        let text = "ramp(lit)";
        let o = Outline::new(text);
        let at = |i| token_at(&o.code, i).map(|k| o.code[k].text(text));
        assert_eq!(at(0), Some("ramp"));
        assert_eq!(at(4), Some("ramp"));
        assert_eq!(at(5), Some("lit"));
        assert_eq!(at(8), Some("lit"));
        assert_eq!(at(9), Some(")"));
    }
}
