//! The public acceleration structure: build from plain geometry, answer ray queries.

#[cfg(feature = "compare")]
use std::time::Duration;

use glam::Vec3;
#[cfg(feature = "compare")]
use obvhs::bvh2::builder::build_bvh2_from_tris;
#[cfg(feature = "compare")]
use obvhs::triangle::Triangle;
#[cfg(feature = "compare")]
use obvhs::BvhBuildParams;
use rayon::prelude::*;

use super::build::build;
use super::bvh::FlatBvh;
#[cfg(feature = "compare")]
use super::collapse::collapse;
use super::isa::{self, Isa};
#[cfg(feature = "compare")]
use super::triangle::PreparedTriangle;
use super::triangle::TriangleHit;
use super::{Hit, Ray};

/// How the tree is built, cheapest obvhs build first. `Binned` is ours; the others are obvhs
/// presets (a binary tree collapsed into BVH8 nodes): slower ones build better binary trees,
/// and `Slow` and `VerySlow` also split large triangles (one triangle may then sit in several
/// leaves).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum BuildPreset {
    /// The default: binned SAH straight into BVH8 nodes, in parallel. Against `Medium`
    /// (the previous default) it builds 1.5-2x faster and its trees trace 6-11 % more rays
    /// per second (`cargo bench --bench trace --features compare`, `scripts/trace-ab.sh`).
    #[default]
    Binned,
    #[cfg(feature = "compare")]
    Fastest,
    #[cfg(feature = "compare")]
    VeryFast,
    #[cfg(feature = "compare")]
    Fast,
    #[cfg(feature = "compare")]
    Medium,
    #[cfg(feature = "compare")]
    Slow,
    #[cfg(feature = "compare")]
    VerySlow,
}

#[cfg(feature = "compare")]
impl BuildPreset {
    /// All presets, ours first, then obvhs's cheapest build first.
    pub const ALL: [BuildPreset; 7] = [
        BuildPreset::Binned,
        BuildPreset::Fastest,
        BuildPreset::VeryFast,
        BuildPreset::Fast,
        BuildPreset::Medium,
        BuildPreset::Slow,
        BuildPreset::VerySlow,
    ];

    /// obvhs's parameters; `None` for our own builder.
    fn params(self) -> Option<BvhBuildParams> {
        Some(match self {
            BuildPreset::Binned => return None,
            BuildPreset::Fastest => BvhBuildParams::fastest_build(),
            BuildPreset::VeryFast => BvhBuildParams::very_fast_build(),
            BuildPreset::Fast => BvhBuildParams::fast_build(),
            BuildPreset::Medium => BvhBuildParams::medium_build(),
            BuildPreset::Slow => BvhBuildParams::slow_build(),
            BuildPreset::VerySlow => BvhBuildParams::very_slow_build(),
        })
    }
}

/// A ray-query acceleration structure over one triangle soup. Plain data: share it across
/// threads by `&`; every query keeps its traversal state on its own stack.
#[derive(Clone, Debug)]
pub struct Accel {
    pub(super) bvh: FlatBvh,
    pub(super) bounds: Option<(Vec3, Vec3)>,
    pub(super) skipped: usize,
    /// The triangles built from, so a refit can check it is given the same ones.
    pub(super) triangles: Vec<[u32; 3]>,
    pub(super) isa: Isa,
}

impl Accel {
    /// Builds with the default [`BuildPreset`].
    ///
    /// Triangles with an out-of-range index, a non-finite coordinate or zero area are
    /// skipped (never hit); [`Hit::triangle`] always indexes the original `triangles`.
    pub fn build(positions: &[Vec3], triangles: &[[u32; 3]]) -> Accel {
        Self::build_with(positions, triangles, BuildPreset::default())
    }

    /// Builds with an explicit preset (see [`Accel::build`] for skipped triangles).
    pub fn build_with(positions: &[Vec3], triangles: &[[u32; 3]], preset: BuildPreset) -> Accel {
        #[cfg(feature = "compare")]
        let built = match preset.params() {
            None => build(positions, triangles),
            Some(params) => build_obvhs(positions, triangles, params),
        };
        // Without the comparison builders every preset is ours.
        #[cfg(not(feature = "compare"))]
        let built = match preset {
            BuildPreset::Binned => build(positions, triangles),
        };
        // A tree too large to address (over half a billion triangles) is reported as skipped.
        let (bvh, valid) = built.unwrap_or_default();
        // Exact min and max: the same bounds however the work is split.
        let bounds = bvh
            .original
            .par_iter()
            .filter(|&&index| index != u32::MAX)
            .map(|&index| {
                let [a, b, c] = triangles[index as usize].map(|i| positions[i as usize]);
                (a.min(b).min(c), a.max(b).max(c))
            })
            .reduce_with(|(a, b), (c, d)| (a.min(c), b.max(d)));
        let skipped = triangles.len() - valid;
        Accel {
            bvh,
            bounds,
            skipped,
            triangles: triangles.par_iter().copied().collect(),
            isa: Isa::detect(),
        }
    }

