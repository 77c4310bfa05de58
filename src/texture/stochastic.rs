//! Histogram-preserving stochastic tiling: a tileable image laid over the plane without a
//! visible repeat (Heitz & Neyret 2018, "High-Performance By-Example Noise using a
//! Histogram-Preserving Blending Operator").
//!
//! **The grid.** The uv plane (image space) is covered by a grid of equilateral triangles,
//! `GRID` triangle rows per image tile. Every grid vertex owns a random translation of the image
//! (a hash of the vertex's integer ids and the seed); a point reads the three patches of its
//! triangle's vertices and blends them with its barycentric weights `w_j`, so every vertex's
//! patch fades out before the next triangle starts and the result is continuous. Patches are
//! translated, never turned or mirrored, so directional marks (hatching strokes) keep their
//! direction.
//!
//! **The blend.** A plain weighted mean of three patches loses contrast in the middle of a
//! triangle (variance `Σ w_j²` of the source's) and ghosts. Instead each channel is blended in
//! a Gaussianised space: `T(v) = Φ^-1(rank(v))`, computed once per texture (ties share their
//! mid rank), makes every channel's histogram a standard normal; there
//! `G = μ + Σ w_j (G_j - μ) / sqrt(Σ w_j²)` keeps mean and variance, and `T^-1` (the source's
//! quantile function, a look-up table) maps the blend back, so the output has the source's
//! histogram everywhere.
//!
//! **Filtering.** The offsets are translations, so every patch is read with the footprint of
//! the lookup: mip level and anisotropic taps as [`Texture::sample`] chooses them. The
//! Gaussianised image has its own box-filtered mip chain. Its coarser levels have a smaller
//! spread `σ_l` than level 0, and the right inverse changes with it (the paper's prefiltering
//! note): a level-0 `T^-1` applied to a blurred level would pull every distant texture towards
//! the source's median instead of its mean. So each level `l` has its own table, the quantile
//! function of the source's own level `l`, read at `Φ((G - μ) / σ_l)`: level 0 is exactly
//! `T^-1`, the 1x1 level is the mean, and a distant stochastic texture converges to the same
//! tone as a repeating one. Trilinear lookups blend and invert on each of the two levels and
//! mix the results; anisotropic taps average the Gaussianised patches before the inversion
//! (slightly less contrast than the exact filtered result along strongly anisotropic
//! footprints, the approximation the paper accepts).

use std::sync::Arc;

use glam::{Vec2, Vec4};

use super::mip::Level;
use super::sample::{bilinear_in, floor, nearest_in, Filter, Plan, Texel};
use super::Texture;
use crate::math::{hash2, unit};

/// Triangle rows per image tile: `2 sqrt(3)`, the paper's value, so a triangle side is about
/// a third of the tile and each patch shows a region well inside one tile.
const GRID: f32 = 3.464_101_6;

/// Entries of each level's inverse table, spanning `z` in `[-Z_RANGE, Z_RANGE]`.
const LUT_SIZE: usize = 256;
const Z_RANGE: f32 = 4.0;

/// How a lookup covers the plane beyond one image.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Tiling {
    /// The image repeats as its wrap modes say ([`Texture::sample`]).
    #[default]
    Repeat,
    /// Histogram-preserving stochastic tiling with this seed ([`Stochastic::sample`]).
    Stochastic { seed: u32 },
}

/// A texture ready for stochastic lookups: the texture and what its lookups need, built once
/// per texture ([`super::TextureCache::stochastic`] keeps one per cached texture).
#[derive(Debug)]
pub struct Stochastic {
    /// The texture itself.
    source: Arc<Texture>,
    /// The Gaussianised image's mip chain (the source's layout) and its texels.
    levels: Vec<Level>,
    gauss: Planes,
    /// Per channel mean of the Gaussianised values (box filtering keeps it on every level).
    mean: Vec4,
    /// Per level, per channel `1 / σ_l` of the Gaussianised values (0 for a constant channel).
    inv_sigma: Vec<Vec4>,
    /// Per level [`LUT_SIZE`] entries: the source level's quantile at `Φ(z_k)`,
    /// `z_k = -Z_RANGE + 2 Z_RANGE k / (LUT_SIZE - 1)`.
    lut: Vec<Vec4>,
    /// Which channels the inversion must read (the rest are copies or constants).
    channels: Channels,
}

