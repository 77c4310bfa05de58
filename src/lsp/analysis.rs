//! What a called name is (a registry node, a shader of this file or of an import, or the
//! record of a node's variadic entries) and which ports it has: the one place hover,
//! completion and definitions ask.

use super::documents::{Doc, Documents};
use super::outline;
use super::position::LineIndex;
use super::uri::from_path;
use crate::graph::reference::{port_default, port_entry, port_type};
use crate::nodes::{self, Default as PortDefault, NodeDef, Port, PortType, VariadicSyntax};
use lsp_types::Location;

/// A shader as a node: its parameters are its ports.
#[derive(Clone, Debug)]
pub struct ShaderSig {
    pub name: String,
    /// Each parameter: type, name, the declaration as written.
    pub params: Vec<(String, String, String)>,
    pub doc: Vec<String>,
    /// Where its name is written.
    pub at: Option<Location>,
}

impl ShaderSig {
    /// `shader name(float a = 1, ...)` and the doc comment, as Markdown.
    pub fn markdown(&self) -> String {
        let params: Vec<&str> = self.params.iter().map(|p| p.2.as_str()).collect();
        let mut s = format!(
            "```shade\nshader {}({})\n```\n",
            self.name,
            params.join(", ")
        );
        if !self.doc.is_empty() {
            s += &format!("\n{}\n", self.doc.join("\n"));
        }
        s
    }
}

#[derive(Clone, Debug)]
pub enum Callee {
    Node(&'static NodeDef),
    /// `layer(...)` inside `layeredTexture(...)`: the fields of the node's record entries.
    Record(&'static NodeDef, &'static str, &'static [Port]),
    Shader(ShaderSig),
}

/// One port of a callee, for completion and hover.
#[derive(Clone, Debug, PartialEq)]
pub struct PortInfo {
    pub name: String,
    /// Type and default, as the reference writes them.
    pub detail: String,
    /// The reference's entry (or the declaration, for a shader parameter).
    pub doc: String,
    /// The names an enum port takes.
    pub values: &'static [&'static str],
}

fn port_info(p: &Port) -> PortInfo {
    PortInfo {
        name: p.name.to_string(),
        detail: format!("{} ({})", port_type(p), port_default(p)),
        doc: format!("{}\n", port_entry(p).trim_end()),
        values: match p.ty {
            PortType::Enum(v) => v,
            _ => &[],
        },
    }
}

impl Callee {
    pub fn ports(&self) -> Vec<PortInfo> {
        match self {
            Callee::Node(d) => d.inputs.iter().map(port_info).collect(),
            Callee::Record(_, _, fields) => fields.iter().map(port_info).collect(),
            Callee::Shader(s) => s
                .params
                .iter()
                .map(|(ty, name, text)| PortInfo {
                    name: name.clone(),
                    detail: ty.clone(),
                    doc: format!("{text}\n"),
                    values: &[],
                })
                .collect(),
        }
    }

    pub fn port(&self, name: &str) -> Option<PortInfo> {
        self.ports().into_iter().find(|p| p.name == name)
    }

    /// The port the `i`th positional argument fills, as the graph builder matches them.
    pub fn positional(&self, i: usize) -> Option<PortInfo> {
        let Callee::Node(d) = self else {
            return self.ports().into_iter().nth(i);
        };
        let listed = d.variadic.filter(|v| v.syntax != VariadicSyntax::Stops);
        let Some(v) = listed else {
            return d.inputs.get(i).map(port_info);
        };
        // With listed entries, positional arguments fill the leading required ports, then
        // the entries.
        let lead = d
            .inputs
            .iter()
            .take_while(|p| p.default == PortDefault::Required)
            .count();
        if i < lead {
            return Some(port_info(&d.inputs[i]));
        }
        match v.syntax {
            VariadicSyntax::Positional if !v.fields.is_empty() => {
                Some(port_info(&v.fields[(i - lead) % v.fields.len()]))
            }
            _ => None,
        }
    }

    pub fn name(&self) -> String {
        match self {
            Callee::Node(d) => d.name.to_string(),
            Callee::Record(_, r, _) => r.to_string(),
            Callee::Shader(s) => s.name.clone(),
        }
    }
}

/// The shader `name` as `doc` sees it: its own (from the tree, so a shader with a mistake is
/// still found) or one of its imports'.
pub fn shader(docs: &Documents, doc: &Doc, name: &str) -> Option<ShaderSig> {
    if let Some(s) = outline::shader(&doc.module, name) {
        return Some(ShaderSig {
            name: s.name.name.clone(),
            params: s
                .params
                .iter()
                .filter(|p| !p.name.name.is_empty())
                .map(|p| {
                    let text = outline::written(&doc.text, p.span);
                    (p.ty.name.clone(), p.name.name.clone(), text)
                })
                .collect(),
            doc: s.doc.clone(),
            at: Some(Location::new(
                doc.uri.clone(),
                doc.range(s.name.span.range()),
            )),
        });
    }
    let (lib, file) = docs.load(doc);
    let file = file?;
    let (f, s) = lib.find_shader(file, name)?;
    let src = lib.sources.get(f);
    let lines = LineIndex::new(&src.text);
    let at = from_path(&src.path)
        .map(|uri| Location::new(uri, lines.range(&src.text, s.name.span.range())));
    Some(ShaderSig {
        name: s.name.name.clone(),
        params: s
            .params
            .iter()
            .map(|p| {
                let text = lib.sources.text(p.span).to_string();
                (p.ty.name.clone(), p.name.name.clone(), text)
            })
            .collect(),
        doc: s.doc.clone(),
        at,
    })
}

/// What `name` calls (`outer`: the name of the call it is an argument of).
pub fn callee(docs: &Documents, doc: &Doc, name: &str, outer: Option<&str>) -> Option<Callee> {
    if let Some(d) = nodes::find(name) {
        return Some(Callee::Node(d));
    }
    if let Some(s) = shader(docs, doc, name) {
        return Some(Callee::Shader(s));
    }
    let o = nodes::find(outer?)?;
    match o.variadic?.syntax {
        VariadicSyntax::Record(r) if r == name => Some(Callee::Record(o, r, o.variadic?.fields)),
        _ => None,
    }
}
