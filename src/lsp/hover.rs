//! Hover: a node's reference (what `shadetree nodes NAME` prints), a port's entry, a
//! shader's signature and doc comment, a `let` or parameter as written, an enum value's port.

use super::analysis::{self, Callee};
use super::cursor::{call_at, token_at, CallSite};
use super::documents::{Doc, Documents};
use crate::graph::reference::reference_head;
use crate::lang::parse::scan::Tok;
use crate::nodes::{self, NodeDef, PortType};
use lsp_types::{Hover, HoverContents, MarkupContent, MarkupKind};

pub fn hover(docs: &Documents, doc: &Doc, offset: usize) -> Option<Hover> {
    let code = &doc.outline.code;
    let k = token_at(code, offset)?;
    let t = code[k];
    if t.kind != Tok::Ident {
        return None;
    }
    let markdown = text_for(docs, doc, k)?;
    Some(Hover {
        contents: HoverContents::Markup(MarkupContent {
            kind: MarkupKind::Markdown,
            value: markdown,
        }),
        range: Some(doc.range(t.start..t.end)),
    })
}

/// The reference of a node as Markdown: the generated head as written, then the doc.
pub fn node_markdown(d: &NodeDef) -> String {
    format!("```text\n{}```\n\n{}\n", reference_head(d), d.doc.trim())
}

fn text_for(docs: &Documents, doc: &Doc, k: usize) -> Option<String> {
    let (code, text) = (&doc.outline.code, doc.text.as_str());
    let t = code[k];
    let word = t.text(text);
    let next = code.get(k + 1).map(|n| n.text(text));
    let prev = k.checked_sub(1).map(|p| code[p].text(text));
    let site = call_at(code, text, t.start).filter(|s| !s.header);
    if prev == Some(".") {
        return member(docs, doc, k);
    }
    if matches!(next, Some("(" | "{")) || prev == Some("shader") {
        let outer = site.as_ref().map(|s| code[s.callee].text(text));
        return analysis::callee(docs, doc, word, outer).map(|c| callee_markdown(&c));
    }
    let in_call = |f: fn(&Callee, &CallSite, &str) -> Option<String>| {
        let s = site.as_ref()?;
        f(&site_callee(docs, doc, s)?, s, word)
    };
    let port = (next == Some(":"))
        .then(|| in_call(port_markdown))
        .flatten();
    port.or_else(|| binding_markdown(doc, t.start, word))
        .or_else(|| in_call(enum_value_markdown))
        .or_else(|| nodes::find(word).map(node_markdown))
        .or_else(|| analysis::shader(docs, doc, word).map(|s| s.markdown()))
}

/// What the call at `s` calls.
fn site_callee(docs: &Documents, doc: &Doc, s: &CallSite) -> Option<Callee> {
    let (code, text) = (&doc.outline.code, doc.text.as_str());
    let outer = s.outer.map(|o| code[o].text(text));
    analysis::callee(docs, doc, code[s.callee].text(text), outer)
}

/// `interpolation` in `ramp(t, interpolation: none)`.
fn port_markdown(c: &Callee, s: &CallSite, word: &str) -> Option<String> {
    let p = c.port(word).filter(|_| s.at_start)?;
    Some(format!("port of `{}`\n```text\n{}```\n", c.name(), p.doc))
}

/// A `let`, `out` or parameter of the shader at `offset`, as written.
fn binding_markdown(doc: &Doc, offset: usize, word: &str) -> Option<String> {
    let sh = doc.outline.shader_at(offset)?;
    if let Some(b) = sh.bindings.iter().find(|b| b.name.text == word) {
        return Some(format!("```shade\n{}\n```\n", b.text));
    }
    let p = sh.params.iter().find(|p| p.name.text == word)?;
    let of = sh.name.as_ref().map_or("", |n| n.text.as_str());
    Some(format!("```shade\n{}\n```\nparameter of `{of}`\n", p.text))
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
fn member(docs: &Documents, doc: &Doc, k: usize) -> Option<String> {
    let (code, text) = (&doc.outline.code, doc.text.as_str());
    let word = code[k].text(text);
    let base = k.checked_sub(2)?;
    let name = if code[base].is(text, ")") {
        let open = open_of(code, text, base)?;
        code[open.checked_sub(1)?].text(text).to_string()
    } else {
        let b = code[base].text(text);
        // A `let` bound to a call: the called name is the first token of its value.
        let sh = doc.outline.shader_at(code[base].start);
        let bound = sh.and_then(|s| s.bindings.iter().find(|x| x.name.text == b));
        match bound.and_then(|x| x.text.split_once('=')) {
            Some((_, value)) => value
                .trim_start()
                .split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
                .next()?
                .to_string(),
            None => b.to_string(),
        }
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

/// The `(` matching the `)` at `close`.
fn open_of(code: &[crate::lang::parse::scan::Token], text: &str, close: usize) -> Option<usize> {
    let mut depth = 0usize;
    for j in (0..=close).rev() {
        match code[j].text(text) {
            ")" | "}" if code[j].kind == Tok::Punct => depth += 1,
            "(" | "{" if code[j].kind == Tok::Punct => {
                depth -= 1;
                if depth == 0 {
                    return Some(j);
                }
            }
            _ => {}
        }
    }
    None
}
