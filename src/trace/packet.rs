//! Packets: a few coherent rays (a pixel's camera rays and outline probes, a hit's AO rays)
//! traced through the BVH8 together. Each node is fetched and each child pushed once for
//! the packet; every live ray still runs its own 8-box slab test there, but those tests are
//! independent of one another, so they overlap in the core where one ray's would wait on
//! its own loads and compares. A child is visited while any ray overlaps its box, with only
//! those rays.
//!
//! The single-ray traversal has what packets cannot share (the root-box early out, children
//! ordered in registers, a jump to the one child), and packets do not pay:
//! on the embree-compare rays (`scripts/packet-compare.sh`, bunny, one thread), packets of 8
//! run 0.82x the single-ray rate on primary rays, 1.00x on shadow and 0.90x on AO rays, and
//! the bench frame renders 10-15 % faster (medians of 6 rounds in two runs) with its camera
//! rays, outline probes and AO rays traced one by one. The renderer therefore traces single
//! rays; packets stay for callers with wider, more coherent batches.
//!
//! Every ray gets exactly the answer it gets alone: a ray tests every box and triangle it
//! would alone (and perhaps more, for its neighbours' sake), against its own hit so far, and
//! equal hits are resolved by slot whatever the visit order (see [`Nearest::leaf`]).

use std::mem::MaybeUninit;

use super::bvh::{ChildRef, FlatBvh, Node, WIDTH};
use super::traverse::{
    leaf_hit, prefetch, setup, sort_farthest_first, with_stack, Nearest, NodeTest,
};
use super::triangle::{PackRay, TriangleHit};
use super::Ray;

/// Packets hold 1 to 16 rays: a bit per ray in the `u32` masks, and the state a packet
/// carries (entry distances, stack entries) grows with its size.
const fn check_size(n: usize) {
    assert!(n >= 1 && n <= 16, "a packet holds 1 to 16 rays");
}

/// The set bits of `mask`, lowest first.
#[inline(always)]
fn bits(mut mask: u32) -> impl Iterator<Item = usize> {
    std::iter::from_fn(move || {
        let k = mask.trailing_zeros() as usize;
        mask &= mask.wrapping_sub(1);
        (k < 32).then_some(k)
    })
}

/// The rays (bit `i`: ray `i`) whose mask has child `k`.
#[inline(always)]
fn rays_of<const N: usize>(masks: &[u32; N], k: usize) -> u32 {
    (0..N).fold(0, |rays, i| rays | (masks[i] >> k & 1) << i)
}

/// [`setup`] of each ray, in place. A loop, not `array::from_fn`: a closure there is not
/// inlined into the `target_feature` caller (its intrinsics become calls), and returning
/// the array by value copies a kilobyte and more.
#[inline(always)]
fn setups<'s, T: NodeTest, const N: usize>(
    rays: &[Ray; N],
    set: &'s mut [MaybeUninit<(Ray, T::Ray, PackRay)>; N],
) -> &'s [(Ray, T::Ray, PackRay); N] {
    for i in 0..N {
        set[i].write(setup::<T>(&rays[i]));
    }
    // SAFETY: every element was written above, and `MaybeUninit<X>` has the layout of `X`.
    unsafe { &*(set as *const [MaybeUninit<_>; N]).cast() }
}

/// Each live ray's slab test of `node` (within its `tmax(i)`) into `masks` and `near`; the
/// union of the masks.
///
/// # Safety
/// The CPU must support `T`'s instruction set.
#[inline(always)]
unsafe fn test_live<T: NodeTest, const N: usize>(
    set: &[(Ray, T::Ray, PackRay); N],
    node: &Node,
    live: u32,
    tmax: impl Fn(usize) -> f32,
    near: &mut [[f32; WIDTH]; N],
    masks: &mut [u32; N],
) -> u32 {
    let mut any = 0;
    for i in 0..N {
        masks[i] = if live >> i & 1 != 0 {
            T::test(&set[i].1, node, tmax(i), &mut near[i])
        } else {
            0
        };
        any |= masks[i];
    }
    any
}

/// A child waiting on the stack: the rays that overlap it and where each enters it.
#[derive(Clone, Copy)]
struct Pending<const N: usize> {
    child: ChildRef,
    rays: u32,
    near: [f32; N],
}

/// The closest hit of each ray, as [`traverse::closest`](super::traverse::closest) gives it.
///
/// # Safety
/// The CPU must support `T`'s instruction set.
#[inline(always)]
pub(crate) unsafe fn closest<T: NodeTest, const N: usize>(
    bvh: &FlatBvh,
    rays: &[Ray; N],
) -> [Option<(usize, TriangleHit)>; N] {
    const { check_size(N) };
    if bvh.nodes.is_empty() {
        return [None; N];
    }
    // As in the single-ray traversal: each visit pushes at most `WIDTH - 1` more entries
    // than it pops, so the same depth bound holds.
    with_stack(
        bvh,
        #[inline(always)]
        |stack| closest_with::<T, N>(bvh, rays, stack),
    )
}

