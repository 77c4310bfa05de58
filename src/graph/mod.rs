//! The shading graph: a petgraph DAG of typed node instances built from the AST.
//!
//! Parameters stay nodes ([`NodeKind::Param`]) so a graph can be exported, shared as a preset
//! and re-compiled with other values; [`compile`] substitutes them, folds constants and lays
//! out the flat [`Program`](crate::eval::Program).
//!
//! Invariant: a `Graph` is well typed. Every input is either a constant of the port's type or
//! connected by exactly one edge from an output whose type coerces to it.

mod build;
mod check;
mod compile;
mod dot;
// `given`, `reference` and `test` are named by callers: their functions read best qualified
// (`given::context`, `reference::port_type` beside this module's `port_type`, `test::run_file`).
pub mod given;
mod json;
mod library;
mod load;
mod order;
mod preset;
pub mod reference;
pub mod test;
mod validate;
mod view;

use crate::lang::Span;
use crate::nodes::{NodeDef, Port, PortType};
use crate::types::{Type, Value};
use petgraph::stable_graph::{NodeIndex, StableDiGraph};
use petgraph::visit::{EdgeRef, IntoEdgeReferences};
use petgraph::Direction;

pub use build::{build_shader, did_you_mean, node_names, signature};
pub use check::{check_graph_file, check_path};
pub use compile::{compile, CompileOptions};
pub use dot::to_dot;
pub use json::{from_json, read as read_json, to_json};
pub use library::Library;
pub use load::{apply_sets, folder_of, load, load_text, open, LoadError, Loaded, Sets};
pub use preset::Preset;
pub use validate::validate;
pub use view::{view, viewables, ViewKind, Viewable};

/// The type a port of `ty` has in a node whose generic ports resolved to `generic`.
pub fn port_type(ty: PortType, generic: Type) -> Type {
    match ty {
        PortType::Fixed(t) => t,
        PortType::Generic => generic,
        PortType::Enum(_) => Type::Enum,
    }
}

/// The ports of a node of `def` with `entries` variadic entries, in flattened input order
/// (fixed ports, then each entry's fields).
pub fn ports_of(def: &NodeDef, entries: usize) -> impl Iterator<Item = &Port> + '_ {
    let fields = def.variadic.map_or(&[][..], |v| v.fields);
    def.inputs
        .iter()
        .chain((0..entries).flat_map(move |_| fields.iter()))
}

/// The port behind flattened input `i` of a node of `def`.
pub fn port_at(def: &NodeDef, i: usize) -> &Port {
    let fixed = def.inputs.len();
    if i < fixed {
        return &def.inputs[i];
    }
    let v = def
        .variadic
        .expect("inputs past the fixed ports are variadic");
    &v.fields[(i - fixed) % v.fields.len()]
}

#[derive(Clone, Debug, PartialEq)]
pub enum NodeKind {
    Op(&'static NodeDef),
    /// The graph's exposed input number `i` ([`Graph::params`]).
    Param(usize),
}

/// One input of a node: a constant, or connected by an edge (see [`Graph::source`]).
#[derive(Clone, Debug, PartialEq)]
pub enum Input {
    Const(Value),
    Connected,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Node {
    pub kind: NodeKind,
    /// Inputs in flattened port order (fixed ports, then variadic entries' fields).
    pub inputs: Vec<Input>,
    /// Resolved type of each input.
    pub input_types: Vec<Type>,
    /// Number of variadic entries.
    pub entries: usize,
    /// The type the node's generic ports resolved to.
    pub generic: Type,
    pub output_types: Vec<Type>,
    /// Where the node was written, and where each argument was (for compile-time errors).
    pub span: Option<Span>,
    pub input_spans: Vec<Option<Span>>,
    /// The `let` name that bound it, for pictures and debugging.
    pub label: Option<String>,
}

impl Node {
    pub fn name(&self) -> &'static str {
        match &self.kind {
            NodeKind::Op(d) => d.name,
            NodeKind::Param(_) => "param",
        }
    }
}

/// Most entries one ramp-like node takes: far beyond any hand-drawn curve, and it keeps every
/// port index of a node within the 16-bit fields of [`Edge`].
pub const MAX_ENTRIES: usize = 4096;

/// Which output feeds which input.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Edge {
    pub output: u16,
    pub input: u16,
}

