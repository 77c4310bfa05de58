//! Golden images of the thesis looks at small size: `tests/style/still_life.toml` rendered
//! through `graphs/charcoal.shade`, `graphs/crosshatch.shade` and `graphs/hatching-tam.shade`,
//! compared with `tests/style/<case>.png` by NVIDIA's FLIP (the same metric and threshold as
//! tests/render_golden.rs). A failure writes `<case>.actual.png` and `<case>.flip.png` beside
//! the golden image.
//!
//! Re-bless after an intended look change: `SHADETREE_BLESS=1 cargo test --test style_golden`,
//! then review the PNGs before committing.

use std::path::PathBuf;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_shadetree");
const ROOT: &str = env!("CARGO_MANIFEST_DIR");
const THRESHOLD: f32 = 0.02;

fn golden(case: &str, graph: &str) {
    let dir = PathBuf::from(format!("{ROOT}/tests/style"));
    let want = dir.join(format!("{case}.png"));
    let tmp = tempfile::tempdir().unwrap();
    let got = tmp.path().join("got.png");
    let o = Command::new(BIN)
        .arg("render")
        .arg(dir.join("still_life.toml"))
        .arg("-o")
        .arg(&got)
        .args(["--quiet", "--graph", &format!("{ROOT}/graphs/{graph}")])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    if std::env::var_os("SHADETREE_BLESS").is_some() {
        std::fs::copy(&got, &want).unwrap();
        return;
    }
    let a = image::open(&want)
        .unwrap_or_else(|e| panic!("{}: {e} (bless with SHADETREE_BLESS=1)", want.display()))
        .to_rgb8();
    let b = image::open(&got).unwrap().to_rgb8();
    assert_eq!(a.dimensions(), b.dimensions());
    let (w, h) = a.dimensions();
    let map = nv_flip::flip(
        nv_flip::FlipImageRgb8::with_data(w, h, a.as_raw()),
        nv_flip::FlipImageRgb8::with_data(w, h, b.as_raw()),
        nv_flip::DEFAULT_PIXELS_PER_DEGREE,
    );
    let mean = nv_flip::FlipPool::from_image(&map).mean();
    if mean > THRESHOLD {
        std::fs::copy(&got, dir.join(format!("{case}.actual.png"))).unwrap();
        let vis = map.apply_color_lut(&nv_flip::magma_lut());
        image::RgbImage::from_raw(w, h, vis.to_vec())
            .unwrap()
            .save(dir.join(format!("{case}.flip.png")))
            .unwrap();
        panic!("{case}: mean FLIP {mean} > {THRESHOLD}; see {case}.actual.png / {case}.flip.png");
    }
}

#[test]
fn charcoal_still_life() {
    golden("charcoal", "charcoal.shade");
}

#[test]
fn crosshatch_still_life() {
    golden("crosshatch", "crosshatch.shade");
}

#[test]
fn hatching_tam_still_life() {
    golden("hatching_tam", "hatching-tam.shade");
}
