//! The petal-edge map `T(u, v)` of the O'Keeffe shader's `Y2` term (seed 002): 1 on the
//! outline of each petal, falling to 0 inside, in the uv layout of [`super::flower`].
//!
//! The image holds `petals` strips side by side, one per petal of a whorl (`u` in
//! `[k/N, (k+1)/N]`), `v` up from the heart (bottom row, `v = 0`) to the rim (top row). In each
//! strip the distance from the flat petal's point ([`super::flower::flat_petal`]) to its outline
//! is measured in petal lengths: along the fan ray to the rim, or to the short straight sides
//! by the base, whichever is nearer. `T = 1 - smoothstep(0, band, distance)`, so the edge band
//! has one width all round the petal, as a painter's dark edge does, where the built-in
//! `smoothstep(1 - edgeWidth, 1, v)` is wide at the tip and thin at the sides. Values are
//! stored linear (grey): read them with `colorspace: linear`.

use super::Image;
use crate::budget::Limit;
use crate::scene::procedural::flower::flat_petal;
use glam::Vec2;
use image::Rgba;

/// What to draw.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EdgeMapSpec {
    /// Petals per whorl (strips across the image).
    pub petals: u32,
    /// Image height in pixels; each strip is half as wide.
    pub size: u32,
    /// Width of the edge band, in petal lengths.
    pub band: f32,
}

/// A spec the map cannot be drawn for.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EdgeMapError {
    #[error("--petals {0}: a whorl takes 3 to 32 petals")]
    Petals(u32),
    #[error("--size {0}: give 16 to 8192 pixels")]
    Size(u32),
    #[error("--band {0}: give a width in petal lengths in (0, 1]")]
    Band(f32),
    #[error(transparent)]
    Budget(#[from] crate::budget::OverBudget),
}

/// Distance of a segment from `p`.
fn segment_distance(p: Vec2, a: Vec2, b: Vec2) -> f32 {
    let ab = b - a;
    let t = ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
    (p - (a + ab * t)).length()
}

/// `T` at petal-local `(u, v)` in `[0, 1]²` for an edge band `band` petal lengths wide.
pub fn edge(u: f32, v: f32, band: f32) -> f32 {
    let p = flat_petal(u, v);
    let rim = (flat_petal(u, 1.0) - flat_petal(u, 0.0)).length() * (1.0 - v);
    let left = segment_distance(p, flat_petal(0.0, 0.0), flat_petal(0.0, 1.0));
    let right = segment_distance(p, flat_petal(1.0, 0.0), flat_petal(1.0, 1.0));
    let d = rim.min(left).min(right);
    let x = (d / band).clamp(0.0, 1.0);
    1.0 - x * x * (3.0 - 2.0 * x)
}

/// The map as an image (row 0 at the top is `v = 1`, the rim), grey, `T` in every channel.
pub fn edge_map(spec: &EdgeMapSpec) -> Result<Image, EdgeMapError> {
    if !(3..=32).contains(&spec.petals) {
        return Err(EdgeMapError::Petals(spec.petals));
    }
    if !(16..=8192).contains(&spec.size) {
        return Err(EdgeMapError::Size(spec.size));
    }
    if !(spec.band > 0.0 && spec.band <= 1.0) {
        return Err(EdgeMapError::Band(spec.band));
    }
    let strip = (spec.size / 2).max(1);
    let (w, h) = (strip * spec.petals, spec.size);
    let what = format!("gen edgemap: {} strips of {strip} x {h} px", spec.petals);
    crate::budget::check(Limit::FramePixels, u64::from(w) * u64::from(h), what)?;
    Ok(Image::from_fn(w, h, |x, y| {
        // Pixel centres; u local to the strip, v from the bottom.
        let u = ((x % strip) as f32 + 0.5) / strip as f32;
        let v = 1.0 - (y as f32 + 0.5) / h as f32;
        let t = edge(u, v, spec.band);
        Rgba([t, t, t, 1.0])
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rim_is_edge_and_the_middle_is_not() {
        // At the rim the distance is 0: T = 1. The mid-rib half way up is 0.5 petal lengths
        // from the tip and at least 0.27 from the sides: far outside a 0.1 band, T = 0.
        assert_eq!(edge(0.5, 1.0, 0.1), 1.0);
        assert_eq!(edge(0.3, 1.0, 0.1), 1.0);
        assert_eq!(edge(0.5, 0.5, 0.1), 0.0);
        // The sides (u = 0, 1) are outline too.
        assert_eq!(edge(0.0, 0.5, 0.1), 1.0);
        assert_eq!(edge(1.0, 0.3, 0.1), 1.0);
    }

    #[test]
    fn the_band_falls_off_as_a_smoothstep_of_distance() {
        // On the mid-rib the rim distance is (1 - v) petal lengths (the tip is at (0, 1)).
        // v = 0.95, band 0.1: d = 0.05, x = 0.5, T = 1 - 0.5 = 0.5.
        assert!((edge(0.5, 0.95, 0.1) - 0.5).abs() < 1e-5);
        // v = 0.975: d = 0.025, x = 0.25, smoothstep = 0.15625, T = 0.84375.
        assert!((edge(0.5, 0.975, 0.1) - 0.84375).abs() < 1e-5);
    }

    #[test]
    fn the_image_has_one_strip_per_petal_with_edges_at_the_top() {
        let img = edge_map(&EdgeMapSpec {
            petals: 4,
            size: 64,
            band: 0.1,
        })
        .unwrap();
        assert_eq!(img.dimensions(), (128, 64));
        // Strips repeat exactly.
        for y in 0..64 {
            for x in 0..32 {
                assert_eq!(img.get_pixel(x, y), img.get_pixel(x + 96, y));
            }
        }
        // Top row (v near 1) is edge all across; the centre of a strip mid-height is not.
        assert!(img.get_pixel(16, 0).0[0] > 0.9);
        assert_eq!(img.get_pixel(16, 32).0[0], 0.0);
        // The strip's sides are edge.
        assert!(img.get_pixel(0, 32).0[0] > 0.8);
    }

    #[test]
    fn bad_specs_are_refused() {
        let bad = |petals, size, band| edge_map(&EdgeMapSpec { petals, size, band }).is_err();
        assert!(bad(0, 64, 0.1));
        assert!(bad(4, 4, 0.1));
        assert!(bad(4, 64, 0.0));
        assert!(bad(4, 64, f32::NAN));
    }
}
