//! Hover: a node's reference (what `shadetree nodes NAME` prints), a port's entry, a
//! shader's signature and doc comment, a `let` or parameter as written, an enum value's port.

use super::analysis::{self, Callee};
use super::cursor::{call_at, name_at, CallSite, NameAt, Role};
use super::documents::{Doc, Documents};
use super::outline;
use crate::graph::reference::reference_head;
use crate::lang::ast::{Expr, ExprKind, Stmt};
use crate::nodes::{self, NodeDef, PortType};
use lsp_types::{Hover, HoverContents, MarkupContent, MarkupKind};

pub fn hover(docs: &Documents, doc: &Doc, offset: usize) -> Option<Hover> {
    let at = name_at(&doc.module, offset)?;
    let markdown = text_for(docs, doc, &at)?;
    Some(Hover {
        contents: HoverContents::Markup(MarkupContent {
            kind: MarkupKind::Markdown,
            value: markdown,
        }),
        range: Some(doc.range(at.ident.span.range())),
    })
}

/// The reference of a node as Markdown: the generated head as written, then the doc.
pub fn node_markdown(d: &NodeDef) -> String {
    format!("```text\n{}```\n\n{}\n", reference_head(d), d.doc.trim())
}

fn text_for(docs: &Documents, doc: &Doc, at: &NameAt) -> Option<String> {
    let word = at.ident.name.as_str();
    let start = at.ident.span.start as usize;
    match at.role {
        Role::Member { base } => return member(docs, doc, base, word),
        Role::Callee { outer } => {
            let outer = outer.map(|o| o.name.as_str());
            return analysis::callee(docs, doc, word, outer).map(|c| callee_markdown(&c));
        }
        Role::Shader => {
            return analysis::callee(docs, doc, word, None).map(|c| callee_markdown(&c))
        }
        Role::Port | Role::Other => {}
    }
    let site = call_at(&doc.module, &doc.text, start).filter(|s| !s.header);
    let in_call = |f: fn(&Callee, &CallSite, &str) -> Option<String>| {
        let s = site.as_ref()?;
        f(&site_callee(docs, doc, s)?, s, word)
    };
    let port = matches!(at.role, Role::Port)
        .then(|| in_call(port_markdown))
        .flatten();
    port.or_else(|| binding_markdown(doc, start, word))
        .or_else(|| in_call(enum_value_markdown))
        .or_else(|| nodes::find(word).map(node_markdown))
        .or_else(|| analysis::shader(docs, doc, word).map(|s| s.markdown()))
}

/// What the call at `s` calls.
fn site_callee(docs: &Documents, doc: &Doc, s: &CallSite) -> Option<Callee> {
    analysis::callee(docs, doc, &s.callee, s.outer.as_deref())
}

/// `interpolation` in `ramp(t, interpolation: none)`.
fn port_markdown(c: &Callee, s: &CallSite, word: &str) -> Option<String> {
    let p = c.port(word).filter(|_| s.at_start)?;
    Some(format!("port of `{}`\n```text\n{}```\n", c.name(), p.doc))
}

/// A `let`, `out` or parameter of the shader at `offset`, as written.
fn binding_markdown(doc: &Doc, offset: usize, word: &str) -> Option<String> {
    let sh = outline::shader_at(&doc.module, offset)?;
    let b = outline::bindings(sh).find(|b| b.name.name == word)?;
    let text = outline::written(&doc.text, b.span);
    Some(match b.param {
        None => format!("```shade\n{text}\n```\n"),
        Some(_) => format!("```shade\n{text}\n```\nparameter of `{}`\n", sh.name.name),
    })
}

/// `none` given to an enum port.
fn enum_value_markdown(c: &Callee, s: &CallSite, word: &str) -> Option<String> {
    let port = match &s.named {
        Some(n) => c.port(n),
        None => c.positional(s.positional),
    }?;
    port.values.contains(&word).then(|| {
        format!(
            "`{word}`: a value of `{}` of `{}` (one of {})\n",
            port.name,
            c.name(),
            port.values.join(", ")
        )
    })
}

fn callee_markdown(c: &Callee) -> String {
    match c {
        Callee::Node(d) => node_markdown(d),
        Callee::Shader(s) => s.markdown(),
        Callee::Record(d, r, _) => {
            let fields: String = c.ports().iter().map(|p| p.doc.clone()).collect();
            format!(
                "`{r}(...)`: an entry of `{}`\n```text\n{fields}```\n",
                d.name
            )
        }
    }
}

/// `base.outAlpha`: the output's entry, when the base is a node call or a `let` bound to one.
fn member(docs: &Documents, doc: &Doc, base: &Expr, word: &str) -> Option<String> {
    let name = match &base.kind {
        ExprKind::Call { callee, .. } => callee.name.clone(),
        ExprKind::Ident(b) => {
            // A name bound to a call: the called name.
            let sh = outline::shader_at(&doc.module, base.span.start as usize);
            let bound = sh.and_then(|s| {
                s.body.iter().find_map(|st| match st {
                    Stmt::Let { name, value, .. } | Stmt::Out { name, value, .. }
                        if name.name == b.name =>
                    {
                        Some(value)
                    }
                    _ => None,
                })
            });
            match bound.map(|v| &v.kind) {
                Some(ExprKind::Call { callee, .. }) => callee.name.clone(),
                Some(ExprKind::Ident(i)) => i.name.clone(),
                Some(_) => return None,
                None => b.name.clone(),
            }
        }
        _ => return None,
    };
    match analysis::callee(docs, doc, &name, None)? {
        Callee::Node(d) => {
            let o = d.outputs.iter().find(|o| o.name == word)?;
            let ty = match o.ty {
                PortType::Fixed(t) => t.keyword(),
                _ => "same as inputs",
            };
            Some(format!(
                "output of `{}`: `{word}` {ty}\n\n{}\n",
                d.name, o.doc
            ))
        }
        Callee::Shader(s) => Some(s.markdown()),
        Callee::Record(..) => None,
    }
}
