//! Refitting: new vertex positions, same triangles, same tree. Packs are re-prepared from
//! the moved triangles and every box is recomputed bottom-up (children always sit after
//! their parent in `nodes`, so one reverse pass sees children first). The tree's shape was
//! chosen for the old positions, so queries may slow down as a mesh deforms a lot, but never
//! answer differently from a brute-force test of the moved triangles.

use glam::{Vec3, Vec3A};

use super::bvh::{leaf_packs, FlatBvh, LEAF, WIDTH};
use super::triangle::{PreparedTriangle, TrianglePack};

/// Why a tree cannot be refitted to new geometry (the caller rebuilds instead).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum RefitError {
    /// The triangle list has another length than at build time.
    TriangleCount,
    /// A triangle that was skipped at build time (degenerate, out of range, not finite) is
    /// valid now: it has no place in the tree.
    NewTriangle,
}

/// Refits `bvh` to `positions`; `triangles` must be the list it was built from (same
/// length, same vertex indices). Returns the new bounds and how many triangles are valid;
/// on error `bvh` is left unchanged.
pub(crate) fn refit(
    bvh: &mut FlatBvh,
    built_from: usize,
    positions: &[Vec3],
    triangles: &[[u32; 3]],
) -> Result<(Option<(Vec3, Vec3)>, usize), RefitError> {
    if triangles.len() != built_from {
        return Err(RefitError::TriangleCount);
    }
    let prepared: Vec<Option<PreparedTriangle>> = triangles
        .iter()
        .map(|tri| {
            let vertex = |i: u32| positions.get(i as usize).copied();
            let (p0, p1, p2) = (vertex(tri[0])?, vertex(tri[1])?, vertex(tri[2])?);
            PreparedTriangle::new(p0, p1, p2)
        })
        .collect();
    let mut in_tree = vec![false; triangles.len()];
    for &o in bvh.original.iter().filter(|&&o| o != u32::MAX) {
        in_tree[o as usize] = true;
    }
    if prepared
        .iter()
        .zip(&in_tree)
        .any(|(p, &t)| p.is_some() && !t)
    {
        return Err(RefitError::NewTriangle);
    }
    for (k, pack) in bvh.packs.iter_mut().enumerate() {
        let lane = |l: usize| {
            let o = bvh.original[k * 4 + l];
            prepared.get(o as usize).and_then(|p| p.as_ref())
        };
        // A triangle that became degenerate keeps its lane as an unused one: never hit.
        *pack = TrianglePack::new([lane(0), lane(1), lane(2), lane(3)]);
    }
    refit_boxes(bvh, &prepared);
    Ok((bounds(&prepared), prepared.iter().flatten().count()))
}

/// Recomputes every child box, leaves from their triangles, inner children from the
/// (already refitted) boxes of the node they name.
fn refit_boxes(bvh: &mut FlatBvh, prepared: &[Option<PreparedTriangle>]) {
    for n in (0..bvh.nodes.len()).rev() {
        for slot in 0..WIDTH {
            let node = &bvh.nodes[n];
            if !node.is_used(slot) {
                continue;
            }
            let child = node.child[slot];
            let (lo, hi) = if child & LEAF != 0 {
                let (first, count) = leaf_packs(child);
                let lanes = &bvh.original[first * 4..(first + count) * 4];
                let verts = lanes
                    .iter()
                    .filter_map(|&o| prepared.get(o as usize).and_then(|p| p.as_ref()))
                    .flat_map(|p| p.vertices());
                union(verts)
            } else {
                let c = &bvh.nodes[child as usize];
                union((0..WIDTH).filter(|&s| c.is_used(s)).flat_map(|s| {
                    let (lo, hi) = c.child_box(s);
                    [lo, hi]
                }))
            };
            bvh.nodes[n].set(slot, lo, hi, child);
        }
    }
}

/// Bounds of points; an inverted (never entered) box when there are none.
fn union(points: impl Iterator<Item = Vec3A>) -> (Vec3A, Vec3A) {
    points.fold(
        (Vec3A::splat(f32::INFINITY), Vec3A::splat(f32::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(p), hi.max(p)),
    )
}

fn bounds(prepared: &[Option<PreparedTriangle>]) -> Option<(Vec3, Vec3)> {
    let (lo, hi) = union(prepared.iter().flatten().flat_map(|p| p.vertices()));
    (lo.x <= hi.x).then(|| (lo.into(), hi.into()))
}
