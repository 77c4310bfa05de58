//! The ambient-occlusion directions of one pixel, made for all its camera samples at once.
//!
//! A direction's random numbers, stratum and hemisphere lift depend only on the pixel, the
//! sample and the sample count, not on the surface; only the final turn into the hit's
//! frame does. Made one sample at a time, each direction is a long chain of dependent
//! arithmetic (four nested hashes, a division, a polynomial, a square root) that stalls the
//! shading around it; made for the whole pixel in one loop, the chains of different samples
//! overlap.

use glam::Vec3;

use crate::trace::{lift_lanes, LaneDraws, Strata, LANES};

/// Rays a camera sample traces for a service asking for `total` samples per pixel: the
/// pixel's `spp` samples share the strata, so `ao(samples: 8)` at 4 spp traces 2 rays per
/// camera sample and 8 per pixel. Returns the first stratum and the count.
pub(crate) fn share(sample: u32, spp: u32, total: u32) -> (u32, u32) {
    let k = total.div_ceil(spp).max(1);
    ((sample * k) % total.max(1), k)
}

/// Where a cache draws its random numbers: the render's seed and spp, and the first of the
/// dimensions AO uses at the cache's depth (ray `j` uses this plus `2j` and `2j + 1`).
#[derive(Clone, Copy)]
pub(crate) struct Draw {
    pub seed: u32,
    pub spp: u32,
    pub dimension: u32,
}

/// The unturned AO directions (around +Z, see [`lift`]) of every camera sample of one pixel
/// for one sample count. A cache belongs to one render and one depth, which fix its
/// [`Draw`].
#[derive(Default)]
pub(crate) struct PixelAo {
    key: Option<(u32, u32)>,
    per_sample: usize,
    dirs: Vec<Vec3>,
}

impl PixelAo {
    /// The directions of camera sample `sample` of `pixel` for `ao(samples)`, made for the
    /// whole pixel unless already known.
    pub(crate) fn get(&mut self, pixel: u32, sample: u32, samples: u32, draw: Draw) -> &[Vec3] {
        let key = Some((pixel, samples));
        if self.key != key {
            self.fill(pixel, samples, draw);
            self.key = key;
        }
        let k = self.per_sample;
        &self.dirs[sample as usize * k..][..k]
    }

    fn fill(&mut self, pixel: u32, samples: u32, draw: Draw) {
        let strata = Strata::new(samples);
        let k = share(0, draw.spp, samples).1;
        let total = draw.spp * k;
        self.per_sample = k as usize;
        self.dirs.clear();
        for base in (0..total).step_by(LANES) {
            let mut lanes = LaneDraws {
                stratum: [0; LANES],
                sample: [0; LANES],
                dimension: [0; LANES],
            };
            for (lane, i) in (base..total).take(LANES).enumerate() {
                let (s, j) = (i / k, i % k);
                lanes.stratum[lane] = share(s, draw.spp, samples).0 + j;
                lanes.sample[lane] = s;
                lanes.dimension[lane] = draw.dimension.wrapping_add(2 * j);
            }
            let dirs = lift_lanes(pixel, draw.seed, strata, &lanes);
            self.dirs
                .extend(&dirs[..LANES.min((total - base) as usize)]);
        }
    }
}

#[cfg(test)]
mod tests {
    use glam::Vec2;

    use super::*;
    use crate::trace::{hash_rand, lift};

    #[test]
    fn a_pixels_samples_share_the_strata() {
        // 8 rays per pixel at 4 spp: 2 per sample, strata 0-1, 2-3, 4-5, 6-7.
        let of = |total| (0..4).map(|s| share(s, 4, total)).collect::<Vec<_>>();
        assert_eq!(of(8), [(0, 2), (2, 2), (4, 2), (6, 2)]);
        // Fewer rays than samples: one each, round the strata.
        assert_eq!(of(3), [(0, 1), (1, 1), (2, 1), (0, 1)]);
        assert_eq!(share(0, 4, 0), (0, 1));
    }

    #[test]
    fn each_sample_gets_the_directions_it_would_make_alone() {
        let draw = Draw {
            seed: 9,
            spp: 4,
            dimension: 2 << 16,
        };
        let mut cache = PixelAo::default();
        for samples in [1, 3, 8, 17] {
            let strata = Strata::new(samples);
            for s in [3, 0, 2] {
                let (first, k) = share(s, 4, samples);
                let d = |j| draw.dimension + 2 * j;
                let alone: Vec<Vec3> = (0..k)
                    .map(|j| {
                        let u = Vec2::new(hash_rand(77, s, d(j), 9), hash_rand(77, s, d(j) + 1, 9));
                        lift(strata.point(first + j, u))
                    })
                    .collect();
                assert_eq!(cache.get(77, s, samples, draw), alone.as_slice());
            }
        }
        let first = cache.get(77, 0, 17, draw).to_vec();
        assert_ne!(cache.get(78, 0, 17, draw), first.as_slice());
    }
}
