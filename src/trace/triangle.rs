//! Precomputed triangle data for the intersection test, stored in BVH leaf order as
//! 4-wide packs.

use glam::{Vec3, Vec3A, Vec4};

use super::aabb::Aabb;

/// A triangle prepared for ray tests: base vertex, two edges and the (unnormalised) geometric
/// normal `e2 x e1`, so a test costs one cross product and no index lookups.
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

    /// Triangle `tri` of a mesh, or `None` when an index is out of range or [`Self::new`]
    /// refuses it.
    pub fn of(positions: &[Vec3], tri: [u32; 3]) -> Option<Self> {
        let vertex = |i: u32| positions.get(i as usize).copied();
        Self::new(vertex(tri[0])?, vertex(tri[1])?, vertex(tri[2])?)
    }

    /// The box of the vertices the test intersects.
    pub fn bounds(&self) -> Aabb {
        let [a, b, c] = self.vertices();
        Aabb {
            lo: a.min(b).min(c),
            hi: a.max(b).max(c),
        }
    }

    /// The three vertices, for bounds.
    pub fn vertices(&self) -> [Vec3A; 3] {
        [self.v0, self.v0 + self.e1, self.v0 + self.e2]
    }
}

/// Four triangles of one leaf in SoA form, tested together with 4-wide SIMD. Unused lanes
/// hold NaN vertices, which fail every comparison and so are never hit.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
pub(crate) struct TrianglePack {
    v0: [Vec4; 3],
    e1: [Vec4; 3],
    e2: [Vec4; 3],
    ng: [Vec4; 3],
}

/// Ray constants splatted once per ray for pack tests.
pub(crate) struct PackRay {
    o: [Vec4; 3],
    d: [Vec4; 3],
    tmin: Vec4,
}

impl PackRay {
    pub fn new(origin: Vec3A, dir: Vec3A, tmin: f32) -> Self {
        let s = |v: Vec3A| [Vec4::splat(v.x), Vec4::splat(v.y), Vec4::splat(v.z)];
        Self {
            o: s(origin),
            d: s(dir),
            tmin: Vec4::splat(tmin),
        }
    }
}

