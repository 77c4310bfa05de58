//! The tracer-backed [`ShadingContext`] of one hit: services trace only when a graph asks,
//! and each value is cached for the hit (a graph that calls `shadow()` twice traces once).
//!
//! The context is a [`Tracer`]: one `trace_` method per entry of the `services!` table, and
//! the table's [`ServiceCache`] keeps the values of its `cached` entries. Two caches of another
//! shape stay here: the shadow fraction per light (shared by `luminance`, `shadow` and
//! `specular`) and the reflected hit (every `reflect(output: ...)` of a hit reads one ray).

use std::cell::{Cell, RefCell};

use glam::{Vec2, Vec3, Vec4};

use crate::eval::{
    Geom, Machine, PixelMemo, ServiceCache, ShadingContext, SpecularModel, Style, Tracer,
};
use crate::math::lum_maya;
use crate::math::{specular_term, surface_luminance, IncidentLight};
use crate::scene::LightKind;
use crate::trace::{concentric_disk, hash_rand, CosineHemisphere, Strata};
use crate::trace::{offset_origin, Ray};

use super::camera::RayDiff;
use super::lights::{Incident, SceneLight};
use super::outline;
use super::pixel_ao::{share, Draw, PixelAo};
use super::renderer::Renderer;
use super::reshade::{Key, RayKind, RayTally, TileTape, NONE};
use super::shading::Shading;
use super::surface::ShadowOrigin;
use super::textures::Uvs;

/// Per-thread register files, one set per reflection depth, so a reflected hit can run its
/// own graph while the graph that asked for the reflection is still running.
pub struct Machines<'a> {
    shading: &'a Shading,
    levels: Vec<RefCell<Vec<Option<Machine<'a>>>>>,
    /// The outline probes of the pixel being rendered (see [`PixelProbes`]).
    pub(crate) probes: RefCell<PixelProbes>,
    /// The AO directions of the pixel being rendered, per depth.
    ao: Vec<RefCell<PixelAo>>,
    /// The texture lookups of the pixel being rendered (camera samples only).
    memo: PixelMemo,
    /// The record of the tile being rendered, when the render keeps one (`reshade`).
    pub(crate) tape: RefCell<Option<TileTape>>,
    /// The rays this thread traced since its counts were last taken.
    pub(crate) rays: RayTally,
}

/// One outline probe ray and its closest hit.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Probe {
    pub o: Vec3,
    pub d: Vec3,
    pub hit: Option<outline::ProbeHit>,
}

/// The outline probe stencil of one pixel, traced once from the pixel centre and shared by
/// the pixel's camera samples as a gate: only samples of pixels whose stencil sees a line
/// trace their own stencil, so most pixels trace 4 probes instead of 4 per sample.
/// Keyed by pixel and probe radius.
#[derive(Default)]
pub(crate) struct PixelProbes {
    key: Option<(u32, u32)>,
    probes: [Option<Probe>; outline::PROBES as usize],
    /// The radius the last pixel asked for, until the next pixel takes it as its guess.
    asked: Option<f32>,
    /// Stencils traced since the count was last taken.
    pub(crate) traced: u64,
}

impl PixelProbes {
    /// The probes of `pixel` at `radius` pixels, traced by `trace` unless already known.
    pub(crate) fn get(
        &mut self,
        pixel: u32,
        radius: f32,
        trace: impl FnOnce() -> [Probe; outline::PROBES as usize],
    ) -> &[Option<Probe>; outline::PROBES as usize] {
        self.asked = Some(radius);
        let key = Some((pixel, radius.to_bits()));
        if self.key != key {
            self.traced += 1;
            self.probes = trace().map(Some);
            self.key = key;
        }
        &self.probes
    }

    /// The radius a new pixel's probes will likely be asked at: the one the pixel before
    /// asked at, if it asked. Pixels that ask for none make the next guess nothing.
    pub(crate) fn guess(&mut self) -> Option<f32> {
        self.asked.take()
    }

