//! The tiled sample loop: tiles over rayon, samples per pixel, layers and AOVs.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Mutex;

use glam::{Vec2, Vec3, Vec4};
use rayon::prelude::*;

use crate::eval::{Machine, ShadingContext};
use crate::trace::{Hit, Strata};
use crate::types::Type;

use super::aov::Aov;
use super::camera::RayDiff;
use super::context::{Machines, SampleId, TraceContext};
use super::film::{tile_offsets, Image, Layer};
use super::renderer::Renderer;
use super::reshade::{give_back, take_tape, RayKind, TileTape};
use super::shading::Shading;
use super::window::Window;
use super::RenderError;

const TILE: u32 = 16;

/// Where a render reports `(tiles done, tiles in all)`; called from worker threads.
pub type Progress<'p> = &'p (dyn Fn(u64, u64) + Sync);

impl<'a> Renderer<'a> {
    /// Renders the image.
    pub fn render(&self) -> Result<Image, RenderError> {
        self.render_with(&|_, _| {})
    }

    /// Renders the image, reporting `(tiles done, tiles in all)` to `progress` as tiles finish
    /// (from worker threads, in any order of completion).
    pub fn render_with(&self, progress: Progress<'_>) -> Result<Image, RenderError> {
        self.render_cancellable(progress, &AtomicBool::new(false))
    }

    /// Like [`Renderer::render_with`], but stops early with [`RenderError::Cancelled`] once
    /// `cancel` is set: tiles not yet started are skipped, so a live preview drops a render
    /// that a newer edit made stale within one tile's time.
    pub fn render_cancellable(
        &self,
        progress: Progress<'_>,
        cancel: &AtomicBool,
    ) -> Result<Image, RenderError> {
        let image = self.in_pool(|| self.render_tiles(progress, cancel, None))?;
        image.ok_or(RenderError::Cancelled)
    }

    /// Runs `f` on the render's threads (`settings.threads`, else rayon's pool).
    pub(super) fn in_pool<T: Send>(&self, f: impl FnOnce() -> T + Send) -> Result<T, RenderError> {
        match self.settings.threads {
            Some(n) => {
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(n)
                    .build()
                    .map_err(|e| RenderError::Settings(format!("cannot start {n} threads: {e}")))?;
                Ok(pool.install(f))
            }
            None => Ok(f()),
        }
    }

    /// The pixels rendered: the window, or the whole frame.
    fn window(&self) -> Window {
        let (w, h) = (self.settings.width, self.settings.height);
        self.settings.window.unwrap_or(Window::full(w, h))
    }

    /// The tiles of the render, in the order `render_tiles` numbers them.
    pub(super) fn tile_count(&self) -> usize {
        let win = self.window();
        (win.width.div_ceil(TILE) * win.height.div_ceil(TILE)) as usize
    }

