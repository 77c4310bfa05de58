//! Rays counted by what they trace, so a test can see that a re-shade traced none and that a
//! light change traced only shadow rays. Each thread counts in cells and adds them to the
//! render's totals once a tile.

use std::cell::Cell;
use std::sync::atomic::{AtomicU64, Ordering};

/// What a ray is traced for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum RayKind {
    Camera,
    /// Towards a light (the light-dependent rays).
    Shadow,
    Ao,
    /// Outline probes and their per-pixel gate.
    Outline,
    Mirror,
    /// The O'Keeffe border's rays to the eye light, and `seen`'s to a projector.
    Visibility,
    /// Background samples probing for the object beside them (lines and strokes).
    Background,
}

const KINDS: usize = 7;

/// The rays one render traced, by kind (the strokes' drawing before shading not included).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RayCounts {
    pub camera: u64,
    pub shadow: u64,
    pub ao: u64,
    pub outline: u64,
    pub mirror: u64,
    pub visibility: u64,
    pub background: u64,
}

impl RayCounts {
    /// Every ray.
    pub fn total(&self) -> u64 {
        self.camera
            + self.shadow
            + self.ao
            + self.outline
            + self.mirror
            + self.visibility
            + self.background
    }
}

/// One thread's counts.
#[derive(Default)]
pub(crate) struct RayTally([Cell<u64>; KINDS]);

impl RayTally {
    pub(crate) fn add(&self, kind: RayKind, n: u64) {
        let c = &self.0[kind as usize];
        c.set(c.get() + n);
    }
}

/// A render's totals, shared by its threads.
#[derive(Default)]
pub(crate) struct RayTotals([AtomicU64; KINDS]);

impl RayTotals {
    /// Moves `tally` into the totals.
    pub(crate) fn take(&self, tally: &RayTally) {
        for (total, c) in self.0.iter().zip(&tally.0) {
            let n = c.replace(0);
            if n > 0 {
                total.fetch_add(n, Ordering::Relaxed);
            }
        }
    }

    pub(crate) fn counts(&self) -> RayCounts {
        let n = |k: RayKind| self.0[k as usize].load(Ordering::Relaxed);
        RayCounts {
            camera: n(RayKind::Camera),
            shadow: n(RayKind::Shadow),
            ao: n(RayKind::Ao),
            outline: n(RayKind::Outline),
            mirror: n(RayKind::Mirror),
            visibility: n(RayKind::Visibility),
            background: n(RayKind::Background),
        }
    }
}
