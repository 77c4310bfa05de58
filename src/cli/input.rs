//! Reading the graph a command works on: a `.shade` file, a preset `.toml` or a graph `.json`.

use super::GraphArgs;
use crate::graph::{self, preset::Preset, CompileOptions, Graph, Library};
use crate::lang::{diag, Diagnostics};
use crate::nodes::BuildEnv;
use crate::types::parse_literal;
use std::path::{Path, PathBuf};

/// A graph ready to compile, with the sources its diagnostics point into.
pub struct Loaded {
    pub graph: Graph,
    pub options: CompileOptions,
    pub lib: Library,
    /// Folders of the files read (the preset's and its graph's): textures may come from these.
    pub roots: Vec<PathBuf>,
}

/// Prints diagnostics to stderr; returns whether any was an error.
pub fn report(diags: &Diagnostics, lib: &Library) -> bool {
    if !diags.is_empty() {
        eprint!("{}", diag::render_all(diags, &lib.sources));
    }
    diags.has_errors()
}

/// Prints a plain error (no source location) to stderr.
pub fn fail(message: impl std::fmt::Display) -> u8 {
    eprintln!("error: {message}");
    1
}

/// Loads the graph of `path` with the command's overrides. Errors are printed; `Err` carries
/// the exit code.
pub fn load(path: &Path, args: &GraphArgs) -> Result<Loaded, u8> {
    let mut loaded = load_any(path, args.shader.as_deref())?;
    // The folders of every file read (a preset's and its graph's), as the README promises.
    let roots = loaded.roots.iter().chain(&args.allow_path).cloned();
    loaded.options.env = BuildEnv::allowing(roots.collect::<Vec<_>>());
    for s in &args.set {
        let Some((name, value)) = s.split_once('=') else {
            return Err(fail(format!("--set `{s}`: write NAME=VALUE")));
        };
        let ty = loaded
            .graph
            .param(name.trim())
            .map(|i| loaded.graph.params[i].ty);
        let v = parse_literal(value, ty).map_err(|e| fail(format!("--set {name}: {e}")))?;
        loaded.options.params.push((name.trim().to_string(), v));
    }
    Ok(loaded)
}

/// The folder a file is in (`.` for a bare file name).
fn folder(path: &Path) -> PathBuf {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

fn load_any(path: &Path, shader: Option<&str>) -> Result<Loaded, u8> {
    match path.extension().and_then(|e| e.to_str()) {
        Some("toml") => {
            let preset = Preset::load(path).map_err(fail)?;
            let mut loaded = load_any(&preset.graph, shader.or(preset.shader.as_deref()))?;
            let g = &loaded.graph;
            let values = preset
                .values(|n| g.param(n).map(|i| g.params[i].ty))
                .map_err(|e| fail(format!("`{}`: {e}", path.display())))?;
            loaded.options.params.splice(0..0, values);
            loaded.roots.push(folder(path));
            Ok(loaded)
        }
        Some("json") => {
            let text = crate::io::policy::current()
                .read_text(path, "a JSON graph")
                .map_err(fail)?;
            let graph = graph::json::from_json(&text)
                .map_err(|e| fail(format!("`{}`: {e}", path.display())))?;
            Ok(Loaded {
                graph,
                options: CompileOptions::default(),
                lib: Library::default(),
                roots: vec![folder(path)],
            })
        }
        _ => {
            let mut lib = Library::default();
            let (file, mut diags) = lib.load(path);
            let Some(file) = file else {
                report(&diags, &lib);
                return Err(1);
            };
            diags.extend(lib.validate(file));
            let name = match shader {
                Some(s) => s.to_string(),
                None => match lib.shaders(file).next() {
                    Some(s) => s.name.name.clone(),
                    None => {
                        report(&diags, &lib);
                        return Err(fail(format!("`{}` defines no shader", path.display())));
                    }
                },
            };
            let (graph, build_diags) = graph::build_shader(&lib, file, &name);
            diags.extend(build_diags);
            if report(&diags, &lib) {
                return Err(1);
            }
            Ok(Loaded {
                graph,
                options: CompileOptions::default(),
                lib,
                roots: vec![folder(path)],
            })
        }
    }
}
