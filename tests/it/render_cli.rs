//! `shadetree render` / `swatch` through the binary: every sample model renders, broken files
//! fail cleanly with exit 1, threads do not change bytes, EXR layers read back, recipes work.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_shadetree");
const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn assets() -> Option<PathBuf> {
    crate::support::skip::shared_assets()
}

fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            walk(&p, out);
        } else if matches!(p.extension().and_then(|e| e.to_str()), Some("gltf" | "glb")) {
            out.push(p);
        }
    }
}

fn shadetree(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().expect("binary runs")
}

fn render(scene: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "render",
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--width",
        "32",
        "--height",
        "24",
        "--spp",
        "1",
        "--quiet",
    ];
    args.extend_from_slice(extra);
    shadetree(&args)
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn every_sample_model_renders_with_the_toon_graph() {
    let Some(a) = assets() else { return };
    let dir = tempfile::tempdir().unwrap();
    let toon = format!("{ROOT}/graphs/toon.shade");
    let mut files = Vec::new();
    walk(&a.join("gltf"), &mut files);
    assert!(files.len() > 20);
    for (i, f) in files.iter().enumerate() {
        let out = dir.path().join(format!("{i}.png"));
        let o = render(f, &out, &["--graph", &toon]);
        assert!(o.status.success(), "{}: {}", f.display(), stderr(&o));
        let img = image::open(&out).unwrap();
        assert_eq!((img.width(), img.height()), (32, 24));
    }
}

#[test]
fn animated_models_differ_between_two_times() {
    let Some(a) = assets() else { return };
    let dir = tempfile::tempdir().unwrap();
    for model in [
        "AnimatedMorphCube/glTF-Binary/AnimatedMorphCube.glb",
        "BoxAnimated/glTF-Binary/BoxAnimated.glb",
    ] {
        let path = a.join("gltf").join(model);
        let path = if path.exists() {
            path
        } else {
            let mut files = Vec::new();
            walk(
                &a.join("gltf").join(model.split('/').next().unwrap()),
                &mut files,
            );
            files.remove(0)
        };
        let (p0, p1) = (dir.path().join("a.png"), dir.path().join("b.png"));
        assert!(render(&path, &p0, &["--time", "0.0"]).status.success());
        assert!(render(&path, &p1, &["--time", "1.0"]).status.success());
        let (i0, i1) = (image::open(&p0).unwrap(), image::open(&p1).unwrap());
        assert_ne!(
            i0.as_bytes(),
            i1.as_bytes(),
            "{model}: same image at t = 0 and 1"
        );
    }
}

#[test]
fn every_invalid_file_exits_1_naming_the_file() {
    let Some(a) = assets() else { return };
    let dir = tempfile::tempdir().unwrap();
    let mut files = Vec::new();
    walk(&a.join("gltf-invalid"), &mut files);
    assert!(!files.is_empty());
    for f in &files {
        let o = render(f, &dir.path().join("x.png"), &[]);
        let msg = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{}: {msg}", f.display());
        let name = f.file_name().unwrap().to_string_lossy();
        assert!(msg.contains(&*name), "{msg}");
        assert!(!msg.contains("panicked"), "{msg}");
    }
}

fn box_scene() -> PathBuf {
    PathBuf::from(format!("{ROOT}/tests/golden/scene.toml"))
}

