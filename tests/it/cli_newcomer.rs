//! What a newcomer and their shell expect of the CLI (issue 41): completions each shell
//! loads, a man page, coloured diagnostics that honour NO_COLOR and CLICOLOR_FORCE, output
//! folders made for every writer, farm slurm's folder and log, flags whose values mean what
//! they say, and PNG metadata read back by the `png` crate and by `shadetree info`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_shadetree");
const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn run_in(dir: &Path, args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut c = Command::new(BIN);
    c.args(args).current_dir(dir);
    c.env_remove("NO_COLOR").env_remove("CLICOLOR_FORCE");
    for (k, v) in env {
        c.env(k, v);
    }
    let o = c.output().expect("run shadetree");
    assert!(
        !text(&o.stderr).contains("panicked"),
        "{args:?}: {}",
        text(&o.stderr)
    );
    o
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn graph(name: &str) -> String {
    format!("{ROOT}/graphs/{name}")
}

#[test]
fn completions_are_written_for_each_shell_and_bash_loads_them() {
    let dir = tempfile::tempdir().unwrap();
    for (shell, says) in [
        ("bash", "complete -F _shadetree"),
        ("zsh", "#compdef shadetree"),
        ("fish", "complete -c shadetree"),
        ("powershell", "Register-ArgumentCompleter"),
    ] {
        let o = run_in(dir.path(), &["completions", shell], &[]);
        assert_eq!(o.status.code(), Some(0), "{shell}: {}", text(&o.stderr));
        let script = text(&o.stdout);
        assert!(script.contains(says), "{shell}: no {says:?}");
        assert!(
            script.contains("render") && script.contains("spp"),
            "{shell}"
        );
    }
    let o = Command::new("bash")
        .arg("-c")
        .arg(format!(
            "source <('{BIN}' completions bash) && complete -p shadetree"
        ))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let registered = text(&o.stdout);
    assert!(
        registered.starts_with("complete ")
            && registered.contains("-F _shadetree")
            && registered.trim_end().ends_with(" shadetree"),
        "{registered}"
    );
    let o = run_in(dir.path(), &["completions", "tcsh"], &[]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn the_man_page_is_roff_with_every_command() {
    let o = run_in(Path::new(ROOT), &["man"], &[]);
    assert_eq!(o.status.code(), Some(0));
    let page = text(&o.stdout);
    assert!(page.contains(".TH shadetree 1"), "{}", &page[..200]);
    for s in ["RENDER", "GEN SUNSET", "FARM SLURM", "COMPLETIONS", "INFO"] {
        assert!(page.contains(&format!(".SH \"SHADETREE {s}\"")), "{s}");
    }
}

/// A `.shade` file with a syntax error, in `dir`.
fn bad_shade(dir: &Path) -> PathBuf {
    let p = dir.join("bad.shade");
    std::fs::write(
        &p,
        "shader s() {\n    out color Ci = lerp(rgb(1, 0, 0), \n}\n",
    )
    .unwrap();
    p
}

#[test]
fn diagnostics_are_coloured_when_forced_and_plain_under_no_color() {
    let dir = tempfile::tempdir().unwrap();
    bad_shade(dir.path());
    let check = |env: &[(&str, &str)]| {
        let o = run_in(dir.path(), &["check", "bad.shade"], env);
        assert_eq!(o.status.code(), Some(1));
        text(&o.stderr)
    };
    let forced = check(&[("CLICOLOR_FORCE", "1")]);
    assert!(
        forced.starts_with("\x1b[1;31merror[E0011]\x1b[0m\x1b[1m: expected an expression"),
        "{forced:?}"
    );
    assert!(
        forced.contains("\x1b[1;34m-->\x1b[0m bad.shade:2:"),
        "{forced:?}"
    );
    assert!(forced.contains("\x1b[36mhelp:\x1b[0m"), "{forced:?}");
    // Not a terminal, nothing forced: plain, as files and snapshots want it.
    let piped = check(&[]);
    assert!(
        !piped.contains('\x1b') && piped.starts_with("error[E0011]: expected"),
        "{piped:?}"
    );
    assert_eq!(check(&[("NO_COLOR", "1"), ("CLICOLOR_FORCE", "1")]), piped);
    assert_eq!(check(&[("CLICOLOR_FORCE", "0")]), piped);
    let o = run_in(
        dir.path(),
        &["synth", "missing.png", "-o", "x.png", "--goal", "0.5"],
        &[("CLICOLOR_FORCE", "1")],
    );
    assert!(
        text(&o.stderr).starts_with("\x1b[1;31merror\x1b[0m\x1b[1m:\x1b[0m "),
        "{:?}",
        text(&o.stderr)
    );
}

#[test]
fn every_writer_makes_the_missing_folders_of_its_output() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for args in [
        &["gen", "edgemap", "-o", "a/b/edge.png", "--size", "16"][..],
        &["gen", "flower", "-o", "c/flower.glb", "--resolution", "4"],
        &["gen", "strokes", "-o", "d/strokes.png", "--size", "16"],
        &["gif", "a/b/edge.png", "a/b/edge.png", "-o", "e/f/anim.gif"],
        &[
            "synth",
            "a/b/edge.png",
            "-o",
            "g/synth.png",
            "--goal",
            "0.5",
        ],
        &[
            "gen",
            "sunset",
            "a/b/edge.png",
            "-o",
            "h/sunset.png",
            "--value",
            "0.9",
        ],
    ] {
        let o = run_in(d, args, &[]);
        assert_eq!(o.status.code(), Some(0), "{args:?}: {}", text(&o.stderr));
        let out = args[args.iter().position(|a| *a == "-o").unwrap() + 1];
        assert!(d.join(out).is_file(), "{args:?}");
    }
}

#[test]
fn synth_goal_out_of_range_is_a_usage_error_that_says_the_range() {
    let dir = tempfile::tempdir().unwrap();
    run_in(
        dir.path(),
        &["gen", "edgemap", "-o", "e.png", "--size", "16"],
        &[],
    );
    for goal in ["300", "-1", "nan"] {
        let o = run_in(
            dir.path(),
            &["synth", "e.png", "-o", "s.png", &format!("--goal={goal}")],
            &[],
        );
        assert_eq!(o.status.code(), Some(2), "{goal}");
        assert_eq!(
            text(&o.stderr),
            format!("error: --goal {goal}: give a brightness in 0..1 or an 8-bit level in 0..255 (58, 127)\n")
                .replace("--goal nan", "--goal NaN")
        );
    }
}

#[test]
fn gen_sunset_takes_factors_and_percentages_and_refuses_the_old_reading() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    run_in(
        d,
        &[
            "swatch",
            &graph("toon.shade"),
            "-o",
            "noon.png",
            "--width",
            "32",
            "--height",
            "24",
        ],
        &[],
    );
    let sunset = |out: &str, v: &str| {
        let o = run_in(
            d,
            &[
                "gen",
                "sunset",
                "noon.png",
                "-o",
                out,
                "--value",
                v,
                "--saturation",
                "1.2",
            ],
            &[],
        );
        assert_eq!(o.status.code(), Some(0), "{v}: {}", text(&o.stderr));
        image::open(d.join(out)).unwrap().into_rgb8().into_raw()
    };
    assert_eq!(sunset("factor.png", "0.75"), sunset("percent.png", "-25%"));
    assert_ne!(sunset("factor.png", "0.75"), sunset("same.png", "1"));
    let o = run_in(
        d,
        &[
            "gen", "sunset", "noon.png", "-o", "old.png", "--value", "-0.25",
        ],
        &[],
    );
    assert_eq!(o.status.code(), Some(2));
    let err = text(&o.stderr);
    assert!(
        err.contains("the old reading, times 1 + (-0.25), is `--value 0.75` or `--value -25%`"),
        "{err}"
    );
    assert!(!d.join("old.png").exists());
}

#[test]
fn composite_warns_of_a_parameter_no_layer_binds() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(
        d.join("c.shade"),
        "shader c(float a = 0.5, float b = 0.25, color tint = #ffffff) {\n    out color Ci = tint * a * b\n}\n",
    )
    .unwrap();
    run_in(d, &["gen", "edgemap", "-o", "l.png", "--size", "16"], &[]);
    let o = run_in(
        d,
        &[
            "composite",
            "c.shade",
            "--layer",
            "a=l.png",
            "--set",
            "tint=#ff0000",
            "-o",
            "out.png",
        ],
        &[],
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let err = text(&o.stderr);
    assert!(
        err.contains("warning: `b` is bound to no layer: its default 0.25 is used at every pixel"),
        "{err}"
    );
    assert!(
        !err.contains("`a` is bound") && !err.contains("`tint`"),
        "{err}"
    );
}

/// A small recipe with its own graph, in `d`.
fn small_scene(d: &Path) {
    std::fs::write(
        d.join("scene.toml"),
        "width = 32\nheight = 24\nspp = 1\n[shading]\ngraph = \"look.shade\"\n\
         [[object]]\nname = \"ball\"\nshape = \"sphere\"\nradius = 0.5\n\
         [[light]]\nname = \"sun\"\ntype = \"directional\"\ndirection = [-1.0, -2.0, -1.0]\n",
    )
    .unwrap();
    std::fs::copy(graph("toon.shade"), d.join("look.shade")).unwrap();
}

fn slurm(d: &Path, out: &str) -> Output {
    small_scene(d);
    run_in(
        d,
        &[
            "farm",
            "slurm",
            "scene.toml",
            "--frames",
            "0..3",
            "--chunks",
            "2",
            "-o",
            out,
        ],
        &[],
    )
}

#[test]
fn farm_slurm_makes_its_output_folder_and_logs_there() {
    let dir = tempfile::tempdir().unwrap();
    let o = slurm(dir.path(), "renders/shot/f####.png");
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(dir.path().join("renders/shot").is_dir());
    let script = text(&o.stdout);
    assert!(
        script.contains("#SBATCH --output=renders/shot/shadetree-scene-%A_%a.log\n"),
        "{script}"
    );
}

#[test]
fn farm_slurm_refuses_an_output_folder_that_is_a_file() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("taken"), "a file").unwrap();
    let o = slurm(dir.path(), "taken/sub/f####.png");
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
}