    /// The closest hit with `t` in `[ray.tmin, ray.tmax)`, or `None`.
    pub fn closest(&self, ray: &Ray) -> Option<Hit> {
        isa::closest(self.isa, &self.bvh, ray).map(|found| self.hit(found))
    }

    fn hit(&self, (slot, hit): (usize, TriangleHit)) -> Hit {
        Hit {
            t: hit.t,
            triangle: self.bvh.original[slot],
            u: hit.u,
            v: hit.v,
        }
    }

    /// Whether anything is hit with `t` in `[ray.tmin, ray.tmax)`. Stops at the first hit
    /// found (not necessarily the closest): use for shadow and ambient-occlusion rays.
    pub fn occluded(&self, ray: &Ray) -> bool {
        isa::occluded(self.isa, &self.bvh, ray)
    }

    #[cfg(feature = "compare")]
    /// [`Accel::closest`] of each of `N` rays (1 to 16), traced together. Not faster than
    /// one ray at a time, even for coherent rays (see the `packet` module), so the renderer
    /// traces single rays.
    pub fn closest_packet<const N: usize>(&self, rays: &[Ray; N]) -> [Option<Hit>; N] {
        isa::closest_packet(self.isa, &self.bvh, rays).map(|found| found.map(|f| self.hit(f)))
    }

    #[cfg(feature = "compare")]
    /// [`Accel::occluded`] of each of `N` rays (1 to 16), traced together (see
    /// [`Accel::closest_packet`]).
    pub fn occluded_packet<const N: usize>(&self, rays: &[Ray; N]) -> [bool; N] {
        isa::occluded_packet(self.isa, &self.bvh, rays)
    }

    /// The instruction set queries run on (the best the CPU has, unless set).
    pub fn isa(&self) -> Isa {
        self.isa
    }

    /// Runs queries on `isa` when this CPU supports it (see [`Isa::available`]); returns
    /// whether it does.
    pub fn set_isa(&mut self, isa: Isa) -> bool {
        let ok = Isa::available().contains(&isa);
        if ok {
            self.isa = isa;
        }
        ok
    }

    /// Axis-aligned bounds `(min, max)` of the triangles that can be hit; `None` if none.
    pub fn bounds(&self) -> Option<(Vec3, Vec3)> {
        self.bounds
    }

    /// How many input triangles were skipped as degenerate or out of range.
    pub fn skipped_triangles(&self) -> usize {
        self.skipped
    }

    /// Triangle copies in leaves (more than the valid triangles when a split preset split).
    #[cfg(all(test, feature = "compare"))]
    pub(crate) fn leaf_references(&self) -> usize {
        self.bvh.original.iter().filter(|&&i| i != u32::MAX).count()
    }

    /// Heap bytes used by traversal data (nodes, leaf-ordered triangles, index map).
    pub fn memory_bytes(&self) -> usize {
        self.bvh.bytes()
    }
}

#[cfg(feature = "compare")]
/// An obvhs binary tree collapsed into ours, with how many triangles it holds; `None` when too
/// large to address.
fn build_obvhs(
    positions: &[Vec3],
    triangles: &[[u32; 3]],
    params: BvhBuildParams,
) -> Option<(FlatBvh, usize)> {
    let (prepared, original): (Vec<PreparedTriangle>, Vec<u32>) = triangles
        .par_iter()
        .enumerate()
        .filter_map(|(index, &tri)| Some((PreparedTriangle::of(positions, tri)?, index as u32)))
        .unzip();
    if prepared.is_empty() {
        return Some((FlatBvh::default(), 0));
    }
    let tris: Vec<Triangle> = prepared
        .iter()
        .map(|p| {
            let [v0, v1, v2] = p.vertices();
            Triangle { v0, v1, v2 }
        })
        .collect();
    let tree = build_bvh2_from_tris(&tris, params, &mut Duration::default());
    Some((collapse(&tree, &prepared, &original)?, prepared.len()))
}
