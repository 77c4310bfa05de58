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

pub mod glb;

use glam::{Vec2, Vec3};
use std::collections::HashMap;
use std::f32::consts::{PI, TAU};

/// What to build. [`FlowerSpec::new`] checks the ranges, so a spec is always buildable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlowerSpec {
    petals: u32,
    whorls: u32,
    resolution: u32,
    seconds: f32,
}

/// A spec outside the ranges the generator builds.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FlowerError {
    #[error("--petals {0}: a whorl takes 3 to 32 petals")]
    Petals(u32),
    #[error("--whorls {0}: give 1 to 4 whorls")]
    Whorls(u32),
    #[error("--resolution {0}: give 2 to 128 grid steps along and across a petal")]
    Resolution(u32),
    #[error("--seconds {0}: the bloom lasts a positive, finite number of seconds")]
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
        })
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
}

/// A triangle mesh with per-vertex normals and uvs (bottom-left uv origin, as the renderer).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Surface {
    pub positions: Vec<Vec3>,
    pub normals: Vec<Vec3>,
    pub uvs: Vec<Vec2>,
    /// Counter-clockwise seen from the side the normals point to.
    pub triangles: Vec<[u32; 3]>,
}

/// Half the opening angle of a petal's fan outline (the rays from the base to the rim).
const FAN: f32 = 70.0 * PI / 180.0;
/// Width of the flat petal relative to its length.
const WIDTH: f32 = 0.55;
/// Half the width of the petal's base, where it meets the heart (petal lengths).
const BASE: f32 = 0.04;

/// The flat petal at `(u, v)` in petal lengths: `x` across (0 on the mid-rib), `y` along the
/// mid-rib from the base. `v = 1` is the outline: a rounded fan from the base corners round
/// the tip at `(0, 1)`.
pub fn flat_petal(u: f32, v: f32) -> Vec2 {
    let a = (2.0 * u - 1.0) * FAN;
    let rho = a.cos().powf(0.6);
    let rim = Vec2::new(WIDTH * rho * a.sin(), rho * a.cos());
    let base = Vec2::new(BASE * (2.0 * u - 1.0), 0.0);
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
    pose: Pose,
}

fn whorl(spec: &FlowerSpec, w: u32, bloom: f32) -> Whorl {
    let wf = w as f32;
    // Inner whorls lag: bloom^(1 + 0.6 w) is 0 and 1 at the ends and smaller in between.
    let b = bloom.clamp(0.0, 1.0).powf(1.0 + 0.6 * wf);
    let deg = |d: f32| d.to_radians();
    let lerp = |a: f32, z: f32| a + (z - a) * b;
    Whorl {
        length: 1.0 - 0.2 * wf,
        radius: 0.1 * (1.0 - 0.25 * wf),
        height: 0.03 + 0.04 * wf,
        phase: wf * PI / spec.petals as f32,
        pose: Pose {
            theta0: lerp(deg(18.0 - 6.0 * wf), deg(75.0 - 22.0 * wf)),
            theta1: lerp(deg(-15.0 - 5.0 * wf), deg(100.0 - 22.0 * wf)),
            curl: lerp(4.0, 0.6),
            twist: lerp(0.35, 0.05),
        },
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

/// The point of petal `(u, v)` of whorl `wh` at azimuth `phi`: the flat petal laid along a
/// spine that turns from `theta0` to `theta1`, its cross-section curled (and twisted, so
/// neighbouring petals overlap like shingles in the bud) towards the inner side.
fn petal_point(wh: &Whorl, phi: f32, u: f32, v: f32) -> Vec3 {
    let p = &wh.pose;
    let flat = flat_petal(u, v);
    let c = p.theta1 - p.theta0;
    let theta = p.theta0 + c * flat.y;
    let rise = spine(p.theta0, c, flat.y) * wh.length;
    let radial = Vec3::new(phi.cos(), 0.0, phi.sin());
    let t = radial * theta.sin() + Vec3::Y * theta.cos();
    let inner = -radial * theta.cos() + Vec3::Y * theta.sin();
    let side = t.cross(inner);
    let x = flat.x * wh.length;
    let k = p.curl / wh.length;
    let (across, inward) = if k.abs() < 1e-5 {
        (x, 0.0)
    } else {
        ((k * x).sin() / k, (1.0 - (k * x).cos()) / k)
    };
    // A low wave along the rim, so the open petals are not mechanically flat.
    let wave = 0.025 * wh.length * v * v * (TAU * 2.0 * u).sin();
    let base = radial * (wh.radius + rise.x) + Vec3::Y * (wh.height + rise.y);
    base + side * across + inner * (inward - p.twist * x + wave)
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
    let mut s = Surface::default();
    for w in 0..spec.whorls {
        let wh = whorl(spec, w, bloom);
        for k in 0..n {
            let phi = wh.phase + TAU * k as f32 / n as f32;
            let offset = s.positions.len() as u32;
            for j in 0..=res {
                for i in 0..=res {
                    let (u, v) = (i as f32 / res as f32, j as f32 / res as f32);
                    s.positions.push(petal_point(&wh, phi, u, v));
                    s.uvs.push(Vec2::new((k as f32 + u) / n as f32, v));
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

/// The heart: a lathe of [`heart_profile`] with `4 res` segments and `2 res` rows, seam and
/// poles welded so its normals are smooth everywhere; uv `v = 0` (no petal edge).
pub fn heart(spec: &FlowerSpec) -> Surface {
    let seg = 4 * spec.resolution;
    let rows = 2 * spec.resolution;
    let mut s = Surface::default();
    for j in 0..=rows {
        let b = PI * (j as f32 / rows as f32 - 0.5);
        // The poles are points: radius exactly 0, so their vertices weld.
        let p = if j == 0 || j == rows {
            Vec2::new(0.0, heart_profile(b).y)
        } else {
            heart_profile(b)
        };
        for i in 0..=seg {
            // The seam column repeats the first exactly, so welding finds it.
            let a = TAU * (i % seg) as f32 / seg as f32;
            s.positions
                .push(Vec3::new(p.x * a.cos(), p.y, -p.x * a.sin()));
            s.uvs.push(Vec2::new(i as f32 / seg as f32, 0.0));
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
