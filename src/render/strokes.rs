//! The frame's strokes for the graphs' `strokes(...)` nodes: every style any program asks for
//! is drawn once, before the first hit is shaded, as the camera sees the lines and as each
//! flat mirror in the frame shows them.

use glam::{Vec2, Vec3};

use crate::eval::{Program, Service, Style};
use crate::lines::Coverage;
use crate::lines::Lines;
use crate::lines::Scales;
use crate::lines::Stroke;
use crate::lines::{clear, Lens};
use crate::lines::{Mesh, Viewer};
use crate::math::{surface_luminance, IncidentLight};
use crate::scene::Frame;
use crate::trace::{Accel, Ray};

use super::camera::RasterCamera;
use super::lights::SceneLight;

/// Most mirrors whose reflected lines are drawn (each is one more extraction).
const MAX_MIRRORS: usize = 4;

/// Every style's coverage, direct and in the mirrors, and the direct strokes (for `--svg`).
pub struct FrameStrokes {
    pub styles: Vec<Style>,
    direct: Vec<Coverage>,
    mirrored: Vec<Coverage>,
    pub strokes: Vec<Vec<Stroke>>,
    reach: f32,
    /// The frame's size in pixels.
    size: (f32, f32),
}

/// What the drawing needs from the renderer being set up.
pub struct Setup<'r> {
    pub frame: &'r Frame,
    pub accel: &'r Accel,
    pub camera: &'r RasterCamera,
    pub lights: &'r [SceneLight],
    /// The program of each object.
    pub programs: Vec<&'r Program>,
}

impl FrameStrokes {
    /// The frame's strokes, or `None` when no program asks for any.
    pub fn draw(s: &Setup) -> Option<FrameStrokes> {
        let mut styles: Vec<Style> = Vec::new();
        for p in &s.programs {
            for style in p.styles() {
                if !styles.contains(style) {
                    styles.push(style.clone());
                }
            }
        }
        if styles.is_empty() {
            return None;
        }
        let frame = s.frame;
        let object: Vec<u32> = frame
            .triangle_object
            .iter()
            .map(|&o| frame.objects[o as usize].node)
            .collect();
        let material: Vec<u32> = frame
            .triangle_object
            .iter()
            .map(|&o| frame.objects[o as usize].material.unwrap_or(u32::MAX))
            .collect();
        let mesh = Mesh {
            positions: &frame.positions,
            triangles: &frame.triangles,
            object: &object,
            material: &material,
        };
        let lines = Lines::new(mesh, &styles);
        let cam = s.camera;
        let size = (cam.width, cam.height);
        let (centre, _) = frame.bounds.sphere();
        let depth = cam.depth(centre).max(cam.clip.0.max(1e-6));
        let scales = Scales {
            depth,
            pixel: cam.pixel(depth),
        };
        let light = |p: Vec3, n: Vec3| light_at(s.accel, s.lights, p, n);
        let lens = CameraLens { cam };
        let direct = lines.draw(&lens, s.accel, size, scales, &light);
        // Empty without a mirror: a reflection then reads no lines.
        let mut mirrored: Vec<Coverage> = Vec::new();
        for mirror in mirrors(s).into_iter().take(MAX_MIRRORS) {
            let lens = MirrorLens { cam, mirror, frame };
            let seen = lines.draw(&lens, s.accel, size, scales, &light);
            if mirrored.is_empty() {
                mirrored = seen.coverage;
                continue;
            }
            for (into, from) in mirrored.iter_mut().zip(&seen.coverage) {
                for (a, b) in into.data.iter_mut().zip(&from.data) {
                    *a = a.max(*b);
                }
            }
        }
        let reach = direct
            .strokes
            .iter()
            .flatten()
            .flatten()
            .map(|p| 0.5 * p.width + 1.0)
            .fold(1.0, f32::max);
        Some(FrameStrokes {
            reach,
            size: (size.0 as f32, size.1 as f32),
            styles,
            direct: direct.coverage,
            mirrored,
            strokes: direct.strokes,
        })
    }

