//! Seeded lattice noise (2-D, and one 3-D value noise): value noise, gradient (Perlin) noise, their periodic variants and
//! fBm sums.
//!
//! Every lattice value is a hash of its integer coordinates and the seed, so a sample depends
//! only on `(p, seed)`: no generator state, the same bits at any thread count or evaluation
//! order. Interpolation uses the quintic fade `6t^5 - 15t^4 + 10t^3`, so the noise and its first
//! two derivatives are continuous across lattice cells.
//!
//! The periodic variants wrap the lattice indices modulo a period counted in lattice cells; a
//! texture that samples them at `p = (pixel + 0.5) / size * period` tiles without a seam because
//! the last column's right neighbour on the torus is exactly the first column.

use glam::{Vec2, Vec3};
use std::num::NonZeroU32;

/// Which lattice noise an fBm sum is built from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NoiseBasis {
    /// [`value2`]: range `[0, 1]`.
    Value,
    /// [`perlin2`]: range `[-1, 1]`.
    Perlin,
}

/// Mixes one 32-bit word (Chris Wellons' "lowbias32" finaliser: full avalanche, cheap).
fn mix(mut x: u32) -> u32 {
    x ^= x >> 16;
    x = x.wrapping_mul(0x7feb_352d);
    x ^= x >> 15;
    x = x.wrapping_mul(0x846c_a68b);
    x ^= x >> 16;
    x
}

/// Hash of a lattice point and a seed; chained so that `(x, y)` and `(y, x)` differ.
pub(crate) fn hash2(x: i32, y: i32, seed: u32) -> u32 {
    mix((x as u32) ^ mix((y as u32) ^ mix(seed ^ 0x9e37_79b9)))
}

/// A uniform float in `[0, 1)` derived from a hash (24 high-quality bits).
pub(crate) fn unit(h: u32) -> f32 {
    (h >> 8) as f32 * (1.0 / 16_777_216.0)
}

/// Uniform float in `[0, 1)` for an index and a seed: the building block for all "random"
/// choices of the texture generators (stroke positions, widths...), so they stay index-derived.
pub(crate) fn rand01(index: u32, stream: u32, seed: u32) -> f32 {
    unit(hash2(index as i32, stream as i32, seed))
}

fn fade(t: f32) -> f32 {
    t * t * t * (t * (t * 6.0 - 15.0) + 10.0)
}

fn lerp(a: f32, b: f32, t: f32) -> f32 {
    a + (b - a) * t
}

/// Lattice cell corner indices along one axis, wrapped when a period is given.
fn corners(i: i32, period: Option<NonZeroU32>) -> (i32, i32) {
    match period {
        None => (i, i.wrapping_add(1)),
        Some(n) => {
            let n = n.get() as i64;
            let a = (i as i64).rem_euclid(n);
            (a as i32, ((a + 1) % n) as i32)
        }
    }
}

fn value_impl(p: Vec2, seed: u32, period: Option<NonZeroU32>) -> f32 {
    let cell = p.floor();
    let f = p - cell;
    let (x0, x1) = corners(cell.x as i32, period);
    let (y0, y1) = corners(cell.y as i32, period);
    let v = |x, y| unit(hash2(x, y, seed));
    let (u, w) = (fade(f.x), fade(f.y));
    lerp(
        lerp(v(x0, y0), v(x1, y0), u),
        lerp(v(x0, y1), v(x1, y1), u),
        w,
    )
}

fn gradient(x: i32, y: i32, seed: u32) -> Vec2 {
    // A continuous random angle rather than the classic 8 directions: fewer axis-aligned
    // artefacts, which show up as visible ridges in hatching textures.
    let angle = unit(hash2(x, y, seed)) * std::f32::consts::TAU;
    Vec2::new(angle.cos(), angle.sin())
}

fn perlin_impl(p: Vec2, seed: u32, period: Option<NonZeroU32>) -> f32 {
    let cell = p.floor();
    let f = p - cell;
    let (x0, x1) = corners(cell.x as i32, period);
    let (y0, y1) = corners(cell.y as i32, period);
    let dot = |x, y, o: Vec2| gradient(x, y, seed).dot(f - o);
    let n00 = dot(x0, y0, Vec2::new(0.0, 0.0));
    let n10 = dot(x1, y0, Vec2::new(1.0, 0.0));
    let n01 = dot(x0, y1, Vec2::new(0.0, 1.0));
    let n11 = dot(x1, y1, Vec2::new(1.0, 1.0));
    let (u, w) = (fade(f.x), fade(f.y));
    // With unit gradients the 2-D extreme is sqrt(2)/2 (cell centre, all gradients pointing
    // outwards); scaling by sqrt(2) maps the range onto [-1, 1]. The clamp only absorbs rounding.
    let n = lerp(lerp(n00, n10, u), lerp(n01, n11, u), w);
    (n * std::f32::consts::SQRT_2).clamp(-1.0, 1.0)
}

/// Value noise in `[0, 1]`: hashed lattice values, quintic interpolation.
pub fn value2(p: Vec2, seed: u32) -> f32 {
    value_impl(p, seed, None)
}

