//! `shadetree fmt`: over every `.shade` file of the repository (the shipped graphs and
//! examples, the broken-file corpus, the fuzz corpus) it is idempotent and compile-preserving
//! (every shader's `graph --format json` and every file's `test` output are the same before
//! and after); files with syntax errors are left byte for byte; `--check` lists what is not
//! formatted and exits 1.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn shadetree(cwd: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_shadetree"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("run shadetree")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// Copies the folder `from` to `to` (regular files only).
fn copy_tree(from: &Path, to: &Path) {
    let mut stack = vec![(from.to_path_buf(), to.to_path_buf())];
    while let Some((src, dst)) = stack.pop() {
        std::fs::create_dir_all(&dst).unwrap();
        for e in std::fs::read_dir(&src).unwrap().flatten() {
            let kind = e.file_type().unwrap();
            let target = dst.join(e.file_name());
            if kind.is_dir() {
                stack.push((e.path(), target));
            } else if kind.is_file() {
                std::fs::copy(e.path(), target).unwrap();
            }
        }
    }
}

/// The `.shade` files under `dir`, relative to it, sorted.
fn shade_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "shade") {
                out.push(p.strip_prefix(dir).unwrap().to_path_buf());
            }
        }
    }
    out.sort();
    out
}

/// What each file compiles to: every shader's graph as JSON (or its exit code and nothing),
/// and the file's test report.
fn compiled(dir: &Path, files: &[PathBuf]) -> Vec<(String, String)> {
    let mut out = Vec::new();
    for f in files {
        let name = f.to_str().unwrap();
        let bytes = std::fs::read(dir.join(f)).unwrap();
        let shaders: Vec<String> = text(&bytes)
            .lines()
            .filter_map(|l| l.strip_prefix("shader "))
            .filter_map(|l| l.split(|c: char| !(c.is_alphanumeric() || c == '_')).next())
            .map(str::to_string)
            .collect();
        for s in shaders {
            let o = shadetree(dir, &["graph", "--format", "json", "--shader", &s, name]);
            out.push((
                format!("{name} shader {s}"),
                format!("{:?} {}", o.status.code(), text(&o.stdout)),
            ));
        }
        let o = shadetree(dir, &["test", name]);
        out.push((
            format!("{name} tests"),
            format!("{:?} {}", o.status.code(), text(&o.stdout)),
        ));
    }
    out
}

#[test]
fn every_shade_file_of_the_repository_formats_idempotently_and_compiles_alike() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    for sub in ["graphs", "examples", "tests/bad", "fuzz/corpus/shade"] {
        copy_tree(&Path::new(ROOT).join(sub), &dir.join(sub));
    }
    std::fs::copy(
        Path::new(ROOT).join("shadetree.toml"),
        dir.join("shadetree.toml"),
    )
    .unwrap();
    let files = shade_files(dir);
    assert!(files.len() > 100, "{} files", files.len());
    let read_all = || -> Vec<Vec<u8>> {
        files
            .iter()
            .map(|f| std::fs::read(dir.join(f)).unwrap())
            .collect()
    };
    let before_bytes = read_all();
    let before = compiled(dir, &files);

    let first = shadetree(dir, &["fmt", "."]);
    let stderr = text(&first.stderr);
    assert!(
        !stderr.contains("panicked") && !stderr.contains("safely"),
        "{stderr}"
    );
    let after_bytes = read_all();
    let after = compiled(dir, &files);
    let differs: Vec<&str> = before
        .iter()
        .zip(&after)
        .filter(|(b, a)| b != a)
        .map(|(b, _)| b.0.as_str())
        .collect();
    assert!(
        differs.is_empty(),
        "compiled differently after fmt: {differs:?}"
    );
    let compiling = before
        .iter()
        .filter(|(_, v)| v.starts_with("Some(0)"))
        .count();
    assert!(
        compiling > 60,
        "only {compiling} shaders and test files compiled"
    );

    // Refused files (syntax errors, not UTF-8) are left as they were.
    let mut refused = 0;
    for (k, f) in files.iter().enumerate() {
        let mentioned = stderr.contains(&format!("`./{}`", f.display()));
        if mentioned {
            refused += 1;
            assert_eq!(
                before_bytes[k],
                after_bytes[k],
                "{} was changed",
                f.display()
            );
        }
    }
    assert!(refused > 20, "{refused} files refused:\n{stderr}");
    let changed = before_bytes
        .iter()
        .zip(&after_bytes)
        .filter(|(b, a)| b != a)
        .count();
    // The fuzz corpus keeps copies of the graphs as they were; the importer's examples keep
    // its own layout.
    assert!(changed >= 10, "{changed} files changed");

    // Idempotent: the formatted files are formatted.
    let check = shadetree(dir, &["fmt", "--check", "."]);
    assert_eq!(text(&check.stdout), "", "{}", text(&check.stderr));
    assert_eq!(read_all(), after_bytes);
}

const UNFORMATTED: &str = "shader s(float a=1){\nlet x=a*2\nout float f=x // why\n}\n";
const FORMATTED: &str =
    "shader s(float a = 1) {\n    let x = a * 2\n    out float f = x // why\n}\n";

#[test]
fn check_lists_the_unformatted_files_and_exits_1_then_fmt_rewrites_them() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    std::fs::write(dir.join("a.shade"), FORMATTED).unwrap();
    std::fs::write(dir.join("b.shade"), UNFORMATTED).unwrap();
    let o = shadetree(dir, &["fmt", "--check", "a.shade", "b.shade"]);
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(text(&o.stdout), "b.shade\n");
    assert_eq!(
        text(&o.stderr),
        "2 files: 1 not formatted, 1 already formatted\n"
    );
    assert_eq!(
        std::fs::read_to_string(dir.join("b.shade")).unwrap(),
        UNFORMATTED
    );

    let o = shadetree(dir, &["fmt", "."]);
    assert_eq!(o.status.code(), Some(0));
    assert_eq!(text(&o.stdout), "formatted ./b.shade\n");
    assert_eq!(
        std::fs::read_to_string(dir.join("b.shade")).unwrap(),
        FORMATTED
    );
    let o = shadetree(dir, &["fmt", "--check", "."]);
    assert_eq!((o.status.code(), text(&o.stdout)), (Some(0), String::new()));
}

#[test]
fn a_file_with_a_syntax_error_is_reported_and_left_alone() {
    let tmp = tempfile::tempdir().unwrap();
    let broken = "shader s() {\n    let x = ramp(lit,\n    out float f=x\n}\n";
    std::fs::write(tmp.path().join("bad.shade"), broken).unwrap();
    let o = shadetree(tmp.path(), &["fmt", "bad.shade"]);
    assert_eq!(o.status.code(), Some(1));
    let err = text(&o.stderr);
    assert!(
        err.contains("error[E0011]: expected an expression"),
        "{err}"
    );
    assert!(err.contains("bad.shade:2:22"), "{err}");
    assert!(
        err.contains("error: `bad.shade` has syntax errors; it is not formatted"),
        "{err}"
    );
    assert_eq!(
        std::fs::read_to_string(tmp.path().join("bad.shade")).unwrap(),
        broken
    );
}

#[test]
fn a_dash_formats_stdin_to_stdout() {
    use std::io::Write;
    let mut child = Command::new(env!("CARGO_BIN_EXE_shadetree"))
        .args(["fmt", "-"])
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(UNFORMATTED.as_bytes())
        .unwrap();
    let o = child.wait_with_output().unwrap();
    assert_eq!(
        (o.status.code(), text(&o.stdout)),
        (Some(0), FORMATTED.to_string())
    );
}
