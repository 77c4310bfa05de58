//! Completion: the ports of the call the cursor is in (after `(` or `,`), the values of an
//! enum port, the parameters and `let` names of the shader, shader and node names, types in a
//! parameter list or after `out`, and the keywords that start a line.

use super::analysis::{self, PortInfo};
use super::cursor::{call_at, CallSite};
use super::documents::{Doc, Documents};
use super::outline;
use crate::graph::signature;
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
    if line.contains("//") || in_string(line) {
        return Vec::new();
    }
    let typed = line
        .trim_end_matches(|c: char| c.is_ascii_alphanumeric() || c == '_')
        .trim();
    if let Some(site) = call_at(&doc.module, text, offset) {
        return in_call(docs, doc, offset, &site);
    }
    if !outline::in_item(&doc.module, offset) {
        return keywords(&["shader", "import", "test"]);
    }
    if typed.is_empty() {
        // A line starts a statement, or continues an expression after an operator.
        let mut items = match outline::shader_at(&doc.module, offset) {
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

/// Whether the end of `line` is inside a string literal (strings do not span lines).
fn in_string(line: &str) -> bool {
    let mut inside = false;
    let mut chars = line.chars();
    while let Some(c) = chars.next() {
        match c {
            '"' => inside = !inside,
            '\\' if inside => {
                chars.next();
            }
            _ => {}
        }
    }
    inside
}

fn in_call(docs: &Documents, doc: &Doc, offset: usize, site: &CallSite) -> Vec<CompletionItem> {
    if site.header {
        return if site.at_start { types() } else { Vec::new() };
    }
    let callee = analysis::callee(docs, doc, &site.callee, site.outer.as_deref());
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
    if let Some(sh) = outline::shader_at(&doc.module, offset) {
        let (params, stmts): (Vec<_>, Vec<_>) =
            outline::bindings(sh).partition(|b| b.param.is_some());
        // The statement the cursor is in: the last one starting before it.
        let current = stmts
            .iter()
            .filter(|b| b.span.start as usize <= offset)
            .max_by_key(|b| b.span.start)
            .filter(|b| defining(&doc.text, b.span, offset))
            .map(|b| b.span);
        for b in params.iter().chain(&stmts) {
            if b.param.is_none() && Some(b.span) == current {
                continue;
            }
            items.push(variable(&b.name.name, &outline::written(&doc.text, b.span)));
        }
    }
    let shader = |name: &str, detail: String| CompletionItem {
        label: name.to_string(),
        kind: Some(CompletionItemKind::FUNCTION),
        detail: Some(detail),
        sort_text: Some(format!("2{name}")),
        ..CompletionItem::default()
    };
    for s in outline::shaders(&doc.module) {
        items.push(shader(&s.name.name, "shader".into()));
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

/// Whether `offset` is in the statement at `span` (or after it on its line): the binding it
/// defines cannot be its own value.
fn defining(text: &str, span: crate::lang::Span, offset: usize) -> bool {
    let (start, end) = (span.start as usize, span.end as usize);
    start <= offset
        && (offset <= end
            || text
                .get(end..offset)
                .is_some_and(|s| !s.contains(['\n', ';'])))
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
