//! The traced-frame cache a caller keeps between renders of one view ([`TracedFrame`]), what
//! it was traced for, and the render that reads and fills it.

use std::sync::atomic::AtomicBool;
use std::sync::Mutex;

use crate::eval::ServiceSet;
use crate::scene::Frame;

use super::super::camera::RasterCamera;
use super::super::lights::SceneLight;
use super::super::renderer::Renderer;
use super::super::tiles::Progress;
use super::super::window::Window;
use super::super::{Image, RenderError};
use super::tape::TileTape;

/// The bytes a [`TracedFrame`] may hold unless told otherwise: 256 MiB, the vase at
/// 480x320 and 9 spp with one area light about 90 MiB of it.
pub const DEFAULT_BYTES: usize = 256 << 20;

/// What changed since the cache was last filled, as the caller knows it. The cache also
/// checks for itself: geometry, camera, sampling or the graphs' services that differ refill
/// it, lights that differ re-trace the light rays, whatever the caller said.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stale {
    /// Only graph inputs that are no service (parameters, the viewed value): re-shade.
    Nothing,
    /// The lights: re-trace the shadow rays, keep the rest.
    Lights,
    /// Anything else (camera, time, files): trace everything again.
    All,
}

/// What a frame's tapes were traced for, but for the lights.
#[derive(Clone, Debug, PartialEq)]
struct Traced {
    frame: Frame,
    camera: RasterCamera,
    /// Width, height, spp, seed, reflection depth: the samples and their random numbers.
    sampling: [u32; 5],
    window: Option<Window>,
    object_program: Vec<usize>,
    services: Vec<ServiceSet>,
    normal_mapped: Vec<bool>,
}

impl Traced {
    fn of(r: &Renderer<'_>) -> Traced {
        let s = &r.settings;
        // What a frame is seen through (cameras, lights) and when are compared on their own.
        let frame = Frame {
            time: 0.0,
            cameras: Vec::new(),
            lights: Vec::new(),
            ..r.frame.clone()
        };
        Traced {
            frame,
            camera: r.camera.clone(),
            sampling: [s.width, s.height, r.spp, s.seed, s.max_depth],
            window: s.window,
            object_program: r.object_program.clone(),
            services: r.shading.programs().iter().map(|p| p.services).collect(),
            normal_mapped: r.normal_mapped.clone(),
        }
    }

    fn bytes(&self) -> usize {
        use std::mem::size_of_val;
        let f = &self.frame;
        size_of_val(&f.positions[..])
            + size_of_val(&f.normals[..])
            + size_of_val(&f.positions_object[..])
            + size_of_val(&f.normals_object[..])
            + size_of_val(&f.uv0[..])
            + size_of_val(&f.uv1[..])
            + size_of_val(&f.colors[..])
            + size_of_val(&f.tangents[..])
            + size_of_val(&f.triangles[..])
            + size_of_val(&f.triangle_object[..])
    }
}

/// A frame as the renderer traced it, kept between renders of one view so that a change of
/// graph parameters re-shades without a ray and a change of the lights traces only shadow
/// rays. Bounded by a byte budget: a frame whose record would not fit is rendered as usual
/// and not kept.
pub struct TracedFrame {
    budget: usize,
    traced: Option<Traced>,
    lights: Vec<SceneLight>,
    tapes: Vec<Mutex<TileTape>>,
}

impl Default for TracedFrame {
    fn default() -> TracedFrame {
        TracedFrame::new(DEFAULT_BYTES)
    }
}

impl TracedFrame {
    /// An empty cache that keeps at most `budget` bytes.
    pub fn new(budget: usize) -> TracedFrame {
        TracedFrame {
            budget,
            traced: None,
            lights: Vec::new(),
            tapes: Vec::new(),
        }
    }

    /// Whether it holds a frame.
    pub fn is_kept(&self) -> bool {
        self.traced.is_some()
    }

    /// The bytes it holds: the record and the geometry it was traced on.
    pub fn bytes(&self) -> usize {
        let tapes: usize = self.tapes.iter().map(|t| lock(t).bytes()).sum();
        tapes + self.traced.as_ref().map_or(0, Traced::bytes)
    }

    /// Forgets the frame.
    pub fn clear(&mut self) {
        self.traced = None;
        self.lights.clear();
        self.tapes.clear();
    }

    /// Readies the tapes for a render of `r` in `tiles` tiles after `stale`; false when
    /// the render is not to keep any.
    fn prepare(&mut self, r: &Renderer<'_>, stale: Stale, tiles: usize) -> bool {
        let traced = Traced::of(r);
        let same = stale != Stale::All
            && self.tapes.len() == tiles
            && self.traced.as_ref() == Some(&traced);
        if !same {
            self.clear();
        } else if stale == Stale::Lights || self.lights != r.lights {
            self.tapes.iter().for_each(|t| lock(t).lights_changed());
        }
        // The least a sample's record holds: its camera hit and its node.
        let samples = traced.sampling[0] as usize * traced.sampling[1] as usize * r.spp as usize;
        let floor = samples * (std::mem::size_of::<Option<crate::trace::Hit>>() + 8);
        if floor + traced.bytes() > self.budget {
            self.clear();
            return false;
        }
        if !same {
            self.tapes = (0..tiles).map(|_| Mutex::default()).collect();
        }
        self.traced = Some(traced);
        self.lights = r.lights.clone();
        true
    }
}

fn lock(t: &Mutex<TileTape>) -> std::sync::MutexGuard<'_, TileTape> {
    t.lock().unwrap_or_else(|e| e.into_inner())
}

/// A tile's tape, lent to the thread that renders the tile.
pub(crate) fn take_tape(tapes: &[Mutex<TileTape>], tile: usize) -> TileTape {
    std::mem::take(&mut *lock(&tapes[tile]))
}

pub(crate) fn give_back(tapes: &[Mutex<TileTape>], tile: usize, tape: TileTape) {
    *lock(&tapes[tile]) = tape;
}

impl Renderer<'_> {
    /// [`Renderer::render_cancellable`] reading and filling `traced`: values it holds are
    /// not traced again (after `stale` and its own checks), values it lacks are traced and
    /// kept. The image is the one [`Renderer::render`] makes, bit for bit. A cancelled
    /// render leaves a cache that is still right for what it holds.
    pub fn render_traced(
        &self,
        traced: &mut TracedFrame,
        stale: Stale,
        progress: Progress<'_>,
        cancel: &AtomicBool,
    ) -> Result<Image, RenderError> {
        let tiles = self.tile_count();
        let keep = traced.prepare(self, stale, tiles);
        let tapes = keep.then_some(&traced.tapes[..]);
        let image = self.in_pool(|| self.render_tiles(progress, cancel, tapes))?;
        if traced.bytes() > traced.budget {
            traced.clear();
        }
        image.ok_or(RenderError::Cancelled)
    }
}
