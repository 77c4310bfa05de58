//! Golden images of the thesis looks at small size: `tests/style/still_life.toml` rendered
//! through `graphs/charcoal.shade`, `graphs/crosshatch.shade` and `graphs/hatching-tam.shade`,
//! compared with `tests/style/<case>.png` by NVIDIA's FLIP (the same metric and threshold as
//! tests/render_golden.rs). A failure writes `<case>.actual.png` and `<case>.flip.png` beside
//! the golden image.
//!
//! Re-bless after an intended look change: `SHADETREE_BLESS=1 cargo test --test style_golden`,
//! then review the PNGs before committing.

#[path = "support/golden.rs"]
mod golden;

use std::path::PathBuf;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_shadetree");
const ROOT: &str = env!("CARGO_MANIFEST_DIR");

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
    golden::compare(case, &got, &want);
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
