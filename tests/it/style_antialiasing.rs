//! Hatching does not alias: `graphs/crosshatch.shade` on a ground plane receding toward the
//! horizon. Far away a pixel covers many stroke tiles; mip-mapped (trilinear) lookups average
//! them, so the far drawing settles to an even grey, while nearest-texel lookups pick one
//! stroke or gap at random per pixel and the far field turns to noise (moiré).
//!
//! Metric ("blockiness"): the image is read as 8-bit luma (0.299 R + 0.587 G + 0.114 B),
//! cut into 4x4-pixel blocks, and for a band of rows the standard deviation of the block means
//! is taken. `far` is the top band (rows 0..16, the plane 8.6 to about 20 units away), `near`
//! the bottom band (rows 48..64, about 1 unit away, where strokes are resolved and block means
//! vary with the strokes). Strokes tile 30 times per uv unit (0.75 units a tile) and there is
//! one sample per pixel, so only the texture filter averages. Passing: far < 0.5 near. With `--set mipmap=0` the same render
//! must fail it.

use crate::support::style as common;

use common::{render, ROOT};

const RECIPE: &str = r#"
width = 96
height = 64
spp = 1
background = [1.0, 0.0, 0.0]
[[object]]
name = "ground"
shape = "plane"
size = [40.0]
[[light]]
name = "sun"
type = "directional"
direction = [0, -1, -1.732]
intensity = 1.0
[camera]
position = [0, 1, 0]
look_at = [0, 0, -2]
fov = 40
"#;

/// Far band must be at most this fraction of the near band's block-mean deviation.
const RATIO: f64 = 0.5;

/// Standard deviation of the 4x4 block means of luma over rows `rows` (multiples of 4).
fn block_sd(img: &image::RgbImage, rows: std::ops::Range<u32>) -> f64 {
    let luma = |x: u32, y: u32| {
        let [r, g, b] = img.get_pixel(x, y).0;
        0.299 * f64::from(r) + 0.587 * f64::from(g) + 0.114 * f64::from(b)
    };
    let mut means = Vec::new();
    for by in rows.step_by(4) {
        for bx in (0..img.width()).step_by(4) {
            let sum: f64 = (0..4)
                .flat_map(|j| (0..4).map(move |i| (bx + i, by + j)))
                .map(|(x, y)| luma(x, y))
                .sum();
            means.push(sum / 16.0 / 255.0);
        }
    }
    let n = means.len() as f64;
    let mean = means.iter().sum::<f64>() / n;
    (means.iter().map(|m| (m - mean).powi(2)).sum::<f64>() / n).sqrt()
}

/// (far, near) block deviations of the plane rendered with `mipmap`.
fn far_near(mipmap: &str) -> (f64, f64) {
    let dir = tempfile::tempdir().unwrap();
    let graph = format!("{ROOT}/graphs/crosshatch.shade");
    let set = format!("mipmap={mipmap}");
    let img = render(
        dir.path(),
        "plane",
        RECIPE,
        &[
            "--graph",
            &graph,
            "--set",
            "lineWidth=0",
            "--set",
            "repeat=30",
            "--set",
            &set,
        ],
    );
    assert!(
        (0..img.width()).all(|x| img.get_pixel(x, 0).0 != [255, 0, 0]),
        "the plane must fill the top row (no background)"
    );
    let (far, near) = (block_sd(&img, 0..16), block_sd(&img, 48..64));
    println!(
        "mipmap {mipmap}: far {far:.4}, near {near:.4}, ratio {:.3}",
        far / near
    );
    (far, near)
}

#[test]
fn mip_mapped_hatching_settles_to_grey_in_the_distance() {
    let (far, near) = far_near("1");
    assert!(
        far < RATIO * near,
        "far block deviation {far:.4} is not below {RATIO} x near {near:.4}"
    );
}

#[test]
fn without_mip_maps_the_distance_aliases() {
    let (far, near) = far_near("0");
    assert!(
        far >= RATIO * near,
        "nearest lookups should alias: far {far:.4} vs near {near:.4}"
    );
}
