//! Tone reproduction of `graphs/charcoal.shade` (thesis ch. 3): a lit surface must take the
//! tone its luminance selects, so the drawing's values follow the light.
//!
//! Nine upright squares face the camera, each turned about the vertical so that one white
//! directional light meets it at N·L = (k + 0.5) / 9, the middle of tone bin k of the
//! zero-degree B-spline ramp. With ambient occlusion, outline, specular and the shadow layer
//! off, square k shows tone k alone; the mean 8-bit value of its interior pixels must equal the
//! mean 8-bit value of `graphs/tones/tone_k.png` within 2 % of full scale.
//! The strips are squares in a 3x3 grid, uv-mapped (`mapping = 1`, `scale = 1`) so that each
//! shows exactly one whole tile: the tones vary at large scales, and a part of a tile can be
//! far from the tile's mean. For the same reason the tones repeat here (`stochasticTiling = 0`):
//! a stochastic layout shows a random tile-sized piece of the tone, whose mean strays from the
//! file's by the tone's large-scale variation (up to 0.06 measured); stochastic tiling keeps
//! the histogram over large areas (`texture::stochastic`'s unit tests).

use crate::support::style as common;

use common::{file_mean, render, ROOT};

/// Image size: each square's tile of 256 texels covers about 263 pixels. Shown smaller, a
/// pixel averages several texels in linear light, and the 8-bit mean of such a pixel is
/// lighter than the file's 8-bit mean (sRGB encoding is concave): measured at 128 px
/// (2.6 texels a pixel) the darker tones came out up to 6 % of full scale too light, at 768
/// px still up to 1.7 %, at 1000 px under 1 %.
const SIZE: u32 = 1000;

/// Direction the light comes from, degrees from the camera axis toward +x.
const LIGHT_ANGLE: f64 = 50.0;

/// The recipe: square k (one whole uv tile of its tone) in a 3x3 grid, read left to right and
/// top to bottom, turned about the vertical so that N·L = (k + 0.5) / 9.
fn recipe(size: u32, spp: u32) -> String {
    let mut s = format!(
        "width = {size}\nheight = {size}\nspp = {spp}\nbackground = [1.0, 0.0, 0.0]\n\
         [shading]\ngraph = \"{ROOT}/graphs/charcoal.shade\"\n\
         set = {{ aoWeight = 0, lineWidth = 0, shadowLight = 1, specularThreshold = 2, \
         mapping = 1, scale = 1, stochasticTiling = 0 }}\n"
    );
    for k in 0..9 {
        let t = (k as f64 + 0.5) / 9.0;
        // normal (sin phi, 0, cos phi) against the light (sin a, 0, cos a): cos(a - phi) = t
        let phi = LIGHT_ANGLE - t.acos().to_degrees();
        // rotate = [90, 0, z] turns the +y plane normal into (-sin z, 0, cos z)
        s += &format!(
            "[[object]]\nshape = \"plane\"\nsize = [1.0]\n\
             translate = [{:.4}, {:.4}, 0]\nrotate = [90, 0, {:.4}]\n",
            1.2 * (k % 3) as f64 - 1.2,
            1.2 - 1.2 * (k / 3) as f64,
            -phi
        );
    }
    let a = LIGHT_ANGLE.to_radians();
    s += &format!(
        "[[light]]\nname = \"sun\"\ntype = \"directional\"\ndirection = [{:.6}, 0, {:.6}]\n\
         intensity = 1.0\n[camera]\nposition = [0, 0, 20]\nlook_at = [0, 0, 0]\nfov = 10.9\n",
        -a.sin(),
        -a.cos()
    );
    s
}

