//! The fuzz corpus on stable Rust: `cargo test --test fuzz_replay` replays every checked-in
//! input of `fuzz/corpus/TARGET/` through the same target bodies the cargo-fuzz binaries use
//! (`fuzz/targets.rs`); none may panic.
//!
//! `SHADETREE_FUZZ_SECS=N cargo test --release --test fuzz_replay -- --ignored` mutates the
//! corpus for N CPU seconds per target (CPU, not wall time, so a run on a busy machine still
//! does the work asked for; default 60; `SHADETREE_FUZZ_TARGET=shade` for one) and
//! writes every input that panics to `fuzz/crashes/TARGET-HASH`; the input being run is kept in
//! `target/fuzz-current-TARGET` so a crash that aborts the process (a stack overflow) can be
//! recovered too.

#[path = "../fuzz/targets.rs"]
mod targets;

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn corpus(target: &str) -> Vec<(PathBuf, Vec<u8>)> {
    let dir = Path::new(ROOT).join("fuzz/corpus").join(target);
    let mut v: Vec<(PathBuf, Vec<u8>)> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .flatten()
        .map(|e| (e.path(), std::fs::read(e.path()).unwrap()))
        .collect();
    v.sort();
    v
}

/// Runs `f` on `data`; the panic message if it panicked.
fn run(f: fn(&[u8]), data: &[u8]) -> Option<String> {
    catch_unwind(AssertUnwindSafe(|| f(data))).err().map(|p| {
        p.downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| p.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".into())
    })
}

#[test]
fn the_corpus_replays_without_a_panic() {
    let mut failures = Vec::new();
    let mut total = 0;
    for (name, f) in targets::TARGETS {
        let inputs = corpus(name);
        assert!(!inputs.is_empty(), "fuzz/corpus/{name} is empty");
        for (path, data) in inputs {
            total += 1;
            if let Some(msg) = run(*f, &data) {
                failures.push(format!("{}: {msg}", path.display()));
            }
        }
    }
    assert!(total >= 100, "only {total} corpus inputs");
    assert!(failures.is_empty(), "panics:\n{}", failures.join("\n"));
}

/// A small deterministic generator (xorshift), so a run can be repeated from its seed.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// Tokens worth inserting: syntax of every input language and the numbers that break code.
const TOKENS: &[&str] = &[
    "(",
    ")",
    "{",
    "}",
    "[",
    "]",
    "\"",
    ",",
    ":",
    "=",
    "\n",
    "\r",
    "\r\n",
    "let ",
    "shader ",
    "out ",
    "import ",
    "test ",
    "expect ",
    "within ",
    "given ",
    "float ",
    "color ",
    "texture ",
    "#ff0000",
    "rgb(1,0,0)",
    "nan",
    "inf",
    "-inf",
    "1e39",
    "-0",
    "0",
    "4294967295",
    "9223372036854775807",
    "-1",
    "0.5",
    "true",
    "null",
    "\"graph\"",
    "\"nodes\"",
    "\"edges\"",
    "\"uri\"",
    "\"byteLength\"",
    "\"accessors\"",
    "\"count\"",
    "\"min\"",
    "\"max\"",
    "\"matrix\"",
    "\"input\"",
    "\"output\"",
    "\"samplers\"",
    "\"channels\"",
    "data:;base64,AAAA",
    "../",
    "/dev/zero",
    "%2e%2e/",
    "subdivisions = ",
    "segments = ",
    "samples = ",
    "fps = ",
    "frames = ",
    "fov = ",
    "[params]\n",
    "[[object]]\n",
    "[[light]]\n",
    "[camera]\n",
    "[animation]\n",
    "[[animate]]\n",
    "shape = \"plane\"\n",
    "shape = \"lathe\"\n",
    "shape = \"sphere\"\n",
    "lerp(",
    "ramp(",
    "clamp(",
    "image(",
    "luminance(",
    "é",
    "\u{fffd}",
    "\0",
];

