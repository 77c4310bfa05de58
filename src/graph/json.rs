//! The graph as JSON (`shadetree graph FILE --format json`), and back.
//!
//! The JSON form is the shareable preset of a graph: nodes by registry name, constant inputs,
//! connections, parameters with defaults, outputs. Reading it back gives the same [`Graph`]
//! (round-trip tested); everything read is validated against the registry.

use super::{Edge, Graph, GraphOutput, Input, Node, NodeKind, Param, Source};
use crate::nodes::{self, PortType};
use crate::types::{Type, Value};
use petgraph::stable_graph::NodeIndex;
use serde::{Deserialize, Serialize};

/// Version of the JSON layout.
pub const FORMAT: u32 = 1;

#[derive(Serialize, Deserialize)]
struct JsonGraph {
    shadetree: u32,
    name: String,
    params: Vec<JsonParam>,
    nodes: Vec<JsonNode>,
    outputs: Vec<JsonOutput>,
}

#[derive(Serialize, Deserialize)]
struct JsonParam {
    name: String,
    #[serde(rename = "type")]
    ty: Type,
    default: Value,
}

#[derive(Serialize, Deserialize)]
#[serde(untagged)]
enum JsonNode {
    Param {
        param: String,
    },
    Op {
        node: String,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        label: Option<String>,
        generic: Type,
        #[serde(default)]
        entries: usize,
        inputs: Vec<JsonInput>,
    },
}

#[derive(Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
enum JsonInput {
    Const(Value),
    /// `[node index, output index]`
    From([usize; 2]),
}

#[derive(Serialize, Deserialize)]
struct JsonOutput {
    name: String,
    #[serde(rename = "type")]
    ty: Type,
    #[serde(flatten)]
    source: JsonInput,
}

pub fn to_json(g: &Graph) -> String {
    let index: std::collections::HashMap<NodeIndex, usize> = g
        .dag
        .node_indices()
        .enumerate()
        .map(|(i, n)| (n, i))
        .collect();
    let src = |s: &Source| match s {
        Source::Const(v) => JsonInput::Const(v.clone()),
        Source::Node(n, o) => JsonInput::From([index[n], *o as usize]),
    };
    let nodes = g
        .dag
        .node_indices()
        .map(|n| {
            let node = &g.dag[n];
            match &node.kind {
                NodeKind::Param(i) => JsonNode::Param {
                    param: g.params[*i].name.clone(),
                },
                NodeKind::Op(def) => JsonNode::Op {
                    node: def.name.to_string(),
                    label: node.label.clone(),
                    generic: node.generic,
                    entries: node.entries,
                    inputs: (0..node.inputs.len())
                        .map(|i| src(&g.input(n, i)))
                        .collect(),
                },
            }
        })
        .collect();
    let j = JsonGraph {
        shadetree: FORMAT,
        name: g.name.clone(),
        params: g
            .params
            .iter()
            .map(|p| JsonParam {
                name: p.name.clone(),
                ty: p.ty,
                default: p.default.clone(),
            })
            .collect(),
        nodes,
        outputs: g
            .outputs
            .iter()
            .map(|o| JsonOutput {
                name: o.name.clone(),
                ty: o.ty,
                source: src(&o.source),
            })
            .collect(),
    };
    serde_json::to_string_pretty(&j).expect("graph JSON serialises") + "\n"
}

