//! The golden-image comparison shared by the render, style and example tests.
//!
//! A render is compared with its golden PNG by NVIDIA's FLIP perceptual metric; a mean error
//! above [`THRESHOLD`] fails and writes the render and the FLIP error map (magma) next to the
//! golden image as `<case>.actual.png` and `<case>.flip.png`. `SHADETREE_BLESS=1` rewrites the
//! golden images instead (review them before committing).

use std::path::Path;

pub const THRESHOLD: f32 = 0.02;

pub fn compare(case: &str, got: &Path, want: &Path) {
    if std::env::var_os("SHADETREE_BLESS").is_some() {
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