/// The tEXt chunks of a PNG, keyword and text, and whether it has an sRGB chunk, as the `png`
/// crate reads them.
fn chunks(path: &Path) -> (bool, Vec<(String, String)>) {
    let file = std::io::BufReader::new(std::fs::File::open(path).unwrap());
    let reader = png::Decoder::new(file).read_info().unwrap();
    let info = reader.info();
    let text = info
        .uncompressed_latin1_text
        .iter()
        .map(|t| (t.keyword.clone(), t.text.clone()))
        .collect();
    (info.srgb.is_some(), text)
}

#[test]
fn pngs_say_what_made_them_and_the_same_inputs_give_the_same_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    small_scene(d);
    let render = |out: &str, extra: &[&str]| {
        let scene = d.join("scene.toml");
        let mut args = vec!["render", scene.to_str().unwrap(), "-o", out, "--seed", "3"];
        args.extend(extra);
        let o = run_in(d, &args, &[]);
        assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
        std::fs::read(d.join(out)).unwrap()
    };
    let a = render("a.png", &["--threads", "1"]);
    let b = render("elsewhere/b.png", &["--threads", "2", "--quiet"]);
    assert_eq!(
        a, b,
        "outputs, threads and progress are not part of the picture"
    );
    let (srgb, chunk_text) = chunks(&d.join("a.png"));
    assert!(srgb);
    let look = std::fs::read(d.join("look.shade")).unwrap();
    let digest = |b: &[u8]| {
        use sha2::Digest;
        sha2::Sha256::digest(b)
            .iter()
            .map(|x| format!("{x:02x}"))
            .collect::<String>()
    };
    assert_eq!(
        chunk_text,
        [
            (
                "Software".to_string(),
                format!("shadetree {}", env!("CARGO_PKG_VERSION"))
            ),
            (
                "shadetree command".into(),
                "shadetree render scene.toml --seed 3".into()
            ),
            (
                "shadetree graph".into(),
                format!("sha256:{}", digest(digest(&look).as_bytes()))
            ),
        ]
    );
    let c = render("c.png", &["--seed", "4"]);
    assert_ne!(a, c);
    let o = run_in(d, &["info", "a.png"], &[]);
    assert_eq!(o.status.code(), Some(0));
    assert_eq!(
        text_of(&o),
        format!(
            "a.png\n  size      32x24\n  channels  4 (rgba)\n  bit depth 8\n  sRGB      yes (perceptual intent)\n  \
             Software: shadetree {}\n  shadetree command: shadetree render scene.toml --seed 3\n  \
             shadetree graph: sha256:{}\n",
            env!("CARGO_PKG_VERSION"),
            digest(digest(&look).as_bytes())
        )
    );
    std::fs::write(d.join("not.png"), "text").unwrap();
    let o = run_in(d, &["info", "not.png"], &[]);
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o.stderr).contains("not a PNG"), "{}", text(&o.stderr));
}

fn text_of(o: &Output) -> String {
    text(&o.stdout)
}
