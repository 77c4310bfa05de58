//! Stack traversal of the flattened BVH2: closest hit and early-exit occlusion.

use glam::{Vec3A, Vec4, Vec4Swizzles};

use super::bvh::{FlatBvh, Node};
use super::triangle::{PackRay, TriangleHit};
use super::Ray;

/// Per-ray constants for the two-box slab test, splatted once per ray.
struct SlabRay {
    pack: PackRay,
    ox: Vec4,
    oy: Vec4,
    oz: Vec4,
    ix: Vec4,
    iy: Vec4,
    iz: Vec4,
    tmin: f32,
}

/// Stand-in magnitude for a zero (or tinier) direction component: its inverse, 2^100, is
/// large enough that with the origin moved by [`margin`] the axis's slab reads as "always
/// inside" or "never" (|t| beyond 2^40) without overflowing to inf or NaN.
const ZERO_DIR: f32 = 7.888609e-31; // 2^-100

/// How far each box is widened along an axis, through the origin: the min planes see the
/// origin moved up and the max planes down. A ray lying exactly in a box face then reads as
/// inside the slab (not as the empty interval `[-huge, 0]` of `0 * inverse`), and rounding
/// of `plane - origin` can never cull a box the ray touches. 2^-20 relative is far below
/// any box a traversal would otherwise skip usefully.
fn margin(o: f32) -> f32 {
    (o.abs() * 9.536743e-7).max(8.673617e-19) // 2^-20 relative, at least 2^-60
}

/// The current hit's distance is stretched by this factor before boxes are culled against it:
/// the triangle test rounds differently from the slab test, and a triangle it hits must never
/// be in a box culled as entered just beyond the hit so far (after Ize, "Robust BVH Ray
/// Traversal", 2013; the boxes' own rounding is covered by [`margin`]).
const FAR_SCALE: f32 = 1.0 + 9.536743e-7; // 1 + 2^-20

impl SlabRay {
    fn new(ray: &Ray) -> Self {
        let dir = Vec3A::from(ray.dir);
        let safe = Vec3A::select(
            dir.abs().cmplt(Vec3A::splat(ZERO_DIR)),
            Vec3A::splat(ZERO_DIR).copysign(dir),
            dir,
        );
        let inv = safe.recip();
        let origin = Vec3A::from(ray.origin);
        // Lanes are [left.min, right.min, left.max, right.max] (see `Node`).
        let widened = |o: f32| {
            let m = margin(o);
            Vec4::new(o + m, o + m, o - m, o - m)
        };
        Self {
            pack: PackRay::new(origin, dir, ray.tmin),
            ox: widened(origin.x),
            oy: widened(origin.y),
            oz: widened(origin.z),
            ix: Vec4::splat(inv.x),
            iy: Vec4::splat(inv.y),
            iz: Vec4::splat(inv.z),
            tmin: ray.tmin,
        }
    }

    /// Entry distances (lanes 0 and 1) and a 2-bit mask of the children whose box the ray
    /// overlaps within `[tmin, tmax]`.
    #[inline(always)]
    fn hit_children(&self, node: &Node, tmax: f32) -> (Vec4, u32) {
        let tx = (node.x - self.ox) * self.ix;
        let ty = (node.y - self.oy) * self.iy;
        let tz = (node.z - self.oz) * self.iz;
        // Swapping halves pairs each child's min-plane t with its max-plane t, so min/max
        // sorts them whatever the ray's direction signs.
        let (sx, sy, sz) = (tx.zwxy(), ty.zwxy(), tz.zwxy());
        let near = tx
            .min(sx)
            .max(ty.min(sy))
            .max(tz.min(sz))
            .max(Vec4::splat(self.tmin));
        let far = tx
            .max(sx)
            .min(ty.max(sy))
            .min(tz.max(sz))
            .min(Vec4::splat(tmax * FAR_SCALE));
        (near, near.cmple(far).bitmask() & 3)
    }
}

/// Deepest tree whose traversal stack lives on the machine stack; deeper (pathological)
/// trees use a heap stack.
const INLINE_DEPTH: usize = 64;