    /// Keeps `probes` as `pixel`'s at `radius`, traced ahead of the first ask.
    pub(crate) fn put(
        &mut self,
        pixel: u32,
        radius: f32,
        probes: [Probe; outline::PROBES as usize],
    ) {
        self.traced += 1;
        self.probes = probes.map(Some);
        self.key = Some((pixel, radius.to_bits()));
    }
}

impl<'a> Machines<'a> {
    /// Register files for `shading`'s programs at depths `0..=max_depth` (made on first use).
    pub fn new(shading: &'a Shading, max_depth: u32) -> Machines<'a> {
        let n = shading.programs().len();
        Machines {
            shading,
            levels: (0..=max_depth)
                .map(|_| RefCell::new((0..n).map(|_| None).collect()))
                .collect(),
            probes: RefCell::new(PixelProbes::default()),
            ao: (0..=max_depth).map(|_| RefCell::default()).collect(),
            memo: PixelMemo::default(),
            tape: RefCell::new(None),
            rays: RayTally::default(),
        }
    }

    /// Runs program `program` at reflection depth `depth` against `ctx`, then hands the
    /// machine (its outputs) to `f`.
    pub fn run<R>(
        &self,
        depth: u32,
        program: usize,
        ctx: &dyn ShadingContext,
        f: impl FnOnce(&Machine<'a>) -> R,
    ) -> R {
        let mut level = self.levels[depth as usize].borrow_mut();
        let m = level[program].get_or_insert_with(|| self.shading.program(program).machine());
        m.run(ctx);
        f(m)
    }
}

/// Which camera sample a hit belongs to: the key of every random number it draws.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct SampleId {
    /// Row-major raster pixel index.
    pub pixel: u32,
    /// Sample index within the pixel.
    pub sample: u32,
    /// Raster pixel, top-left origin.
    pub raster: (u32, u32),
}

/// Random-number dimensions of each service (they never overlap; depth shifts them all).
mod dim {
    pub const SHADOW: u32 = 1 << 16;
    pub const AO: u32 = 2 << 16;
    pub const BORDER: u32 = 3 << 16;
    pub const OUTLINE: u32 = super::outline::SPIN_DIMENSION;
    pub const PER_LIGHT: u32 = 1 << 10;
    pub const PER_DEPTH: u32 = 1 << 20;
}

/// Lights whose shadow fraction is cached per hit; further lights are traced on every ask.
const CACHED_LIGHTS: usize = 16;

/// Outputs of a reflected hit kept for every `reflect(output: ...)` of the hit that asked.
const REFLECTED_OUTPUTS: usize = 16;

/// The reflected hit as one trace saw it: the program that shaded it (`None`: a miss or the
/// depth limit) and its first outputs, so the reflected `T00`, `sunlight`, ... of a
/// time-lapse water surface all come from one reflection ray.
#[derive(Clone, Copy)]
struct Reflected {
    program: Option<usize>,
    beauty: Option<usize>,
    values: [Vec4; REFLECTED_OUTPUTS],
}

impl Reflected {
    const MISS: Reflected = Reflected {
        program: None,
        beauty: None,
        values: [Vec4::ZERO; REFLECTED_OUTPUTS],
    };
}

/// The shading context of one hit.
pub struct TraceContext<'r, 'a> {
    pub(crate) r: &'r Renderer<'a>,
    pub(crate) machines: &'r Machines<'a>,
    pub(crate) geom: Geom,
    pub(crate) ray: RayDiff,
    /// Surface derivatives per pixel (for reflected ray differentials).
    pub(crate) dpdx: Vec3,
    pub(crate) dpdy: Vec3,
    pub(crate) depth: u32,
    pub(crate) id: SampleId,
    /// `Some(v)`: `outline()` and `strokes()` return `v` without tracing (background samples
    /// next to a line are shaded as the line of the object beside them).
    pub(crate) forced_outline: Option<f32>,
    /// Where shadow and border rays start (the hit on its smooth surface).
    pub(crate) shadow_origin: ShadowOrigin,
    /// The hit's node in the tile's record ([`NONE`]: not recorded).
    pub(crate) node: u32,
    shadows: RefCell<[f32; CACHED_LIGHTS]>,
    reflected: Cell<Option<Reflected>>,
    cache: ServiceCache,
}

impl<'r, 'a> TraceContext<'r, 'a> {
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn new(
        r: &'r Renderer<'a>,
        machines: &'r Machines<'a>,
        geom: Geom,
        ray: RayDiff,
        (dpdx, dpdy): (Vec3, Vec3),
        depth: u32,
        id: SampleId,
        forced_outline: Option<f32>,
    ) -> Self {
        // Until the hit's triangle says otherwise (`Renderer::surface`): the flat hit point.
        let shadow_origin = ShadowOrigin {
            origin: offset_origin(geom.p, geom.ng),
            lifted: false,
        };
        TraceContext {
            r,
            machines,
            geom,
            ray,
            dpdx,
            dpdy,
            depth,
            id,
            forced_outline,
            shadow_origin,
            node: NONE,
            shadows: RefCell::new([f32::NAN; CACHED_LIGHTS]),
            reflected: Cell::new(None),
            cache: ServiceCache::default(),
        }
    }

