//! References and rename: a `let`, `out` or parameter within its shader, and a shader across
//! the files that see it (the file defining it and every open document importing it, as the
//! library resolves its names). A name a shader binds hides a shader of the same name inside
//! that shader, as the graph builder resolves it.

use super::analysis;
use super::cursor::{expressions, name_at, Role};
use super::documents::{Doc, Documents};
use super::outline;
use super::position::LineIndex;
use super::uri::to_path;
use crate::lang::ast::{ExprKind, Module, Shader};
use crate::lang::{parse, KEYWORDS};
use crate::lang::{FileId, Span};
use lsp_types::{Location, TextEdit, Uri, WorkspaceEdit};
use std::collections::HashMap;
use std::path::Path;

/// Every place the name under `offset` names the same thing, its definition included.
pub fn references(docs: &Documents, doc: &Doc, offset: usize) -> Option<Vec<Location>> {
    Some(match target(doc, offset)? {
        Target::Binding(sh, name) => binding_spans(&doc.module, sh, &name)
            .into_iter()
            .map(|s| Location::new(doc.uri.clone(), doc.range(s.range())))
            .collect(),
        Target::Shader(name) => shader_locations(docs, doc, &name)?,
    })
}

/// The edits that rename the name under `offset` to `new_name` everywhere it is named.
// lsp-types keys a workspace edit by `Uri`, whose cell is a parse cache that leaves its hash
// (of the text) unchanged.
#[allow(clippy::mutable_key_type)]
pub fn rename(
    docs: &Documents,
    doc: &Doc,
    offset: usize,
    new_name: &str,
) -> Result<Option<WorkspaceEdit>, String> {
    if !is_identifier(new_name) {
        return Err(format!(
            "`{new_name}` is not a name: a letter or `_`, then letters, digits or `_`, and no keyword"
        ));
    }
    if let Some(Target::Binding(sh, _)) = target(doc, offset) {
        if outline::bindings(sh).any(|b| b.name.name == new_name) {
            return Err(format!(
                "`{new_name}` is already bound in shader `{}`",
                sh.name.name
            ));
        }
    }
    let Some(found) = references(docs, doc, offset) else {
        return Ok(None);
    };
    let mut changes: HashMap<Uri, Vec<TextEdit>> = HashMap::new();
    for l in found {
        changes
            .entry(l.uri)
            .or_default()
            .push(TextEdit::new(l.range, new_name.to_string()));
    }
    Ok(Some(WorkspaceEdit {
        changes: Some(changes),
        ..WorkspaceEdit::default()
    }))
}

fn is_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
        && !KEYWORDS.contains(&s)
}

enum Target<'m> {
    /// A name `Shader` binds.
    Binding(&'m Shader, String),
    Shader(String),
}

fn target(doc: &Doc, offset: usize) -> Option<Target<'_>> {
    let m = &doc.module;
    let at = name_at(m, offset)?;
    let word = at.ident.name.clone();
    match at.role {
        // Ports and members belong to what is called: a node's cannot be renamed.
        Role::Member { .. } | Role::Port => None,
        Role::Shader => Some(Target::Shader(word)),
        Role::Callee { .. } | Role::Other => {
            let sh = outline::shader_at(m, at.ident.span.start as usize);
            match sh {
                Some(sh) if binds(sh, &word) && !is_type(sh, at.ident.span) => {
                    Some(Target::Binding(sh, word))
                }
                _ => Some(Target::Shader(word)),
            }
        }
    }
}

fn binds(sh: &Shader, name: &str) -> bool {
    outline::bindings(sh).any(|b| b.name.name == name)
}

/// Whether `span` is the type of a parameter or an `out`.
fn is_type(sh: &Shader, span: Span) -> bool {
    sh.params.iter().any(|p| p.ty.span == span)
        || outline::bindings(sh).any(|b| b.out.is_some_and(|t| t.span == span))
}

/// The binding `name` of `sh` and its uses in `sh`.
fn binding_spans(m: &Module, sh: &Shader, name: &str) -> Vec<Span> {
    let mut out: Vec<Span> = outline::bindings(sh)
        .filter(|b| b.name.name == name)
        .map(|b| b.name.span)
        .collect();
    let inside = |s: Span| sh.span.start <= s.start && s.end <= sh.span.end;
    for (e, _) in expressions(m) {
        if let ExprKind::Ident(id) = &e.kind {
            if id.name == name && inside(id.span) {
                out.push(id.span);
            }
        }
    }
    out.sort_by_key(|s| s.start);
    out.dedup();
    out
}

/// Where `m` names the shader `name`: its definition, calls, and uses without arguments
/// outside shaders binding that name.
fn shader_spans(m: &Module, name: &str) -> Vec<Span> {
    let mut out: Vec<Span> = outline::shaders(m)
        .filter(|s| s.name.name == name)
        .map(|s| s.name.span)
        .collect();
    for (e, _) in expressions(m) {
        let id = match &e.kind {
            ExprKind::Call { callee, .. } => callee,
            ExprKind::Ident(id) => id,
            _ => continue,
        };
        let hidden =
            || outline::shader_at(m, id.span.start as usize).is_some_and(|sh| binds(sh, name));
        if id.name == name && !hidden() {
            out.push(id.span);
        }
    }
    out.sort_by_key(|s| s.start);
    out.dedup();
    out
}

/// The shader `name` as `doc` sees it, named in every file that sees the same one.
fn shader_locations(docs: &Documents, doc: &Doc, name: &str) -> Option<Vec<Location>> {
    let defined = analysis::shader(docs, doc, name)?.at?;
    let def_path = to_path(&defined.uri)?;
    let mut out = Vec::new();
    let mut def_open = false;
    for d in docs.all() {
        def_open |= same(&d.path, &def_path);
        if sees(docs, d, name, &def_path) {
            out.extend(
                shader_spans(&d.module, name)
                    .into_iter()
                    .map(|s| Location::new(d.uri.clone(), d.range(s.range()))),
            );
        }
    }
    if !def_open {
        // The defining file is not open: as it is on disk.
        let text = crate::io::current()
            .read_text(&def_path, "a .shade file")
            .ok()?;
        let (m, _) = parse(FileId(0), &text);
        let lines = LineIndex::new(&text);
        out.extend(
            shader_spans(&m, name)
                .into_iter()
                .map(|s| Location::new(defined.uri.clone(), lines.range(&text, s.range()))),
        );
    }
    Some(out)
}

/// Whether the name `name` in `d` is the shader defined in `def_path`.
fn sees(docs: &Documents, d: &Doc, name: &str, def_path: &Path) -> bool {
    analysis::shader(docs, d, name)
        .and_then(|s| s.at)
        .and_then(|at| to_path(&at.uri))
        .is_some_and(|p| same(&p, def_path))
}

fn same(a: &Path, b: &Path) -> bool {
    a == b || crate::io::same_file(a, b)
}
