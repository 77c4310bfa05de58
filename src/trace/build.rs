//! Our own BVH8 builder: top-down binned SAH straight into eight-wide nodes, the way Embree's
//! `BVH8BuilderSAH` does it. Each node starts from one range of triangles and splits the child
//! of largest surface area (the one a ray most likely enters) and holding more than one pack
//! until it has eight children. A child of at most [`LEAF_TRIANGLES`] then becomes a leaf of
//! one to four packs instead of a node of its own. Split costs count triangles in whole
//! packs, so the builder prefers splits that fill packs.
//!
//! Large ranges build their children on rayon's threads, each into its own node list appended
//! in child order, so the tree is the same bytes at any thread count. Below
//! [`PARALLEL_TRIANGLES`], or below [`PARALLEL_DEPTH`] parallel levels, a loop with an explicit
//! stack takes over: no input drives recursion depth. Leaves are built last, in one parallel
//! pass: partitioning leaves them as consecutive runs of the reordered triangles.

use glam::{Vec3, Vec3A, Vec4};
use rayon::prelude::*;

use super::aabb::Aabb;
use super::bvh::{ChildRef, Children, FlatBvh, Node, MAX_NODES, MAX_PACKS, WIDTH};
use super::triangle::{PreparedTriangle, TrianglePack};

/// Triangles in one pack.
const PACK_TRIANGLES: usize = 4;
/// Largest child stored as a leaf (of several packs) rather than a node of its own: such a
/// node would hold only a few small leaves, and cost a visit and 224 bytes for them.
/// Measured on the bunnies against one-pack leaves: 4-7 % faster primary and shadow rays,
/// 74-75 bytes per triangle down to 62-64 (8 gave half the gain, 32 was slower).
const LEAF_TRIANGLES: usize = 16;
/// Ranges at least this large build their children in parallel.
const PARALLEL_TRIANGLES: usize = 8192;
/// Parallel levels at most, so even a chain of lopsided splits recurses a bounded depth.
const PARALLEL_DEPTH: usize = 16;
/// Ranges at least this large are binned and partitioned in parallel, in chunks of [`CHUNK`].
const PARALLEL_BINNING: usize = 1 << 16;
const CHUNK: usize = PARALLEL_BINNING / 4;

/// Builds the tree over the triangles [`PreparedTriangle::of`] accepts; returns it with how
/// many those are. `None` when there are more than [`ChildRef`] addresses.
pub(crate) fn build(positions: &[Vec3], triangles: &[[u32; 3]]) -> Option<(FlatBvh, usize)> {
    let mut refs: Vec<PrimRef> = triangles
        .par_iter()
        .enumerate()
        .filter_map(|(i, &tri)| {
            Some(PrimRef::new(
                &PreparedTriangle::of(positions, tri)?,
                i as u32,
            ))
        })
        .collect();
    if refs.is_empty() {
        return Some((FlatBvh::default(), 0));
    }
    // Every leaf holds a triangle and every node a leaf below it, so this bounds both.
    if refs.len() > MAX_PACKS.min(MAX_NODES) {
        return None;
    }
    let root = Range::of(&refs, 0);
    let (mut nodes, depth) = subtree(&mut refs, root, 0);
    let starts = number_leaves(&mut nodes, refs.len());
    // The packs prepare their triangles again rather than keep the first pass's: measured,
    // storing every prepared triangle cost more in memory traffic than preparing twice.
    let (packs, original): (Vec<TrianglePack>, Vec<[u32; 4]>) = starts
        .par_windows(2)
        .map(|w| leaf(&refs[w[0] as usize..w[1] as usize], positions, triangles))
        .unzip();
    let bvh = FlatBvh {
        nodes,
        packs,
        original: original.into_flattened(),
        depth,
        root: Aabb::EMPTY,
    }
    .with_root();
    Some((bvh, refs.len()))
}

/// A leaf's pack and its lanes' original indices.
fn leaf(refs: &[PrimRef], positions: &[Vec3], triangles: &[[u32; 3]]) -> (TrianglePack, [u32; 4]) {
    let lane = |l: usize| refs.get(l).map(|r| r.index());
    let prepared = [0, 1, 2, 3].map(|l| {
        lane(l).map(|i| {
            PreparedTriangle::of(positions, triangles[i as usize])
                .expect("the same triangle was accepted when its ref was made")
        })
    });
    let pack = TrianglePack::new(prepared.each_ref().map(Option::as_ref));
    (pack, [0, 1, 2, 3].map(|l| lane(l).unwrap_or(u32::MAX)))
}