    /// The hit object's material.
    fn material(&self) -> Option<u32> {
        self.r.frame.objects[self.geom.object_id as usize].material
    }

    /// The hit's uv sets, for material texture lookups.
    fn uvs(&self) -> Uvs {
        let g = &self.geom;
        Uvs {
            uv0: g.uv,
            footprint0: g.uv_footprint,
            uv1: g.uv1,
            footprint1: g.uv1_footprint,
        }
    }

    fn rand2(&self, dimension: u32) -> Vec2 {
        let d = dimension.wrapping_add(self.depth * dim::PER_DEPTH);
        let s = self.r.settings.seed;
        Vec2::new(
            hash_rand(self.id.pixel, self.id.sample, d, s),
            hash_rand(self.id.pixel, self.id.sample, d + 1, s),
        )
    }

    /// Rays this camera sample traces for a service asking for `total` samples per pixel
    /// (see [`share`]).
    fn share(&self, total: u32) -> (u32, u32) {
        share(self.id.sample, self.r.spp, total)
    }

    fn origin(&self) -> Vec3 {
        offset_origin(self.geom.p, self.geom.ng)
    }

    fn incident(&self, l: &SceneLight) -> Incident {
        l.incident(self.geom.p)
    }

    /// Fraction of light `index` blocked at the hit (cached).
    fn light_shadow(&self, index: usize) -> f32 {
        if index < CACHED_LIGHTS {
            let v = self.shadows.borrow()[index];
            if !v.is_nan() {
                return v;
            }
        }
        let v = self
            .machines
            .remember(self.node, Key::LightShadow(index as u32), || {
                self.trace_light_shadow(index)
            });
        if index < CACHED_LIGHTS {
            self.shadows.borrow_mut()[index] = v;
        }
        v
    }

    fn trace_light_shadow(&self, index: usize) -> f32 {
        let light = &self.r.lights[index];
        let inc = self.incident(light);
        let g = &self.geom;
        if inc.intensity == Vec3::ZERO || g.n.dot(inc.to_light) <= 0.0 {
            return 0.0;
        }
        if g.ng.dot(inc.to_light) <= 0.0 && !self.shadow_origin.lifted {
            // The light is behind the flat triangle and no curved surface rises above it:
            // the surface itself blocks it.
            return 1.0;
        }
        let o = self.shadow_origin.origin;
        let accel = &self.r.accel;
        if let SceneLight::Punctual(p) = light {
            if let LightKind::Directional { .. } = p.kind {
                self.machines.rays.add(RayKind::Shadow, 1);
                return accel.occluded(&Ray::new(o, inc.to_light)) as u32 as f32;
            }
        }
        let total = light.samples();
        if total == 1 {
            let Some(q) = light.sample_point(Vec2::splat(0.5)) else {
                return 0.0;
            };
            self.machines.rays.add(RayKind::Shadow, 1);
            return self.segment_blocked(o, q) as u32 as f32;
        }
        let (first, k) = self.share(total);
        let base = dim::SHADOW + index as u32 * dim::PER_LIGHT;
        let strata = Strata::new(total);
        let mut blocked = 0;
        for j in 0..k {
            let jitter = self.rand2(base + 2 * j);
            let u = strata.point(first + j, jitter);
            if let Some(q) = light.sample_point(u) {
                self.machines.rays.add(RayKind::Shadow, 1);
                blocked += self.segment_blocked(o, q) as u32;
            }
        }
        blocked as f32 / k as f32
    }

