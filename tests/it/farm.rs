//! Frame sequences split between processes, through the binary: any split of a range gives
//! the same bytes, a killed run finishes with `--skip-existing`, tiles merge into the whole
//! frame, the manifest tells done from stale and missing, `farm slurm` writes a script whose
//! tasks make the sequence, and bad splits are refused with exit 2. A manifest is untrusted
//! input: one that names files outside its folder, inputs outside the allowed folders, a bad
//! sequence or a symlink is refused before any frame is read or rendered (under a memory cap).

use crate::support::limits;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_shadetree");

/// A sandbox holding a recipe whose light turns over frames 0..11 and its graphs: `look.shade`
/// importing `tone.shade`, in a project folder (`shadetree.toml`, the working directory) beside
/// a folder `outside` holding a secret.
struct Sandbox {
    _root: tempfile::TempDir,
    dir: PathBuf,
    outside: PathBuf,
}

const RECIPE: &str = r#"
width = 48
height = 40
spp = 4
background = [0.9, 0.9, 0.85]

[shading]
graph = "look.shade"

[[object]]
name = "ground"
shape = "plane"
size = [6.0]

[[object]]
name = "ball"
shape = "sphere"
radius = 0.5
translate = [0.0, 0.5, 0.0]

[[light]]
name = "sun"
type = "directional"
direction = [-1.0, -2.0, -1.0]

[camera]
position = [0.0, 2.0, 4.0]
look_at = [0.0, 0.4, 0.0]
fov = 40

[animation]
frames = [0, 11]
fps = 12

[[animate]]
target = "light.sun.direction"
keys = [[0, [-1.0, -2.0, -1.0]], [11, [1.0, -1.0, -0.5]]]
"#;

const LOOK: &str = r#"import "tone.shade"

shader look() {
    let t = tone(dark: rgb(0.1, 0.1, 0.2), light: rgb(0.9, 0.8, 0.6))
    out color Ci = t.c
    out float lit = t.lit
}
"#;

const TONE: &str = r#"shader tone(color dark = rgb(0, 0, 0), color light = rgb(1, 1, 1), float split = 0.5) {
    let lit = luminance(shadows: true) > split
    out color c = lerp(dark, light, lit)
    out float lit = lit
}
"#;

fn sandbox() -> Sandbox {
    let root = tempfile::tempdir().unwrap();
    let s = Sandbox {
        dir: root.path().join("job"),
        outside: root.path().join("outside"),
        _root: root,
    };
    std::fs::create_dir_all(&s.outside).unwrap();
    std::fs::write(s.outside.join("secret.txt"), "TOP SECRET LINE\n").unwrap();
    s.write("shadetree.toml", "");
    s.write("scene.toml", RECIPE);
    s.write("look.shade", LOOK);
    s.write("tone.shade", TONE);
    s
}

impl Sandbox {
    fn path(&self, name: &str) -> PathBuf {
        self.dir.join(name)
    }

    fn write(&self, name: &str, text: &str) {
        let p = self.path(name);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, text).unwrap();
    }

    fn command(&self, args: &[&str]) -> Command {
        let mut c = Command::new(BIN);
        c.current_dir(&self.dir).args(args);
        c
    }

    fn run(&self, args: &[&str]) -> Output {
        self.command(args).output().expect("the binary runs")
    }

    /// Runs and expects success; returns stderr.
    fn ok(&self, args: &[&str]) -> String {
        let o = self.run(args);
        assert!(o.status.success(), "{args:?}: {}", text(&o.stderr));
        text(&o.stderr)
    }

    fn render(&self, out: &str, extra: &[&str]) -> String {
        std::fs::create_dir_all(self.path(out).parent().unwrap()).unwrap();
        let mut args = vec!["render", "scene.toml", "-o", out];
        args.extend_from_slice(extra);
        self.ok(&args)
    }

    fn bytes(&self, name: &str) -> Vec<u8> {
        std::fs::read(self.path(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
    }

    /// The sorted file names of a folder.
    fn files(&self, dir: &str) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(self.path(dir))
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    /// The frames a manifest records, with their PNG digests.
    fn manifest(&self, name: &str) -> BTreeMap<i64, String> {
        let text = std::fs::read_to_string(self.path(name)).unwrap();
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        v["frames"]
            .as_object()
            .unwrap()
            .iter()
            .map(|(k, e)| {
                (
                    k.parse().unwrap(),
                    e["png"]["sha256"].as_str().unwrap().into(),
                )
            })
            .collect()
    }
}

impl Sandbox {
    /// Runs shadetree under the memory cap, as a hostile file would make it run; checks it did
    /// not panic and touched nothing outside. Returns (code, stdout, stderr).
    fn capped(&self, args: &[&str]) -> (i32, String, String) {
        let before = limits::snapshot(&self.outside);
        let o = limits::run_capped(&self.dir, args);
        assert_eq!(
            limits::snapshot(&self.outside),
            before,
            "outside was touched"
        );
        let err = text(&o.stderr);
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        (o.status.code().unwrap_or(-1), text(&o.stdout), err)
    }

    /// The manifest as JSON, changed by `edit`, written back.
    fn tamper(&self, name: &str, edit: impl FnOnce(&mut serde_json::Value)) {
        let p = self.path(name);
        let mut v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&p).unwrap()).unwrap();
        edit(&mut v);
        std::fs::write(&p, v.to_string()).unwrap();
    }
}

