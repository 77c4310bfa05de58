//! Every `tests/bad/syntax_*.shade` is loaded and parsed; its rendered diagnostics must equal
//! `tests/bad/syntax_*.stderr`. `SHADETREE_BLESS=1 cargo test --test parse_corpus` rewrites the
//! expectations.

use std::path::{Path, PathBuf};

use shadetree::lang::diag::{render, render_all};
use shadetree::lang::load::load;
use shadetree::lang::parse::parse;
use shadetree::lang::Sources;

/// Loads and parses `path`, rendering every diagnostic (a load failure is the only one).
fn diagnose(path: &Path) -> String {
    let mut sources = Sources::default();
    match load(&mut sources, path) {
        Err(d) => render(&d, &sources),
        Ok(id) => {
            let (_, diags) = parse(id, &sources.get(id).text);
            render_all(&diags, &sources)
        }
    }
}

fn bless() -> bool {
    std::env::var_os("SHADETREE_BLESS").is_some_and(|v| v == "1")
}

/// Compares `actual` with the file `expected` (or writes it when blessing).
fn check(expected: &Path, actual: &str) -> Result<(), String> {
    if bless() {
        std::fs::write(expected, actual).map_err(|e| format!("{}: {e}", expected.display()))?;
        return Ok(());
    }
    match std::fs::read_to_string(expected) {
        Err(_) => Err(format!(
            "{} is missing; run `SHADETREE_BLESS=1 cargo test --test parse_corpus` to write it, then review it",
            expected.display()
        )),
        Ok(want) if want == actual => Ok(()),
        Ok(want) => Err(format!(
            "{} differs (rerun with SHADETREE_BLESS=1 to accept):\n--- expected\n{want}\n--- actual\n{actual}",
            expected.display()
        )),
    }
}

/// Runs from the package root so paths in the snapshots stay relative (`tests/bad/x.shade`).
fn in_package_root() {
    std::env::set_current_dir(env!("CARGO_MANIFEST_DIR")).expect("package root");
}

#[test]
fn bad_syntax_corpus() {
    in_package_root();
    let mut files: Vec<PathBuf> = std::fs::read_dir("tests/bad")
        .expect("tests/bad")
        .filter_map(|e| e.ok().map(|e| Path::new("tests/bad").join(e.file_name())))
        .filter(|p| {
            p.extension().is_some_and(|x| x == "shade")
                && p.file_name()
                    .is_some_and(|n| n.to_string_lossy().starts_with("syntax_"))
        })
        .collect();
    files.sort();
    assert!(
        files.len() >= 15,
        "expected at least 15 syntax_*.shade files"
    );
    let mut failures = Vec::new();
    for f in &files {
        let out = diagnose(f);
        if out.is_empty() {
            failures.push(format!("{}: no diagnostic at all", f.display()));
        }
        if let Err(e) = check(&f.with_extension("stderr"), &out) {
            failures.push(e);
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn one_megabyte_line() {
    in_package_root();
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("syntax_long_line.shade");
    // A 1 MB argument list that is never closed properly: `f(1, 1, ..., 1 2)`.
    let mut line = String::from("    let x = f(");
    while line.len() < 1 << 20 {
        line += "1, ";
    }
    line += "1 2)";
    std::fs::write(&path, format!("shader s() {{\n{line}\n}}\n")).expect("write");
    let out = diagnose(&path).replace(
        &path.display().to_string(),
        "tests/bad/syntax_long_line.shade",
    );
    assert!(
        out.lines().all(|l| l.len() < 300),
        "long line not windowed:\n{out}"
    );
    check(Path::new("tests/bad/syntax_long_line.stderr"), &out).unwrap();
}