/// Mean grey (in [0, 1]) of each square, row by row from the top, left to right. A square's
/// pixel is grey (the red background is not) and so are its eight neighbours, which drops the
/// anti-aliased rims; squares are the runs of columns, within runs of rows, holding such pixels.
fn square_means(img: &image::RgbImage) -> Vec<f64> {
    let (w, h) = img.dimensions();
    let grey = |x: u32, y: u32| {
        let [r, g, b] = img.get_pixel(x, y).0;
        r.abs_diff(g) <= 2 && g.abs_diff(b) <= 2
    };
    let inner = |x: u32, y: u32| {
        (x.saturating_sub(1)..=(x + 1).min(w - 1))
            .all(|i| (y.saturating_sub(1)..=(y + 1).min(h - 1)).all(|j| grey(i, j)))
    };
    let mask: Vec<Vec<bool>> = (0..h)
        .map(|y| (0..w).map(|x| inner(x, y)).collect())
        .collect();
    let mut means = Vec::new();
    for rows in runs(h, |y| mask[y as usize].iter().any(|&m| m)) {
        let hit = |x: u32| rows.clone().any(|y| mask[y as usize][x as usize]);
        for cols in runs(w, hit) {
            let (mut sum, mut n) = (0u64, 0u64);
            for y in rows.clone() {
                for x in cols.clone() {
                    if mask[y as usize][x as usize] {
                        sum += u64::from(img.get_pixel(x, y).0[1]);
                        n += 1;
                    }
                }
            }
            means.push(sum as f64 / n as f64 / 255.0);
        }
    }
    means
}

/// The maximal runs of `0..n` where `on` holds.
fn runs(n: u32, on: impl Fn(u32) -> bool) -> Vec<std::ops::Range<u32>> {
    let mut out = Vec::new();
    let mut start = None;
    for i in 0..=n {
        match (i < n && on(i), start) {
            (true, None) => start = Some(i),
            (false, Some(s)) => {
                out.push(s..i);
                start = None;
            }
            _ => {}
        }
    }
    out
}

fn tone_means() -> Vec<f64> {
    (0..9)
        .map(|k| file_mean(&format!("{ROOT}/graphs/tones/tone_{k}.png")))
        .collect()
}

#[test]
fn each_lit_square_lands_on_its_tone() {
    let dir = tempfile::tempdir().unwrap();
    let img = render(dir.path(), "bands", &recipe(SIZE, 1), &[]);
    let bands = square_means(&img);
    let tones = tone_means();
    assert_eq!(bands.len(), 9, "expected nine squares, found {bands:?}");
    for (k, (b, t)) in bands.iter().zip(&tones).enumerate() {
        println!(
            "tone {k}: square mean {b:.4}, tone mean {t:.4}, diff {:+.4}",
            b - t
        );
    }
    for (k, (b, t)) in bands.iter().zip(&tones).enumerate() {
        assert!(
            (b - t).abs() <= 0.02,
            "square {k} at N·L {:.3}: band mean {b:.4}, tone_{k}.png mean {t:.4}",
            (k as f64 + 0.5) / 9.0
        );
    }
}

#[test]
fn the_nine_tones_step_evenly() {
    let tones = tone_means();
    let steps: Vec<f64> = tones.windows(2).map(|p| p[1] - p[0]).collect();
    let mean_step = (tones[8] - tones[0]) / 8.0;
    println!("tone means {tones:.4?}, steps {steps:.4?}");
    for (k, s) in steps.iter().enumerate() {
        assert!(
            (s - mean_step).abs() <= 0.01,
            "step {k} -> {}: {s:.4}, the mean step is {mean_step:.4}",
            k + 1
        );
    }
}

/// Cross-hatching reaches the darks an artist puts in a shadow: the shipped still life has at
/// least 2 % of its pixels below 64/255 and its darkest 1 % at 40/255 or below (before the two
/// pressed dark layers: 95/255 and none below 64 at 960 x 720).
#[test]
fn crosshatching_closes_to_near_black_in_the_shadows() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("c.png");
    let out = std::process::Command::new(common::BIN)
        .current_dir(ROOT)
        .args(["render", "examples/still-life/crosshatch.toml", "-o"])
        .arg(&png)
        .args(["--width", "480", "--height", "360", "--spp", "2", "--quiet"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let img = image::open(&png).unwrap().to_luma8();
    let mut v: Vec<u8> = img.pixels().map(|p| p.0[0]).collect();
    v.sort_unstable();
    let first_percentile = v[v.len() / 100];
    let below_64 = v.iter().filter(|&&x| x < 64).count() as f64 / v.len() as f64;
    assert!(
        first_percentile <= 40,
        "darkest 1 % at {first_percentile}/255"
    );
    assert!(below_64 >= 0.02, "{:.2} % below 64/255", 100.0 * below_64);
}
