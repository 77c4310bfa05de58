//! A procedural flower for the O'Keeffe shader (seed 002): petals in whorls around a heart,
//! opening from a bud to a flat flower.
//!
//! **Layout.** Each petal is a grid over its own `(u, v)`: `v` runs from 0 at the heart (the
//! petal's narrow base) to 1 at the rim (the whole outline from one base corner round the tip
//! to the other), `u` across the petal. Petal `k` of a whorl of `N` lays its uvs in the strip
//! `u in [k/N, (k+1)/N]`, so one edge map of `N` strips (`shadetree gen edgemap --petals N`)
//! covers every petal, and every whorl reads the same strips. The heart has `v = 0`: the edge
//! term never colours it.
//!
//! **Bloom.** [`petals`] builds the petals at any bloom in `[0, 1]` (0 the closed bud, 1 the
//! open flower): each petal's spine turns from upright to flat, its cross-section uncurls, and
//! the inner whorls open later than the outer. The glTF the generator writes ([`glb`]) stores
//! the bud as the base mesh and the half-open and open flowers as morph targets, blended by
//! [`bloom_weights`] (the quadratic through the three shapes) and animated by a smooth ease.
//!
//! **Forms.** A [`Style`] gives the shape numbers ([`Form`]) after one painting: the outline's
//! breadth and point, ruffles (waves of the rim out of the petal's surface, partly regular,
//! partly crumpled noise, and the same waves in the outline so they show in the silhouette),
//! a smooth V-fold along the mid-rib, side edges rolled back, tips turned back, and per-petal
//! variation of length and azimuth. Every displacement is a smooth function of `(u, v)`, so the
//! petals stay free of creases at a fine grid.
//!
//! **Rim band.** `uv.y` is `v` warped near the rim, `1 - (1 - v)^e(u)` with `e` a smooth noise
//! along the rim, so the shader's edge band (`smoothstep(1 - edgeWidth, 1, uv.y)`) changes width
//! along each petal; `uv.y` stays 0 at the heart and 1 on the outline.
//!
//! **Veins and throat** (`TEXCOORD_1`, the graphs' `uv1()`): `uv1.x = (u - 1/2) * veins`, so
//! veins lie on the integers of `uv1.x` (the mid-rib at 0) and fan out from the base along the
//! petal, as `1 - smoothstep(0, w, abs(fract(uv1.x + 0.5) - 0.5))` draws them; `uv1.y = v`, the
//! unwarped distance out from the heart (0 at the throat, 1 on the rim). The heart, stamens
//! and pistil have `uv1 = (0, 0)`: all throat, no vein.
//!
//! **Inner structure.** [`heart`] is the dome under the petals' bases with the style's stamens
//! (a ring of slender ellipsoids tilted outwards) and pistil (one on the axis), each a welded
//! lathe whose rows are spaced evenly in the normal's angle, so even slender beads are smooth.

pub mod glb;
mod style;

pub use style::{Bead, Form, Inner, Style};

use crate::math::{perlin2, rand01};
use glam::{Quat, Vec2, Vec3};
use std::collections::HashMap;
use std::f32::consts::{PI, TAU};

/// What to build. [`FlowerSpec::new`] checks the ranges, so a spec is always buildable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlowerSpec {
    petals: u32,
    whorls: u32,
    resolution: u32,
    seconds: f32,
    style: Style,
    form: Form,
}

/// A spec outside the ranges the generator builds.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FlowerError {
    #[error("petals {0}: a whorl takes 3 to 32 petals")]
    Petals(u32),
    #[error("whorls {0}: give 1 to 4 whorls")]
    Whorls(u32),
    #[error("resolution {0}: give 2 to 128 grid steps along and across a petal")]
    Resolution(u32),
    #[error("seconds {0}: the bloom lasts a positive, finite number of seconds")]
    Seconds(f32),
}