/// The Gaussianised texels in only the channels the inversion reads: a lookup's cost is
/// mostly its texel reads, and a grey tone needs one channel of four.
#[derive(Debug)]
enum Planes {
    All(Vec<Vec4>),
    /// (grey, alpha).
    Grey(Vec<Vec2>),
    GreyOpaque(Vec<f32>),
}

/// Shortcuts of the inversion, which dominates the cost of a lookup: tones are grey (one
/// table read gives r, g and b) and usually opaque (alpha constant), strokes are a constant
/// colour with a varying alpha.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Channels {
    /// r, g, b and a each vary on their own.
    All,
    /// r = g = b on every texel; alpha varies.
    Grey,
    /// r = g = b on every texel; alpha is this constant.
    GreyOpaque(f32),
}

impl Stochastic {
    /// Builds the Gaussianised copy and inverse tables of `source` (a sort of each distinct
    /// channel of each level: red and alpha of a grey image).
    pub fn new(source: Arc<Texture>) -> Stochastic {
        let l0 = source.levels[0];
        let base = &source.texels[..(l0.width as usize * l0.height as usize)];
        let grey = base.iter().all(|t| t.x == t.y && t.y == t.z);
        let alpha = base[0].w;
        let channels = match (grey, base.iter().all(|t| t.w == alpha)) {
            (true, true) => Channels::GreyOpaque(alpha),
            (true, false) => Channels::Grey,
            _ => Channels::All,
        };
        // Green and blue of a grey image rank as red does: their sorts are copies.
        let sorted_channels: &[usize] = if grey { &[0, 3] } else { &[0, 1, 2, 3] };
        let mut gauss0 = vec![Vec4::ZERO; base.len()];
        let mut order: Vec<u32> = (0..base.len() as u32).collect();
        for &c in sorted_channels {
            order.sort_unstable_by(|&a, &b| base[a as usize][c].total_cmp(&base[b as usize][c]));
            let n = order.len() as f64;
            let mut start = 0;
            while start < order.len() {
                let v = base[order[start] as usize][c];
                let mut end = start + 1;
                while end < order.len() && base[order[end] as usize][c].total_cmp(&v).is_eq() {
                    end += 1;
                }
                // Ties share their mid rank, so equal texels stay equal.
                let z = inverse_phi((start + end) as f64 / (2.0 * n)) as f32;
                for &i in &order[start..end] {
                    gauss0[i as usize][c] = z;
                }
                start = end;
            }
        }
        if grey {
            for g in &mut gauss0 {
                (g.y, g.z) = (g.x, g.x);
            }
        }
        let mean = gauss0.iter().copied().sum::<Vec4>() / gauss0.len() as f32;
        let gauss = Texture::with_mips(l0.width, l0.height, gauss0);

        let z_of =
            |k: usize| -Z_RANGE as f64 + 2.0 * Z_RANGE as f64 * k as f64 / (LUT_SIZE - 1) as f64;
        let quantiles: Vec<f64> = (0..LUT_SIZE).map(|k| phi(z_of(k))).collect();
        let mut inv_sigma = Vec::with_capacity(source.levels.len());
        let mut lut = vec![Vec4::ZERO; LUT_SIZE * source.levels.len()];
        let (mut sorted, mut knots) = (Vec::new(), Vec::new());
        let gauss_levels = gauss.levels.clone();
        for (l, (src, g)) in source.levels.iter().zip(&gauss.levels).enumerate() {
            let n = src.width as usize * src.height as usize;
            let g_texels = &gauss.texels[g.offset..g.offset + n];
            let var = g_texels
                .iter()
                .map(|&t| (t - mean) * (t - mean))
                .sum::<Vec4>()
                / n as f32;
            inv_sigma.push(Vec4::from_array(var.to_array().map(|v| {
                let s = v.sqrt();
                if s > 1e-6 {
                    1.0 / s
                } else {
                    0.0
                }
            })));
            let s_texels = &source.texels[src.offset..src.offset + n];
            for &c in sorted_channels {
                sorted.clear();
                sorted.extend(s_texels.iter().map(|t| t[c]));
                sorted.sort_unstable_by(f32::total_cmp);
                runs(&sorted, &mut knots);
                // The quantile function through every distinct value at its mid rank (the exact
                // inverse of `T` on level 0), linear in between: continuous, so a blend that
                // falls between two source values reads between them instead of stepping.
                let mut r = 0;
                for (k, &q) in quantiles.iter().enumerate() {
                    while r + 1 < knots.len() && knots[r + 1].0 <= q {
                        r += 1;
                    }
                    let (q0, v0) = knots[r];
                    let value = match knots.get(r + 1) {
                        Some(&(q1, v1)) if q > q0 => v0 + (v1 - v0) * ((q - q0) / (q1 - q0)) as f32,
                        _ => v0,
                    };
                    lut[l * LUT_SIZE + k][c] = value;
                }
            }
            if grey {
                for e in &mut lut[l * LUT_SIZE..(l + 1) * LUT_SIZE] {
                    (e.y, e.z) = (e.x, e.x);
                }
            }
        }
        let texels = gauss.texels;
        let gauss = match channels {
            Channels::All => Planes::All(texels),
            Channels::Grey => Planes::Grey(texels.iter().map(|t| Vec2::new(t.x, t.w)).collect()),
            Channels::GreyOpaque(_) => Planes::GreyOpaque(texels.iter().map(|t| t.x).collect()),
        };
        Stochastic {
            source,
            levels: gauss_levels,
            gauss,
            mean,
            inv_sigma,
            lut,
            channels,
        }
    }

