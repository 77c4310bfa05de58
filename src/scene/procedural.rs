//! Procedural meshes for examples and tests: the same [`Primitive`] type glTF primitives become.
//!
//! All generators produce counter-clockwise outward triangles, unit normals and UVs with a
//! bottom-left origin; they have no material (set one with `Scene::add_object`).

pub mod flower;

use glam::{Mat4, Quat, Vec2, Vec3};

use super::frame::FrameEdits;
use super::mesh::Primitive;

fn primitive(
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    uv: Vec<Vec2>,
    triangles: Vec<[u32; 3]>,
) -> Primitive {
    Primitive {
        positions,
        normals: Some(normals),
        uv0: Some(uv),
        triangles,
        ..Default::default()
    }
}

/// Grid triangles for a `(cols + 1) x (rows + 1)` vertex grid stored row-major, with the
/// winding chosen so that `(u+1 along a row) x (v+1 across rows)` is the front.
fn grid_triangles(cols: u32, rows: u32) -> Vec<[u32; 3]> {
    let stride = cols + 1;
    let mut t = Vec::with_capacity((cols * rows * 2) as usize);
    for r in 0..rows {
        for c in 0..cols {
            let a = r * stride + c;
            let b = a + 1;
            let d = a + stride;
            let e = d + 1;
            t.push([a, b, e]);
            t.push([a, e, d]);
        }
    }
    t
}

/// Refuses a shape whose triangle count is over the budget, before any vertex is made:
/// `shape` with its `subdivisions` (a water surface's `resolution`), `segments`, `rings` and
/// profile length as a recipe gives them (`None` = the recipe's default). Counts follow the
/// generators below.
pub fn check_budget(
    shape: &str,
    subdivisions: Option<u32>,
    segments: Option<u32>,
    rings: Option<u32>,
    profile: usize,
) -> Result<(), crate::budget::OverBudget> {
    use crate::budget::grid_triangles as grid;
    let n = |v: Option<u32>, default: u32, min: u32| u64::from(v.unwrap_or(default).max(min));
    let triangles = match shape {
        "plane" => grid(n(subdivisions, 1, 1), n(subdivisions, 1, 1)),
        "sphere" => grid(n(segments, 48, 3), n(rings, 24, 2)),
        "lathe" => grid(n(segments, 64, 3), profile.saturating_sub(1) as u64),
        "water" => grid(n(subdivisions, 64, 1), n(subdivisions, 64, 1)),
        _ => 0,
    };
    let what = format!("a {shape} of {triangles} triangles");
    crate::budget::check(crate::budget::Limit::Triangles, triangles, what)
}

/// A square in the XZ plane centred at the origin, facing +Y, `size` wide, split into
/// `subdivisions` x `subdivisions` quads (at least 1). `(subdivisions + 1)^2` vertices;
/// uv (0, 0) at (-x, +z) so u follows +X and v follows -Z.
pub fn plane(size: f32, subdivisions: u32) -> Primitive {
    let n = subdivisions.max(1);
    let mut p = Vec::new();
    let mut uv = Vec::new();
    for r in 0..=n {
        for c in 0..=n {
            let (u, v) = (c as f32 / n as f32, r as f32 / n as f32);
            p.push(Vec3::new((u - 0.5) * size, 0.0, (0.5 - v) * size));
            uv.push(Vec2::new(u, v));
        }
    }
    let count = p.len();
    primitive(p, vec![Vec3::Y; count], uv, grid_triangles(n, n))
}

