//! Our BVH2 layout: obvhs builds the tree, we flatten it into 64-byte nodes that hold the
//! bounds of BOTH children side by side so one node visit tests two boxes with 4-wide SIMD
//! (glam `Vec4` is SSE2 on any x86-64), and triangles are copied into leaf order.

use glam::{Vec3A, Vec4};
use obvhs::bvh2::Bvh2;

use super::triangle::{PreparedTriangle, TrianglePack};

/// Two child boxes in SoA form: per axis `[left.min, right.min, left.max, right.max]`.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
pub(crate) struct Node {
    pub x: Vec4,
    pub y: Vec4,
    pub z: Vec4,
    /// Per child: an inner node index (count 0), or the first of `count` leaf triangle packs.
    pub child: [u32; 2],
    pub count: [u32; 2],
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
    /// Longest root-to-node path in nodes: the traversal stack never needs more.
    pub depth: usize,
}

/// Child reference gathered while flattening one obvhs node.
#[derive(Clone, Copy)]
struct ChildRef {
    min: Vec3A,
    max: Vec3A,
    child: u32,
    count: u32,
}

impl FlatBvh {
    /// Flattens `bvh`, whose primitive `i` is `prepared[i]` with original index `original[i]`.
    pub fn from_obvhs(bvh: &Bvh2, prepared: &[PreparedTriangle], original: &[u32]) -> Self {
        let mut flat = FlatBvh::default();
        let Some(root) = bvh.nodes.first() else {
            return flat;
        };
        if prepared.is_empty() {
            return flat;
        }
        if root.is_leaf() {
            // A one-leaf tree: reference the leaf from both slots (an empty box would read as
            // an infinite one under min/max slab tests); hitting it twice is harmless.
            let leaf = flat.child_ref(bvh, 0, prepared, original);
            flat.nodes.push(Self::node(&leaf, &leaf));
            flat.depth = 1;
            return flat;
        }
        // (obvhs inner node, our node slot, depth)
        let mut work = vec![(0usize, 0usize, 1usize)];
        flat.nodes.push(Self::placeholder());
        while let Some((src, dst, depth)) = work.pop() {
            flat.depth = flat.depth.max(depth);
            let first = bvh.nodes[src].first_index as usize;
            let left = flat.child_ref(bvh, first, prepared, original);
            let right = flat.child_ref(bvh, first + 1, prepared, original);
            let mut node = Self::node(&left, &right);
            // Inner children get slots now; the right one is pushed first so the left subtree
            // is flattened next and sits close to its parent in memory.
            for (slot, side) in [(1usize, &right), (0usize, &left)] {
                if side.count == 0 {
                    let index = flat.nodes.len();
                    flat.nodes.push(Self::placeholder());
                    node.child[slot] = index as u32;
                    work.push((side.child as usize, index, depth + 1));
                }
            }
            flat.nodes[dst] = node;
        }
        flat
    }

    /// Bounds and reference for obvhs node `index`; leaf triangles are appended here.
    fn child_ref(
        &mut self,
        bvh: &Bvh2,
        index: usize,
        prepared: &[PreparedTriangle],
        original: &[u32],
    ) -> ChildRef {
        let node = &bvh.nodes[index];
        let (min, max) = (node.aabb.min, node.aabb.max);
        if !node.is_leaf() {
            return ChildRef {
                min,
                max,
                child: index as u32,
                count: 0,
            };
        }
        let start = self.packs.len() as u32;
        let first = node.first_index as usize;
        let prims = &bvh.primitive_indices[first..first + node.prim_count as usize];
        for chunk in prims.chunks(4) {
            let lanes = [0, 1, 2, 3].map(|l| chunk.get(l).map(|&p| p as usize));
            self.packs
                .push(TrianglePack::new(lanes.map(|l| l.map(|p| &prepared[p]))));
            self.original
                .extend(lanes.map(|l| l.map_or(u32::MAX, |p| original[p])));
        }
        ChildRef {
            min,
            max,
            child: start,
            count: self.packs.len() as u32 - start,
        }
    }

    fn node(l: &ChildRef, r: &ChildRef) -> Node {
        Node {
            x: Vec4::new(l.min.x, r.min.x, l.max.x, r.max.x),
            y: Vec4::new(l.min.y, r.min.y, l.max.y, r.max.y),
            z: Vec4::new(l.min.z, r.min.z, l.max.z, r.max.z),
            child: [l.child, r.child],
            count: [l.count, r.count],
        }
    }

    fn placeholder() -> Node {
        Node {
            x: Vec4::ZERO,
            y: Vec4::ZERO,
            z: Vec4::ZERO,
            child: [0; 2],
            count: [0; 2],
        }
    }

    /// Heap bytes of the traversal data.
    pub fn bytes(&self) -> usize {
        self.nodes.len() * size_of::<Node>()
            + self.packs.len() * size_of::<TrianglePack>()
            + self.original.len() * size_of::<u32>()
    }
}