impl FlowerSpec {
    /// `petals` per whorl, `whorls` rings of petals, `resolution` grid steps along and across
    /// each petal, `seconds` from bud to open flower.
    pub fn new(
        petals: u32,
        whorls: u32,
        resolution: u32,
        seconds: f32,
    ) -> Result<FlowerSpec, FlowerError> {
        if !(3..=32).contains(&petals) {
            return Err(FlowerError::Petals(petals));
        }
        if !(1..=4).contains(&whorls) {
            return Err(FlowerError::Whorls(whorls));
        }
        if !(2..=128).contains(&resolution) {
            return Err(FlowerError::Resolution(resolution));
        }
        if !(seconds.is_finite() && seconds > 0.0) {
            return Err(FlowerError::Seconds(seconds));
        }
        Ok(FlowerSpec {
            petals,
            whorls,
            resolution,
            seconds,
            style: Style::Plain,
            form: *Style::Plain.form(),
        })
    }

    /// The same spec shaped after `style`.
    pub fn with_style(self, style: Style) -> FlowerSpec {
        FlowerSpec {
            style,
            form: *style.form(),
            ..self
        }
    }

    /// The same spec with its form numbers edited (for measuring what one of them does).
    #[cfg(test)]
    fn with_form(self, edit: impl FnOnce(&mut Form)) -> FlowerSpec {
        let mut form = self.form;
        edit(&mut form);
        FlowerSpec { form, ..self }
    }

    pub fn petals(&self) -> u32 {
        self.petals
    }
    pub fn whorls(&self) -> u32 {
        self.whorls
    }
    pub fn resolution(&self) -> u32 {
        self.resolution
    }
    pub fn seconds(&self) -> f32 {
        self.seconds
    }
    pub fn style(&self) -> Style {
        self.style
    }
    pub fn form(&self) -> &Form {
        &self.form
    }
}

/// A triangle mesh with per-vertex normals and uvs (bottom-left uv origin, as the renderer).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Surface {
    pub positions: Vec<Vec3>,
    pub normals: Vec<Vec3>,
    pub uvs: Vec<Vec2>,
    /// The second uv set: veins across, distance out from the heart (see the module docs).
    pub uv1: Vec<Vec2>,
    /// Counter-clockwise seen from the side the normals point to.
    pub triangles: Vec<[u32; 3]>,
}

impl Surface {
    /// The surface as a scene primitive (no material), for a scene built in memory.
    pub fn into_primitive(self) -> crate::scene::Primitive {
        crate::scene::Primitive {
            positions: self.positions,
            normals: Some(self.normals),
            uv0: Some(self.uvs),
            uv1: Some(self.uv1),
            triangles: self.triangles,
            ..Default::default()
        }
    }

    /// Adds `other`'s vertices and triangles after this surface's.
    fn append(&mut self, other: Surface) {
        let offset = self.positions.len() as u32;
        self.positions.extend(other.positions);
        self.normals.extend(other.normals);
        self.uvs.extend(other.uvs);
        self.uv1.extend(other.uv1);
        self.triangles
            .extend(other.triangles.iter().map(|t| t.map(|i| i + offset)));
    }
}

/// The flat petal of the `plain` style at `(u, v)` in petal lengths: `x` across (0 on the
/// mid-rib), `y` along the mid-rib from the base. `v = 1` is the outline: a rounded fan from
/// the base corners round the tip at `(0, 1)`. The edge map (`gen edgemap`) is drawn on it.
pub fn flat_petal(u: f32, v: f32) -> Vec2 {
    outline(Style::Plain.form(), u, v, 0.0)
}

/// The flat petal of `form`: the fan outline `cos(a)^roundness`, a point at the tip, and the
/// ruffles' waves in the outline (phase `phase`) so they reach the silhouette.
fn outline(form: &Form, u: f32, v: f32, phase: f32) -> Vec2 {
    let a = (2.0 * u - 1.0) * form.fan.to_radians();
    let mut rho = a.cos().powf(form.roundness);
    if form.point != 0.0 {
        rho *= 1.0 + form.point * (-(a / 0.3).powi(2)).exp();
    }
    if form.scallop != 0.0 {
        rho *= 1.0 + form.scallop * (TAU * form.ruffle_waves * u + phase + 0.5 * PI).sin();
    }
    let rim = Vec2::new(form.width * rho * a.sin(), rho * a.cos());
    let base = Vec2::new(form.base * (2.0 * u - 1.0), 0.0);
    base.lerp(rim, v)
}

