//! Document symbols: imports, shaders (with their parameters, `let` and `out` bindings) and
//! tests, from the syntax tree (so a shader with a mistake is still listed).

use super::documents::Doc;
use super::outline;
use lsp_types::{DocumentSymbol, SymbolKind};

pub fn symbols(doc: &Doc) -> Vec<DocumentSymbol> {
    let m = &doc.module;
    let mut out = Vec::new();
    for i in outline::imports(m) {
        let r = i.span.range();
        out.push(symbol(doc, &i.path, None, SymbolKind::FILE, r.clone(), r));
    }
    for s in outline::shaders(m) {
        let mut children = Vec::new();
        for b in outline::bindings(s) {
            let (kind, detail, range) = match (b.param, b.out) {
                (Some(ty), _) => (
                    SymbolKind::VARIABLE,
                    ty.name.clone(),
                    ty.span.start as usize..b.name.span.end as usize,
                ),
                (None, Some(ty)) => (
                    SymbolKind::PROPERTY,
                    format!("out {}", ty.name),
                    b.name.span.range(),
                ),
                (None, None) => (SymbolKind::VARIABLE, "let".into(), b.name.span.range()),
            };
            children.push(symbol(
                doc,
                &b.name.name,
                Some(&detail),
                kind,
                range,
                b.name.span.range(),
            ));
        }
        // Parameters first, as they are written.
        children.rotate_right(s.params.iter().filter(|p| !p.name.name.is_empty()).count());
        let mut sym = symbol(
            doc,
            &s.name.name,
            Some("shader"),
            SymbolKind::FUNCTION,
            s.span.range(),
            s.name.span.range(),
        );
        sym.children = Some(children);
        out.push(sym);
    }
    for t in outline::tests(m) {
        out.push(symbol(
            doc,
            &t.name,
            Some("test"),
            SymbolKind::EVENT,
            t.span.range(),
            t.name_span.range(),
        ));
    }
    out
}

fn symbol(
    doc: &Doc,
    name: &str,
    detail: Option<&str>,
    kind: SymbolKind,
    range: std::ops::Range<usize>,
    selection: std::ops::Range<usize>,
) -> DocumentSymbol {
    #[allow(deprecated)]
    DocumentSymbol {
        // Editors refuse a symbol with an empty name.
        name: if name.is_empty() {
            "\"\"".into()
        } else {
            name.to_string()
        },
        detail: detail.map(str::to_string),
        kind,
        tags: None,
        deprecated: None,
        range: doc.range(range),
        selection_range: doc.range(selection),
        children: None,
    }
}
