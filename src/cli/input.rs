//! Reading the graph a command works on (a `.shade` file, a preset `.toml` or a graph `.json`)
//! through [`graph::load`], and printing what went wrong.

use super::colour::eprint_diagnostics;
use super::exit::{bad_input, CliError};
use super::GraphArgs;
use crate::graph::{self, folder_of, LoadError, Loaded, Sets};
use crate::lang::{render_all, Diagnostics};
use crate::nodes::BuildEnv;
use std::path::{Path, PathBuf};

/// Prints diagnostics to stderr; returns whether any was an error.
pub fn report(diags: &Diagnostics, sources: &crate::lang::Sources) -> bool {
    eprint_diagnostics(&render_all(diags, sources));
    diags.has_errors()
}

/// Prints a plain error (no source location) to stderr.
pub fn fail(message: impl std::fmt::Display) -> u8 {
    super::colour::eprint_error(&message.to_string());
    1
}

/// Prints a load error as the commands always have; returns the exit code (1).
pub fn fail_load(e: &LoadError) -> u8 {
    load_error(e).exit()
}

/// A load error as a command's error: diagnostics with source lines are printed here, as they
/// were found ([`CliError::Diagnosed`]); a one-line message is left for [`CliError::exit`].
pub(crate) fn load_error(e: &LoadError) -> CliError {
    match e {
        LoadError::Diagnostics(text) => {
            eprint_diagnostics(text);
            CliError::Diagnosed
        }
        LoadError::NoShader { path, diagnostics } => {
            eprint_diagnostics(diagnostics);
            bad_input(format!("`{}` defines no shader", path.display()))
        }
        LoadError::Set { name, message, .. } => bad_input(format!("--set {name}: {message}")),
        LoadError::Read(message) => bad_input(message),
    }
}

/// Loads the graph of `path` with the command's overrides. Diagnostics and warnings are
/// printed here; a one-line error is left to the caller's [`CliError::exit`]. Textures may
/// come from the file's folder and every `--allow-path`.
pub fn load(path: &Path, args: &GraphArgs) -> Result<Loaded, CliError> {
    let sets = args.sets.pairs();
    let env = BuildEnv::allowing(
        std::iter::once(folder_of(path)).chain(args.paths.allow_path.iter().cloned()),
    );
    let values = sets.as_deref().unwrap_or_default();
    let loaded = graph::load(
        path,
        args.shader.as_deref(),
        Sets { values, base: None },
        &env,
    )
    .map_err(|e| load_error(&e))?;
    eprint_diagnostics(&loaded.warnings);
    // The graph's own errors first, as they were always reported before a malformed `--set`.
    sets.map_err(|e| bad_input(e.message()))?;
    Ok(loaded)
}

/// The files of `paths` in order, each folder replaced by the `.shade` files below it (sorted,
/// so the order is stable). Walked with a stack, and a folder reached through a symlink is
/// not entered, so neither a deep tree nor a link loop drives the walk.
pub fn shade_files(paths: &[PathBuf]) -> Result<Vec<PathBuf>, String> {
    let mut out = Vec::new();
    for p in paths {
        if !p.is_dir() {
            if !p.exists() {
                return Err(format!("`{}` does not exist", p.display()));
            }
            out.push(p.clone());
            continue;
        }
        let mut found = Vec::new();
        let mut folders = vec![p.clone()];
        while let Some(dir) = folders.pop() {
            let entries = std::fs::read_dir(&dir)
                .map_err(|e| format!("cannot read `{}`: {e}", dir.display()))?;
            for e in entries.flatten() {
                let Ok(kind) = e.file_type() else { continue };
                let path = e.path();
                if kind.is_dir() {
                    folders.push(path);
                } else if kind.is_file() && path.extension().is_some_and(|x| x == "shade") {
                    found.push(path);
                }
            }
        }
        found.sort();
        out.extend(found);
    }
    Ok(out)
}
