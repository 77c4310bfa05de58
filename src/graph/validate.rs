//! The rules every [`Graph`] keeps, checked in one place that every producer of a graph goes
//! through (the builder, JSON import), so the compiler can rely on them:
//!
//! - each parameter's default is of its type, and its node says so;
//! - each operation node has the inputs its definition and entry count call for, typed as
//!   its ports resolve, and outputs typed the same way;
//! - each input is a constant of its type or connected by exactly one edge from an existing
//!   output whose type coerces to it;
//! - each graph output reads an existing node output (or a constant) of a type that fits;
//! - there is no cycle.
//!
//! Errors name the node by index and registry name, the input by port name, and point at the
//! node where it has a span (a `.shade` call or a JSON object).

use super::{dot::port_label, port_type, ports_of, Graph, Input, NodeKind, Source};
use crate::lang::{Diagnostic, Diagnostics, Span};
use crate::types::Type;
use petgraph::stable_graph::NodeIndex;
use petgraph::visit::EdgeRef;
use petgraph::Direction;

/// Checks `g` against the graph rules; every broken rule is one error.
pub fn validate(g: &Graph) -> Result<(), Diagnostics> {
    let mut diags = Diagnostics::default();
    for (i, p) in g.params.iter().enumerate() {
        if p.default.coerce(p.ty).is_none() {
            let mut d = Diagnostic::error(
                "E0280",
                format!(
                    "parameter `{}`: the default {} is not a {}",
                    p.name, p.default, p.ty
                ),
            )
            .hint(format!("give parameter {i} a {} default", p.ty));
            if let Some(s) = p.span {
                d = d.at(s, "this default");
            }
            diags.push(d);
        }
    }
    for n in g.dag.node_indices() {
        node_rules(g, n, &mut diags);
    }
    for o in &g.outputs {
        output_rules(g, o, &mut diags);
    }
    if let Err(c) = petgraph::algo::toposort(&g.dag, None) {
        diags.push(located(
            Diagnostic::error(
                "E0289",
                format!(
                    "the graph has a cycle through {}",
                    node_name(g, c.node_id())
                ),
            )
            .hint("a shading network is acyclic: no node may depend on its own output"),
            g.dag[c.node_id()].span,
            "part of a cycle",
        ));
    }
    if diags.has_errors() {
        Err(diags)
    } else {
        Ok(())
    }
}

/// `node 3 (`ramp`)`, or `node 0 (parameter `scale`)`.
fn node_name(g: &Graph, n: NodeIndex) -> String {
    match g.dag[n].kind {
        NodeKind::Op(def) => format!("node {} (`{}`)", n.index(), def.name),
        NodeKind::Param(i) => match g.params.get(i) {
            Some(p) => format!("node {} (parameter `{}`)", n.index(), p.name),
            None => format!("node {} (parameter {i})", n.index()),
        },
    }
}

fn located(d: Diagnostic, span: Option<Span>, label: &str) -> Diagnostic {
    match span {
        Some(s) => d.at(s, label),
        None => d,
    }
}

fn node_rules(g: &Graph, n: NodeIndex, diags: &mut Diagnostics) {
    let node = &g.dag[n];
    let err = |code, message: String, hint: String| {
        located(
            Diagnostic::error(code, message).hint(hint),
            node.span,
            "this node",
        )
    };
    let def = match node.kind {
        NodeKind::Param(i) => {
            match g.params.get(i) {
                None => diags.push(err(
                    "E0281",
                    format!("{}: there is no parameter {i}", node_name(g, n)),
                    format!("the graph has {} parameters", g.params.len()),
                )),
                Some(p) if node.output_types != [p.ty] => diags.push(err(
                    "E0281",
                    format!("{}: its output is not a {}", node_name(g, n), p.ty),
                    "a parameter node has one output, of its parameter's type".into(),
                )),
                Some(_) => {}
            }
            return;
        }
        NodeKind::Op(def) => def,
    };
    if def.variadic.is_none() && node.entries > 0 {
        diags.push(err(
            "E0282",
            format!("{}: `{}` takes no entries", node_name(g, n), def.name),
            "set `entries` to 0".into(),
        ));
        return;
    }
    let want: Vec<Type> = ports_of(def, node.entries)
        .map(|p| port_type(p.ty, node.generic))
        .collect();
    if node.inputs.len() != want.len() || node.input_types.len() != want.len() {
        let entries = match def.variadic {
            Some(v) => format!(" with {} {}", node.entries, v.name),
            None => String::new(),
        };
        diags.push(err(
            "E0283",
            format!(
                "{}{entries} has {} inputs, found {}",
                node_name(g, n),
                want.len(),
                node.inputs.len()
            ),
            format!("`shadetree nodes {}` lists its ports", def.name),
        ));
        return;
    }
    let outs: Vec<Type> = def
        .outputs
        .iter()
        .map(|o| port_type(o.ty, node.generic))
        .collect();
    if node.output_types != outs {
        diags.push(err(
            "E0284",
            format!(
                "{}: outputs typed {:?}, expected {:?} for generic {}",
                node_name(g, n),
                node.output_types,
                outs,
                node.generic
            ),
            "output types follow the node's definition and its generic type".into(),
        ));
    }
    for (i, (inp, &ty)) in node.inputs.iter().zip(&want).enumerate() {
        input_rules(g, n, i, inp, ty, diags);
    }
}

