//! Stack traversal of the BVH8: closest hit and early-exit occlusion, written once over a
//! [`NodeTest`] so each instruction set (see [`isa`](super::isa)) supplies only the 8-box
//! slab test and, where it is wider, a test of two triangle packs at once (why the sets
//! answer every ray the same: see the `isa` module).

use std::mem::MaybeUninit;

use glam::{Vec3A, Vec4};

use super::aabb::Aabb;
use super::bvh::{ChildRef, FlatBvh, Node, WIDTH};
use super::triangle::{PackRay, TriangleHit, TrianglePack};
use super::Ray;

/// Stand-in magnitude for a zero (or tinier) direction component: its inverse, 2^100, is
/// large enough that with the origin moved by [`margin`] the axis's slab reads as "always
/// inside" or "never" (|t| beyond 2^40) without overflowing to inf or NaN.
const ZERO_DIR: f32 = 7.888609e-31; // 2^-100

/// How far each box is widened along an axis, through the origin: the min planes see the
/// origin moved up and the max planes down. A ray lying exactly in a box face then reads as
/// inside the slab (not as the empty interval `[-huge, 0]` of `0 * inverse`), and rounding
/// of `plane - origin` can never cull a box the ray touches. 2^-20 relative is far below
/// any box a traversal would otherwise skip usefully.
fn margin(o: Vec3A) -> Vec3A {
    // 2^-20 relative, at least 2^-60
    (o.abs() * 9.536743e-7).max(Vec3A::splat(8.673617e-19))
}

/// The current hit's distance is stretched by this factor before boxes are culled against it:
/// the triangle test rounds differently from the slab test, and a triangle it hits must never
/// be in a box culled as entered just beyond the hit so far (after Ize, "Robust BVH Ray
/// Traversal", 2013; the boxes' own rounding is covered by [`margin`]).
pub(crate) const FAR_SCALE: f32 = 1.0 + 9.536743e-7; // 1 + 2^-20

/// Per-ray constants of the slab test in lanes of `V`: [`SlabRay`] (scalars) once per ray,
/// then broadcast into each instruction set's vectors. Per axis, the plane a ray enters a
/// box through is chosen once from the direction's sign (the min plane going up, the max
/// plane going down), so a node visit computes six plane distances per child instead of
/// sorting pairs.
pub(crate) struct Splat<V> {
    /// Rows of [`Node::planes`] holding each axis's entry and exit planes.
    pub near_row: [usize; 3],
    pub far_row: [usize; 3],
    /// What the plane distance subtracts: in a [`SlabRay`], the origin widened by [`margin`]
    /// toward the side each plane is seen from; broadcast, that or (for a fused
    /// multiply-subtract) it times the inverse direction.
    pub near_origin: [V; 3],
    pub far_origin: [V; 3],
    pub inv: [V; 3],
    pub tmin: V,
}

pub(crate) type SlabRay = Splat<f32>;

impl SlabRay {
    fn new(ray: &Ray) -> Self {
        let dir = Vec3A::from(ray.dir);
        let safe = Vec3A::select(
            dir.abs().cmplt(Vec3A::splat(ZERO_DIR)),
            Vec3A::splat(ZERO_DIR).copysign(dir),
            dir,
        );
        let inv = safe.recip();
        let o = Vec3A::from(ray.origin);
        // A min plane sees the origin moved up, a max plane sees it moved down; the entry
        // plane is the min plane going up. Signs by `copysign`, not branches: a ray's
        // direction is as good as random to the branch predictor.
        let toward = margin(o).copysign(inv);
        let down = inv.is_negative_bitmask() as usize;
        let inv = inv.to_array();
        Self {
            near_row: [0, 1, 2].map(|a| 2 * a + (down >> a & 1)),
            far_row: [0, 1, 2].map(|a| 2 * a + (!down >> a & 1)),
            near_origin: (o + toward).to_array(),
            far_origin: (o - toward).to_array(),
            inv,
            tmin: ray.tmin,
        }
    }

