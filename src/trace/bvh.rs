//! Our BVH8 layout: nodes of eight child boxes in SoA rows, so one node visit tests all eight
//! children with one 8-wide (or two 4-wide) slab test, and triangles copied into leaf order as
//! 4-wide packs. [`build`](super::build) makes it directly; [`collapse`](super::collapse)
//! from an obvhs binary tree.

use glam::Vec3A;

use super::aabb::Aabb;
use super::triangle::TrianglePack;

/// Children per node.
pub(crate) const WIDTH: usize = 8;

/// Rows of [`Node::planes`]: min x, max x, min y, max y, min z, max z. The near plane of
/// axis `a` is row `2a` for a ray going up that axis and `2a + 1` for one going down.
pub(crate) const ROWS: usize = 6;

/// A reference to a child: an inner node, or a leaf of consecutive triangle packs.
///
/// Encoded in 32 bits so a traversal stack entry stays small: bit 31 marks a leaf, bits
/// 27..31 hold its pack count minus one (1 to 16 packs), bits 0..27 its first pack. An
/// inner node is held as its offset in 8-byte words, which an x86 load scales for free; an
/// index would need a multiply by the node size on the traversal's critical path (measured
/// on the bunny's rays, one thread: 2 % more primary and 8 % more shadow rays per second).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct ChildRef(u32);

const LEAF_BIT: u32 = 1 << 31;
const COUNT_SHIFT: u32 = 27;
/// 8-byte words in a [`Node`].
const NODE_WORDS: u32 = (size_of::<Node>() / 8) as u32;
/// Most packs one leaf holds.
pub(crate) const MAX_LEAF_PACKS: usize = 16;
/// Packs a tree can address: 2^27, half a billion triangles.
pub(crate) const MAX_PACKS: usize = 1 << COUNT_SHIFT;
/// Nodes a tree can address: 76 million.
pub(crate) const MAX_NODES: usize = (LEAF_BIT / NODE_WORDS) as usize;

impl ChildRef {
    /// Node `node`, below [`MAX_NODES`].
    pub const fn inner(node: u32) -> Self {
        debug_assert!((node as usize) < MAX_NODES);
        Self(node * NODE_WORDS)
    }

    /// A leaf of `count` packs from `first`; `count` in `1..=MAX_LEAF_PACKS`, `first + count`
    /// at most `MAX_PACKS`.
    pub fn leaf(first: usize, count: usize) -> Self {
        debug_assert!((1..=MAX_LEAF_PACKS).contains(&count) && first + count <= MAX_PACKS);
        Self(LEAF_BIT | ((count as u32 - 1) << COUNT_SHIFT) | first as u32)
    }

    #[inline(always)]
    pub fn is_leaf(self) -> bool {
        self.0 & LEAF_BIT != 0
    }

    /// The inner node's index (meaningless for a leaf).
    #[inline(always)]
    pub fn node(self) -> usize {
        (self.0 / NODE_WORDS) as usize
    }

    /// The leaf's pack range (meaningless for an inner node).
    #[inline(always)]
    pub fn packs(self) -> std::ops::Range<usize> {
        let first = (self.0 & (MAX_PACKS as u32 - 1)) as usize;
        let count = ((self.0 & !LEAF_BIT) >> COUNT_SHIFT) as usize + 1;
        first..first + count
    }
}

/// Eight child boxes, SoA: `planes[row][k]` is child `k`'s plane (see [`ROWS`]). An unused
/// slot has min +inf and max -inf, which every slab test reads as missed.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(32))]
pub(crate) struct Node {
    pub planes: [[f32; WIDTH]; ROWS],
    pub child: [ChildRef; WIDTH],
}

impl Node {
    pub const EMPTY: Node = Node {
        planes: [
            [f32::INFINITY; WIDTH],
            [f32::NEG_INFINITY; WIDTH],
            [f32::INFINITY; WIDTH],
            [f32::NEG_INFINITY; WIDTH],
            [f32::INFINITY; WIDTH],
            [f32::NEG_INFINITY; WIDTH],
        ],
        child: [ChildRef::inner(0); WIDTH],
    };

    pub fn set(&mut self, k: usize, b: Aabb, child: ChildRef) {
        for axis in 0..3 {
            self.planes[2 * axis][k] = b.lo[axis];
            self.planes[2 * axis + 1][k] = b.hi[axis];
        }
        self.child[k] = child;
    }

