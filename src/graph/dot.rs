//! A Graphviz picture of a graph (`shadetree graph FILE --format dot`).

use super::{Graph, Input, NodeKind, Source};
use petgraph::visit::{EdgeRef, IntoEdgeReferences};
use std::fmt::Write;

pub fn to_dot(g: &Graph) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "digraph {:?} {{", g.name);
    let _ = writeln!(
        s,
        "  rankdir=LR;\n  node [shape=record, fontname=\"Helvetica\"];"
    );
    for n in g.dag.node_indices() {
        let node = &g.dag[n];
        let title = match &node.kind {
            NodeKind::Op(d) => match &node.label {
                Some(l) => format!("{l} = {}", d.name),
                None => d.name.to_string(),
            },
            NodeKind::Param(i) => format!("param {}: {}", g.params[*i].name, g.params[*i].ty),
        };
        let consts: Vec<String> = node
            .inputs
            .iter()
            .enumerate()
            .filter_map(|(i, inp)| match inp {
                Input::Const(v) => Some(format!("{}: {}", port_label(g, n, i), v)),
                Input::Connected => None,
            })
            .collect();
        let label = std::iter::once(escape(&title))
            .chain(consts.iter().map(|c| escape(c)))
            .collect::<Vec<_>>()
            .join("|");
        let shape = if matches!(node.kind, NodeKind::Param(_)) {
            ", style=filled, fillcolor=\"#e8f0ff\""
        } else {
            ""
        };
        let _ = writeln!(s, "  n{} [label=\"{{{label}}}\"{shape}];", n.index());
    }
    for e in g.dag.edge_references() {
        let src = &g.dag[e.source()];
        let out = match &src.kind {
            NodeKind::Op(d) if d.outputs.len() > 1 => d.outputs[e.weight().output as usize].name,
            _ => "",
        };
        let _ = writeln!(
            s,
            "  n{} -> n{} [label=\"{}{}\"];",
            e.source().index(),
            e.target().index(),
            if out.is_empty() {
                String::new()
            } else {
                format!("{out} -> ")
            },
            escape(&port_label(g, e.target(), e.weight().input as usize))
        );
    }
    for (i, o) in g.outputs.iter().enumerate() {
        let _ = writeln!(
            s,
            "  out{i} [label=\"out {} {}\", shape=box, style=filled, fillcolor=\"#fff2cc\"];",
            o.ty,
            escape(&o.name)
        );
        match &o.source {
            Source::Node(n, _) => {
                let _ = writeln!(s, "  n{} -> out{i};", n.index());
            }
            Source::Const(v) => {
                let _ = writeln!(
                    s,
                    "  c{i} [label=\"{}\", shape=plaintext];\n  c{i} -> out{i};",
                    escape(&v.to_string())
                );
            }
        }
    }
    s.push_str("}\n");
    s
}

/// The name of input `i` of node `n` ("entries[2].color" for variadic fields).
pub fn port_label(g: &Graph, n: petgraph::stable_graph::NodeIndex, i: usize) -> String {
    let NodeKind::Op(def) = g.dag[n].kind else {
        return String::new();
    };
    if i < def.inputs.len() {
        return def.inputs[i].name.to_string();
    }
    let v = def
        .variadic
        .expect("inputs past the fixed ports are variadic");
    let k = i - def.inputs.len();
    format!(
        "{}[{}].{}",
        v.name,
        k / v.fields.len(),
        v.fields[k % v.fields.len()].name
    )
}

fn escape(s: &str) -> String {
    s.chars()
        .flat_map(|c| match c {
            '"' | '{' | '}' | '|' | '<' | '>' | '\\' => vec!['\\', c],
            c => vec![c],
        })
        .collect()
}
