//! `check`, `test`, `nodes` and `graph --format dot` on real files, through the real binary.

use std::path::Path;
use std::process::Command;

/// Runs `shadetree ARGS` from the package root: exit code, stdout, stderr.
fn run(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_shadetree"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run shadetree");
    let text = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
    let (stdout, stderr) = (text(&out.stdout), text(&out.stderr));
    assert!(!stderr.contains("panicked"), "{args:?} panicked:\n{stderr}");
    (out.status.code().unwrap_or(-1), stdout, stderr)
}

/// The shipped graphs, sorted.
fn shipped() -> Vec<String> {
    fn walk(dir: &Path, rel: &str, out: &mut Vec<String>) {
        for e in std::fs::read_dir(dir)
            .expect("graphs/")
            .filter_map(|e| e.ok())
        {
            let name = e.file_name().to_string_lossy().into_owned();
            let path = e.path();
            if path.is_dir() {
                walk(&path, &format!("{rel}/{name}"), out);
            } else if name.ends_with(".shade") {
                out.push(format!("{rel}/{name}"));
            }
        }
    }
    let mut v = Vec::new();
    walk(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("graphs"),
        "graphs",
        &mut v,
    );
    v.sort();
    assert!(v.len() >= 3, "shipped graphs: {v:?}");
    v
}

#[test]
fn every_shipped_graph_checks_clean() {
    for g in shipped() {
        let (code, _, stderr) = run(&["check", &g]);
        assert_eq!(code, 0, "{g}:\n{stderr}");
        assert_eq!(stderr, "checked 1 file: 0 errors, 0 warnings\n", "{g}");
    }
}

/// `test -v` lists every passing test at its place, then the summary.
#[test]
fn test_verbose_lists_each_passing_test() {
    let (code, stdout, _) = run(&["test", "-v", "graphs/charcoal.shade"]);
    assert_eq!(code, 0, "{stdout}");
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("graphs/charcoal.shade"),
    )
    .unwrap();
    let want: Vec<String> = text
        .lines()
        .enumerate()
        .filter_map(|(i, l)| {
            let name = l.strip_prefix("test \"")?.split('"').next()?;
            Some(format!(
                "ok   graphs/charcoal.shade:{}:1 test \"{name}\"",
                i + 1
            ))
        })
        .collect();
    assert!(want.len() >= 7);
    let mut lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(
        lines.pop(),
        Some(format!("{} passed, 0 failed", want.len()).as_str())
    );
    assert_eq!(lines, want);
}

/// A folder checks every .shade file below it, as `test` runs them.
#[test]
fn check_takes_a_folder() {
    let n = shipped().len();
    let (code, _, stderr) = run(&["check", "graphs/"]);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(stderr, format!("checked {n} files: 0 errors, 0 warnings\n"));
    let (code, _, stderr) = run(&["check", "tests/bad/no-such-folder"]);
    assert_eq!(code, 1);
    assert_eq!(stderr, "error: `tests/bad/no-such-folder` does not exist\n");
}

#[test]
fn check_counts_files_and_errors() {
    let (code, _, stderr) = run(&[
        "check",
        "graphs/toon.shade",
        "tests/bad/sem_unknown_name.shade",
        "tests/bad/sem_cycle.shade",
    ]);
    assert_eq!(code, 1);
    assert!(
        stderr.ends_with("checked 3 files: 2 errors, 0 warnings\n"),
        "{stderr}"
    );
}

#[test]
fn shipped_tests_pass() {
    let tests: usize = shipped()
        .iter()
        .map(|g| {
            let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(g))
                .expect("read graph");
            text.lines().filter(|l| l.starts_with("test \"")).count()
        })
        .sum();
    let (code, stdout, stderr) = run(&["test", "graphs/"]);
    assert_eq!(code, 0, "{stdout}{stderr}");
    assert_eq!(
        stdout.lines().last(),
        Some(format!("{tests} passed, 0 failed").as_str()),
        "{stdout}"
    );
    // The default path is graphs/.
    let (code, default_out, _) = run(&["test"]);
    assert_eq!(code, 0);
    assert_eq!(default_out, stdout);
}

#[test]
fn a_failing_expectation_shows_expected_and_actual() {
    let (code, stdout, stderr) = run(&["test", "tests/fixtures/failing.shade"]);
    assert_eq!(code, 1);
    assert_eq!(stdout, "0 passed, 1 failed\n");
    // luminance 0.8 * k 0.5 = 0.4, not 0.5.
    assert_eq!(
        stderr,
        "FAIL tests/fixtures/failing.shade:8:5 test \"half of the light\"\n     \
         expect half.x == 0.5 within 1e-5\n     \
         expected 0.5\n       \
         actual 0.4\n       \
         within 0.00001\n"
    );
}