    /// The tiles over rayon; with `tapes` (one per tile), each tile's record is read and
    /// filled (`reshade`).
    pub(super) fn render_tiles(
        &self,
        progress: Progress<'_>,
        cancel: &AtomicBool,
        tapes: Option<&[Mutex<TileTape>]>,
    ) -> Option<Image> {
        // A window renders the same pixels as the whole frame would there: samples are
        // hashed from full-frame pixel indices, never from the tile grid.
        let win = self.window();
        let (tx, ty) = (win.width.div_ceil(TILE), win.height.div_ceil(TILE));
        let total = (tx * ty) as u64;
        let done = AtomicU64::new(0);
        progress(0, total);
        let nlayers = self.layers.len() + self.settings.aovs.len();
        // Tiles write straight into the image: no tile buffers to fill, keep and copy (at
        // 1024x1024 they were 32 MB of fresh pages per layer pair, faulted in one by one).
        let area = win.area() as usize;
        let mut beauty = vec![[0.0; 4]; area];
        let mut planes: Vec<Vec<[f32; 4]>> = (0..nlayers).map(|_| vec![[0.0; 4]; area]).collect();
        let outs = tile_outs(win, &mut beauty, &mut planes);
        outs.into_par_iter().enumerate().try_for_each_init(
            || Worker::new(self.shading, self.settings.max_depth),
            |worker, (t, mut out)| {
                if cancel.load(Ordering::Relaxed) {
                    return None;
                }
                worker
                    .machines
                    .load_tape(tapes.map(|tapes| take_tape(tapes, t)));
                self.render_tile(worker, &mut out);
                if let (Some(tapes), Some(tape)) = (tapes, worker.machines.unload_tape()) {
                    give_back(tapes, t, tape);
                }
                self.count_rays(&worker.machines);
                progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);
                Some(())
            },
        )?;
        let mut names: Vec<(String, Type)> = self.layers.clone();
        names.extend(
            self.settings
                .aovs
                .iter()
                .map(|a| (a.name().to_string(), a.ty())),
        );
        let beauty_name = self
            .beauty
            .first()
            .copied()
            .flatten()
            .map(|b| self.shading.program(0).outputs[b].name.clone())
            .unwrap_or_else(|| "beauty".into());
        Some(Image {
            width: win.width,
            height: win.height,
            beauty_name,
            beauty,
            layers: names
                .into_iter()
                .zip(planes)
                .map(|((name, ty), pixels)| Layer { name, ty, pixels })
                .collect(),
        })
    }

    fn render_tile(&self, worker: &mut Worker<'a>, out: &mut TileOut<'_>) {
        let w = self.settings.width;
        let tile = out.window;
        let (x0, y0, tw, th) = (tile.x, tile.y, tile.width, tile.height);
        let spp = self.spp;
        let inv = 1.0 / spp as f32;
        let strata = Strata::new(spp);
        let nl = self.layers.len();
        let Worker {
            machines,
            offsets,
            rays,
            camera_hits,
            outs,
            aov_sum,
        } = worker;
        outs.clear();
        outs.resize(nl, Vec4::ZERO);
        aov_sum.clear();
        aov_sum.resize(self.settings.aovs.len(), Vec4::ZERO);
        tile_offsets(tile, w, spp, strata, self.settings.seed, offsets);
        for j in 0..th {
            for i in 0..tw {
                let (x, y) = (x0 + i, y0 + j);
                let k = (j * tw + i) as usize;
                let pixel = y * w + x;
                let mut acc = Vec4::ZERO;
                let mut hits = 0u32;
                aov_sum.iter_mut().for_each(|a| *a = Vec4::ZERO);
                let mut first_object: Option<u32> = None;
                rays.clear();
                rays.extend(
                    offsets[k * spp as usize..][..spp as usize]
                        .iter()
                        .map(|off| {
                            self.camera
                                .ray(x as f32 + 0.5 + off.x, y as f32 + 0.5 + off.y)
                        }),
                );
                self.camera_hits(machines, (pixel, (x, y)), rays, camera_hits);
                for (s, (ray, hit)) in (0..spp).zip(rays.iter().zip(camera_hits.iter())) {
                    let id = SampleId {
                        pixel,
                        sample: s,
                        raster: (x, y),
                    };
                    let (outs_ref, aovs_ref) = (&mut *outs, &mut *aov_sum);
                    let shade = |ctx: &TraceContext<'_, 'a>, m: &Machine<'a>, b: Option<usize>| {
                        let prog = m.program();
                        let index = self.object_program[ctx.geom.object_id as usize];
                        for oi in 0..prog.outputs.len() {
                            outs_ref[self.layer_of[index][oi]] += m.output(oi);
                        }
                        for (sum, a) in aovs_ref.iter_mut().zip(&self.settings.aovs) {
                            *sum += self.aov(*a, ctx);
                        }
                        let colour = b.map_or(Vec3::ZERO, |b| match prog.outputs[b].ty {
                            Type::Color => m.output(b).truncate(),
                            _ => Vec3::splat(m.output(b).x),
                        });
                        (colour, ctx.geom.object_id)
                    };
                    let result = match hit {
                        Some(hit) => Some(self.shade_hit(ray, hit, 0, id, machines, None, shade)),
                        None if self.outline_anywhere => {
                            self.background_line(ray, id, machines, shade)
                        }
                        None => self.background_stroke(ray, id, machines, shade).map(
                            |((ink, object), c)| (ink * c + self.background() * (1.0 - c), object),
                        ),
                    };
                    match result {
                        Some((colour, object)) => {
                            acc += colour.extend(1.0);
                            hits += 1;
                            first_object.get_or_insert(object);
                        }
                        None => {
                            if let Some(bg) = self.settings.background {
                                acc += bg.extend(1.0);
                            }
                        }
                    }
                }
                let (row, col) = (j as usize, i as usize);
                out.beauty[row][col] = (acc * inv).to_array();
                for (l, sum) in outs.iter_mut().enumerate() {
                    out.layers[l][row][col] = (*sum * inv).to_array();
                    *sum = Vec4::ZERO;
                }
                for (a, aov) in self.settings.aovs.iter().enumerate() {
                    let sum = aov_sum[a];
                    out.layers[nl + a][row][col] = match aov {
                        Aov::Depth if hits == 0 => [f32::INFINITY, 0.0, 0.0, 0.0],
                        Aov::Depth | Aov::Normal => (sum / hits.max(1) as f32).to_array(),
                        Aov::ObjectId => [first_object.map_or(-1.0, |o| o as f32), 0.0, 0.0, 0.0],
                        _ => (sum * inv).to_array(),
                    };
                }
            }
        }
    }

    /// Adds the thread's ray counts to the render's.
    fn count_rays(&self, machines: &Machines<'a>) {
        let stencils = std::mem::take(&mut machines.probes.borrow_mut().traced);
        let probes = u64::from(super::outline::PROBES) * stencils;
        machines.rays.add(RayKind::Outline, probes);
        self.rays.take(&machines.rays);
    }

    fn aov(&self, aov: Aov, ctx: &TraceContext<'_, 'a>) -> Vec4 {
        match aov {
            Aov::Depth => Vec4::new(ctx.geom.depth, 0.0, 0.0, 0.0),
            Aov::Normal => ctx.geom.n.extend(0.0),
            Aov::ObjectId => Vec4::ZERO,
            Aov::Luminance => Vec4::new(ctx.luminance(true, None), 0.0, 0.0, 0.0),
            Aov::Shadow => Vec4::new(ctx.shadow(None), 0.0, 0.0, 0.0),
            Aov::Ao => Vec4::new(ctx.ao(8, self.ao_radius), 0.0, 0.0, 0.0),
        }
    }
}