/// Reads a graph written by [`to_json`]; the error says what is wrong and where in the JSON.
pub fn from_json(text: &str) -> Result<Graph, String> {
    let j: JsonGraph = serde_json::from_str(text).map_err(|e| e.to_string())?;
    if j.shadetree != FORMAT {
        return Err(format!(
            "graph format {} is not supported (expected {FORMAT})",
            j.shadetree
        ));
    }
    let mut g = Graph {
        name: j.name,
        ..Graph::default()
    };
    for p in j.params {
        let default = p
            .default
            .coerce(p.ty)
            .ok_or_else(|| format!("parameter `{}`: default is not a {}", p.name, p.ty))?;
        g.params.push(Param {
            name: p.name,
            ty: p.ty,
            default,
            span: None,
        });
    }
    let mut ids = Vec::new();
    let mut pending = Vec::new();
    for (k, n) in j.nodes.iter().enumerate() {
        let node = match n {
            JsonNode::Param { param } => {
                let i = g
                    .param(param)
                    .ok_or_else(|| format!("node {k}: no parameter `{param}`"))?;
                let ty = g.params[i].ty;
                Node {
                    kind: NodeKind::Param(i),
                    inputs: Vec::new(),
                    input_types: Vec::new(),
                    entries: 0,
                    generic: ty,
                    output_types: vec![ty],
                    span: None,
                    input_spans: Vec::new(),
                    label: Some(param.clone()),
                }
            }
            JsonNode::Op {
                node,
                label,
                generic,
                entries,
                inputs,
            } => {
                let def =
                    nodes::find(node).ok_or_else(|| format!("node {k}: unknown node `{node}`"))?;
                let fields = def.variadic.map_or(0, |v| v.fields.len());
                if def.variadic.is_none() && *entries > 0 {
                    return Err(format!("node {k}: `{node}` takes no entries"));
                }
                let want = def.inputs.len() + entries * fields;
                if inputs.len() != want {
                    return Err(format!(
                        "node {k}: `{node}` has {want} inputs, found {}",
                        inputs.len()
                    ));
                }
                let resolve = |t: PortType| match t {
                    PortType::Fixed(t) => t,
                    PortType::Generic => *generic,
                    PortType::Enum(_) => Type::Enum,
                };
                let ports = def.inputs.iter().chain(
                    (0..*entries).flat_map(|_| def.variadic.map_or(&[][..], |v| v.fields).iter()),
                );
                let input_types: Vec<Type> = ports.map(|p| resolve(p.ty)).collect();
                let mut node_inputs = Vec::new();
                for (i, inp) in inputs.iter().enumerate() {
                    match inp {
                        JsonInput::Const(v) => {
                            node_inputs.push(Input::Const(v.coerce(input_types[i]).ok_or_else(
                                || format!("node {k} input {i}: expected a {}", input_types[i]),
                            )?))
                        }
                        JsonInput::From([src, out]) => {
                            node_inputs.push(Input::Connected);
                            pending.push((k, i, *src, *out));
                        }
                    }
                }
                Node {
                    kind: NodeKind::Op(def),
                    inputs: node_inputs,
                    input_types,
                    entries: *entries,
                    generic: *generic,
                    output_types: def.outputs.iter().map(|o| resolve(o.ty)).collect(),
                    span: None,
                    input_spans: Vec::new(),
                    label: label.clone(),
                }
            }
        };
        ids.push(g.dag.add_node(node));
    }
    for (k, i, src, out) in pending {
        let &s = ids
            .get(src)
            .ok_or_else(|| format!("node {k} input {i}: no node {src}"))?;
        let ty = *g.dag[s]
            .output_types
            .get(out)
            .ok_or_else(|| format!("node {k} input {i}: node {src} has no output {out}"))?;
        if !ty.coerces_to(g.dag[ids[k]].input_types[i]) {
            return Err(format!(
                "node {k} input {i}: a {ty} does not fit a {}",
                g.dag[ids[k]].input_types[i]
            ));
        }
        g.dag.add_edge(
            s,
            ids[k],
            Edge {
                output: out as u16,
                input: i as u16,
            },
        );
    }
    if petgraph::algo::is_cyclic_directed(&g.dag) {
        return Err("the graph has a cycle".into());
    }
    for o in j.outputs {
        let source = match o.source {
            JsonInput::Const(v) => Source::Const(v),
            JsonInput::From([n, out]) => {
                let &s = ids
                    .get(n)
                    .ok_or_else(|| format!("output `{}`: no node {n}", o.name))?;
                if out >= g.dag[s].output_types.len() {
                    return Err(format!("output `{}`: node {n} has no output {out}", o.name));
                }
                Source::Node(s, out as u16)
            }
        };
        g.outputs.push(GraphOutput {
            name: o.name,
            ty: o.ty,
            source,
            span: None,
        });
    }
    Ok(g)
}
