//! The harbour example measured as the painting it should be (issue 39): the sunlit house walls
//! take the golden light towards sunset, and the sea moves slowly enough to read as painted
//! water. Renders frames 0, 1, 46 and 47 of `examples/harbour/harbour.toml` with their layers.
//!
//! The numbers are at 640x400, which this test renders too (one sample a pixel keeps it
//! to seconds). `HARBOUR_BIN=path/to/shadetree` measures another build (say, the one before a
//! change) and `HARBOUR_REPORT=1` prints the numbers instead of asserting them:
//! `HARBOUR_BIN=... HARBOUR_REPORT=1 cargo test --test it harbour_motion -- --nocapture`.

use std::path::Path;
use std::process::Command;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");
/// The sea is the fourth object of the recipe.
const SEA: f32 = 3.0;
/// Object ids of `house0` .. `house11`: each house is followed by its roof, door and window.
const HOUSES: std::ops::Range<u32> = 0..12;
const W: u32 = 640;
const H: u32 = 400;

struct Frame {
    /// 8-bit sRGB beauty, as the viewer sees it.
    rgb: Vec<[f32; 3]>,
    id: Vec<f32>,
    sun: Vec<f32>,
}

fn bin() -> String {
    std::env::var("HARBOUR_BIN").unwrap_or_else(|_| env!("CARGO_BIN_EXE_shadetree").into())
}

/// Renders frames `a..=b` into `dir` and reads them back.
fn frames(dir: &Path, a: u32, b: u32) -> Vec<Frame> {
    let o = Command::new(bin())
        .current_dir(ROOT)
        .args(["render", "examples/harbour/harbour.toml"])
        .args(["--frames", &format!("{a}..{b}")])
        .args([
            "--width",
            &W.to_string(),
            "--height",
            &H.to_string(),
            "--spp",
            "1",
        ])
        .arg("-o")
        .arg(dir.join("h####.png"))
        .arg("--exr")
        .arg(dir.join("h####.exr"))
        .args(["--aov", "objectid", "--quiet"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    (a..=b)
        .map(|n| {
            let png = image::open(dir.join(format!("h{n:04}.png")))
                .unwrap()
                .to_rgb8();
            let rgb = png.pixels().map(|p| p.0.map(|v| v as f32)).collect();
            let exr = crate::support::exr::read(&dir.join(format!("h{n:04}.exr")));
            let channel = |name: &str| crate::support::exr::channel(&exr, name);
            Frame {
                rgb,
                id: channel("objectid.id"),
                sun: channel("sunlight.Y"),
            }
        })
        .collect()
}

/// Mean R - B (8-bit) over the sunlit (S > 0.5) pixels of the house walls.
fn wall_warmth(f: &Frame) -> f32 {
    let house = |id: f32| HOUSES.clone().any(|k| id == (4 + 4 * k) as f32);
    let px: Vec<usize> = (0..f.id.len())
        .filter(|&i| house(f.id[i]) && f.sun[i] > 0.5)
        .collect();
    assert!(px.len() > 500, "{} sunlit wall pixels", px.len());
    px.iter().map(|&i| f.rgb[i][0] - f.rgb[i][2]).sum::<f32>() / px.len() as f32
}

/// Normalised cross-correlation of the grey pictures of two frames over the pixels that are
/// sea in both.
fn sea_ncc(a: &Frame, b: &Frame) -> f32 {
    let grey = |c: [f32; 3]| 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
    let px: Vec<usize> = (0..a.id.len())
        .filter(|&i| a.id[i] == SEA && b.id[i] == SEA)
        .collect();
    let (x, y): (Vec<f32>, Vec<f32>) = px.iter().map(|&i| (grey(a.rgb[i]), grey(b.rgb[i]))).unzip();
    let mean = |v: &[f32]| v.iter().sum::<f32>() / v.len() as f32;
    let (mx, my) = (mean(&x), mean(&y));
    let (mut sxy, mut sxx, mut syy) = (0.0f64, 0.0f64, 0.0f64);
    for (p, q) in x.iter().zip(&y) {
        let (p, q) = ((p - mx) as f64, (q - my) as f64);
        sxy += p * q;
        sxx += p * p;
        syy += q * q;
    }
    (sxy / (sxx * syy).sqrt()) as f32
}

#[test]
fn sunset_warms_the_sunlit_walls_and_the_sea_moves_calmly() {
    let dir = tempfile::tempdir().unwrap();
    let noon = frames(dir.path(), 0, 1);
    let sunset = frames(dir.path(), 46, 47);
    let (w0, w47) = (wall_warmth(&noon[0]), wall_warmth(&sunset[1]));
    let (n0, n46) = (sea_ncc(&noon[0], &noon[1]), sea_ncc(&sunset[0], &sunset[1]));
    let report = format!(
        "sunlit wall R-B: frame 0 {w0:.1}, frame 47 {w47:.1} (rise {:.1}); sea NCC: frames \
         0-1 {n0:.3}, 46-47 {n46:.3}",
        w47 - w0
    );
    if std::env::var("HARBOUR_REPORT").is_ok() {
        println!("{report}");
        return;
    }
    assert!(w47 - w0 >= 20.0, "{report}");
    assert!(n0 >= 0.9 && n46 >= 0.9, "{report}");
}