/// A value in the graph: a node's output or a constant.
#[derive(Clone, Debug, PartialEq)]
pub enum Source {
    Node(NodeIndex, u16),
    Const(Value),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    pub name: String,
    pub ty: Type,
    pub default: Value,
    pub span: Option<Span>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct GraphOutput {
    pub name: String,
    pub ty: Type,
    pub source: Source,
    pub span: Option<Span>,
}

/// A `let` of the shader's own body and the value it names (for viewing intermediate values;
/// bindings inside inlined node groups are not listed).
#[derive(Clone, Debug, PartialEq)]
pub struct Binding {
    pub name: String,
    pub ty: Type,
    pub source: Source,
}

#[derive(Clone, Debug, Default)]
pub struct Graph {
    /// The shader's name.
    pub name: String,
    pub dag: StableDiGraph<Node, Edge>,
    pub params: Vec<Param>,
    pub outputs: Vec<GraphOutput>,
    /// The top-level `let` bindings in build order (empty for a graph read from JSON).
    pub bindings: Vec<Binding>,
}

impl Graph {
    /// The output feeding input `input` of `node`, if connected.
    pub fn source(&self, node: NodeIndex, input: usize) -> Option<(NodeIndex, u16)> {
        self.dag
            .edges_directed(node, Direction::Incoming)
            .find(|e| e.weight().input as usize == input)
            .map(|e| (e.source(), e.weight().output))
    }

    /// The value at input `input` of `node`.
    pub fn input(&self, node: NodeIndex, input: usize) -> Source {
        match &self.dag[node].inputs[input] {
            Input::Const(v) => Source::Const(v.clone()),
            Input::Connected => {
                let (n, o) = self
                    .source(node, input)
                    .expect("a connected input has an edge (graph invariant)");
                Source::Node(n, o)
            }
        }
    }

    pub fn param(&self, name: &str) -> Option<usize> {
        self.params.iter().position(|p| p.name == name)
    }

    /// Number of operation nodes (parameters excluded).
    pub fn op_count(&self) -> usize {
        self.dag
            .node_weights()
            .filter(|n| matches!(n.kind, NodeKind::Op(_)))
            .count()
    }
}

/// Structural equality: same nodes in the same order with the same connections. Spans are
/// ignored (a graph read back from JSON has none).
impl PartialEq for Graph {
    fn eq(&self, other: &Graph) -> bool {
        let strip = |n: &Node| Node {
            span: None,
            input_spans: Vec::new(),
            ..n.clone()
        };
        let nodes = |g: &Graph| -> Vec<(NodeIndex, Node)> {
            g.dag
                .node_indices()
                .map(|i| (i, strip(&g.dag[i])))
                .collect()
        };
        let edges = |g: &Graph| -> Vec<(NodeIndex, NodeIndex, Edge)> {
            let mut e: Vec<_> = g
                .dag
                .edge_references()
                .map(|e| (e.source(), e.target(), *e.weight()))
                .collect();
            e.sort_by_key(|(s, t, w)| (t.index(), w.input, s.index()));
            e
        };
        let params = |g: &Graph| -> Vec<Param> {
            g.params
                .iter()
                .map(|p| Param {
                    span: None,
                    ..p.clone()
                })
                .collect()
        };
        let outputs = |g: &Graph| -> Vec<GraphOutput> {
            g.outputs
                .iter()
                .map(|o| GraphOutput {
                    span: None,
                    ..o.clone()
                })
                .collect()
        };
        self.name == other.name
            && nodes(self) == nodes(other)
            && edges(self) == edges(other)
            && params(self) == params(other)
            && outputs(self) == outputs(other)
    }
}
