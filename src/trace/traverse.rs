//! Stack traversal of the BVH4: closest hit (children visited nearest first) and early-exit
//! occlusion. Everything is `inline(always)` so [`super::isa`] compiles the same loops once
//! per instruction set.

use std::mem::MaybeUninit;

use glam::{Vec3A, Vec4};

use super::bvh::{leaf_packs, FlatBvh, Node, LEAF};
use super::triangle::{PackRay, TriangleHit};
use super::Ray;

/// Far distances (and the best hit so far, when pruning) are scaled up by this, a few ulps,
/// so rounding never culls a box the ray touches: the slab form `(b - o) * inv` is exact to
/// two roundings (Ize, "Robust BVH Ray Traversal", 2013). Visit order and pruning are then
/// the only things rounding can change, and with ties resolved by slot neither changes an
/// answer. (The fused form `b * inv - o * inv` saves one op per plane but cancels badly near
/// the origin, beyond what a relative scale covers; it is not used for that reason.)
const ROBUST: f32 = 1.0 + 4.0 * f32::EPSILON;

/// Direction components below this magnitude count as zero.
const ZERO_DIR: f32 = 1.0 / 18446744073709551616.0; // 2^-64

/// Stand-in inverse for a zero direction component: finite (no `0 * inf = NaN`) but large
/// enough that with the origin nudged by [`zero_axis_margin`] the axis's slab reads as
/// "always inside" (near below -2^40, far above 2^40) or "never".
const ZERO_INV: f32 = 1.2676506e30; // 2^100

/// How far a zero-direction axis widens the boxes: a ray lying exactly in a box's face
/// plane stays in the box for all `t`, and `(b - o) * inv` alone would read 0 there.
fn zero_axis_margin(o: Vec3A) -> Vec3A {
    (o.abs() * (1.0 / 1048576.0)).max(Vec3A::splat(1.0 / 1152921504606846976.0))
    // 2^-20, 2^-60
}

/// Per-ray constants, splatted once: origin, inverse direction, and which plane of each
/// axis the ray meets first (from the direction's sign).
pub(crate) struct NodeRay {
    pack: PackRay,
    /// Origins for the near and far planes: equal unless the axis's direction is zero.
    o_near: [Vec4; 3],
    o_far: [Vec4; 3],
    inv: [Vec4; 3],
    near: [usize; 3],
    far: [usize; 3],
    tmin: Vec4,
    tmax: f32,
}

impl NodeRay {
    #[inline(always)]
    pub fn new(ray: &Ray) -> Self {
        let dir = Vec3A::from(ray.dir);
        let origin = Vec3A::from(ray.origin);
        let zero = dir.abs().cmplt(Vec3A::splat(ZERO_DIR));
        // -0 counts as negative, consistently for the inverse, the margin and plane choice.
        let sign = Vec3A::ONE.copysign(dir);
        let inv = Vec3A::select(zero, Vec3A::splat(ZERO_INV) * sign, dir.recip());
        let margin = Vec3A::select(zero, zero_axis_margin(origin) * sign, Vec3A::ZERO);
        let (o_near, o_far) = (origin + margin, origin - margin);
        let neg = [0, 1, 2].map(|a| usize::from(inv[a] < 0.0));
        let splat = |v: Vec3A| [0, 1, 2].map(|a| Vec4::splat(v[a]));
        Self {
            pack: PackRay::new(origin, dir, ray.tmin, ray.tmax),
            o_near: splat(o_near),
            o_far: splat(o_far),
            inv: splat(inv),
            near: [0, 1, 2].map(|a| a + 3 * neg[a]),
            far: [0, 1, 2].map(|a| a + 3 - 3 * neg[a]),
            tmin: Vec4::splat(ray.tmin),
            tmax: ray.tmax,
        }
    }

    /// Entry distances and the 4-bit mask of children whose box the ray overlaps within
    /// `[tmin, tmax]` (widened by [`ROBUST`]).
    #[inline(always)]
    fn test(&self, node: &Node, tmax: f32) -> (Vec4, u32) {
        let p = &node.planes;
        let near_plane = |a: usize| (p[self.near[a]] - self.o_near[a]) * self.inv[a];
        let far_plane = |a: usize| (p[self.far[a]] - self.o_far[a]) * self.inv[a];
        let (nx, ny, nz) = (near_plane(0), near_plane(1), near_plane(2));
        let (fx, fy, fz) = (far_plane(0), far_plane(1), far_plane(2));
        let near = nx.max(ny).max(nz.max(self.tmin));
        let far = fx.min(fy).min(fz).min(Vec4::splat(tmax)) * ROBUST;
        (near, near.cmple(far).bitmask())
    }
}

/// Deepest tree whose traversal stack lives on the machine stack; deeper (pathological)
/// trees use a heap stack.
const INLINE_STACK: usize = 3 * 64 + 1;

type Entry = (u32, f32);

/// Closest hit: the lane index (`pack * 4 + lane`, see `FlatBvh::original`) and the hit.
/// Among equally near hits the lowest lane index wins, so the answer does not depend on the
/// order children were visited in.
#[inline(always)]
pub(crate) fn closest(bvh: &FlatBvh, ray: &Ray) -> Option<(usize, TriangleHit)> {
    if bvh.nodes.is_empty() {
        return None;
    }
    let r = NodeRay::new(ray);
    if bvh.stack_len() <= INLINE_STACK {
        let mut stack = [const { MaybeUninit::<Entry>::uninit() }; INLINE_STACK];
        closest_with(bvh, &r, &mut stack)
    } else {
        let mut stack = vec![MaybeUninit::<Entry>::uninit(); bvh.stack_len()];
        closest_with(bvh, &r, &mut stack)
    }
}