fn mutate(rng: &mut Rng, input: &[u8], pool: &[Vec<u8>]) -> Vec<u8> {
    let mut v = input.to_vec();
    for _ in 0..1 + rng.below(4) {
        let at = rng.below(v.len() + 1);
        match rng.below(7) {
            0 if !v.is_empty() => {
                let i = rng.below(v.len());
                v[i] ^= 1 << rng.below(8);
            }
            1 if !v.is_empty() => {
                let end = (at + 1 + rng.below(16)).min(v.len());
                v.drain(at.min(end)..end);
            }
            2 => {
                let t = TOKENS[rng.below(TOKENS.len())].as_bytes();
                v.splice(at..at, t.iter().copied());
            }
            3 if !v.is_empty() => {
                let (a, b) = (rng.below(v.len()), rng.below(v.len()));
                let (a, b) = (a.min(b), a.max(b).min(a.min(b) + 256));
                let chunk = v[a..b].to_vec();
                v.splice(at..at, chunk);
            }
            4 => {
                let other = &pool[rng.below(pool.len())];
                if !other.is_empty() {
                    let a = rng.below(other.len());
                    let b = (a + rng.below(512)).min(other.len());
                    v.splice(at..at, other[a..b].iter().copied());
                }
            }
            5 => {
                let digits = ["0", "1", "255", "65536", "1000000", "-7", "3.5", "1e20"];
                v.splice(at..at, digits[rng.below(digits.len())].bytes());
            }
            _ => {
                let t = TOKENS[rng.below(TOKENS.len())].as_bytes();
                v.extend(t);
            }
        }
    }
    v.truncate(64 * 1024);
    v
}

/// CPU time of this thread (the mutation loop runs on one).
fn cpu_time() -> Duration {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `t` is a valid timespec for the call to fill.
    unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) };
    Duration::new(t.tv_sec as u64, t.tv_nsec as u32)
}

fn hash(data: &[u8]) -> u64 {
    data.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x100_0000_01b3)
    })
}

#[test]
#[ignore = "mutation fuzzing: run with --ignored and SHADETREE_FUZZ_SECS"]
fn mutate_the_corpus() {
    let secs: u64 = std::env::var("SHADETREE_FUZZ_SECS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(60);
    let only = std::env::var("SHADETREE_FUZZ_TARGET").ok();
    let crashes = Path::new(ROOT).join("fuzz/crashes");
    let current_dir = Path::new(ROOT).join("target");
    std::fs::create_dir_all(&current_dir).ok();
    // Panics are expected and caught; keep the log to one line per new crash.
    std::panic::set_hook(Box::new(|_| {}));
    let mut report = Vec::new();
    for (name, f) in targets::TARGETS {
        if only.as_deref().is_some_and(|o| o != *name) {
            continue;
        }
        let mut pool: Vec<Vec<u8>> = corpus(name).into_iter().map(|(_, d)| d).collect();
        let seed = std::env::var("SHADETREE_FUZZ_SEED")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(0x9e37_79b9_7f4a_7c15u64);
        let mut rng = Rng(seed ^ hash(name.as_bytes()) | 1);
        let current = current_dir.join(format!("fuzz-current-{name}"));
        let (start, wall) = (cpu_time(), Instant::now());
        let (mut execs, mut found) = (0u64, 0u64);
        while cpu_time() - start < Duration::from_secs(secs) {
            let base = pool[rng.below(pool.len())].clone();
            let input = mutate(&mut rng, &base, &pool);
            std::fs::write(&current, &input).ok();
            execs += 1;
            if let Some(msg) = run(*f, &input) {
                found += 1;
                std::fs::create_dir_all(&crashes).ok();
                let p = crashes.join(format!("{name}-{:016x}", hash(&input)));
                std::fs::write(&p, &input).ok();
                eprintln!("{name}: panic `{msg}` -> {}", p.display());
            } else if rng.below(64) == 0 && pool.len() < 4096 {
                // Keep a few mutants as parents, so mutations compound.
                pool.push(input);
            }
        }
        report.push(format!(
            "{name}: {execs} executions in {secs} CPU s ({:.0} s wall), {found} panics",
            wall.elapsed().as_secs_f64()
        ));
    }
    let _ = std::panic::take_hook();
    eprintln!("{}", report.join("\n"));
}