/// A triangle's box and its index in the input, in 32 bytes.
#[derive(Clone, Copy)]
struct PrimRef {
    /// `w` holds the index's bits with bit 30 set: a normal float, so arithmetic on the
    /// unused lane never meets a denormal (which some CPUs handle in slow microcode).
    lo: Vec4,
    hi: Vec4,
}

const INDEX_TAG: u32 = 1 << 30;

impl PrimRef {
    fn new(t: &PreparedTriangle, index: u32) -> Self {
        let b = t.bounds();
        PrimRef {
            lo: b.lo.extend(f32::from_bits(index | INDEX_TAG)),
            hi: b.hi.extend(1.0),
        }
    }

    fn index(&self) -> u32 {
        self.lo.w.to_bits() & !INDEX_TAG
    }

    #[inline(always)]
    fn lo(&self) -> Vec3A {
        Vec3A::from_vec4(self.lo)
    }

    #[inline(always)]
    fn hi(&self) -> Vec3A {
        Vec3A::from_vec4(self.hi)
    }

    /// Halved before adding, so coordinates near `f32::MAX` cannot overflow.
    #[inline(always)]
    fn centroid(&self) -> Vec3A {
        Vec3A::from_vec4(self.lo * 0.5 + self.hi * 0.5)
    }
}

/// A contiguous run of the refs with the bounds of its boxes and of their centroids.
#[derive(Clone, Copy, Debug)]
struct Range {
    begin: usize,
    end: usize,
    bounds: Aabb,
    centroids: Aabb,
}

impl Range {
    /// The range covering all of `refs`, which start at `begin` in the whole array.
    fn of(refs: &[PrimRef], begin: usize) -> Range {
        let fold = |refs: &[PrimRef]| {
            let (mut bounds, mut centroids) = (Aabb::EMPTY, Aabb::EMPTY);
            for r in refs {
                bounds.grow(r.lo(), r.hi());
                let c = r.centroid();
                centroids.grow(c, c);
            }
            (bounds, centroids)
        };
        let (bounds, centroids) = fold_chunks(refs, fold, |a, b| (a.0.union(b.0), a.1.union(b.1)));
        Range {
            begin,
            end: begin + refs.len(),
            bounds,
            centroids,
        }
    }

    fn len(&self) -> usize {
        self.end - self.begin
    }
}

/// The subtree over `range` (`refs` is that range alone) at `level` parallel levels down:
/// its nodes, root first, and its depth in nodes. Leaf references hold positions in the
/// refs until [`number_leaves`] turns them into pack indices.
fn subtree(refs: &mut [PrimRef], range: Range, level: usize) -> (Vec<Node>, usize) {
    if range.len() < PARALLEL_TRIANGLES || level >= PARALLEL_DEPTH {
        return serial(refs, range);
    }
    let children = halve(refs, range, 3);
    // Children are disjoint runs of `refs` in order: hand each its own slice.
    let mut slices = Vec::with_capacity(children.len());
    let mut rest = &mut *refs;
    let mut at = range.begin;
    for child in children.iter() {
        let (head, tail) = rest.split_at_mut(child.end - at);
        slices.push((head, *child));
        (rest, at) = (tail, child.end);
    }
    let parts: Vec<Result<(Vec<Node>, usize), ChildRef>> = slices
        .into_par_iter()
        .map(|(slice, child)| match leaf_ref(slice, &child) {
            Some(leaf) => Err(leaf),
            None => Ok(subtree(slice, child, level + 1)),
        })
        .collect();
    let mut nodes = vec![Node::EMPTY];
    let mut depth = 0;
    let mut root = Node::EMPTY;
    for (k, (child, part)) in children.iter().zip(parts).enumerate() {
        let reference = match part {
            Ok((mut part, d)) => {
                depth = depth.max(d);
                let offset = nodes.len();
                for node in &mut part {
                    node.remap(|c| {
                        if c.is_leaf() {
                            c
                        } else {
                            ChildRef::inner((c.node() + offset) as u32)
                        }
                    });
                }
                nodes.append(&mut part);
                ChildRef::inner(offset as u32)
            }
            Err(leaf) => leaf,
        };
        root.set(k, child.bounds, reference);
    }
    nodes[0] = root;
    (nodes, depth + 1)
}