/// Input `i` of `n`: its recorded type, its constant or its one edge.
fn input_rules(g: &Graph, n: NodeIndex, i: usize, inp: &Input, ty: Type, diags: &mut Diagnostics) {
    let node = &g.dag[n];
    let span = node.input_spans.get(i).copied().flatten().or(node.span);
    let what = format!("{} input `{}`", node_name(g, n), port_label(g, n, i));
    let mut err = |code, message: String, hint: &str| {
        diags.push(located(
            Diagnostic::error(code, message).hint(hint),
            span,
            "here",
        ));
    };
    if node.input_types[i] != ty {
        err(
            "E0285",
            format!(
                "{what} is typed {}, its port is {}",
                node.input_types[i], ty
            ),
            "input types follow the port and the node's generic type",
        );
    }
    let edges: Vec<_> = g
        .dag
        .edges_directed(n, Direction::Incoming)
        .filter(|e| e.weight().input as usize == i)
        .collect();
    match inp {
        Input::Const(v) if v.coerce(ty).is_none() => err(
            "E0286",
            format!("{what}: {v} is not a {ty}"),
            "give a constant of the port's type, or connect it",
        ),
        Input::Const(_) if !edges.is_empty() => err(
            "E0287",
            format!("{what} is a constant but also connected"),
            "an input is either a constant or connected, not both",
        ),
        Input::Connected if edges.len() != 1 => err(
            "E0287",
            format!("{what} is connected by {} edges", edges.len()),
            "a connected input reads exactly one output",
        ),
        Input::Connected => {
            let e = edges[0];
            let src = &g.dag[e.source()];
            match src.output_types.get(e.weight().output as usize) {
                None => err(
                    "E0288",
                    format!(
                        "{what} reads output {} of {}, which has {}",
                        e.weight().output,
                        node_name(g, e.source()),
                        src.output_types.len()
                    ),
                    "connect an output the node has",
                ),
                Some(t) if !t.coerces_to(ty) => err(
                    "E0286",
                    format!(
                        "{what}: a {t} from {} does not fit a {ty}",
                        node_name(g, e.source())
                    ),
                    "connect an output of the input's type",
                ),
                Some(_) => {}
            }
        }
        Input::Const(_) => {}
    }
}

