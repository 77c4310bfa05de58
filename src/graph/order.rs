//! Graph orderings that keep their own stack: a file may hold 100,000 chained bindings, and a
//! recursive search would overflow the thread's stack long before the heap runs out.

use petgraph::visit::{IntoNeighbors, IntoNodeIdentifiers, NodeIndexable};

/// The strongly connected components of `g` in postorder (reverse topological order), as
/// Tarjan's algorithm finds them: the same components in the same order as
/// `petgraph::algo::tarjan_scc`, without its recursion.
pub fn sccs<G>(g: G) -> Vec<Vec<G::NodeId>>
where
    G: IntoNodeIdentifiers + IntoNeighbors + NodeIndexable,
{
    const UNSEEN: usize = usize::MAX;
    let mut index = vec![UNSEEN; g.node_bound()];
    let mut low = vec![0usize; g.node_bound()];
    let mut on_stack = vec![false; g.node_bound()];
    let mut stack: Vec<G::NodeId> = Vec::new();
    let mut out = Vec::new();
    let mut next = 0usize;
    for root in g.node_identifiers() {
        if index[g.to_index(root)] != UNSEEN {
            continue;
        }
        let mut work = Vec::new();
        macro_rules! enter {
            ($v:expr) => {{
                let v = $v;
                let i = g.to_index(v);
                index[i] = next;
                low[i] = next;
                next += 1;
                on_stack[i] = true;
                stack.push(v);
                work.push((v, g.neighbors(v)));
            }};
        }
        enter!(root);
        while let Some((v, succ)) = work.last_mut() {
            let v = *v;
            if let Some(w) = succ.next() {
                let wi = g.to_index(w);
                if index[wi] == UNSEEN {
                    enter!(w);
                } else if on_stack[wi] {
                    let vi = g.to_index(v);
                    low[vi] = low[vi].min(index[wi]);
                }
                continue;
            }
            work.pop();
            let vi = g.to_index(v);
            if let Some((parent, _)) = work.last() {
                let pi = g.to_index(*parent);
                low[pi] = low[pi].min(low[vi]);
            }
            if low[vi] == index[vi] {
                let mut scc = Vec::new();
                while let Some(w) = stack.pop() {
                    on_stack[g.to_index(w)] = false;
                    scc.push(w);
                    if w == v {
                        break;
                    }
                }
                out.push(scc);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use petgraph::graph::DiGraph;

    fn sorted(mut v: Vec<Vec<usize>>) -> Vec<Vec<usize>> {
        for c in &mut v {
            c.sort_unstable();
        }
        v
    }

    #[test]
    fn components_match_petgraph_in_order() {
        // 0 -> 1 -> 2 -> 0 (a loop), 2 -> 3, 4 -> 4 (a self-loop), 5 alone, 3 -> 5.
        let mut g = DiGraph::<(), ()>::new();
        let n: Vec<_> = (0..6).map(|_| g.add_node(())).collect();
        for (a, b) in [(0, 1), (1, 2), (2, 0), (2, 3), (4, 4), (3, 5)] {
            g.add_edge(n[a], n[b], ());
        }
        let ours = sccs(&g);
        let theirs = petgraph::algo::tarjan_scc(&g);
        let idx = |v: Vec<Vec<petgraph::graph::NodeIndex>>| {
            sorted(
                v.into_iter()
                    .map(|c| c.iter().map(|n| n.index()).collect())
                    .collect(),
            )
        };
        assert_eq!(idx(ours.clone()), idx(theirs));
        assert_eq!(idx(ours), vec![vec![5], vec![3], vec![0, 1, 2], vec![4]]);
    }

    #[test]
    fn a_chain_of_a_million_does_not_overflow() {
        let mut g = DiGraph::<(), ()>::with_capacity(1_000_000, 1_000_000);
        let mut prev = g.add_node(());
        for _ in 1..1_000_000 {
            let n = g.add_node(());
            g.add_edge(prev, n, ());
            prev = n;
        }
        let c = sccs(&g);
        assert_eq!(c.len(), 1_000_000);
        assert_eq!(c[0], vec![prev]);
    }
}
