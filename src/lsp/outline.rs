//! The lexical outline of a `.shade` text: its imports, shaders (parameters, `let` and `out`
//! bindings) and tests, found from the project's own tokenizer.
//!
//! The parser leaves an item with a mistake out of its syntax tree, and the shader being
//! edited usually has one; completion, definitions and symbols still need its names, so they
//! come from the tokens, which every text has. Items are cut where the parser cuts them (a
//! line starting with `import`, `shader` or `test`).

use crate::lang::parse::scan::{scan, Tok, Token};
use crate::lang::{inside_quotes, unescape, FileId};
use std::ops::Range;

/// A name and the bytes it was written at.
#[derive(Clone, Debug, PartialEq)]
pub struct Name {
    pub text: String,
    pub range: Range<usize>,
}

/// `float scale = 3.0` in a shader's parameter list.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    pub ty: Name,
    pub name: Name,
    /// The declaration as written.
    pub text: String,
}

/// `let NAME = ...` or `out TYPE NAME = ...`.
#[derive(Clone, Debug, PartialEq)]
pub struct Binding {
    pub name: Name,
    /// The type of an `out`; `None` for a `let`.
    pub out: Option<Name>,
    /// The statement's first line as written.
    pub text: String,
}

#[derive(Clone, Debug, PartialEq)]
pub struct ShaderItem {
    pub name: Option<Name>,
    /// From `shader` to its closing `}` (to the next item while it has none).
    pub range: Range<usize>,
    /// The `///` lines directly above, without the slashes.
    pub doc: Vec<String>,
    pub params: Vec<Param>,
    pub bindings: Vec<Binding>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct ImportItem {
    /// The imported path, escapes decoded.
    pub path: String,
    /// The string literal, quotes included.
    pub literal: Range<usize>,
    pub range: Range<usize>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct TestItem {
    pub name: Option<Name>,
    /// From `test` to its closing `}` (to the next item while it has none).
    pub range: Range<usize>,
}

#[derive(Clone, Debug, Default)]
pub struct Outline {
    /// Every token but comments and line breaks, in order.
    pub code: Vec<Token>,
    pub imports: Vec<ImportItem>,
    pub shaders: Vec<ShaderItem>,
    pub tests: Vec<TestItem>,
}

impl Outline {
    pub fn new(text: &str) -> Outline {
        let raw = scan(FileId(0), text).tokens;
        let code: Vec<Token> = raw
            .iter()
            .filter(|t| {
                !matches!(
                    t.kind,
                    Tok::Newline | Tok::LineComment | Tok::DocComment | Tok::BlockComment
                )
            })
            .copied()
            .collect();
        let mut out = Outline::default();
        let heads: Vec<usize> = (0..code.len())
            .filter(|&i| item_keyword(&code[i], text).is_some())
            .collect();
        for (n, &h) in heads.iter().enumerate() {
            let end = heads.get(n + 1).copied().unwrap_or(code.len());
            let toks = &code[h..end];
            // An item still open (no closing `}` yet, as while typing) runs to the next one.
            let last = toks[toks.len() - 1];
            let next = code.get(end).map_or(text.len(), |t| t.start);
            let closed = last.is(text, "}") || item_keyword(&toks[0], text) == Some("import");
            let until = if closed { last.end } else { next };
            let range = toks[0].start..until;
            match item_keyword(&toks[0], text) {
                Some("import") => {
                    if let Some(s) = toks.get(1).filter(|t| t.kind == Tok::Str) {
                        out.imports.push(ImportItem {
                            path: unescape(inside_quotes(s.text(text))),
                            literal: s.start..s.end,
                            range,
                        });
                    }
                }
                Some("test") => out.tests.push(TestItem {
                    name: toks.get(1).filter(|t| t.kind == Tok::Str).map(|t| Name {
                        text: unescape(inside_quotes(t.text(text))),
                        range: t.start..t.end,
                    }),
                    range,
                }),
                _ => out.shaders.push(shader(toks, text, &raw, range)),
            }
        }
        out.code = code;
        out
    }

    /// The shader whose text holds `offset`.
    pub fn shader_at(&self, offset: usize) -> Option<&ShaderItem> {
        self.shaders
            .iter()
            .find(|s| s.range.start <= offset && offset <= s.range.end)
    }

    /// Whether `offset` is inside any item (else it is at the top level, between items).
    pub fn in_item(&self, offset: usize) -> bool {
        let inside = |r: &Range<usize>| r.start < offset && offset <= r.end;
        self.shaders.iter().any(|s| inside(&s.range))
            || self.tests.iter().any(|t| inside(&t.range))
            || self.imports.iter().any(|i| inside(&i.range))
    }

    /// The shader of this text called `name`.
    pub fn shader(&self, name: &str) -> Option<&ShaderItem> {
        self.shaders
            .iter()
            .find(|s| s.name.as_ref().is_some_and(|n| n.text == name))
    }
}

/// `import`, `shader` or `test` starting a line: an item starts there.
fn item_keyword<'t>(t: &Token, text: &'t str) -> Option<&'t str> {
    let word = t.text(text);
    (t.line_head && t.kind == Tok::Keyword && matches!(word, "import" | "shader" | "test"))
        .then_some(word)
}

fn name(t: &Token, text: &str) -> Name {
    Name {
        text: t.text(text).to_string(),
        range: t.start..t.end,
    }
}