/// Pushes the children in `mask` onto the stack and sorts them so the nearest is on top.
#[inline(always)]
fn push_sorted(
    stack: &mut [MaybeUninit<Entry>],
    sp: &mut usize,
    node: &Node,
    near: &[f32; 4],
    mut mask: u32,
) {
    let base = *sp;
    while mask != 0 {
        let k = mask.trailing_zeros() as usize;
        mask &= mask - 1;
        let entry = (node.child[k], near[k]);
        // Insertion sort, farthest at the bottom; equal distances keep child order.
        let mut i = *sp;
        // SAFETY (both reads): every slot in base..sp was written by this loop.
        while i > base && unsafe { stack[i - 1].assume_init().1 } < entry.1 {
            stack[i] = stack[i - 1];
            i -= 1;
        }
        stack[i] = MaybeUninit::new(entry);
        *sp += 1;
    }
}

#[inline(always)]
fn closest_with(
    bvh: &FlatBvh,
    r: &NodeRay,
    stack: &mut [MaybeUninit<Entry>],
) -> Option<(usize, TriangleHit)> {
    let mut best_t = r.tmax;
    let mut best: Option<(usize, TriangleHit)> = None;
    let mut sp = 0usize;
    let mut current = 0u32;
    loop {
        if current & LEAF == 0 {
            let node = &bvh.nodes[current as usize];
            let (near, mask) = r.test(node, best_t);
            let near = near.to_array();
            match mask.count_ones() {
                0 => {}
                1 => {
                    current = node.child[mask.trailing_zeros() as usize];
                    continue;
                }
                2 => {
                    let a = mask.trailing_zeros() as usize;
                    let b = (mask & (mask - 1)).trailing_zeros() as usize;
                    let (first, second) = if near[a] <= near[b] { (a, b) } else { (b, a) };
                    stack[sp] = MaybeUninit::new((node.child[second], near[second]));
                    sp += 1;
                    current = node.child[first];
                    continue;
                }
                _ => push_sorted(stack, &mut sp, node, &near, mask),
            }
        } else {
            let (first, count) = leaf_packs(current);
            for (k, pack) in bvh.packs[first..first + count].iter().enumerate() {
                let (mask, t, u, v) = pack.intersect(&r.pack, best_t);
                if mask == 0 {
                    continue;
                }
                let nearest = t.min_element();
                let lane = t.cmpeq(Vec4::splat(nearest)).bitmask().trailing_zeros() as usize;
                let slot = (first + k) * 4 + lane;
                if nearest < best_t || best.is_none_or(|(s, _)| slot < s) {
                    best_t = nearest;
                    let hit = TriangleHit {
                        t: nearest,
                        u: u[lane],
                        v: v[lane],
                    };
                    best = Some((slot, hit));
                }
            }
        }
        current = loop {
            if sp == 0 {
                return best;
            }
            sp -= 1;
            // SAFETY: slots below sp were written before sp passed them.
            let (next, t_near) = unsafe { stack[sp].assume_init() };
            // Skip subtrees entered beyond a hit found after they were pushed.
            if t_near <= best_t * ROBUST {
                break next;
            }
        };
    }
}

/// True when any triangle is hit with `t` in `[tmin, tmax)`; stops at the first one found.
#[inline(always)]
pub(crate) fn occluded(bvh: &FlatBvh, ray: &Ray) -> bool {
    if bvh.nodes.is_empty() {
        return false;
    }
    let r = NodeRay::new(ray);
    if bvh.stack_len() <= INLINE_STACK {
        let mut stack = [const { MaybeUninit::<u32>::uninit() }; INLINE_STACK];
        occluded_with(bvh, &r, &mut stack)
    } else {
        let mut stack = vec![MaybeUninit::<u32>::uninit(); bvh.stack_len()];
        occluded_with(bvh, &r, &mut stack)
    }
}

#[inline(always)]
fn occluded_with(bvh: &FlatBvh, r: &NodeRay, stack: &mut [MaybeUninit<u32>]) -> bool {
    let mut sp = 0usize;
    let mut current = 0u32;
    loop {
        if current & LEAF == 0 {
            let node = &bvh.nodes[current as usize];
            let (near, mut mask) = r.test(node, r.tmax);
            if mask != 0 {
                // Any blocker ends the search, so only the cheap two-child case is ordered.
                if mask.count_ones() == 2 {
                    let near = near.to_array();
                    let a = mask.trailing_zeros() as usize;
                    let b = (mask & (mask - 1)).trailing_zeros() as usize;
                    let (first, second) = if near[a] <= near[b] { (a, b) } else { (b, a) };
                    stack[sp] = MaybeUninit::new(node.child[second]);
                    sp += 1;
                    current = node.child[first];
                    continue;
                }
                let k = mask.trailing_zeros() as usize;
                mask &= mask - 1;
                while mask != 0 {
                    stack[sp] = MaybeUninit::new(node.child[mask.trailing_zeros() as usize]);
                    sp += 1;
                    mask &= mask - 1;
                }
                current = node.child[k];
                continue;
            }
        } else {
            let (first, count) = leaf_packs(current);
            let leaf = &bvh.packs[first..first + count];
            if leaf
                .iter()
                .any(|pack| pack.intersect(&r.pack, r.tmax).0 != 0)
            {
                return true;
            }
        }
        if sp == 0 {
            return false;
        }
        sp -= 1;
        // SAFETY: slots below sp were written before sp passed them.
        current = unsafe { stack[sp].assume_init() };
    }
}
