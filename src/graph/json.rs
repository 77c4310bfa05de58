//! The graph as JSON (`shadetree graph FILE --format json`), and back.
//!
//! The JSON form is the shareable preset of a graph: nodes by registry name, constant inputs,
//! connections, parameters with defaults, outputs. Reading it back gives the same [`Graph`]
//! (round-trip tested). Reading looks names up in the registry and resolves references; the
//! graph then goes through [`validate`](super::validate) like every other. Errors point at the
//! JSON text (line:col, the offending object quoted) like `.shade` diagnostics.

use super::{
    port_type, ports_of, Edge, Graph, GraphOutput, Input, Node, NodeKind, Param, Source,
    MAX_ENTRIES,
};
use crate::lang::{Diagnostic, Diagnostics, FileId, Sources, Span};
use crate::nodes;
use crate::types::{Type, Value};
use petgraph::stable_graph::NodeIndex;
use serde::{Deserialize, Serialize};
use serde_json::value::RawValue;
use std::path::Path;

/// Version of the JSON layout.
pub const FORMAT: u32 = 1;

#[derive(Serialize)]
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

#[derive(Serialize)]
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

/// Reads a graph written by [`to_json`]; the error is the first diagnostic's message with its
/// line and column (for callers without a [`Sources`] to render against).
pub fn from_json(text: &str) -> Result<Graph, String> {
    let mut sources = Sources::default();
    read(&mut sources, Path::new("<json>"), text.to_string()).map_err(|d| {
        let d = d.iter().next().expect("an error has a diagnostic");
        match &d.primary {
            Some(l) => {
                let (line, col) = sources.get(l.span.file).line_col(l.span.start as usize);
                format!("{} at line {line} column {col}", d.message)
            }
            None => d.message.clone(),
        }
    })
}

/// Reads the graph JSON `text` of `path`, adding it to `sources` so errors can quote it.
pub fn read(sources: &mut Sources, path: &Path, text: String) -> Result<Graph, Diagnostics> {
    let file = sources.add_quote_only(path.to_path_buf(), text);
    let r = Reader {
        file,
        text: &sources.get(file).text,
    };
    let g = r.graph().map_err(|d| {
        let mut ds = Diagnostics::default();
        ds.push(d);
        ds
    })?;
    super::validate(&g)?;
    Ok(g)
}

/// The graph as read, with each array element still raw so its place in the text is known.
#[derive(Deserialize)]
struct RawGraph<'a> {
    shadetree: u32,
    name: String,
    #[serde(borrow)]
    params: Vec<&'a RawValue>,
    #[serde(borrow)]
    nodes: Vec<&'a RawValue>,
    #[serde(borrow)]
    outputs: Vec<&'a RawValue>,
}

/// One node as read: a parameter node (`param`) or an operation (`node`, `generic`, `inputs`).
#[derive(Deserialize)]
struct RawNode<'a> {
    param: Option<String>,
    node: Option<String>,
    label: Option<String>,
    generic: Option<Type>,
    #[serde(default)]
    entries: usize,
    #[serde(borrow)]
    inputs: Option<Vec<&'a RawValue>>,
}

struct Reader<'t> {
    file: FileId,
    text: &'t str,
}