#[test]
fn a_broken_file_fails_its_tests() {
    let (code, stdout, stderr) = run(&["test", "tests/bad/sem_test_unknown_given.shade"]);
    assert_eq!(code, 1);
    assert_eq!(stdout, "0 passed, 1 failed\n");
    assert!(stderr.contains("error[E0270]"), "{stderr}");
    let (code, _, stderr) = run(&["test", "tests/no/such/dir"]);
    assert_eq!(code, 1);
    assert_eq!(stderr, "error: `tests/no/such/dir` does not exist\n");
}

#[test]
fn nodes_lists_the_whole_registry() {
    let (code, stdout, _) = run(&["nodes"]);
    assert_eq!(code, 0);
    let listed: Vec<&str> = stdout
        .lines()
        .filter(|l| l.starts_with("  ") && !l.starts_with("   "))
        .filter_map(|l| l.split_whitespace().next())
        .collect();
    for d in shadetree::nodes::registry() {
        assert!(listed.contains(&d.name), "`{}` is not listed", d.name);
    }
    assert_eq!(listed.len(), shadetree::nodes::registry().len());
}

#[test]
fn nodes_ramp_shows_its_ports() {
    let (code, stdout, _) = run(&["nodes", "ramp"]);
    assert_eq!(code, 0);
    assert!(stdout.starts_with("ramp — "), "{stdout}");
    for port in [
        "t",
        "interpolation",
        "colorGain",
        "position",
        "color",
        "outColor",
        "outAlpha",
    ] {
        assert!(
            stdout
                .lines()
                .any(|l| l.trim_start().starts_with(&format!("{port} "))),
            "no port `{port}`:\n{stdout}"
        );
    }
    assert!(stdout.contains("usage: ramp(t: float, "), "{stdout}");
}

#[test]
fn nodes_with_a_typo_suggests() {
    let (code, stdout, stderr) = run(&["nodes", "rmap"]);
    assert_eq!(code, 1);
    assert_eq!(stdout, "");
    assert_eq!(
        stderr,
        "error: no node `rmap`; did you mean `ramp` or `remap`?\n"
    );
    let (code, _, stderr) = run(&["nodes", "bezeir"]);
    assert_eq!(code, 1);
    assert_eq!(stderr, "error: no node `bezeir`; did you mean `bezier`?\n");
}

#[test]
fn dot_output_is_a_digraph_with_edges() {
    for g in shipped() {
        let (code, stdout, stderr) = run(&["graph", &g, "--format", "dot"]);
        assert_eq!(code, 0, "{stderr}");
        assert!(stdout.starts_with("digraph "), "{g}:\n{stdout}");
        assert!(
            stdout
                .lines()
                .any(|l| l.trim_start().starts_with('n') && l.contains(" -> n")),
            "{g}: no edge line:\n{stdout}"
        );
        assert!(stdout.trim_end().ends_with('}'), "{g}");
    }
}

#[test]
fn graph_of_a_broken_file_fails_with_its_diagnostics() {
    let (code, stdout, stderr) = run(&["graph", "tests/bad/sem_cycle.shade"]);
    assert_eq!(code, 1);
    assert_eq!(stdout, "");
    assert!(
        stderr.starts_with("error[E0221]: cycle between bindings"),
        "{stderr}"
    );
}

#[test]
fn check_loads_presets_and_json_graphs_rather_than_parsing_them_as_shade() {
    for preset in [
        "presets/okeeffe/red-canna.toml",
        "presets/okeeffe/black-iris.toml",
        "presets/timelapse/constants.toml",
        "tests/fixtures/toon_preset.toml",
    ] {
        let (code, _, stderr) = run(&["check", preset]);
        assert_eq!(code, 0, "{preset}:\n{stderr}");
        assert_eq!(stderr, "checked 1 file: 0 errors, 0 warnings\n", "{preset}");
    }
    let (code, _, stderr) = run(&[
        "check",
        "tests/fixtures/preset_unknown_param.toml",
        "tests/fixtures/preset_unknown_key.toml",
        "graphs/toon.shade",
    ]);
    assert_eq!(code, 1);
    assert!(
        stderr.starts_with(
            "error[E0261]: shader `toon` has no parameter `treshold`\n  help: did you mean `threshold`?\n\
             error[E0310]: preset: unknown field `colour`, expected one of `graph`, `shader`, `params`\n --> tests/fixtures/preset_unknown_key.toml:2:1\n"
        ),
        "{stderr}"
    );
    assert!(
        stderr.ends_with("checked 3 files: 2 errors, 0 warnings\n"),
        "{stderr}"
    );
}