    /// Whether the ray overlaps `b` within `[tmin, tmax * FAR_SCALE]`, by the arithmetic of
    /// [`Portable::test`] (so as conservative) on one box.
    #[inline(always)]
    fn enters(&self, b: &Aabb, tmax: f32) -> bool {
        let inv = Vec3A::from_array(self.inv);
        let down = inv.cmplt(Vec3A::ZERO);
        let near = Vec3A::select(down, b.hi, b.lo);
        let far = Vec3A::select(down, b.lo, b.hi);
        let t0 = (near - Vec3A::from_array(self.near_origin)) * inv;
        let t1 = (far - Vec3A::from_array(self.far_origin)) * inv;
        t0.max_element().max(self.tmin) <= t1.min_element().min(tmax * FAR_SCALE)
    }

    /// Broadcast into vectors `V`, with the given origins (see [`Splat::near_origin`]).
    #[inline(always)]
    pub fn splat<V>(
        &self,
        near_origin: [f32; 3],
        far_origin: [f32; 3],
        splat: impl Fn(f32) -> V,
    ) -> Splat<V> {
        Splat {
            near_origin: near_origin.map(&splat),
            far_origin: far_origin.map(&splat),
            inv: self.inv.map(&splat),
            near_row: self.near_row,
            far_row: self.far_row,
            tmin: splat(self.tmin),
        }
    }
}

/// One instruction set's slab test of a node's eight boxes, and its test of a leaf's packs
/// two at a time.
pub(crate) trait NodeTest {
    /// Per-ray constants in the set's registers.
    type Ray;

    fn prepare(ray: &SlabRay) -> Self::Ray;

    /// A mask of the children whose box the ray overlaps within `[tmin, tmax * FAR_SCALE]`,
    /// their entry distances written to `near`.
    ///
    /// # Safety
    /// The CPU must support the implementing instruction set.
    unsafe fn test(ray: &Self::Ray, node: &Node, tmax: f32, near: &mut [f32; WIDTH]) -> u32;

    /// [`TrianglePack::nearest`] of two packs, `b`'s lanes numbered 4 to 7 (equally near
    /// hits go to the lowest lane).
    ///
    /// # Safety
    /// The CPU must support the implementing instruction set.
    #[inline(always)]
    unsafe fn nearest_pair(
        a: &TrianglePack,
        b: &TrianglePack,
        ray: &PackRay,
        tmax: f32,
    ) -> Option<(usize, TriangleHit)> {
        match (a.nearest(ray, tmax), b.nearest(ray, tmax)) {
            (Some(x), Some(y)) if y.1.t < x.1.t => Some((y.0 + 4, y.1)),
            (None, Some(y)) => Some((y.0 + 4, y.1)),
            (x, _) => x,
        }
    }

    /// [`TrianglePack::hit`] of either pack.
    ///
    /// # Safety
    /// The CPU must support the implementing instruction set.
    #[inline(always)]
    unsafe fn hit_pair(a: &TrianglePack, b: &TrianglePack, ray: &PackRay, tmax: f32) -> bool {
        a.hit(ray, tmax) || b.hit(ray, tmax)
    }
}

/// Whether `leaf` has a triangle hit with `t` in `[tmin, tmax)`, its packs tested two at a
/// time.
///
/// # Safety
/// The CPU must support `T`'s instruction set.
#[inline(always)]
pub(super) unsafe fn leaf_hit<T: NodeTest>(
    bvh: &FlatBvh,
    leaf: ChildRef,
    ray: &PackRay,
    tmax: f32,
) -> bool {
    // A loop, not `any` with a closure: the closure would be compiled apart from the
    // `target_feature` caller, without its instruction set (see `with_stack`).
    for pair in bvh.packs[leaf.packs()].chunks(2) {
        let hit = match pair {
            [a, b] => T::hit_pair(a, b, ray, tmax),
            [a] => a.hit(ray, tmax),
            _ => false,
        };
        if hit {
            return true;
        }
    }
    false
}

/// The portable set: two 4-wide halves with glam (SSE2 on x86-64, NEON on aarch64).
pub(crate) struct Portable;

impl NodeTest for Portable {
    type Ray = Splat<Vec4>;