/// The shape of one whorl at one bloom: spine angles (radians from the vertical), the
/// cross-section's curl (per petal length) and twist.
struct Pose {
    theta0: f32,
    theta1: f32,
    curl: f32,
    twist: f32,
}

/// A whorl's size and place: petal length, base radius and height.
struct Whorl {
    length: f32,
    radius: f32,
    height: f32,
    /// Azimuth of the first petal (inner whorls sit between the outer petals).
    phase: f32,
    /// This whorl's own bloom (inner whorls lag), 0 closed to 1 open.
    bloom: f32,
    pose: Pose,
}

fn whorl(spec: &FlowerSpec, w: u32, bloom: f32) -> Whorl {
    let f = spec.form();
    let wf = w as f32;
    // Inner whorls lag: bloom^(1 + 0.6 w) is 0 and 1 at the ends and smaller in between.
    let b = bloom.clamp(0.0, 1.0).powf(1.0 + 0.6 * wf);
    let lerp = |a: f32, z: f32| a + (z - a) * b;
    let angle = |i: usize| {
        lerp(
            (f.bud[i] + f.bud_step[i] * wf).to_radians(),
            (f.open[i] + f.open_step[i] * wf).to_radians(),
        )
    };
    Whorl {
        length: 1.0 - f.length_step * wf,
        radius: 0.1 * (1.0 - 0.25 * wf),
        height: 0.03 + 0.04 * wf,
        phase: wf * PI / spec.petals as f32,
        bloom: b,
        pose: Pose {
            theta0: angle(0),
            theta1: angle(1),
            curl: lerp(f.curl[0], f.curl[1]),
            twist: lerp(f.twist[0], f.twist[1]),
        },
    }
}

/// What makes one petal unlike its neighbours: its length, azimuth and ruffle phase (hashes of
/// its index, so the same petal at every bloom).
struct Petal {
    index: u32,
    scale: f32,
    turn: f32,
    phase: f32,
}

fn petal(form: &Form, index: u32, petals: u32) -> Petal {
    let r = |stream: u32| 2.0 * rand01(index, stream, 0x0f10_3e45) - 1.0;
    Petal {
        index,
        scale: 1.0 + form.jitter * r(1),
        turn: form.jitter * 0.6 * r(2) * PI / petals as f32,
        phase: PI * (r(3) + 1.0),
    }
}

/// `(∫₀ʸ sin θ, ∫₀ʸ cos θ)` for `θ(s) = a + c s`: the spine's radial and vertical rise.
fn spine(a: f32, c: f32, y: f32) -> Vec2 {
    if c.abs() < 1e-4 {
        let m = a + 0.5 * c * y;
        return Vec2::new(y * m.sin(), y * m.cos());
    }
    Vec2::new(
        (a.cos() - (a + c * y).cos()) / c,
        ((a + c * y).sin() - a.sin()) / c,
    )
}

/// Half the width of the mid-rib's fold, in widths of the petal: the fold is the smooth
/// `sqrt(x² + E²) - E`, so it bends over a band rather than at a crease.
const FOLD_ROUND: f32 = 0.15;

