//! The golden-image comparison shared by the render, style and example tests, and the one
//! bless switch of the test suite.
//!
//! Golden images live in `tests/golden/<suite>/<case>.png`. A render is compared with its
//! golden PNG by NVIDIA's FLIP perceptual metric; a mean error above [`THRESHOLD`] fails and
//! writes the render and the FLIP error map (magma) next to the golden image as
//! `<case>.actual.png` and `<case>.flip.png`. `SHADETREE_BLESS=1` (and only that value)
//! rewrites the golden images instead (review them before committing).

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Command;

pub const THRESHOLD: f32 = 0.02;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// Whether this run rewrites snapshots instead of comparing with them: `SHADETREE_BLESS=1`.
pub fn bless() -> bool {
    std::env::var_os("SHADETREE_BLESS").is_some_and(|v| v == "1")
}

/// The golden image of `case` in `suite`.
pub fn golden_path(suite: &str, case: &str) -> PathBuf {
    Path::new(ROOT).join(format!("tests/golden/{suite}/{case}.png"))
}

/// Runs `shadetree render ARGS -o OUT --quiet` (the real binary) in `cwd` and compares OUT
/// with the golden image of `case` in `suite`.
pub fn render_matches(suite: &str, case: &str, cwd: &Path, args: &[&str]) {
    let tmp = tempfile::tempdir().unwrap();
    let got = tmp.path().join("got.png");
    let o = Command::new(env!("CARGO_BIN_EXE_shadetree"))
        .current_dir(cwd)
        .arg("render")
        .args(args)
        .arg("-o")
        .arg(&got)
        .arg("--quiet")
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "{case}: exit {:?}\n{}",
        o.status.code(),
        String::from_utf8_lossy(&o.stderr)
    );
    compare(case, &got, &golden_path(suite, case));
}

pub fn compare(case: &str, got: &Path, want: &Path) {
    if bless() {
        std::fs::create_dir_all(want.parent().unwrap()).unwrap();
        std::fs::copy(got, want).unwrap();
        return;
    }
    let a = image::open(want)
        .unwrap_or_else(|e| panic!("{}: {e} (bless with SHADETREE_BLESS=1)", want.display()))
        .to_rgb8();
    let b = image::open(got).unwrap().to_rgb8();
    assert_eq!(
        a.dimensions(),
        b.dimensions(),
        "{case}: size differs from the golden image"
    );
    let (w, h) = a.dimensions();
    let map = nv_flip::flip(
        nv_flip::FlipImageRgb8::with_data(w, h, a.as_raw()),
        nv_flip::FlipImageRgb8::with_data(w, h, b.as_raw()),
        nv_flip::DEFAULT_PIXELS_PER_DEGREE,
    );
    let mean = nv_flip::FlipPool::from_image(&map).mean();
    if mean > THRESHOLD {
        let dir = want.parent().unwrap();
        std::fs::copy(got, dir.join(format!("{case}.actual.png"))).unwrap();
        let vis = map.apply_color_lut(&nv_flip::magma_lut());
        image::RgbImage::from_raw(w, h, vis.to_vec())
            .unwrap()
            .save(dir.join(format!("{case}.flip.png")))
            .unwrap();
        panic!("{case}: mean FLIP {mean} > {THRESHOLD}; see {case}.actual.png / {case}.flip.png");
    }
}