fn output_rules(g: &Graph, o: &super::GraphOutput, diags: &mut Diagnostics) {
    let fault = match &o.source {
        Source::Const(v) if v.coerce(o.ty).is_none() => Some(format!("{v} is not a {}", o.ty)),
        Source::Const(_) => None,
        Source::Node(n, i) => match g
            .dag
            .node_weight(*n)
            .map(|w| w.output_types.get(*i as usize))
        {
            None => Some(format!("it reads node {}, which does not exist", n.index())),
            Some(None) => Some(format!("{} has no output {i}", node_name(g, *n))),
            Some(Some(t)) if !t.coerces_to(o.ty) => Some(format!(
                "a {t} from {} does not fit a {}",
                node_name(g, *n),
                o.ty
            )),
            Some(Some(_)) => None,
        },
    };
    if let Some(f) = fault {
        diags.push(located(
            Diagnostic::error("E0288", format!("output `{}`: {f}", o.name))
                .hint("an output reads an existing node output, or a constant, of its type"),
            o.span,
            "this output",
        ));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph::{Edge, GraphOutput, Node, Param};
    use crate::nodes;
    use crate::types::Value;

    fn op(name: &str, inputs: Vec<Input>, generic: Type) -> Node {
        let def = nodes::find(name).unwrap();
        Node {
            kind: NodeKind::Op(def),
            input_types: ports_of(def, 0).map(|p| port_type(p.ty, generic)).collect(),
            inputs,
            entries: 0,
            generic,
            output_types: def
                .outputs
                .iter()
                .map(|o| port_type(o.ty, generic))
                .collect(),
            span: None,
            input_spans: Vec::new(),
            label: None,
        }
    }

    fn codes(g: &Graph) -> Vec<(&'static str, String)> {
        match validate(g) {
            Ok(()) => Vec::new(),
            Err(d) => d.iter().map(|d| (d.code, d.message.clone())).collect(),
        }
    }

    fn out(name: &str, ty: Type, source: Source) -> GraphOutput {
        GraphOutput {
            name: name.into(),
            ty,
            source,
            span: None,
        }
    }

    /// `a = 1 + 2; b = a * a` with output `b`.
    fn good() -> (Graph, NodeIndex, NodeIndex) {
        let mut g = Graph::default();
        let c = |x: f32| Input::Const(Value::Float(x));
        let a = g.dag.add_node(op("add", vec![c(1.0), c(2.0)], Type::Float));
        let b = g.dag.add_node(op(
            "mul",
            vec![Input::Connected, Input::Connected],
            Type::Float,
        ));
        g.dag.add_edge(
            a,
            b,
            Edge {
                output: 0,
                input: 0,
            },
        );
        g.dag.add_edge(
            a,
            b,
            Edge {
                output: 0,
                input: 1,
            },
        );
        g.outputs.push(out("b", Type::Float, Source::Node(b, 0)));
        (g, a, b)
    }

    #[test]
    fn a_well_formed_graph_passes() {
        assert_eq!(codes(&good().0), vec![]);
    }

    #[test]
    fn a_wrong_typed_edge_is_refused() {
        let (mut g, _, b) = good();
        // A colour output feeding a float input of `mul` (generic float).
        let col = g.dag.add_node(op(
            "rgb",
            vec![Input::Const(Value::Float(1.0)); 3],
            Type::Float,
        ));
        let e = g.dag.edge_indices().find(|&e| g.dag[e].input == 0).unwrap();
        g.dag.remove_edge(e);
        g.dag.add_edge(
            col,
            b,
            Edge {
                output: 0,
                input: 0,
            },
        );
        assert_eq!(
            codes(&g),
            vec![(
                "E0286",
                "node 1 (`mul`) input `a`: a color from node 2 (`rgb`) does not fit a float".into()
            )]
        );
    }

    #[test]
    fn a_connected_input_without_an_edge_is_refused() {
        let (mut g, a, b) = good();
        let e = g.dag.find_edge(a, b).unwrap();
        let input = g.dag[e].input;
        g.dag.remove_edge(e);
        let port = if input == 0 { "a" } else { "b" };
        assert_eq!(
            codes(&g),
            vec![(
                "E0287",
                format!("node 1 (`mul`) input `{port}` is connected by 0 edges")
            )]
        );
    }

    #[test]
    fn a_missing_input_is_refused() {
        let (mut g, a, _) = good();
        g.dag[a].inputs.pop();
        g.dag[a].input_types.pop();
        assert_eq!(
            codes(&g),
            vec![("E0283", "node 0 (`add`) has 2 inputs, found 1".into())]
        );
    }

    #[test]
    fn a_cycle_is_refused() {
        let (mut g, a, b) = good();
        g.dag[a].inputs[0] = Input::Connected;
        g.dag.add_edge(
            b,
            a,
            Edge {
                output: 0,
                input: 0,
            },
        );
        let c = codes(&g);
        assert_eq!(c.len(), 1, "{c:?}");
        assert_eq!(c[0].0, "E0289");
        assert!(
            c[0].1.starts_with("the graph has a cycle through node "),
            "{c:?}"
        );
    }

    #[test]
    fn an_output_of_a_missing_node_and_a_bad_default_are_refused() {
        let (mut g, _, b) = good();
        g.outputs.push(out("x", Type::Float, Source::Node(b, 3)));
        g.params.push(Param {
            name: "p".into(),
            ty: Type::Float,
            default: Value::String("no".into()),
            span: None,
        });
        assert_eq!(
            codes(&g),
            vec![
                (
                    "E0280",
                    "parameter `p`: the default \"no\" is not a float".into()
                ),
                ("E0288", "output `x`: node 1 (`mul`) has no output 3".into()),
            ]
        );
    }
}