/// The point of petal `(u, v)` of whorl `wh` at azimuth `phi`: the flat petal laid along a
/// spine that turns from `theta0` to `theta1`, its cross-section curled (and twisted, so
/// neighbouring petals overlap like shingles in the bud) towards the inner side, then
/// displaced along the inner side by the form's folds, rolls and ruffles.
fn petal_point(form: &Form, wh: &Whorl, pt: &Petal, phi: f32, u: f32, v: f32) -> Vec3 {
    let p = &wh.pose;
    let flat = outline(form, u, v, pt.phase);
    let length = wh.length * pt.scale;
    let c = p.theta1 - p.theta0;
    let theta = p.theta0 + c * flat.y;
    let rise = spine(p.theta0, c, flat.y) * length;
    let radial = Vec3::new(phi.cos(), 0.0, phi.sin());
    let t = radial * theta.sin() + Vec3::Y * theta.cos();
    let inner = -radial * theta.cos() + Vec3::Y * theta.sin();
    let side = t.cross(inner);
    let x = flat.x * length;
    let k = p.curl / length;
    let (across, inward) = if k.abs() < 1e-5 {
        (x, 0.0)
    } else {
        ((k * x).sin() / k, (1.0 - (k * x).cos()) / k)
    };
    // A low wave along the rim, so the open petals are not mechanically flat.
    let wave = form.wave * length * v * v * (TAU * 2.0 * u).sin();
    let shape = length * relief(form, pt, wh.bloom, u, v, flat);
    let base = radial * (wh.radius + rise.x) + Vec3::Y * (wh.height + rise.y);
    base + side * across + inner * (inward - p.twist * x + wave + shape)
}

/// The form's displacement along the petal's inner side, in petal lengths: the V-fold about
/// the mid-rib, the side edges rolled back and the tip turned back (all three growing as the
/// petal opens: in the bud the curl alone rolls it, and a fold on top would crease it), and
/// the ruffles of the rim (growing as it opens too, for the same reason).
fn relief(form: &Form, pt: &Petal, open: f32, u: f32, v: f32, flat: Vec2) -> f32 {
    let xn = flat.x / form.width;
    let fold = form.fold * ((xn * xn + FOLD_ROUND * FOLD_ROUND).sqrt() - FOLD_ROUND) * open;
    let roll = -form.roll * xn.powi(4) * v * open;
    let s = ((flat.y - 0.5) / 0.5).clamp(0.0, 1.0);
    let tip = -form.tip_curl * (s * s * (3.0 - 2.0 * s)).powi(2) * open;
    let ruffle = if form.ruffle == 0.0 {
        0.0
    } else {
        let regular = (TAU * form.ruffle_waves * u + pt.phase).sin();
        let at = Vec2::new(1.3 * form.ruffle_waves * u, 2.0 * v + 5.3 * pt.index as f32);
        let crumpled = perlin2(at, 0x5eed_f10e);
        form.ruffle * v * v * v * open * (regular + form.crumple * crumpled)
    };
    fold + roll + tip + ruffle
}

/// `uv.y` of petal `pt` at `(u, v)`: `v` warped near the rim so the shader's edge band changes
/// width along the rim (see the module docs); 0 and 1 stay where they are.
fn band_v(form: &Form, pt: &Petal, u: f32, v: f32) -> f32 {
    if form.band == 0.0 {
        return v;
    }
    let n = perlin2(Vec2::new(2.5 * u, 3.7 * pt.index as f32 + 0.5), 0xba2d);
    let e = (form.band * (1.5 * n).clamp(-1.0, 1.0)).exp();
    1.0 - (1.0 - v).powf(e)
}

/// A `(res+1) x (res+1)` grid over `(u, v)` in `[0, 1]²`: vertex `i + j (res+1)` at
/// `u = i/res`, `v = j/res`; triangles wound so `∂u × ∂v` is the front.
fn grid(res: u32, offset: u32) -> Vec<[u32; 3]> {
    let n = res + 1;
    let mut tris = Vec::with_capacity((2 * res * res) as usize);
    for j in 0..res {
        for i in 0..res {
            let a = offset + i + j * n;
            let (b, c, d) = (a + 1, a + 1 + n, a + n);
            tris.push([a, b, c]);
            tris.push([a, c, d]);
        }
    }
    tris
}

