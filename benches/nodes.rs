//! Texture-node costs: `cargo bench --bench nodes`.
//!
//! Single thread. Rows: one evaluation of `graphs/charcoal_ramp.shade` with nine real 512x512
//! charcoal tones (`synth::generate_charcoal`, written to a temporary folder), and `image`
//! node lookups per second with each filter on a 1024x1024 texture, both through compiled
//! graphs (context reads and the register machine included). Contexts come from an index hash,
//! so every run measures the same work.

use std::hint::black_box;
use std::path::Path;
use std::time::Instant;

use glam::{Vec2, Vec3};
use shadetree::eval::GivenContext;
use shadetree::eval::Program;
use shadetree::graph::{self, Sets};
use shadetree::io::{write_png8, PngLayout};
use shadetree::nodes::BuildEnv;

const CONTEXTS: usize = 1 << 16;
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

/// Compiles shader `name` of the `.shade` file at `path`.
fn program(path: &Path, name: &str) -> Program {
    let loaded = graph::load(path, Some(name), Sets::default(), &BuildEnv::default())
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    loaded
        .program()
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Best-of-ROUNDS nanoseconds per evaluation of `program` over `contexts`.
fn ns_per_eval(program: &Program, contexts: &[GivenContext]) -> f64 {
    let mut machine = program.machine();
    let mut best = f64::INFINITY;
    for _ in 0..ROUNDS {
        let start = Instant::now();
        for ctx in contexts {
            machine.run(black_box(ctx));
            black_box(machine.output(0));
        }
        best = best.min(start.elapsed().as_secs_f64() * 1e9 / contexts.len() as f64);
    }
    best
}

/// Hits on a unit-ish object seen at about 1000 pixels across: luminance over [0, 1.2),
/// object-space points in [-1, 1)^3, random unit normals, a pixel footprint of 2e-3.
fn charcoal_contexts() -> Vec<GivenContext> {
    (0..CONTEXTS)
        .map(|i| {
            let mut ctx = GivenContext {
                luminance: 1.2 * unit(i, 0),
                ..GivenContext::default()
            };
            let g = &mut ctx.geom;
            g.p_object = Vec3::new(unit(i, 1), unit(i, 2), unit(i, 3)) * 2.0 - 1.0;
            let n = Vec3::new(unit(i, 4), unit(i, 5), unit(i, 6)) * 2.0 - 1.0;
            g.n_object = n.try_normalize().unwrap_or(Vec3::Z);
            g.footprint = 2e-3;
            ctx
        })
        .collect()
}

fn charcoal(dir: &Path) -> f64 {
    let textures = dir.join("textures");
    std::fs::create_dir_all(&textures).expect("temp dir");
    let tones = shadetree::synth::generate_charcoal(9, 512, 7, None).expect("tones");
    for (k, img) in tones.iter().enumerate() {
        shadetree::synth::save_png(&textures.join(format!("tone_{k}.png")), img).expect("save");
    }
    let path = dir.join("charcoal_ramp.shade");
    std::fs::write(&path, include_str!("../graphs/charcoal_ramp.shade")).expect("write graph");
    ns_per_eval(&program(&path, "charcoal_ramp"), &charcoal_contexts())
}

const SIZE: u32 = 1024;

/// A 1024x1024 RGB noise-and-checker PNG, and one `image` shader per filter reading it.
fn image_graphs(dir: &Path) -> std::path::PathBuf {
    let bytes: Vec<u8> = (0..SIZE * SIZE)
        .flat_map(|i| {
            let (x, y) = (i % SIZE, i / SIZE);
            [
                (((x / 8 + y / 8) % 2) * 255) as u8,
                hash(i) as u8,
                (x / 4) as u8,
            ]
        })
        .collect();
    write_png8(&dir.join("big.png"), SIZE, SIZE, PngLayout::Rgb, &bytes).expect("png");
    let path = dir.join("image.shade");
    let src = ["nearest", "bilinear", "trilinear"]
        .map(|f| format!("shader {f}() {{\n    out color Ci = image(\"big.png\", filter: {f}).outColor\n}}\n"))
        .concat();
    std::fs::write(&path, src).expect("write graph");
    path
}

/// Footprint 1 to 64 texels log-uniform; uvs either scattered over [-1, 2)^2 (periodic wrap,
/// every lookup a cache miss) or coherent: a scanline walk, one texel per lookup with a hashed
/// jitter, like neighbouring pixels of a render.
fn image_contexts(coherent: bool) -> Vec<GivenContext> {
    (0..CONTEXTS)
        .map(|i| {
            let mut ctx = GivenContext::default();
            ctx.geom.uv = if coherent {
                let (x, y) = ((i % SIZE as usize) as f32, (i / SIZE as usize) as f32);
                Vec2::new(x + unit(i, 1), y + unit(i, 2)) / SIZE as f32
            } else {
                Vec2::new(3.0 * unit(i, 1) - 1.0, 3.0 * unit(i, 2) - 1.0)
            };
            ctx.geom.uv_footprint = Vec2::splat(64f32.powf(unit(i, 3)) / SIZE as f32);
            ctx
        })
        .collect()
}

fn main() {
    let dir = tempfile::tempdir().expect("temp dir");
    println!("| case | cost |");
    println!("|---|---|");
    let ns = charcoal(dir.path());
    println!(
        "| charcoal_ramp.shade, 9 tones 512x512, triplanar blend 0.5 | {ns:.0} ns/eval ({:.2} M evals/s) |",
        1e3 / ns
    );
    let path = image_graphs(dir.path());
    for (walk, coherent) in [("random", false), ("coherent", true)] {
        let contexts = image_contexts(coherent);
        for filter in ["nearest", "bilinear", "trilinear"] {
            let ns = ns_per_eval(&program(&path, filter), &contexts);
            println!(
                "| image node, {filter}, 1024x1024, {walk} uv | {:.1} M lookups/s ({ns:.1} ns) |",
                1e3 / ns
            );
        }
    }
}