#[test]
fn one_and_two_threads_give_identical_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("1.png"), dir.path().join("2.png"));
    let extra = [
        "--spp", "4", "--width", "48", "--height", "32", "--frames", "2..2",
    ];
    let o = render(
        &box_scene(),
        &a,
        &[&extra[..], &["--threads", "1"]].concat(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(render(
        &box_scene(),
        &b,
        &[&extra[..], &["--threads", "2"]].concat()
    )
    .status
    .success());
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
}

#[test]
fn exr_reads_back_with_every_layer() {
    let dir = tempfile::tempdir().unwrap();
    let exr = dir.path().join("out.exr");
    let o = render(
        &box_scene(),
        &dir.path().join("out.png"),
        &[
            "--exr",
            exr.to_str().unwrap(),
            "--aov",
            "depth,normal,objectid,luminance,shadow,ao",
            "--frames",
            "2..2",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let img = exr::prelude::read_all_flat_layers_from_file(&exr).unwrap();
    let mut names: Vec<String> = img.layer_data[0]
        .channel_data
        .list
        .iter()
        .map(|c| c.name.to_string())
        .collect();
    names.sort();
    let mut want: Vec<&str> = vec![
        "A",
        "B",
        "G",
        "R",
        "ao.Y",
        "depth.Z",
        "lum.Y",
        "luminance.Y",
        "normal.X",
        "normal.Y",
        "normal.Z",
        "objectid.id",
        "shadow.Y",
    ];
    want.sort();
    assert_eq!(names, want);
}

#[test]
fn recipe_renders_its_outputs_and_frames() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("f####.png");
    let o = render(&box_scene(), &out, &["--frames", "1..2", "--fps", "1"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (a, b) = (dir.path().join("f0001.png"), dir.path().join("f0002.png"));
    let (a, b) = (std::fs::read(a).unwrap(), std::fs::read(b).unwrap());
    // The recipe moves the sun between frames.
    assert_ne!(a, b);
}

#[test]
fn bad_inputs_have_their_exit_codes() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o.png");
    // bad graph: 1, with the diagnostics
    let bad = dir.path().join("bad.shade");
    std::fs::write(&bad, "shader s() { out color Ci = nosuchnode() }\n").unwrap();
    let o = render(&box_scene(), &out, &["--graph", bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("bad.shade"));
    // bad flag value: 2
    let o = render(&box_scene(), &out, &["--aov", "sparkle"]);
    assert_eq!(o.status.code(), Some(2));
    let o = render(&box_scene(), &out, &["--frames", "5..1"]);
    assert_eq!(o.status.code(), Some(2));
    // missing scene: 1, naming it
    let o = render(Path::new("/nonexistent/scene.gltf"), &out, &[]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("scene.gltf"));
    // an output that cannot be written: 3 (render makes a missing output folder, but not one
    // that names the frame, so frame 2's folder is missing when its file is written)
    let per_frame = dir.path().join("f_####/o.png");
    let o = render(&box_scene(), &per_frame, &["--frames", "2..2"]);
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    // unknown recipe key: 1, naming key and file
    let r = dir.path().join("r.toml");
    std::fs::write(&r, "wdth = 3\n").unwrap();
    let o = render(&r, &out, &[]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("wdth") && stderr(&o).contains("r.toml"));
}

#[test]
fn swatch_renders_a_graph() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s.png");
    let o = shadetree(&[
        "swatch",
        &format!("{ROOT}/graphs/toon.shade"),
        "-o",
        out.to_str().unwrap(),
        "--width",
        "32",
        "--height",
        "32",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(image::open(&out).unwrap().width(), 32);
}

/// One channel of a single-layer EXR, by name.
fn exr_channel(img: &exr::prelude::FlatImage, name: &str) -> Vec<f32> {
    let ch = img.layer_data[0]
        .channel_data
        .list
        .iter()
        .find(|c| c.name.to_string() == name)
        .unwrap_or_else(|| panic!("no channel {name}"));
    ch.sample_data.values_as_f32().collect()
}

/// Renders the time-lapse graph as a swatch EXR with extra flags; returns (Ci, S, F) of every
/// pixel the sphere or the ground covers.
fn timelapse_swatch(dir: &Path, name: &str, extra: &[&str]) -> Vec<([f32; 3], f32, f32)> {
    let exr = dir.join(format!("{name}.exr"));
    let mut args = vec![
        "swatch".to_string(),
        format!("{ROOT}/graphs/timelapse.shade"),
        "--exr".into(),
        exr.to_str().unwrap().into(),
        "--width".into(),
        "24".into(),
        "--height".into(),
        "24".into(),
        "--spp".into(),
        "1".into(),
        "--aov".into(),
        "objectid".into(),
        "--quiet".into(),
    ];
    args.extend(extra.iter().map(|s| s.to_string()));
    let o = Command::new(BIN).args(&args).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let file = if exr.exists() {
        exr
    } else {
        dir.join(name.replace("####", "0001") + ".exr")
    };
    let img = exr::prelude::read_all_flat_layers_from_file(&file).unwrap();
    let (r, g, b) = (
        exr_channel(&img, "R"),
        exr_channel(&img, "G"),
        exr_channel(&img, "B"),
    );
    let (s, f) = (
        exr_channel(&img, "sunlight.Y"),
        exr_channel(&img, "daytime.Y"),
    );
    let id = exr_channel(&img, "objectid.id");
    (0..r.len())
        .filter(|&i| id[i] >= 0.0)
        .map(|i| ([r[i], g[i], b[i]], s[i], f[i]))
        .collect()
}

/// P(S, F) of `timelapse.shade` with its default colours.
fn bilinear(s: f32, f: f32) -> [f32; 3] {
    let (t00, t01, t10, t11) = (
        [0.3, 0.1, 0.3],
        [0.2, 0.3, 0.6],
        [1.0, 0.4, 0.1],
        [0.9, 0.8, 0.5],
    );
    std::array::from_fn(|k| {
        t00[k] * (1.0 - s) * (1.0 - f)
            + t01[k] * (1.0 - s) * f
            + t10[k] * s * (1.0 - f)
            + t11[k] * s * f
    })
}

fn assert_painted(px: &[([f32; 3], f32, f32)], daytime: f32) {
    let mut sunlit = 0;
    for (c, s, f) in px {
        assert!((f - daytime).abs() < 1e-6, "F = {f}, want {daytime}");
        let want = bilinear(*s, *f);
        for k in 0..3 {
            assert!(
                (c[k] - want[k]).abs() < 1e-4,
                "Ci {c:?} for S {s}, F {f}: want {want:?}"
            );
        }
        sunlit += (*s > 0.99) as usize;
    }
    assert!(sunlit > 0, "some pixels are in full sun");
}

#[test]
fn swatch_time_moves_a_time_driven_graph_to_sunset() {
    let dir = tempfile::tempdir().unwrap();
    let noon = timelapse_swatch(dir.path(), "noon", &["--time", "0"]);
    let sunset = timelapse_swatch(dir.path(), "sunset", &["--time", "10"]);
    // duration = 10 s: F = 1 at noon and 0 at sunset, so sunlit pixels turn from T11 to T10.
    assert_painted(&noon, 1.0);
    assert_painted(&sunset, 0.0);
    let full_sun = sunset.iter().find(|(_, s, _)| *s >= 1.0).unwrap();
    assert_eq!(full_sun.0, [1.0, 0.4, 0.1]);
}

#[test]
fn swatch_frames_render_a_sequence_at_frame_times() {
    let dir = tempfile::tempdir().unwrap();
    // Frame 1 at 0.1 fps is t = 10 s: sunset.
    let px = timelapse_swatch(dir.path(), "f####", &["--frames", "1..1", "--fps", "0.1"]);
    assert_painted(&px, 0.0);
}

#[test]
fn flags_a_command_would_ignore_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s.png");
    let toon = format!("{ROOT}/graphs/toon.shade");
    let o = out.to_str().unwrap();
    for (extra, says) in [
        (vec!["--graph", &toon], "--graph"),
        (vec!["--camera", "0"], "--camera"),
        (
            vec!["--time", "1", "--frames", "1..2"],
            "--time and --frames",
        ),
        (vec!["--aov", "depth"], "--exr"),
    ] {
        let mut args = vec!["swatch", &toon, "-o", o, "--quiet"];
        args.extend(extra);
        let r = shadetree(&args);
        assert_eq!(r.status.code(), Some(2), "{args:?}");
        assert!(stderr(&r).contains(says), "{}", stderr(&r));
        assert!(!out.exists());
    }
}

#[test]
fn render_makes_its_missing_output_folders() {
    let dir = tempfile::tempdir().unwrap();
    let scene = Path::new(ROOT).join("examples/vase/scene.toml");
    let (png, exr) = (
        dir.path().join("renders/still/vase.png"),
        dir.path().join("layers/vase.exr"),
    );
    let o = render(&scene, &png, &["--exr", exr.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(png.is_file() && exr.is_file());
    // A folder that names the frame is not made: one folder per frame would be a surprise.
    let per_frame = dir.path().join("f_####/x.png");
    let o = render(&scene, &per_frame, &["--frames", "1..2"]);
    assert_ne!(o.status.code(), Some(0));
    assert!(!dir.path().join("f_0001").exists() && !dir.path().join("f_####").exists());
}