    /// `T_l^-1`: a blended Gaussianised value on level `l` back to the source's values.
    #[inline(always)]
    fn invert(&self, level: usize, g: Vec4) -> Vec4 {
        let z = (g - self.mean) * self.inv_sigma[level];
        let scale = (LUT_SIZE - 1) as f32 / (2.0 * Z_RANGE);
        let x = ((z + Z_RANGE) * scale).clamp(Vec4::ZERO, Vec4::splat((LUT_SIZE - 1) as f32));
        let table = &self.lut[level * LUT_SIZE..(level + 1) * LUT_SIZE];
        let read = |c: usize| {
            let x = x[c];
            let i = (x as usize).min(LUT_SIZE - 2);
            let t = x - i as f32;
            let (a, b) = (table[i][c], table[i + 1][c]);
            a + (b - a) * t
        };
        match self.channels {
            Channels::GreyOpaque(alpha) => {
                let v = read(0);
                Vec4::new(v, v, v, alpha)
            }
            Channels::Grey => {
                let v = read(0);
                Vec4::new(v, v, v, read(3))
            }
            Channels::All => Vec4::new(read(0), read(1), read(2), read(3)),
        }
    }
}

/// The variance-preserving blend of three patch values about the mean `m`.
#[inline(always)]
fn blend<T: Texel>(m: T, g: [T; 3], w: [f32; 3], norm: f32) -> T {
    m + ((g[0] - m) * w[0] + (g[1] - m) * w[1] + (g[2] - m) * w[2]) * norm
}

/// A plane's texel type with its way to and from the four channels the tables hold.
trait Plane: Texel {
    fn narrow(v: Vec4) -> Self;
    fn widen(self) -> Vec4;
}

impl Plane for Vec4 {
    #[inline(always)]
    fn narrow(v: Vec4) -> Vec4 {
        v
    }
    #[inline(always)]
    fn widen(self) -> Vec4 {
        self
    }
}

impl Plane for Vec2 {
    #[inline(always)]
    fn narrow(v: Vec4) -> Vec2 {
        Vec2::new(v.x, v.w)
    }
    #[inline(always)]
    fn widen(self) -> Vec4 {
        Vec4::new(self.x, self.x, self.x, self.y)
    }
}

impl Plane for f32 {
    #[inline(always)]
    fn narrow(v: Vec4) -> f32 {
        v.x
    }
    #[inline(always)]
    fn widen(self) -> Vec4 {
        Vec4::splat(self)
    }
}

