//! Run-time choice of instruction set for the traversal. The shipped binary targets baseline
//! x86-64 (SSE2); on a CPU with AVX2 and FMA the node test runs all eight boxes in one
//! 256-bit pass, each plane distance one FMA (`plane * inv - origin * inv`), a leaf's
//! triangle packs are tested two at a time, and the rest of the traversal is compiled with
//! those features enabled. With AVX-512 (F, VL, BW, DQ) the same 8-wide code is compiled
//! once more: the node test stays 256 bits wide, but with 32 vector registers the compiled
//! closest-hit loop has about half the vector moves and spills (105 `vmov*` against 198),
//! and primary rays ran 2-10 % faster, shadow and AO 0-3 % (A/B on the embree-compare rays).
//!
//! The sets are built to answer every ray the same (`agreement.rs` checks it ray by ray): the
//! triangle test, 4 or 8 lanes wide, is the same IEEE operations in the same order on each
//! (Rust never contracts `a * b + c` into an FMA on its own); the plane distances round
//! differently (once instead of twice, and `origin * inv` rounded), but by far less than the
//! box widening of `traverse::margin` (2^-20 of the origin against 2^-24), so they can
//! disagree only on a box a ray grazes within rounding; and equally near hits are resolved
//! by slot, not by the visit order the rounded entry distances decide.

use super::bvh::FlatBvh;
#[cfg(feature = "compare")]
use super::packet;
use super::traverse::{self, Portable};
use super::triangle::TriangleHit;
use super::Ray;

/// An instruction set the traversal can run on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Isa {
    /// Portable 4-wide code: SSE2 on x86-64, NEON on aarch64, scalar elsewhere.
    Baseline,
    /// x86-64 with AVX2 and FMA: 8-wide node tests.
    Avx2Fma,
    /// The AVX2 and FMA code compiled with AVX-512 F, VL, BW and DQ as well.
    Avx512,
}

impl Isa {
    /// The best set this CPU supports.
    pub fn detect() -> Isa {
        Isa::available().last().copied().unwrap_or(Isa::Baseline)
    }

    /// Every set this CPU supports, baseline first.
    pub fn available() -> Vec<Isa> {
        let mut sets = vec![Isa::Baseline];
        #[cfg(target_arch = "x86_64")]
        if is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma") {
            sets.push(Isa::Avx2Fma);
            if is_x86_feature_detected!("avx512f")
                && is_x86_feature_detected!("avx512vl")
                && is_x86_feature_detected!("avx512bw")
                && is_x86_feature_detected!("avx512dq")
            {
                sets.push(Isa::Avx512);
            }
        }
        sets
    }

    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            Isa::Baseline => "baseline",
            Isa::Avx2Fma => "avx2-fma",
            Isa::Avx512 => "avx512",
        }
    }
}