    /// Coverage of `style` at raster pixel `(x, y)` (row 0 at the top); `reflected` reads the
    /// lines as the mirrors show them.
    pub fn at(&self, style: &Style, (x, y): (u32, u32), reflected: bool) -> f32 {
        let Some(i) = self.styles.iter().position(|s| s == style) else {
            return 0.0;
        };
        let layer = if reflected {
            &self.mirrored
        } else {
            &self.direct
        };
        layer.get(i).map_or(0.0, |c| c.at(x, y))
    }

    /// Each style's direct strokes under a name saying what it draws (`lines-1-silhouette-
    /// crease`), for the SVG's groups.
    /// Hidden-line styles and strokes wholly outside the frame are left out.
    pub fn groups(self) -> Vec<(String, Vec<Stroke>)> {
        let (w, h) = self.size;
        let inside = |s: &Stroke| {
            s.iter().any(|p| {
                let r = 0.5 * p.width;
                p.p.x + r >= 0.0 && p.p.y + r >= 0.0 && p.p.x - r <= w && p.p.y - r <= h
            })
        };
        self.styles
            .iter()
            .zip(self.strokes.into_iter().map(|mut s| {
                s.retain(inside);
                s
            }))
            .enumerate()
            .filter(|(_, (style, _))| !style.hidden)
            .map(|(i, (style, strokes))| {
                let mut name = format!("lines-{}", i + 1);
                for k in style.kinds.iter() {
                    name.push('-');
                    name.push_str(k.name());
                }
                (name, strokes)
            })
            .collect()
    }

    /// How far from a line's centre its ink reaches, in pixels: half the widest stroke
    /// point plus a pixel of filter.
    pub fn reach(&self) -> f32 {
        self.reach
    }

    /// Whether any style has ink at the pixel, direct.
    pub fn inked(&self, pixel: (u32, u32)) -> bool {
        self.direct.iter().any(|c| c.at(pixel.0, pixel.1) > 0.0)
    }

    /// The most coverage any of `program`'s styles has at the pixel, direct.
    pub fn most(&self, program: &Program, pixel: (u32, u32)) -> f32 {
        if !program.services.contains(Service::Strokes) {
            return 0.0;
        }
        program
            .styles()
            .map(|s| self.at(s, pixel, false))
            .fold(0.0, f32::max)
    }
}

/// Light at a line: the lights' summed luminance, each blocked or not by one shadow ray,
/// clamped to 0..1.
fn light_at(accel: &Accel, lights: &[SceneLight], p: Vec3, n: Vec3) -> f32 {
    let o = p + n * 1e-4;
    let incident = lights.iter().map(|l| {
        let inc = l.incident(p);
        let blocked = match l.sample_point(Vec2::splat(0.5)) {
            Some(at) => !clear(accel, o, at, [u32::MAX; 2]),
            None => accel.occluded(&Ray::new(o, inc.to_light)),
        };
        IncidentLight {
            intensity: inc.intensity,
            to_light: inc.to_light,
            shadow: if blocked { 1.0 } else { 0.0 },
            ambient: false,
            diffuse: true,
        }
    });
    surface_luminance(incident, n, true).clamp(0.0, 1.0)
}

struct CameraLens<'c> {
    cam: &'c RasterCamera,
}

impl Lens for CameraLens<'_> {
    fn viewer(&self) -> Viewer {
        if self.cam.orthographic {
            Viewer::Direction(self.cam.forward)
        } else {
            Viewer::Eye(self.cam.eye)
        }
    }

    fn project(&self, p: Vec3) -> Option<(Vec2, f32)> {
        self.cam.project(p)
    }

    fn pixel(&self, depth: f32) -> f32 {
        self.cam.pixel(depth)
    }

    fn sees(&self, accel: &Accel, p: Vec3, own: [u32; 2]) -> bool {
        clear(accel, self.cam.origin_towards(p), p, own)
    }
}