/// [`subtree`] on this thread, nodes in depth-first order.
fn serial(refs: &mut [PrimRef], range: Range) -> (Vec<Node>, usize) {
    let base = range.begin;
    let mut nodes = vec![Node::EMPTY];
    let mut max_depth = 1;
    // (range opened into the node, the node's index, its depth)
    let mut work = vec![(range, 0usize, 1usize)];
    let mut inner = Vec::new();
    while let Some((range, slot, depth)) = work.pop() {
        max_depth = max_depth.max(depth);
        let children = open(&mut refs[range.begin - base..range.end - base], range);
        let mut node = Node::EMPTY;
        for (k, child) in children.iter().enumerate() {
            let local = &mut refs[child.begin - base..child.end - base];
            let reference = if let Some(leaf) = leaf_ref(local, child) {
                leaf
            } else {
                let index = nodes.len();
                nodes.push(Node::EMPTY);
                inner.push((*child, index, depth + 1));
                ChildRef::inner(index as u32)
            };
            node.set(k, child.bounds, reference);
        }
        // Queued in reverse so the first inner child is built next, close to its parent.
        work.extend(inner.drain(..).rev());
        nodes[slot] = node;
    }
    (nodes, max_depth)
}

/// The leaf over `range` (`refs` is that range alone) when it is small enough, its refs
/// ordered into packs ([`order_packs`]); `None` when it needs a node.
fn leaf_ref(refs: &mut [PrimRef], range: &Range) -> Option<ChildRef> {
    (range.len() <= LEAF_TRIANGLES).then(|| {
        order_packs(refs);
        ChildRef::leaf(range.begin, range.len().div_ceil(PACK_TRIANGLES))
    })
}

/// Orders a leaf's refs so that each run of [`PACK_TRIANGLES`] is a compact pack: sorted
/// along the longest axis of their centroids and cut at whole packs near the middle, each
/// side again (at most `log2(LEAF_TRIANGLES / PACK_TRIANGLES)` levels deep).
fn order_packs(refs: &mut [PrimRef]) {
    if refs.len() <= PACK_TRIANGLES {
        return;
    }
    let centroids = Range::of(refs, 0).centroids;
    let axis = (centroids.hi - centroids.lo).max_position();
    // Stable, so equal centroids keep their order: the same at any thread count.
    refs.sort_by(|a, b| a.centroid()[axis].total_cmp(&b.centroid()[axis]));
    let mid = (refs.len() / 2).next_multiple_of(PACK_TRIANGLES);
    let (left, right) = refs.split_at_mut(mid);
    order_packs(left);
    order_packs(right);
}

/// Rewrites every leaf reference from its first position in the refs to its first pack's
/// index (leaves tile the refs in order, a pack per [`PACK_TRIANGLES`] refs); returns the
/// packs' first positions followed by `len`.
fn number_leaves(nodes: &mut [Node], len: usize) -> Vec<u32> {
    // One bit per position, set where a pack starts: a pack's index is the number of
    // starts before it, counted a word at a time.
    let mut words = vec![0u64; len.div_ceil(64)];
    for node in nodes.iter() {
        for (_, _, c) in node.children() {
            if c.is_leaf() {
                let packs = c.packs();
                for p in (0..packs.len()).map(|i| packs.start + i * PACK_TRIANGLES) {
                    words[p / 64] |= 1 << (p % 64);
                }
            }
        }
    }
    let mut before = Vec::with_capacity(words.len());
    let mut starts = Vec::with_capacity(len / (PACK_TRIANGLES - 1) + 1);
    for (w, &word) in words.iter().enumerate() {
        before.push(starts.len() as u32);
        let mut bits = word;
        while bits != 0 {
            starts.push((w * 64) as u32 + bits.trailing_zeros());
            bits &= bits - 1;
        }
    }
    starts.push(len as u32);
    let rank = |p: usize| before[p / 64] + (words[p / 64] & ((1u64 << (p % 64)) - 1)).count_ones();
    nodes.par_iter_mut().for_each(|node| {
        node.remap(|c| {
            if c.is_leaf() {
                ChildRef::leaf(rank(c.packs().start) as usize, c.packs().len())
            } else {
                c
            }
        })
    });
    starts
}