    fn segment_blocked(&self, o: Vec3, q: Vec3) -> bool {
        let ray = Ray {
            origin: o,
            dir: q - o,
            tmin: 0.0,
            tmax: 1.0 - 1e-4,
        };
        self.r.accel.occluded(&ray)
    }

    fn lights_in(&self, light: Option<u32>) -> std::ops::Range<usize> {
        let n = self.r.lights.len();
        match light {
            None => 0..n,
            Some(i) if (i as usize) < n => i as usize..i as usize + 1,
            Some(_) => 0..0,
        }
    }

    fn occluded(&self, samples: u32, radius: f32) -> f32 {
        let g = &self.geom;
        let o = self.origin();
        let hemisphere = CosineHemisphere::new(g.n);
        let draw = Draw {
            seed: self.r.settings.seed,
            spp: self.r.spp,
            dimension: dim::AO.wrapping_add(self.depth * dim::PER_DEPTH),
        };
        let mut pixel = self.machines.ao[self.depth as usize].borrow_mut();
        let local = pixel.get(self.id.pixel, self.id.sample, samples, draw);
        // Directions below the true surface are blocked by it, without a ray.
        let mut below = 0;
        let rays = local.iter().filter_map(|&l| {
            let dir = hemisphere.turn(l);
            if dir.dot(g.ng) <= 0.0 {
                below += 1;
                return None;
            }
            Some(Ray {
                origin: o,
                dir,
                tmin: 0.0,
                tmax: radius,
            })
        });
        let blocked = rays
            .filter(|r| {
                self.machines.rays.add(RayKind::Ao, 1);
                self.r.accel.occluded(r)
            })
            .count();
        (below + blocked) as f32 / local.len() as f32
    }

    fn eye_visible(&self, radius: f32, samples: u32) -> f32 {
        let cam = &self.r.camera;
        let o = self.shadow_origin.origin;
        let (first, k) = self.share(samples);
        let strata = Strata::new(samples);
        let mut visible = 0;
        for j in 0..k {
            let jitter = self.rand2(dim::BORDER + 2 * j);
            let d = concentric_disk(strata.point(first + j, jitter)) * radius;
            let x = cam.eye + cam.right * d.x + cam.up * d.y;
            self.machines.rays.add(RayKind::Visibility, 1);
            visible += !self.segment_blocked(o, x) as u32;
        }
        visible as f32 / k as f32
    }

    /// The reflected hit, traced on the first ask.
    fn reflected(&self) -> Reflected {
        if let Some(r) = self.reflected.get() {
            return r;
        }
        let r = self.trace_mirror();
        self.reflected.set(Some(r));
        r
    }

