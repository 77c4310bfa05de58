//! Refitting: the same tree over moved vertices. Every leaf keeps its triangles and the boxes
//! are recomputed bottom-up, linear in the triangles where a build sorts them. The tree gets
//! worse as the vertices move away from where it was built; [`Accel::cost`] measures by how
//! much, so a caller can rebuild instead.

use glam::{Vec3, Vec3A};

use super::aabb::Aabb;
use super::bvh::{FlatBvh, Node};
use super::triangle::{PreparedTriangle, TrianglePack};
use super::Accel;

/// The full surface area, summed in f64 so tiny boxes against the root keep their digits.
fn area(b: Aabb) -> f64 {
    let d = (b.hi - b.lo).max(Vec3A::ZERO);
    2.0 * (d.x as f64 * d.y as f64 + d.y as f64 * d.z as f64 + d.z as f64 * d.x as f64)
}

impl Accel {
    /// This tree over `positions`: the same leaves with their triangles moved and every box
    /// recomputed. `None` when `triangles` are not the ones the tree was built from, or a
    /// triangle became hittable or unhittable (degenerate, non-finite), which changes what
    /// the leaves must hold: build anew then. Hits are exact for the new positions.
    pub fn refit(&self, positions: &[Vec3], triangles: &[[u32; 3]]) -> Option<Accel> {
        if triangles != self.triangles.as_slice() {
            return None;
        }
        let prepared = prepare_same(&self.bvh, positions, triangles)?;
        let packs: Vec<TrianglePack> = self
            .bvh
            .original
            .chunks(4)
            .map(|lanes| TrianglePack::new([0, 1, 2, 3].map(|l| lane(&prepared, lanes[l]))))
            .collect();
        let bounds = prepared
            .iter()
            .flatten()
            .map(PreparedTriangle::bounds)
            .reduce(Aabb::union)
            .map(|b| (Vec3::from(b.lo), Vec3::from(b.hi)));
        let nodes = refit_nodes(&self.bvh, &prepared);
        Some(Accel {
            bvh: FlatBvh {
                nodes,
                packs,
                original: self.bvh.original.clone(),
                depth: self.bvh.depth,
                root: Aabb::EMPTY,
            }
            .with_root(),
            bounds,
            skipped: self.skipped,
            triangles: self.triangles.clone(),
            isa: self.isa,
        })
    }

    /// The tree's surface-area cost: the expected node visits plus triangle-pack tests of a
    /// ray crossing the root box (each box is entered with probability area / root area).
    /// A fresh build of similar geometry costs about the same; a refit that moved vertices
    /// far costs more.
    pub fn cost(&self) -> f64 {
        let nodes = &self.bvh.nodes;
        let Some(root) = nodes.first() else {
            return 0.0;
        };
        let node_box = |n: &Node| {
            n.children()
                .map(|(_, b, _)| b)
                .fold(Aabb::EMPTY, Aabb::union)
        };
        let root_area = area(node_box(root));
        let ratio = |b: Aabb| {
            if root_area > 0.0 {
                area(b) / root_area
            } else {
                1.0
            }
        };
        nodes
            .iter()
            .map(|n| {
                let leaves: f64 = n
                    .children()
                    .filter(|(_, _, c)| c.is_leaf())
                    .map(|(_, b, c)| ratio(b) * c.packs().len() as f64)
                    .sum();
                ratio(node_box(n)) + leaves
            })
            .sum()
    }

    /// The triangles the tree was built from.
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }
}

/// Every triangle prepared over `positions`, or `None` when one that the tree holds can no
/// longer be hit or one it skipped now can.
fn prepare_same(
    bvh: &FlatBvh,
    positions: &[Vec3],
    triangles: &[[u32; 3]],
) -> Option<Vec<Option<PreparedTriangle>>> {
    let mut held = vec![false; triangles.len()];
    for &o in bvh.original.iter().filter(|&&o| o != u32::MAX) {
        held[o as usize] = true;
    }
    let prepared: Vec<Option<PreparedTriangle>> = triangles
        .iter()
        .map(|&t| PreparedTriangle::of(positions, t))
        .collect();
    let same = prepared.iter().zip(&held).all(|(p, &h)| p.is_some() == h);
    same.then_some(prepared)
}

fn lane(prepared: &[Option<PreparedTriangle>], original: u32) -> Option<&PreparedTriangle> {
    prepared.get(original as usize).and_then(Option::as_ref)
}

/// The nodes with their boxes recomputed: inner children always sit after their parent
/// (see `collapse`), so one pass from the back sees every child before its parent.
fn refit_nodes(bvh: &FlatBvh, prepared: &[Option<PreparedTriangle>]) -> Vec<Node> {
    let mut nodes = bvh.nodes.clone();
    let mut boxes = vec![Aabb::EMPTY; nodes.len()];
    for i in (0..nodes.len()).rev() {
        let mut node = nodes[i];
        let mut whole = Aabb::EMPTY;
        for (k, _, child) in nodes[i].children() {
            let b = if child.is_leaf() {
                let lanes = &bvh.original[child.packs().start * 4..child.packs().end * 4];
                lanes
                    .iter()
                    .filter_map(|&o| lane(prepared, o))
                    .map(PreparedTriangle::bounds)
                    .fold(Aabb::EMPTY, Aabb::union)
            } else {
                boxes[child.node()]
            };
            node.set(k, b, child);
            whole = whole.union(b);
        }
        nodes[i] = node;
        boxes[i] = whole;
    }
    nodes
}
