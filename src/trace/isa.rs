//! Run-time choice of instruction set for the traversal. The shipped binary targets baseline
//! x86-64 (SSE2); when the CPU has AVX2 and FMA, the same traversal code compiled with those
//! features enabled (VEX three-operand encoding, more freedom in instruction selection) is
//! used instead. Every set answers every ray identically: the arithmetic is the same
//! IEEE operations in the same order on each (Rust never contracts `a * b + c` into an FMA
//! on its own), and box tests only decide the order and pruning of visits.

use super::bvh::FlatBvh;
use super::traverse;
use super::triangle::TriangleHit;
use super::Ray;

/// An instruction set the traversal can run on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Isa {
    /// Portable 4-wide code: SSE2 on x86-64, NEON on aarch64, scalar elsewhere.
    Baseline,
    /// x86-64 with AVX2 and FMA.
    Avx2Fma,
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
        }
        sets
    }

    /// Lower-case name, as accepted by [`Isa::from_name`].
    pub fn name(self) -> &'static str {
        match self {
            Isa::Baseline => "baseline",
            Isa::Avx2Fma => "avx2-fma",
        }
    }

    /// The set called `name`, if this CPU supports it.
    pub fn from_name(name: &str) -> Option<Isa> {
        Isa::available().into_iter().find(|i| i.name() == name)
    }
}

/// Closest hit on `isa`, which must be one [`Isa::available`] returned.
#[inline]
pub(crate) fn closest(isa: Isa, bvh: &FlatBvh, ray: &Ray) -> Option<(usize, TriangleHit)> {
    match isa {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: an Avx2Fma value only comes from `Isa::available`, which checked the CPU.
        Isa::Avx2Fma => unsafe { x86::closest(bvh, ray) },
        _ => traverse::closest(bvh, ray),
    }
}

/// Occlusion on `isa`, which must be one [`Isa::available`] returned.
#[inline]
pub(crate) fn occluded(isa: Isa, bvh: &FlatBvh, ray: &Ray) -> bool {
    match isa {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as in `closest`.
        Isa::Avx2Fma => unsafe { x86::occluded(bvh, ray) },
        _ => traverse::occluded(bvh, ray),
    }
}

#[cfg(target_arch = "x86_64")]
mod x86 {
    use super::super::traverse;
    use super::{FlatBvh, Ray, TriangleHit};

    #[target_feature(enable = "avx2,fma")]
    pub(super) unsafe fn closest(bvh: &FlatBvh, ray: &Ray) -> Option<(usize, TriangleHit)> {
        traverse::closest(bvh, ray)
    }

    #[target_feature(enable = "avx2,fma")]
    pub(super) unsafe fn occluded(bvh: &FlatBvh, ray: &Ray) -> bool {
        traverse::occluded(bvh, ray)
    }
}
