//! Our BVH4 layout: obvhs builds a binary tree, [`super::collapse`] turns it into nodes of
//! four child boxes in SoA form (one 4-wide SIMD op tests a plane of all four children), and
//! triangles are copied into leaf order as 4-wide packs.

use glam::{Vec3A, Vec4};

use super::triangle::TrianglePack;

/// Children per node: one SSE register of boxes.
pub(crate) const WIDTH: usize = 4;

/// Marks a leaf reference; bits 28..31 hold `packs - 1`, the low 28 bits the first pack.
pub(crate) const LEAF: u32 = 1 << 31;
const PACK_BITS: u32 = 28;
/// Most packs one leaf reference can name.
pub(crate) const MAX_LEAF_PACKS: usize = 8;
/// Most packs (and so inner nodes) a tree can address.
pub(crate) const MAX_PACKS: usize = 1 << PACK_BITS;

/// Four child boxes in SoA form: `planes[axis]` holds the children's minima on that axis,
/// `planes[3 + axis]` their maxima, so a ray picks its near and far planes per axis by index
/// once (from its direction's signs) instead of sorting them at every node. Unused slots
/// hold an inverted box (min +inf, max -inf), which no ray enters, and child 0.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
pub(crate) struct Node {
    pub planes: [Vec4; 6],
    /// Per child: an inner node index, or a leaf reference (see [`LEAF`]).
    pub child: [u32; WIDTH],
}

impl Node {
    /// A node whose four slots are all empty.
    pub fn empty() -> Self {
        let inf = Vec4::INFINITY;
        Node {
            planes: [inf, inf, inf, -inf, -inf, -inf],
            child: [0; WIDTH],
        }
    }

    /// Stores child `slot`'s box and reference.
    pub fn set(&mut self, slot: usize, min: Vec3A, max: Vec3A, child: u32) {
        for axis in 0..3 {
            self.planes[axis][slot] = min[axis];
            self.planes[3 + axis][slot] = max[axis];
        }
        self.child[slot] = child;
    }

    /// Child `slot`'s box.
    pub fn child_box(&self, slot: usize) -> (Vec3A, Vec3A) {
        let p = &self.planes;
        (
            Vec3A::new(p[0][slot], p[1][slot], p[2][slot]),
            Vec3A::new(p[3][slot], p[4][slot], p[5][slot]),
        )
    }

    /// Whether child `slot` holds anything (the root is never a child, so 0 marks an empty
    /// slot; a used slot's box may still be inverted after a refit emptied it).
    pub fn is_used(&self, slot: usize) -> bool {
        self.child[slot] != 0
    }
}

/// A leaf reference to `count` (1..=[`MAX_LEAF_PACKS`]) packs from `first` (< [`MAX_PACKS`]).
pub(crate) fn leaf_ref(first: usize, count: usize) -> u32 {
    debug_assert!((1..=MAX_LEAF_PACKS).contains(&count) && first < MAX_PACKS);
    LEAF | ((count as u32 - 1) << PACK_BITS) | first as u32
}

/// `(first pack, pack count)` of a leaf reference.
#[inline(always)]
pub(crate) fn leaf_packs(child: u32) -> (usize, usize) {
    let first = child & ((1 << PACK_BITS) - 1);
    let count = ((child >> PACK_BITS) & 7) + 1;
    (first as usize, count as usize)
}

/// The flattened tree plus triangles in leaf order.
#[derive(Clone, Debug, Default)]
pub(crate) struct FlatBvh {
    /// Empty when there is nothing to hit; otherwise `nodes[0]` is the root.
    pub nodes: Vec<Node>,
    pub packs: Vec<TrianglePack>,
    /// Original triangle index of lane `i % 4` of pack `i / 4` (splits may repeat one; unused
    /// lanes hold `u32::MAX`).
    pub original: Vec<u32>,
    /// Longest root-to-leaf path in nodes: the traversal stack never holds more than
    /// `depth * (WIDTH - 1) + 1` entries.
    pub depth: usize,
}

impl FlatBvh {
    /// Entries the traversal stack may need.
    pub fn stack_len(&self) -> usize {
        self.depth * (WIDTH - 1) + 1
    }

    /// Heap bytes of the traversal data.
    pub fn bytes(&self) -> usize {
        self.nodes.len() * size_of::<Node>()
            + self.packs.len() * size_of::<TrianglePack>()
            + self.original.len() * size_of::<u32>()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn leaf_references_round_trip_and_are_marked() {
        for (first, count) in [(0, 1), (5, 2), (MAX_PACKS - 1, MAX_LEAF_PACKS)] {
            let r = leaf_ref(first, count);
            assert_ne!(r & LEAF, 0);
            assert_eq!(leaf_packs(r), (first, count));
        }
    }

    #[test]
    fn empty_slots_are_inverted_boxes() {
        let mut node = Node::empty();
        assert!(!(0..WIDTH).any(|s| node.is_used(s)));
        node.set(2, Vec3A::new(1.0, 2.0, 3.0), Vec3A::new(4.0, 5.0, 6.0), 7);
        assert!(node.is_used(2) && !node.is_used(1));
        assert_eq!(
            node.child_box(2),
            (Vec3A::new(1.0, 2.0, 3.0), Vec3A::new(4.0, 5.0, 6.0))
        );
        assert_eq!(node.child[2], 7);
    }
}