/// All petals at `bloom` in `[0, 1]` (clamped). Vertex order, uvs and triangles do not depend
/// on the bloom, so shapes at two blooms are morph targets of each other.
pub fn petals(spec: &FlowerSpec, bloom: f32) -> Surface {
    let res = spec.resolution;
    let n = spec.petals;
    let form = spec.form();
    let mut s = Surface::default();
    for w in 0..spec.whorls {
        let wh = whorl(spec, w, bloom);
        for k in 0..n {
            let pt = petal(form, w * n + k, n);
            let phi = wh.phase + TAU * k as f32 / n as f32 + pt.turn;
            let offset = s.positions.len() as u32;
            for j in 0..=res {
                for i in 0..=res {
                    let (u, v) = (i as f32 / res as f32, j as f32 / res as f32);
                    s.positions.push(petal_point(form, &wh, &pt, phi, u, v));
                    s.uvs.push(Vec2::new(
                        (k as f32 + u) / n as f32,
                        band_v(form, &pt, u, v),
                    ));
                    s.uv1.push(Vec2::new((u - 0.5) * form.veins, v));
                }
            }
            s.triangles.extend(grid(res, offset));
        }
    }
    s.normals = smooth_normals(&s.positions, &s.triangles);
    s
}

/// The heart's radius and the heights of its dome above and of its cup below the waist.
const HEART_RADIUS: f32 = 0.13;
const HEART_TOP: f32 = 0.15;
const HEART_BOTTOM: f32 = 0.06;

/// The heart's profile `(radius, height)` at latitude `b` in `[-π/2, π/2]`: two half
/// ellipsoids meeting at the waist, a cup under the petals' bases and a low dome over them.
fn heart_profile(b: f32) -> Vec2 {
    let h = if b < 0.0 { HEART_BOTTOM } else { HEART_TOP };
    Vec2::new(HEART_RADIUS * b.cos(), h * b.sin())
}

/// The heart: a lathe of [`heart_profile`] with `4 res` segments and `2 res` rows, then the
/// style's stamens and pistil; all with uv `v = 0` (no petal edge) and `uv1 = (0, 0)`.
pub fn heart(spec: &FlowerSpec) -> Surface {
    let mut s = lathe(heart_profile, 4 * spec.resolution, 2 * spec.resolution);
    if let Some(inner) = spec.form().inner {
        let seg = spec.resolution.max(8);
        let rows = (spec.resolution / 2).max(8);
        for k in 0..inner.stamens {
            let a = TAU * (k as f32 + 0.5) / inner.stamens as f32;
            s.append(bead(&inner.stamen, a, seg, rows));
        }
        if let Some(p) = &inner.pistil {
            s.append(bead(p, 0.0, seg, rows));
        }
    }
    s
}

/// A lathe of `profile(b)` (radius, height) over latitudes `b` in `[-π/2, π/2]` with `seg`
/// segments and `rows` rows, seam and poles welded so its normals are smooth everywhere.
fn lathe(profile: impl Fn(f32) -> Vec2, seg: u32, rows: u32) -> Surface {
    let mut s = Surface::default();
    for j in 0..=rows {
        let b = PI * (j as f32 / rows as f32 - 0.5);
        // The poles are points: radius exactly 0, so their vertices weld.
        let p = if j == 0 || j == rows {
            Vec2::new(0.0, profile(b).y)
        } else {
            profile(b)
        };
        for i in 0..=seg {
            // The seam column repeats the first exactly, so welding finds it.
            let a = TAU * (i % seg) as f32 / seg as f32;
            s.positions
                .push(Vec3::new(p.x * a.cos(), p.y, -p.x * a.sin()));
            s.uvs.push(Vec2::new(i as f32 / seg as f32, 0.0));
            s.uv1.push(Vec2::ZERO);
        }
    }
    let n = seg + 1;
    for j in 0..rows {
        for i in 0..seg {
            let a = i + j * n;
            let (b, c, d) = (a + 1, a + 1 + n, a + n);
            s.triangles.push([a, b, c]);
            s.triangles.push([a, c, d]);
        }
    }
    // The pole rows are single points: drop the triangles that collapse onto them.
    let pos = &s.positions;
    s.triangles.retain(|t| {
        let [a, b, c] = t.map(|i| pos[i as usize]);
        (b - a).cross(c - a).length_squared() > 0.0
    });
    s.normals = welded(&s.positions, &smooth_normals(&s.positions, &s.triangles));
    s
}