/// The distinct values of `sorted` with their mid-rank quantiles `(start + end) / 2n`, into
/// `knots`.
fn runs(sorted: &[f32], knots: &mut Vec<(f64, f32)>) {
    knots.clear();
    let n = sorted.len() as f64;
    let mut start = 0;
    while start < sorted.len() {
        let v = sorted[start];
        let end = start + sorted[start..].partition_point(|x| x.total_cmp(&v).is_le());
        knots.push(((start + end) as f64 / (2.0 * n), v));
        start = end;
    }
}

/// The three patches at image-space point `p`: their translations and barycentric weights.
#[inline(always)]
fn patches(p: Vec2, seed: u32) -> ([Vec2; 3], [f32; 3]) {
    let s = p * GRID;
    // Skew so the triangle grid becomes the unit square grid split along its anti-diagonal.
    let skew = Vec2::new(s.x, -0.577_350_26 * s.x + 1.154_700_5 * s.y);
    let base = Vec2::new(floor(skew.x), floor(skew.y));
    let f = skew - base;
    let (bx, by) = (base.x as i32, base.y as i32);
    let z = 1.0 - f.x - f.y;
    let (w, v) = if z > 0.0 {
        ([z, f.y, f.x], [(bx, by), (bx, by + 1), (bx + 1, by)])
    } else {
        (
            [-z, 1.0 - f.y, 1.0 - f.x],
            [(bx + 1, by + 1), (bx + 1, by), (bx, by + 1)],
        )
    };
    let offset = |(x, y): (i32, i32)| {
        Vec2::new(
            unit(hash2(x, y, seed)),
            unit(hash2(x, y, seed ^ 0x5851_f42d)),
        )
    };
    ([offset(v[0]), offset(v[1]), offset(v[2])], w)
}

impl Stochastic {
    /// The texture this samples.
    pub fn texture(&self) -> &Arc<Texture> {
        &self.source
    }

    /// [`Texture::sample`] with histogram-preserving stochastic tiling instead of repeating:
    /// the image is laid over the plane in randomly translated patches (the module doc), the
    /// same for the same `uv` and `seed` on every thread and run. Both axes tile (there is no
    /// wrap mode); `footprint` and `filter` act as in [`Texture::sample`]. Returns `None` for a
    /// non-finite `uv`.
    pub fn sample(&self, uv: Vec2, footprint: Vec2, filter: Filter, seed: u32) -> Option<Vec4> {
        if !uv.is_finite() {
            return None;
        }
        Some(match &self.gauss {
            Planes::All(t) => self.sample_in(t, uv, footprint, filter, seed),
            Planes::Grey(t) => self.sample_in(t, uv, footprint, filter, seed),
            Planes::GreyOpaque(t) => self.sample_in(t, uv, footprint, filter, seed),
        })
    }

