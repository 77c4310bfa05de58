//! Pass 3: dead-node removal. Only runtime nodes some output needs become instructions.

use super::fold::{Done, Folded};
use crate::graph::{Graph, Source};
use petgraph::stable_graph::NodeIndex;
use std::collections::HashSet;

/// The runtime nodes the graph's outputs read, directly or through other runtime nodes.
pub(super) fn live(g: &Graph, done: &Folded) -> HashSet<NodeIndex> {
    let mut needed = HashSet::new();
    let mut stack: Vec<NodeIndex> = g
        .outputs
        .iter()
        .filter_map(|o| match o.source {
            Source::Node(n, _) => Some(n),
            _ => None,
        })
        .collect();
    while let Some(n) = stack.pop() {
        if !matches!(done[&n], Done::Runtime) || !needed.insert(n) {
            continue;
        }
        for i in 0..g.dag[n].inputs.len() {
            if let Some((src, _)) = g.source(n, i) {
                stack.push(src);
            }
        }
    }
    needed
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph::compile::fold::fold;
    use crate::graph::compile::tests::{graph_of, labelled};
    use crate::lang::Diagnostics;
    use crate::nodes::BuildEnv;

    #[test]
    fn a_node_no_output_reads_is_dropped() {
        let g = graph_of(
            "shader s() { let u = uv().x; let _unused = u * 3.0; let used = u + 1.0; out float o = used; }",
        );
        let order = petgraph::algo::toposort(&g.dag, None).unwrap();
        let done = fold(
            &g,
            &order,
            &[],
            BuildEnv::unrestricted(),
            &mut Diagnostics::default(),
        );
        let live = live(&g, &done);
        assert!(live.contains(&labelled(&g, "used")));
        assert!(live.contains(&labelled(&g, "u")));
        assert!(!live.contains(&labelled(&g, "_unused")));
        // uv, its split, `used`: three instructions.
        assert_eq!(live.len(), 3);
    }
}