fn shader(toks: &[Token], text: &str, raw: &[Token], range: Range<usize>) -> ShaderItem {
    let ident = |i: usize| toks.get(i).filter(|t| t.kind == Tok::Ident);
    let mut item = ShaderItem {
        name: ident(1).map(|t| name(t, text)),
        range,
        doc: doc_above(&toks[0], text, raw),
        params: Vec::new(),
        bindings: Vec::new(),
    };
    let mut i = 2;
    if toks.get(i).is_some_and(|t| t.is(text, "(")) {
        let close = matching(toks, text, i).unwrap_or(toks.len());
        for seg in split_commas(&toks[i + 1..close], text) {
            if let [ty, n, ..] = seg {
                if ty.kind == Tok::Ident && n.kind == Tok::Ident {
                    let last = seg[seg.len() - 1];
                    item.params.push(Param {
                        ty: name(ty, text),
                        name: name(n, text),
                        text: text[ty.start..last.end].to_string(),
                    });
                }
            }
        }
        i = close;
    }
    for (j, t) in toks.iter().enumerate().skip(i) {
        if t.kind != Tok::Keyword {
            continue;
        }
        let (n, out) = match t.text(text) {
            "let" => (ident(j + 1), None),
            "out" => match (ident(j + 1), ident(j + 2)) {
                (Some(ty), Some(n)) => (Some(n), Some(name(ty, text))),
                _ => (None, None),
            },
            _ => continue,
        };
        if let Some(n) = n {
            item.bindings.push(Binding {
                name: name(n, text),
                out,
                text: first_line(text, t.start),
            });
        }
    }
    item
}

/// The `///` lines on the lines directly above `head`.
fn doc_above(head: &Token, text: &str, raw: &[Token]) -> Vec<String> {
    let Some(k) = raw.iter().position(|t| t.start == head.start) else {
        return Vec::new();
    };
    let mut lines = Vec::new();
    let (mut j, mut line) = (k, head.line);
    while j >= 2
        && raw[j - 1].kind == Tok::Newline
        && raw[j - 2].kind == Tok::DocComment
        && raw[j - 2].line_head
        && raw[j - 2].line + 1 == line
    {
        let s = &raw[j - 2].text(text)[3..];
        lines.push(s.strip_prefix(' ').unwrap_or(s).trim_end().to_string());
        j -= 2;
        line -= 1;
    }
    lines.reverse();
    lines
}

/// The index of the bracket closing the one at `open`.
pub fn matching(toks: &[Token], text: &str, open: usize) -> Option<usize> {
    let mut depth = 0usize;
    for (k, t) in toks.iter().enumerate().skip(open) {
        if t.kind != Tok::Punct {
            continue;
        }
        match t.text(text) {
            "(" | "{" => depth += 1,
            ")" | "}" => {
                depth = depth.saturating_sub(1);
                if depth == 0 {
                    return Some(k);
                }
            }
            _ => {}
        }
    }
    None
}

/// `toks` cut at the commas outside brackets.
pub fn split_commas<'a>(toks: &'a [Token], text: &str) -> Vec<&'a [Token]> {
    let mut out = Vec::new();
    let (mut depth, mut from) = (0usize, 0);
    for (k, t) in toks.iter().enumerate() {
        if t.kind != Tok::Punct {
            continue;
        }
        match t.text(text) {
            "(" | "{" => depth += 1,
            ")" | "}" => depth = depth.saturating_sub(1),
            "," if depth == 0 => {
                out.push(&toks[from..k]);
                from = k + 1;
            }
            _ => {}
        }
    }
    out.push(&toks[from..]);
    out
}

/// The rest of the line from `start`, trimmed, at most 200 characters.
fn first_line(text: &str, start: usize) -> String {
    let line = text[start..]
        .split(['\n', '\r'])
        .next()
        .unwrap_or("")
        .trim();
    match line.char_indices().nth(200) {
        Some((i, _)) => format!("{}...", &line[..i]),
        None => line.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_shader_with_a_mistake_still_has_its_names() {
        let text = "import \"lib/a b.shade\"\n\n/// Tones.\n/// Two lines.\nshader toon(float scale = 3.0, color ink = #000) {\n    let lit = clamp(luminance())\n    let bad = ramp(lit,\n    out color Ci = lerp(ink, #fff, lit)\n}\ntest \"lit\" {\n    given luminance = 1\n}\n";
        let o = Outline::new(text);
        assert_eq!(o.imports.len(), 1);
        assert_eq!(o.imports[0].path, "lib/a b.shade");
        assert_eq!(&text[o.imports[0].literal.clone()], "\"lib/a b.shade\"");
        let s = &o.shaders[0];
        assert_eq!(s.name.as_ref().unwrap().text, "toon");
        assert_eq!(s.doc, ["Tones.", "Two lines."]);
        let params: Vec<(&str, &str, &str)> = s
            .params
            .iter()
            .map(|p| (p.ty.text.as_str(), p.name.text.as_str(), p.text.as_str()))
            .collect();
        assert_eq!(
            params,
            [
                ("float", "scale", "float scale = 3.0"),
                ("color", "ink", "color ink = #000")
            ]
        );
        let names: Vec<&str> = s.bindings.iter().map(|b| b.name.text.as_str()).collect();
        assert_eq!(names, ["lit", "bad", "Ci"]);
        assert_eq!(s.bindings[2].out.as_ref().unwrap().text, "color");
        assert_eq!(s.bindings[0].text, "let lit = clamp(luminance())");
        assert_eq!(&text[s.bindings[0].name.range.clone()], "lit");
        assert_eq!(o.tests[0].name.as_ref().unwrap().text, "lit");
        let body = text.find("let lit").unwrap();
        assert_eq!(o.shader_at(body).map(|s| s.params.len()), Some(2));
        assert!(o.shader_at(text.find("given").unwrap()).is_none());
    }
}