#[inline(always)]
fn cross4(a: [Vec4; 3], b: [Vec4; 3]) -> [Vec4; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[inline(always)]
fn dot4(a: [Vec4; 3], b: [Vec4; 3]) -> Vec4 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

impl TrianglePack {
    /// Packs up to four triangles; `None` lanes are never hit.
    pub fn new(lanes: [Option<&PreparedTriangle>; 4]) -> Self {
        let mut pack = Self {
            v0: [Vec4::NAN; 3],
            e1: [Vec4::ZERO; 3],
            e2: [Vec4::ZERO; 3],
            ng: [Vec4::ZERO; 3],
        };
        for (lane, t) in lanes.iter().enumerate() {
            let Some(t) = t else { continue };
            for axis in 0..3 {
                pack.v0[axis][lane] = t.v0[axis];
                pack.e1[axis][lane] = t.e1[axis];
                pack.e2[axis][lane] = t.e2[axis];
                pack.ng[axis][lane] = t.ng[axis];
            }
        }
        pack
    }

    /// Lane mask of hits with `t` in `[tmin, tmax)`, plus per-lane `t` (infinite where
    /// missed), `u` and `v`.
    /// Moller-Trumbore in the form of Ingo Wald / madmann91 (normal precomputed), both faces.
    /// Not watertight: callers offset secondary origins (see `offset_origin`). A parallel ray
    /// (det = 0) yields NaN or infinities that fail the comparisons.
    #[inline(always)]
    pub fn intersect(&self, ray: &PackRay, tmax: f32) -> (u32, Vec4, Vec4, Vec4) {
        let c = [
            self.v0[0] - ray.o[0],
            self.v0[1] - ray.o[1],
            self.v0[2] - ray.o[2],
        ];
        let r = cross4(ray.d, c);
        let inv_det = dot4(self.ng, ray.d).recip();
        let u = dot4(r, self.e2) * inv_det;
        let v = -dot4(r, self.e1) * inv_det;
        let t = dot4(self.ng, c) * inv_det;
        let inside = u.cmpge(Vec4::ZERO) & v.cmpge(Vec4::ZERO) & (u + v).cmple(Vec4::ONE);
        let in_range = t.cmpge(ray.tmin) & t.cmplt(Vec4::splat(tmax));
        let hits = inside & in_range;
        (hits.bitmask(), Vec4::select(hits, t, Vec4::INFINITY), u, v)
    }

    /// The nearest hit with `t` in `[tmin, tmax)`, with its lane; equally near hits go to
    /// the lowest lane.
    #[inline(always)]
    pub fn nearest(&self, ray: &PackRay, tmax: f32) -> Option<(usize, TriangleHit)> {
        let (mask, t, u, v) = self.intersect(ray, tmax);
        (mask != 0).then(|| {
            let nearest = t.min_element();
            let lane = t.cmpeq(Vec4::splat(nearest)).bitmask().trailing_zeros() as usize;
            (
                lane,
                TriangleHit {
                    t: nearest,
                    u: u[lane],
                    v: v[lane],
                },
            )
        })
    }

    /// Whether any triangle is hit with `t` in `[tmin, tmax)`.
    #[inline(always)]
    pub fn hit(&self, ray: &PackRay, tmax: f32) -> bool {
        self.intersect(ray, tmax).0 != 0
    }
}

/// Two packs tested at once in 256-bit vectors, `a` in lanes 0-3 and `b` in 4-7: the
/// operations of [`TrianglePack::intersect`] in the same order (no fused multiply-add), so
/// every lane answers bit for bit as the 4-wide test does. A leaf holds up to four packs;
/// measured on the bunny's primary rays that hit, pairs trace 5 % more rays per second.
#[cfg(target_arch = "x86_64")]
pub(crate) mod avx {
    use std::arch::x86_64::*;

    use glam::Vec4;

    use super::{PackRay, TriangleHit, TrianglePack};

    /// [`TrianglePack::nearest`] over the eight lanes of `a` and `b`.
    ///
    /// # Safety
    /// The CPU must support AVX.
    #[inline(always)]
    pub unsafe fn nearest(
        a: &TrianglePack,
        b: &TrianglePack,
        ray: &PackRay,
        tmax: f32,
    ) -> Option<(usize, TriangleHit)> {
        let (mask, t, u, v) = intersect(a, b, ray, tmax);
        if mask == 0 {
            return None;
        }
        let halves = _mm_min_ps(_mm256_castps256_ps128(t), _mm256_extractf128_ps::<1>(t));
        let nearest = Vec4::from(halves).min_element();
        let at = _mm256_cmp_ps::<_CMP_EQ_OQ>(t, _mm256_set1_ps(nearest));
        let lane = _mm256_movemask_ps(at).trailing_zeros() as usize;
        let lanes = |x: __m256| std::mem::transmute::<__m256, [f32; 8]>(x);
        Some((
            lane,
            TriangleHit {
                t: nearest,
                u: lanes(u)[lane],
                v: lanes(v)[lane],
            },
        ))
    }

    /// [`TrianglePack::hit`] of `a` or `b`.
    ///
    /// # Safety
    /// The CPU must support AVX.
    #[inline(always)]
    pub unsafe fn hit(a: &TrianglePack, b: &TrianglePack, ray: &PackRay, tmax: f32) -> bool {
        intersect(a, b, ray, tmax).0 != 0
    }

    #[inline(always)]
    unsafe fn intersect(
        a: &TrianglePack,
        b: &TrianglePack,
        ray: &PackRay,
        tmax: f32,
    ) -> (u32, __m256, __m256, __m256) {
        let two = |x: Vec4, y: Vec4| _mm256_set_m128(y.into(), x.into());
        let rows = |x: &[Vec4; 3], y: &[Vec4; 3]| [0, 1, 2].map(|i| two(x[i], y[i]));
        let both = |x: &[Vec4; 3]| rows(x, x);
        let (v0, e1, e2, ng) = (
            rows(&a.v0, &b.v0),
            rows(&a.e1, &b.e1),
            rows(&a.e2, &b.e2),
            rows(&a.ng, &b.ng),
        );
        let (o, d) = (both(&ray.o), both(&ray.d));
        let mul = |x, y| _mm256_mul_ps(x, y);
        let sub = |x, y| _mm256_sub_ps(x, y);
        let add = |x, y| _mm256_add_ps(x, y);
        let dot = |x: [__m256; 3], y: [__m256; 3]| {
            add(add(mul(x[0], y[0]), mul(x[1], y[1])), mul(x[2], y[2]))
        };
        let c = [0, 1, 2].map(|i| sub(v0[i], o[i]));
        let r = [
            sub(mul(d[1], c[2]), mul(d[2], c[1])),
            sub(mul(d[2], c[0]), mul(d[0], c[2])),
            sub(mul(d[0], c[1]), mul(d[1], c[0])),
        ];
        let one = _mm256_set1_ps(1.0);
        let inv_det = _mm256_div_ps(one, dot(ng, d));
        let u = mul(dot(r, e2), inv_det);
        let v = mul(_mm256_xor_ps(_mm256_set1_ps(-0.0), dot(r, e1)), inv_det);
        let t = mul(dot(ng, c), inv_det);
        let zero = _mm256_setzero_ps();
        let ge = |x, y| _mm256_cmp_ps::<_CMP_GE_OQ>(x, y);
        let and = |x, y| _mm256_and_ps(x, y);
        let inside = and(
            and(ge(u, zero), ge(v, zero)),
            _mm256_cmp_ps::<_CMP_LE_OQ>(add(u, v), one),
        );
        let tmin = _mm256_set1_ps(ray.tmin.x);
        let in_range = and(
            ge(t, tmin),
            _mm256_cmp_ps::<_CMP_LT_OQ>(t, _mm256_set1_ps(tmax)),
        );
        let hits = and(inside, in_range);
        let t = _mm256_blendv_ps(_mm256_set1_ps(f32::INFINITY), t, hits);
        (_mm256_movemask_ps(hits) as u32, t, u, v)
    }
}