/// A flat mirror: an object whose graph reflects, all of whose triangles lie in one plane.
struct Mirror {
    object: u32,
    /// A point of the plane and its unit normal, on the camera's side.
    point: Vec3,
    normal: Vec3,
}

impl Mirror {
    fn reflect(&self, p: Vec3) -> Vec3 {
        p - 2.0 * (p - self.point).dot(self.normal) * self.normal
    }
}

/// The frame's flat mirrors, in object order: one pass over the triangles.
fn mirrors(s: &Setup) -> Vec<Mirror> {
    let frame = s.frame;
    let tolerance = 1e-4 * frame.bounds.sphere().1.max(1e-6);
    // Per object: `None` once it cannot be a mirror (it does not reflect, or it is not flat),
    // else the plane of its first triangle with an area.
    let mut planes: Vec<Option<Option<(Vec3, Vec3)>>> = s
        .programs
        .iter()
        .map(|p| p.services.contains(Service::Reflect).then_some(None))
        .collect();
    for (t, &o) in frame.triangles.iter().zip(&frame.triangle_object) {
        let Some(plane) = planes.get_mut(o as usize) else {
            continue;
        };
        let Some(found) = plane else {
            continue;
        };
        let [a, b, c] = t.map(|i| frame.positions[i as usize]);
        match *found {
            None => {
                let m = (b - a).cross(c - a).normalize_or_zero();
                if m != Vec3::ZERO {
                    *found = Some((a, m));
                }
            }
            Some((q, m)) => {
                if [a, b, c].iter().any(|p| (*p - q).dot(m).abs() > tolerance) {
                    *plane = None;
                }
            }
        }
    }
    let eye = s.camera.eye;
    planes
        .into_iter()
        .enumerate()
        .filter_map(|(o, plane)| {
            let (point, m) = plane??;
            let normal = if (eye - point).dot(m) >= 0.0 { m } else { -m };
            Some(Mirror {
                object: o as u32,
                point,
                normal,
            })
        })
        .collect()
}

/// The camera looking through a mirror: lines in front of the mirror, projected where their
/// reflections fall, seen when the ray to the reflection meets the mirror first and the way
/// from the mirror to the line is clear.
struct MirrorLens<'c> {
    cam: &'c RasterCamera,
    mirror: Mirror,
    frame: &'c Frame,
}

impl Lens for MirrorLens<'_> {
    fn viewer(&self) -> Viewer {
        if self.cam.orthographic {
            let d = self.cam.forward;
            Viewer::Direction(d - 2.0 * d.dot(self.mirror.normal) * self.mirror.normal)
        } else {
            Viewer::Eye(self.mirror.reflect(self.cam.eye))
        }
    }

    fn project(&self, p: Vec3) -> Option<(Vec2, f32)> {
        if (p - self.mirror.point).dot(self.mirror.normal) <= 0.0 {
            return None;
        }
        self.cam.project(self.mirror.reflect(p))
    }

    fn pixel(&self, depth: f32) -> f32 {
        self.cam.pixel(depth)
    }

    fn sees(&self, accel: &Accel, p: Vec3, own: [u32; 2]) -> bool {
        let image = self.mirror.reflect(p);
        let from = self.cam.origin_towards(image);
        let d = image - from;
        let length = d.length();
        if length <= 0.0 || !length.is_finite() {
            return false;
        }
        let ray = Ray {
            origin: from,
            dir: d / length,
            tmin: 0.0,
            tmax: length,
        };
        let Some(hit) = accel.closest(&ray) else {
            return false;
        };
        if self.frame.triangle_object[hit.triangle as usize] != self.mirror.object {
            return false;
        }
        let on_mirror = ray.at(hit.t) + self.mirror.normal * (1e-4 * length);
        clear(accel, on_mirror, p, own)
    }
}
