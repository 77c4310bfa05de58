//! The broken-file corpus: `shadetree check tests/bad/NAME.shade` (the real binary, run from the
//! package root) must print exactly `tests/bad/NAME.stderr`, whose first line is `exit: CODE`
//! and the rest the expected stderr. `SHADETREE_BLESS=1 cargo test --test it check_corpus` rewrites
//! the snapshots; review them before committing.
//!
//! Besides the exact text, every snapshot must have the properties of a good diagnostic, so a
//! bad one cannot be blessed silently: exit 1 with errors (0 with only warnings), no panic, and
//! each diagnostic names FILE:LINE:COL, quotes the line with a caret and gives a hint.

use std::path::{Path, PathBuf};
use std::process::Command;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

use crate::support::golden;
use golden::bless;

/// `shadetree check FILE` from the package root: the exit code and stderr.
fn check(file: &Path) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_shadetree"))
        .arg("check")
        .arg(file)
        .current_dir(ROOT)
        .output()
        .expect("run shadetree");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// What a snapshot holds.
fn snapshot(code: i32, stderr: &str) -> String {
    format!("exit: {code}\n{stderr}")
}

/// The properties every case must have, whatever its snapshot says.
fn properties(name: &str, code: i32, stderr: &str) -> Vec<String> {
    let mut bad = Vec::new();
    if stderr.contains("panicked") {
        bad.push(format!("{name}: panicked"));
    }
    let blocks: Vec<&str> = split_diagnostics(stderr);
    if blocks.is_empty() {
        bad.push(format!("{name}: no diagnostic at all"));
    }
    let errors = blocks.iter().filter(|b| b.starts_with("error[")).count();
    let want = i32::from(errors > 0);
    if code != want {
        bad.push(format!(
            "{name}: exit code {code}, expected {want} ({errors} errors)"
        ));
    }
    for b in &blocks {
        let head = b.lines().next().unwrap_or_default();
        let located = b.lines().any(|l| {
            l.strip_prefix(" --> ")
                .and_then(|loc| {
                    loc.rsplitn(3, ':')
                        .collect::<Vec<_>>()
                        .get(..2)
                        .map(<[_]>::to_vec)
                })
                .is_some_and(|lc| lc.iter().all(|n| n.parse::<u32>().is_ok_and(|n| n > 0)))
        });
        if !located {
            bad.push(format!("{name}: `{head}` names no FILE:LINE:COL"));
        }
        let quoted = b.lines().any(|l| {
            let (num, _) = l.trim_start().split_once(" |").unwrap_or_default();
            !num.is_empty() && num.bytes().all(|c| c.is_ascii_digit())
        });
        let caret = b
            .lines()
            .any(|l| l.trim_start().starts_with(':') && l.contains('^'));
        if !quoted || !caret {
            bad.push(format!("{name}: `{head}` quotes no line with a caret"));
        }
        if !b.contains("\n  help: ") {
            bad.push(format!("{name}: `{head}` gives no hint"));
        }
    }
    if !stderr
        .lines()
        .last()
        .is_some_and(|l| l.starts_with("checked 1 file: "))
    {
        bad.push(format!("{name}: no `checked 1 file: ...` summary"));
    }
    bad
}

/// Diagnostics of one run: blocks starting with `error[` or `warning[`.
fn split_diagnostics(stderr: &str) -> Vec<&str> {
    let starts: Vec<usize> = stderr
        .match_indices('\n')
        .map(|(i, _)| i + 1)
        .chain(std::iter::once(0))
        .filter(|&i| stderr[i..].starts_with("error[") || stderr[i..].starts_with("warning["))
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .collect();
    starts
        .iter()
        .enumerate()
        .map(|(k, &s)| &stderr[s..starts.get(k + 1).copied().unwrap_or(stderr.len())])
        .collect()
}

