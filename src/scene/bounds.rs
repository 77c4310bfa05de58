//! Axis-aligned bounds: what framing cameras and the default lights are sized from.

use glam::Vec3;

/// An axis-aligned box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// Minimum corner (`+inf` when empty).
    pub min: Vec3,
    /// Maximum corner (`-inf` when empty).
    pub max: Vec3,
}

impl Bounds {
    /// The empty box (contains nothing; `grow` makes it non-empty).
    pub const EMPTY: Bounds = Bounds {
        min: Vec3::INFINITY,
        max: Vec3::NEG_INFINITY,
    };

    /// Extends the box to contain `p`.
    pub fn grow(&mut self, p: Vec3) {
        self.min = self.min.min(p);
        self.max = self.max.max(p);
    }

    /// True when the box contains no point.
    pub fn is_empty(&self) -> bool {
        !(self.min.x <= self.max.x && self.min.y <= self.max.y && self.min.z <= self.max.z)
    }

    /// Centre and radius of the bounding sphere through the box corners. The empty box gives
    /// the unit sphere at the origin, and a single point gets radius 1, so that framing and
    /// default lights always have something to work with.
    pub fn sphere(&self) -> (Vec3, f32) {
        if self.is_empty() {
            return (Vec3::ZERO, 1.0);
        }
        let center = 0.5 * (self.min + self.max);
        let radius = 0.5 * (self.max - self.min).length();
        (center, if radius > 0.0 { radius } else { 1.0 })
    }
}
