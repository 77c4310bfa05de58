//! The tiled sample loop: tiles over rayon, samples per pixel, layers and AOVs.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

use glam::{Vec3, Vec4};
use rayon::prelude::*;

use crate::eval::{Machine, ShadingContext};
use crate::trace::Strata;
use crate::types::Type;

use super::aov::Aov;
use super::context::{Machines, SampleId, TraceContext};
use super::film::{pixel_offsets, Image, Layer};
use super::renderer::Renderer;
use super::window::Window;
use super::RenderError;

const TILE: u32 = 16;

/// A tile's beauty and its other layers, row-major within the tile.
type TilePixels = (Vec<[f32; 4]>, Vec<Vec<[f32; 4]>>);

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
        let image = match self.settings.threads {
            Some(n) => {
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(n)
                    .build()
                    .map_err(|e| RenderError::Settings(format!("cannot start {n} threads: {e}")))?;
                pool.install(|| self.render_tiles(progress, cancel))
            }
            None => self.render_tiles(progress, cancel),
        };
        image.ok_or(RenderError::Cancelled)
    }

    fn render_tiles(&self, progress: Progress<'_>, cancel: &AtomicBool) -> Option<Image> {
        let (w, h) = (self.settings.width, self.settings.height);
        // A window renders the same pixels as the whole frame would there: samples are
        // hashed from full-frame pixel indices, never from the tile grid.
        let win = self.settings.window.unwrap_or(Window::full(w, h));
        let (tx, ty) = (win.width.div_ceil(TILE), win.height.div_ceil(TILE));
        let total = (tx * ty) as u64;
        let done = AtomicU64::new(0);
        progress(0, total);
        let nlayers = self.layers.len() + self.settings.aovs.len();
        let tiles: Option<Vec<(Window, TilePixels)>> = (0..tx * ty)
            .into_par_iter()
            .map_init(
                || Machines::new(self.shading, self.settings.max_depth),
                |machines, t| {
                    if cancel.load(Ordering::Relaxed) {
                        return None;
                    }
                    let (x0, y0) = ((t % tx) * TILE, (t / tx) * TILE);
                    let tile = Window {
                        x: win.x + x0,
                        y: win.y + y0,
                        width: TILE.min(win.width - x0),
                        height: TILE.min(win.height - y0),
                    };
                    let pixels = self.render_tile(machines, tile, nlayers);
                    progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);
                    Some((tile, pixels))
                },
            )
            .collect();
        let tiles = tiles?;
        let area = win.area() as usize;
        let mut beauty = vec![[0.0; 4]; area];
        let mut planes = vec![vec![[0.0; 4]; area]; nlayers];
        for (tile, (tb, tl)) in tiles {
            for j in 0..tile.height {
                for i in 0..tile.width {
                    let src = (j * tile.width + i) as usize;
                    let dst = ((tile.y - win.y + j) * win.width + tile.x - win.x + i) as usize;
                    beauty[dst] = tb[src];
                    for (plane, pixels) in planes.iter_mut().zip(&tl) {
                        plane[dst] = pixels[src];
                    }
                }
            }
        }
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

    fn render_tile(&self, machines: &Machines<'a>, tile: Window, nlayers: usize) -> TilePixels {
        let w = self.settings.width;
        let (x0, y0, tw, th) = (tile.x, tile.y, tile.width, tile.height);
        let n = (tw * th) as usize;
        let mut beauty = vec![[0.0f32; 4]; n];
        let mut layers = vec![vec![[0.0f32; 4]; n]; nlayers];
        let spp = self.spp;
        let inv = 1.0 / spp as f32;
        let strata = Strata::new(spp);
        let nl = self.layers.len();
        let mut aov_sum = vec![Vec4::ZERO; self.settings.aovs.len()];
        let mut outs = vec![Vec4::ZERO; nl];
        let mut offsets = Vec::with_capacity(spp as usize);
        let mut rays = Vec::with_capacity(spp as usize);
        let mut camera_hits = Vec::with_capacity(spp as usize);
        for j in 0..th {
            for i in 0..tw {
                let (x, y) = (x0 + i, y0 + j);
                let k = (j * tw + i) as usize;
                let pixel = y * w + x;
                let mut acc = Vec4::ZERO;
                let mut hits = 0u32;
                aov_sum.iter_mut().for_each(|a| *a = Vec4::ZERO);
                let mut first_object: Option<u32> = None;
                pixel_offsets(pixel, spp, strata, self.settings.seed, &mut offsets);
                rays.clear();
                rays.extend(offsets.iter().map(|off| {
                    self.camera
                        .ray(x as f32 + 0.5 + off.x, y as f32 + 0.5 + off.y)
                }));
                self.camera_hits(machines, (pixel, (x, y)), &rays, &mut camera_hits);
                for (s, (ray, hit)) in (0..spp).zip(rays.iter().zip(&camera_hits)) {
                    let id = SampleId {
                        pixel,
                        sample: s,
                        raster: (x, y),
                    };
                    let (outs_ref, aovs_ref) = (&mut outs, &mut aov_sum);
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
                beauty[k] = (acc * inv).to_array();
                for (l, sum) in outs.iter_mut().enumerate() {
                    layers[l][k] = (*sum * inv).to_array();
                    *sum = Vec4::ZERO;
                }
                for (a, aov) in self.settings.aovs.iter().enumerate() {
                    let sum = aov_sum[a];
                    layers[nl + a][k] = match aov {
                        Aov::Depth if hits == 0 => [f32::INFINITY, 0.0, 0.0, 0.0],
                        Aov::Depth | Aov::Normal => (sum / hits.max(1) as f32).to_array(),
                        Aov::ObjectId => [first_object.map_or(-1.0, |o| o as f32), 0.0, 0.0, 0.0],
                        _ => (sum * inv).to_array(),
                    };
                }
            }
        }
        (beauty, layers)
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
