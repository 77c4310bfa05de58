//! Golden images of small procedural scenes, compared with NVIDIA's FLIP perceptual metric.
//!
//! Each case renders `tests/golden/<case>.toml` (or the shared `scene.toml` with flags) and
//! compares with `tests/golden/<case>.png`. A mean FLIP error above `golden::THRESHOLD` fails and
//! writes the render and the FLIP error map (magma) next to the golden image as
//! `<case>.actual.png` and `<case>.flip.png`.
//!
//! Re-bless (after an intended look change): `SHADETREE_BLESS=1 cargo test --test render_golden`
//! rewrites the golden PNGs; review them before committing.

#[path = "support/golden.rs"]
mod golden;

use std::path::PathBuf;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_shadetree");
const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn golden(case: &str, graph: Option<&str>) {
    let dir = PathBuf::from(format!("{ROOT}/tests/golden"));
    let want = dir.join(format!("{case}.png"));
    let tmp = tempfile::tempdir().unwrap();
    let got = tmp.path().join("got.png");
    let mut args = vec![
        "render".to_string(),
        dir.join("scene.toml").display().to_string(),
        "-o".into(),
        got.display().to_string(),
        "--quiet".into(),
    ];
    if let Some(g) = graph {
        args.extend(["--graph".into(), format!("{ROOT}/graphs/{g}")]);
    }
    let o = Command::new(BIN).args(&args).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    golden::compare(case, &got, &want);
}

#[test]
fn toon_box_and_ball() {
    golden("toon", None);
}

#[test]
fn default_graph_box_and_ball() {
    golden("default", Some("default.shade"));
}
