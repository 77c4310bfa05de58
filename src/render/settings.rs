//! How to render: image size, sampling, depth, background, extras.

use glam::Vec3;

use super::aov::Aov;
use super::window::Window;

/// How to render: image size, sampling, depth, background, extras.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderSettings {
    pub width: u32,
    pub height: u32,
    /// Samples per pixel, rounded to the nearest perfect square (stratified grid).
    pub spp: u32,
    pub seed: u32,
    /// Reflection depth limit (0: `reflect()` returns the background).
    pub max_depth: u32,
    /// Linear background colour; `None` keeps the background transparent.
    pub background: Option<Vec3>,
    pub aovs: Vec<Aov>,
    /// Worker threads (`None`: every core).
    pub threads: Option<usize>,
    /// The frame number graphs see (`frame()`).
    pub frame_number: f32,
    /// Render only these pixels of the frame (one tile of a split frame); `None`: all.
    pub window: Option<Window>,
}

impl Default for RenderSettings {
    fn default() -> Self {
        RenderSettings {
            width: 640,
            height: 480,
            spp: 4,
            seed: 0,
            max_depth: 2,
            background: None,
            aovs: Vec::new(),
            threads: None,
            frame_number: 0.0,
            window: None,
        }
    }
}

impl RenderSettings {
    /// The samples per pixel actually taken: the nearest perfect square, at least 1.
    pub fn effective_spp(&self) -> u32 {
        let k = (self.spp.max(1) as f32).sqrt().round().max(1.0) as u32;
        k * k
    }
}
