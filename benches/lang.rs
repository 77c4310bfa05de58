//! Language front end and evaluator speed: `cargo bench --bench lang`.
//!
//! For each shipped graph: parse + check + compile time (median of many runs), graph node count
//! and instruction count. Then a generated ~50-node graph (math, lerp, clamp, smoothstep, a
//! ramp with several stops, bezier, chain, context reads): compile time, evaluations per
//! second on one core with a fixed context, and nanoseconds per node per evaluation.
//! Targets: compile < 1 ms for 50 nodes; < 10 ns per node per evaluation.

use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use shadetree::eval::GivenContext;
use shadetree::graph::{self, CompileOptions, Graph, Sets};
use shadetree::nodes::BuildEnv;
use shadetree::types::Value;

/// Median of `runs` timings of `f`, after a few warm-up calls.
fn median(runs: usize, mut f: impl FnMut()) -> Duration {
    for _ in 0..runs.min(10) {
        f();
    }
    let mut t: Vec<Duration> = (0..runs)
        .map(|_| {
            let start = Instant::now();
            f();
            start.elapsed()
        })
        .collect();
    t.sort();
    t[runs / 2]
}

/// Load (read + parse + imports), validate, build and type-check the first shader, through
/// the one front door every command uses.
fn front_end(path: &Path) -> Graph {
    graph::load(path, None, Sets::default(), BuildEnv::unrestricted())
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .graph
}

/// The generated benchmark graph: a charcoal-and-ink look made of every common kind of node.
fn generated_shade() -> String {
    r#"shader big(
    color paper = #f4f1ea,
    color ink = rgb(0.05, 0.04, 0.03),
    color warm = rgb(0.9, 0.5, 0.2),
    float gain = 1.2,
    float split = 0.5,
    float rimWidth = 0.3
) {
    let lum   = clamp(luminance(shadows: true) * gain, 0.0, 1.0)
    let face  = facingRatio()
    let sh    = shadow()
    let spec  = specular(model: blinnphong, exponent: 40)
    let soft  = smoothstep(split - 0.1, split + 0.1, lum)
    let tones = ramp(lum, interpolation: linear) {
        0.0: ink, 0.2: rgb(0.25, 0.22, 0.2), 0.4: rgb(0.45, 0.42, 0.4),
        0.6: rgb(0.65, 0.62, 0.6), 0.8: rgb(0.85, 0.82, 0.8), 1.0: paper
    }
    let glow  = bezier(face, rgb(0.2, 0.1, 0.1), warm, warm * 0.8 + 0.1, paper)
    let base  = lerp(tones, glow, soft * 0.5)
    let rim   = 1.0 - smoothstep(0.0, rimWidth, face)
    let dark  = lerp(base, ink, clamp(sh * 0.8 + rim * 0.2, 0.0, 1.0))
    let hi    = max(spec - 0.85, 0.0) * 6.0
    let hatch = smoothstep(0.3, 0.7, abs(lum - 0.5) * 2.0)
    let c     = chain(dark,
        term(ink, rim * rim),
        term(paper, clamp(hi, 0.0, 1.0)),
        term(warm * lum, hatch * 0.25))
    out color Ci   = clamp(c * 1.05 - 0.02, 0.0, 1.0)
    out float mask = max(rim, sh) * min(lum + 0.1, 1.0)
    out float edge = smoothstep(0.2, 0.4, face) * (1.0 - sh) + hatch * 0.1
}
"#
    .to_string()
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut graphs: Vec<PathBuf> = std::fs::read_dir(root.join("graphs"))
        .expect("graphs/")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "shade"))
        .collect();
    graphs.sort();

    println!("shipped graphs (median of 500 runs)");
    println!(
        "{:<18} {:>22} {:>13} {:>8} {:>8}",
        "graph", "parse+check+compile", "compile only", "nodes", "instrs"
    );
    for path in &graphs {
        let opts = CompileOptions::default();
        let all = median(500, || {
            let g = front_end(black_box(path));
            black_box(graph::compile(&g, &opts).expect("compiles"));
        });
        let g = front_end(path);
        let compile = median(500, || {
            black_box(graph::compile(black_box(&g), &opts).expect("compiles"));
        });
        let program = graph::compile(&g, &opts).expect("compiles");
        println!(
            "{:<18} {:>19.1} us {:>10.1} us {:>8} {:>8}",
            path.file_name().unwrap().to_string_lossy(),
            all.as_secs_f64() * 1e6,
            compile.as_secs_f64() * 1e6,
            g.op_count(),
            program.len()
        );
    }

    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("big.shade");
    std::fs::write(&path, generated_shade()).expect("write");
    let opts = CompileOptions::default();
    let g = front_end(&path);
    let all = median(500, || {
        let g = front_end(black_box(&path));
        black_box(graph::compile(&g, &opts).expect("compiles"));
    });
    let compile = median(500, || {
        black_box(graph::compile(black_box(&g), &opts).expect("compiles"));
    });
    let program = graph::compile(&g, &opts).expect("compiles");

    let mut ctx = GivenContext::default();
    for (k, v) in [
        ("luminance", 0.62),
        ("facing", 0.25),
        ("shadow", 0.3),
        ("specular", 0.9),
    ] {
        ctx.set(k, &Value::Float(v)).expect("context value");
    }
    let mut m = program.machine();
    // `LANG_BENCH_EVALS=1000` for a quick run under a profiler.
    let evals: u32 = std::env::var("LANG_BENCH_EVALS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(2_000_000);
    const ROUNDS: usize = 5;
    let mut best = Duration::MAX;
    for _ in 0..ROUNDS {
        let start = Instant::now();
        for _ in 0..evals {
            m.run(black_box(&ctx));
            black_box(m.output(0));
        }
        best = best.min(start.elapsed());
    }
    let per_eval = best.as_secs_f64() / evals as f64;
    let nodes = g.op_count();
    println!();
    println!(
        "generated graph: {nodes} nodes, {} instructions",
        program.len()
    );
    println!(
        "  parse+check+compile {:>8.1} us (median of 500)",
        all.as_secs_f64() * 1e6
    );
    println!(
        "  compile only        {:>8.1} us (target < 1000 us)",
        compile.as_secs_f64() * 1e6
    );
    println!(
        "  evaluation          {:>8.1} ns = {:.2} M evals/s on one core (best of {ROUNDS} x {evals})",
        per_eval * 1e9,
        1e-6 / per_eval
    );
    println!(
        "  per graph node      {:>8.2} ns (target < 10 ns); per instruction {:.2} ns",
        per_eval * 1e9 / nodes as f64,
        per_eval * 1e9 / program.len() as f64
    );
}