/// The children of a large node: `range` halved `levels` times, both halves of each split in
/// parallel. Near the root every child is large and the greedy order of [`open`] would split
/// them all anyway; this lets the top splits run side by side.
fn halve(refs: &mut [PrimRef], range: Range, levels: u32) -> Children<Range> {
    if levels == 0 || range.len() <= PACK_TRIANGLES {
        return Children::new(range);
    }
    let (left, right) = split(refs, range);
    let (head, tail) = refs.split_at_mut(left.len());
    let (mut a, b) = rayon::join(
        || halve(head, left, levels - 1),
        || halve(tail, right, levels - 1),
    );
    for &child in b.iter() {
        a.push(child);
    }
    a
}

/// The children of a node over `range` (`refs` is that range alone): starting from the
/// range alone, the child of largest area that is not a leaf is split in two while there
/// is room.
fn open(refs: &mut [PrimRef], range: Range) -> Children<Range> {
    let mut children = Children::new(range);
    while children.len() < WIDTH {
        let mut largest: Option<(usize, (f32, usize))> = None;
        for (k, child) in children.iter().enumerate() {
            // Of equal areas the most triangles (boxes that all fill the parent still split
            // evenly), then the first.
            let key = (child.bounds.half_area(), child.len());
            if child.len() > PACK_TRIANGLES && largest.is_none_or(|(_, best)| key > best) {
                largest = Some((k, key));
            }
        }
        let Some((k, _)) = largest else {
            break;
        };
        let child = children[k];
        let local = &mut refs[child.begin - range.begin..child.end - range.begin];
        let (left, right) = split(local, child);
        children.split(k, left, right);
    }
    children
}

/// Splits `range` (`refs` is that range alone) into two non-empty ranges: at the binned SAH's
/// best plane, or near the middle when no bin separates the centroids.
fn split(refs: &mut [PrimRef], range: Range) -> (Range, Range) {
    let n = refs.len();
    let plane = if n <= 64 {
        best_split::<8>(refs, &range)
    } else if n <= 1024 {
        best_split::<16>(refs, &range)
    } else {
        best_split::<32>(refs, &range)
    };
    let Some(plane) = plane else {
        // Halves by count, the left a whole number of packs (n > 4, so both are non-empty).
        let mid = (n / 2).next_multiple_of(PACK_TRIANGLES);
        let (left, right) = refs.split_at(mid);
        return (
            Range::of(left, range.begin),
            Range::of(right, range.begin + mid),
        );
    };
    let (mid, left_centroids, right_centroids) = partition(refs, &plane);
    let left = Range {
        begin: range.begin,
        end: range.begin + mid,
        bounds: plane.left,
        centroids: left_centroids,
    };
    let right = Range {
        begin: range.begin + mid,
        end: range.end,
        bounds: plane.right,
        centroids: right_centroids,
    };
    (left, right)
}

/// A split plane: refs whose centroid bins below `bin` on `axis` go left. `left` and `right`
/// are the exact bounds of each side (unions of bin bounds).
struct Plane {
    binner: Binner,
    axis: usize,
    bin: u32,
    left: Aabb,
    right: Aabb,
}

impl Plane {
    /// [`Binner::bin`] on the plane's axis alone, in the same operations (so the same bits)
    /// as its lane there.
    #[inline(always)]
    fn goes_left(&self, r: &PrimRef) -> bool {
        let a = self.axis;
        let centroid = r.lo[a] * 0.5 + r.hi[a] * 0.5;
        let at = ((centroid - self.binner.origin[a]) * self.binner.scale[a] - 0.5)
            .max(0.0)
            .min(self.binner.last[a])
            + ROUND;
        at.to_bits() - ROUND.to_bits() < self.bin
    }
}

/// Maps centroids to `count` bins per axis over one range's centroid bounds.
#[derive(Clone, Copy)]
struct Binner {
    origin: Vec3A,
    scale: Vec3A,
    last: Vec3A,
}

/// 2^23: adding it to a float in `[0, 2^23)` rounds it to an integer held in the low
/// mantissa bits, a float-to-int conversion without the saturation checks of `as`.
const ROUND: f32 = 8_388_608.0;

