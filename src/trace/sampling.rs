//! Deterministic, index-derived random numbers and the sample warps the renderer needs.
//!
//! Every random number is a pure function of (pixel, sample, dimension, seed), so images are
//! identical at any thread count and any tile order; there is no generator state to share.

use glam::{Vec2, Vec3};

/// One round of the PCG-RXS-M-XS 32-bit output permutation (Jarzynski & Olano, "Hash
/// Functions for GPU Rendering", JCGT 2020: the best quality/speed trade-off among the 32-bit
/// hashes they tested).
#[inline(always)]
fn pcg_hash(x: u32) -> u32 {
    let state = x.wrapping_mul(747_796_405).wrapping_add(2_891_336_453);
    let word = ((state >> ((state >> 28) + 4)) ^ state).wrapping_mul(277_803_737);
    (word >> 22) ^ word
}

/// A uniform number in `[0, 1)` derived only from its indices.
///
/// The four inputs are chained through [`pcg_hash`] (each input is XORed into the hash of
/// the previous ones, the scheme of nested hashing in Jarzynski & Olano), so changing any one
/// of them decorrelates the result. The top 24 bits become the mantissa, which keeps the
/// result exactly representable and strictly below 1.
pub fn hash_rand(pixel: u32, sample: u32, dimension: u32, seed: u32) -> f32 {
    rand_hashed(pixel, sample, dimension, pcg_hash(seed))
}

/// [`hash_rand`] with the seed's hash made by the caller.
#[inline(always)]
fn rand_hashed(pixel: u32, sample: u32, dimension: u32, hashed_seed: u32) -> f32 {
    let h = pcg_hash(pixel ^ pcg_hash(sample ^ pcg_hash(dimension ^ hashed_seed)));
    (h >> 8) as f32 * (1.0 / 16_777_216.0)
}

/// `count` jittered-stratified points in the unit square: the square is cut into a
/// `cols x rows` grid (`cols = ceil(sqrt(count))`), sample `index` takes cell `index` in
/// row-major order and is placed inside it by a jitter in `[0,1)^2`. With `count` a perfect
/// square every cell holds exactly one sample. The grid is worked out once per service call,
/// not once per sample.
#[derive(Clone, Copy, Debug)]
pub struct Strata {
    count: u32,
    cols: u32,
    rows: u32,
}

impl Strata {
    pub fn new(count: u32) -> Strata {
        let count = count.max(1);
        let cols = (count as f32).sqrt().ceil().max(1.0) as u32;
        Strata {
            count,
            cols,
            rows: count.div_ceil(cols),
        }
    }

    /// Sample `index` (taken modulo the count) placed in its cell by `jitter`.
    #[inline]
    pub fn point(self, index: u32, jitter: Vec2) -> Vec2 {
        let cell = index % self.count;
        let (cx, cy) = (cell % self.cols, cell / self.cols);
        Vec2::new(
            (cx as f32 + jitter.x) / self.cols as f32,
            (cy as f32 + jitter.y) / self.rows as f32,
        )
    }

    /// [`Strata::point`] of each lane, the same bits (`(x, y)` as lanes).
    #[inline(always)]
    pub fn point_lanes(
        self,
        index: &[u32; LANES],
        jitter_x: &[f32; LANES],
        jitter_y: &[f32; LANES],
    ) -> ([f32; LANES], [f32; LANES]) {
        // Cells first: integer division has no vector form.
        let mut cell = [(0.0, 0.0); LANES];
        for (c, &index) in cell.iter_mut().zip(index) {
            *c = self.cell(index);
        }
        self.in_cells(&cell, jitter_x, jitter_y)
    }

    /// The cell `(column, row)` sample `index` (modulo the count) takes, as floats: made once
    /// per sample index by callers that place many points in the same cells.
    #[inline(always)]
    pub fn cell(self, index: u32) -> (f32, f32) {
        let i = index % self.count;
        ((i % self.cols) as f32, (i / self.cols) as f32)
    }

