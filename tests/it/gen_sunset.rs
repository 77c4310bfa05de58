//! `shadetree gen sunset` through the binary: per-mask shifts of a flat painting, exact bytes.

use std::path::Path;
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_shadetree");

fn run(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().expect("binary runs")
}

fn save(path: &Path, w: u32, h: u32, f: impl Fn(u32, u32) -> [u8; 3]) {
    image::RgbImage::from_fn(w, h, |x, y| image::Rgb(f(x, y)))
        .save(path)
        .unwrap();
}

#[test]
fn a_masked_shift_turns_only_the_masked_half() {
    let dir = tempfile::tempdir().unwrap();
    let (noon, mask, out) = (
        dir.path().join("noon.png"),
        dir.path().join("sky.png"),
        dir.path().join("sunset.png"),
    );
    // (204, 153, 51) = (0.8, 0.6, 0.2): hue 40 degrees, saturation 0.75, value 0.8.
    save(&noon, 4, 2, |_, _| [204, 153, 51]);
    save(&mask, 4, 2, |x, _| if x < 2 { [255; 3] } else { [0; 3] });
    let o = run(&[
        "gen",
        "sunset",
        noon.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--value",
        "-25%",
        "--mask",
        mask.to_str().unwrap(),
        "--hue",
        "-30",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let img = image::open(&out).unwrap().to_rgba8();
    // Everywhere: value x 0.75 -> (0.6, 0.45, 0.15) = (153, 114.75, 38.25).
    // Masked half then hue -30 -> (0.6, 0.225, 0.15) = (153, 57.4, 38.25).
    for (x, y, p) in img.enumerate_pixels() {
        let want = if x < 2 {
            [153, 57, 38, 255]
        } else {
            [153, 115, 38, 255]
        };
        assert_eq!(p.0, want, "pixel {x},{y}");
    }
}

#[test]
fn bad_sunset_inputs_are_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    let (noon, small, out) = (
        dir.path().join("noon.png"),
        dir.path().join("small.png"),
        dir.path().join("out.png"),
    );
    save(&noon, 4, 2, |_, _| [10, 20, 30]);
    save(&small, 2, 2, |_, _| [255; 3]);
    let (n, s, o) = (
        noon.to_str().unwrap(),
        small.to_str().unwrap(),
        out.to_str().unwrap(),
    );
    for (args, code, says) in [
        (vec![n, "-o", o], 2, "no shift"),
        (vec![n, "-o", o, "--hue", "warm"], 2, "finite number"),
        (
            vec![n, "-o", o, "--mask", s, "--hue", "10"],
            1,
            "is 2x2 px but the painting is 4x2",
        ),
        (
            vec![s, "-o", o, "--mask", "missing.png", "--hue", "10"],
            1,
            "missing.png",
        ),
    ] {
        let mut all = vec!["gen", "sunset"];
        all.extend(&args);
        let r = run(&all);
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(code), "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
        assert!(!out.exists(), "{args:?} left an output");
    }
}

/// Sun and shade: a golden glaze where the sunlit mask is white, a darkening in the shade of
/// the left half only (a region and a side of the sunlit mask at once).
#[test]
fn the_sunlit_mask_warms_the_sun_and_darkens_the_shade() {
    let dir = tempfile::tempdir().unwrap();
    let p = |n: &str| dir.path().join(n);
    // (204, 153, 51) = (0.8, 0.6, 0.2).
    save(&p("noon.png"), 4, 1, |_, _| [204, 153, 51]);
    save(&p("lit.png"), 4, 1, |x, _| {
        if x % 2 == 0 {
            [255; 3]
        } else {
            [0; 3]
        }
    });
    save(
        &p("left.png"),
        4,
        1,
        |x, _| if x < 2 { [255; 3] } else { [0; 3] },
    );
    let s = |n: &str| p(n).to_str().unwrap().to_string();
    let o = run(&[
        "gen",
        "sunset",
        &s("noon.png"),
        "-o",
        &s("out.png"),
        "--sun",
        &s("lit.png"),
        "--glaze",
        "#ff8040",
        "--mask",
        &s("left.png"),
        "--shade",
        &s("lit.png"),
        "--value",
        "-25%",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let img = image::open(p("out.png")).unwrap().to_rgba8();
    // Sunlit: times the glaze (1, 128/255, 64/255) -> (0.8, 0.30118, 0.050196) = (204, 77, 13).
    // Shaded and left: value x 0.75 -> (153, 115, 38). Shaded and right: unchanged.
    let want = [
        [204, 77, 13, 255],
        [153, 115, 38, 255],
        [204, 77, 13, 255],
        [204, 153, 51, 255],
    ];
    for (x, w) in want.iter().enumerate() {
        assert_eq!(&img.get_pixel(x as u32, 0).0, w, "pixel {x}");
    }
    // A glaze that is not a colour, and two sunlit masks in one group.
    for (args, says) in [
        (vec!["--glaze", "warm"], "`--glaze warm`"),
        (
            vec!["--sun", "a.png", "--shade", "b.png"],
            "already has a sunlit mask",
        ),
    ] {
        let (noon, out) = (s("noon.png"), s("bad.png"));
        let mut all = vec!["gen", "sunset", &noon, "-o", &out];
        all.extend(args);
        let o = run(&all);
        assert_eq!(o.status.code(), Some(2), "{says}");
        assert!(
            String::from_utf8_lossy(&o.stderr).contains(says),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert!(!p("bad.png").exists());
    }
}
