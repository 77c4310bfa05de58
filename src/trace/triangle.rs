//! Precomputed triangle data for the intersection test, stored in BVH leaf order.

use glam::{Vec3, Vec3A};

/// A triangle prepared for ray tests: base vertex, two edges and the (unnormalised) geometric
/// normal `e2 x e1`, so a test costs one cross product and no index lookups. 64 bytes, one cache
/// line when the array is 64-byte aligned in practice (Vec3A is 16-byte aligned).
#[derive(Clone, Copy, Debug)]
pub(crate) struct PreparedTriangle {
    v0: Vec3A,
    e1: Vec3A,
    e2: Vec3A,
    ng: Vec3A,
}

/// Result of a successful triangle test.
#[derive(Clone, Copy, Debug)]
pub(crate) struct TriangleHit {
    pub t: f32,
    pub u: f32,
    pub v: f32,
}

impl PreparedTriangle {
    /// Prepares a triangle, or returns `None` when it cannot be hit meaningfully (a NaN or
    /// infinite coordinate, or zero area): such triangles would poison the BVH bounds.
    pub fn new(p0: Vec3, p1: Vec3, p2: Vec3) -> Option<Self> {
        let (v0, v1, v2) = (Vec3A::from(p0), Vec3A::from(p1), Vec3A::from(p2));
        let e1 = v1 - v0;
        let e2 = v2 - v0;
        let ng = e2.cross(e1);
        let finite = v0.is_finite() && v1.is_finite() && v2.is_finite() && ng.is_finite();
        (finite && ng.length_squared() > 0.0).then_some(Self { v0, e1, e2, ng })
    }

    /// The three vertices, for bounds.
    pub fn vertices(&self) -> [Vec3A; 3] {
        [self.v0, self.v0 + self.e1, self.v0 + self.e2]
    }

    /// Moller-Trumbore in the form of Ingo Wald / madmann91 (normal precomputed). Not
    /// watertight: callers offset secondary origins (see `offset_origin`). Hits with `t` in
    /// `[tmin, tmax)` count; both faces are hit.
    #[inline(always)]
    pub fn intersect(
        &self,
        origin: Vec3A,
        dir: Vec3A,
        tmin: f32,
        tmax: f32,
    ) -> Option<TriangleHit> {
        let c = self.v0 - origin;
        let r = dir.cross(c);
        let det = self.ng.dot(dir);
        let inv_det = 1.0 / det;
        let u = r.dot(self.e2) * inv_det;
        let v = -r.dot(self.e1) * inv_det;
        let t = self.ng.dot(c) * inv_det;
        // Written so that NaN (det == 0, parallel ray) fails every comparison.
        let inside = u >= 0.0 && v >= 0.0 && u + v <= 1.0;
        (inside && t >= tmin && t < tmax).then_some(TriangleHit { t, u, v })
    }
}