#[inline(always)]
unsafe fn closest_with<T: NodeTest, const N: usize>(
    bvh: &FlatBvh,
    rays: &[Ray; N],
    stack: &mut [MaybeUninit<Pending<N>>],
) -> [Option<(usize, TriangleHit)>; N] {
    let mut storage = [const { MaybeUninit::uninit() }; N];
    let set = setups::<T, N>(rays, &mut storage);
    let mut found = [Nearest::new(0.0); N];
    for i in 0..N {
        found[i].tmax = set[i].0.tmax;
    }
    let mut near = [[0.0; WIDTH]; N];
    let mut masks = [0u32; N];
    let mut sp = 0usize;
    let (mut current, mut live) = (ChildRef::inner(0), (1u32 << N) - 1);
    'visit: loop {
        if current.is_leaf() {
            for i in bits(live) {
                found[i].leaf::<T>(bvh, current, &set[i].2);
            }
        } else {
            let node = bvh.node(current);
            let any = test_live::<T, N>(set, node, live, |i| found[i].tmax, &mut near, &mut masks);
            if any != 0 {
                let lead = live.trailing_zeros() as usize;
                let base = sp;
                for k in bits(any) {
                    let child = node.child[k];
                    prefetch(bvh, child);
                    let mut entry = Pending {
                        child,
                        rays: rays_of(&masks, k),
                        near: [0.0; N],
                    };
                    for (e, n) in entry.near.iter_mut().zip(&near) {
                        *e = n[k];
                    }
                    stack[sp].write(entry);
                    sp += 1;
                }
                // Visit order: the entry distances of the packet's first live ray.
                sort_farthest_first(&mut stack[base..sp], |p| p.near[lead]);
                sp -= 1;
                let next = stack[sp].assume_init();
                (current, live) = (next.child, next.rays);
                continue 'visit;
            }
        }
        loop {
            if sp == 0 {
                let mut best = [None; N];
                for i in 0..N {
                    best[i] = found[i].best;
                }
                return best;
            }
            sp -= 1;
            let next = stack[sp].assume_init();
            // Only the rays that may still find a nearer hit in it.
            let rays =
                bits(next.rays).fold(0, |r, i| r | (found[i].reaches(next.near[i]) as u32) << i);
            if rays != 0 {
                (current, live) = (next.child, rays);
                continue 'visit;
            }
        }
    }
}

/// Whether each ray is blocked, as [`traverse::occluded`](super::traverse::occluded) says.
///
/// # Safety
/// The CPU must support `T`'s instruction set.
#[inline(always)]
pub(crate) unsafe fn occluded<T: NodeTest, const N: usize>(
    bvh: &FlatBvh,
    rays: &[Ray; N],
) -> [bool; N] {
    const { check_size(N) };
    if bvh.nodes.is_empty() {
        return [false; N];
    }
    with_stack(
        bvh,
        #[inline(always)]
        |stack| occluded_with::<T, N>(bvh, rays, stack),
    )
}

#[inline(always)]
unsafe fn occluded_with<T: NodeTest, const N: usize>(
    bvh: &FlatBvh,
    rays: &[Ray; N],
    stack: &mut [MaybeUninit<(ChildRef, u32)>],
) -> [bool; N] {
    let mut storage = [const { MaybeUninit::uninit() }; N];
    let set = setups::<T, N>(rays, &mut storage);
    let all = (1u32 << N) - 1;
    let mut near = [[0.0; WIDTH]; N];
    let mut masks = [0u32; N];
    let mut blocked = 0u32;
    let mut sp = 0usize;
    let (mut current, mut live) = (ChildRef::inner(0), all);
    loop {
        let node = bvh.node(current);
        let any = test_live::<T, N>(set, node, live, |i| set[i].0.tmax, &mut near, &mut masks);
        // As alone: leaves at once, inner nodes pushed but for one visited next.
        let mut next = None;
        for k in bits(any) {
            let rays = rays_of(&masks, k) & !blocked;
            if rays == 0 {
                continue;
            }
            let child = node.child[k];
            if !child.is_leaf() {
                if let Some(n) = next.replace((child, rays)) {
                    stack[sp].write(n);
                    sp += 1;
                }
                continue;
            }
            for i in bits(rays) {
                if leaf_hit::<T>(bvh, child, &set[i].2, set[i].0.tmax) {
                    blocked |= 1 << i;
                }
            }
            if blocked == all {
                return [true; N];
            }
        }
        loop {
            if let Some((n, rays)) = next.take() {
                let rays = rays & !blocked;
                if rays != 0 {
                    (current, live) = (n, rays);
                    break;
                }
            }
            if sp == 0 {
                let mut each = [false; N];
                for (i, b) in each.iter_mut().enumerate() {
                    *b = blocked >> i & 1 != 0;
                }
                return each;
            }
            sp -= 1;
            next = Some(stack[sp].assume_init());
        }
    }
}
