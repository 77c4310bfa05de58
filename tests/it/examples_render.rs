//! Every example under `examples/` runs through the real CLI, from the repository root as the
//! README says, at a tiny size; the still lifes also have golden images in
//! `tests/golden/examples/` (FLIP, as in `tests/it/render_golden.rs`); the synthesis pipeline of
//! `examples/synthesis/run.sh` runs at a tiny size in a scratch copy of the repository layout;
//! and `gif` joins rendered frames.
//!
//! Re-bless the still-life goldens (after an intended look change):
//! `SHADETREE_BLESS=1 cargo test --test it examples_render`; review them before committing.

use crate::support::golden;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_shadetree");
const ROOT: &str = env!("CARGO_MANIFEST_DIR");
const TINY: [&str; 6] = ["--width", "48", "--height", "36", "--spp", "1"];

/// Runs the CLI in `cwd` (the README's commands run from the repository root).
fn shadetree_in(cwd: &Path, args: &[&str]) -> Output {
    Command::new(BIN)
        .current_dir(cwd)
        .args(args)
        .output()
        .unwrap()
}

fn ok(o: &Output) {
    assert!(
        o.status.success(),
        "exit {:?}\n{}",
        o.status.code(),
        String::from_utf8_lossy(&o.stderr)
    );
}

fn recipes(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            recipes(&p, out);
        } else if p.extension().is_some_and(|e| e == "toml") {
            out.push(p);
        }
    }
}

/// The synthesis recipe reads tones that `run.sh` makes first; its own test makes them.
const NEEDS_RUN_SH: &str = "examples/synthesis/render.toml";

#[test]
fn every_example_recipe_renders_at_a_tiny_size() {
    let root = Path::new(ROOT);
    let mut all = Vec::new();
    recipes(&root.join("examples"), &mut all);
    let tmp = tempfile::tempdir().unwrap();
    let mut rendered = 0;
    for recipe in &all {
        let rel = recipe.strip_prefix(root).unwrap();
        if rel == Path::new(NEEDS_RUN_SH) {
            continue;
        }
        let rel_s = rel.to_str().unwrap();
        let animated = std::fs::read_to_string(recipe)
            .unwrap()
            .contains("[animation]");
        let name = rel_s.replace(['/', '.'], "_");
        let out = tmp.path().join(if animated {
            format!("{name}_####.png")
        } else {
            format!("{name}.png")
        });
        let out_s = out.to_str().unwrap();
        let mut args = vec!["render", rel_s, "-o", out_s];
        args.extend(TINY);
        args.push("--quiet");
        if animated {
            args.extend(["--frames", "1..2"]);
        }
        let o = shadetree_in(root, &args);
        assert!(
            o.status.success(),
            "{rel_s}: exit {:?}\n{}",
            o.status.code(),
            String::from_utf8_lossy(&o.stderr)
        );
        if animated {
            let frame = |n: &str| {
                image::open(tmp.path().join(format!("{name}_{n}.png")))
                    .unwrap()
                    .to_rgb8()
            };
            // The turntables move the camera, so consecutive frames differ.
            assert_ne!(frame("0001"), frame("0002"), "{rel_s}: frames 1 and 2");
        } else {
            let img = image::open(&out).unwrap();
            assert_eq!((img.width(), img.height()), (48, 36), "{rel_s}");
        }
        rendered += 1;
    }
    // still-life (2) and mapping (2): a walk that found nothing must not pass.
    assert!(
        rendered >= 4,
        "only {rendered} recipes found under examples/"
    );
}

/// The still life at 96 x 72, one sample, against `tests/golden/examples/<case>.png`.
fn golden(case: &str, recipe: &str) {
    let size = ["--width", "96", "--height", "72", "--spp", "1"];
    let mut args = vec![recipe];
    args.extend(size);
    golden::render_matches("examples", case, Path::new(ROOT), &args);
}

#[test]
fn still_life_charcoal_matches_its_golden_image() {
    golden("charcoal", "examples/still-life/charcoal.toml");
}

#[test]
fn still_life_crosshatch_matches_its_golden_image() {
    golden("crosshatch", "examples/still-life/crosshatch.toml");
}

/// The steps of `examples/synthesis/run.sh` at 32 pixels, in a scratch folder laid out like
/// the repository (the recipe names its tones from the root), ending in the Figure 5.3 render.
#[cfg(unix)]
#[test]
fn synthesis_pipeline_renders_with_its_own_tones() {
    let root = Path::new(ROOT);
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    std::os::unix::fs::symlink(root.join("graphs"), t.join("graphs")).unwrap();
    let syn = t.join("examples/synthesis");
    std::fs::create_dir_all(syn.join("out/synth")).unwrap();
    std::fs::copy(
        root.join("examples/synthesis/render.toml"),
        syn.join("render.toml"),
    )
    .unwrap();
    let out = "examples/synthesis/out";
    ok(&shadetree_in(
        t,
        &["gen", "charcoal", "-o", out, "--tones", "9", "--size", "32"],
    ));
    let input = format!("{out}/tone_7.png");
    let mut synthesized = Vec::new();
    for (i, goal) in ["20", "48", "76", "104", "132", "160", "188", "216", "240"]
        .iter()
        .enumerate()
    {
        let o = format!("{out}/synth/synth_{i}.png");
        ok(&shadetree_in(
            t,
            &["synth", &input, "-o", &o, "--goal", goal, "--kernel", "5"],
        ));
        synthesized.push(o);
    }
    let mut args = vec!["tones"];
    args.extend(synthesized.iter().map(String::as_str));
    args.extend([
        "-o",
        "examples/synthesis/out/tones",
        "--normalize",
        "--tileable",
    ]);
    ok(&shadetree_in(t, &args));
    let mut args = vec![
        "render",
        "examples/synthesis/render.toml",
        "-o",
        "synth.png",
        "--quiet",
        // `graphs` is a symlink out of this folder; the path policy follows it and asks.
        "--allow-path",
        "graphs",
    ];
    args.extend(TINY);
    ok(&shadetree_in(t, &args));
    let img = image::open(t.join("synth.png")).unwrap();
    assert_eq!((img.width(), img.height()), (48, 36));
}
