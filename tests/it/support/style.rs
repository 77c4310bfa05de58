//! Shared helpers of the `style_*` tests: run the real CLI on a recipe, read PNGs back.

use std::path::Path;
use std::process::Command;

pub const BIN: &str = env!("CARGO_BIN_EXE_shadetree");
pub const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// Renders `recipe` (TOML text, written into `dir`) to `dir/NAME.png` with extra CLI `args`;
/// the shipped graphs may read their textures under `graphs/`.
pub fn render(dir: &Path, name: &str, recipe: &str, args: &[&str]) -> image::RgbImage {
    let toml = dir.join(format!("{name}.toml"));
    std::fs::write(&toml, recipe).unwrap();
    let png = dir.join(format!("{name}.png"));
    let graphs = format!("{ROOT}/graphs");
    let out = Command::new(BIN)
        .arg("render")
        .arg(&toml)
        .arg("-o")
        .arg(&png)
        .args(["--quiet", "--allow-path", &graphs])
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "render {name} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    image::open(&png).unwrap().to_rgb8()
}

/// The mean of a PNG's 8-bit grey values (sRGB-encoded, as the file shows it), in [0, 1].
#[allow(dead_code)] // each style_* binary compiles this module; not all of them use it
pub fn file_mean(path: &str) -> f64 {
    let img = image::open(path).unwrap().to_luma8();
    let sum: u64 = img.pixels().map(|p| u64::from(p.0[0])).sum();
    sum as f64 / (img.width() as f64 * img.height() as f64) / 255.0
}