    fn prepare(ray: &SlabRay) -> Splat<Vec4> {
        ray.splat(ray.near_origin, ray.far_origin, Vec4::splat)
    }

    #[inline(always)]
    unsafe fn test(ray: &Splat<Vec4>, node: &Node, tmax: f32, near: &mut [f32; WIDTH]) -> u32 {
        let tmax = Vec4::splat(tmax * FAR_SCALE);
        let mut mask = 0;
        for half in 0..2 {
            let plane = |row: usize| Vec4::from_slice(&node.planes[row][4 * half..]);
            let t = |a: usize, rows: &[usize; 3], origin: &[Vec4; 3]| {
                (plane(rows[a]) - origin[a]) * ray.inv[a]
            };
            let entry = |a| t(a, &ray.near_row, &ray.near_origin);
            let exit = |a| t(a, &ray.far_row, &ray.far_origin);
            let enter = entry(0).max(entry(1)).max(entry(2).max(ray.tmin));
            let leave = exit(0).min(exit(1)).min(exit(2).min(tmax));
            enter.write_to_slice(&mut near[4 * half..]);
            mask |= enter.cmple(leave).bitmask() << (4 * half);
        }
        mask
    }
}

/// Deepest stack kept on the machine stack; larger trees (pathological) use a heap stack.
const INLINE_STACK: usize = 256;

/// `query` run with an uninitialised stack deep enough for `bvh`: on the machine stack up to
/// [`INLINE_STACK`] entries, else on the heap. `query` must be an `#[inline(always)]`
/// closure: compiled apart from the `target_feature` caller it loses its instruction set and
/// its intrinsics become calls (measured 5x slower).
#[inline(always)]
pub(super) fn with_stack<E: Copy, R>(
    bvh: &FlatBvh,
    query: impl FnOnce(&mut [MaybeUninit<E>]) -> R,
) -> R {
    if bvh.stack_len() <= INLINE_STACK {
        query(&mut [MaybeUninit::uninit(); INLINE_STACK])
    } else {
        query(&mut vec![MaybeUninit::uninit(); bvh.stack_len()])
    }
}

/// Closest hit: the lane index (`pack * 4 + lane`, see `FlatBvh::original`) and the hit.
///
/// # Safety
/// The CPU must support `T`'s instruction set.
#[inline(always)]
pub(crate) unsafe fn closest<T: NodeTest>(
    bvh: &FlatBvh,
    ray: &Ray,
) -> Option<(usize, TriangleHit)> {
    if bvh.nodes.is_empty() {
        return None;
    }
    with_stack(
        bvh,
        #[inline(always)]
        |stack| closest_with::<T>(bvh, ray, stack),
    )
}