impl Binner {
    fn new(range: &Range, count: usize) -> Binner {
        let extent = range.centroids.hi - range.centroids.lo;
        // An axis without extent (or an infinite one) gets scale 0: everything in bin 0,
        // so it offers no split.
        let usable = extent.cmpgt(Vec3A::ZERO) & extent.is_finite_mask();
        let scale = Vec3A::splat(count as f32 * 0.999_99) / extent;
        Binner {
            origin: range.centroids.lo,
            scale: Vec3A::select(usable, scale, Vec3A::ZERO),
            last: Vec3A::splat((count - 1) as f32),
        }
    }

    /// The bins of `r`'s centroid on the three axes: `floor` of its scaled position, up to
    /// ties at exact halves (rounded to even, the same way wherever it is computed).
    #[inline(always)]
    fn bin(&self, r: &PrimRef) -> [u32; 3] {
        // `max` first: a NaN position (0 * inf) becomes bin 0.
        let at = ((r.centroid() - self.origin) * self.scale - Vec3A::splat(0.5))
            .max(Vec3A::ZERO)
            .min(self.last)
            + Vec3A::splat(ROUND);
        at.to_array().map(|x| x.to_bits() - ROUND.to_bits())
    }
}

/// `B` bins per axis: each one's bounds and triangle count.
#[derive(Clone, Copy)]
struct Bins<const B: usize> {
    boxes: [[Aabb; B]; 3],
    counts: [[u32; B]; 3],
}

impl<const B: usize> Bins<B> {
    fn of(refs: &[PrimRef], binner: &Binner) -> Self {
        let mut bins = Bins {
            boxes: [[Aabb::EMPTY; B]; 3],
            counts: [[0; B]; 3],
        };
        for r in refs {
            let b = binner.bin(r);
            let (lo, hi) = (r.lo(), r.hi());
            for (axis, &k) in b.iter().enumerate() {
                bins.boxes[axis][k as usize].grow(lo, hi);
                bins.counts[axis][k as usize] += 1;
            }
        }
        bins
    }

    fn merge(mut self, other: Self) -> Self {
        for axis in 0..3 {
            for k in 0..B {
                self.boxes[axis][k] = self.boxes[axis][k].union(other.boxes[axis][k]);
                self.counts[axis][k] += other.counts[axis][k];
            }
        }
        self
    }
}

/// The cheapest plane by the SAH with triangles counted in whole packs, over `B` bins per
/// axis; `None` when every axis has all centroids in one bin.
fn best_split<const B: usize>(refs: &[PrimRef], range: &Range) -> Option<Plane> {
    let binner = Binner::new(range, B);
    let bins = fold_chunks(refs, |chunk| Bins::<B>::of(chunk, &binner), Bins::merge);
    let mut best: Option<(f32, Plane)> = None;
    for axis in 0..3 {
        let (boxes, counts) = (&bins.boxes[axis], &bins.counts[axis]);
        let mut right = [(Aabb::EMPTY, 0u32); B];
        let mut acc = (Aabb::EMPTY, 0u32);
        for k in (1..B).rev() {
            acc = (acc.0.union(boxes[k]), acc.1 + counts[k]);
            right[k] = acc;
        }
        let mut left = (Aabb::EMPTY, 0u32);
        for k in 1..B {
            left = (left.0.union(boxes[k - 1]), left.1 + counts[k - 1]);
            if left.1 == 0 || right[k].1 == 0 {
                continue;
            }
            let cost =
                left.0.half_area() * packs(left.1) + right[k].0.half_area() * packs(right[k].1);
            if best.as_ref().is_none_or(|(c, _)| cost < *c) {
                let plane = Plane {
                    binner,
                    axis,
                    bin: k as u32,
                    left: left.0,
                    right: right[k].0,
                };
                best = Some((cost, plane));
            }
        }
    }
    best.map(|(_, plane)| plane)
}

fn packs(n: u32) -> f32 {
    n.div_ceil(PACK_TRIANGLES as u32) as f32
}

