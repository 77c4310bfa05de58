//! Sample placement and the image being accumulated.
//!
//! Filter importance sampling: instead of splatting each sample into its neighbours with
//! filter weights, sample offsets are drawn *from* a tent filter of radius 1 pixel (a 2-pixel
//! footprint) and every sample counts with weight 1 in its own pixel. Pixels never share
//! samples, so tiles are independent and the result does not depend on tile order.

use glam::Vec2;

use crate::trace::sampling::{hash_rand, Strata};
use crate::types::Type;

/// Inverse CDF of the tent filter on `[-1, 1]`: `sqrt(2u) - 1` below the middle,
/// `1 - sqrt(2 - 2u)` above. The half is a coin flip per sample, so the branch is written as
/// selects; `1 - s` is `-(s - 1)` exactly (only the sign of a zero differs).
#[inline]
fn tent(u: f32) -> f32 {
    let low = u < 0.5;
    let r = (if low { 2.0 * u } else { 2.0 - 2.0 * u }).sqrt() - 1.0;
    if low {
        r
    } else {
        -r
    }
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
}