#[inline(always)]
unsafe fn closest_with<T: NodeTest>(
    bvh: &FlatBvh,
    ray: &Ray,
    stack: &mut [MaybeUninit<(ChildRef, f32)>],
) -> Option<(usize, TriangleHit)> {
    let ray = scalar_copy(ray);
    let slab = SlabRay::new(&ray);
    // Rays that miss the whole tree (most primary rays that miss) are answered before the
    // broadcasts below and the root's 8-wide test. Measured on the bunny's primary rays:
    // 7-9 % more per second at 1 and 2 threads (median of 8-16 rounds); not done for
    // occlusion, whose rays start on a surface.
    if !slab.enters(&bvh.root, ray.tmax) {
        return None;
    }
    let (lanes, pack_ray) = broadcast::<T>(&ray, &slab);
    let mut near = [0.0; WIDTH];
    let mut found = Nearest::new(ray.tmax);
    let mut sp = 0usize;
    let mut current = ChildRef::inner(0);
    'visit: loop {
        if current.is_leaf() {
            found.leaf::<T>(bvh, current, &pack_ray);
        } else {
            let node = bvh.node(current);
            let mut mask = T::test(&lanes, node, found.tmax, &mut near);
            if mask != 0 {
                let first = mask.trailing_zeros() as usize;
                mask &= mask - 1;
                if mask == 0 {
                    current = child_at(node, first);
                    continue 'visit;
                }
                let second = mask.trailing_zeros() as usize;
                mask &= mask - 1;
                let (a, b) = (
                    (node.child[first], near[first]),
                    (node.child[second], near[second]),
                );
                if mask == 0 {
                    let (go, later) = nearer(a, b);
                    // Only what waits on the stack (see `prefetch`).
                    prefetch(bvh, later.0);
                    stack[sp].write(later);
                    sp += 1;
                    current = go.0;
                    continue 'visit;
                }
                let third = mask.trailing_zeros() as usize;
                let rest = mask & (mask - 1);
                if rest == 0 {
                    // Three, ordered in registers by three exchanges. All three are
                    // asked for, as with more: leaving out the one visited next measured
                    // 4 % slower here, unlike with two.
                    let c = (node.child[third], near[third]);
                    for e in [a, b, c] {
                        prefetch(bvh, e.0);
                    }
                    let (ab, later_ab) = nearer(a, b);
                    let (go, later_c) = nearer(ab, c);
                    let (middle, last) = nearer(later_ab, later_c);
                    stack[sp].write(last);
                    stack[sp + 1].write(middle);
                    sp += 2;
                    current = go.0;
                    continue 'visit;
                }
                if rest & (rest - 1) == 0 {
                    // Four, ordered in registers by a five-exchange sorting network
                    // rather than sorted on the stack: on the bunnies' primary rays, one
                    // thread pinned, 3-10 % more per second (median of 8-12 rounds).
                    let fourth = rest.trailing_zeros() as usize;
                    // `c` is made in each case: made once above both, it measured 4-5 %
                    // slower (median of 8 rounds).
                    let c = (node.child[third], near[third]);
                    let d = (node.child[fourth], near[fourth]);
                    for e in [a, b, c, d] {
                        prefetch(bvh, e.0);
                    }
                    let (a, b) = nearer(a, b);
                    let (c, d) = nearer(c, d);
                    let (a, c) = nearer(a, c);
                    let (b, d) = nearer(b, d);
                    let (b, c) = nearer(b, c);
                    stack[sp].write(d);
                    stack[sp + 1].write(c);
                    stack[sp + 2].write(b);
                    sp += 3;
                    current = a.0;
                    continue 'visit;
                }
                // Five or more: push all, nearest last, and go to it.
                let base = sp;
                prefetch(bvh, a.0);
                prefetch(bvh, b.0);
                stack[sp].write(a);
                stack[sp + 1].write(b);
                sp += 2;
                while mask != 0 {
                    let k = mask.trailing_zeros() as usize;
                    mask &= mask - 1;
                    prefetch(bvh, node.child[k]);
                    stack[sp].write((node.child[k], near[k]));
                    sp += 1;
                }
                sort_farthest_first(&mut stack[base..sp], |e| e.1);
                sp -= 1;
                current = stack[sp].assume_init().0;
                continue 'visit;
            }
        }
        loop {
            if sp == 0 {
                return found.best;
            }
            sp -= 1;
            let (next, t_near) = stack[sp].assume_init();
            // Skip subtrees entered beyond a hit found after they were pushed.
            if found.reaches(t_near) {
                current = next;
                continue 'visit;
            }
        }
    }
}

/// `node.child[k]`, but by a jump on `k` rather than a load at an offset computed from it:
/// the guessed jump lets the child's loads start before the node's slab test is done, and
/// neighbouring rays mostly take the same child. Measured on the bunny's primary rays, one
/// thread: 4-12 % more rays per second where a visit has one child to go to (jumps for the
/// two-child case as well gained nothing more).
#[inline(always)]
fn child_at(node: &Node, k: usize) -> ChildRef {
    const { assert!(WIDTH == 8, "one arm per child") };
    macro_rules! jump {
        ($($k:literal)*) => {
            match k {
                $($k => {
                    keep_branch();
                    node.child[$k]
                })*
                _ => node.child[WIDTH - 1],
            }
        };
    }
    jump!(0 1 2 3 4 5 6)
}