/// Closest hit on `isa`, which must be one [`Isa::available`] returned.
#[inline]
pub(crate) fn closest(isa: Isa, bvh: &FlatBvh, ray: &Ray) -> Option<(usize, TriangleHit)> {
    match isa {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: an `Accel`'s set comes from `Isa::detect` or a checked `Accel::set_isa`,
        // both of which only pick what `Isa::available` found on this CPU.
        Isa::Avx2Fma => unsafe { x86::closest(bvh, ray) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as above.
        Isa::Avx512 => unsafe { x86::closest_avx512(bvh, ray) },
        // SAFETY: the portable set runs everywhere.
        _ => unsafe { traverse::closest::<Portable>(bvh, ray) },
    }
}

/// Occlusion on `isa`, which must be one [`Isa::available`] returned.
#[inline]
pub(crate) fn occluded(isa: Isa, bvh: &FlatBvh, ray: &Ray) -> bool {
    match isa {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as in `closest`.
        Isa::Avx2Fma => unsafe { x86::occluded(bvh, ray) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as in `closest`.
        Isa::Avx512 => unsafe { x86::occluded_avx512(bvh, ray) },
        // SAFETY: the portable set runs everywhere.
        _ => unsafe { traverse::occluded::<Portable>(bvh, ray) },
    }
}

#[cfg(feature = "compare")]
/// Closest hits of a packet on `isa`, which must be one [`Isa::available`] returned.
#[inline]
pub(crate) fn closest_packet<const N: usize>(
    isa: Isa,
    bvh: &FlatBvh,
    rays: &[Ray; N],
) -> [Option<(usize, TriangleHit)>; N] {
    match isa {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as in `closest`.
        Isa::Avx2Fma => unsafe { x86::closest_packet(bvh, rays) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as in `closest`.
        Isa::Avx512 => unsafe { x86::closest_packet_avx512(bvh, rays) },
        // SAFETY: the portable set runs everywhere.
        _ => unsafe { packet::closest::<Portable, N>(bvh, rays) },
    }
}

#[cfg(feature = "compare")]
/// Occlusion of a packet on `isa`, which must be one [`Isa::available`] returned.
#[inline]
pub(crate) fn occluded_packet<const N: usize>(
    isa: Isa,
    bvh: &FlatBvh,
    rays: &[Ray; N],
) -> [bool; N] {
    match isa {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as in `closest`.
        Isa::Avx2Fma => unsafe { x86::occluded_packet(bvh, rays) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as in `closest`.
        Isa::Avx512 => unsafe { x86::occluded_packet_avx512(bvh, rays) },
        // SAFETY: the portable set runs everywhere.
        _ => unsafe { packet::occluded::<Portable, N>(bvh, rays) },
    }
}

#[cfg(target_arch = "x86_64")]
mod x86 {
    use std::arch::x86_64::*;

    use super::super::bvh::{Node, WIDTH};
    #[cfg(feature = "compare")]
    use super::super::packet;
    use super::super::traverse::{self, NodeTest, SlabRay, Splat, FAR_SCALE};
    use super::super::triangle::{avx, PackRay, TrianglePack};
    use super::{FlatBvh, Ray, TriangleHit};

    struct Avx2;

    impl NodeTest for Avx2 {
        type Ray = Splat<__m256>;

        #[inline(always)]
        fn prepare(ray: &SlabRay) -> Splat<__m256> {
            let scaled = |o: [f32; 3]| [0, 1, 2].map(|a| o[a] * ray.inv[a]);
            // SAFETY: a broadcast; the callers below run with AVX enabled.
            let splat = |x| unsafe { _mm256_set1_ps(x) };
            ray.splat(scaled(ray.near_origin), scaled(ray.far_origin), splat)
        }

        #[inline(always)]
        unsafe fn test(
            ray: &Splat<__m256>,
            node: &Node,
            tmax: f32,
            near: &mut [f32; WIDTH],
        ) -> u32 {
            let t = |a: usize, row: usize, origin: &[__m256; 3]| {
                let plane = _mm256_load_ps(node.planes[row].as_ptr());
                _mm256_fmsub_ps(plane, ray.inv[a], origin[a])
            };
            let entry = |a: usize| t(a, ray.near_row[a], &ray.near_origin);
            let exit = |a: usize| t(a, ray.far_row[a], &ray.far_origin);
            let enter = _mm256_max_ps(
                _mm256_max_ps(entry(0), entry(1)),
                _mm256_max_ps(entry(2), ray.tmin),
            );
            let leave = _mm256_min_ps(
                _mm256_min_ps(exit(0), exit(1)),
                _mm256_min_ps(exit(2), _mm256_set1_ps(tmax * FAR_SCALE)),
            );
            _mm256_storeu_ps(near.as_mut_ptr(), enter);
            _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_LE_OQ>(enter, leave)) as u32
        }

        #[inline(always)]
        unsafe fn nearest_pair(
            a: &TrianglePack,
            b: &TrianglePack,
            ray: &PackRay,
            tmax: f32,
        ) -> Option<(usize, TriangleHit)> {
            avx::nearest(a, b, ray, tmax)
        }

        #[inline(always)]
        unsafe fn hit_pair(a: &TrianglePack, b: &TrianglePack, ray: &PackRay, tmax: f32) -> bool {
            avx::hit(a, b, ray, tmax)
        }
    }

    /// The queries over the AVX2 node test, compiled with `$features` enabled.
    macro_rules! queries {
        ($features:literal, $closest:ident, $occluded:ident, $closest_packet:ident, $occluded_packet:ident) => {
            #[target_feature(enable = $features)]
            pub(super) unsafe fn $closest(
                bvh: &FlatBvh,
                ray: &Ray,
            ) -> Option<(usize, TriangleHit)> {
                traverse::closest::<Avx2>(bvh, ray)
            }

            #[target_feature(enable = $features)]
            pub(super) unsafe fn $occluded(bvh: &FlatBvh, ray: &Ray) -> bool {
                traverse::occluded::<Avx2>(bvh, ray)
            }

            #[cfg(feature = "compare")]
            #[target_feature(enable = $features)]
            pub(super) unsafe fn $closest_packet<const N: usize>(
                bvh: &FlatBvh,
                rays: &[Ray; N],
            ) -> [Option<(usize, TriangleHit)>; N] {
                packet::closest::<Avx2, N>(bvh, rays)
            }

            #[cfg(feature = "compare")]
            #[target_feature(enable = $features)]
            pub(super) unsafe fn $occluded_packet<const N: usize>(
                bvh: &FlatBvh,
                rays: &[Ray; N],
            ) -> [bool; N] {
                packet::occluded::<Avx2, N>(bvh, rays)
            }
        };
    }

    queries!(
        "avx2,fma",
        closest,
        occluded,
        closest_packet,
        occluded_packet
    );
    queries!(
        "avx2,fma,avx512f,avx512vl,avx512bw,avx512dq",
        closest_avx512,
        occluded_avx512,
        closest_packet_avx512,
        occluded_packet_avx512
    );
}
