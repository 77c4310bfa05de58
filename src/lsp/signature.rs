//! Signature help: inside a call's parentheses, the callee's ports (a node's from the
//! registry, a shader's parameters, a record's fields) with the one the cursor's argument
//! fills, by name or by position as the graph builder matches them.

use super::analysis;
use super::cursor::call_at;
use super::documents::{Doc, Documents};
use lsp_types::{
    Documentation, MarkupContent, MarkupKind, ParameterInformation, ParameterLabel, SignatureHelp,
    SignatureInformation,
};

pub fn signature_help(docs: &Documents, doc: &Doc, offset: usize) -> Option<SignatureHelp> {
    let site = call_at(&doc.module, &doc.text, offset).filter(|s| !s.header)?;
    let callee = analysis::callee(docs, doc, &site.callee, site.outer.as_deref())?;
    let ports = callee.ports();
    let labels: Vec<String> = ports
        .iter()
        .map(|p| format!("{}: {}", p.name, p.detail))
        .collect();
    let active = match &site.named {
        Some(n) => ports.iter().position(|p| &p.name == n),
        None => callee
            .positional(site.positional)
            .and_then(|p| ports.iter().position(|q| q.name == p.name)),
    };
    let doc_text = match &callee {
        analysis::Callee::Node(d) => d.summary.to_string(),
        analysis::Callee::Record(d, r, _) => format!("an entry `{r}` of `{}`", d.name),
        analysis::Callee::Shader(s) => s.doc.join("\n"),
    };
    let signature = SignatureInformation {
        label: format!("{}({})", callee.name(), labels.join(", ")),
        documentation: (!doc_text.is_empty()).then_some(Documentation::MarkupContent(
            MarkupContent {
                kind: MarkupKind::PlainText,
                value: doc_text,
            },
        )),
        parameters: Some(
            ports
                .iter()
                .zip(labels)
                .map(|(p, label)| ParameterInformation {
                    label: ParameterLabel::Simple(label),
                    documentation: Some(Documentation::String(p.doc.trim_end().to_string())),
                })
                .collect(),
        ),
        active_parameter: active.map(|a| a as u32),
    };
    Some(SignatureHelp {
        signatures: vec![signature],
        active_signature: Some(0),
        active_parameter: active.map(|a| a as u32),
    })
}