/// The nearer of two stack entries first (the first of equally near ones).
///
/// A branch, not the conditional moves the compiler would choose: a guessed branch lets the
/// next node's loads start before the distances are compared, and neighbouring rays mostly
/// order a node's children alike. Measured on the bunny's primary rays that hit: 7 % faster.
#[inline(always)]
fn nearer(a: (ChildRef, f32), b: (ChildRef, f32)) -> ((ChildRef, f32), (ChildRef, f32)) {
    if a.1 <= b.1 {
        (a, b)
    } else {
        keep_branch();
        (b, a)
    }
}

/// An empty statement the optimiser cannot see through, so the branch holding it is not
/// turned into conditional moves.
#[inline(always)]
fn keep_branch() {
    #[cfg(any(target_arch = "x86_64", target_arch = "aarch64"))]
    // SAFETY: no instructions.
    unsafe {
        std::arch::asm!("", options(nomem, nostack, preserves_flags))
    };
}

/// A closest-hit query's progress: the best hit so far and the distance boxes are culled
/// against.
#[derive(Clone, Copy)]
pub(super) struct Nearest {
    pub tmax: f32,
    pub best: Option<(usize, TriangleHit)>,
}

impl Nearest {
    #[inline(always)]
    pub fn new(tmax: f32) -> Self {
        Self { tmax, best: None }
    }

    /// Whether a box entered at `t_near` may still hold a nearer hit.
    #[inline(always)]
    pub fn reaches(&self, t_near: f32) -> bool {
        t_near <= self.tmax * FAR_SCALE
    }

    /// Tests the triangles of `leaf`, two packs at a time.
    ///
    /// # Safety
    /// The CPU must support `T`'s instruction set.
    #[inline(always)]
    pub unsafe fn leaf<T: NodeTest>(&mut self, bvh: &FlatBvh, leaf: ChildRef, ray: &PackRay) {
        let packs = leaf.packs();
        let first = packs.start;
        for (i, pair) in bvh.packs[packs].chunks(2).enumerate() {
            // Hits as near as the best so far still pass, for the tie-break below.
            let bound = if self.best.is_some() {
                next_up(self.tmax)
            } else {
                self.tmax
            };
            let found = match pair {
                [a, b] => T::nearest_pair(a, b, ray, bound),
                [a] => a.nearest(ray, bound),
                _ => None,
            };
            let Some((lane, hit)) = found else { continue };
            let slot = (first + 2 * i) * 4 + lane;
            // Equally near hits go to the lowest slot, so the answer does not depend on
            // the order children were visited in (which entry distances decide, and
            // those round differently with and without FMA, and differ in a packet).
            if self.best.is_none_or(|(s, _)| hit.t < self.tmax || slot < s) {
                self.tmax = hit.t;
                self.best = Some((slot, hit));
            }
        }
    }
}

/// What a query computes once per ray: the ray itself ([`scalar_copy`]), its slab-test
/// constants in `T`'s registers and its pack-test constants.
#[inline(always)]
pub(super) fn setup<T: NodeTest>(ray: &Ray) -> (Ray, T::Ray, PackRay) {
    let ray = scalar_copy(ray);
    let (lanes, pack_ray) = broadcast::<T>(&ray, &SlabRay::new(&ray));
    (ray, lanes, pack_ray)
}

/// The ray's slab-test constants in `T`'s registers and its pack-test constants.
#[inline(always)]
fn broadcast<T: NodeTest>(ray: &Ray, slab: &SlabRay) -> (T::Ray, PackRay) {
    let pack_ray = PackRay::new(Vec3A::from(ray.origin), Vec3A::from(ray.dir), ray.tmin);
    (T::prepare(slab), pack_ray)
}

/// `ray` read one float at a time. The caller has just written it, often with stores of
/// other sizes and offsets than the vector loads the setup would use; a load spanning two
/// stores cannot be forwarded from them and waits for both to reach the cache.
#[inline(always)]
fn scalar_copy(ray: &Ray) -> Ray {
    // SAFETY: reads of valid, aligned floats; volatile only keeps them from being merged
    // into wider loads.
    let f = |x: &f32| unsafe { std::ptr::read_volatile(x) };
    let v = |v: &glam::Vec3| glam::Vec3::new(f(&v.x), f(&v.y), f(&v.z));
    Ray {
        origin: v(&ray.origin),
        dir: v(&ray.dir),
        tmin: f(&ray.tmin),
        tmax: f(&ray.tmax),
    }
}