    #[inline(always)]
    fn sample_in<T: Plane>(
        &self,
        texels: &[T],
        uv: Vec2,
        footprint: Vec2,
        filter: Filter,
        seed: u32,
    ) -> Vec4 {
        let p = Vec2::new(uv.x, 1.0 - uv.y);
        let (offsets, w) = patches(p, seed);
        let norm = 1.0 / (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
        let (mean, zero) = (T::narrow(self.mean), T::narrow(Vec4::ZERO));
        let wrap = [super::Wrap::Periodic; 2];
        let on_level = |level: usize, plan: &Plan| {
            let l = &self.levels[level];
            let vals = offsets.map(|o| {
                let mut q = p + o - 0.5 * plan.extent + 0.5 * plan.step;
                if plan.taps == 1 {
                    // The loop's one tap without its division by 1 (the same bits).
                    return zero + bilinear_in(texels, l, q, wrap);
                }
                let mut sum = zero;
                for _ in 0..plan.taps {
                    sum = sum + bilinear_in(texels, l, q, wrap);
                    q += plan.step;
                }
                sum / plan.taps as f32
            });
            self.invert(level, blend(mean, vals, w, norm).widen())
        };
        match filter {
            Filter::Nearest => {
                let l = &self.levels[0];
                let vals = offsets.map(|o| nearest_in(texels, l, p + o, wrap));
                self.invert(0, blend(mean, vals, w, norm).widen())
            }
            Filter::Bilinear => on_level(0, &Plan::single(0.0)),
            Filter::Trilinear => {
                let plan = self.source.plan(footprint.abs());
                let last = self.source.levels.len() - 1;
                let base = floor(plan.lod);
                let i = base as usize;
                if i >= last {
                    on_level(last, &plan)
                } else {
                    let t = plan.lod - base;
                    let fine = on_level(i, &plan);
                    if t == 0.0 {
                        fine
                    } else {
                        fine.lerp(on_level(i + 1, &plan), t)
                    }
                }
            }
        }
    }
}

/// The standard normal CDF, `Φ(z) = erfc(-z / sqrt 2) / 2`.
fn phi(z: f64) -> f64 {
    0.5 * erfc(-z * std::f64::consts::FRAC_1_SQRT_2)
}

/// Complementary error function, fractional error below 1.2e-7 everywhere (Numerical Recipes'
/// Chebyshev fit `erfcc`).
fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let poly = -1.265_512_23
        + t * (1.000_023_68
            + t * (0.374_091_96
                + t * (0.096_784_18
                    + t * (-0.186_288_06
                        + t * (0.278_868_07
                            + t * (-1.135_203_98
                                + t * (1.488_515_87 + t * (-0.822_152_23 + t * 0.170_872_77))))))));
    let r = t * (-z * z + poly).exp();
    if x >= 0.0 {
        r
    } else {
        2.0 - r
    }
}

