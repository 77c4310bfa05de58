//! The resource budget: how much work and memory one call may ask for, checked before the work
//! starts so a small hostile file (or a typo) cannot start a job that runs out of memory or
//! never ends. The defaults are generous for real work; `--no-limits` lifts them all.
//!
//! The budget is process-wide (the CLI installs it once from its flags), because the places
//! that must check it — texture decoding, procedural shapes, glTF buffers — sit deep below the
//! command that knows the flags.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::RwLock;

/// One limit of the budget.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Limit {
    /// Pixels of one rendered frame (width x height).
    FramePixels,
    /// Camera samples per pixel.
    Spp,
    /// Shadow samples of one area light.
    LightSamples,
    /// Frames rendered by one call.
    Frames,
    /// Worker threads.
    Threads,
    /// Triangles of one procedural shape.
    Triangles,
    /// Pixels of one decoded texture or height-field image.
    TexturePixels,
    /// Bytes of one file read (text files, images, glTF files).
    FileBytes,
    /// Kernel taps of one texture-filter run (`synth`: pixels x taps x passes).
    FilterWork,
}

impl Limit {
    /// What the limit counts, for messages.
    pub fn what(self) -> &'static str {
        match self {
            Limit::FramePixels => "pixels per frame",
            Limit::Spp => "samples per pixel",
            Limit::LightSamples => "light samples",
            Limit::Frames => "frames per call",
            Limit::Threads => "threads",
            Limit::Triangles => "triangles of one procedural shape",
            Limit::TexturePixels => "pixels of one image",
            Limit::FileBytes => "bytes of one file",
            Limit::FilterWork => "kernel taps of one filter run",
        }
    }
}

/// The limits in force. [`Limits::DEFAULT`] unless the CLI installed others.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limits {
    pub frame_pixels: u64,
    pub spp: u64,
    pub light_samples: u64,
    pub frames: u64,
    pub threads: u64,
    pub triangles: u64,
    pub texture_pixels: u64,
    pub file_bytes: u64,
    pub filter_work: u64,
}

impl Limits {
    /// Generous for real work: a 16k x 16k frame, 4096 spp, 4096 samples per light, 100,000
    /// frames, 1024 threads, 50 M triangles per shape, 64 Mpx textures, 1 GiB files, and
    /// 10^11 filter taps (a few minutes of `synth`: a 4k image with a 31 px kernel, 5 passes).
    pub const DEFAULT: Limits = Limits {
        frame_pixels: 16384 * 16384,
        spp: 4096,
        light_samples: 4096,
        frames: 100_000,
        threads: 1024,
        triangles: 50_000_000,
        texture_pixels: 64 * 1024 * 1024,
        file_bytes: 1 << 30,
        filter_work: 100_000_000_000,
    };

    /// No limit at all (`--no-limits`).
    pub const NONE: Limits = Limits {
        frame_pixels: u64::MAX,
        spp: u64::MAX,
        light_samples: u64::MAX,
        frames: u64::MAX,
        threads: u64::MAX,
        triangles: u64::MAX,
        texture_pixels: u64::MAX,
        file_bytes: u64::MAX,
        filter_work: u64::MAX,
    };

    pub fn max(&self, limit: Limit) -> u64 {
        match limit {
            Limit::FramePixels => self.frame_pixels,
            Limit::Spp => self.spp,
            Limit::LightSamples => self.light_samples,
            Limit::Frames => self.frames,
            Limit::Threads => self.threads,
            Limit::Triangles => self.triangles,
            Limit::TexturePixels => self.texture_pixels,
            Limit::FileBytes => self.file_bytes,
            Limit::FilterWork => self.filter_work,
        }
    }
}

impl Default for Limits {
    fn default() -> Limits {
        Limits::DEFAULT
    }
}

/// A request over the budget: which limit, what was asked and what is allowed.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error(
    "{what}: {value} is over the limit of {max} {limit}; pass --no-limits if you mean it",
    limit = limit.what()
)]
pub struct OverBudget {
    pub limit: Limit,
    /// What asked for it, e.g. "--spp" or "object 'floor' (plane, subdivisions 65536)".
    pub what: String,
    pub value: u64,
    pub max: u64,
}

static CURRENT: RwLock<Limits> = RwLock::new(Limits::DEFAULT);

/// Whether a check has failed in this process, so the CLI can exit 2 (over budget) even when
/// the refusal reached it as an ordinary input error (a texture inside a graph).
static EXCEEDED: AtomicBool = AtomicBool::new(false);

/// Whether any [`check`] of this process failed.
pub fn exceeded() -> bool {
    EXCEEDED.load(Ordering::Relaxed)
}

/// Makes `limits` the budget of this process.
pub fn install(limits: Limits) {
    *CURRENT.write().unwrap_or_else(|e| e.into_inner()) = limits;
}

/// The budget in force.
pub fn current() -> Limits {
    *CURRENT.read().unwrap_or_else(|e| e.into_inner())
}

/// `Ok` if `value` of `limit` fits the budget; `what` names the request in the error.
pub fn check(limit: Limit, value: u64, what: impl Into<String>) -> Result<(), OverBudget> {
    let max = current().max(limit);
    if value <= max {
        Ok(())
    } else {
        EXCEEDED.store(true, Ordering::Relaxed);
        Err(OverBudget {
            limit,
            what: what.into(),
            value,
            max,
        })
    }
}

/// Triangles of a `w x h` grid of quads (two triangles each), saturating.
pub fn grid_triangles(w: u64, h: u64) -> u64 {
    w.saturating_mul(h).saturating_mul(2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn over_budget_names_the_limit_the_value_and_the_flag() {
        let e = OverBudget {
            limit: Limit::Spp,
            what: "--spp".into(),
            value: 100_000,
            max: 4096,
        };
        assert_eq!(
            e.to_string(),
            "--spp: 100000 is over the limit of 4096 samples per pixel; pass --no-limits if you mean it"
        );
    }

    #[test]
    fn defaults_allow_real_work_and_refuse_the_absurd() {
        let d = Limits::DEFAULT;
        assert!(3840 * 2160 <= d.frame_pixels);
        assert!(100_000u64 * 100_000 > d.frame_pixels);
        assert_eq!(grid_triangles(u64::MAX, 2), u64::MAX);
        assert_eq!(grid_triangles(3, 4), 24);
    }
}