/// The ellipse of half axes `r` (across) and `h` (along) at normal angle `b`: the point whose
/// normal makes the angle `b` with the equator, so rows evenly spaced in `b` turn the normal
/// by equal steps even at the tips of a slender bead.
fn ellipse_by_normal(r: f32, h: f32, b: f32) -> Vec2 {
    let (c, s) = (b.cos(), b.sin());
    let d = (r * r * c * c + h * h * s * s).sqrt();
    Vec2::new(r * r * c / d, h * h * s / d)
}

/// A stamen or pistil: an ellipsoid whose lower end sits at the bead's place at azimuth `a`,
/// its long axis tilted outwards.
fn bead(b: &Bead, a: f32, seg: u32, rows: u32) -> Surface {
    let (r, h) = (0.5 * b.thickness, 0.5 * b.length);
    let mut s = lathe(|t| ellipse_by_normal(r, h, t), seg, rows);
    let radial = Vec3::new(a.cos(), 0.0, a.sin());
    let tilt = b.tilt.to_radians();
    let axis = radial * tilt.sin() + Vec3::Y * tilt.cos();
    let turn = Quat::from_rotation_arc(Vec3::Y, axis);
    let centre = radial * b.radius + Vec3::Y * b.height + axis * h;
    for p in &mut s.positions {
        *p = centre + turn * *p;
    }
    for n in &mut s.normals {
        *n = turn * *n;
    }
    s
}

/// Area-weighted smooth vertex normals (the sum of the adjacent faces' cross products).
pub fn smooth_normals(positions: &[Vec3], triangles: &[[u32; 3]]) -> Vec<Vec3> {
    let mut sums = vec![Vec3::ZERO; positions.len()];
    for t in triangles {
        let [a, b, c] = t.map(|i| i as usize);
        let face = (positions[b] - positions[a]).cross(positions[c] - positions[a]);
        for i in [a, b, c] {
            sums[i] += face;
        }
    }
    sums.into_iter().map(|n| n.normalize_or(Vec3::Y)).collect()
}

/// Normals averaged over vertices at the same place (a lathe's seam and poles), so a
/// duplicated vertex does not show as a crease.
fn welded(positions: &[Vec3], normals: &[Vec3]) -> Vec<Vec3> {
    // Adding zero turns -0.0 into 0.0, so a pole's vertices share one key.
    let key = |p: Vec3| (p + Vec3::ZERO).to_array().map(f32::to_bits);
    let mut sums: HashMap<[u32; 3], Vec3> = HashMap::new();
    for (p, n) in positions.iter().zip(normals) {
        *sums.entry(key(*p)).or_default() += *n;
    }
    positions
        .iter()
        .map(|p| sums[&key(*p)].normalize_or(Vec3::Y))
        .collect()
}

/// How far the bloom has come at `time` seconds: 0 before the start, 1 after `seconds`, an
/// ease (smoothstep) between, so the petals start and stop without a jolt.
pub fn bloom_at(spec: &FlowerSpec, time: f32) -> f32 {
    let x = (time / spec.seconds).clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}

/// Morph weights `[half-open, open]` over the bud for bloom `b`: the Lagrange quadratic through
/// the bud (b = 0), the half-open flower (b = 1/2) and the open flower (b = 1), so each vertex
/// follows a smooth curve through the three shapes rather than a straight chord.
pub fn bloom_weights(b: f32) -> [f32; 2] {
    [4.0 * b * (1.0 - b), b * (2.0 * b - 1.0)]
}

/// d/db of [`bloom_weights`].
pub fn bloom_weights_slope(b: f32) -> [f32; 2] {
    [4.0 - 8.0 * b, 4.0 * b - 1.0]
}

/// d/dt of [`bloom_at`].
pub fn bloom_rate(spec: &FlowerSpec, time: f32) -> f32 {
    let x = time / spec.seconds;
    if !(0.0..=1.0).contains(&x) {
        return 0.0;
    }
    6.0 * x * (1.0 - x) / spec.seconds
}

#[cfg(test)]
mod tests;
