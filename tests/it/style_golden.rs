//! Golden images of the thesis looks at small size: `tests/style/still_life.toml` rendered
//! through `graphs/charcoal.shade`, `graphs/crosshatch.shade` and `graphs/hatching-tam.shade`,
//! compared with `tests/golden/style/<case>.png` by NVIDIA's FLIP (the same metric and
//! threshold as tests/it/render_golden.rs, in `tests/it/support/golden.rs`).
//!
//! Re-bless after an intended look change: `SHADETREE_BLESS=1 cargo test --test it style_golden`,
//! then review the PNGs before committing.

use crate::support::golden;

use std::path::Path;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn golden(case: &str, graph: &str) {
    let recipe = format!("{ROOT}/tests/style/still_life.toml");
    let graph = format!("{ROOT}/graphs/{graph}");
    golden::render_matches(
        "style",
        case,
        Path::new(ROOT),
        &[&recipe, "--graph", &graph],
    );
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