/// What an error in one part of the file is about, for its message and hint.
type Fault = (&'static str, String, String);

impl<'t> Reader<'t> {
    /// Where `raw` (a slice of the text) is.
    fn span(&self, raw: &RawValue) -> Span {
        let start = raw.get().as_ptr() as usize - self.text.as_ptr() as usize;
        Span::new(self.file, start, start + raw.get().len())
    }

    /// The first line of `raw`, to point at an object without underlining all of it.
    fn head(&self, raw: &RawValue) -> Span {
        let s = self.span(raw);
        let len = raw.get().find('\n').unwrap_or(raw.get().len()).max(1);
        Span::new(self.file, s.start as usize, s.start as usize + len)
    }

    /// The line of `raw` where `"key"` is written (its first line if there is none), to point
    /// at the field a message is about.
    fn field(&self, raw: &RawValue, key: &str) -> Span {
        let text = raw.get();
        let Some(at) = text.find(&format!("\"{key}\"")) else {
            return self.head(raw);
        };
        let len = text[at..].find(['\n', ',', '}']).unwrap_or(text.len() - at);
        let start = self.span(raw).start as usize + at;
        Span::new(self.file, start, start + len.max(1))
    }

    fn error(&self, (code, message, hint): Fault, span: Span, label: &str) -> Diagnostic {
        Diagnostic::error(code, message).at(span, label).hint(hint)
    }

    /// A serde error inside `part` (the whole text when `None`), located by its line and column.
    fn syntax(&self, e: serde_json::Error, part: Option<&RawValue>) -> Diagnostic {
        let base = part.map_or(0, |p| self.span(p).start as usize);
        let within = part.map_or(self.text, |p| p.get());
        let at = base + offset_of(within, e.line(), e.column());
        let message = e.to_string();
        let message = message
            .rsplit_once(" at line ")
            .map_or(message.as_str(), |(m, _)| m)
            .to_string();
        let end = (at + 1).min(self.text.len()).max(at);
        Diagnostic::error("E0290", format!("graph JSON: {message}"))
            .at(Span::new(self.file, at, end), "here")
            .hint("the file must be a graph written by `shadetree graph FILE --format json`")
    }

    fn parse<T: Deserialize<'t>>(&self, raw: &'t RawValue) -> Result<T, Diagnostic> {
        serde_json::from_str(raw.get()).map_err(|e| self.syntax(e, Some(raw)))
    }

    fn graph(&self) -> Result<Graph, Diagnostic> {
        let j: RawGraph = serde_json::from_str(self.text).map_err(|e| self.syntax(e, None))?;
        if j.shadetree != FORMAT {
            let at = self.text.find("\"shadetree\"").unwrap_or(0);
            return Err(self.error(
                (
                    "E0291",
                    format!(
                        "graph format {} is not supported (expected {FORMAT})",
                        j.shadetree
                    ),
                    "write the graph again with this version of shadetree".into(),
                ),
                Span::new(self.file, at, at + "\"shadetree\"".len()),
                "this version",
            ));
        }
        let mut g = Graph {
            name: j.name,
            ..Graph::default()
        };
        for &raw in &j.params {
            let p: JsonParam = self.parse(raw)?;
            self.finite(&p.default, raw)?;
            g.params.push(Param {
                default: p.default.coerce(p.ty).unwrap_or(p.default),
                name: p.name,
                ty: p.ty,
                span: Some(self.head(raw)),
            });
        }
        let mut pending = Vec::new();
        for (k, &raw) in j.nodes.iter().enumerate() {
            let node = self.node(&g, k, raw, &mut pending)?;
            g.dag.add_node(node);
        }
        let count = g.dag.node_count();
        for (k, i, [src, out], raw) in pending {
            if src >= count {
                return Err(self.no_node(format!("node {k} input {i}"), src, count, raw));
            }
            let (output, input) = (out.min(u16::MAX as usize) as u16, i as u16);
            g.dag.add_edge(
                NodeIndex::new(src),
                NodeIndex::new(k),
                Edge { output, input },
            );
        }
        for &raw in &j.outputs {
            let o: JsonOutput = self.parse(raw)?;
            let source = match o.source {
                JsonInput::Const(v) => {
                    self.finite(&v, raw)?;
                    Source::Const(v)
                }
                JsonInput::From([n, _]) if n >= count => {
                    return Err(self.no_node(format!("output `{}`", o.name), n, count, raw));
                }
                JsonInput::From([n, out]) => {
                    Source::Node(NodeIndex::new(n), out.min(u16::MAX as usize) as u16)
                }
            };
            g.outputs.push(GraphOutput {
                name: o.name,
                ty: o.ty,
                source,
                span: Some(self.head(raw)),
            });
        }
        Ok(g)
    }

    fn no_node(&self, what: String, n: usize, count: usize, raw: &RawValue) -> Diagnostic {
        self.error(
            (
                "E0293",
                format!("{what}: no node {n}"),
                format!("nodes are numbered from 0; this graph has {count}"),
            ),
            self.span(raw),
            "reads a node that does not exist",
        )
    }

    /// A constant that must be a finite number where it is one.
    fn finite(&self, v: &Value, raw: &RawValue) -> Result<(), Diagnostic> {
        match v.components() {
            Some(c) if c.iter().any(|x| !x.is_finite()) => Err(self.error(
                (
                    "E0294",
                    format!("{v} is not a finite number"),
                    "numbers in a graph must fit a 32-bit float".into(),
                ),
                self.span(raw),
                "out of range",
            )),
            _ => Ok(()),
        }
    }

    /// Node `k`; its connected inputs are queued in `pending` until every node exists.
    fn node(
        &self,
        g: &Graph,
        k: usize,
        raw: &'t RawValue,
        pending: &mut Vec<(usize, usize, [usize; 2], &'t RawValue)>,
    ) -> Result<Node, Diagnostic> {
        let n: RawNode = self.parse(raw)?;
        if let Some(param) = n.param {
            let Some(i) = g.param(&param) else {
                let names: Vec<&str> = g.params.iter().map(|p| p.name.as_str()).collect();
                return Err(self.error(
                    (
                        "E0292",
                        format!("node {k}: no parameter `{param}`"),
                        format!("the graph's parameters are {}", names.join(", ")),
                    ),
                    self.field(raw, "param"),
                    "unknown parameter",
                ));
            };
            let ty = g.params[i].ty;
            return Ok(Node {
                kind: NodeKind::Param(i),
                inputs: Vec::new(),
                input_types: Vec::new(),
                entries: 0,
                generic: ty,
                output_types: vec![ty],
                span: Some(self.head(raw)),
                input_spans: Vec::new(),
                label: Some(param),
            });
        }
        let (Some(name), Some(generic), Some(inputs)) = (n.node, n.generic, n.inputs) else {
            return Err(self.error(
                (
                    "E0292",
                    format!("node {k}: expected `param`, or `node`, `generic` and `inputs`"),
                    "a node is {\"param\": NAME} or {\"node\": NAME, \"generic\": TYPE, \"inputs\": [...]}".into(),
                ),
                self.head(raw),
                "not a node",
            ));
        };
        let Some(def) = nodes::find(&name) else {
            let hint = super::build::did_you_mean(&name, super::build::node_names())
                .unwrap_or_else(|| "`shadetree nodes` lists every node".into());
            return Err(self.error(
                ("E0292", format!("node {k}: unknown node `{name}`"), hint),
                self.field(raw, "node"),
                "not a node",
            ));
        };
        let too_many = if n.entries > MAX_ENTRIES {
            Some((format!("{} entries", n.entries), MAX_ENTRIES, "entries"))
        } else if inputs.len() > u16::MAX as usize {
            Some((
                format!("{} inputs", inputs.len()),
                u16::MAX as usize,
                "inputs",
            ))
        } else {
            None
        };
        if let Some((given, most, field)) = too_many {
            return Err(self.error(
                (
                    "E0292",
                    format!("node {k}: {given}; a node takes at most {most}"),
                    "sample the curve more coarsely, or read it from an image".into(),
                ),
                self.field(raw, field),
                "too many",
            ));
        }
        let types: Vec<Type> = ports_of(def, n.entries)
            .map(|p| port_type(p.ty, generic))
            .collect();
        let mut node_inputs = Vec::with_capacity(inputs.len());
        let mut spans = Vec::with_capacity(inputs.len());
        for (i, &raw_input) in inputs.iter().enumerate() {
            spans.push(Some(self.span(raw_input)));
            match self.parse(raw_input)? {
                JsonInput::Const(v) => {
                    self.finite(&v, raw_input)?;
                    let v = types.get(i).and_then(|t| v.coerce(*t)).unwrap_or(v);
                    node_inputs.push(Input::Const(v));
                }
                JsonInput::From(from) => {
                    node_inputs.push(Input::Connected);
                    pending.push((k, i, from, raw_input));
                }
            }
        }
        Ok(Node {
            kind: NodeKind::Op(def),
            inputs: node_inputs,
            input_types: types,
            entries: n.entries,
            generic,
            output_types: def
                .outputs
                .iter()
                .map(|o| port_type(o.ty, generic))
                .collect(),
            span: Some(self.head(raw)),
            input_spans: spans,
            label: n.label,
        })
    }
}

/// The byte offset of 1-based `line` and `column` (serde_json's) in `text`.
fn offset_of(text: &str, line: usize, column: usize) -> usize {
    if line == 0 {
        return 0;
    }
    let start: usize = text
        .split_inclusive('\n')
        .take(line - 1)
        .map(str::len)
        .sum();
    (start + column.saturating_sub(1)).min(text.len())
}
