//! Golden images of small procedural scenes, compared with NVIDIA's FLIP perceptual metric.
//!
//! Each case renders the shared `tests/golden/scene.toml` (with a graph flag) and compares with
//! `tests/golden/render/<case>.png` (see `tests/it/support/golden.rs` for the metric and what a
//! failure leaves behind).
//!
//! Re-bless (after an intended look change): `SHADETREE_BLESS=1 cargo test --test it render_golden`
//! rewrites the golden PNGs; review them before committing.

use crate::support::golden;

use std::path::Path;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn golden(case: &str, graph: Option<&str>) {
    let scene = format!("{ROOT}/tests/golden/scene.toml");
    let graph = graph.map(|g| format!("{ROOT}/graphs/{g}"));
    // The recipe animates frames 1..2; the golden image is frame 2.
    let mut args = vec![scene.as_str(), "--frames", "2..2"];
    if let Some(g) = &graph {
        args.extend(["--graph", g.as_str()]);
    }
    golden::render_matches("render", case, Path::new(ROOT), &args);
}

#[test]
fn toon_box_and_ball() {
    golden("toon", None);
}

#[test]
fn default_graph_box_and_ball() {
    golden("default", Some("default.shade"));
}