/// Compares with (or, when blessing, writes) the snapshot of `name`.
fn compare(name: &str, actual: &str) -> Result<(), String> {
    let path = Path::new(ROOT)
        .join("tests/bad")
        .join(format!("{name}.stderr"));
    if bless() {
        std::fs::write(&path, actual).map_err(|e| format!("{}: {e}", path.display()))?;
        return Ok(());
    }
    match std::fs::read_to_string(&path) {
        Err(_) => Err(format!(
            "tests/bad/{name}.stderr is missing: run `SHADETREE_BLESS=1 cargo test --test it check_corpus` to write it, then review it"
        )),
        Ok(want) if want == actual => Ok(()),
        Ok(want) => Err(format!(
            "tests/bad/{name}.stderr differs (rerun with SHADETREE_BLESS=1 to accept):\n--- expected\n{want}\n--- actual\n{actual}"
        )),
    }
}

fn corpus() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(Path::new(ROOT).join("tests/bad"))
        .expect("tests/bad")
        .filter_map(|e| e.ok().map(|e| Path::new("tests/bad").join(e.file_name())))
        .filter(|p| p.extension().is_some_and(|x| x == "shade"))
        .collect();
    files.sort();
    files
}

#[test]
fn broken_files() {
    let files = corpus();
    let count = |prefix: &str| {
        files
            .iter()
            .filter(|f| {
                f.file_name()
                    .is_some_and(|n| n.to_string_lossy().starts_with(prefix))
            })
            .count()
    };
    assert!(
        count("syntax_") >= 15,
        "expected at least 15 syntax_*.shade"
    );
    assert!(count("sem_") >= 20, "expected at least 20 sem_*.shade");
    let mut failures = Vec::new();
    for f in &files {
        let name = f.file_stem().unwrap().to_string_lossy().into_owned();
        let (code, stderr) = check(f);
        failures.extend(properties(&name, code, &stderr));
        if let Err(e) = compare(&name, &snapshot(code, &stderr)) {
            failures.push(e);
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

/// Every snapshot belongs to a case (a renamed case must not leave a stale snapshot behind).
#[test]
fn no_orphan_snapshots() {
    let cases: Vec<PathBuf> = corpus();
    let orphans: Vec<String> = std::fs::read_dir(Path::new(ROOT).join("tests/bad"))
        .expect("tests/bad")
        .filter_map(|e| e.ok().map(|e| Path::new("tests/bad").join(e.file_name())))
        .filter(|p| p.extension().is_some_and(|x| x == "stderr"))
        .filter(|p| {
            let generated = p.file_stem().is_some_and(|s| s == "syntax_long_line");
            !generated && !cases.contains(&p.with_extension("shade"))
        })
        .map(|p| p.display().to_string())
        .collect();
    assert!(orphans.is_empty(), "snapshots without a case: {orphans:?}");
}

/// A 1 MB line (generated here, not stored): diagnosed, and quoted through a window.
#[test]
fn one_megabyte_line() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("syntax_long_line.shade");
    // A 1 MB argument list that is never closed properly: `f(1, 1, ..., 1 2)`.
    let mut line = String::from("    let x = f(");
    while line.len() < 1 << 20 {
        line += "1, ";
    }
    line += "1 2)";
    std::fs::write(&path, format!("shader s() {{\n{line}\n}}\n")).expect("write");
    let (code, stderr) = check(&path);
    let stderr = stderr.replace(
        &path.display().to_string(),
        "tests/bad/syntax_long_line.shade",
    );
    assert!(
        stderr.lines().all(|l| l.len() < 300),
        "long line not windowed:\n{stderr}"
    );
    let bad = properties("syntax_long_line", code, &stderr);
    assert!(bad.is_empty(), "{}", bad.join("\n"));
    compare("syntax_long_line", &snapshot(code, &stderr)).unwrap();
}

/// An unused binding is a warning: reported, but `check` succeeds.
#[test]
fn warnings_do_not_fail() {
    let (code, stderr) = check(Path::new("tests/bad/sem_unused_binding.shade"));
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stderr.contains("warning[W0001]: `spare` is never used"),
        "{stderr}"
    );
    assert!(
        !stderr.contains("`_kept` is never used"),
        "an `_` name stays quiet:\n{stderr}"
    );
    assert!(
        stderr.ends_with("checked 1 file: 0 errors, 1 warning\n"),
        "{stderr}"
    );
}