/// What a worker thread keeps from tile to tile: its register files and the buffers of a
/// pixel's samples, so a tile allocates nothing.
struct Worker<'a> {
    machines: Machines<'a>,
    offsets: Vec<Vec2>,
    rays: Vec<RayDiff>,
    camera_hits: Vec<Option<Hit>>,
    outs: Vec<Vec4>,
    aov_sum: Vec<Vec4>,
}

impl<'a> Worker<'a> {
    fn new(shading: &'a Shading, max_depth: u32) -> Worker<'a> {
        Worker {
            machines: Machines::new(shading, max_depth),
            offsets: Vec::new(),
            rays: Vec::new(),
            camera_hits: Vec::new(),
            outs: Vec::new(),
            aov_sum: Vec::new(),
        }
    }
}

/// Where one tile's pixels go: its window, and its rows of the beauty and of each layer
/// (`layers[l][row]`), each `window.width` pixels long.
struct TileOut<'i> {
    window: Window,
    beauty: Vec<&'i mut [[f32; 4]]>,
    layers: Vec<Vec<&'i mut [[f32; 4]]>>,
}

/// The image's planes (each `win.width x win.height`, row-major) cut into the tiles of
/// [`TILE`] pixels square that cover `win`, row-major; tiles at the right and bottom edges
/// are cut short.
fn tile_outs<'i>(
    win: Window,
    beauty: &'i mut [[f32; 4]],
    planes: &'i mut [Vec<[f32; 4]>],
) -> Vec<TileOut<'i>> {
    let (tx, ty) = (win.width.div_ceil(TILE), win.height.div_ceil(TILE));
    let rows = |t: u32| TILE.min(win.height - (t / tx) * TILE) as usize;
    let mut outs: Vec<TileOut<'i>> = (0..tx * ty)
        .map(|t| {
            let (x0, y0) = ((t % tx) * TILE, (t / tx) * TILE);
            TileOut {
                window: Window {
                    x: win.x + x0,
                    y: win.y + y0,
                    width: TILE.min(win.width - x0),
                    height: TILE.min(win.height - y0),
                },
                beauty: Vec::with_capacity(rows(t)),
                layers: planes.iter().map(|_| Vec::with_capacity(rows(t))).collect(),
            }
        })
        .collect();
    let width = win.width as usize;
    let tile_row = |row: usize| row / TILE as usize * tx as usize;
    for (row, line) in beauty.chunks_mut(width).enumerate() {
        for (t, part) in line.chunks_mut(TILE as usize).enumerate() {
            outs[tile_row(row) + t].beauty.push(part);
        }
    }
    for (l, plane) in planes.iter_mut().enumerate() {
        for (row, line) in plane.chunks_mut(width).enumerate() {
            for (t, part) in line.chunks_mut(TILE as usize).enumerate() {
                outs[tile_row(row) + t].layers[l].push(part);
            }
        }
    }
    outs
}