/// Value noise in `[0, 1]` over 3-D space (trilinear over hashed lattice values, quintic fade):
/// what sticks a stroke's wobble to the surface it is drawn on rather than to the screen.
pub fn value3(p: Vec3, seed: u32) -> f32 {
    let cell = p.floor();
    let f = p - cell;
    let (x, y, z) = (cell.x as i32, cell.y as i32, cell.z as i32);
    let v = |i: i32, j: i32, k: i32| {
        unit(hash2(
            x.wrapping_add(i),
            y.wrapping_add(j),
            mix(seed ^ z.wrapping_add(k) as u32),
        ))
    };
    let (u, w, t) = (fade(f.x), fade(f.y), fade(f.z));
    let layer = |k| {
        lerp(
            lerp(v(0, 0, k), v(1, 0, k), u),
            lerp(v(0, 1, k), v(1, 1, k), u),
            w,
        )
    };
    lerp(layer(0), layer(1), t)
}

/// Gradient (Perlin) noise in `[-1, 1]`; zero at every lattice point.
pub fn perlin2(p: Vec2, seed: u32) -> f32 {
    perlin_impl(p, seed, None)
}

/// [`value2`] repeating every `period` lattice cells in x and y:
/// `value2_periodic(p + period * (i, j)) == value2_periodic(p)` for integers `i, j`.
pub fn value2_periodic(p: Vec2, period: NonZeroU32, seed: u32) -> f32 {
    value_impl(p, seed, Some(period))
}

/// [`perlin2`] repeating every `period` lattice cells in x and y.
pub fn perlin2_periodic(p: Vec2, period: NonZeroU32, seed: u32) -> f32 {
    perlin_impl(p, seed, Some(period))
}

/// Per-octave seed, so octaves are uncorrelated rather than scaled copies of one pattern.
fn octave_seed(seed: u32, octave: u32) -> u32 {
    mix(seed.wrapping_add(octave.wrapping_mul(0x632b_e5ab)))
}

fn fbm_impl(
    p: Vec2,
    period: Option<NonZeroU32>,
    seed: u32,
    basis: NoiseBasis,
    octaves: u32,
    gain: f32,
) -> f32 {
    let (mut sum, mut norm, mut amp, mut freq) = (0.0, 0.0, 1.0, 1.0);
    for o in 0..octaves.max(1) {
        let s = octave_seed(seed, o);
        // Lacunarity is fixed at 2 so that a periodic sum stays periodic: octave o repeats every
        // period * 2^o of its own cells, i.e. the same distance in `p`.
        let per = period.and_then(|n| n.checked_mul(NonZeroU32::new(1 << o.min(30))?));
        let q = p * freq;
        let n = match basis {
            NoiseBasis::Value => value_impl(q, s, per),
            NoiseBasis::Perlin => perlin_impl(q, s, per),
        };
        sum += amp * n;
        norm += amp;
        amp *= gain;
        freq *= 2.0;
    }
    sum / norm
}

/// Fractional Brownian motion: `octaves` octaves (at least one) of `basis` noise, frequency
/// doubling and amplitude multiplied by `gain` per octave, normalised by the amplitude sum so
/// the range stays that of the basis (`[0,1]` for value, `[-1,1]` for Perlin).
pub fn fbm2(p: Vec2, seed: u32, basis: NoiseBasis, octaves: u32, gain: f32) -> f32 {
    fbm_impl(p, None, seed, basis, octaves, gain)
}

