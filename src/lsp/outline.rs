//! The items of a document's syntax tree, whole or broken: the imports, shaders (parameters,
//! `let` and `out` bindings) and tests that completion, definitions and symbols ask about.
//!
//! The shader being edited usually has a mistake; the parser keeps it in the tree as an
//! [`Item::Error`] holding what could be read of it, so its names are found like any other's.

use crate::lang::ast::{Ident, Import, Item, Module, Shader, Stmt, Test};
use crate::lang::Span;

/// Every item of the tree, a broken one as far as it could be read.
pub fn items(m: &Module) -> impl Iterator<Item = &Item> {
    m.items.iter().filter_map(|i| match i {
        Item::Error(e) => e.partial.as_deref(),
        i => Some(i),
    })
}

pub fn imports(m: &Module) -> impl Iterator<Item = &Import> {
    items(m).filter_map(|i| match i {
        Item::Import(i) => Some(i),
        _ => None,
    })
}

/// The shaders, without the nameless one of a `shader` keyword just typed.
pub fn shaders(m: &Module) -> impl Iterator<Item = &Shader> {
    items(m).filter_map(|i| match i {
        Item::Shader(s) if !s.name.name.is_empty() => Some(s),
        _ => None,
    })
}

/// The tests, without a test whose name is not written yet.
pub fn tests(m: &Module) -> impl Iterator<Item = &Test> {
    items(m).filter_map(|i| match i {
        Item::Test(t) if t.name_span.start < t.name_span.end => Some(t),
        _ => None,
    })
}

fn holds(span: Span, offset: usize) -> bool {
    span.start as usize <= offset && offset <= span.end as usize
}

/// The shader whose text holds `offset` (a broken one runs to the next item).
pub fn shader_at(m: &Module, offset: usize) -> Option<&Shader> {
    shaders(m).find(|s| holds(s.span, offset))
}

/// Whether `offset` is inside an item (else it is at the top level, between items).
pub fn in_item(m: &Module, offset: usize) -> bool {
    let inside = |s: Span| (s.start as usize) < offset && offset <= s.end as usize;
    items(m).any(|i| match i {
        Item::Import(i) => inside(i.span),
        Item::Shader(s) => inside(s.span),
        Item::Test(t) => inside(t.span),
        Item::Error(_) => false,
    })
}

/// The shader of this text called `name`.
pub fn shader<'m>(m: &'m Module, name: &str) -> Option<&'m Shader> {
    shaders(m).find(|s| s.name.name == name)
}

/// A name a shader binds: a `let` or `out` (with its type), or a parameter.
pub struct Binding<'m> {
    pub name: &'m Ident,
    /// The type of an `out`; `None` for a `let` or a parameter.
    pub out: Option<&'m Ident>,
    /// The type of a parameter.
    pub param: Option<&'m Ident>,
    /// The statement or parameter.
    pub span: Span,
}

/// The `let` and `out` names of `s`, in order, then its parameters (names not written yet are
/// left out).
pub fn bindings(s: &Shader) -> impl Iterator<Item = Binding<'_>> {
    let stmts = s.body.iter().filter_map(|st| match st {
        Stmt::Let { name, span, .. } => Some(Binding {
            name,
            out: None,
            param: None,
            span: *span,
        }),
        Stmt::Out { ty, name, span, .. } => Some(Binding {
            name,
            out: Some(ty),
            param: None,
            span: *span,
        }),
        Stmt::Error { .. } => None,
    });
    let params = s.params.iter().map(|p| Binding {
        name: &p.name,
        out: None,
        param: Some(&p.ty),
        span: p.span,
    });
    stmts.chain(params).filter(|b| !b.name.name.is_empty())
}

/// The first line of `span`'s text, trimmed, at most 200 characters: a statement or a
/// parameter as written.
pub fn written(text: &str, span: Span) -> String {
    let line = text
        .get(span.range())
        .unwrap_or("")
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
    use crate::lang::{parse, FileId};

    #[test]
    fn a_shader_with_a_mistake_still_has_its_names() {
        let text = "import \"lib/a b.shade\"\n\n/// Tones.\n/// Two lines.\nshader toon(float scale = 3.0, color ink = #000) {\n    let lit = clamp(luminance())\n    let bad = ramp(lit,\n    out color Ci = lerp(ink, #fff, lit)\n}\ntest \"lit\" {\n    given luminance = 1\n}\n";
        let (m, _) = parse(FileId(0), text);
        let imports: Vec<&Import> = imports(&m).collect();
        assert_eq!(imports.len(), 1);
        assert_eq!(imports[0].path, "lib/a b.shade");
        assert_eq!(&text[imports[0].span.range()], "\"lib/a b.shade\"");
        let s = shaders(&m).next().unwrap();
        assert_eq!(s.name.name, "toon");
        assert_eq!(s.doc, ["Tones.", "Two lines."]);
        let params: Vec<(&str, &str, String)> = s
            .params
            .iter()
            .map(|p| {
                (
                    p.ty.name.as_str(),
                    p.name.name.as_str(),
                    written(text, p.span),
                )
            })
            .collect();
        assert_eq!(
            params,
            [
                ("float", "scale", "float scale = 3.0".to_string()),
                ("color", "ink", "color ink = #000".to_string())
            ]
        );
        let b: Vec<Binding> = bindings(s).collect();
        let names: Vec<&str> = b.iter().map(|b| b.name.name.as_str()).collect();
        assert_eq!(names, ["lit", "bad", "Ci", "scale", "ink"]);
        assert_eq!(b[2].out.unwrap().name, "color");
        assert_eq!(written(text, b[0].span), "let lit = clamp(luminance())");
        assert_eq!(written(text, b[1].span), "let bad = ramp(lit,");
        assert_eq!(&text[b[0].name.span.range()], "lit");
        assert_eq!(tests(&m).next().unwrap().name, "lit");
        let body = text.find("let lit").unwrap();
        assert_eq!(shader_at(&m, body).map(|s| s.params.len()), Some(2));
        assert!(shader_at(&m, text.find("given").unwrap()).is_none());
        assert!(in_item(&m, body) && !in_item(&m, text.find("\n\n").unwrap() + 1));
    }
}
