//! Pass 5: register allocation. Instructions are laid out block by block (each block a
//! contiguous range); each instruction's outputs get the next registers, so they are dense at
//! the front of the file and constants follow them. No register is shared: a block may be
//! skipped, so a register it would write cannot hold anything another block reads.

use super::blocks::Blocks;
use crate::graph::Graph;
use petgraph::stable_graph::NodeIndex;
use std::collections::HashMap;

#[derive(Debug)]
pub(super) struct Layout {
    /// The nodes of each block, in evaluation order.
    pub per_block: Vec<Vec<NodeIndex>>,
    /// The first output register of each instruction's node.
    pub out_reg: HashMap<NodeIndex, u32>,
    /// The first register after every instruction's outputs (where constants start).
    pub base: u32,
}

pub(super) fn allocate(g: &Graph, order: &[NodeIndex], blocks: &Blocks) -> Layout {
    let mut per_block: Vec<Vec<NodeIndex>> = vec![Vec::new(); blocks.parent.len()];
    for &n in order {
        if let Some(&b) = blocks.of.get(&n) {
            per_block[b as usize].push(n);
        }
    }
    let mut out_reg = HashMap::new();
    let mut next = 0u32;
    for &n in per_block.iter().flatten() {
        out_reg.insert(n, next);
        next += g.dag[n].output_types.len() as u32;
    }
    Layout {
        per_block,
        out_reg,
        base: next,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph::compile::blocks::place;
    use crate::graph::compile::tests::{graph_of, labelled};
    use crate::graph::{compile, CompileOptions};
    use std::collections::HashSet;

    #[test]
    fn outputs_are_dense_and_blocks_contiguous() {
        // Main: uv, its split `x`, the lerp; lerp's lazy `a` is block 1, holding `ea` only.
        let g = graph_of(
            "shader s() { let x = uv().x; let ea = x * 2.0; out float o = lerp(ea, 1.0, x); }",
        );
        let order = petgraph::algo::toposort(&g.dag, None).unwrap();
        let all: HashSet<NodeIndex> = g.dag.node_indices().collect();
        let blocks = place(&g, &order, &all);
        let l = allocate(&g, &order, &blocks);
        let outputs: u32 = g
            .dag
            .node_weights()
            .map(|n| n.output_types.len() as u32)
            .sum();
        assert_eq!(l.base, outputs);
        assert_eq!(l.per_block.len(), 2);
        assert_eq!(l.per_block[1], vec![labelled(&g, "ea")]);
        // Block 1 comes after block 0, so `ea` has the last output register.
        assert_eq!(l.out_reg[&labelled(&g, "ea")], outputs - 1);
        let mut firsts: Vec<u32> = l.out_reg.values().copied().collect();
        firsts.sort_unstable();
        assert_eq!(firsts.len(), g.dag.node_count());
    }

    #[test]
    fn the_register_file_holds_outputs_then_one_register_per_constant_use() {
        // Four instructions (uv, its split, mul, add), their outputs first; then one register
        // per constant use, 2.0 (mul) and 1.0 (add). Nothing is shared or reused.
        let g = graph_of("shader s() { let u = uv().x; let a = u * 2.0; out float o = a + 1.0; }");
        let p = compile(&g, &CompileOptions::default()).unwrap();
        let outputs: usize = g.dag.node_weights().map(|n| n.output_types.len()).sum();
        assert_eq!(p.instrs.len(), 4);
        assert_eq!(p.init.len(), outputs + 2);
        assert_eq!(p.outputs[0].reg, p.instrs[3].out);
    }
}