/// An axis-aligned box centred at the origin with edge lengths `size`: 24 vertices (4 per face,
/// so normals are flat), 12 triangles, each face's uv spanning [0, 1]^2.
pub fn cuboid(size: Vec3) -> Primitive {
    let h = 0.5 * size;
    // (normal, u axis, v axis): u x v = normal keeps the winding outward.
    let faces = [
        (Vec3::X, Vec3::NEG_Z, Vec3::Y),
        (Vec3::NEG_X, Vec3::Z, Vec3::Y),
        (Vec3::Y, Vec3::X, Vec3::NEG_Z),
        (Vec3::NEG_Y, Vec3::X, Vec3::Z),
        (Vec3::Z, Vec3::X, Vec3::Y),
        (Vec3::NEG_Z, Vec3::NEG_X, Vec3::Y),
    ];
    let (mut p, mut n, mut uv, mut t) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for (normal, u, v) in faces {
        let base = p.len() as u32;
        for (su, sv) in [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)] {
            let local = normal + (2.0 * su - 1.0) * u + (2.0 * sv - 1.0) * v;
            p.push(local * h);
            n.push(normal);
            uv.push(Vec2::new(su, sv));
        }
        t.push([base, base + 1, base + 2]);
        t.push([base, base + 2, base + 3]);
    }
    primitive(p, n, uv, t)
}

/// A UV sphere of `radius` around the origin: `segments` around Y (at least 3) and `rings`
/// from pole to pole (at least 2). `(segments + 1) * (rings + 1)` vertices (the seam and the
/// poles are duplicated so uv is continuous); u runs around +Y, v from the south pole (0) to
/// the north pole (1). Triangles at the poles with zero area are dropped.
pub fn uv_sphere(radius: f32, segments: u32, rings: u32) -> Primitive {
    let rings = rings.max(2);
    let profile: Vec<Vec2> = (0..=rings)
        .map(|i| {
            let a = std::f32::consts::PI * (i as f32 / rings as f32 - 0.5);
            // cos(+-pi/2) is not exactly 0 in f32: pin the poles onto the axis.
            let r = if i == 0 || i == rings {
                0.0
            } else {
                radius * a.cos()
            };
            Vec2::new(r, radius * a.sin())
        })
        .collect();
    lathe(&profile, segments)
}

/// A surface of revolution around +Y: each profile point is `(radius, height)`, listed from
/// bottom to top (a point with radius 0 closes the surface there). `segments` (at least 3)
/// around; `(segments + 1) * profile.len()` vertices with the seam duplicated.
/// uv: u = angle / 2pi, v = arc length along the profile / total length.
/// Normals are smooth: the profile's 2-D normal (averaged at interior points) rotated around
/// the axis, facing outward for a bottom-to-top profile. Triangles collapsed at the axis are
/// dropped. Profiles with fewer than 2 points give an empty mesh.
pub fn lathe(profile: &[Vec2], segments: u32) -> Primitive {
    let segs = segments.max(3);
    let m = profile.len();
    if m < 2 {
        return primitive(Vec::new(), Vec::new(), Vec::new(), Vec::new());
    }
    let mut arc = vec![0.0f32; m];
    for i in 1..m {
        arc[i] = arc[i - 1] + (profile[i] - profile[i - 1]).length();
    }
    let total = arc[m - 1].max(f32::MIN_POSITIVE);
    // 2-D outward normal of a bottom-to-top segment d = (dr, dh) is (dh, -dr).
    let seg_normal = |i: usize| {
        let d = profile[i + 1] - profile[i];
        Vec2::new(d.y, -d.x).normalize_or_zero()
    };
    let normals2: Vec<Vec2> = (0..m)
        .map(|i| {
            let before = if i > 0 { seg_normal(i - 1) } else { Vec2::ZERO };
            let after = if i + 1 < m { seg_normal(i) } else { Vec2::ZERO };
            let n = before + after;
            // At the axis the surface normal is the axis direction itself.
            if profile[i].x.abs() < 1e-7 {
                Vec2::new(0.0, n.y.signum())
            } else {
                n.normalize_or(Vec2::X)
            }
        })
        .collect();
    let (mut p, mut n, mut uv) = (Vec::new(), Vec::new(), Vec::new());
    for i in 0..m {
        for s in 0..=segs {
            let u = s as f32 / segs as f32;
            // The seam's second copy takes the first's exact position (sin 2pi is not 0 in
            // f32), so the surface is closed there for anything that welds by position.
            let a = std::f32::consts::TAU * (s % segs) as f32 / segs as f32;
            // Angle measured from +Z towards +X, so u increases counter-clockwise seen from +Y.
            let (sin, cos) = a.sin_cos();
            let r = profile[i].x;
            p.push(Vec3::new(r * sin, profile[i].y, r * cos));
            let nn = normals2[i];
            n.push(Vec3::new(nn.x * sin, nn.y, nn.x * cos).normalize_or(Vec3::Y));
            uv.push(Vec2::new(u, arc[i] / total));
        }
    }
    let mut t = grid_triangles(segs, m as u32 - 1);
    t.retain(|&[a, b, c]| {
        let area = (p[b as usize] - p[a as usize]).cross(p[c as usize] - p[a as usize]);
        area.length_squared() > 1e-20
    });
    primitive(p, n, uv, t)
}