    /// Each lane's point placed in its `cell` (see [`Strata::cell`]) by its jitter: the bits
    /// of [`Strata::point`].
    #[inline(always)]
    pub fn in_cells(
        self,
        cell: &[(f32, f32); LANES],
        jitter_x: &[f32; LANES],
        jitter_y: &[f32; LANES],
    ) -> ([f32; LANES], [f32; LANES]) {
        let (cols, rows) = (self.cols as f32, self.rows as f32);
        let (mut x, mut y) = ([0.0; LANES], [0.0; LANES]);
        for i in 0..LANES {
            x[i] = (cell[i].0 + jitter_x[i]) / cols;
            y[i] = (cell[i].1 + jitter_y[i]) / rows;
        }
        (x, y)
    }
}

/// Two unit vectors `(t, b)` with `(t, b, n)` a right-handed orthonormal frame, for a unit `n`.
/// Branch-free and continuous except across `n.z = 0`'s sign flip: Duff et al., "Building an
/// Orthonormal Basis, Revisited", JCGT 2017 (glam implements exactly that method).
pub fn orthonormal_basis(n: Vec3) -> (Vec3, Vec3) {
    n.any_orthonormal_pair()
}

/// Shirley-Chiu concentric map of `u` in `[0,1)^2` onto the unit disk: area-preserving and
/// low-distortion, so stratification of `u` survives.
#[inline(always)]
pub fn concentric_disk(u: Vec2) -> Vec2 {
    let a = 2.0 * u - Vec2::ONE;
    // The angle is pi/4 * q for |q| <= 1 off one of the axes, so only sin and cos on
    // [-pi/4, pi/4] are needed: short polynomials, the same bits on every CPU (a libm's
    // `sinf` may differ between machines and FMA variants) and no call per sample. Which
    // axis is major is a coin flip per sample, so it selects operands instead of branching
    // (and a loop of these, see `lift_lanes`, is vector code); so does the centre, where
    // `q / r` is NaN.
    let x_major = a.x.abs() > a.y.abs();
    let (r, q) = if x_major { (a.x, a.y) } else { (a.y, a.x) };
    let (s, c) = sin_cos_quarter(std::f32::consts::FRAC_PI_4 * (q / r));
    // Off the y axis phi = pi/2 - x: cos phi = sin x, sin phi = cos x.
    let (cos, sin) = if x_major { (c, s) } else { (s, c) };
    if a == Vec2::ZERO {
        Vec2::ZERO
    } else {
        r * Vec2::new(cos, sin)
    }
}

/// `(sin x, cos x)` for `|x| <= pi/4`: Taylor series to x^9 and x^10, whose remainders
/// (below 2e-9) are far under half an `f32` ulp of the results.
#[inline(always)]
pub fn sin_cos_quarter(x: f32) -> (f32, f32) {
    let x2 = x * x;
    let sin = x
        * (1.0
            + x2 * (-1.0 / 6.0
                + x2 * (1.0 / 120.0 + x2 * (-1.0 / 5040.0 + x2 * (1.0 / 362_880.0)))));
    let cos = 1.0
        + x2 * (-0.5
            + x2 * (1.0 / 24.0
                + x2 * (-1.0 / 720.0 + x2 * (1.0 / 40_320.0 + x2 * (-1.0 / 3_628_800.0)))));
    (sin, cos)
}

/// A point on the disk of `radius` centred at `center` with unit normal `normal`, uniform in
/// area (disk area lights, the O'Keeffe eye disk).
pub fn disk_point(center: Vec3, normal: Vec3, radius: f32, u: Vec2) -> Vec3 {
    let d = concentric_disk(u) * radius;
    let (t, b) = orthonormal_basis(normal);
    center + t * d.x + b * d.y
}

/// Unit directions in the hemisphere around a unit normal `n`, with density
/// `cos(theta) / pi` (Malley's method: lift a concentric disk sample). Never below the
/// tangent plane: the normal component is at least 0. The frame is built once per hit, not
/// once per direction.
#[derive(Clone, Copy, Debug)]
pub struct CosineHemisphere {
    t: Vec3,
    b: Vec3,
    n: Vec3,
}

impl CosineHemisphere {
    pub fn new(n: Vec3) -> CosineHemisphere {
        let (t, b) = orthonormal_basis(n);
        CosineHemisphere { t, b, n }
    }