/// Closest hit: returns the lane index (`pack * 4 + lane`, see `FlatBvh::original`) and the hit.
pub(crate) fn closest(bvh: &FlatBvh, ray: &Ray) -> Option<(usize, TriangleHit)> {
    if bvh.nodes.is_empty() {
        return None;
    }
    if bvh.depth <= INLINE_DEPTH {
        closest_with(bvh, ray, &mut [(0, 0.0); INLINE_DEPTH])
    } else {
        closest_with(bvh, ray, &mut vec![(0, 0.0); bvh.depth])
    }
}

fn closest_with(
    bvh: &FlatBvh,
    ray: &Ray,
    stack: &mut [(u32, f32)],
) -> Option<(usize, TriangleHit)> {
    let slab = SlabRay::new(ray);
    let mut tmax = ray.tmax;
    let mut best = None;
    let mut sp = 0usize;
    let mut index = 0usize;
    loop {
        let node = &bvh.nodes[index];
        let (near, mask) = slab.hit_children(node, tmax);
        let mut inner = [false; 2];
        for (side, is_inner) in inner.iter_mut().enumerate() {
            if mask & (1 << side) == 0 {
                continue;
            }
            let count = node.count[side] as usize;
            if count == 0 {
                *is_inner = true;
                continue;
            }
            let first = node.child[side] as usize;
            for (k, pack) in bvh.packs[first..first + count].iter().enumerate() {
                let (mask, t, u, v) = pack.intersect(&slab.pack, tmax);
                if mask != 0 {
                    let nearest = t.min_element();
                    let lane = t.cmpeq(Vec4::splat(nearest)).bitmask().trailing_zeros() as usize;
                    tmax = nearest;
                    let hit = TriangleHit {
                        t: nearest,
                        u: u[lane],
                        v: v[lane],
                    };
                    best = Some(((first + k) * 4 + lane, hit));
                }
            }
        }
        index = match inner {
            [true, true] => {
                let (l, r) = (near.x, near.y);
                let (first, second, t_second) = if l <= r { (0, 1, r) } else { (1, 0, l) };
                stack[sp] = (node.child[second], t_second);
                sp += 1;
                node.child[first] as usize
            }
            [true, false] => node.child[0] as usize,
            [false, true] => node.child[1] as usize,
            [false, false] => loop {
                if sp == 0 {
                    return best;
                }
                sp -= 1;
                let (next, t_near) = stack[sp];
                // Skip subtrees entered beyond a hit found after they were pushed.
                if t_near <= tmax * FAR_SCALE {
                    break next as usize;
                }
            },
        };
    }
}

/// True when any triangle is hit with `t` in `[tmin, tmax)`; stops at the first one found.
pub(crate) fn occluded(bvh: &FlatBvh, ray: &Ray) -> bool {
    if bvh.nodes.is_empty() {
        return false;
    }
    if bvh.depth <= INLINE_DEPTH {
        occluded_with(bvh, ray, &mut [0; INLINE_DEPTH])
    } else {
        occluded_with(bvh, ray, &mut vec![0; bvh.depth])
    }
}

fn occluded_with(bvh: &FlatBvh, ray: &Ray, stack: &mut [u32]) -> bool {
    let slab = SlabRay::new(ray);
    let mut sp = 0usize;
    let mut index = 0usize;
    loop {
        let node = &bvh.nodes[index];
        let (_, mask) = slab.hit_children(node, ray.tmax);
        let mut inner = [false; 2];
        for (side, is_inner) in inner.iter_mut().enumerate() {
            if mask & (1 << side) == 0 {
                continue;
            }
            let count = node.count[side] as usize;
            if count == 0 {
                *is_inner = true;
                continue;
            }
            let first = node.child[side] as usize;
            let leaf = &bvh.packs[first..first + count];
            if leaf
                .iter()
                .any(|pack| pack.intersect(&slab.pack, ray.tmax).0 != 0)
            {
                return true;
            }
        }
        index = match inner {
            [true, true] => {
                // Fixed order: sorting by entry distance measured 5-25% slower for shadow
                // and AO rays (any blocker ends the search, the nearest is not needed).
                stack[sp] = node.child[1];
                sp += 1;
                node.child[0] as usize
            }
            [true, false] => node.child[0] as usize,
            [false, true] => node.child[1] as usize,
            [false, false] => {
                if sp == 0 {
                    return false;
                }
                sp -= 1;
                stack[sp] as usize
            }
        };
    }
}
