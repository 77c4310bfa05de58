//! Go to definition: a `let` or `out` name and a parameter in their shader, a shader of this
//! file or of an import, and an import's path (resolved and checked as the loader does).

use super::analysis;
use super::cursor::token_at;
use super::documents::{Doc, Documents};
use super::uri::from_path;
use crate::lang::parse::scan::Tok;
use lsp_types::{Location, Range};

pub fn definition(docs: &Documents, doc: &Doc, offset: usize) -> Option<Location> {
    let (code, text) = (&doc.outline.code, doc.text.as_str());
    let t = code[token_at(code, offset)?];
    if t.kind == Tok::Str {
        let imp = doc
            .outline
            .imports
            .iter()
            .find(|i| i.literal.start == t.start)?;
        return import_target(doc, &imp.path);
    }
    if t.kind != Tok::Ident {
        return None;
    }
    let word = t.text(text);
    let k = code.partition_point(|c| c.start < t.start);
    if k > 0 && code[k - 1].is(text, ".") {
        return None;
    }
    if let Some(sh) = doc.outline.shader_at(t.start) {
        let binding = sh.bindings.iter().map(|b| &b.name);
        let param = sh.params.iter().map(|p| &p.name);
        if let Some(n) = binding.chain(param).find(|n| n.text == word) {
            return Some(Location::new(doc.uri.clone(), doc.range(n.range.clone())));
        }
    }
    analysis::shader(docs, doc, word)?.at
}

/// The file an import names, if the path policy lets it be read.
fn import_target(doc: &Doc, name: &str) -> Option<Location> {
    let path = crate::io::policy::resolve(&doc.path, std::path::Path::new(name));
    let full = crate::io::policy::current().check(&path).ok()?;
    Some(Location::new(from_path(&full)?, Range::default()))
}