/// The profile of a lathe as a smooth curve: a centripetal Catmull-Rom spline through the
/// points, `per_span` points per span (1 keeps the polyline). Centripetal parameterisation,
/// because the uniform one overshoots into loops where points bunch up (a vase's lip); the end
/// tangents mirror the neighbouring point so the curve starts and ends on the profile's own
/// direction. A radius never goes below the axis.
pub fn smooth_profile(points: &[Vec2], per_span: u32) -> Vec<Vec2> {
    let (m, k) = (points.len(), per_span.max(1));
    if m < 3 || k == 1 {
        return points.to_vec();
    }
    let at = |i: isize| -> Vec2 {
        match i {
            -1 => 2.0 * points[0] - points[1],
            i if i as usize >= m => 2.0 * points[m - 1] - points[m - 2],
            i => points[i as usize],
        }
    };
    let mut out = Vec::with_capacity((m - 1) * k as usize + 1);
    for i in 0..m as isize - 1 {
        let p = [at(i - 1), at(i), at(i + 1), at(i + 2)];
        for j in 0..k {
            let q = catmull_rom(p, j as f32 / k as f32);
            out.push(Vec2::new(q.x.max(0.0), q.y));
        }
    }
    out.push(points[m - 1]);
    out
}

/// The point at `u` in [0, 1] between `p[1]` and `p[2]` of a centripetal Catmull-Rom spline
/// (Barry and Goldman's pyramidal form, knots spaced by the square root of the chord length).
fn catmull_rom(p: [Vec2; 4], u: f32) -> Vec2 {
    let knot = |a: Vec2, b: Vec2| a.distance(b).sqrt().max(1e-6);
    let t1 = knot(p[0], p[1]);
    let t2 = t1 + knot(p[1], p[2]);
    let t3 = t2 + knot(p[2], p[3]);
    let t = t1 + (t2 - t1) * u;
    let mix = |a: Vec2, b: Vec2, ta: f32, tb: f32| a + (b - a) * ((t - ta) / (tb - ta));
    let a1 = mix(p[0], p[1], 0.0, t1);
    let a2 = mix(p[1], p[2], t1, t2);
    let a3 = mix(p[2], p[3], t2, t3);
    let b1 = mix(a1, a2, 0.0, t2);
    let b2 = mix(a2, a3, t1, t3);
    mix(b1, b2, t1, t2)
}

/// The height-field proxy of a dynamic painting: a `size.x` by `size.y` grid in the XZ plane
/// (centred, facing +Y) with one vertex per sample of the `width` x `height` grey image
/// `heights` (row 0 = top of the image = far edge, -Z), raised by `depth * height`.
/// uv matches the image (bottom-left origin: row 0 has v = 1). Normals are smooth (from the
/// surface). Returns `None` when `heights.len() != width * height`, a side has fewer than
/// 2 samples, or a height is not finite.
pub fn height_field(
    heights: &[f32],
    width: usize,
    height: usize,
    size: Vec2,
    depth: f32,
) -> Option<Primitive> {
    if width < 2
        || height < 2
        || heights.len() != width * height
        || !heights.iter().all(|h| h.is_finite())
    {
        return None;
    }
    let mut p = Vec::with_capacity(heights.len());
    let mut uv = Vec::with_capacity(heights.len());
    // Build rows bottom (v = 0, +Z) to top so grid_triangles' winding faces +Y.
    for r in 0..height {
        let row = height - 1 - r;
        for c in 0..width {
            let (u, v) = (
                c as f32 / (width - 1) as f32,
                r as f32 / (height - 1) as f32,
            );
            let h = heights[row * width + c];
            p.push(Vec3::new((u - 0.5) * size.x, depth * h, (0.5 - v) * size.y));
            uv.push(Vec2::new(u, v));
        }
    }
    let t = grid_triangles(width as u32 - 1, height as u32 - 1);
    let n = Primitive::smooth_normals(&p, &t);
    Some(primitive(p, n, uv, t))
}