/// The lowercase hex SHA-256 of a file, as a manifest records it.
fn sha256_of(path: &Path) -> String {
    use sha2::Digest;
    let bytes = std::fs::read(path).unwrap();
    sha2::Sha256::digest(&bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn frame(dir: &str, n: i64, ext: &str) -> String {
    format!("{dir}/f{n:04}.{ext}")
}

/// The frames named by the `wrote DIR/fNNNN.png` lines of a render's stderr.
fn wrote(stderr: &str) -> Vec<i64> {
    stderr
        .lines()
        .filter_map(|l| l.strip_prefix("wrote "))
        .filter_map(|l| l.split(".png").next()?.rsplit("/f").next()?.parse().ok())
        .collect()
}

fn args(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}

#[test]
fn one_call_two_ranges_and_two_chunks_give_the_same_bytes() {
    let s = sandbox();
    let exr = ["--aov", "depth"];
    let with = |d: &str, more: &[&str]| -> Vec<String> {
        let mut v: Vec<String> = vec!["--exr".into(), format!("{d}/f####.exr")];
        v.extend(exr.iter().chain(more).map(|a| a.to_string()));
        v
    };
    s.render("one/f####.png", &args(&with("one", &["--frames", "0..3"])));
    s.render("two/f####.png", &args(&with("two", &["--frames", "0..1"])));
    s.render("two/f####.png", &args(&with("two", &["--frames", "2..3"])));
    // The two chunks run at once and share one manifest.
    std::fs::create_dir_all(s.path("chunks")).unwrap();
    let chunks: Vec<_> = ["1/2", "2/2"]
        .iter()
        .map(|c| {
            let mut a = vec!["render", "scene.toml", "-o", "chunks/f####.png"];
            let w = with(
                "chunks",
                &["--frames", "0..3", "--chunk", c, "--threads", "1"],
            );
            a.extend(args(&w));
            s.command(&a).stderr(Stdio::piped()).spawn().unwrap()
        })
        .collect();
    for c in chunks {
        let o = c.wait_with_output().unwrap();
        assert!(o.status.success(), "{}", text(&o.stderr));
    }
    for n in 0..4 {
        for ext in ["png", "exr"] {
            let want = s.bytes(&frame("one", n, ext));
            assert_eq!(
                want,
                s.bytes(&frame("two", n, ext)),
                "two ranges, frame {n} {ext}"
            );
            assert_eq!(
                want,
                s.bytes(&frame("chunks", n, ext)),
                "two chunks, frame {n} {ext}"
            );
        }
    }
    assert_ne!(
        s.bytes(&frame("one", 0, "png")),
        s.bytes(&frame("one", 3, "png"))
    );
    let m = s.manifest("chunks/f####.frames.json");
    assert_eq!(m.keys().copied().collect::<Vec<_>>(), [0, 1, 2, 3]);
    assert_eq!(m, s.manifest("one/f####.frames.json"));
}

#[test]
fn a_step_renders_every_nth_frame_and_chunks_split_those() {
    let s = sandbox();
    s.render("all/f####.png", &["--frames", "0..7"]);
    s.render("step/f####.png", &["--frames", "1..7:3"]);
    let made = s.files("step");
    let want = [
        ".f####.frames.json.lock",
        "f####.frames.json",
        "f0001.png",
        "f0004.png",
        "f0007.png",
    ];
    assert_eq!(made, want);
    // Three frames in two chunks: the first holds one, the second two.
    let err = s.render("chunk/f####.png", &["--frames", "1..7:3", "--chunk", "2/2"]);
    assert_eq!(wrote(&err), [4, 7]);
    for n in [1, 4, 7] {
        assert_eq!(
            s.bytes(&frame("all", n, "png")),
            s.bytes(&frame("step", n, "png"))
        );
    }
    let o = s.run(&["farm", "status", "step/f####.png"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(text(&o.stdout).ends_with("3 frames: 3 done, 0 stale, 0 missing\n"));
}

#[test]
fn a_killed_run_is_finished_by_skip_existing_rendering_only_what_is_missing() {
    let s = sandbox();
    // Frames slow enough (about half a second each) to kill the run between two of them.
    let slow = [
        "--width",
        "128",
        "--height",
        "96",
        "--spp",
        "16",
        "--threads",
        "1",
    ];
    let frames = ["--frames", "0..5"];
    s.render("whole/f####.png", &[&slow[..], &frames[..]].concat());
    std::fs::create_dir_all(s.path("run")).unwrap();
    let mut args = vec!["render", "scene.toml", "-o", "run/f####.png"];
    args.extend(slow.iter().chain(&frames));
    let mut child = s.command(&args).stderr(Stdio::null()).spawn().unwrap();
    let manifest = s.path("run/f####.frames.json");
    let start = Instant::now();
    while !manifest.exists() {
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "no frame finished"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    let finished = s.manifest("run/f####.frames.json");
    let k = finished.len();
    assert!((1..6).contains(&k), "{k} frames finished before the kill");
    let err = s.render(
        "run/f####.png",
        &[&slow[..], &frames[..], &["--skip-existing"]].concat(),
    );
    assert!(
        err.contains(&format!(
            "skip-existing: {k} of 6 frames finished, rendering {}",
            6 - k
        )),
        "{err}"
    );
    let missing: Vec<i64> = (0..6).filter(|n| !finished.contains_key(n)).collect();
    assert_eq!(wrote(&err), missing);
    for n in 0..6 {
        assert_eq!(
            s.bytes(&frame("whole", n, "png")),
            s.bytes(&frame("run", n, "png")),
            "{n}"
        );
    }
    // Finished entries were kept as they were.
    let after = s.manifest("run/f####.frames.json");
    assert!(finished.iter().all(|(n, d)| after[n] == *d));
    assert_eq!(after.len(), 6);
}

#[test]
fn merged_tiles_equal_the_whole_frame_png_and_exr_layers() {
    let s = sandbox();
    let base = [
        "--frames",
        "5..5",
        "--exr",
        "t/f.exr",
        "--aov",
        "depth,normal,objectid",
    ];
    s.render("t/f.png", &base);
    // 40 rows in 3 bands of 13, 13 and 14: the bands do not follow the 16-pixel tiles.
    for (i, threads) in [("1/3", "1"), ("2/3", "2"), ("3/3", "1")] {
        s.render(
            "t/f.png",
            &[&base[..], &["--tile", i, "--threads", threads]].concat(),
        );
    }
    let tiles = |ext: &str| {
        (1..=3)
            .map(|i| format!("t/f.tile{i}of3.{ext}"))
            .collect::<Vec<_>>()
    };
    let mut args = vec!["merge"];
    let (png, exr) = (tiles("png"), tiles("exr"));
    args.extend(png.iter().chain(&exr).map(String::as_str));
    args.extend(["-o", "t/m.png", "--exr", "t/m.exr"]);
    s.ok(&args);
    assert_eq!(s.bytes("t/m.png"), s.bytes("t/f.png"));
    assert_eq!(s.bytes("t/m.exr"), s.bytes("t/f.exr"));
    let sidecar = std::fs::read_to_string(s.path("t/f.tile2of3.json")).unwrap();
    assert_eq!(
        sidecar.trim(),
        r#"{"frame_width":48,"frame_height":40,"window":{"x":0,"y":13,"width":48,"height":13}}"#
    );
    // A missing tile and a tile given twice are refused.
    let o = s.run(&["merge", &png[0], &png[2], "-o", "t/bad.png"]);
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(
        text(&o.stderr),
        "error: no tile holds pixel (0, 13) (rows 13..26 are incomplete): is a tile missing?\n"
    );
    let o = s.run(&[
        "merge",
        &exr[0],
        &exr[1],
        &exr[1],
        &exr[2],
        "--exr",
        "t/bad.exr",
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        text(&o.stderr).contains(
            "`t/f.tile2of3.exr` and `t/f.tile2of3.exr` overlap at columns 0..48, rows 13..26"
        ),
        "{}",
        text(&o.stderr)
    );
    assert!(!s.path("t/bad.png").exists() && !s.path("t/bad.exr").exists());
    let o = s.run(&["merge", &png[0], "--exr", "t/bad.exr"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
}

#[test]
fn the_manifest_marks_frames_stale_after_a_graph_edit() {
    let s = sandbox();
    s.render("seq/f####.png", &["--frames", "0..2"]);
    let status = || {
        let o = s.run(&["farm", "status", "seq/f####.png"]);
        (o.status.code(), text(&o.stdout))
    };
    let (code, out) = status();
    assert_eq!(code, Some(0), "{out}");
    assert!(out.contains("     1  done     f0001.png"), "{out}");
    // The imported graph changes: every frame is stale, naming the file.
    s.write("tone.shade", &TONE.replace("split = 0.5", "split = 0.3"));
    let (code, out) = status();
    assert_eq!(code, Some(1));
    let tone = std::fs::canonicalize(s.path("tone.shade")).unwrap();
    let stale = format!("     2  stale    f0002.png  changed: {}", tone.display());
    assert!(out.contains(&stale), "{out}");
    assert!(
        out.ends_with("3 frames: 0 done, 3 stale, 0 missing\n"),
        "{out}"
    );
    // A frame file removed is missing; --skip-existing re-renders all three.
    std::fs::remove_file(s.path("seq/f0000.png")).unwrap();
    let (_, out) = status();
    assert!(
        out.contains("     0  missing  (a file of it is gone or changed)"),
        "{out}"
    );
    let err = s.render("seq/f####.png", &["--frames", "0..2", "--skip-existing"]);
    assert_eq!(wrote(&err), [0, 1, 2]);
    assert_eq!(status().0, Some(0));
    // Other flags make other pixels: those frames are not finished either.
    let err = s.render(
        "seq/f####.png",
        &["--frames", "0..2", "--skip-existing", "--spp", "1"],
    );
    assert_eq!(wrote(&err), [0, 1, 2]);
    let err = s.render(
        "seq/f####.png",
        &["--frames", "0..2", "--skip-existing", "--spp", "1"],
    );
    assert!(
        err.contains("skip-existing: 3 of 3 frames finished, rendering 0"),
        "{err}"
    );
}

#[test]
fn farm_slurm_writes_an_array_script_whose_tasks_make_the_sequence() {
    let s = sandbox();
    s.render("ref/f####.png", &["--frames", "0..11:2"]);
    std::fs::create_dir_all(s.path("farm")).unwrap();
    let o = s.run(&[
        "farm",
        "slurm",
        "scene.toml",
        "--frames",
        "0..11:2",
        "--chunks",
        "4",
        "-o",
        "farm/f####.png",
        "--partition",
        "render",
        "--threads",
        "1",
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let script = text(&o.stdout);
    let cwd = std::fs::canonicalize(&s.dir).unwrap();
    for line in [
        "#!/bin/bash\n".to_string(),
        "#SBATCH --array=1-4\n".into(),
        format!("#SBATCH --chdir={}\n", cwd.display()),
        "#SBATCH --partition=render\n".into(),
        "#SBATCH --cpus-per-task=1\n".into(),
        format!(
            "exec {BIN} render scene.toml --frames 0..11:2 -o 'farm/f####.png' --threads 1 \
             --chunk \"$((SLURM_ARRAY_TASK_ID))/4\" --skip-existing\n"
        ),
    ] {
        assert!(script.contains(&line), "{line:?} not in\n{script}");
    }
    // Run each array task as Slurm would, without Slurm.
    s.write("job.sh", &script);
    for task in 1..=4 {
        let o = Command::new("bash")
            .arg(s.path("job.sh"))
            .env("SLURM_ARRAY_TASK_ID", task.to_string())
            .output()
            .unwrap();
        assert!(o.status.success(), "task {task}: {}", text(&o.stderr));
    }
    for n in (0..12).step_by(2) {
        assert_eq!(
            s.bytes(&frame("ref", n, "png")),
            s.bytes(&frame("farm", n, "png"))
        );
    }
    let o = s.run(&["farm", "status", "farm/f####.png"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stdout));
}

#[test]
fn bad_splits_and_patterns_exit_2_with_a_message() {
    let s = sandbox();
    s.write("still.toml", &format!("output = \"still.png\"\n{RECIPE}"));
    let cases: [(&[&str], &str); 9] = [
        (
            &["render", "scene.toml", "-o", "f####.png", "--chunk", "0/4"],
            "error: --chunk `0/4`: I counts from 1; write I/N with 1 <= I <= N",
        ),
        (
            &["render", "scene.toml", "-o", "f####.png", "--chunk", "5/4"],
            "error: --chunk `5/4`: 5 is past the last of 4; write I/N with 1 <= I <= N",
        ),
        (
            &[
                "render",
                "scene.toml",
                "-o",
                "f####.png",
                "--frames",
                "0..10:0",
            ],
            "error: --frames `0..10:0`: the step must be at least 1",
        ),
        (
            &["render", "scene.toml", "-o", "f.png", "--frames", "0..3"],
            "error: -o `f.png`: several frames need `####` in the name",
        ),
        (
            &["render", "scene.toml", "-o", "f####.png", "--exr", "f.exr"],
            "error: --exr `f.exr`: several frames need `####` in the name",
        ),
        (
            &["render", "still.toml"],
            "error: the recipe's `output` `still.png`: several frames need `####` in the name",
        ),
        (
            &["swatch", "look.shade", "-o", "s.png", "--chunk", "1/2"],
            "error: --chunk works on a frame sequence: add --frames A..B",
        ),
        (
            &["render", "scene.toml", "-o", "f####.png", "--tile", "41/41"],
            "error: --tile 41/41: a frame 40 rows high splits into at most 40 bands",
        ),
        (
            &[
                "farm",
                "slurm",
                "scene.toml",
                "--chunks",
                "13",
                "-o",
                "f####.png",
            ],
            "error: --chunks 13: frames 0..11 split into 1 to 12 chunks",
        ),
    ];
    for (args, message) in cases {
        let o = s.run(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", text(&o.stderr));
        assert!(
            text(&o.stderr).starts_with(message),
            "{args:?}: {}",
            text(&o.stderr)
        );
    }
    assert_eq!(
        s.files("."),
        [
            "look.shade",
            "scene.toml",
            "shadetree.toml",
            "still.toml",
            "tone.shade"
        ]
    );
}

#[test]
fn a_damaged_manifest_stops_the_render_before_any_frame() {
    let s = sandbox();
    s.write("seq/f####.frames.json", "{\"version\": 1, \"frames\": [}\n");
    let o = s.run(&[
        "render",
        "scene.toml",
        "-o",
        "seq/f####.png",
        "--frames",
        "0..1",
    ]);
    assert_eq!(o.status.code(), Some(1));
    let err = text(&o.stderr);
    assert!(err.starts_with("error: seq/f####.frames.json:1:"), "{err}");
    assert!(
        err.contains("delete it to start the record afresh"),
        "{err}"
    );
    assert_eq!(s.files("seq"), ["f####.frames.json"]);
}

#[test]
fn a_swatch_sequence_splits_the_same_way() {
    let s = sandbox();
    let base = [
        "swatch",
        "look.shade",
        "--width",
        "24",
        "--height",
        "24",
        "--spp",
        "1",
    ];
    let run = |out: &str, more: &[&str]| s.ok(&[&base[..], &["-o", out], more].concat());
    run("f####.png", &["--frames", "0..1"]);
    run("c####.png", &["--frames", "0..1", "--chunk", "2/2"]);
    run("c####.png", &["--frames", "0..1", "--chunk", "1/2"]);
    for n in 0..2 {
        let name = |p: &str| format!("{p}{n:04}.png");
        assert_eq!(s.bytes(&name("f")), s.bytes(&name("c")));
    }
    assert!(Path::new(&s.path("c####.frames.json")).exists());
}

/// How each frame of a manifest got its BVH.
fn bvh_uses(s: &Sandbox, manifest: &str) -> Vec<String> {
    let text = std::fs::read_to_string(s.path(manifest)).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let frames = v["frames"].as_object().unwrap();
    let mut numbered: Vec<(i64, String)> = frames
        .iter()
        .map(|(k, e)| (k.parse().unwrap(), e["bvh"].as_str().unwrap().into()))
        .collect();
    numbered.sort();
    numbered.into_iter().map(|(_, b)| b).collect()
}

#[test]
fn moving_geometry_refits_the_shared_bvh_and_every_split_gives_the_same_bytes() {
    let s = sandbox();
    // The ball rolls a little over frames 0..2 (the same triangles, moved: a refit), then
    // shrinks to nothing at frame 3 (its triangles degenerate: the tree is rebuilt).
    let moving = format!(
        "{RECIPE}
[[animate]]
target = \"object.ball.translate\"
keys = [[0, [0.0, 0.5, 0.0]], [2, [0.3, 0.5, 0.1]]]

[[animate]]
target = \"object.ball.scale\"
keys = [[2, [1.0, 1.0, 1.0]], [3, [0.0, 0.0, 0.0]]]
"
    );
    s.write("scene.toml", &moving);
    s.render("one/f####.png", &["--frames", "0..3"]);
    assert_eq!(
        bvh_uses(&s, "one/f####.frames.json"),
        ["reused", "refitted", "refitted", "rebuilt"]
    );
    // Each frame alone, in reverse order: no process sees the frames before it.
    for n in (0..4).rev() {
        let f = format!("{n}..{n}");
        s.render("alone/f####.png", &["--frames", &f, "--threads", "1"]);
    }
    s.render("chunk/f####.png", &["--frames", "0..3", "--chunk", "2/2"]);
    for n in 0..4 {
        let want = s.bytes(&frame("one", n, "png"));
        assert_eq!(want, s.bytes(&frame("alone", n, "png")), "frame {n} alone");
        if n >= 2 {
            assert_eq!(want, s.bytes(&frame("chunk", n, "png")), "frame {n} chunk");
        }
    }
    assert_ne!(
        s.bytes(&frame("one", 0, "png")),
        s.bytes(&frame("one", 2, "png"))
    );
    assert_eq!(
        bvh_uses(&s, "alone/f####.frames.json"),
        bvh_uses(&s, "one/f####.frames.json")
    );
}

#[test]
fn damaged_or_unrecorded_outputs_are_never_counted_as_finished() {
    let s = sandbox();
    let exr = |d: &str| format!("{d}/f####.exr");
    let frames = ["--frames", "0..4"];
    let whole_exr = exr("whole");
    s.render(
        "whole/f####.png",
        &[&frames[..], &["--exr", &whole_exr]].concat(),
    );
    let run_exr = exr("run");
    let run = |more: &[&str]| {
        s.render(
            "run/f####.png",
            &[&frames[..], &["--exr", &run_exr], more].concat(),
        )
    };
    run(&[]);
    // Frame 0: its EXR cut short; frame 1: its PNG cut short (a torn copy, a full disk);
    // frame 2: a leftover temporary file of a killed write beside it; frame 3: written but
    // never recorded (killed between the rename and the manifest update).
    let cut = |name: &str| {
        let b = s.bytes(name);
        std::fs::write(s.path(name), &b[..b.len() / 2]).unwrap();
    };
    cut(&frame("run", 0, "exr"));
    cut(&frame("run", 1, "png"));
    s.write("run/.f0002.png.999-0.tmp", "half a frame");
    let m = s.path("run/f####.frames.json");
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&m).unwrap()).unwrap();
    v["frames"].as_object_mut().unwrap().remove("3");
    std::fs::write(&m, v.to_string()).unwrap();
    let err = run(&["--skip-existing"]);
    assert!(
        err.contains("skip-existing: 2 of 5 frames finished, rendering 3"),
        "{err}"
    );
    assert_eq!(wrote(&err), [0, 1, 3]);
    for n in 0..5 {
        for ext in ["png", "exr"] {
            let (want, got) = (frame("whole", n, ext), frame("run", n, ext));
            assert_eq!(s.bytes(&want), s.bytes(&got), "{got}");
        }
    }
    let o = s.run(&["farm", "status", "run/f####.png"]);
    assert!(text(&o.stdout).ends_with("5 frames: 5 done, 0 stale, 0 missing\n"));
}

/// The tail of every refusal of a manifest's content.
const NOT_OURS: &str =
    "not a frame manifest shadetree wrote (delete it to start the record afresh)";

#[test]
fn a_manifest_sequence_with_no_step_or_backwards_or_over_the_budget_is_refused() {
    let s = sandbox();
    let m = "seq/f####.frames.json";
    let with = |seq: &str| {
        s.write(
            m,
            &format!("{{\"version\": 1, \"sequence\": {seq}, \"inputs\": {{}}, \"frames\": {{}}}}"),
        );
        s.capped(&["farm", "status", "seq/f####.png"])
    };
    // Before: a division by zero, and frame counts wrapped to about 2^64 (out of memory).
    let cases = [
        (
            r#"{"first": 0, "last": 3, "step": 0}"#,
            1,
            format!("error: {m}: `sequence.step` is 0, below 1: {NOT_OURS}\n"),
        ),
        (
            r#"{"first": 0, "last": 3, "step": -2}"#,
            1,
            format!("error: {m}: `sequence.step` is -2, below 1: {NOT_OURS}\n"),
        ),
        (
            r#"{"first": 5, "last": 1, "step": 1}"#,
            1,
            format!("error: {m}: `sequence.first` 5 is after `sequence.last` 1: {NOT_OURS}\n"),
        ),
        (
            r#"{"first": -9223372036854775808, "last": 9223372036854775807, "step": 1}"#,
            2,
            format!(
                "error: the sequence -9223372036854775808..9223372036854775807 of `{m}`: \
                 18446744073709551615 is over the limit of 100000 frames per call; pass \
                 --no-limits if you mean it\n"
            ),
        ),
    ];
    for (seq, code, message) in cases {
        let (got, out, err) = with(seq);
        assert_eq!(
            (got, out.as_str(), err.as_str()),
            (code, "", message.as_str()),
            "{seq}"
        );
    }
    // The --frames flag is held to the frame budget too (before: out of memory).
    with(r#"{"first": 0, "last": 3, "step": 1}"#);
    let (code, out, err) = s.capped(&[
        "farm",
        "status",
        "seq/f####.png",
        "--frames",
        "0..9223372036854775807",
    ]);
    assert_eq!((code, out.as_str()), (2, ""), "{err}");
    assert_eq!(
        err,
        "error: --frames 0..9223372036854775807: 9223372036854775808 is over the limit of 100000 \
         frames per call; pass --no-limits if you mean it\n"
    );
    // A render finds the same manifest refused before its first frame.
    with(r#"{"first": 0, "last": 3, "step": 0}"#);
    let (code, _, err) = s.capped(&[
        "render",
        "scene.toml",
        "-o",
        "seq/f####.png",
        "--frames",
        "0..1",
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.starts_with(&format!("error: {m}: `sequence.step` is 0")),
        "{err}"
    );
    assert_eq!(s.files("seq"), ["f####.frames.json"]);
}

#[test]
fn frame_entries_naming_files_outside_the_folder_are_refused_never_done() {
    let s = sandbox();
    s.render("seq/f####.png", &["--frames", "0..1"]);
    let m = "seq/f####.frames.json";
    let good = std::fs::read_to_string(s.path(m)).unwrap();
    let passwd = Path::new("/etc/passwd");
    let secret = s.outside.join("secret.txt");
    // Each with its real size and digest, so the record would be "intact".
    let targets: [(&str, &Path); 4] = [
        ("../../../../../../../../etc/passwd", passwd),
        ("/etc/passwd", passwd),
        ("../../outside/secret.txt", &secret),
        ("sub/../../../outside/secret.txt", &secret),
    ];
    for (name, real) in targets {
        std::fs::write(s.path(m), &good).unwrap();
        s.tamper(m, |v| {
            let png = &mut v["frames"]["1"]["png"];
            png["file"] = name.into();
            png["bytes"] = std::fs::metadata(real).unwrap().len().into();
            png["sha256"] = sha256_of(real).into();
        });
        let want = format!(
            "error: {m}: `frames.1.png.file` `{name}` is not a file name in the manifest's \
             folder: {NOT_OURS}\n"
        );
        // Before: "1  done  ../../../../etc/passwd", exit 0.
        let (code, out, err) = s.capped(&["farm", "status", "seq/f####.png"]);
        assert_eq!(
            (code, out.as_str(), err.as_str()),
            (1, "", want.as_str()),
            "{name}"
        );
        let (code, _, err) = s.capped(&[
            "render",
            "scene.toml",
            "-o",
            "seq/f####.png",
            "--frames",
            "0..1",
            "--skip-existing",
        ]);
        assert_eq!((code, err.as_str()), (1, want.as_str()), "{name}");
    }
}

#[test]
fn a_guessed_digest_of_a_file_outside_gets_the_same_answer_right_or_wrong() {
    let s = sandbox();
    s.render("seq/f####.png", &["--frames", "0..0"]);
    let m = "seq/f####.frames.json";
    let good = std::fs::read_to_string(s.path(m)).unwrap();
    let key = {
        let v: serde_json::Value = serde_json::from_str(&good).unwrap();
        v["frames"]["0"]["inputs"].as_str().unwrap().to_string()
    };
    let shadow = Path::new("/etc/shadow");
    let secret = std::fs::canonicalize(s.outside.join("secret.txt")).unwrap();
    let guess = |file: &Path, right: bool| {
        std::fs::write(s.path(m), &good).unwrap();
        let digest = match std::fs::read(file) {
            Ok(_) if right => sha256_of(file),
            _ => "0".repeat(64),
        };
        s.tamper(m, |v| {
            v["inputs"][&key]["files"][file.to_str().unwrap()] = digest.into();
        });
        s.capped(&["farm", "status", "seq/f####.png"])
    };
    for file in [shadow, &secret] {
        let want = format!(
            "error: {m}: `inputs.{key}.files`: `{}` is outside the folders this job may read; \
             pass `--allow-path {}` to allow it\n",
            file.display(),
            file.parent().unwrap().display()
        );
        // Before: a right guess was "done" (exit 0), a wrong one "stale" (exit 1).
        let (right, wrong) = (guess(file, true), guess(file, false));
        assert_eq!(
            right,
            (1, String::new(), want.clone()),
            "{}",
            file.display()
        );
        assert_eq!(wrong, right, "{}", file.display());
    }
    // A path written other than canonically is refused as it stands.
    std::fs::write(s.path(m), &good).unwrap();
    s.tamper(m, |v| {
        v["inputs"][&key]["files"]["../outside/secret.txt"] = "0".into()
    });
    let (code, _, err) = s.capped(&["farm", "status", "seq/f####.png"]);
    assert_eq!(code, 1);
    assert_eq!(
        err,
        format!(
            "error: {m}: `inputs.{key}.files` `../outside/secret.txt` is not a canonical path: \
             {NOT_OURS}\n"
        )
    );
    // Allowed with --allow-path, the file is read and compared.
    guess(&secret, true);
    let outside = s.outside.to_str().unwrap();
    let (code, out, err) = s.capped(&["farm", "status", "seq/f####.png", "--allow-path", outside]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.ends_with("1 frames: 1 done, 0 stale, 0 missing\n"),
        "{out}"
    );
}

#[test]
fn skip_existing_never_counts_a_symlinked_output_as_finished() {
    let s = sandbox();
    s.render("seq/f####.png", &["--frames", "0..1"]);
    // Frame 0 moved outside, a symlink in its place: the same bytes, the same digest.
    let moved = s.outside.join("f0000.png");
    std::fs::rename(s.path("seq/f0000.png"), &moved).unwrap();
    std::os::unix::fs::symlink(&moved, s.path("seq/f0000.png")).unwrap();
    // Before: "skip-existing: 2 of 2 frames finished, rendering 0", exit 0.
    let (code, _, err) = s.capped(&[
        "render",
        "scene.toml",
        "-o",
        "seq/f####.png",
        "--frames",
        "0..1",
        "--skip-existing",
    ]);
    assert_eq!(code, 2, "{err}");
    assert_eq!(
        err,
        "skip-existing: 1 of 2 frames finished, rendering 1\n\
         error: `seq/f0000.png` is not a regular file (it is a symbolic link)\n"
    );
    let (code, out, _) = s.capped(&["farm", "status", "seq/f####.png"]);
    assert_eq!(code, 1);
    assert!(
        out.starts_with("     0  missing  (a file of it is gone or changed)\n"),
        "{out}"
    );
}

#[test]
fn a_manifest_or_lock_that_cannot_be_replaced_is_refused_before_any_frame_renders() {
    let s = sandbox();
    let render = || {
        s.capped(&[
            "render",
            "scene.toml",
            "-o",
            "seq/f####.png",
            "--frames",
            "0..1",
        ])
    };
    let empty = s.outside.join("m.json");
    std::fs::write(&empty, r#"{"version": 1, "inputs": {}, "frames": {}}"#).unwrap();
    std::fs::create_dir_all(s.path("seq")).unwrap();
    let (m, lock) = ("seq/f####.frames.json", "seq/.f####.frames.json.lock");
    std::os::unix::fs::symlink(&empty, s.path(m)).unwrap();
    // Before: frame 0 rendered and written, then exit 3.
    let (code, _, err) = render();
    assert_eq!(code, 2, "{err}");
    assert_eq!(
        err,
        format!("error: `{m}` is not a regular file (it is a symbolic link)\n")
    );
    assert_eq!(s.files("seq"), ["f####.frames.json"]);
    // Status reads no manifest through a link either.
    let (code, out, err) = s.capped(&["farm", "status", "seq/f####.png"]);
    assert_eq!((code, out.as_str()), (1, ""));
    assert_eq!(
        err,
        format!("error: `{m}` is not a regular file (it is a symbolic link)\n")
    );
    std::fs::remove_file(s.path(m)).unwrap();
    std::os::unix::fs::symlink(s.outside.join("secret.txt"), s.path(lock)).unwrap();
    let (code, _, err) = render();
    assert_eq!(code, 2, "{err}");
    assert_eq!(
        err,
        format!("error: `{lock}` is not a regular file (it is a symbolic link)\n")
    );
    assert_eq!(s.files("seq"), [".f####.frames.json.lock"]);
    std::fs::remove_file(s.path(lock)).unwrap();
    std::fs::create_dir_all(s.path(m)).unwrap();
    let (code, _, err) = render();
    assert_eq!(code, 2, "{err}");
    assert_eq!(
        err,
        format!("error: `{m}` is not a regular file (it is a folder)\n")
    );
}

#[test]
fn a_sequence_keeps_its_frames_beside_its_manifest() {
    let s = sandbox();
    std::fs::create_dir_all(s.path("seq")).unwrap();
    std::fs::create_dir_all(s.path("exr")).unwrap();
    // Before: rendered, the EXR recorded by an absolute path a manifest may not hold.
    let (code, _, err) = s.capped(&[
        "render",
        "scene.toml",
        "-o",
        "seq/f####.png",
        "--exr",
        "exr/f####.exr",
        "--frames",
        "0..1",
    ]);
    assert_eq!(code, 2, "{err}");
    assert_eq!(
        err,
        "error: --exr `exr/f####.exr`: a sequence's frames lie beside its manifest \
         `seq/f####.frames.json`; give -o and --exr one folder\n"
    );
    assert!(s.files("seq").is_empty() && s.files("exr").is_empty());
    // One folder named two ways is one folder.
    s.render(
        "seq/f####.png",
        &["--exr", "./seq/f####.exr", "--frames", "0..0"],
    );
    let o = s.run(&["farm", "status", "seq/f####.png"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
}

#[test]
fn a_file_named_by_every_entry_of_a_manifest_is_read_once() {
    let s = sandbox();
    // One 32 MiB file in the manifest's folder, named by 2,000 entries as their frame and, each
    // under its own key, as their input. Before: read 4,000 times (128 GiB), past the cap's 60 s.
    let size = 32usize << 20;
    s.write("seq/big.png", "");
    std::fs::write(s.path("seq/big.png"), vec![7u8; size]).unwrap();
    let digest = sha256_of(&s.path("seq/big.png"));
    let canonical = std::fs::canonicalize(s.path("seq/big.png")).unwrap();
    let (mut inputs, mut frames) = (serde_json::Map::new(), serde_json::Map::new());
    for n in 0..2000 {
        let key = format!("k{n}");
        let files = serde_json::json!({ canonical.to_str().unwrap(): digest });
        inputs.insert(
            key.clone(),
            serde_json::json!({"settings": "s", "files": files}),
        );
        let png = serde_json::json!({"file": "big.png", "bytes": size, "sha256": digest});
        let entry = serde_json::json!({
            "inputs": key, "seconds": 0.0, "samples": 1, "png": png, "exr": null
        });
        frames.insert(n.to_string(), entry);
    }
    let m = serde_json::json!({
        "version": 1,
        "sequence": {"first": 0, "last": 1999, "step": 1},
        "inputs": inputs,
        "frames": frames,
    });
    s.write("seq/f####.frames.json", &m.to_string());
    let start = Instant::now();
    let (code, out, err) = s.capped(&["farm", "status", "seq/f####.png"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.ends_with("2000 frames: 2000 done, 0 stale, 0 missing\n"),
        "{out}"
    );
    assert!(
        start.elapsed() < Duration::from_secs(30),
        "{:?}",
        start.elapsed()
    );
}
