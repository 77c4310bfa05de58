//! Collapses obvhs's binary tree into our BVH8. Each new node starts from one binary node and
//! repeatedly opens the child with the largest surface area (the one a ray is most likely to
//! enter, so replacing it by its two tighter children saves the most expected box tests, the
//! SAH's measure) until it has eight children. A subtree of at most [`LEAF_TRIANGLES`]
//! triangles becomes one leaf: its packs are filled across the binary leaves below it, so
//! fewer lanes are wasted than one pack per binary leaf. Iterative: no input drives
//! recursion depth.

use obvhs::bvh2::Bvh2;

use super::aabb::Aabb;
use super::bvh::{ChildRef, Children, FlatBvh, Node, MAX_LEAF_PACKS, MAX_NODES, MAX_PACKS, WIDTH};
use super::triangle::{PreparedTriangle, TrianglePack};

/// Largest subtree stored as one leaf: two packs.
const LEAF_TRIANGLES: u32 = 4;

/// Flattens `bvh`, whose primitive `i` is `prepared[i]` with original index `original[i]`.
/// `None` when the tree exceeds what [`ChildRef`] addresses (over [`MAX_PACKS`] packs or
/// [`MAX_NODES`] nodes, or a binary leaf of over `4 * MAX_LEAF_PACKS` triangles).
pub(crate) fn collapse(
    bvh: &Bvh2,
    prepared: &[PreparedTriangle],
    original: &[u32],
) -> Option<FlatBvh> {
    let mut flat = FlatBvh::default();
    if bvh.nodes.is_empty() || prepared.is_empty() {
        return Some(flat);
    }
    let counts = subtree_counts(bvh);
    let mut builder = Builder {
        bvh,
        counts: &counts,
        prepared,
        original,
        scratch: Vec::new(),
        pending: Vec::new(),
    };
    // (binary node opened into the new node, the new node's slot, its depth)
    let mut work = vec![(0u32, 0usize, 1usize)];
    flat.nodes.push(Node::EMPTY);
    let mut inner = Vec::new();
    while let Some((binary, slot, depth)) = work.pop() {
        flat.depth = flat.depth.max(depth);
        let mut node = Node::EMPTY;
        for (k, &c) in builder.open_largest(binary).iter().enumerate() {
            let aabb = &bvh.nodes[c as usize].aabb;
            let child = if builder.is_leaf(c) {
                builder.leaf(c, &mut flat)?
            } else {
                let index = flat.nodes.len();
                if index >= MAX_NODES {
                    return None;
                }
                flat.nodes.push(Node::EMPTY);
                inner.push((c, index, depth + 1));
                ChildRef::inner(index as u32)
            };
            let b = Aabb {
                lo: aabb.min,
                hi: aabb.max,
            };
            node.set(k, b, child);
        }
        // Queued in reverse so the first inner child is flattened next, close to its parent.
        work.extend(inner.drain(..).rev());
        flat.nodes[slot] = node;
    }
    Some(flat.with_root())
}

/// Primitive count below every binary node, children before parents, without recursion.
fn subtree_counts(bvh: &Bvh2) -> Vec<u32> {
    let mut order = Vec::with_capacity(bvh.nodes.len());
    let mut stack = vec![0u32];
    while let Some(n) = stack.pop() {
        order.push(n);
        let node = &bvh.nodes[n as usize];
        if !node.is_leaf() {
            stack.extend([node.first_index, node.first_index + 1]);
        }
    }
    let mut counts = vec![0u32; bvh.nodes.len()];
    for &n in order.iter().rev() {
        let node = &bvh.nodes[n as usize];
        counts[n as usize] = if node.is_leaf() {
            node.prim_count
        } else {
            let c = node.first_index as usize;
            counts[c].saturating_add(counts[c + 1])
        };
    }
    counts
}

struct Builder<'a> {
    bvh: &'a Bvh2,
    counts: &'a [u32],
    prepared: &'a [PreparedTriangle],
    original: &'a [u32],
    /// Reused by every leaf: its primitives, and the binary nodes still to walk.
    scratch: Vec<u32>,
    pending: Vec<u32>,
}

impl Builder<'_> {
    fn is_leaf(&self, n: u32) -> bool {
        self.bvh.nodes[n as usize].is_leaf() || self.counts[n as usize] <= LEAF_TRIANGLES
    }

    /// The children of a new node made from binary node `n`: starting from `n` alone, the
    /// largest-area child that is not a leaf is replaced by its two children while there is
    /// room. A leaf `n` (a one-leaf tree) stays the only child.
    fn open_largest(&self, n: u32) -> Children<u32> {
        let mut children = Children::new(n);
        while children.len() < WIDTH {
            let candidate = children
                .iter()
                .enumerate()
                .filter(|&(_, &c)| !self.is_leaf(c))
                .map(|(k, &c)| (k, self.bvh.nodes[c as usize].aabb.half_area()))
                .fold(None, |best: Option<(usize, f32)>, (k, a)| match best {
                    Some((_, b)) if b >= a => best,
                    _ => Some((k, a)),
                });
            let Some((k, _)) = candidate else {
                break;
            };
            let first = self.bvh.nodes[children[k] as usize].first_index;
            children.split(k, first, first + 1);
        }
        children
    }

    /// Appends the triangles below binary node `n` as packs; `None` if they do not fit one
    /// leaf reference.
    fn leaf(&mut self, n: u32, flat: &mut FlatBvh) -> Option<ChildRef> {
        self.scratch.clear();
        self.pending.clear();
        self.pending.push(n);
        while let Some(m) = self.pending.pop() {
            let node = &self.bvh.nodes[m as usize];
            if node.is_leaf() {
                let first = node.first_index as usize;
                let prims = &self.bvh.primitive_indices[first..first + node.prim_count as usize];
                self.scratch.extend_from_slice(prims);
            } else {
                self.pending
                    .extend([node.first_index + 1, node.first_index]);
            }
        }
        let start = flat.packs.len();
        let count = self.scratch.len().div_ceil(4);
        if count == 0 || count > MAX_LEAF_PACKS || start + count > MAX_PACKS {
            return None;
        }
        for chunk in self.scratch.chunks(4) {
            let lanes = [0, 1, 2, 3].map(|l| chunk.get(l).map(|&p| p as usize));
            flat.packs.push(TrianglePack::new(
                lanes.map(|l| l.map(|p| &self.prepared[p])),
            ));
            flat.original
                .extend(lanes.map(|l| l.map_or(u32::MAX, |p| self.original[p])));
        }
        Some(ChildRef::leaf(start, count))
    }
}
