//! Go to definition: a `let` or `out` name and a parameter in their shader, a shader of this
//! file or of an import, and an import's path (resolved and checked as the loader does).

use super::analysis;
use super::cursor::{name_at, Role};
use super::documents::{Doc, Documents};
use super::outline;
use super::uri::from_path;
use lsp_types::{Location, Range};

pub fn definition(docs: &Documents, doc: &Doc, offset: usize) -> Option<Location> {
    let m = &doc.module;
    let on = |s: crate::lang::Span| s.start as usize <= offset && offset <= s.end as usize;
    if let Some(imp) = outline::imports(m).find(|i| on(i.span)) {
        return import_target(doc, &imp.path);
    }
    let at = name_at(m, offset)?;
    if let Role::Member { .. } = at.role {
        return None;
    }
    let word = at.ident.name.as_str();
    if let Some(sh) = outline::shader_at(m, at.ident.span.start as usize) {
        if let Some(b) = outline::bindings(sh).find(|b| b.name.name == word) {
            return Some(Location::new(
                doc.uri.clone(),
                doc.range(b.name.span.range()),
            ));
        }
    }
    analysis::shader(docs, doc, word)?.at
}

/// The file an import names, if the path policy lets it be read.
fn import_target(doc: &Doc, name: &str) -> Option<Location> {
    let path = crate::io::resolve(&doc.path, std::path::Path::new(name));
    let full = crate::io::current().check(&path).ok()?;
    Some(Location::new(from_path(&full)?, Range::default()))
}
