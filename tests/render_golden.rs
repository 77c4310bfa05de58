//! Golden images of small procedural scenes, compared with NVIDIA's FLIP perceptual metric.
//!
//! Each case renders `tests/golden/<case>.toml` (or the shared `scene.toml` with flags) and
//! compares with `tests/golden/<case>.png`. A mean FLIP error above [`THRESHOLD`] fails and
//! writes the render and the FLIP error map (magma) next to the golden image as
//! `<case>.actual.png` and `<case>.flip.png`.
//!
//! Re-bless (after an intended look change): `SHADETREE_BLESS=1 cargo test --test render_golden`
//! rewrites the golden PNGs; review them before committing.

use std::path::PathBuf;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_shadetree");
const ROOT: &str = env!("CARGO_MANIFEST_DIR");
const THRESHOLD: f32 = 0.02;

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
fn toon_box_and_ball() {
    golden("toon", None);
}

#[test]
fn default_graph_box_and_ball() {
    golden("default", Some("default.shade"));
}
