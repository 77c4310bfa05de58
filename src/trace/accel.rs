//! The public acceleration structure: build from plain geometry, answer ray queries.

use std::time::Duration;

use glam::Vec3;
use obvhs::bvh2::builder::build_bvh2_from_tris;
use obvhs::triangle::Triangle;
use obvhs::BvhBuildParams;

use super::bvh::FlatBvh;
use super::collapse::collapse;
use super::isa::{self, Isa};
use super::triangle::PreparedTriangle;
use super::{Hit, Ray};

/// obvhs build presets, cheapest build first. Slower presets build better trees; `Slow` and
/// `VerySlow` also split large triangles (one triangle may then sit in several leaves).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum BuildPreset {
    Fastest,
    VeryFast,
    Fast,
    /// The default: measured best build + trace time on 100k-200k triangle meshes
    /// (`cargo bench --bench trace`).
    #[default]
    Medium,
    Slow,
    VerySlow,
}

impl BuildPreset {
    /// All presets, cheapest build first.
    pub const ALL: [BuildPreset; 6] = [
        BuildPreset::Fastest,
        BuildPreset::VeryFast,
        BuildPreset::Fast,
        BuildPreset::Medium,
        BuildPreset::Slow,
        BuildPreset::VerySlow,
    ];

    fn params(self) -> BvhBuildParams {
        match self {
            BuildPreset::Fastest => BvhBuildParams::fastest_build(),
            BuildPreset::VeryFast => BvhBuildParams::very_fast_build(),
            BuildPreset::Fast => BvhBuildParams::fast_build(),
            BuildPreset::Medium => BvhBuildParams::medium_build(),
            BuildPreset::Slow => BvhBuildParams::slow_build(),
            BuildPreset::VerySlow => BvhBuildParams::very_slow_build(),
        }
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

    /// Builds with an explicit obvhs preset (see [`Accel::build`] for skipped triangles).
    pub fn build_with(positions: &[Vec3], triangles: &[[u32; 3]], preset: BuildPreset) -> Accel {
        let mut prepared = Vec::with_capacity(triangles.len());
        let mut original = Vec::with_capacity(triangles.len());
        let mut obvhs_tris = Vec::with_capacity(triangles.len());
        let mut bounds: Option<(Vec3, Vec3)> = None;
        for (index, tri) in triangles.iter().enumerate() {
            let vertex = |i: u32| positions.get(i as usize).copied();
            let (Some(p0), Some(p1), Some(p2)) = (vertex(tri[0]), vertex(tri[1]), vertex(tri[2]))
            else {
                continue;
            };
            let Some(prep) = PreparedTriangle::new(p0, p1, p2) else {
                continue;
            };
            let lo = p0.min(p1).min(p2);
            let hi = p0.max(p1).max(p2);
            bounds = Some(bounds.map_or((lo, hi), |(a, b)| (a.min(lo), b.max(hi))));
            let [v0, v1, v2] = prep.vertices();
            obvhs_tris.push(Triangle { v0, v1, v2 });
            prepared.push(prep);
            original.push(index as u32);
        }
        let tree = (!prepared.is_empty())
            .then(|| build_bvh2_from_tris(&obvhs_tris, preset.params(), &mut Duration::default()));
        let collapsed = tree.map_or(Some(FlatBvh::default()), |t| {
            collapse(&t, &prepared, &original)
        });
        // A tree too large to address (over half a billion triangles) is reported as skipped.
        let (bvh, skipped, bounds) = match collapsed {
            Some(bvh) => (bvh, triangles.len() - prepared.len(), bounds),
            None => (FlatBvh::default(), triangles.len(), None),
        };
        Accel {
            bvh,
            bounds,
            skipped,
            triangles: triangles.to_vec(),
            isa: Isa::detect(),
        }
    }

    /// The closest hit with `t` in `[ray.tmin, ray.tmax)`, or `None`.
    pub fn closest(&self, ray: &Ray) -> Option<Hit> {
        isa::closest(self.isa, &self.bvh, ray).map(|(slot, hit)| Hit {
            t: hit.t,
            triangle: self.bvh.original[slot],
            u: hit.u,
            v: hit.v,
        })
    }

    /// Whether anything is hit with `t` in `[ray.tmin, ray.tmax)`. Stops at the first hit
    /// found (not necessarily the closest): use for shadow and ambient-occlusion rays.
    pub fn occluded(&self, ray: &Ray) -> bool {
        isa::occluded(self.isa, &self.bvh, ray)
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
    #[cfg(test)]
    pub(crate) fn leaf_references(&self) -> usize {
        self.bvh.original.iter().filter(|&&i| i != u32::MAX).count()
    }

    /// Heap bytes used by traversal data (nodes, leaf-ordered triangles, index map).
    pub fn memory_bytes(&self) -> usize {
        self.bvh.bytes()
    }
}
