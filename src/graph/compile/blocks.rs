//! Pass 4: lazy blocks. A lazy input owns a block that runs only when its consumer asks; a
//! node lives in the innermost block that contains all of its uses. A node read from two
//! blocks neither of which encloses the other would land in their common ancestor and run
//! whether or not either block is asked for (nine charcoal tones shared by a lit and a
//! shadowed ramp would all run at every hit); it gets a *shared* block of its own under that
//! ancestor instead, which the first asking block runs and the others find done.

use super::port_mode;
use crate::eval::NO_BLOCK;
use crate::graph::{Graph, NodeKind, Source};
use crate::nodes::Mode;
use petgraph::stable_graph::NodeIndex;
use petgraph::visit::EdgeRef;
use std::collections::{HashMap, HashSet};

#[derive(Debug, Default)]
pub(super) struct Blocks {
    /// The enclosing block of each block; block 0 is the main body (no parent).
    pub parent: Vec<u32>,
    /// The block owned by each lazy input (consumer, input index).
    pub lazy: HashMap<(NodeIndex, usize), u32>,
    /// The block each needed node lives in.
    pub of: HashMap<NodeIndex, u32>,
    /// The shared block of each node that has one (the block it lives in), read through it.
    pub shared: HashMap<NodeIndex, u32>,
}

impl Blocks {
    fn depth(&self, mut b: u32) -> usize {
        let mut d = 0;
        while self.parent[b as usize] != NO_BLOCK {
            b = self.parent[b as usize];
            d += 1;
        }
        d
    }

    /// The innermost block enclosing both `a` and `b`.
    fn common(&self, mut a: u32, mut b: u32) -> u32 {
        let (mut da, mut db) = (self.depth(a), self.depth(b));
        while da > db {
            a = self.parent[a as usize];
            da -= 1;
        }
        while db > da {
            b = self.parent[b as usize];
            db -= 1;
        }
        while a != b {
            a = self.parent[a as usize];
            b = self.parent[b as usize];
        }
        a
    }
}

/// Places every needed node, consumers before what they read (`order` reversed).
pub(super) fn place(g: &Graph, order: &[NodeIndex], needed: &HashSet<NodeIndex>) -> Blocks {
    let mut blocks = Blocks {
        parent: vec![NO_BLOCK],
        ..Blocks::default()
    };
    for &n in order.iter().rev() {
        if !needed.contains(&n) {
            continue;
        }
        let used_by_output = g
            .outputs
            .iter()
            .any(|o| matches!(o.source, Source::Node(m, _) if m == n));
        let mut uses: Vec<u32> = used_by_output.then_some(0).into_iter().collect();
        let consumers: Vec<(NodeIndex, usize)> = g
            .dag
            .edges_directed(n, petgraph::Direction::Outgoing)
            .map(|e| (e.target(), e.weight().input as usize))
            .collect();
        for (c, input) in consumers {
            // None: the consumer was folded or is not needed.
            uses.extend(use_block(g, &mut blocks, c, input));
        }
        let block = blocks.home(n, &uses);
        blocks.of.insert(n, block);
    }
    blocks
}

impl Blocks {
    /// The block node `n` lives in, given the blocks that read it.
    fn home(&mut self, n: NodeIndex, uses: &[u32]) -> u32 {
        let Some((&first, rest)) = uses.split_first() else {
            return 0;
        };
        let common = rest.iter().fold(first, |a, &b| self.common(a, b));
        if uses.contains(&common) {
            return common; // read where it is computed anyway
        }
        self.parent.push(common);
        let shared = self.parent.len() as u32 - 1;
        self.shared.insert(n, shared);
        shared
    }
}

/// The block in which input `input` of `c` is read: the block of its own lazy input, or the
/// consumer's block.
fn use_block(g: &Graph, blocks: &mut Blocks, c: NodeIndex, input: usize) -> Option<u32> {
    let &cb = blocks.of.get(&c)?;
    let NodeKind::Op(cdef) = g.dag[c].kind else {
        return None;
    };
    if port_mode(cdef, input) != Mode::Lazy {
        return Some(cb);
    }
    let parent = &mut blocks.parent;
    Some(*blocks.lazy.entry((c, input)).or_insert_with(|| {
        parent.push(cb);
        parent.len() as u32 - 1
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph::compile::tests::{graph_of, labelled};

    fn placed(src: &str) -> (Graph, Blocks) {
        let g = graph_of(src);
        let order = petgraph::algo::toposort(&g.dag, None).unwrap();
        let all: HashSet<NodeIndex> = g.dag.node_indices().collect();
        let b = place(&g, &order, &all);
        (g, b)
    }

    #[test]
    fn a_node_shared_by_two_lazy_blocks_gets_a_shared_block_under_their_common_ancestor() {
        // `lerp`'s a and b are lazy: `ea` and `eb` each get a block under main; `shared`,
        // read by both, belongs to neither: it gets block 3, under main (their common
        // ancestor), and `x`, read only by it, lives there too.
        let (g, b) = placed(
            "shader s() { let x = uv().x; let shared = x * x; let ea = shared * 2.0;
             let eb = shared + 1.0; let t = uv().y; out float o = lerp(ea, eb, t); }",
        );
        let of = |l: &str| b.of[&labelled(&g, l)];
        assert_eq!(b.parent, vec![NO_BLOCK, 0, 0, 0]);
        let mut own = [of("ea"), of("eb")];
        own.sort_unstable();
        assert_eq!(own, [1, 2]);
        assert_eq!(of("shared"), 3);
        assert_eq!(b.shared, HashMap::from([(labelled(&g, "shared"), 3)]));
        assert_eq!(of("x"), 3);
        assert_eq!(of("t"), 0);
    }

    #[test]
    fn a_node_read_by_a_block_and_its_ancestor_lives_in_the_ancestor() {
        // `shared` is read by main (the lerp's eager `t`) and by the lazy `a` block: main runs
        // it anyway, so it needs no block of its own.
        let (g, b) = placed(
            "shader s() { let shared = uv().x; let ea = shared * 2.0;
             out float o = lerp(ea, 1.0, shared); }",
        );
        assert_eq!(b.of[&labelled(&g, "shared")], 0);
        assert!(b.shared.is_empty());
    }

    #[test]
    fn a_node_read_only_inside_a_nested_block_stays_there() {
        // The inner lerp sits in the outer lerp's `a` block; its own lazy `a` is a block
        // inside that one, and `deep` (read only there) lives in it.
        let (g, b) = placed(
            "shader s() { let deep = uv().x * 3.0; let inner = lerp(deep, 1.0, uv().y);
             out float o = lerp(inner, 0.0, 0.5 + uv().x); }",
        );
        let of = |l: &str| b.of[&labelled(&g, l)];
        assert_eq!(of("inner"), 1);
        assert_eq!(b.parent[of("deep") as usize], 1);
        assert_eq!(b.parent, vec![NO_BLOCK, 0, 1]);
    }
}