/// The standard normal quantile `Φ^-1(p)` for `p` in (0, 1), relative error below 1.2e-9
/// (P. J. Acklam's rational approximation).
fn inverse_phi(p: f64) -> f64 {
    const A: [f64; 6] = [
        -3.969_683_028_665_376e1,
        2.209_460_984_245_205e2,
        -2.759_285_104_469_687e2,
        1.383_577_518_672_69e2,
        -3.066_479_806_614_716e1,
        2.506_628_277_459_239,
    ];
    const B: [f64; 5] = [
        -5.447_609_879_822_406e1,
        1.615_858_368_580_409e2,
        -1.556_989_798_598_866e2,
        6.680_131_188_771_972e1,
        -1.328_068_155_288_572e1,
    ];
    const C: [f64; 6] = [
        -7.784_894_002_430_293e-3,
        -3.223_964_580_411_365e-1,
        -2.400_758_277_161_838,
        -2.549_732_539_343_734,
        4.374_664_141_464_968,
        2.938_163_982_698_783,
    ];
    const D: [f64; 4] = [
        7.784_695_709_041_462e-3,
        3.224_671_290_700_398e-1,
        2.445_134_137_142_996,
        3.754_408_661_907_416,
    ];
    let p = p.clamp(1e-12, 1.0 - 1e-12);
    let tail = |q: f64| {
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    };
    const LOW: f64 = 0.02425;
    if p < LOW {
        tail((-2.0 * p.ln()).sqrt())
    } else if p > 1.0 - LOW {
        -tail((-2.0 * (1.0 - p).ln()).sqrt())
    } else {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::super::Wrap;
    use super::*;
    use crate::math::value2_periodic;
    use std::num::NonZeroU32;

    /// A tileable 64x64 test image: red and green seamless value noise (8 texels a cell), blue a
    /// constant 0.2, alpha one sine period across the tile.
    fn noise_tile() -> Texture {
        let n = 64u32;
        let period = NonZeroU32::new(8).unwrap();
        let texels = (0..n * n)
            .map(|i| {
                let p = Vec2::new((i % n) as f32, (i / n) as f32) / 8.0;
                [
                    value2_periodic(p, period, 1),
                    value2_periodic(p, period, 2),
                    0.2,
                    0.5 + 0.5 * (std::f32::consts::TAU * (i % n) as f32 / n as f32).sin(),
                ]
            })
            .collect();
        Texture::from_rgba_f32(n, n, texels).unwrap()
    }

    fn stochastic_tile() -> Stochastic {
        Stochastic::new(Arc::new(noise_tile()))
    }

    fn mean_std(xs: &[f32]) -> (f64, f64) {
        let n = xs.len() as f64;
        let mean = xs.iter().map(|&x| x as f64).sum::<f64>() / n;
        let var = xs.iter().map(|&x| (x as f64 - mean).powi(2)).sum::<f64>() / n;
        (mean, var.sqrt())
    }

    #[test]
    fn normal_quantile_inverts_the_cdf() {
        for k in 1..1000 {
            let p = k as f64 / 1000.0;
            assert!((phi(inverse_phi(p)) - p).abs() < 1e-6, "p = {p}");
        }
        assert!(inverse_phi(0.5).abs() < 1e-9);
        assert!((phi(1.0) - 0.841_344_746).abs() < 1e-7);
    }

    /// The largest change between neighbouring samples `step` apart on a scan of 10 tiles.
    fn largest_step(t: &Stochastic, dir: Vec2, step: f32, stochastic: bool) -> f32 {
        let start = Vec2::new(0.013, 0.37);
        let mut prev: Option<Vec4> = None;
        let mut worst = 0.0f32;
        for k in 0..(10.0 / step) as usize {
            let uv = start + dir * (k as f32 * step);
            let s = if stochastic {
                t.sample(uv, Vec2::ZERO, Filter::Bilinear, 7)
            } else {
                t.texture()
                    .sample(uv, Vec2::ZERO, Filter::Bilinear, [Wrap::Periodic; 2])
            }
            .unwrap();
            if let Some(p) = prev {
                worst = worst.max((s - p).abs().max_element());
            }
            prev = Some(s);
        }
        worst
    }

    /// A scan across many tiles (and so across tile borders, triangle edges and patch
    /// wrap-arounds, in several directions) is continuous: its largest step shrinks with the
    /// step (a seam would jump by the same amount however fine the step), and stays within a
    /// few times the repeating image's (the blend weights change across each triangle).
    #[test]
    fn no_seam() {
        let t = stochastic_tile();
        for dir in [
            Vec2::X,
            Vec2::Y,
            Vec2::new(0.8, 0.6),
            Vec2::new(-0.28, 0.96),
        ] {
            let coarse = largest_step(&t, dir, 1.0 / 2048.0, true);
            let fine = largest_step(&t, dir, 1.0 / 8192.0, true);
            let repeat = largest_step(&t, dir, 1.0 / 2048.0, false);
            assert!(
                fine < 0.4 * coarse && coarse < 6.0 * repeat && coarse < 0.03,
                "direction {dir}: largest step {coarse}, {fine} at a quarter of the step \
                 (repeat {repeat})"
            );
        }
    }

    #[test]
    fn histogram_is_kept() {
        let t = stochastic_tile();
        let n = 64 * 64;
        let source: Vec<Vec4> = (0..n)
            .map(|i| t.texture().texel(0, i % 64, i / 64).unwrap())
            .collect();
        // One sample per texel over 40 x 40 tiles (so about 19 000 patches).
        let side = 64 * 40;
        let mut got: Vec<Vec<f32>> = (0..4).map(|_| Vec::with_capacity(side * side)).collect();
        for y in 0..side {
            for x in 0..side {
                let uv = (Vec2::new(x as f32, y as f32) + 0.5) / 64.0;
                let s = t.sample(uv, Vec2::ZERO, Filter::Nearest, 3).unwrap();
                for (c, g) in got.iter_mut().enumerate() {
                    g.push(s[c]);
                }
            }
        }
        for (c, g) in got.iter().enumerate() {
            let src: Vec<f32> = source.iter().map(|v| v[c]).collect();
            let (sm, ss) = mean_std(&src);
            let (gm, gs) = mean_std(g);
            assert!(
                (gm - sm).abs() < 1.0 / 255.0 && (gs - ss).abs() < 1.0 / 255.0,
                "channel {c}: mean {gm} std {gs}, source mean {sm} std {ss}"
            );
        }
        // A constant channel stays exactly constant.
        assert!(got[2].iter().all(|&b| b == 0.2));
    }

    /// Autocorrelation of `img` (side x side, mean removed) at horizontal and vertical `lag`.
    fn autocorrelation(img: &[f32], side: usize, lag: usize) -> f64 {
        let (mean, std) = mean_std(img);
        let mut sum = 0.0;
        let mut count = 0;
        for y in 0..side - lag {
            for x in 0..side - lag {
                let a = img[y * side + x] as f64 - mean;
                sum += a * (img[y * side + x + lag] as f64 - mean);
                sum += a * (img[(y + lag) * side + x] as f64 - mean);
                count += 2;
            }
        }
        sum / count as f64 / (std * std)
    }

    #[test]
    fn the_repeat_is_gone() {
        let t = stochastic_tile();
        let side = 64 * 12;
        let plane = |stochastic: bool| -> Vec<f32> {
            (0..side * side)
                .map(|i| {
                    let uv = Vec2::new((i % side) as f32 + 0.5, (i / side) as f32 + 0.5) / 64.0;
                    let s = if stochastic {
                        t.sample(uv, Vec2::ZERO, Filter::Bilinear, 11)
                    } else {
                        t.texture()
                            .sample(uv, Vec2::ZERO, Filter::Bilinear, [Wrap::Periodic; 2])
                    };
                    s.unwrap().x
                })
                .collect()
        };
        let repeat = autocorrelation(&plane(false), side, 64);
        assert!(repeat > 0.99, "repeat: {repeat}");
        let stochastic = plane(true);
        for lag in [64, 128, 192] {
            let r = autocorrelation(&stochastic, side, lag);
            assert!(r.abs() < 0.08, "stochastic at lag {lag}: {r}");
        }
    }

    #[test]
    fn same_bytes_at_one_and_two_threads() {
        let render = |threads: usize| -> Vec<u32> {
            use rayon::prelude::*;
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| {
                // Built inside the pool, so the Gaussianisation runs there too.
                let t = stochastic_tile();
                (0..256 * 256)
                    .into_par_iter()
                    .flat_map_iter(|i| {
                        let uv = Vec2::new((i % 256) as f32, (i / 256) as f32) / 37.0;
                        let fp = Vec2::new(0.05, 0.01) * (i % 7) as f32;
                        let s = t.sample(uv, fp, Filter::Trilinear, 5).unwrap();
                        s.to_array().map(f32::to_bits)
                    })
                    .collect()
            })
        };
        assert_eq!(render(1), render(2));
    }

    #[test]
    fn distant_lookups_converge_to_the_mean() {
        let t = stochastic_tile();
        let mean = t
            .texture()
            .texel(t.texture().mip_count() - 1, 0, 0)
            .unwrap();
        let far = t
            .sample(Vec2::new(3.3, -1.7), Vec2::splat(1e9), Filter::Trilinear, 0)
            .unwrap();
        assert!((far - mean).abs().max_element() < 1e-4, "{far} vs {mean}");
        // Halfway down the chain (8x8 texels a pixel) the average tone is the source's, not
        // pulled towards its median.
        let mut sum = Vec4::ZERO;
        let count = 4000;
        for k in 0..count {
            let uv = Vec2::new(k as f32 * 0.618_034, k as f32 * 0.414_214);
            sum += t
                .sample(uv, Vec2::splat(8.0 / 64.0), Filter::Trilinear, 0)
                .unwrap();
        }
        let got = sum / count as f32;
        assert!((got - mean).abs().max_element() < 0.01, "{got} vs {mean}");
    }

    #[test]
    fn seeds_differ_and_repeat() {
        let t = stochastic_tile();
        let uv = Vec2::new(2.31, 0.77);
        let a = t.sample(uv, Vec2::ZERO, Filter::Bilinear, 1);
        assert_eq!(a, t.sample(uv, Vec2::ZERO, Filter::Bilinear, 1));
        assert_ne!(a, t.sample(uv, Vec2::ZERO, Filter::Bilinear, 2));
        assert_eq!(
            t.sample(Vec2::new(f32::NAN, 0.0), Vec2::ZERO, Filter::Bilinear, 1),
            None
        );
    }
}