/// Moves the refs that go left of `plane` to the front; returns how many there are and the
/// centroid bounds of each side. Large ranges partition fixed chunks in parallel, then swap
/// the refs left on the wrong side of the middle: the same order at any thread count.
fn partition(refs: &mut [PrimRef], plane: &Plane) -> (usize, Aabb, Aabb) {
    if refs.len() < PARALLEL_BINNING {
        return partition_serial(refs, plane);
    }
    let parts: Vec<(usize, Aabb, Aabb)> = refs
        .par_chunks_mut(CHUNK)
        .map(|c| partition_serial(c, plane))
        .collect();
    let mid: usize = parts.iter().map(|p| p.0).sum();
    // Chunk k is now [left | right]: its right refs before `mid` and its left refs after it
    // are misplaced, equally many of each; swap them pairwise in order.
    let n = refs.len();
    let split = |k: usize| k * CHUNK + parts[k].0;
    let wrong_right = (0..parts.len()).flat_map(|k| split(k)..((k + 1) * CHUNK).min(n).min(mid));
    let wrong_left = (0..parts.len()).flat_map(|k| (k * CHUNK).max(mid)..split(k));
    for (a, b) in wrong_right.zip(wrong_left) {
        refs.swap(a, b);
    }
    let (left, right) = parts.iter().fold((Aabb::EMPTY, Aabb::EMPTY), |(l, r), p| {
        (l.union(p.1), r.union(p.2))
    });
    (mid, left, right)
}

/// `fold` over `refs`, in fixed chunks on rayon's threads when there are many, merged in
/// order: with an exact `merge` (min, max, integer sums) the same result at any thread count.
fn fold_chunks<T: Send>(
    refs: &[PrimRef],
    fold: impl Fn(&[PrimRef]) -> T + Sync,
    merge: impl Fn(T, T) -> T + Sync + Send,
) -> T {
    if refs.len() < PARALLEL_BINNING {
        return fold(refs);
    }
    refs.par_chunks(CHUNK)
        .map(&fold)
        .reduce_with(merge)
        .expect("a range is never empty")
}

fn partition_serial(refs: &mut [PrimRef], plane: &Plane) -> (usize, Aabb, Aabb) {
    let (mut left, mut right) = (Aabb::EMPTY, Aabb::EMPTY);
    let (mut i, mut j) = (0, refs.len());
    loop {
        while i < j && plane.goes_left(&refs[i]) {
            let c = refs[i].centroid();
            left.grow(c, c);
            i += 1;
        }
        while i < j && !plane.goes_left(&refs[j - 1]) {
            let c = refs[j - 1].centroid();
            right.grow(c, c);
            j -= 1;
        }
        if i >= j {
            return (i, left, right);
        }
        refs.swap(i, j - 1);
    }
}

#[cfg(test)]
mod tests {
    use glam::Vec3;

    use super::super::sampling::hash_rand;
    use super::*;

    type Mesh = (Vec<Vec3>, Vec<[u32; 3]>);

    /// `n` random triangles of very different sizes in the unit cube.
    fn scatter(n: u32) -> Mesh {
        let r = |i: u32, k: u32| hash_rand(i, 0, k, 11);
        let positions = (0..n)
            .flat_map(|i| {
                let c = Vec3::new(r(i, 0), r(i, 1), r(i, 2));
                let size = 0.002 + 0.05 * r(i, 3).powi(4);
                [4, 7, 10].map(|k| c + (Vec3::new(r(i, k), r(i, k + 1), r(i, k + 2)) - 0.5) * size)
            })
            .collect();
        (
            positions,
            (0..n).map(|i| [3 * i, 3 * i + 1, 3 * i + 2]).collect(),
        )
    }

    fn build_on(threads: usize, (positions, triangles): &Mesh) -> FlatBvh {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("a thread pool");
        let (bvh, valid) = pool
            .install(|| build(positions, triangles))
            .expect("a small tree");
        assert_eq!(valid, triangles.len());
        bvh
    }

