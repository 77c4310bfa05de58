//! Texture lookup throughput: `cargo bench --bench texture`.
//!
//! Single thread, a generated 1024x1024 texture, and a fixed set of uvs/footprints derived from
//! an index hash so every run measures the same work.

use std::hint::black_box;
use std::time::Instant;

use glam::{Vec2, Vec4};
use shadetree::texture::{Filter, Texture, Wrap};

const SIZE: u32 = 1024;
const LOOKUPS: usize = 1 << 20;
const ROUNDS: usize = 5;

/// A well-mixed 32-bit hash of an index (lowbias32 by Chris Wellons).
fn hash(mut x: u32) -> u32 {
    x ^= x >> 16;
    x = x.wrapping_mul(0x7feb_352d);
    x ^= x >> 15;
    x = x.wrapping_mul(0x846c_a68b);
    x ^ (x >> 16)
}

/// Uniform in `[0, 1)` from the index and a stream number.
fn unit(i: usize, stream: u32) -> f32 {
    (hash(i as u32 ^ stream.wrapping_mul(0x9e37_79b9)) >> 8) as f32 / (1u32 << 24) as f32
}

fn texture() -> Texture {
    let texels = (0..SIZE * SIZE)
        .map(|i| {
            let (x, y) = (i % SIZE, i / SIZE);
            let h = hash(i) as f32 / u32::MAX as f32;
            [((x / 8 + y / 8) % 2) as f32, h, x as f32 / SIZE as f32, 1.0]
        })
        .collect();
    Texture::from_rgba_f32(SIZE, SIZE, texels).expect("valid size")
}

/// Where a lookup lands: `random` scatters uvs over `[-1, 2)^2` (every lookup a cache miss,
/// the worst case); `coherent` walks the texture in scanline order, one texel per lookup with a
/// hashed jitter, like neighbouring pixels of a render.
fn uv(i: usize, coherent: bool) -> Vec2 {
    if coherent {
        let (x, y) = ((i % SIZE as usize) as f32, (i / SIZE as usize) as f32);
        Vec2::new(x + unit(i, 1), y + unit(i, 2)) / SIZE as f32
    } else {
        Vec2::new(3.0 * unit(i, 1) - 1.0, 3.0 * unit(i, 2) - 1.0)
    }
}

/// Isotropic footprint width in uv: 1 to 64 texels, log-uniform.
fn width(i: usize) -> f32 {
    64f32.powf(unit(i, 3)) / SIZE as f32
}

/// Anisotropic footprint: ratio 2..16, major axis u or v.
fn aniso(i: usize) -> Vec2 {
    let ratio = 2.0 + 14.0 * unit(i, 4);
    let w = width(i);
    if hash(i as u32) & 1 == 0 {
        Vec2::new(w * ratio, w)
    } else {
        Vec2::new(w, w * ratio)
    }
}

type Footprint = fn(usize) -> Vec2;

const CASES: [(&str, Filter, Footprint); 4] = [
    ("nearest", Filter::Nearest, |_| Vec2::ZERO),
    ("bilinear", Filter::Bilinear, |_| Vec2::ZERO),
    ("trilinear (isotropic)", Filter::Trilinear, |i| {
        Vec2::splat(width(i))
    }),
    ("trilinear (aniso 2-16)", Filter::Trilinear, aniso),
];

/// Best-of-ROUNDS lookups per second over the given queries.
fn measure(tex: &Texture, filter: Filter, queries: &[(Vec2, Vec2)]) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..ROUNDS {
        let t = Instant::now();
        let mut sum = Vec4::ZERO;
        for &(uv, fp) in queries {
            let wrap = [Wrap::Periodic; 2];
            if let Some(c) = tex.sample(black_box(uv), black_box(fp), filter, wrap) {
                sum += c;
            }
        }
        black_box(sum);
        best = best.min(t.elapsed().as_secs_f64());
    }
    queries.len() as f64 / best
}

fn main() {
    let start = Instant::now();
    let tex = texture();
    println!(
        "texture {SIZE}x{SIZE}, {} mip levels, built in {:.1} ms",
        tex.mip_count(),
        start.elapsed().as_secs_f64() * 1e3
    );
    println!("{LOOKUPS} lookups per round, best of {ROUNDS} rounds, 1 thread, wrap periodic");
    println!(
        "{:<24} {:>18} {:>20}",
        "filter", "random Mlookups/s", "coherent Mlookups/s"
    );
    for (name, filter, footprint) in CASES {
        let rate = |coherent| {
            let queries: Vec<_> = (0..LOOKUPS)
                .map(|i| (uv(i, coherent), footprint(i)))
                .collect();
            measure(&tex, filter, &queries) / 1e6
        };
        println!("{name:<24} {:>18.1} {:>20.1}", rate(false), rate(true));
    }
}