/// One travelling wave of a [`Water`] surface: `amplitude * sin(k (d . (x, z)) - k speed t +
/// phase)` with `k = 2 pi / wavelength` and `d` the unit travel direction in the XZ plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wave {
    pub amplitude: f32,
    pub wavelength: f32,
    /// Unit travel direction `(x, z)`.
    pub direction: Vec2,
    /// Phase speed (scene units per second).
    pub speed: f32,
    /// Phase offset (radians).
    pub phase: f32,
}

impl Wave {
    /// The wave's phase at `(x, z)` and time `t`, and its wavenumber.
    fn phase_at(&self, x: f32, z: f32, t: f32) -> (f32, f32) {
        let k = std::f32::consts::TAU / self.wavelength;
        let along = self.direction.x * x + self.direction.y * z;
        (k * (along - self.speed * t) + self.phase, k)
    }
}

/// A procedural animated height field: a `size.x` by `size.y` grid in the XZ plane (centred,
/// facing +Y, `resolution` quads per side) raised by a sum of travelling waves. Heights and
/// normals are analytic functions of position and time, so any time gives the same surface on
/// any machine run.
///
/// *Painted reflections.* `smear` (0 to 1) takes that fraction of the slope across the line of
/// sight out of the shading normals (the heights are kept): a wave tilting the surface towards
/// or away from the eye stretches a reflection up and down, one tilting it sideways only
/// scatters it into a mosaic. Without the sideways part a reflection is a vertical smear, as
/// painters paint it, and it changes far less from frame to frame. The line of sight runs to
/// `eye` (object space; none: no smear).
///
/// *Floating.* Each [`Floater`] (an object with `float_on` naming this water) rides the
/// surface: raised by the height under it and tilted by the slope there, about that point.
#[derive(Debug, Clone, PartialEq)]
pub struct Water {
    pub size: Vec2,
    pub resolution: u32,
    pub waves: Vec<Wave>,
    /// Fraction of the sideways slope left out of the normals.
    pub smear: f32,
    /// Where the reflections are seen from, in the water's object space.
    pub eye: Option<Vec3>,
    /// The water object's placement (object to world).
    pub placement: Mat4,
    pub floaters: Vec<Floater>,
}

/// An object riding a [`Water`]: its node and its placement at rest.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Floater {
    pub node: u32,
    pub translation: Vec3,
    pub rotation: Quat,
    /// How much of the water's slope tilts it (1: it lies on the surface).
    pub tilt: f32,
}

impl Water {
    /// Still water of `size` with `resolution` quads per side and these waves; no smear, no
    /// floaters, placed at the origin.
    pub fn new(size: Vec2, resolution: u32, waves: Vec<Wave>) -> Water {
        Water {
            size,
            resolution,
            waves,
            smear: 0.0,
            eye: None,
            placement: Mat4::IDENTITY,
            floaters: Vec::new(),
        }
    }

    /// Height at `(x, z)` (object space) and time `t` seconds.
    pub fn height(&self, x: f32, z: f32, t: f32) -> f32 {
        self.waves
            .iter()
            .map(|w| w.amplitude * w.phase_at(x, z, t).0.sin())
            .sum()
    }