    /// The direction for `u` in `[0,1)^2`.
    #[inline]
    pub fn sample(&self, u: Vec2) -> Vec3 {
        self.turn(lift(u))
    }

    /// A direction of the hemisphere around +Z (see [`lift`]) turned into this frame;
    /// normalised again, as rounding leaves it slightly off unit length.
    #[inline]
    pub fn turn(&self, l: Vec3) -> Vec3 {
        (self.t * l.x + self.b * l.y + self.n * l.z).normalize()
    }
}

/// The cosine-weighted direction of `u` in the hemisphere around +Z: its concentric disk
/// point lifted onto the unit sphere. It does not depend on the surface, so a pixel's
/// directions can be made before any of its samples is shaded.
#[inline(always)]
pub fn lift(u: Vec2) -> Vec3 {
    let d = concentric_disk(u);
    Vec3::new(d.x, d.y, (1.0 - d.length_squared()).max(0.0).sqrt())
}

/// Directions computed together by [`lift_lanes`].
pub const LANES: usize = 8;

/// The stratum index, sample and first random dimension of each of [`LANES`] directions.
pub struct LaneDraws {
    pub stratum: [u32; LANES],
    pub sample: [u32; LANES],
    pub dimension: [u32; LANES],
}

/// `lift(strata.point(stratum, u))` with `u = (hash_rand(pixel, sample, dimension, seed),
/// hash_rand(.., dimension + 1, ..))` for each lane of `draws`, bit for bit, as vector
/// code (see [`vectorised`]; AVX2 has the lane-wise integer multiplies and variable shifts
/// the hash needs, which SSE2 lacks).
pub fn lift_lanes(pixel: u32, seed: u32, strata: Strata, draws: &LaneDraws) -> [Vec3; LANES] {
    vectorised(
        #[inline(always)]
        || lift_lanes_with(pixel, seed, strata, draws),
    )
}

/// `f` compiled for AVX2 where the CPU has it (the loops over lanes it inlines become
/// 8-wide vector code), else as it is. `f` must be an `#[inline(always)]` closure: a
/// closure compiled apart keeps the caller's instruction set. IEEE arithmetic rounds the
/// same in a vector lane as in a scalar register and no fused multiply-add is enabled, so
/// `f` gives the same bits either way.
#[inline(always)]
pub fn vectorised<R>(f: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    if is_x86_feature_detected!("avx2") {
        #[target_feature(enable = "avx2")]
        unsafe fn avx2<R>(f: impl FnOnce() -> R) -> R {
            f()
        }
        // SAFETY: the CPU has AVX2.
        return unsafe { avx2(f) };
    }
    f()
}

/// [`hash_rand`] of each lane, the same bits.
#[inline(always)]
pub fn hash_rand_lanes(
    pixel: u32,
    sample: &[u32; LANES],
    dimension: &[u32; LANES],
    seed: u32,
) -> [f32; LANES] {
    let hashed = pcg_hash(seed);
    let mut out = [0.0; LANES];
    for i in 0..LANES {
        out[i] = rand_hashed(pixel, sample[i], dimension[i], hashed);
    }
    out
}

/// [`hash_rand`] of each lane, each with its own pixel and sample, the same bits.
#[inline(always)]
pub fn hash_rand_pixels(
    pixel: &[u32; LANES],
    sample: &[u32; LANES],
    dimension: u32,
    seed: u32,
) -> [f32; LANES] {
    let hashed = pcg_hash(seed);
    let mut out = [0.0; LANES];
    for i in 0..LANES {
        out[i] = rand_hashed(pixel[i], sample[i], dimension, hashed);
    }
    out
}

#[inline(always)]
fn lift_lanes_with(pixel: u32, seed: u32, strata: Strata, draws: &LaneDraws) -> [Vec3; LANES] {
    let next = draws.dimension.map(|d| d.wrapping_add(1));
    let jitter_x = hash_rand_lanes(pixel, &draws.sample, &draws.dimension, seed);
    let jitter_y = hash_rand_lanes(pixel, &draws.sample, &next, seed);
    let (x, y) = strata.point_lanes(&draws.stratum, &jitter_x, &jitter_y);
    let mut out = [Vec3::ZERO; LANES];
    for i in 0..LANES {
        out[i] = lift(Vec2::new(x[i], y[i]));
    }
    out
}