    fn trace_mirror(&self) -> Reflected {
        if self.depth >= self.r.settings.max_depth {
            return Reflected::MISS;
        }
        let g = &self.geom;
        let d = self.ray.dir;
        let mut n = g.n;
        let mut r = d - 2.0 * d.dot(n) * n;
        if r.dot(g.ng) <= 0.0 {
            n = g.ng;
            r = d - 2.0 * d.dot(n) * n;
        }
        let mirror = |dd: Vec3| dd - 2.0 * dd.dot(n) * n;
        let ray = RayDiff {
            origin: self.origin(),
            dir: r.normalize_or(n),
            dodx: self.dpdx,
            dody: self.dpdy,
            dddx: mirror(self.ray.dddx),
            dddy: mirror(self.ray.dddy),
        };
        self.r
            .shade_ray(
                &ray,
                (self.depth + 1, self.node),
                self.id,
                self.machines,
                None,
                |ctx, m, beauty| {
                    let program = self.r.object_program[ctx.geom.object_id as usize];
                    let count = self.r.shading.program(program).outputs.len();
                    let mut values = [Vec4::ZERO; REFLECTED_OUTPUTS];
                    for (i, v) in values.iter_mut().enumerate().take(count) {
                        *v = m.output(i);
                    }
                    Reflected {
                        program: Some(program),
                        beauty,
                        values,
                    }
                },
            )
            .unwrap_or(Reflected::MISS)
    }

    fn sees(&self, from: Vec3) -> f32 {
        let g = &self.geom;
        if g.ng.dot(from - g.p) <= 0.0 || g.n.dot(from - g.p) <= 0.0 {
            return 0.0;
        }
        self.machines.rays.add(RayKind::Visibility, 1);
        !self.segment_blocked(self.origin(), from) as u32 as f32
    }

    fn on_line(&self, width: f32) -> f32 {
        let radius = outline::stencil_radius(width);
        let centre = outline::Centre {
            object: self.geom.object_id,
            p: self.geom.p,
            n: self.geom.n,
            ng: self.geom.ng,
        };
        // At the camera, a pixel's shared stencil (wide enough to cover every sample's)
        // rules out lines for most pixels with a quarter of the probe rays.
        let near_line = self.depth != 0 || {
            let mut cache = self.machines.probes.borrow_mut();
            let probes = self
                .r
                .pixel_probes(&mut cache, self.id, outline::gate_radius(radius));
            probes
                .iter()
                .flatten()
                .any(|p| outline::differs(&centre, p.o, p.d, p.hit.as_ref()))
        };
        let on = near_line && {
            let spin = hash_rand(
                self.id.pixel,
                self.id.sample,
                dim::OUTLINE + self.depth * dim::PER_DEPTH,
                self.r.settings.seed,
            );
            outline::probes(&self.ray, radius, spin).any(|(o, d)| {
                self.machines.rays.add(RayKind::Outline, 1);
                let hit = self.r.probe(o, d, self.depth == 0);
                outline::differs(&centre, o, d, hit.as_ref())
            })
        };
        on as u32 as f32
    }
}

impl Tracer for TraceContext<'_, '_> {
    fn geom(&self) -> &Geom {
        &self.geom
    }

    fn pixel_memo(&self) -> Option<(&PixelMemo, u32)> {
        // A reflection's lookups belong to the reflected point, which moves with the sample.
        (self.depth == 0).then_some((&self.machines.memo, self.id.pixel))
    }

    fn cache(&self) -> &ServiceCache {
        &self.cache
    }

    fn trace_luminance(&self, shadows: bool, light: Option<u32>) -> f32 {
        let n = self.geom.n;
        let lights = self.lights_in(light).map(|i| {
            let inc = self.incident(&self.r.lights[i]);
            IncidentLight {
                intensity: inc.intensity,
                to_light: inc.to_light,
                shadow: if shadows { self.light_shadow(i) } else { 0.0 },
                ambient: false,
                diffuse: true,
            }
        });
        surface_luminance(lights, n, shadows)
    }

    fn trace_shadow(&self, light: Option<u32>) -> f32 {
        let n = self.geom.n;
        let (mut sum, mut weight) = (0.0, 0.0);
        for i in self.lights_in(light) {
            let inc = self.incident(&self.r.lights[i]);
            let w = lum_maya(inc.intensity) * n.dot(inc.to_light).max(0.0);
            if w > 0.0 {
                sum += w * self.light_shadow(i);
                weight += w;
            }
        }
        if weight > 0.0 {
            sum / weight
        } else {
            0.0
        }
    }

