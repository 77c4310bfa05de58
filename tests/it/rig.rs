//! `shadetree rig` through the real CLI: the calanque example (a copy of the shipped painting,
//! depth and masks at a small size) rigs, renders its frames with their layers and composites
//! them; at noon the render is the painting (projection exact at spp 1); the derived
//! paintings differ only inside their masks; every bad input is refused with its reason and
//! writes nothing.

use crate::support::exr::channel_of;
use image::{GrayImage, ImageBuffer, Luma, Rgba, RgbaImage};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_shadetree");

fn shadetree(dir: &Path, args: &[&str]) -> Output {
    Command::new(BIN)
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn example() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/calanque")
}

/// The example's painting, depth (16-bit) and masks scaled to `w` x `h` into `dir`.
fn small_inputs(dir: &Path, w: u32, h: u32) {
    use image::imageops::{resize, FilterType::Triangle};
    let e = example();
    let painting = image::open(e.join("painting.jpg")).unwrap().to_rgb8();
    resize(&painting, w, h, Triangle)
        .save(dir.join("painting.png"))
        .unwrap();
    let depth = image::open(e.join("depth.png")).unwrap().to_luma16();
    resize(&depth, w, h, Triangle)
        .save(dir.join("depth.png"))
        .unwrap();
    std::fs::create_dir_all(dir.join("masks")).unwrap();
    for m in ["sky", "water", "sunlit"] {
        let mask = image::open(e.join(format!("masks/{m}.png")))
            .unwrap()
            .to_luma8();
        resize(&mask, w, h, Triangle)
            .save(dir.join(format!("masks/{m}.png")))
            .unwrap();
    }
}

fn rgb_of(path: &Path) -> Vec<[f32; 3]> {
    image::open(path)
        .unwrap()
        .to_rgb8()
        .pixels()
        .map(|p| p.0.map(|c| c as f32))
        .collect()
}

fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// The calanque at 128 x 100, 4 frames: rigged, rendered with its layers, composited. At its
/// own size, at noon (frame 0), the T11 layer (half floats) is the painting wherever the proxy is (all but the water, which
/// mixes in its reflection), and the picture is too where the sun is full (S = 1): each
/// sample takes the very texel it lands in.
#[test]
fn the_calanque_rigs_renders_and_composites_with_noon_the_painting() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    small_inputs(d, 128, 100);
    let o = shadetree(
        d,
        &[
            "rig",
            "painting.png",
            "--depth",
            "depth.png",
            "--masks",
            "masks",
            "-o",
            "rig",
            "--frames",
            "4",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let rig = d.join("rig");
    for f in [
        "rig.toml",
        "painting.png",
        "noon_shade.png",
        "sunset_sun.png",
        "sunset_shade.png",
        "depth.png",
        "proxy.png",
        "backdrop.png",
        "timelapse.shade",
        "composite.shade",
        "make.sh",
    ] {
        assert!(rig.join(f).is_file(), "{f} missing");
    }
    std::fs::create_dir_all(rig.join("frames")).unwrap();
    let o = shadetree(
        &rig,
        &[
            "render",
            "rig.toml",
            "--exr",
            "frames/layers_####.exr",
            "--quiet",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    for n in 0..4 {
        assert!(rig.join(format!("frames/rig_{n:04}.png")).is_file());
    }
    let l = "frames/layers_####.exr";
    let layer = |name: &str| format!("{name}={l}:{name}");
    let (t00, t01, t10, t11) = (layer("T00"), layer("T01"), layer("T10"), layer("T11"));
    let s = format!("S={l}:sunlight");
    let o = shadetree(
        &rig,
        &[
            "composite",
            "composite.shade",
            "--layer",
            &t00,
            "--layer",
            &t01,
            "--layer",
            &t10,
            "--layer",
            &t11,
            "--layer",
            &s,
            "--frames",
            "0..3",
            "--fps",
            "1.5",
            "-o",
            "frames/composite_####.png",
            "--quiet",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));

    // The composite of frame 0 is the render's frame 0 (same equation, same layers) but
    // for a few pixels (measured: 12497 of 12800 within 1 level, the worst 171 levels off).
    let composite = rgb_of(&rig.join("frames/composite_0000.png"));
    let rendered = rgb_of(&rig.join("frames/rig_0000.png"));
    let off: Vec<f32> = composite
        .iter()
        .zip(&rendered)
        .map(|(a, b)| (0..3).map(|c| (a[c] - b[c]).abs()).fold(0.0, f32::max))
        .collect();
    let close = off.iter().filter(|&&o| o <= 1.0).count();
    let worst = off.iter().copied().fold(0.0f32, f32::max);
    eprintln!(
        "rig composite: {close} of {} pixels within 1 level of the render, worst {worst}",
        off.len()
    );
    assert!(
        close * 100 >= off.len() * 95,
        "only {close} pixels of the composite match the render"
    );

    // Noon at the example's own size, one frame: the painting.
    let e = example();
    let arg = |f: &str| e.join(f).to_string_lossy().into_owned();
    let (p, dp, m) = (arg("painting.jpg"), arg("depth.png"), arg("masks"));
    let o = shadetree(d, &["rig", &p, "--depth", &dp, "--masks", &m, "-o", "full"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let rig = d.join("full");
    std::fs::create_dir_all(rig.join("frames")).unwrap();
    let o = shadetree(
        &rig,
        &[
            "render",
            "rig.toml",
            "--frames",
            "0..0",
            "--exr",
            "frames/layers_####.exr",
            "--quiet",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let painting = rgb_of(&rig.join("painting.png"));
    let water = image::open(e.join("masks/water.png")).unwrap().to_luma8();
    let exr = rig.join("frames/layers_0000.exr");
    let t11: Vec<[f32; 3]> = {
        let [r, g, b] = ["T11.R", "T11.G", "T11.B"].map(|c| channel_of(&exr, c));
        (0..r.len()).map(|i| [r[i], g[i], b[i]]).collect()
    };
    let sun = channel_of(&exr, "sunlight.Y");
    let noon = rgb_of(&rig.join("frames/rig_0000.png"));
    // The film draws each sample from a tent of radius one pixel, so a pixel's one sample at
    // spp 1 may fall in a neighbour: exact projection is the texel under the sample, one of
    // the 3 x 3 around the pixel, to the bit.
    let (w, h) = (640i64, 503i64);
    let around = |i: usize| {
        let (x, y) = (i as i64 % w, i as i64 / w);
        (-1..=1)
            .flat_map(move |dy| (-1..=1).map(move |dx| (x + dx, y + dy)))
            .filter(|&(x, y)| (0..w).contains(&x) && (0..h).contains(&y))
            .map(move |(x, y)| (y * w + x) as usize)
    };
    let (mut exact, mut pictured, mut lit, mut own, mut worst) = (0, 0, 0, 0, 0.0f32);
    for (i, m) in water.pixels().enumerate() {
        if m.0[0] != 0 {
            continue;
        }
        let linear = |j: usize, c: usize| srgb_to_linear(painting[j][c] / 255.0);
        let off = |j: usize| {
            (0..3)
                .map(|c| (t11[i][c] - linear(j, c)).abs())
                .fold(0.0, f32::max)
        };
        let nearest = around(i).map(off).fold(f32::MAX, f32::min);
        worst = worst.max(nearest);
        exact += usize::from(nearest < 1e-3);
        own += usize::from(off(i) < 1e-3);
        if sun[i] >= 1.0 {
            lit += 1;
            let off8 = |j: usize| {
                (0..3)
                    .map(|c| (noon[i][c] - painting[j][c]).abs())
                    .fold(0.0, f32::max)
            };
            pictured += usize::from(around(i).map(off8).fold(f32::MAX, f32::min) <= 1.0);
        }
    }
    let dry = water.pixels().filter(|m| m.0[0] == 0).count();
    eprintln!(
        "rig noon: {exact} of {dry} pixels off the water take a texel under their sample \
         exactly ({own} their own), the rest at most {worst} away (a depth step's fallback); \
         {pictured} of {lit} in full sun are the painting to 1 level"
    );
    // The rest sit on depth steps (the depth test sends a sample to the nearest texel painted
    // at its distance, or to the fallback colour) or, in the picture, in the proxy's shade.
    assert!(
        exact * 100 >= dry * 99,
        "only {exact} of {dry} pixels are exact"
    );
    assert!(lit > 640 * 503 / 3, "only {lit} pixels in full sun at noon");
    assert!(
        pictured * 100 >= lit * 99,
        "only {pictured} of {lit} sunlit pixels are exact"
    );
    assert!(
        own * 2 > dry,
        "only {own} of {dry} pixels show their own texel"
    );
}

fn grey(w: u32, h: u32, v: u8) -> GrayImage {
    GrayImage::from_pixel(w, h, Luma([v]))
}

/// A 6 x 4 painting with masks that cover rows 0 (sky), 3 (water) and columns 0..2 of rows
/// 1..2 (land, sunlit); columns 3..5 of rows 1..2 are in no mask.
fn tiny(dir: &Path) {
    RgbaImage::from_pixel(6, 4, Rgba([200, 150, 60, 255]))
        .save(dir.join("painting.png"))
        .unwrap();
    grey(6, 4, 128).save(dir.join("depth.png")).unwrap();
    std::fs::create_dir_all(dir.join("masks")).unwrap();
    let band = |f: &dyn Fn(u32, u32) -> bool| {
        ImageBuffer::from_fn(6, 4, |x, y| Luma([if f(x, y) { 255u8 } else { 0 }]))
    };
    band(&|_, y| y == 0)
        .save(dir.join("masks/sky.png"))
        .unwrap();
    band(&|_, y| y == 3)
        .save(dir.join("masks/water.png"))
        .unwrap();
    let land = |x: u32, y: u32| (1..=2).contains(&y) && x < 3;
    band(&land).save(dir.join("masks/land.png")).unwrap();
    band(&land).save(dir.join("masks/sunlit.png")).unwrap();
}

#[test]
fn the_derived_paintings_differ_only_inside_their_masks() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    tiny(d);
    let o = shadetree(
        d,
        &[
            "rig",
            "painting.png",
            "--depth",
            "depth.png",
            "--masks",
            "masks",
            "-o",
            "out",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let painting = image::open(d.join("out/painting.png")).unwrap().to_rgb8();
    assert_eq!(painting.get_pixel(0, 0).0, [200, 150, 60]);
    for name in ["noon_shade", "sunset_sun", "sunset_shade"] {
        let img = image::open(d.join(format!("out/{name}.png")))
            .unwrap()
            .to_rgb8();
        for (x, y, p) in img.enumerate_pixels() {
            let outside = (1..=2).contains(&y) && x >= 3;
            // The noon shade shifts only the sunlit land (and sunlit water: none here).
            let shifted = match name {
                "noon_shade" => (1..=2).contains(&y) && x < 3,
                _ => !outside,
            };
            let same = p.0 == painting.get_pixel(x, y).0;
            assert_eq!(same, !shifted, "{name} at {x},{y}: {:?}", p.0);
        }
    }
}

/// Runs `rig` in `dir` with `args` after the painting; it must fail with `code`, say `says`,
/// and leave no `out` folder and no temporary folder behind.
#[track_caller]
fn refused(dir: &Path, args: &[&str], code: i32, says: &str) {
    let mut all = vec!["rig", "painting.png"];
    all.extend_from_slice(args);
    let o = shadetree(dir, &all);
    assert_eq!(o.status.code(), Some(code), "{args:?}: {}", stderr(&o));
    assert!(stderr(&o).contains(says), "{args:?}: {}", stderr(&o));
    let left: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.') || n == "out")
        .collect();
    assert!(left.is_empty(), "{args:?} left {left:?}");
}

#[test]
fn bad_inputs_are_refused_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    tiny(d);
    grey(5, 4, 128).save(d.join("small.png")).unwrap();
    RgbaImage::from_pixel(6, 4, Rgba([128, 128, 128, 100]))
        .save(d.join("alpha.png"))
        .unwrap();
    RgbaImage::from_pixel(6, 4, Rgba([128, 128, 128, 255]))
        .save(d.join("opaque.png"))
        .unwrap();
    RgbaImage::from_pixel(6, 4, Rgba([255, 0, 0, 255]))
        .save(d.join("colour.png"))
        .unwrap();
    let nan = vec![(f32::NAN, f32::NAN, f32::NAN, 1.0f32); 24];
    exr::prelude::write_rgba_file(d.join("nan.exr"), 6, 4, |x, y| nan[y * 6 + x]).unwrap();
    std::fs::create_dir_all(d.join("bigmask")).unwrap();
    grey(7, 4, 255).save(d.join("bigmask/sky.png")).unwrap();
    std::fs::create_dir_all(d.join("typo")).unwrap();
    grey(6, 4, 255).save(d.join("typo/sea.png")).unwrap();

    refused(
        d,
        &["--depth", "small.png", "-o", "out"],
        1,
        "is 5x4 px but the painting is 6x4",
    );
    refused(
        d,
        &["--depth", "alpha.png", "-o", "out"],
        1,
        "24 pixels are not opaque",
    );
    refused(
        d,
        &["--depth", "colour.png", "-o", "out"],
        1,
        "is a colour image",
    );
    refused(
        d,
        &["--depth", "nan.exr", "-o", "out"],
        1,
        "pixel 0,0 is NaN",
    );
    refused(
        d,
        &["--depth", "depth.png", "--masks", "bigmask", "-o", "out"],
        1,
        "mask `bigmask/sky.png` is 7x4 px",
    );
    refused(
        d,
        &["--depth", "depth.png", "--masks", "typo", "-o", "out"],
        1,
        "is not a mask a rig reads",
    );
    refused(
        d,
        &[
            "--depth",
            "depth.png",
            "--near",
            "5",
            "--far",
            "2",
            "-o",
            "out",
        ],
        2,
        "0 < near < far",
    );

    // An opaque alpha channel is ignored, and 16-bit grey is read at its own precision.
    let o = shadetree(
        d,
        &["rig", "painting.png", "--depth", "opaque.png", "-o", "out"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    std::fs::remove_dir_all(d.join("out")).unwrap();
    ImageBuffer::<Luma<u16>, Vec<u16>>::from_pixel(6, 4, Luma([40000]))
        .save(d.join("deep.png"))
        .unwrap();
    let o = shadetree(
        d,
        &["rig", "painting.png", "--depth", "deep.png", "-o", "out"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let proxy = image::open(d.join("out/proxy.png")).unwrap().to_luma16();
    assert_eq!(proxy.get_pixel(0, 0).0, [40000]);

    // A folder that is not empty is kept unless --force.
    let before = std::fs::read(d.join("out/rig.toml")).unwrap();
    let o = shadetree(
        d,
        &["rig", "painting.png", "--depth", "depth.png", "-o", "out"],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("is not empty"), "{}", stderr(&o));
    assert_eq!(std::fs::read(d.join("out/rig.toml")).unwrap(), before);
    let o = shadetree(
        d,
        &[
            "rig",
            "painting.png",
            "--depth",
            "depth.png",
            "-o",
            "out",
            "--force",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let proxy = image::open(d.join("out/proxy.png")).unwrap().to_luma16();
    assert_eq!(proxy.get_pixel(0, 0).0, [32896]); // 128 * 257: 8 bits widened exactly
}