    /// Whether slot `k` holds a child (an unused slot has min > max).
    #[inline(always)]
    fn used(&self, k: usize) -> bool {
        self.planes[0][k] <= self.planes[1][k]
    }

    /// Replaces every used slot's child reference by `f` of it.
    pub fn remap(&mut self, f: impl Fn(ChildRef) -> ChildRef) {
        for k in 0..WIDTH {
            if self.used(k) {
                self.child[k] = f(self.child[k]);
            }
        }
    }

    /// The used slots: index, box and child.
    pub fn children(&self) -> impl Iterator<Item = (usize, Aabb, ChildRef)> + '_ {
        (0..WIDTH).filter(|&k| self.used(k)).map(|k| {
            let row = |r: usize| {
                Vec3A::new(
                    self.planes[r][k],
                    self.planes[r + 2][k],
                    self.planes[r + 4][k],
                )
            };
            let b = Aabb {
                lo: row(0),
                hi: row(1),
            };
            (k, b, self.child[k])
        })
    }
}

/// The flattened tree plus triangles in leaf order.
#[derive(Clone, Debug, Default)]
pub(crate) struct FlatBvh {
    /// Empty when there is nothing to hit; otherwise `nodes[0]` is the root, and every
    /// node's inner children sit after it.
    pub nodes: Vec<Node>,
    pub packs: Vec<TrianglePack>,
    /// Original triangle index of lane `i % 4` of pack `i / 4` (splits may repeat one; unused
    /// lanes hold `u32::MAX`).
    pub original: Vec<u32>,
    /// Longest root-to-leaf path in nodes: a traversal stack never holds more than
    /// `depth * (WIDTH - 1)` entries.
    pub depth: usize,
    /// The union of the root's child boxes (empty without nodes), set by
    /// [`FlatBvh::with_root`], which each builder and the refit end with: a closest-hit
    /// query whose ray misses it returns before its per-ray setup is broadcast.
    pub root: Aabb,
}

impl FlatBvh {
    /// Heap bytes of the traversal data.
    pub fn bytes(&self) -> usize {
        self.nodes.len() * size_of::<Node>()
            + self.packs.len() * size_of::<TrianglePack>()
            + self.original.len() * size_of::<u32>()
    }

    /// The inner node `child` refers to, as `nodes[child.node()]` but without the
    /// multiply.
    #[inline(always)]
    pub fn node(&self, child: ChildRef) -> &Node {
        let words = child.0 as usize;
        assert!(words < self.nodes.len() * NODE_WORDS as usize);
        // SAFETY: in bounds, just checked; `ChildRef::inner` makes every inner reference
        // a whole number of nodes, so the pointer is a node's (and so aligned).
        unsafe { &*self.nodes.as_ptr().cast::<u64>().add(words).cast::<Node>() }
    }

    /// `self` with [`FlatBvh::root`] made from the root node's children.
    pub fn with_root(mut self) -> Self {
        self.root = self.nodes.first().map_or(Aabb::EMPTY, |n| {
            n.children()
                .map(|(_, b, _)| b)
                .fold(Aabb::EMPTY, Aabb::union)
        });
        self
    }

    /// Traversal stack entries a query may need.
    pub fn stack_len(&self) -> usize {
        self.depth * (WIDTH - 1) + 1
    }
}

/// Up to [`WIDTH`] children of a node being built, in order, without a heap allocation per
/// node.
pub(crate) struct Children<T> {
    items: [T; WIDTH],
    len: usize,
}

impl<T: Copy> Children<T> {
    pub fn new(first: T) -> Self {
        Children {
            items: [first; WIDTH],
            len: 1,
        }
    }

    /// Replaces entry `k` by `a` and inserts `b` after it; needs room for one more.
    pub fn split(&mut self, k: usize, a: T, b: T) {
        self.items.copy_within(k + 1..self.len, k + 2);
        self.items[k] = a;
        self.items[k + 1] = b;
        self.len += 1;
    }

    /// Appends `item`; needs room for it.
    pub fn push(&mut self, item: T) {
        self.items[self.len] = item;
        self.len += 1;
    }
}

impl<T> std::ops::Deref for Children<T> {
    type Target = [T];
    fn deref(&self) -> &[T] {
        &self.items[..self.len]
    }
}
