//! The README's commands as a newcomer types them: every command of its `sh` blocks and its
//! command table names a real command with real flags (checked against that command's
//! `--help`), the cheap ones run as written on a copy of the repository (`cargo run
//! --release --` and `shadetree` both mean the binary under test), and the install and
//! toolchain lines agree with `Cargo.toml`.

use std::path::Path;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_shadetree");
const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// Commands that finish in seconds on a debug build: these run as written.
const CHEAP: [&str; 3] = [
    "import maya examples/maya/toon.ma",
    "swatch examples/maya/toon.shade",
    "gen flower",
];

fn readme() -> String {
    std::fs::read_to_string(Path::new(ROOT).join("README.md")).unwrap()
}

/// Each command line of the README's ```sh blocks, continuations joined, comments dropped.
fn sh_commands(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut in_sh = false;
    let mut line = String::new();
    for l in text.lines() {
        if l.starts_with("```") {
            in_sh = !in_sh && l == "```sh";
            continue;
        }
        if !in_sh || l.trim_start().starts_with('#') {
            continue;
        }
        let code = l.split(" # ").next().unwrap().trim_end();
        match code.strip_suffix('\\') {
            Some(head) => line += head,
            None => {
                line += code;
                out.push(line.split_whitespace().collect::<Vec<_>>().join(" "));
                line.clear();
            }
        }
    }
    out
}

/// The first column of the command table: `shadetree ...` synopses.
fn table_commands(text: &str) -> Vec<String> {
    text.lines()
        .filter_map(|l| l.strip_prefix("| `shadetree "))
        .map(|l| {
            format!(
                "shadetree {}",
                l.split('`').next().unwrap().replace("\\|", "|")
            )
        })
        .collect()
}

/// The words after the program of a shadetree command line (`cargo run --release --` or
/// `shadetree`), or `None` for another program.
fn shadetree_args(line: &str) -> Option<Vec<String>> {
    let rest = line
        .strip_prefix("cargo run --release -- ")
        .or_else(|| line.strip_prefix("shadetree "))?;
    // A synopsis's `charcoal|strokes|tam` names its first command.
    let word = |w: &str| match w.split_once('|') {
        Some((first, _)) if !w.starts_with('-') => first.to_string(),
        _ => w.to_string(),
    };
    Some(rest.split_whitespace().map(word).collect())
}

/// The `--help` of the (sub)command `args` starts with, and how many words name it.
fn help_of(args: &[String]) -> (String, usize) {
    let mut n = 1;
    let mut help = String::new();
    while n <= args.len() {
        let o = Command::new(BIN)
            .args(&args[..n])
            .arg("--help")
            .output()
            .unwrap();
        if !o.status.success() {
            break;
        }
        help = String::from_utf8_lossy(&o.stdout).into_owned();
        n += 1;
        if !help.contains("\nCommands:") {
            break;
        }
    }
    (help, n - 1)
}

#[test]
fn every_readme_command_names_a_real_command_and_real_flags() {
    let text = readme();
    let lines: Vec<String> = sh_commands(&text)
        .into_iter()
        .chain(table_commands(&text))
        .collect();
    assert!(lines.len() > 30, "{lines:?}");
    let mut checked = 0;
    for line in &lines {
        let Some(args) = shadetree_args(line) else {
            continue;
        };
        let (help, named) = help_of(&args);
        assert!(
            named > 0 && !help.contains("\nCommands:"),
            "`{line}`: not a command"
        );
        for flag in args.iter().filter(|a| a.starts_with("--")) {
            let flag = flag.split(['=', '|', '[', ']']).next().unwrap();
            assert!(
                help.contains(flag),
                "`{line}`: `{flag}` is not a flag of it"
            );
        }
        checked += 1;
    }
    assert!(checked > 25, "{checked}");
}

#[test]
fn the_readmes_toolchain_and_install_lines_match_the_package() {
    let text = readme();
    let cargo = std::fs::read_to_string(Path::new(ROOT).join("Cargo.toml")).unwrap();
    let msrv = cargo
        .lines()
        .find_map(|l| l.strip_prefix("rust-version = \""))
        .and_then(|v| v.strip_suffix('"'))
        .unwrap();
    assert!(
        text.contains(&format!("You need Rust {msrv} or newer")),
        "README and Cargo.toml disagree on {msrv}"
    );
    assert!(text.contains("`cargo install --path .`"));
    let cmds = sh_commands(&text);
    assert!(cmds.iter().any(|c| c == "cargo test"), "{cmds:?}");
}

/// Copies the folders the README's commands read into `to`.
fn copy_repo(to: &Path) {
    let mut stack = vec![("examples".to_string()), "graphs".into(), "presets".into()];
    std::fs::copy(
        Path::new(ROOT).join("shadetree.toml"),
        to.join("shadetree.toml"),
    )
    .unwrap();
    while let Some(rel) = stack.pop() {
        std::fs::create_dir_all(to.join(&rel)).unwrap();
        for e in std::fs::read_dir(Path::new(ROOT).join(&rel))
            .unwrap()
            .flatten()
        {
            let name = format!("{rel}/{}", e.file_name().to_string_lossy());
            if e.file_type().unwrap().is_dir() {
                stack.push(name);
            } else {
                std::fs::copy(e.path(), to.join(&name)).unwrap();
            }
        }
    }
}

#[test]
fn the_cheap_readme_commands_run_as_written_on_a_copy() {
    let dir = tempfile::tempdir().unwrap();
    copy_repo(dir.path());
    let mut ran = Vec::new();
    for line in sh_commands(&readme()) {
        let Some(args) = shadetree_args(&line) else {
            continue;
        };
        if !CHEAP.iter().any(|c| args.join(" ").starts_with(c)) {
            continue;
        }
        let o = Command::new(BIN)
            .args(&args)
            .current_dir(dir.path())
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "`{line}`: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let out = &args[args.iter().position(|a| a == "-o").unwrap() + 1];
        assert!(dir.path().join(out).is_file(), "`{line}` wrote no {out}");
        ran.push(line);
    }
    assert_eq!(ran.len(), 3, "{ran:?}");
}

#[test]
fn no_locked_dependency_needs_a_newer_rust_than_the_package_says() {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let o = Command::new(cargo)
        .args(["metadata", "--offline", "--locked", "--format-version", "1"])
        .current_dir(ROOT)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let meta: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let version = |v: &str| -> Vec<u32> { v.split('.').map(|p| p.parse().unwrap_or(0)).collect() };
    let packages = meta["packages"].as_array().unwrap();
    let ours = packages.iter().find(|p| p["name"] == "shadetree").unwrap();
    let msrv = version(ours["rust_version"].as_str().unwrap());
    let newer: Vec<String> = packages
        .iter()
        .filter_map(|p| Some((p["name"].as_str()?, p["rust_version"].as_str()?)))
        .filter(|(_, v)| version(v) > msrv)
        .map(|(n, v)| format!("{n} needs {v}"))
        .collect();
    assert!(newer.is_empty(), "rust-version {msrv:?}, but {newer:?}");
}