/// Asks the cache for the first pack of `child` when it is a leaf, ahead of its visit: a
/// stacked leaf waits a while, and the packs (most of the tree's bytes) outgrow a core's
/// cache on meshes this size. Inner nodes are not asked for: they stay cached. Measured on
/// the bunnies: primary rays +15 % at one thread (-1 % at two, where each core's share
/// fits); whole leaves or inner nodes too cost more than they gained, so did asking for the
/// child visited next, and occlusion rays (which stop early) gained nothing.
#[inline(always)]
pub(super) fn prefetch(bvh: &FlatBvh, child: ChildRef) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
        // Written as a byte count rather than an early return: the traversal compiled
        // this way measured faster (the register allocation of the whole loop changes).
        let (start, bytes) = if child.is_leaf() {
            let p = bvh.packs.as_ptr().wrapping_add(child.packs().start);
            (p.cast::<i8>(), size_of::<TrianglePack>())
        } else {
            (bvh.nodes.as_ptr().cast::<i8>(), 0)
        };
        for offset in (0..bytes).step_by(64) {
            // SAFETY: a prefetch is a hint; it never faults, whatever the address.
            unsafe { _mm_prefetch::<_MM_HINT_T0>(start.wrapping_add(offset)) };
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = (bvh, child);
}

/// The least `f32` above the finite `x`.
fn next_up(x: f32) -> f32 {
    let bits = x.to_bits();
    match (x == 0.0, x > 0.0) {
        (true, _) => f32::from_bits(1),
        (false, true) => f32::from_bits(bits + 1),
        (false, false) => f32::from_bits(bits - 1),
    }
}

/// Insertion sort by descending `key` (at most eight initialised entries).
#[inline(always)]
pub(super) unsafe fn sort_farthest_first<E: Copy>(
    entries: &mut [MaybeUninit<E>],
    key: impl Fn(&E) -> f32,
) {
    for i in 1..entries.len() {
        let item = entries[i].assume_init();
        let mut j = i;
        while j > 0 && key(&entries[j - 1].assume_init()) < key(&item) {
            entries[j] = entries[j - 1];
            j -= 1;
        }
        entries[j].write(item);
    }
}

/// True when any triangle is hit with `t` in `[tmin, tmax)`; stops at the first one found.
///
/// # Safety
/// The CPU must support `T`'s instruction set.
#[inline(always)]
pub(crate) unsafe fn occluded<T: NodeTest>(bvh: &FlatBvh, ray: &Ray) -> bool {
    if bvh.nodes.is_empty() {
        return false;
    }
    with_stack(
        bvh,
        #[inline(always)]
        |stack| occluded_with::<T>(bvh, ray, stack),
    )
}

#[inline(always)]
unsafe fn occluded_with<T: NodeTest>(
    bvh: &FlatBvh,
    ray: &Ray,
    stack: &mut [MaybeUninit<ChildRef>],
) -> bool {
    let (ray, lanes, pack_ray) = setup::<T>(ray);
    let mut near = [0.0; WIDTH];
    let mut sp = 0usize;
    let mut current = ChildRef::inner(0);
    loop {
        let node = bvh.node(current);
        let mut mask = T::test(&lanes, node, ray.tmax, &mut near);
        // Any blocker ends the search, so children are not sorted; leaves are tested at
        // once (the cheapest way to end it), inner nodes pushed but for one visited next.
        let mut next = None;
        while mask != 0 {
            let k = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            let child = node.child[k];
            if !child.is_leaf() {
                if let Some(n) = next.replace(child) {
                    stack[sp].write(n);
                    sp += 1;
                }
            } else if leaf_hit::<T>(bvh, child, &pack_ray, ray.tmax) {
                return true;
            }
        }
        current = match next {
            Some(n) => n,
            None if sp == 0 => return false,
            None => {
                sp -= 1;
                stack[sp].assume_init()
            }
        };
    }
}
