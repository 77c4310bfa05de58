//! Sample placement and the image being accumulated.
//!
//! Filter importance sampling: instead of splatting each sample into its neighbours with
//! filter weights, sample offsets are drawn *from* a tent filter of radius 1 pixel (a 2-pixel
//! footprint) and every sample counts with weight 1 in its own pixel. Pixels never share
//! samples, so tiles are independent and the result does not depend on tile order.

use glam::Vec2;

use crate::trace::{hash_rand, hash_rand_lanes, vectorised, Strata, LANES};
use crate::types::Type;

/// Inverse CDF of the tent filter on `[-1, 1]`: `sqrt(2u) - 1` below the middle,
/// `1 - sqrt(2 - 2u)` above. The half is a coin flip per sample, so it is chosen without a
/// branch (a loop of these is then vector code): the smaller of `2u` (exact) and `2 - 2u`
/// is the one for `u`'s half, and `1 - s` is `-(s - 1)` exactly (only the sign of a zero
/// differs).
#[inline(always)]
fn tent(u: f32) -> f32 {
    let r = (2.0 * u).min(2.0 - 2.0 * u).sqrt() - 1.0;
    r * if u < 0.5 { 1.0 } else { -1.0 }
}

/// Offset from the pixel centre (in pixels, each axis in `[-1, 1]`) of sample `sample` in
/// pixel `pixel`, stratified on `strata`, the grid of the render's spp (a perfect square),
/// which the caller makes once rather than once per sample.
pub fn film_offset(pixel: u32, sample: u32, strata: Strata, seed: u32) -> Vec2 {
    let jitter = Vec2::new(
        hash_rand(pixel, sample, 0, seed),
        hash_rand(pixel, sample, 1, seed),
    );
    let u = strata.point(sample, jitter);
    Vec2::new(tent(u.x), tent(u.y))
}

/// [`film_offset`] of every sample `0..spp` of `pixel`, into `out`: made [`LANES`] at a
/// time in vector code, the same bits.
pub(crate) fn pixel_offsets(pixel: u32, spp: u32, strata: Strata, seed: u32, out: &mut Vec<Vec2>) {
    out.clear();
    for base in (0..spp).step_by(LANES) {
        let sample: [u32; LANES] = std::array::from_fn(|i| base + i as u32);
        let offsets = vectorised(
            #[inline(always)]
            || {
                let jitter_x = hash_rand_lanes(pixel, &sample, &[0; LANES], seed);
                let jitter_y = hash_rand_lanes(pixel, &sample, &[1; LANES], seed);
                let (mut x, mut y) = strata.point_lanes(&sample, &jitter_x, &jitter_y);
                for i in 0..LANES {
                    (x[i], y[i]) = (tent(x[i]), tent(y[i]));
                }
                (x, y)
            },
        );
        let n = LANES.min((spp - base) as usize);
        out.extend((0..n).map(|i| Vec2::new(offsets.0[i], offsets.1[i])));
    }
}

/// One named image plane: RGBA-sized pixels (unused channels zero), row 0 at the top.
#[derive(Clone, Debug, PartialEq)]
pub struct Layer {
    pub name: String,
    /// The graph output type (or the AOV's), which decides the channel names.
    pub ty: Type,
    pub pixels: Vec<[f32; 4]>,
}

/// A rendered image: the beauty (linear, premultiplied RGBA; alpha = coverage) and further
/// layers (graph outputs premultiplied by coverage, then the requested AOVs).
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    pub width: u32,
    pub height: u32,
    /// The name of the beauty's graph output (e.g. `Ci`).
    pub beauty_name: String,
    pub beauty: Vec<[f32; 4]>,
    pub layers: Vec<Layer>,
}

impl Image {
    /// The beauty with straight (un-premultiplied) alpha, as PNG stores it.
    pub fn beauty_straight(&self) -> Vec<[f32; 4]> {
        self.beauty
            .iter()
            .map(|&[r, g, b, a]| {
                if a > 0.0 {
                    [r / a, g / a, b / a, a]
                } else {
                    [0.0, 0.0, 0.0, 0.0]
                }
            })
            .collect()
    }

    pub fn layer(&self, name: &str) -> Option<&Layer> {
        self.layers.iter().find(|l| l.name == name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tent_inverse_cdf_is_symmetric_and_bounded() {
        assert_eq!(tent(0.5), 0.0);
        assert!((tent(0.0) + 1.0).abs() < 1e-6);
        assert!((tent(0.125) + 0.5).abs() < 1e-6);
        assert!((tent(0.875) - 0.5).abs() < 1e-6);
    }

    #[test]
    fn offsets_stay_within_the_footprint() {
        for s in 0..16 {
            let o = film_offset(7, s, Strata::new(16), 3);
            assert!(o.x.abs() <= 1.0 && o.y.abs() <= 1.0);
            assert_eq!(o, film_offset(7, s, Strata::new(16), 3));
        }
    }

    #[test]
    fn a_pixels_offsets_made_together_are_each_samples_own() {
        let mut out = Vec::new();
        for spp in [1, 4, 9, 16, 25] {
            let strata = Strata::new(spp);
            for pixel in [0, 7, 1 << 20] {
                pixel_offsets(pixel, spp, strata, 3, &mut out);
                let alone: Vec<Vec2> = (0..spp).map(|s| film_offset(pixel, s, strata, 3)).collect();
                let bits = |v: &[Vec2]| {
                    v.iter()
                        .map(|o| (o.x.to_bits(), o.y.to_bits()))
                        .collect::<Vec<_>>()
                };
                assert_eq!(bits(&out), bits(&alone), "spp {spp}, pixel {pixel}");
            }
        }
    }
}
