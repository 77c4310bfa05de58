//! Completion: the ports of the call the cursor is in (after `(` or `,`), the values of an
//! enum port, the parameters and `let` names of the shader, shader and node names, types in a
//! parameter list or after `out`, and the keywords that start a line.

use super::analysis::{self, PortInfo};
use super::cursor::{call_at, token_at, CallSite};
use super::documents::{Doc, Documents};
use crate::graph::build::signature;
use crate::lang::parse::scan::Tok;
use crate::nodes;
use crate::types::Type;
use lsp_types::{
    CompletionItem, CompletionItemKind, Documentation, InsertTextFormat, MarkupContent, MarkupKind,
};

/// The types a parameter or an output can be declared with.
const TYPES: [Type; 8] = [
    Type::Float,
    Type::Int,
    Type::Bool,
    Type::Color,
    Type::Vec2,
    Type::Vec3,
    Type::String,
    Type::Texture,
];

pub fn complete(docs: &Documents, doc: &Doc, offset: usize) -> Vec<CompletionItem> {
    let text = doc.text.as_str();
    let line_start = text[..offset].rfind(['\n', '\r']).map_or(0, |i| i + 1);
    let line = &text[line_start..offset];
    if line.contains("//") || in_string(doc, offset) {
        return Vec::new();
    }
    let typed = line
        .trim_end_matches(|c: char| c.is_ascii_alphanumeric() || c == '_')
        .trim();
    if let Some(site) = call_at(&doc.outline.code, text, offset) {
        return in_call(docs, doc, offset, &site);
    }
    if !doc.outline.in_item(offset) {
        return keywords(&["shader", "import", "test"]);
    }
    if typed.is_empty() {
        // A line starts a statement, or continues an expression after an operator.
        let mut items = match doc.outline.shader_at(offset) {
            Some(_) => keywords(&["let", "out"]),
            None => keywords(&["given", "expect"]),
        };
        items.extend(expression(docs, doc, offset));
        return items;
    }
    if typed == "out" {
        return types();
    }
    expression(docs, doc, offset)
}

/// Whether `offset` is inside a string literal (a closed one, or one left open).
fn in_string(doc: &Doc, offset: usize) -> bool {
    let code = &doc.outline.code;
    let Some(t) = token_at(code, offset).map(|k| code[k]) else {
        return false;
    };
    let closed = t.end - t.start >= 2 && doc.text[..t.end].ends_with('"');
    t.kind == Tok::Str && t.start < offset && (offset < t.end || !closed)
}

fn in_call(docs: &Documents, doc: &Doc, offset: usize, site: &CallSite) -> Vec<CompletionItem> {
    let (code, text) = (&doc.outline.code, doc.text.as_str());
    if site.header {
        return if site.at_start { types() } else { Vec::new() };
    }
    let outer = site.outer.map(|o| code[o].text(text));
    let callee = analysis::callee(docs, doc, code[site.callee].text(text), outer);
    let Some(callee) = callee else {
        return expression(docs, doc, offset);
    };
    if let Some(named) = &site.named {
        let port = callee.port(named);
        return match port.filter(|p| !p.values.is_empty()) {
            Some(p) if site.value_start => values(&p),
            Some(_) => Vec::new(),
            None => expression(docs, doc, offset),
        };
    }
    let mut items = Vec::new();
    if site.at_start {
        if let Some(p) = callee.positional(site.positional) {
            items.extend(values(&p));
        }
        for p in callee.ports() {
            if !site.given.contains(&p.name) {
                items.push(port_item(&p));
            }
        }
    }
    items.extend(expression(docs, doc, offset));
    items
}

fn port_item(p: &PortInfo) -> CompletionItem {
    CompletionItem {
        label: p.name.clone(),
        kind: Some(CompletionItemKind::FIELD),
        detail: Some(p.detail.clone()),
        documentation: Some(plain(&p.doc)),
        insert_text: Some(format!("{}: ", p.name)),
        insert_text_format: Some(InsertTextFormat::PLAIN_TEXT),
        sort_text: Some(format!("0{}", p.name)),
        ..CompletionItem::default()
    }
}

fn values(p: &PortInfo) -> Vec<CompletionItem> {
    p.values
        .iter()
        .map(|v| CompletionItem {
            label: v.to_string(),
            kind: Some(CompletionItemKind::ENUM_MEMBER),
            detail: Some(format!("a value of `{}`", p.name)),
            sort_text: Some(format!("0{v}")),
            ..CompletionItem::default()
        })
        .collect()
}

/// What an expression can be: the shader's names, shaders, nodes, `true` and `false`.
fn expression(docs: &Documents, doc: &Doc, offset: usize) -> Vec<CompletionItem> {
    let mut items = Vec::new();
    let variable = |label: &str, detail: &str| CompletionItem {
        label: label.to_string(),
        kind: Some(CompletionItemKind::VARIABLE),
        detail: Some(detail.to_string()),
        sort_text: Some(format!("1{label}")),
        ..CompletionItem::default()
    };
    if let Some(sh) = doc.outline.shader_at(offset) {
        items.extend(sh.params.iter().map(|p| variable(&p.name.text, &p.text)));
        items.extend(sh.bindings.iter().map(|b| variable(&b.name.text, &b.text)));
    }
    let shader = |name: &str, detail: String| CompletionItem {
        label: name.to_string(),
        kind: Some(CompletionItemKind::FUNCTION),
        detail: Some(detail),
        sort_text: Some(format!("2{name}")),
        ..CompletionItem::default()
    };
    for s in &doc.outline.shaders {
        if let Some(n) = &s.name {
            items.push(shader(&n.text, "shader".into()));
        }
    }
    let (lib, file) = docs.load(doc);
    if let Some(file) = file {
        for (f, s) in lib.visible(file) {
            if f != file {
                let from = lib.sources.get(f).path.display().to_string();
                items.push(shader(&s.name.name, format!("shader from {from}")));
            }
        }
    }
    for d in nodes::registry() {
        items.push(CompletionItem {
            label: d.name.to_string(),
            kind: Some(CompletionItemKind::FUNCTION),
            detail: Some(signature(d).trim_start_matches("usage: ").to_string()),
            documentation: Some(plain(d.summary)),
            sort_text: Some(format!("3{}", d.name)),
            ..CompletionItem::default()
        });
    }
    items.extend(keywords(&["true", "false"]));
    items
}

fn types() -> Vec<CompletionItem> {
    TYPES
        .iter()
        .map(|t| CompletionItem {
            label: t.keyword().to_string(),
            kind: Some(CompletionItemKind::TYPE_PARAMETER),
            ..CompletionItem::default()
        })
        .collect()
}

fn keywords(words: &[&str]) -> Vec<CompletionItem> {
    words
        .iter()
        .map(|w| CompletionItem {
            label: w.to_string(),
            kind: Some(CompletionItemKind::KEYWORD),
            sort_text: Some(format!("4{w}")),
            ..CompletionItem::default()
        })
        .collect()
}

fn plain(s: &str) -> Documentation {
    Documentation::MarkupContent(MarkupContent {
        kind: MarkupKind::PlainText,
        value: s.to_string(),
    })
}
