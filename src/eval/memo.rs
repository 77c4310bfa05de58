//! Texture lookups shared by the camera samples of one pixel.
//!
//! A filtered lookup already averages the texture over the pixel's footprint, so the extra
//! camera samples of a pixel add nothing to it but cost: as MSAA shades once per pixel and
//! primitive, a lookup node asks the memo first and the pixel's later samples on the same
//! object reuse the first one's value. Edges, shadows, lines and everything else a graph
//! computes stay per sample. The memo belongs to one render's thread and is keyed by pixel,
//! object and node, so a value never outlives its pixel, and the samples' fixed order makes
//! the result the same at any thread count.

use std::cell::RefCell;

use glam::Vec4;

/// The lookups of the pixel being rendered (see the module doc).
#[derive(Default)]
pub struct PixelMemo(RefCell<Entries>);

#[derive(Default)]
struct Entries {
    pixel: Option<u32>,
    /// `(object, node, value)`: a pixel rarely holds more than a few dozen.
    values: Vec<(u32, usize, Vec4)>,
}

impl PixelMemo {
    /// The value node `node` (any number unique to it within the render, such as its
    /// kernel's address) computed earlier in `pixel` on `object`, else `compute`'s, kept.
    pub fn get_or(
        &self,
        pixel: u32,
        object: u32,
        node: usize,
        compute: impl FnOnce() -> Vec4,
    ) -> Vec4 {
        {
            let mut e = self.0.borrow_mut();
            if e.pixel != Some(pixel) {
                e.pixel = Some(pixel);
                e.values.clear();
            } else if let Some(&(_, _, v)) =
                e.values.iter().find(|&&(o, n, _)| o == object && n == node)
            {
                return v;
            }
        }
        // Not borrowed while computing: a lookup's inputs may run other memoised lookups.
        let v = compute();
        self.0.borrow_mut().values.push((object, node, v));
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_value_is_shared_within_a_pixel_and_object_only() {
        let memo = PixelMemo::default();
        let calls = std::cell::Cell::new(0);
        let at = |pixel, object, node, v: f32| {
            memo.get_or(pixel, object, node, || {
                calls.set(calls.get() + 1);
                Vec4::splat(v)
            })
        };
        assert_eq!(at(7, 1, 10, 0.25), Vec4::splat(0.25));
        // Same pixel, object and node: the first value, not recomputed.
        assert_eq!(at(7, 1, 10, 0.75), Vec4::splat(0.25));
        // Another node or object in the pixel computes its own.
        assert_eq!(at(7, 1, 11, 0.5), Vec4::splat(0.5));
        assert_eq!(at(7, 2, 10, 0.125), Vec4::splat(0.125));
        // The next pixel forgets the last one's values, even when it comes back.
        assert_eq!(at(8, 1, 10, 1.0), Vec4::splat(1.0));
        assert_eq!(at(7, 1, 10, 0.0), Vec4::ZERO);
        assert_eq!(calls.get(), 5);
    }
}
