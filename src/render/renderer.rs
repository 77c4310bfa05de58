//! Setting a frame up for rendering (BVH, camera, lights, textures, graphs per object) and the
//! tiled sample loop.

use std::io::IsTerminal;

use glam::{Mat3, Vec2, Vec3, Vec4};
use rayon::prelude::*;

use crate::eval::{Geom, Machine, Service, ShadingContext};
use crate::scene::{Camera, Frame, Material};
use crate::texture::TextureCache;
use crate::trace::{Accel, Hit, Ray};
use crate::types::Type;

use super::camera::{RasterCamera, RayDiff};
use super::context::{Machines, PixelProbes, Probe, SampleId, TraceContext};
use super::film::{film_offset, Image, Layer};
use super::lights::SceneLight;
use super::outline::{self, ProbeHit};
use super::shading::{beauty_output, Shading};
use super::textures::MaterialTextures;
use super::RenderError;

/// An extra image plane computed by the renderer itself (`--aov`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Aov {
    /// Distance from the eye along the ray (average over the pixel's hits; infinite on the
    /// background).
    Depth,
    /// World shading normal, face-forwarded (average over hits).
    Normal,
    /// Index of the object seen by the pixel's first sample that hits (-1 on the background).
    ObjectId,
    /// `luminance(shadows: true)` over every light, coverage-weighted.
    Luminance,
    /// `shadow()` over every light, coverage-weighted.
    Shadow,
    /// `ao(samples: 8, radius: 10% of the scene's bounding radius)`, coverage-weighted.
    Ao,
}

impl Aov {
    pub const ALL: [Aov; 6] = [
        Aov::Depth,
        Aov::Normal,
        Aov::ObjectId,
        Aov::Luminance,
        Aov::Shadow,
        Aov::Ao,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Aov::Depth => "depth",
            Aov::Normal => "normal",
            Aov::ObjectId => "objectid",
            Aov::Luminance | Aov::Shadow | Aov::Ao => self.service().map_or("", Service::name),
        }
    }

    /// The ray-traced service a layer reads (its name is the service's).
    pub fn service(self) -> Option<Service> {
        match self {
            Aov::Depth | Aov::Normal | Aov::ObjectId => None,
            Aov::Luminance => Some(Service::Luminance),
            Aov::Shadow => Some(Service::Shadow),
            Aov::Ao => Some(Service::Ao),
        }
    }

    pub fn from_name(name: &str) -> Option<Aov> {
        Aov::ALL.into_iter().find(|a| a.name() == name)
    }

    fn ty(self) -> Type {
        match self {
            Aov::Normal => Type::Vec3,
            _ => Type::Float,
        }
    }
}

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
    /// Show a progress bar (only when stderr is a terminal).
    pub progress: bool,
    /// The frame number graphs see (`frame()`).
    pub frame_number: f32,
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
            progress: false,
            frame_number: 0.0,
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

const TILE: u32 = 16;

/// A tile's beauty and its other layers, row-major within the tile.
type TilePixels = (Vec<[f32; 4]>, Vec<Vec<[f32; 4]>>);

/// A frame ready to render. Plain data shared by `&` across the worker threads.
pub struct Renderer<'a> {
    pub(crate) frame: Frame,
    pub(crate) accel: Accel,
    pub(crate) camera: RasterCamera,
    pub(crate) lights: Vec<SceneLight>,
    pub(crate) shading: &'a Shading,
    pub(crate) settings: RenderSettings,
    pub(crate) spp: u32,
    object_program: Vec<usize>,
    textures: MaterialTextures,
    /// Per program: its beauty output, and for each output its layer index.
    beauty: Vec<Option<usize>>,
    layer_of: Vec<Vec<usize>>,
    layers: Vec<(String, Type)>,
    outline_anywhere: bool,
    ao_radius: f32,
    /// Things that were ignored (unreadable textures), one line each.
    pub warnings: Vec<String>,
}

