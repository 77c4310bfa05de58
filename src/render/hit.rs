//! Tracing one ray and shading its hit with the hit object's graph; outline probes.

use glam::Vec3;

use crate::eval::{Machine, Service};
use crate::trace::{Hit, Ray};

use super::camera::RayDiff;
use super::context::{Machines, PixelProbes, Probe, SampleId, TraceContext};
use super::outline::{self, ProbeHit};
use super::renderer::Renderer;
use super::reshade::{Found, Key, RayKind};

impl<'a> Renderer<'a> {
    /// The closest hit of an outline probe; `camera`: a probe beside a camera ray, which
    /// sees only what lies between the camera's clipping planes.
    pub(crate) fn probe(&self, o: Vec3, d: Vec3, camera: bool) -> Option<ProbeHit> {
        let ray = if camera {
            self.camera.clipped(o, d)
        } else {
            Ray::new(o, d)
        };
        let hit = self.accel.closest(&ray)?;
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
            self.trace_gate(id.pixel, id.raster, radius)
        })
    }

    /// The closest hits of a pixel's camera rays, into `hits`, then the pixel's outline gate
    /// when the thread's previous pixel asked for one, at the radius it asked: traced and
    /// made before any sample is shaded, the gate measured 7 % faster on the bench frame
    /// than traced at its first ask (median of 6 rounds). A pixel that asks at another
    /// radius traces its own gate (see [`PixelProbes`]), so a wrong guess costs rays, never
    /// a different image.
    pub(super) fn camera_hits(
        &self,
        machines: &Machines<'a>,
        (pixel, raster): (u32, (u32, u32)),
        rays: &[RayDiff],
        hits: &mut Vec<Option<Hit>>,
    ) {
        hits.clear();
        // A recorded pixel has its hits, and its shading its traced values: no gate ahead.
        let recorded = machines.recorded_pixel(rays.len(), hits);
        let mut cache = machines.probes.borrow_mut();
        let guess = cache.guess();
        if recorded {
            return;
        }
        hits.extend(
            rays.iter()
                .map(|r| self.accel.closest(&self.camera.clipped(r.origin, r.dir))),
        );
        machines.rays.add(RayKind::Camera, rays.len() as u64);
        machines.record_pixel(hits);
        if let Some(radius) = guess {
            cache.put(pixel, radius, self.trace_gate(pixel, raster, radius));
        }
    }

    /// The gate stencil's rays (origin, direction) of `pixel` at `raster`.
    fn gate_rays(
        &self,
        pixel: u32,
        (x, y): (u32, u32),
        radius: f32,
    ) -> [(Vec3, Vec3); outline::PROBES as usize] {
        let ray = self.camera.ray(x as f32 + 0.5, y as f32 + 0.5);
        let spin = crate::trace::hash_rand(pixel, 0, outline::SPIN_DIMENSION, self.settings.seed);
        let mut it = outline::probes(&ray, radius, spin);
        std::array::from_fn(|_| it.next().unwrap_or((ray.origin, ray.dir)))
    }

    /// The gate of `pixel` at `raster`: each stencil ray with the surface it hit. All probes
    /// are traced, then all their surfaces made, so that one probe's arithmetic overlaps
    /// another's instead of waiting behind its traversal.
    fn trace_gate(
        &self,
        pixel: u32,
        raster: (u32, u32),
        radius: f32,
    ) -> [Probe; outline::PROBES as usize] {
        let rays = self.gate_rays(pixel, raster, radius);
        let hits = rays.map(|(o, d)| self.accel.closest(&self.camera.clipped(o, d)));
        std::array::from_fn(|i| {
            let (o, d) = rays[i];
            Probe {
                o,
                d,
                hit: hits[i].as_ref().map(|h| self.probe_hit(h, d)),
            }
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

    /// Traces `ray` (the reflection of the hit at record node `parent`); on a hit, runs the
    /// hit object's graph at `depth` and hands the context, the machine and the program's
    /// beauty output to `f`. `None` on a miss.
    pub(crate) fn shade_ray<R>(
        &self,
        ray: &RayDiff,
        (depth, parent): (u32, u32),
        id: SampleId,
        machines: &Machines<'a>,
        forced_outline: Option<f32>,
        f: impl FnOnce(&TraceContext<'_, 'a>, &Machine<'a>, Option<usize>) -> R,
    ) -> Option<R> {
        let hit = machines.mirror(parent, || {
            machines.rays.add(RayKind::Mirror, 1);
            self.accel.closest(&Ray::new(ray.origin, ray.dir))
        })?;
        Some(self.shade_hit(ray, &hit, depth, id, machines, forced_outline, f))
    }

    #[allow(clippy::too_many_arguments)]
    pub(super) fn shade_hit<R>(
        &self,
        ray: &RayDiff,
        hit: &Hit,
        depth: u32,
        id: SampleId,
        machines: &Machines<'a>,
        forced_outline: Option<f32>,
        f: impl FnOnce(&TraceContext<'_, 'a>, &Machine<'a>, Option<usize>) -> R,
    ) -> R {
        let (geom, dp, shadow) = self.surface(ray, hit, id.raster);
        let program = self.object_program[geom.object_id as usize];
        let mut ctx = TraceContext::new(self, machines, geom, *ray, dp, depth, id, forced_outline);
        ctx.shadow_origin = shadow;
        ctx.node = machines.open(depth, id.sample);
        machines.run(depth, program, &ctx, |m| f(&ctx, m, self.beauty[program]))
    }

    /// A background sample next to a silhouette: shaded as the line of the object a probe
    /// sees, so lines extend on both sides of the silhouette.
    pub(super) fn background_line<R>(
        &self,
        ray: &RayDiff,
        id: SampleId,
        machines: &Machines<'a>,
        f: impl FnOnce(&TraceContext<'_, 'a>, &Machine<'a>, Option<usize>) -> R,
    ) -> Option<R> {
        let node = machines.open(0, id.sample);
        let (hit, o, d) = machines.probe(node, Key::Line, || self.line_probe(ray, id, machines))?;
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

    /// A background sample under a stroke: the nearest object within the widest stroke's
    /// reach, shaded as full ink, and the stroke's coverage at the pixel (the caller blends
    /// the ink over the background by it, so the fringe of a line is never the object's own
    /// colour).
    pub(super) fn background_stroke<R>(
        &self,
        ray: &RayDiff,
        id: SampleId,
        machines: &Machines<'a>,
        f: impl FnOnce(&TraceContext<'_, 'a>, &Machine<'a>, Option<usize>) -> R,
    ) -> Option<(R, f32)> {
        let strokes = self.strokes.as_ref()?;
        // Most background pixels are under no stroke: nothing to probe for.
        if !strokes.inked(id.raster) {
            return None;
        }
        let reach = strokes.reach();
        let node = machines.open(0, id.sample);
        let (hit, o, d) = machines.probe(node, Key::Stroke(reach.to_bits()), || {
            self.stroke_probe(ray, reach, machines)
        })?;
        let object = self.frame.triangle_object[hit.triangle as usize];
        let program = self.shading.program(self.object_program[object as usize]);
        let c = strokes.most(program, id.raster);
        if c <= 0.0 {
            return None;
        }
        let shifted = RayDiff {
            origin: o,
            dir: d,
            ..*ray
        };
        Some((
            self.shade_hit(&shifted, &hit, 0, id, machines, Some(1.0), f),
            c,
        ))
    }

    /// The closest object a background sample's outline probes find, when its pixel's
    /// shared stencil sees one, with the probe ray (origin, direction) that found it.
    fn line_probe(&self, ray: &RayDiff, id: SampleId, machines: &Machines<'a>) -> Found {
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
        let spin = crate::trace::hash_rand(
            id.pixel,
            id.sample,
            outline::SPIN_DIMENSION,
            self.settings.seed,
        );
        outline::probes(ray, radius, spin)
            .filter_map(|(o, d)| {
                machines.rays.add(RayKind::Background, 1);
                self.accel
                    .closest(&self.camera.clipped(o, d))
                    .map(|h| (h, o, d))
            })
            .min_by(|a, b| a.0.t.total_cmp(&b.0.t))
    }

    /// The nearest object within `reach` pixels of a background sample under a stroke: rings
    /// of 8 probes at radii doubling from one pixel, the first ring that hits anything.
    fn stroke_probe(&self, ray: &RayDiff, reach: f32, machines: &Machines<'a>) -> Found {
        let mut radius = 1.0f32;
        loop {
            let hits = (0..8).filter_map(|k| {
                let (s, c) = (k as f32 * std::f32::consts::FRAC_PI_4).sin_cos();
                let (o, d) = ray.shifted(radius * c, radius * s);
                machines.rays.add(RayKind::Background, 1);
                self.accel
                    .closest(&self.camera.clipped(o, d))
                    .map(|h| (h, o, d))
            });
            if let Some(found) = hits.min_by(|a, b| a.0.t.total_cmp(&b.0.t)) {
                return Some(found);
            }
            if radius >= reach {
                return None;
            }
            radius = (radius * 2.0).min(reach);
        }
    }
}