/// [`fbm2`] whose every octave repeats every `period` cells of the first octave.
pub fn fbm2_periodic(
    p: Vec2,
    period: NonZeroU32,
    seed: u32,
    basis: NoiseBasis,
    octaves: u32,
    gain: f32,
) -> f32 {
    fbm_impl(p, Some(period), seed, basis, octaves, gain)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn nz(n: u32) -> NonZeroU32 {
        NonZeroU32::new(n).expect("non-zero")
    }

    /// Deterministic sample points, off-lattice, spread over several cells and signs.
    fn points() -> impl Iterator<Item = Vec2> {
        (0..2000u32)
            .map(|i| Vec2::new(rand01(i, 1, 7) * 40.0 - 20.0, rand01(i, 2, 7) * 40.0 - 20.0))
    }

    #[test]
    fn deterministic_and_seed_dependent() {
        let p = Vec2::new(3.7, -1.2);
        assert_eq!(perlin2(p, 5).to_bits(), perlin2(p, 5).to_bits());
        assert_eq!(value2(p, 5).to_bits(), value2(p, 5).to_bits());
        assert_ne!(perlin2(p, 5), perlin2(p, 6));
        assert_ne!(value2(p, 5), value2(p, 6));
    }

    #[test]
    fn ranges() {
        let (mut pmin, mut pmax) = (f32::MAX, f32::MIN);
        for p in points() {
            let v = value2(p, 3);
            assert!((0.0..=1.0).contains(&v), "value2 {v} at {p}");
            let n = perlin2(p, 3);
            assert!((-1.0..=1.0).contains(&n), "perlin2 {n} at {p}");
            pmin = pmin.min(n);
            pmax = pmax.max(n);
            let f = fbm2(p, 3, NoiseBasis::Perlin, 4, 0.5);
            assert!((-1.0..=1.0).contains(&f));
            let g = fbm2(p, 3, NoiseBasis::Value, 4, 0.5);
            assert!((0.0..=1.0).contains(&g));
        }
        // The scaling is not so conservative that the range is wasted.
        assert!(pmin < -0.5 && pmax > 0.5, "perlin range [{pmin}, {pmax}]");
    }

    #[test]
    fn perlin_is_zero_on_the_lattice_and_value_hits_lattice_values() {
        for (x, y) in [(0, 0), (3, -4), (-7, 11)] {
            let p = Vec2::new(x as f32, y as f32);
            assert_eq!(perlin2(p, 9), 0.0);
            assert_eq!(value2(p, 9), unit(hash2(x, y, 9)));
        }
    }

    #[test]
    fn periodic_variants_repeat_at_the_period() {
        let per = nz(5);
        for p in points() {
            for (i, j) in [(1.0, 0.0), (0.0, 1.0), (-2.0, 3.0)] {
                let q = p + Vec2::new(i, j) * 5.0;
                let d = (perlin2_periodic(p, per, 1) - perlin2_periodic(q, per, 1)).abs();
                assert!(d < 1e-5, "perlin period {p} -> {q}: {d}");
                let d = (value2_periodic(p, per, 1) - value2_periodic(q, per, 1)).abs();
                assert!(d < 1e-5, "value period {p} -> {q}: {d}");
                let d = (fbm2_periodic(p, per, 1, NoiseBasis::Perlin, 3, 0.5)
                    - fbm2_periodic(q, per, 1, NoiseBasis::Perlin, 3, 0.5))
                .abs();
                assert!(d < 1e-5, "fbm period {p} -> {q}: {d}");
            }
        }
        // Exact (bitwise) on lattice-aligned points, where no rounding enters.
        let a = Vec2::new(1.5, 2.25);
        assert_eq!(
            perlin2_periodic(a, per, 4).to_bits(),
            perlin2_periodic(a + Vec2::new(5.0, -10.0), per, 4).to_bits()
        );
    }

    #[test]
    fn periodic_equals_plain_inside_the_first_period() {
        // Wrapping only changes lattice indices outside [0, period): inside the first period
        // minus its last cell the two variants agree exactly.
        let p = Vec2::new(1.3, 2.6);
        assert_eq!(perlin2(p, 2), perlin2_periodic(p, nz(8), 2));
        assert_eq!(value2(p, 2), value2_periodic(p, nz(8), 2));
    }

    #[test]
    fn continuous_across_cells() {
        // A step of 1e-3 changes the noise by at most slope * step; the quintic-faded Perlin
        // slope is below ~4 and value-noise slope below 1.875 (max of fade') * 1.
        let h = 1e-3;
        for p in points() {
            for d in [Vec2::X * h, Vec2::Y * h] {
                assert!((perlin2(p, 0) - perlin2(p + d, 0)).abs() < 5.0 * h);
                assert!((value2(p, 0) - value2(p + d, 0)).abs() < 2.0 * h);
            }
        }
        // Straddling a lattice line explicitly.
        for x in [-3.0f32, 0.0, 4.0] {
            let a = Vec2::new(x - 1e-4, 0.37);
            let b = Vec2::new(x + 1e-4, 0.37);
            assert!((perlin2(a, 1) - perlin2(b, 1)).abs() < 1e-3);
            assert!((value2_periodic(a, nz(4), 1) - value2_periodic(b, nz(4), 1)).abs() < 1e-3);
        }
        // And across the wrap of a periodic variant.
        let a = Vec2::new(4.0 - 1e-4, 0.37);
        let b = Vec2::new(1e-4, 0.37);
        assert!((perlin2_periodic(a, nz(4), 1) - perlin2_periodic(b, nz(4), 1)).abs() < 1e-3);
    }

    #[test]
    fn fbm_single_octave_is_the_basis() {
        let p = Vec2::new(0.3, 0.8);
        assert_eq!(
            fbm2(p, 4, NoiseBasis::Perlin, 1, 0.5),
            perlin2(p, octave_seed(4, 0))
        );
        assert_eq!(
            fbm2(p, 4, NoiseBasis::Value, 0, 0.5),
            value2(p, octave_seed(4, 0))
        );
    }

    #[test]
    fn value3_is_continuous_bounded_and_seeded() {
        let p = Vec3::new(1.3, -2.7, 0.45);
        let a = value3(p, 7);
        assert!((0.0..=1.0).contains(&a));
        assert!((value3(p + Vec3::splat(1e-4), 7) - a).abs() < 1e-3);
        assert_ne!(value3(p, 8), a);
        // Continuous across a lattice point, where the cells change.
        let q = Vec3::new(2.0, -1.0, 5.0);
        assert!((value3(q - Vec3::splat(1e-5), 3) - value3(q, 3)).abs() < 1e-3);
    }
}