/// One cosine-weighted direction around `n` (see [`CosineHemisphere`]).
pub fn cosine_hemisphere(n: Vec3, u: Vec2) -> Vec3 {
    CosineHemisphere::new(n).sample(u)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn u2(i: u32, dim: u32) -> Vec2 {
        Vec2::new(hash_rand(i, 0, dim, 7), hash_rand(i, 0, dim + 1, 7))
    }

    #[test]
    fn the_disk_map_selects_what_branches_would_choose() {
        let branching = |u: Vec2| {
            let a = 2.0 * u - Vec2::ONE;
            if a == Vec2::ZERO {
                return Vec2::ZERO;
            }
            let (s, c, r, along_x);
            if a.x.abs() > a.y.abs() {
                (s, c) = sin_cos_quarter(std::f32::consts::FRAC_PI_4 * (a.y / a.x));
                (r, along_x) = (a.x, true);
            } else {
                (s, c) = sin_cos_quarter(std::f32::consts::FRAC_PI_4 * (a.x / a.y));
                (r, along_x) = (a.y, false);
            }
            if along_x {
                r * Vec2::new(c, s)
            } else {
                r * Vec2::new(s, c)
            }
        };
        let bits = |v: Vec2| v.to_array().map(f32::to_bits);
        // The centre, edges and corners of the square, and the diagonals (where the major
        // axis flips), then random points.
        let edges = [0.0, 0.25, 0.5, 0.75, 1.0 - f32::EPSILON / 2.0];
        let grid = edges.iter().flat_map(|&x| edges.map(|y| Vec2::new(x, y)));
        let random = (0..4000).map(|i| Vec2::new(hash_rand(i, 1, 0, 5), hash_rand(i, 1, 1, 5)));
        for u in grid.chain(random) {
            assert_eq!(bits(concentric_disk(u)), bits(branching(u)), "u = {u}");
        }
    }

    #[test]
    fn lanes_give_the_scalar_directions_bit_for_bit() {
        let bits = |v: Vec3| v.to_array().map(f32::to_bits);
        for (round, count) in [1, 2, 3, 8, 9, 17, 64].into_iter().enumerate() {
            let strata = Strata::new(count);
            let r = round as u32;
            let draws = LaneDraws {
                stratum: std::array::from_fn(|i| i as u32 * 7 + r),
                sample: std::array::from_fn(|i| i as u32 / 2),
                dimension: std::array::from_fn(|i| (2 << 16) + 2 * i as u32 + r * (1 << 20)),
            };
            let (pixel, seed) = (1000 + r * 4099, r);
            let scalar: [[u32; 3]; LANES] = std::array::from_fn(|i| {
                let (s, d) = (draws.sample[i], draws.dimension[i]);
                let u = Vec2::new(
                    hash_rand(pixel, s, d, seed),
                    hash_rand(pixel, s, d + 1, seed),
                );
                bits(lift(strata.point(draws.stratum[i], u)))
            });
            assert_eq!(lift_lanes(pixel, seed, strata, &draws).map(bits), scalar);
            assert_eq!(
                lift_lanes_with(pixel, seed, strata, &draws).map(bits),
                scalar
            );
        }
    }

    #[test]
    fn quarter_sin_cos_matches_the_library_to_an_ulp() {
        for i in -1000..=1000 {
            let x = std::f32::consts::FRAC_PI_4 * i as f32 / 1000.0;
            let (s, c) = sin_cos_quarter(x);
            let (ws, wc) = (x as f64).sin_cos();
            assert!(
                (s as f64 - ws).abs() <= 1.2e-7 * ws.abs().max(1e-30),
                "sin {x}: {s} vs {ws}"
            );
            assert!((c as f64 - wc).abs() <= 1.2e-7, "cos {x}: {c} vs {wc}");
        }
    }

    #[test]
    fn hash_is_in_range_deterministic_and_input_sensitive() {
        let mut sum = 0.0f64;
        let n = 100_000;
        for i in 0..n {
            let x = hash_rand(i, i / 3, i % 5, 11);
            assert!((0.0..1.0).contains(&x), "{x}");
            assert_eq!(x, hash_rand(i, i / 3, i % 5, 11));
            sum += x as f64;
        }
        assert!(
            (sum / n as f64 - 0.5).abs() < 0.005,
            "mean {}",
            sum / n as f64
        );
        assert_ne!(hash_rand(1, 2, 3, 4), hash_rand(1, 2, 3, 5));
        assert_ne!(hash_rand(1, 2, 3, 4), hash_rand(1, 2, 4, 4));
        assert_ne!(hash_rand(1, 2, 3, 4), hash_rand(1, 3, 3, 4));
        assert_ne!(hash_rand(1, 2, 3, 4), hash_rand(2, 2, 3, 4));
    }

    #[test]
    fn stratified_samples_fill_one_cell_each() {
        let mut cells = [0u32; 16];
        for i in 0..16 {
            let p = Strata::new(16).point(i, u2(i, 0));
            assert!(p.cmpge(Vec2::ZERO).all() && p.cmplt(Vec2::ONE).all(), "{p}");
            let cell = (p.y * 4.0) as usize * 4 + (p.x * 4.0) as usize;
            cells[cell] += 1;
        }
        assert_eq!(cells, [1; 16]);
        assert_eq!(
            Strata::new(4).point(0, Vec2::splat(0.5)),
            Vec2::new(0.25, 0.25)
        );
        assert_eq!(Strata::new(4).point(3, Vec2::ZERO), Vec2::new(0.5, 0.5));
        assert_eq!(Strata::new(3).point(5, Vec2::ZERO), Vec2::new(0.0, 0.5));
    }

    #[test]
    fn basis_is_orthonormal_for_awkward_normals() {
        for n in [
            Vec3::Z,
            -Vec3::Z,
            Vec3::X,
            Vec3::new(0.0, -1e-8, -1.0).normalize(),
            Vec3::new(1.0, 2.0, -3.0).normalize(),
        ] {
            let (t, b) = orthonormal_basis(n);
            for (a, c) in [(t, b), (t, n), (b, n)] {
                assert!(a.dot(c).abs() < 1e-6);
            }
            assert!((t.length() - 1.0).abs() < 1e-6 && (b.length() - 1.0).abs() < 1e-6);
            assert!((t.cross(b) - n).length() < 1e-5, "right-handed");
        }
    }

    #[test]
    fn cosine_samples_stay_in_hemisphere_with_mean_cosine_two_thirds() {
        let n = Vec3::new(0.3, -0.5, 0.8).normalize();
        let count = 200_000;
        let mut sum = 0.0f64;
        for i in 0..count {
            let d = cosine_hemisphere(n, u2(i, 0));
            assert!((d.length() - 1.0).abs() < 1e-5);
            let c = d.dot(n);
            assert!(c >= 0.0, "{c}");
            sum += c as f64;
        }
        // E[cos] = 2/3 under cos/pi; std of cos is sqrt(1/2 - 4/9) = 0.236, so 5 sigma of the
        // mean over 200k samples is 0.0026.
        let mean = sum / count as f64;
        assert!((mean - 2.0 / 3.0).abs() < 0.0026, "mean {mean}");
    }

    #[test]
    fn disk_samples_inside_and_uniform() {
        let count = 100_000;
        let mut inner = 0;
        for i in 0..count {
            let d = concentric_disk(u2(i, 2));
            assert!(d.length() <= 1.0 + 1e-6, "{d}");
            if d.length() < 0.5 {
                inner += 1;
            }
        }
        // Uniform in area: a quarter of the points fall inside radius 1/2.
        let frac = inner as f64 / count as f64;
        assert!((frac - 0.25).abs() < 0.007, "{frac}");
        assert_eq!(concentric_disk(Vec2::splat(0.5)), Vec2::ZERO);
        assert!((concentric_disk(Vec2::new(1.0, 0.5)) - Vec2::X).length() < 1e-6);

        let (c, nrm) = (Vec3::new(1.0, 2.0, 3.0), Vec3::Y);
        for i in 0..1000 {
            let p = disk_point(c, nrm, 0.25, u2(i, 4));
            assert!((p - c).dot(nrm).abs() < 1e-6);
            assert!((p - c).length() <= 0.25 + 1e-6);
        }
    }
}
