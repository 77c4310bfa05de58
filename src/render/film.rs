//! Sample placement and the image being accumulated.
//!
//! Filter importance sampling: instead of splatting each sample into its neighbours with
//! filter weights, sample offsets are drawn *from* a tent filter of radius 1 pixel (a 2-pixel
//! footprint) and every sample counts with weight 1 in its own pixel. Pixels never share
//! samples, so tiles are independent and the result does not depend on tile order.

use glam::Vec2;
use rayon::prelude::*;

use crate::trace::{hash_rand, hash_rand_pixels, vectorised, Strata, LANES};
use crate::types::Type;

use super::window::Window;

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

/// [`film_offset`] of every sample of every pixel of `tile` (row-major pixels, each pixel's
/// samples in order), into `out`; `width` is the frame's, whose pixel indices key the
/// samples. One lane per (pixel, sample), so a tile at 1 spp fills whole vectors instead of
/// one lane in [`LANES`], and each sample's stratum cell is found once per tile rather than
/// once per pixel (a division per lane). The same bits as [`film_offset`].
pub(crate) fn tile_offsets(
    tile: Window,
    width: u32,
    spp: u32,
    strata: Strata,
    seed: u32,
    out: &mut Vec<Vec2>,
) {
    out.clear();
    let cells: Vec<(f32, f32)> = (0..spp).map(|s| strata.cell(s)).collect();
    let total = tile.area() as usize * spp as usize;
    out.reserve(total);
    vectorised(
        #[inline(always)]
        || {
            let (mut i, mut j, mut s) = (0u32, 0u32, 0u32);
            let mut pixel = [0u32; LANES];
            let mut sample = [0u32; LANES];
            let mut cell = [(0.0f32, 0.0f32); LANES];
            let mut left = total;
            while left > 0 {
                let n = LANES.min(left);
                for lane in 0..n {
                    pixel[lane] = (tile.y + j) * width + tile.x + i;
                    sample[lane] = s;
                    cell[lane] = cells[s as usize];
                    s += 1;
                    if s == spp {
                        s = 0;
                        i += 1;
                        if i == tile.width {
                            (i, j) = (0, j + 1);
                        }
                    }
                }
                let jitter_x = hash_rand_pixels(&pixel, &sample, 0, seed);
                let jitter_y = hash_rand_pixels(&pixel, &sample, 1, seed);
                let (mut x, mut y) = strata.in_cells(&cell, &jitter_x, &jitter_y);
                for k in 0..LANES {
                    (x[k], y[k]) = (tent(x[k]), tent(y[k]));
                }
                out.extend((0..n).map(|k| Vec2::new(x[k], y[k])));
                left -= n;
            }
        },
    );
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
            .par_iter()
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
    fn a_tiles_offsets_are_each_samples_own() {
        let mut out = Vec::new();
        for spp in [1, 4, 9] {
            let strata = Strata::new(spp);
            // A tile with a ragged lane count, off the frame's corner.
            let tile = Window {
                x: 5,
                y: 3,
                width: 3,
                height: 5,
            };
            tile_offsets(tile, 40, spp, strata, 11, &mut out);
            let mut alone = Vec::new();
            for y in tile.y..tile.y + tile.height {
                for x in tile.x..tile.x + tile.width {
                    alone.extend((0..spp).map(|s| film_offset(y * 40 + x, s, strata, 11)));
                }
            }
            let bits = |v: &[Vec2]| {
                v.iter()
                    .map(|o| (o.x.to_bits(), o.y.to_bits()))
                    .collect::<Vec<_>>()
            };
            assert_eq!(bits(&out), bits(&alone), "spp {spp}");
        }
    }
}
