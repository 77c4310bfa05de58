//! The golden-image comparison shared by the render, style and example tests, and the one
//! bless switch of the test suite.
//!
//! Golden images live in `tests/golden/<suite>/<case>.png`. A render is compared with its
//! golden PNG by NVIDIA's FLIP perceptual metric; a mean error above [`THRESHOLD`] over the
//! image, or above [`BLOCK_THRESHOLD`] over any 8x8 block (a local defect), fails and writes
//! the render and the FLIP error map (magma) next to the golden image as `<case>.actual.png`
//! and `<case>.flip.png`. `SHADETREE_BLESS=1` (and only that value)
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
    let flip = score(&a, &b).unwrap_or_else(|e| panic!("{case}: {e}"));
    if let Err(why) = flip.verdict() {
        let dir = want.parent().unwrap();
        std::fs::copy(got, dir.join(format!("{case}.actual.png"))).unwrap();
        flip.error_map()
            .save(dir.join(format!("{case}.flip.png")))
            .unwrap();
        panic!("{case}: {why}; see {case}.actual.png / {case}.flip.png");
    }
}

/// Side of the square blocks [`BLOCK_THRESHOLD`] caps.
pub const BLOCK: u32 = 8;

/// Cap on the mean FLIP of any [`BLOCK`] x [`BLOCK`] block. The mean over the whole image
/// dilutes a local defect by the image's area (an 8x8 block of the darkest tone painted white
/// in the 96x72 charcoal example moves it by about 0.012, under [`THRESHOLD`]); the same block
/// scores about 0.88 here. Today's renders score at most 0.07 (`render/toon` and
/// `render/default`; `examples/charcoal` 0.015, the style goldens 0): the cap leaves them
/// more than three times that, for another instruction set's rounding, and stays far below a
/// visible defect.
pub const BLOCK_THRESHOLD: f32 = 0.25;

/// The FLIP comparison of a render with its golden image.
pub struct Flip {
    pub width: u32,
    pub height: u32,
    /// Per-pixel FLIP, row-major.
    pub map: Vec<f32>,
    /// Mean over the whole image.
    pub mean: f32,
    /// The worst block: its mean FLIP and its top-left corner (x, y).
    pub worst_block: (f32, u32, u32),
}

/// FLIP of `got` against `want`; an error if their sizes differ.
pub fn score(want: &image::RgbImage, got: &image::RgbImage) -> Result<Flip, String> {
    if want.dimensions() != got.dimensions() {
        return Err(format!(
            "size {:?} differs from the golden image's {:?}",
            got.dimensions(),
            want.dimensions()
        ));
    }
    let (w, h) = want.dimensions();
    let map = nv_flip::flip(
        nv_flip::FlipImageRgb8::with_data(w, h, want.as_raw()),
        nv_flip::FlipImageRgb8::with_data(w, h, got.as_raw()),
        nv_flip::DEFAULT_PIXELS_PER_DEGREE,
    );
    let mean = nv_flip::FlipPool::from_image(&map).mean();
    let map = map.to_vec();
    let worst_block = worst_block(&map, w, h, BLOCK);
    Ok(Flip {
        width: w,
        height: h,
        map,
        mean,
        worst_block,
    })
}

/// The highest mean of `map` (`w` x `h`, row-major) over every `n` x `n` window (every
/// position, so a defect is not split across a grid), with the window's top-left corner. A
/// smaller image is one window.
fn worst_block(map: &[f32], w: u32, h: u32, n: u32) -> (f32, u32, u32) {
    let (w, h) = (w as usize, h as usize);
    let (bw, bh) = (n.min(w as u32) as usize, n.min(h as u32) as usize);
    let sums = super::plane::SummedArea::new(map, w, h);
    let mut worst = (0f32, 0, 0);
    for y in 0..=h.saturating_sub(bh) {
        for x in 0..=w.saturating_sub(bw) {
            let m = sums.mean(x, y, x + bw, y + bh) as f32;
            if m > worst.0 {
                worst = (m, x as u32, y as u32);
            }
        }
    }
    worst
}

impl Flip {
    /// `Ok` if both the image's mean and its worst block are under their caps, else what
    /// failed, with both measures and where the worst block is.
    pub fn verdict(&self) -> Result<(), String> {
        let (block, x, y) = self.worst_block;
        let measures = format!(
            "mean FLIP {:.4} (cap {THRESHOLD}), worst {BLOCK}x{BLOCK} block mean FLIP {block:.4} \
             (cap {BLOCK_THRESHOLD}) at x {x}..{}, y {y}..{}",
            self.mean,
            x + BLOCK.min(self.width),
            y + BLOCK.min(self.height)
        );
        if self.mean > THRESHOLD || block > BLOCK_THRESHOLD {
            Err(measures)
        } else {
            Ok(())
        }
    }

    /// The FLIP error map in magma, for a reviewer.
    pub fn error_map(&self) -> image::RgbImage {
        let map = nv_flip::FlipImageFloat::with_data(self.width, self.height, &self.map);
        let vis = map.apply_color_lut(&nv_flip::magma_lut());
        image::RgbImage::from_raw(self.width, self.height, vis.to_vec()).unwrap()
    }
}

/// The comparison itself on a real golden image, in memory (nothing under `tests/golden` is
/// written): unchanged it passes; an 8x8 block of its darkest tone painted paper white, a
/// defect the whole-image mean alone lets through, fails, and the message says where.
#[test]
fn a_golden_with_an_8x8_defect_fails_and_an_unchanged_one_passes() {
    let want = image::open(golden_path("examples", "charcoal"))
        .unwrap()
        .to_rgb8();
    let same = score(&want, &want).unwrap();
    assert_eq!(same.verdict(), Ok(()));
    assert_eq!(same.worst_block.0, 0.0);

    // The darkest 8x8 block (by summed luma), as the reviewer's defect was placed.
    let (w, h) = want.dimensions();
    let luma = |x: u32, y: u32| {
        let p = want.get_pixel(x, y).0;
        p[0] as u32 * 2126 + p[1] as u32 * 7152 + p[2] as u32 * 722
    };
    let (mut best, mut at) = (u64::MAX, (0, 0));
    for y in 0..=h - BLOCK {
        for x in 0..=w - BLOCK {
            let sum: u64 = (y..y + BLOCK)
                .flat_map(|yy| (x..x + BLOCK).map(move |xx| (xx, yy)))
                .map(|(xx, yy)| luma(xx, yy) as u64)
                .sum();
            if sum < best {
                (best, at) = (sum, (x, y));
            }
        }
    }
    let mut got = want.clone();
    for y in at.1..at.1 + BLOCK {
        for x in at.0..at.0 + BLOCK {
            got.put_pixel(x, y, image::Rgb([255, 255, 255]));
        }
    }
    let flip = score(&want, &got).unwrap();
    assert!(
        flip.mean <= THRESHOLD,
        "the whole-image mean {} alone would catch this; the test no longer shows the cap's use",
        flip.mean
    );
    let why = flip
        .verdict()
        .expect_err("an 8x8 white block in the darkest tone must fail");
    eprintln!("the defect's verdict: {why}");
    assert!(
        why.contains(&format!(
            "at x {}..{}, y {}..{}",
            at.0,
            at.0 + 8,
            at.1,
            at.1 + 8
        )),
        "{why}"
    );
}
