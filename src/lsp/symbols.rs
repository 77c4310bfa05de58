//! Document symbols: imports, shaders (with their parameters, `let` and `out` bindings) and
//! tests, from the outline (so a shader with a mistake is still listed).

use super::documents::Doc;
use lsp_types::{DocumentSymbol, SymbolKind};

pub fn symbols(doc: &Doc) -> Vec<DocumentSymbol> {
    let o = &doc.outline;
    let mut out = Vec::new();
    for i in &o.imports {
        out.push(symbol(
            doc,
            &i.path,
            None,
            SymbolKind::FILE,
            i.range.clone(),
            i.literal.clone(),
        ));
    }
    for s in &o.shaders {
        let Some(name) = &s.name else { continue };
        let mut children = Vec::new();
        for p in &s.params {
            let range = p.ty.range.start..p.name.range.end;
            let kind = SymbolKind::VARIABLE;
            children.push(symbol(
                doc,
                &p.name.text,
                Some(&p.ty.text),
                kind,
                range,
                p.name.range.clone(),
            ));
        }
        for b in &s.bindings {
            let (kind, detail) = match &b.out {
                Some(ty) => (SymbolKind::PROPERTY, Some(format!("out {}", ty.text))),
                None => (SymbolKind::VARIABLE, Some("let".to_string())),
            };
            let r = b.name.range.clone();
            children.push(symbol(
                doc,
                &b.name.text,
                detail.as_deref(),
                kind,
                r.clone(),
                r,
            ));
        }
        let mut sym = symbol(
            doc,
            &name.text,
            Some("shader"),
            SymbolKind::FUNCTION,
            s.range.clone(),
            name.range.clone(),
        );
        sym.children = Some(children);
        out.push(sym);
    }
    for t in &o.tests {
        let Some(name) = &t.name else { continue };
        out.push(symbol(
            doc,
            &name.text,
            Some("test"),
            SymbolKind::EVENT,
            t.range.clone(),
            name.range.clone(),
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
