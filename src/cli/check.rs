//! `shadetree check PATH...`: a `.shade` file with every shader and test in it; a preset
//! `.toml` or a graph `.json` by loading and compiling the graph it gives; a folder by every
//! `.shade` file below it.

use super::flags::env_for;
use super::input::{fail_load, report, shade_files};
use crate::graph::Library;
use crate::graph::{check_graph_file, check_path};
use std::path::{Path, PathBuf};

pub fn run(paths: &[PathBuf], allow_path: &[PathBuf]) -> u8 {
    let files = match shade_files(paths) {
        Ok(f) => f,
        Err(e) => {
            super::colour::eprint_error(&e);
            return 1;
        }
    };
    let (mut errors, mut warnings) = (0, 0);
    for path in &files {
        let (e, w) = match path.extension().and_then(|e| e.to_str()) {
            Some("toml" | "json") => check_graph(path, allow_path),
            _ => check_shade(path),
        };
        errors += e;
        warnings += w;
    }
    eprintln!(
        "checked {} file{}: {errors} error{}, {warnings} warning{}",
        files.len(),
        if files.len() == 1 { "" } else { "s" },
        if errors == 1 { "" } else { "s" },
        if warnings == 1 { "" } else { "s" },
    );
    u8::from(errors > 0)
}

/// Errors and warnings of a `.shade` file.
fn check_shade(path: &Path) -> (usize, usize) {
    let (lib, _, diags) = check_path(Library::default(), path);
    report(&diags, &lib.sources);
    let errors = diags.iter().filter(|d| d.is_error()).count();
    (errors, diags.0.len() - errors)
}

/// A preset or JSON graph: its chain, its graph and its overrides, compiled as a render would.
/// A load stops at its first error, so that counts as one.
fn check_graph(path: &Path, allow_path: &[PathBuf]) -> (usize, usize) {
    let env = env_for(None, allow_path, path);
    match check_graph_file(path, &env) {
        Ok(warnings) => {
            super::colour::eprint_diagnostics(&warnings);
            (0, usize::from(!warnings.is_empty()))
        }
        Err(e) => {
            fail_load(&e);
            (1, 0)
        }
    }
}