    /// Every node's child box is exactly the union of what is below it, every triangle is in
    /// exactly one leaf, a leaf's packs are full but for its last, and the depth is the
    /// longest path.
    fn check_tree(bvh: &FlatBvh, (positions, triangles): &Mesh) {
        let mut seen = vec![0u32; triangles.len()];
        let mut longest = 0;
        let mut stack = vec![(0usize, 1usize)];
        while let Some((n, depth)) = stack.pop() {
            longest = longest.max(depth);
            for (_, b, child) in bvh.nodes[n].children() {
                let mut union = Aabb::EMPTY;
                if child.is_leaf() {
                    let packs = child.packs();
                    let lanes = &bvh.original[packs.start * 4..packs.end * 4];
                    let used = lanes.iter().filter(|&&o| o != u32::MAX).count();
                    assert!(used <= LEAF_TRIANGLES && packs.len() == used.div_ceil(PACK_TRIANGLES));
                    assert!(lanes[..used].iter().all(|&o| o != u32::MAX));
                    for &o in &lanes[..used] {
                        seen[o as usize] += 1;
                        let t = PreparedTriangle::of(positions, triangles[o as usize]);
                        union = union.union(t.expect("a valid triangle").bounds());
                    }
                } else {
                    for (_, c, _) in bvh.nodes[child.node()].children() {
                        union = union.union(c);
                    }
                    stack.push((child.node(), depth + 1));
                }
                assert_eq!(b, union, "node {n}: a child box is not tight");
            }
        }
        assert!(
            seen.iter().all(|&s| s == 1),
            "a triangle is missing or repeated"
        );
        assert_eq!(bvh.depth, longest);
        assert_eq!(bvh.packs.len() * 4, bvh.original.len());
    }

    /// Large enough that the top levels build and bin in parallel.
    #[test]
    fn the_tree_is_tight_complete_and_the_same_bytes_at_any_thread_count() {
        let mesh = scatter(70_000);
        let one = build_on(1, &mesh);
        check_tree(&one, &mesh);
        for threads in [2, 3] {
            let other = build_on(threads, &mesh);
            assert_eq!(format!("{:?}", one.nodes), format!("{:?}", other.nodes));
            assert_eq!(format!("{:?}", one.packs), format!("{:?}", other.packs));
            assert_eq!(one.original, other.original);
        }
        // Pack-counted costs fill most lanes: 70,000 triangles need 17,500 full packs.
        assert!(one.packs.len() < 22_000, "{} packs", one.packs.len());
    }

    /// Triangles no bin can separate (one centroid) are split near the middle at whole
    /// packs, so the tree still ends in full packs and stays shallow.
    #[test]
    fn triangles_with_one_centroid_split_in_the_middle() {
        let mut positions = Vec::new();
        for i in 0..5000 {
            let s = 1.0 + (i % 7) as f32;
            positions.extend(
                [(-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0)].map(|(x, y)| Vec3::new(x, y, 0.0) * s),
            );
        }
        let mesh = (
            positions,
            (0..5000).map(|i| [3 * i, 3 * i + 1, 3 * i + 2]).collect(),
        );
        let bvh = build_on(2, &mesh);
        check_tree(&bvh, &mesh);
        assert_eq!(bvh.packs.len(), 1250);
        // 1250 packs under binary halving, eight children a node: ceil(log8 1250) = 4
        // levels would be perfect with one-pack leaves; halving by count gives a few more.
        assert!(bvh.depth <= 6, "depth {}", bvh.depth);
    }

    /// Sixteen triangles along x, shuffled, with a little spread in y: a leaf of them packs
    /// each run of four neighbours together.
    #[test]
    fn a_leaf_packs_neighbours_together() {
        let mut refs: Vec<PrimRef> = (0..16u32)
            .map(|i| {
                let x = ((i * 7) % 16) as f32;
                let p = Vec3::new(x, 0.1 * (i % 3) as f32, 0.0);
                let t = PreparedTriangle::new(p, p + Vec3::X * 0.5, p + Vec3::Y * 0.5);
                PrimRef::new(&t.expect("a triangle"), i)
            })
            .collect();
        order_packs(&mut refs);
        let xs: Vec<u32> = refs.iter().map(|r| r.lo.x as u32).collect();
        for (k, pack) in xs.chunks(4).enumerate() {
            let mut pack = pack.to_vec();
            pack.sort();
            assert_eq!(pack, (4 * k as u32..4 * k as u32 + 4).collect::<Vec<_>>());
        }
    }

    #[test]
    fn nothing_to_build_is_an_empty_tree() {
        let (bvh, valid) = build(&[], &[]).expect("an empty tree");
        assert!(bvh.nodes.is_empty() && bvh.packs.is_empty() && bvh.depth == 0 && valid == 0);
    }
}
