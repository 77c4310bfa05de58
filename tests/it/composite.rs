//! `shadetree composite` through the binary: the layers of a render composited back into the
//! render, hand-computed pixels of small layer files, sequences, `--set`, and every bad input.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use crate::support::exr::channel_of as channel;
use shadetree::io::{write_exr, ExrLayer};

const BIN: &str = env!("CARGO_BIN_EXE_shadetree");
const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn run(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().expect("binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn composite_graph() -> String {
    format!("{ROOT}/graphs/timelapse_composite.shade")
}

fn fixture(name: &str) -> String {
    format!("{ROOT}/tests/data/composite/{name}")
}

/// Decoded RGBA bytes of a PNG.
fn rgba(p: &Path) -> Vec<[u8; 4]> {
    let img = image::open(p).unwrap().to_rgba8();
    img.pixels().map(|p| p.0).collect()
}

/// Renders the fixture scene (a frame filled by geometry, shadows from a low sun) at `time`.
fn render_fixture(dir: &Path, name: &str, time: &str) -> (PathBuf, PathBuf) {
    let (png, exr) = (
        dir.join(format!("{name}.png")),
        dir.join(format!("{name}.exr")),
    );
    let o = run(&[
        "render",
        &fixture("scene.toml"),
        "-o",
        s(&png),
        "--exr",
        s(&exr),
        "--time",
        time,
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    (png, exr)
}

/// `--layer` flags binding the four controls and S of `exr` (and F unless `f` is false).
fn term_layers(exr: &Path, f: bool) -> Vec<String> {
    let mut v: Vec<String> = ["T00", "T01", "T10", "T11"]
        .iter()
        .map(|t| format!("{t}={}:{t}", s(exr)))
        .collect();
    v.push(format!("S={}:sunlight", s(exr)));
    if f {
        v.push(format!("F={}:daytime", s(exr)));
    }
    v.into_iter()
        .flat_map(|l| ["--layer".to_string(), l])
        .collect()
}

fn composite(extra: &[String]) -> Output {
    let mut args = vec!["composite".to_string(), composite_graph(), "--quiet".into()];
    args.extend(extra.iter().cloned());
    Command::new(BIN).args(&args).output().unwrap()
}

/// The largest difference of any colour channel between two PNGs of one size (alpha must be
/// opaque in both).
fn max_level_difference(a: &Path, b: &Path) -> u8 {
    let (a, b) = (rgba(a), rgba(b));
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(&b)
        .map(|(p, q)| {
            assert_eq!(
                (p[3], q[3]),
                (255, 255),
                "a pixel the geometry does not fill"
            );
            (0..3).map(|c| p[c].abs_diff(q[c])).max().unwrap()
        })
        .max()
        .unwrap()
}

#[test]
fn the_composite_of_the_layers_equals_the_direct_render() {
    let dir = tempfile::tempdir().unwrap();
    let (direct, layers) = render_fixture(dir.path(), "direct", "2.5");
    // The picture is not trivial: S spans shadow to sun, and the controls vary per pixel.
    let sun = channel(&layers, "sunlight.Y");
    let lo = sun.iter().cloned().fold(f32::INFINITY, f32::min);
    let hi = sun.iter().cloned().fold(f32::NEG_INFINITY, f32::max);
    assert!(lo < 0.05 && hi > 0.95, "S from {lo} to {hi}");
    assert!(channel(&layers, "daytime.Y").iter().all(|&f| f == 0.75));
    let red = channel(&layers, "T11.B");
    assert!(red.iter().any(|&r| (r - red[0]).abs() > 0.1));

    let out = dir.path().join("composite.png");
    let mut args = term_layers(&layers, true);
    args.extend(["-o".into(), s(&out).into()]);
    let o = composite(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(max_level_difference(&direct, &out) <= 1);
}

#[test]
fn another_f_recomposites_the_painting_at_another_time() {
    // F = 0 over the noon render's layers is the sunset render (the sun does not move here,
    // so T and S are the same at both times; only F differs).
    let dir = tempfile::tempdir().unwrap();
    let (_, layers) = render_fixture(dir.path(), "noon", "0");
    let (sunset, _) = render_fixture(dir.path(), "sunset", "10");
    let out = dir.path().join("retimed.png");
    let mut args = term_layers(&layers, false);
    args.extend(["--set".into(), "F=0".into(), "-o".into(), s(&out).into()]);
    let o = composite(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(max_level_difference(&sunset, &out) <= 1);
}

#[test]
fn one_and_two_threads_give_identical_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let (_, layers) = render_fixture(dir.path(), "l", "4");
    let mut outs = Vec::new();
    for t in ["1", "2"] {
        let (png, exr) = (
            dir.path().join(format!("{t}.png")),
            dir.path().join(format!("{t}.exr")),
        );
        let mut args = term_layers(&layers, true);
        args.extend(
            ["--threads", t, "-o", s(&png), "--exr", s(&exr)]
                .iter()
                .map(|a| a.to_string()),
        );
        let o = composite(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        outs.push((std::fs::read(png).unwrap(), std::fs::read(exr).unwrap()));
    }
    assert!(outs[0] == outs[1]);
}

/// A 2 x 2 EXR, rows top to bottom, pixels p0 p1 / p2 p3:
/// `SF` X (S) = 1, 0, 1, 0.5 and Y (F) = 1, 1, 0, 0.5; `T11` (R, G, B) = white,
/// (0.5, 0.5, 0.5), (0.2, 0.4, 0.6), (0.8, 0.6, 0.4); `zero` (Y) = 0.
fn two_by_two(dir: &Path) -> PathBuf {
    let path = dir.join("in.exr");
    let ch = |n: &str, v: [f32; 4]| (n.to_string(), v.to_vec());
    let layers = [
        ExrLayer {
            name: "SF".into(),
            channels: vec![ch("X", [1.0, 0.0, 1.0, 0.5]), ch("Y", [1.0, 1.0, 0.0, 0.5])],
        },
        ExrLayer {
            name: "T11".into(),
            channels: vec![
                ch("R", [1.0, 0.5, 0.2, 0.8]),
                ch("G", [1.0, 0.5, 0.4, 0.6]),
                ch("B", [1.0, 0.5, 0.6, 0.4]),
            ],
        },
        ExrLayer {
            name: "zero".into(),
            channels: vec![ch("Y", [0.0; 4])],
        },
    ];
    write_exr(&path, 2, 2, &layers).unwrap();
    path
}

fn assert_rgb(exr: &Path, want: [[f32; 3]; 4]) {
    let (r, g, b) = (channel(exr, "R"), channel(exr, "G"), channel(exr, "B"));
    for (p, w) in want.iter().enumerate() {
        let got = [r[p], g[p], b[p]];
        for c in 0..3 {
            assert!(
                (got[c] - w[c]).abs() < 1e-6,
                "pixel {p}: {got:?}, want {w:?}"
            );
        }
    }
    assert_eq!(channel(exr, "A"), [1.0; 4]);
}

#[test]
fn each_pixel_takes_its_own_layer_values() {
    let dir = tempfile::tempdir().unwrap();
    let input = two_by_two(dir.path());
    let (png, exr) = (dir.path().join("o.png"), dir.path().join("o.exr"));
    let i = s(&input);
    let o = run(&[
        "composite",
        &composite_graph(),
        // A one-channel layer bound to a colour reads as grey (black here).
        "--layer",
        &format!("T00={i}:zero"),
        "--set",
        "T01=rgb(0, 0, 1)",
        "--set",
        "T10=rgb(1, 0, 0)",
        "--layer",
        &format!("T11={i}:T11"),
        "--layer",
        &format!("S={i}:SF.X"),
        "--layer",
        &format!("F={i}:SF.Y"),
        "-o",
        s(&png),
        "--exr",
        s(&exr),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    // p0: S = F = 1 -> T11 = white. p1: S = 0, F = 1 -> T01 = blue. p2: S = 1, F = 0 -> T10 =
    // red. p3: every weight 1/4 -> (T00 + T01 + T10 + T11) / 4 = ((0,0,0) + (0,0,1) + (1,0,0)
    // + (0.8,0.6,0.4)) / 4 = (0.45, 0.15, 0.35).
    assert_rgb(
        &exr,
        [
            [1.0, 1.0, 1.0],
            [0.0, 0.0, 1.0],
            [1.0, 0.0, 0.0],
            [0.45, 0.15, 0.35],
        ],
    );
    let px = rgba(&png);
    assert_eq!(
        &px[..3],
        &[[255, 255, 255, 255], [0, 0, 255, 255], [255, 0, 0, 255]]
    );
}

#[test]
fn set_overrides_a_parameter_no_layer_binds() {
    let dir = tempfile::tempdir().unwrap();
    let input = two_by_two(dir.path());
    let exr = dir.path().join("o.exr");
    let o = run(&[
        "composite",
        &composite_graph(),
        "--layer",
        &format!("S={}:SF.X", s(&input)),
        "--set",
        "F=0",
        "--exr",
        s(&exr),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    // F = 0: Ci = T00 (1 - S) + T10 S with the defaults T00 = (0.3, 0.1, 0.3), T10 = (1.0,
    // 0.4, 0.1); S = 1, 0, 1, 0.5 -> T10, T00, T10, (0.65, 0.25, 0.2).
    assert_rgb(
        &exr,
        [
            [1.0, 0.4, 0.1],
            [0.3, 0.1, 0.3],
            [1.0, 0.4, 0.1],
            [0.65, 0.25, 0.2],
        ],
    );
}

#[test]
fn png_layers_give_colour_decoded_and_floats_as_stored() {
    let dir = tempfile::tempdir().unwrap();
    let (paint, mask, exr) = (
        dir.path().join("paint.png"),
        dir.path().join("mask.png"),
        dir.path().join("o.exr"),
    );
    image::RgbImage::from_pixel(2, 1, image::Rgb([128, 255, 0]))
        .save(&paint)
        .unwrap();
    image::GrayImage::from_pixel(2, 1, image::Luma([51]))
        .save(&mask)
        .unwrap();
    let o = run(&[
        "composite",
        &composite_graph(),
        "--layer",
        &format!("T11={}", s(&paint)),
        "--layer",
        &format!("F={}", s(&mask)),
        "--set",
        "S=1",
        "--exr",
        s(&exr),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    // T11 = sRGB (128, 255, 0) = (((128/255 + 0.055) / 1.055)^2.4, 1, 0) = (0.21586, 1, 0);
    // F = 51 / 255 = 0.2 as stored. S = 1: Ci = 0.8 T10 + 0.2 T11
    // = 0.8 (1, 0.4, 0.1) + 0.2 (0.21586, 1, 0) = (0.843172, 0.52, 0.08).
    let (r, g, b) = (channel(&exr, "R"), channel(&exr, "G"), channel(&exr, "B"));
    for p in 0..2 {
        assert!((r[p] - 0.843172).abs() < 1e-4, "{}", r[p]);
        assert!((g[p] - 0.52).abs() < 1e-5 && (b[p] - 0.08).abs() < 1e-5);
    }
}

/// `S` layers of frames 1 and 2 (2 x 1 pixels each: S = frame / 4).
fn sequence(dir: &Path) -> String {
    for f in 1..=2 {
        let layer = ExrLayer {
            name: "S".into(),
            channels: vec![("Y".into(), vec![f as f32 / 4.0; 2])],
        };
        write_exr(&dir.join(format!("s{f:04}.exr")), 2, 1, &[layer]).unwrap();
    }
    s(&dir.join("s####.exr")).to_string()
}

const TIMED: &str =
    "shader timed(float S = 0.0) { out float t = time() + S; out float n = frame() }";

#[test]
fn frames_replace_the_pattern_and_set_the_time() {
    let dir = tempfile::tempdir().unwrap();
    let graph = dir.path().join("timed.shade");
    std::fs::write(&graph, TIMED).unwrap();
    let pattern = sequence(dir.path());
    let out = dir.path().join("o####.exr");
    let o = run(&[
        "composite",
        s(&graph),
        "--layer",
        &format!("S={pattern}:S"),
        "--frames",
        "1..2",
        "--fps",
        "4",
        "--exr",
        s(&out),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    // Frame f: time = f / 4, S = f / 4, so t = f / 2; frame() = f. `t`, the first output, is
    // the beauty (grey in R, G, B), `n` a layer.
    for (f, t) in [(1, 0.5), (2, 1.0)] {
        let exr = dir.path().join(format!("o{f:04}.exr"));
        assert_eq!(channel(&exr, "R"), [t, t]);
        assert_eq!(channel(&exr, "n.Y"), [f as f32; 2]);
    }
    // --time without frames: frame() = time x fps.
    let one = dir.path().join("one.exr");
    let o = run(&[
        "composite",
        s(&graph),
        "--layer",
        &format!("S={}:S", s(&dir.path().join("s0002.exr"))),
        "--time",
        "3",
        "--exr",
        s(&one),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(channel(&one, "R"), [3.5, 3.5]);
    assert_eq!(channel(&one, "n.Y"), [72.0, 72.0]);
}

#[test]
fn a_bad_frame_stops_the_sequence_before_anything_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let graph = dir.path().join("timed.shade");
    std::fs::write(&graph, TIMED).unwrap();
    let pattern = sequence(dir.path());
    let layer = format!("S={pattern}:S");
    let out = dir.path().join("o####.png");
    let args = [
        "composite",
        s(&graph),
        "--layer",
        &layer,
        "--frames",
        "1..3",
        "-o",
        s(&out),
    ];
    // Frame 3 missing, then frame 3 without the layer: frames 1 and 2 are fine either way.
    let o = run(&args);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("s0003.exr"), "{}", stderr(&o));
    let other = ExrLayer {
        name: "Q".into(),
        channels: vec![("Y".into(), vec![0.0; 2])],
    };
    write_exr(&dir.path().join("s0003.exr"), 2, 1, &[other]).unwrap();
    let o = run(&args);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("s0003.exr` has no layer `S`; its layers are Q"),
        "{e}"
    );
    assert!(!dir.path().join("o0001.png").exists());
}

/// Runs a composite that must fail with `code`; its stderr (no output may be written).
fn refused(dir: &Path, graph: &str, layers: &[String], code: i32) -> String {
    let out = dir.join("out.png");
    let mut args = vec!["composite".to_string(), graph.to_string()];
    for l in layers {
        args.extend(["--layer".to_string(), l.clone()]);
    }
    args.extend(["-o".to_string(), s(&out).to_string()]);
    let o = Command::new(BIN).args(&args).output().unwrap();
    assert_eq!(o.status.code(), Some(code), "{args:?}: {}", stderr(&o));
    assert!(!out.exists(), "{args:?} wrote an output");
    stderr(&o)
}

#[test]
fn bad_inputs_are_clear_errors_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let input = two_by_two(dir.path());
    let i = s(&input);
    let g = composite_graph();
    let small = dir.path().join("small.png");
    image::RgbImage::from_pixel(3, 1, image::Rgb([1, 2, 3]))
        .save(&small)
        .unwrap();

    let e = refused(dir.path(), &g, &[format!("S={i}:sun")], 1);
    assert!(
        e.contains("in.exr") && e.contains("`sun`") && e.contains("SF, T11, zero"),
        "{e}"
    );

    let e = refused(
        dir.path(),
        &g,
        &[format!("T11={i}:T11"), format!("T00={}", s(&small))],
        1,
    );
    assert!(
        e.contains("in.exr` is 2 x 2") && e.contains("small.png` is 3 x 1"),
        "{e}"
    );
    // Two EXRs of different sizes, as a render at another resolution would write.
    let wide = dir.path().join("wide.exr");
    let layer = ExrLayer {
        name: "S".into(),
        channels: vec![("Y".into(), vec![0.5; 3])],
    };
    write_exr(&wide, 3, 1, &[layer]).unwrap();
    let e = refused(
        dir.path(),
        &g,
        &[format!("T11={i}:T11"), format!("S={}:S", s(&wide))],
        1,
    );
    assert!(
        e.contains("in.exr` is 2 x 2") && e.contains("wide.exr` is 3 x 1"),
        "{e}"
    );

    let e = refused(dir.path(), &g, &[format!("Q={i}:T11")], 1);
    assert!(
        e.contains("timelapse_composite.shade") && e.contains("`Q`"),
        "{e}"
    );

    // A float takes one channel; an RGB layer does not fit it.
    let e = refused(dir.path(), &g, &[format!("S={i}:T11")], 1);
    assert!(
        e.contains("`S` is a float") && e.contains("B, G, R") && e.contains("in.exr"),
        "{e}"
    );

    // The composite has no scene to trace.
    let traced = format!("{ROOT}/graphs/timelapse.shade");
    let e = refused(dir.path(), &traced, &[format!("sunNoon={i}:T11")], 1);
    assert!(
        e.contains("luminance()") && e.contains("timelapse.shade"),
        "{e}"
    );

    for bad in ["S", "S=", "=x.exr:T", &format!("S={i}")] {
        let e = refused(dir.path(), &g, &[bad.to_string()], 2);
        assert!(e.contains("--layer"), "{e}");
    }
    let e = refused(dir.path(), &g, &[], 2);
    assert!(e.contains("--layer"), "{e}");
    let e = refused(
        dir.path(),
        &g,
        &[format!("S={i}:SF.X"), format!("S={i}:SF.Y")],
        2,
    );
    assert!(e.contains("binds `S` twice"), "{e}");
    let o = run(&[
        "composite",
        &g,
        "--layer",
        &format!("S={i}:SF.X"),
        "--set",
        "S=1",
        "-o",
        s(&dir.path().join("out.png")),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("`S` is given by --set and bound by --layer"));
}