    /// `(dh/dx, dh/dz)` at `(x, z)` and time `t`.
    pub fn gradient(&self, x: f32, z: f32, t: f32) -> Vec2 {
        self.waves
            .iter()
            .map(|w| {
                let (p, k) = w.phase_at(x, z, t);
                w.direction * (w.amplitude * k * p.cos())
            })
            .sum()
    }

    /// The unit surface normal `normalize(-dh/dx, 1, -dh/dz)`.
    pub fn normal(&self, x: f32, z: f32, t: f32) -> Vec3 {
        let g = self.gradient(x, z, t);
        Vec3::new(-g.x, 1.0, -g.y).normalize()
    }

    /// The shading normal at `(x, z)`: the analytic one with `smear` of its sideways slope
    /// (across the line of sight to `eye`) taken out.
    pub fn shading_normal(&self, x: f32, z: f32, t: f32) -> Vec3 {
        let g = self.gradient(x, z, t);
        let sight = self
            .eye
            .map(|e| Vec2::new(e.x - x, e.z - z).normalize_or_zero())
            .unwrap_or(Vec2::ZERO);
        let g = if sight == Vec2::ZERO || self.smear == 0.0 {
            g
        } else {
            let along = sight * g.dot(sight);
            along + (g - along) * (1.0 - self.smear.clamp(0.0, 1.0))
        };
        Vec3::new(-g.x, 1.0, -g.y).normalize()
    }

    /// The surface at time `t` into `edits` as mesh `mesh`'s primitive, and every floater's
    /// placement on it.
    pub fn pose(&self, mesh: u32, t: f32, edits: &mut FrameEdits) {
        edits.primitives.push((mesh, self.primitive(t)));
        for f in &self.floaters {
            let e = edits.trs_mut(f.node);
            // A keyed placement (a boat's drift) floats from where its track puts it.
            let (p, r) = (
                e.translation.unwrap_or(f.translation),
                e.rotation.unwrap_or(f.rotation),
            );
            let (translation, rotation) = self.ride(p, r, f.tilt, t);
            e.translation = Some(translation);
            e.rotation = Some(rotation);
        }
    }

    /// Where an object placed at `p` with rotation `r` (world, at rest) lies at time `t`:
    /// raised by the height under it, tilted by `tilt` times the slope about that point.
    pub fn ride(&self, p: Vec3, r: Quat, tilt: f32, t: f32) -> (Vec3, Quat) {
        let local = self.placement.inverse().transform_point3(p);
        let rest = self
            .placement
            .transform_point3(Vec3::new(local.x, 0.0, local.z));
        let surface = self.placement.transform_point3(Vec3::new(
            local.x,
            self.height(local.x, local.z, t),
            local.z,
        ));
        let up = self.placement.transform_vector3(Vec3::Y).normalize();
        let normal = self
            .placement
            .inverse()
            .transpose()
            .transform_vector3(self.normal(local.x, local.z, t))
            .normalize();
        let q = Quat::from_rotation_arc(up, normal);
        let q = Quat::IDENTITY.slerp(q, tilt);
        let raised = p + (surface - rest);
        (surface + q * (raised - surface), q * r)
    }

    /// The surface at time `t`: the vertex layout and uvs of [`plane`], displaced along +Y,
    /// with analytic normals (smeared, see the type).
    pub fn primitive(&self, t: f32) -> Primitive {
        let n = self.resolution.max(1);
        let count = ((n + 1) * (n + 1)) as usize;
        let (mut p, mut normals, mut uv) = (
            Vec::with_capacity(count),
            Vec::with_capacity(count),
            Vec::with_capacity(count),
        );
        for r in 0..=n {
            for c in 0..=n {
                let (u, v) = (c as f32 / n as f32, r as f32 / n as f32);
                let (x, z) = ((u - 0.5) * self.size.x, (0.5 - v) * self.size.y);
                p.push(Vec3::new(x, self.height(x, z, t), z));
                normals.push(self.shading_normal(x, z, t));
                uv.push(Vec2::new(u, v));
            }
        }
        primitive(p, normals, uv, grid_triangles(n, n))
    }
}
