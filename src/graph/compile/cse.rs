//! Pass 0: common subexpressions. Two nodes of the same kind with the same inputs compute the
//! same value at every hit, so the second is dropped and its readers read the first. A look
//! written as nine tones in a lit ramp and again in a shadowed one then computes the darkest
//! tone once for both ramps and the chain terms that reuse it (and, through the shared blocks
//! of [`blocks`](super::blocks), only when one of them asks). Nodes that trace rays are left
//! alone: the context caches those per hit already.

use crate::graph::{Graph, Input, NodeKind, Source};
use petgraph::stable_graph::NodeIndex;
use petgraph::visit::EdgeRef;
use petgraph::Direction;
use std::borrow::Cow;
use std::collections::HashMap;

/// `g` with every repeated node merged into its first occurrence (in topological order), or
/// `g` itself when nothing repeats.
pub(super) fn merged<'g>(g: &'g Graph, order: &[NodeIndex]) -> Cow<'g, Graph> {
    let mut first: HashMap<String, NodeIndex> = HashMap::new();
    let mut into: HashMap<NodeIndex, NodeIndex> = HashMap::new();
    for &n in order {
        if let Some(key) = key(g, n, &into) {
            let &mut kept = first.entry(key).or_insert(n);
            if kept != n {
                into.insert(n, kept);
            }
        }
    }
    if into.is_empty() {
        return Cow::Borrowed(g);
    }
    let mut out = g.clone();
    // In order, so the readers' edges (and with them the blocks' numbering) are the same at
    // every compilation.
    let mut moves: Vec<(NodeIndex, NodeIndex)> = into.iter().map(|(&a, &b)| (a, b)).collect();
    moves.sort_unstable();
    for (gone, kept) in moves {
        let readers: Vec<_> = (out.dag.edges_directed(gone, Direction::Outgoing))
            .map(|e| (e.target(), *e.weight()))
            .collect();
        for (reader, edge) in readers {
            out.dag.add_edge(kept, reader, edge);
        }
        out.dag.remove_node(gone);
    }
    let moved = |s: &mut Source| {
        if let Source::Node(n, _) = s {
            if let Some(&kept) = into.get(n) {
                *n = kept;
            }
        }
    };
    out.outputs.iter_mut().for_each(|o| moved(&mut o.source));
    out.bindings.iter_mut().for_each(|b| moved(&mut b.source));
    Cow::Owned(out)
}

/// What makes `n`'s value: its kind, resolved types and every input (a constant, or the
/// output it reads, with the readers' sources already merged). None for a node never merged.
fn key(g: &Graph, n: NodeIndex, into: &HashMap<NodeIndex, NodeIndex>) -> Option<String> {
    let node = &g.dag[n];
    let NodeKind::Op(def) = node.kind else {
        return None;
    };
    if !def.services.is_empty() {
        return None;
    }
    let mut key = format!(
        "{} {} {:?} {:?}",
        def.name, node.entries, node.generic, node.input_types
    );
    for (i, input) in node.inputs.iter().enumerate() {
        // Debug prints floats exactly (shortest round trip), so equal text is an equal value.
        match input {
            Input::Const(v) => key.push_str(&format!(" c{v:?}")),
            Input::Connected => {
                let (src, o) = g.source(n, i)?;
                let src = into.get(&src).copied().unwrap_or(src);
                key.push_str(&format!(" n{}.{o}", src.index()));
            }
        }
    }
    Some(key)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph::compile::tests::graph_of;

    fn merged_count(src: &str) -> (usize, usize) {
        let g = graph_of(src);
        let order = petgraph::algo::toposort(&g.dag, None).unwrap();
        let m = merged(&g, &order);
        (g.dag.node_count(), m.dag.node_count())
    }

    #[test]
    fn a_repeated_expression_is_computed_once_and_its_readers_read_the_first() {
        // uv, its split .x and `* 2.0` are written twice: three nodes go, the add keeps both
        // of its inputs (now the same node's output).
        let (before, after) =
            merged_count("shader s() { out float o = uv().x * 2.0 + uv().x * 2.0; }");
        assert_eq!(before - after, 3);
        let g = graph_of("shader s() { out float o = uv().x * 2.0 + uv().x * 2.0; }");
        let order = petgraph::algo::toposort(&g.dag, None).unwrap();
        let m = merged(&g, &order);
        let add = m
            .dag
            .node_indices()
            .find(|&n| m.dag[n].name() == "add")
            .unwrap();
        assert_eq!(m.source(add, 0), m.source(add, 1));
    }

    #[test]
    fn different_constants_and_ray_traced_services_are_not_merged() {
        assert_eq!(
            merged_count("shader s() { out float o = uv().x * 2.0 + uv().x * 3.0; }"),
            (7, 5),
            "only uv and its split repeat"
        );
        let (before, after) = merged_count("shader s() { out float o = shadow() + shadow(); }");
        assert_eq!(before, after);
    }
}