    fn trace_ao(&self, samples: u32, radius: f32) -> f32 {
        if samples == 0 {
            return 0.0;
        }
        let key = Key::Ao(samples, radius.to_bits());
        self.machines
            .remember(self.node, key, || self.occluded(samples, radius))
    }

    fn trace_reflect(&self, output: Option<&str>) -> Vec3 {
        let r = self.reflected();
        let Some(program) = r.program else {
            return self.r.background();
        };
        // The hit's graph is known only now, so its output is found by name here; a graph
        // has a handful of outputs.
        let outputs = &self.r.shading.program(program).outputs;
        let kept = |i: &usize| *i < REFLECTED_OUTPUTS;
        let index = output
            .and_then(|name| outputs.iter().position(|o| o.name == name))
            .filter(kept)
            .or(r.beauty.filter(kept));
        index.map_or(Vec3::ZERO, |i| r.values[i].truncate())
    }

    fn trace_outline(&self, width: f32) -> f32 {
        if let Some(v) = self.forced_outline {
            return v;
        }
        if width <= 0.0 {
            return 0.0;
        }
        let key = Key::Outline(width.to_bits());
        self.machines
            .remember(self.node, key, || self.on_line(width))
    }

    fn trace_strokes(&self, style: &Style) -> f32 {
        if let Some(v) = self.forced_outline {
            return v;
        }
        let Some(strokes) = &self.r.strokes else {
            return 0.0;
        };
        // Mirrors show the lines once: what a mirror in a mirror shows is not drawn.
        if self.depth > 1 {
            return 0.0;
        }
        strokes.at(style, self.id.raster, self.depth == 1)
    }

    fn trace_border(&self, radius: f32, samples: u32) -> f32 {
        if samples == 0 {
            return 1.0;
        }
        let key = Key::Border(radius.to_bits(), samples);
        self.machines
            .remember(self.node, key, || self.eye_visible(radius, samples))
    }

    fn trace_normalmap(&self) -> Vec3 {
        // The renderer already bent `n` for graphs that use this service (surface.rs).
        self.geom.n
    }

    fn trace_occlusion(&self) -> f32 {
        self.r.textures.occlusion(self.material(), &self.uvs())
    }

    fn trace_emissive(&self) -> Vec3 {
        self.r.textures.emissive(self.material(), &self.uvs())
    }

    fn trace_metallic(&self) -> f32 {
        self.r
            .textures
            .metallic_roughness(self.material(), &self.uvs())
            .0
    }

    fn trace_roughness(&self) -> f32 {
        self.r
            .textures
            .metallic_roughness(self.material(), &self.uvs())
            .1
    }

    fn trace_specular(&self, model: SpecularModel, exponent: f32) -> f32 {
        let g = &self.geom;
        let mut best = 0.0f32;
        for i in 0..self.r.lights.len() {
            let inc = self.incident(&self.r.lights[i]);
            if inc.intensity == Vec3::ZERO {
                continue;
            }
            let t = specular_term(model, g.n, inc.to_light, g.view, exponent);
            if t > best {
                best = best.max(t * (1.0 - self.light_shadow(i)));
            }
        }
        best.clamp(0.0, 1.0)
    }

    fn trace_lightdir(&self, object: bool) -> Vec3 {
        let g = &self.geom;
        let sum: Vec3 = self
            .r
            .lights
            .iter()
            .map(|l| {
                let inc = self.incident(l);
                inc.to_light * lum_maya(inc.intensity)
            })
            .sum();
        let d = sum.normalize_or_zero();
        if !object || d == Vec3::ZERO {
            return d;
        }
        self.r
            .to_object(g.triangle, d, g.n, g.n_object)
            .normalize_or_zero()
    }

    fn trace_seen(&self, from: Vec3) -> f32 {
        let key = Key::Seen(from.to_array().map(f32::to_bits));
        self.machines.remember(self.node, key, || self.sees(from))
    }
}