impl<'a> Renderer<'a> {
    /// Builds the BVH over `frame` and binds every object to its graph.
    pub fn new(
        frame: Frame,
        materials: &[Material],
        camera: &Camera,
        lights: Vec<SceneLight>,
        shading: &'a Shading,
        settings: RenderSettings,
        cache: &TextureCache,
    ) -> Result<Renderer<'a>, RenderError> {
        if settings.width == 0 || settings.height == 0 {
            return Err(RenderError::Settings(format!(
                "image size {}x{} is empty",
                settings.width, settings.height
            )));
        }
        if settings.threads == Some(0) {
            return Err(RenderError::Settings("--threads must be at least 1".into()));
        }
        let mut warnings = Vec::new();
        let textures = MaterialTextures::load(materials, cache, &mut warnings);
        let accel = Accel::build(&frame.positions, &frame.triangles);
        let object_program = frame
            .objects
            .iter()
            .map(|o| shading.program_for(o, materials))
            .collect();
        let layers = shading.layers();
        let layer_of = shading
            .programs()
            .iter()
            .map(|p| {
                p.outputs
                    .iter()
                    .map(|o| layers.iter().position(|(n, _)| *n == o.name).unwrap_or(0))
                    .collect()
            })
            .collect();
        let beauty = shading.programs().iter().map(beauty_output).collect();
        let outline_anywhere = shading
            .programs()
            .iter()
            .any(|p| p.services.contains(Service::Outline));
        let ao_radius = 0.1 * frame.bounds.sphere().1;
        Ok(Renderer {
            camera: RasterCamera::new(camera, settings.width, settings.height),
            spp: settings.effective_spp(),
            frame,
            accel,
            lights,
            shading,
            settings,
            object_program,
            textures,
            beauty,
            layer_of,
            layers,
            outline_anywhere,
            ao_radius,
            warnings,
        })
    }

    pub(crate) fn background(&self) -> Vec3 {
        self.settings.background.unwrap_or(Vec3::ZERO)
    }

    /// The hit's shading data, and its surface derivatives per pixel.
    fn surface(&self, ray: &RayDiff, hit: &Hit, id: SampleId) -> (Geom, (Vec3, Vec3)) {
        let f = &self.frame;
        let tri = hit.triangle as usize;
        let [i0, i1, i2] = f.triangles[tri].map(|i| i as usize);
        let (u, v) = (hit.u, hit.v);
        let w = 1.0 - u - v;
        let lerp3 = |a: &[Vec3]| a[i0] * w + a[i1] * u + a[i2] * v;
        let lerp2 = |a: &[Vec2]| a[i0] * w + a[i1] * u + a[i2] * v;
        let (p0, p1, p2) = (f.positions[i0], f.positions[i1], f.positions[i2]);
        let (e1, e2) = (p1 - p0, p2 - p0);
        let mut ng = e1.cross(e2).normalize_or(Vec3::Z);
        let mut n = lerp3(&f.normals).normalize_or(ng);
        let mut n_object = lerp3(&f.normals_object).normalize_or(Vec3::Z);
        let flipped = ng.dot(ray.dir) > 0.0;
        if flipped {
            ng = -ng;
            n = -n;
            n_object = -n_object;
        }
        let p = p0 * w + p1 * u + p2 * v;
        let view = -ray.dir;
        // Ray differentials transferred to the hit plane (Igehy 1999).
        let transfer = |dod: Vec3, ddd: Vec3| {
            let dp = dod + ddd * hit.t;
            let denom = ray.dir.dot(ng);
            let dt = if denom.abs() > 1e-12 {
                -dp.dot(ng) / denom
            } else {
                0.0
            };
            dp + ray.dir * dt
        };
        let dpdx = transfer(ray.dodx, ray.dddx);
        let dpdy = transfer(ray.dody, ray.dddy);
        // Barycentric derivatives: least squares of dp = a e1 + b e2.
        let gram = Mat3::from_cols(
            Vec3::new(e1.dot(e1), e1.dot(e2), 0.0),
            Vec3::new(e1.dot(e2), e2.dot(e2), 0.0),
            Vec3::Z,
        );
        let inv = if gram.determinant().abs() > 1e-30 {
            gram.inverse()
        } else {
            Mat3::ZERO
        };
        let bary = |dp: Vec3| {
            let ab = inv * Vec3::new(e1.dot(dp), e2.dot(dp), 0.0);
            (ab.x, ab.y)
        };
        let (bx, by) = (bary(dpdx), bary(dpdy));
        let footprint_of = |uv: &[Vec2]| {
            let (d1, d2) = (uv[i1] - uv[i0], uv[i2] - uv[i0]);
            let dx = d1 * bx.0 + d2 * bx.1;
            let dy = d1 * by.0 + d2 * by.1;
            dx.abs().max(dy.abs())
        };
        let uv = lerp2(&f.uv0);
        let uv1 = lerp2(&f.uv1);
        let uv_footprint = footprint_of(&f.uv0);
        let object = f.triangle_object[tri];
        let material = f.objects[object as usize].material;
        let base_color = if self.textures.tex_coord(material) == 1 {
            self.textures
                .base_color(material, uv1, footprint_of(&f.uv1))
        } else {
            self.textures.base_color(material, uv, uv_footprint)
        };
        let c = &f.colors;
        let vertex_color = c[i0] * w + c[i1] * u + c[i2] * v;
        let (x, y) = id.raster;
        let geom = Geom {
            p,
            p_object: lerp3(&f.positions_object),
            n,
            ng,
            n_object,
            view,
            facing: n.dot(view).abs(),
            flipped,
            uv,
            uv_footprint,
            uv1,
            footprint: dpdx.length().max(dpdy.length()),
            depth: hit.t,
            world_to_camera: self.camera.world_to_camera,
            pixel: Vec2::new(x as f32 + 0.5, self.settings.height as f32 - y as f32 - 0.5),
            time: f.time,
            frame: self.settings.frame_number,
            object_id: object,
            vertex_color,
            base_color: if base_color.is_finite() {
                base_color
            } else {
                Vec4::ONE
            },
        };
        (geom, (dpdx, dpdy))
    }

    /// The closest hit of an outline probe.
    pub(crate) fn probe(&self, o: Vec3, d: Vec3) -> Option<ProbeHit> {
        let hit = self.accel.closest(&Ray::new(o, d))?;
        Some(self.probe_hit(&hit, d))
    }

    /// The outline probes of sample `id`'s pixel at `radius` pixels: a stencil around the
    /// pixel centre's camera ray, with a rotation hashed from the pixel.
    pub(crate) fn pixel_probes<'c>(
        &self,
        cache: &'c mut PixelProbes,
        id: SampleId,
        radius: f32,
    ) -> &'c [Option<Probe>; outline::PROBES as usize] {
        cache.get(id.pixel, radius, || {
            let (x, y) = id.raster;
            let ray = self.camera.ray(x as f32 + 0.5, y as f32 + 0.5);
            let spin = crate::trace::sampling::hash_rand(
                id.pixel,
                0,
                outline::SPIN_DIMENSION,
                self.settings.seed,
            );
            let mut it = outline::probes(&ray, radius, spin);
            std::array::from_fn(|_| {
                let (o, d) = it.next().unwrap_or((ray.origin, ray.dir));
                Probe {
                    o,
                    d,
                    hit: self.probe(o, d),
                }
            })
        })
    }

    fn probe_hit(&self, hit: &Hit, d: Vec3) -> ProbeHit {
        let f = &self.frame;
        let [i0, i1, i2] = f.triangles[hit.triangle as usize].map(|i| i as usize);
        let n =
            (f.normals[i0] * (1.0 - hit.u - hit.v) + f.normals[i1] * hit.u + f.normals[i2] * hit.v)
                .normalize_or(Vec3::Z);
        let ng = (f.positions[i1] - f.positions[i0]).cross(f.positions[i2] - f.positions[i0]);
        ProbeHit {
            t: hit.t,
            object: f.triangle_object[hit.triangle as usize],
            n: if ng.dot(d) > 0.0 { -n } else { n },
        }
    }

    /// Traces `ray`; on a hit, runs the hit object's graph at `depth` and hands the context,
    /// the machine and the program's beauty output to `f`. `None` on a miss.
    pub(crate) fn shade_ray<R>(
        &self,
        ray: &RayDiff,
        depth: u32,
        id: SampleId,
        machines: &Machines<'a>,
        forced_outline: Option<f32>,
        f: impl FnOnce(&TraceContext<'_, 'a>, &Machine<'a>, Option<usize>) -> R,
    ) -> Option<R> {
        let hit = self.accel.closest(&Ray::new(ray.origin, ray.dir))?;
        Some(self.shade_hit(ray, &hit, depth, id, machines, forced_outline, f))
    }

    #[allow(clippy::too_many_arguments)]
    fn shade_hit<R>(
        &self,
        ray: &RayDiff,
        hit: &Hit,
        depth: u32,
        id: SampleId,
        machines: &Machines<'a>,
        forced_outline: Option<f32>,
        f: impl FnOnce(&TraceContext<'_, 'a>, &Machine<'a>, Option<usize>) -> R,
    ) -> R {
        let (geom, dp) = self.surface(ray, hit, id);
        let program = self.object_program[geom.object_id as usize];
        let ctx = TraceContext::new(self, machines, geom, *ray, dp, depth, id, forced_outline);
        machines.run(depth, program, &ctx, |m| f(&ctx, m, self.beauty[program]))
    }

    /// A background sample next to a silhouette: shaded as the line of the object a probe
    /// sees, so lines extend on both sides of the silhouette.
    fn background_line<R>(
        &self,
        ray: &RayDiff,
        id: SampleId,
        machines: &Machines<'a>,
        f: impl FnOnce(&TraceContext<'_, 'a>, &Machine<'a>, Option<usize>) -> R,
    ) -> Option<R> {
        // Width of the widest line any program asks for is not known before it runs; the
        // default width (1.5 px) is the stencil for background samples.
        let radius = outline::stencil_radius(outline::DEFAULT_WIDTH);
        // Most background pixels are far from any object: the pixel's shared stencil (wide
        // enough to cover every sample's) misses everything and no sample probes on its own.
        let near = {
            let mut cache = machines.probes.borrow_mut();
            let probes = self.pixel_probes(&mut cache, id, outline::gate_radius(radius));
            probes.iter().flatten().any(|p| p.hit.is_some())
        };
        if !near {
            return None;
        }
        let spin = crate::trace::sampling::hash_rand(
            id.pixel,
            id.sample,
            outline::SPIN_DIMENSION,
            self.settings.seed,
        );
        let (hit, o, d) = outline::probes(ray, radius, spin)
            .filter_map(|(o, d)| self.accel.closest(&Ray::new(o, d)).map(|h| (h, o, d)))
            .min_by(|a, b| a.0.t.total_cmp(&b.0.t))?;
        let object = self.frame.triangle_object[hit.triangle as usize];
        let program = self.object_program[object as usize];
        if !self
            .shading
            .program(program)
            .services
            .contains(Service::Outline)
        {
            return None;
        }
        let shifted = RayDiff {
            origin: o,
            dir: d,
            ..*ray
        };
        Some(self.shade_hit(&shifted, &hit, 0, id, machines, Some(1.0), f))
    }

    /// Renders the image.
    pub fn render(&self) -> Result<Image, RenderError> {
        match self.settings.threads {
            Some(n) => {
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(n)
                    .build()
                    .map_err(|e| RenderError::Settings(format!("cannot start {n} threads: {e}")))?;
                Ok(pool.install(|| self.render_tiles()))
            }
            None => Ok(self.render_tiles()),
        }
    }

    fn render_tiles(&self) -> Image {
        let (w, h) = (self.settings.width, self.settings.height);
        let (tx, ty) = (w.div_ceil(TILE), h.div_ceil(TILE));
        let bar = (self.settings.progress && std::io::stderr().is_terminal()).then(|| {
            let b = indicatif::ProgressBar::new((tx * ty) as u64);
            if let Ok(style) = indicatif::ProgressStyle::with_template(
                "{bar:40.cyan/blue} {pos}/{len} tiles  {elapsed_precise}  ETA {eta}",
            ) {
                b.set_style(style);
            }
            b
        });
        let nlayers = self.layers.len() + self.settings.aovs.len();
        let tiles: Vec<(u32, u32, TilePixels)> = (0..tx * ty)
            .into_par_iter()
            .map_init(
                || Machines::new(self.shading, self.settings.max_depth),
                |machines, t| {
                    let (x0, y0) = ((t % tx) * TILE, (t / tx) * TILE);
                    let (beauty, layers) = self.render_tile(machines, x0, y0, nlayers);
                    if let Some(b) = &bar {
                        b.inc(1);
                    }
                    (x0, y0, (beauty, layers))
                },
            )
            .collect();
        if let Some(b) = &bar {
            b.finish_and_clear();
        }
        let area = (w * h) as usize;
        let mut beauty = vec![[0.0; 4]; area];
        let mut planes = vec![vec![[0.0; 4]; area]; nlayers];
        for (x0, y0, (tb, tl)) in tiles {
            let tw = TILE.min(w - x0);
            let th = TILE.min(h - y0);
            for j in 0..th {
                for i in 0..tw {
                    let src = (j * tw + i) as usize;
                    let dst = ((y0 + j) * w + x0 + i) as usize;
                    beauty[dst] = tb[src];
                    for (plane, tile) in planes.iter_mut().zip(&tl) {
                        plane[dst] = tile[src];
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
        Image {
            width: w,
            height: h,
            beauty_name,
            beauty,
            layers: names
                .into_iter()
                .zip(planes)
                .map(|((name, ty), pixels)| Layer { name, ty, pixels })
                .collect(),
        }
    }

    fn render_tile(&self, machines: &Machines<'a>, x0: u32, y0: u32, nlayers: usize) -> TilePixels {
        let (w, h) = (self.settings.width, self.settings.height);
        let tw = TILE.min(w - x0);
        let th = TILE.min(h - y0);
        let n = (tw * th) as usize;
        let mut beauty = vec![[0.0f32; 4]; n];
        let mut layers = vec![vec![[0.0f32; 4]; n]; nlayers];
        let spp = self.spp;
        let inv = 1.0 / spp as f32;
        let nl = self.layers.len();
        let mut aov_sum = vec![Vec4::ZERO; self.settings.aovs.len()];
        let mut outs = vec![Vec4::ZERO; nl];
        for j in 0..th {
            for i in 0..tw {
                let (x, y) = (x0 + i, y0 + j);
                let k = (j * tw + i) as usize;
                let pixel = y * w + x;
                let mut acc = Vec4::ZERO;
                let mut hits = 0u32;
                aov_sum.iter_mut().for_each(|a| *a = Vec4::ZERO);
                let mut first_object: Option<u32> = None;
                for s in 0..spp {
                    let id = SampleId {
                        pixel,
                        sample: s,
                        raster: (x, y),
                    };
                    let off = film_offset(pixel, s, spp, self.settings.seed);
                    let ray = self
                        .camera
                        .ray(x as f32 + 0.5 + off.x, y as f32 + 0.5 + off.y);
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
                    let result = match self.accel.closest(&Ray::new(ray.origin, ray.dir)) {
                        Some(hit) => Some(self.shade_hit(&ray, &hit, 0, id, machines, None, shade)),
                        None if self.outline_anywhere => {
                            self.background_line(&ray, id, machines, shade)
                        }
                        None => None,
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
