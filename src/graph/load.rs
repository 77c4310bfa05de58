//! The one front door to a graph: every command, the renderer and the benches load through
//! here. A path is a `.shade` file (its first shader, or the one named), a preset `.toml`
//! (which names a graph, possibly another preset) or a graph `.json`; parameter overrides
//! are typed by the graph's parameters; textures may come from the graph's own folder and
//! those the caller allows. Errors come back already rendered, so callers need not know
//! the language's diagnostics.

use super::preset::Preset;
use super::{build_shader, compile, json, CompileOptions, Graph, Input, Library};
use crate::eval::Program;
use crate::lang::render_all;
use crate::lang::{Diagnostic, Diagnostics, FileId};
use crate::nodes::BuildEnv;
use crate::types::{parse_literal, Value};
use std::path::{Path, PathBuf};

/// The folder a file is in (`.` for a bare file name).
pub fn folder_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// Why a graph could not be loaded or compiled. Diagnostics are rendered against the files
/// they point into (one after another, a blank line between).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum LoadError {
    #[error("{0}")]
    Diagnostics(String),
    /// The file has no shader to build; its own diagnostics (maybe none) come first.
    #[error("{diagnostics}`{}` defines no shader", path.display())]
    NoShader { path: PathBuf, diagnostics: String },
    /// A parameter override that is not a value of the parameter's type.
    #[error("parameter `{name}` = `{value}`: {message}")]
    Set {
        name: String,
        value: String,
        message: String,
    },
    /// A preset or JSON graph that cannot be read at all.
    #[error("{0}")]
    Read(String),
}

/// Parameter overrides (`--set NAME=VALUE`, a recipe's `[...params]`).
#[derive(Clone, Copy, Debug, Default)]
pub struct Sets<'a> {
    pub values: &'a [(String, String)],
    /// The folder relative texture files among the values resolve against (as written when
    /// `None`).
    pub base: Option<&'a Path>,
}

/// A graph ready to compile, with the sources its diagnostics point into.
pub struct Loaded {
    pub graph: Graph,
    pub options: CompileOptions,
    pub lib: Library,
    /// Warnings met on the way, rendered (empty when none).
    pub warnings: String,
    /// Every preset and graph file read: their folders are where textures may come from.
    pub files: Vec<PathBuf>,
}

impl Loaded {
    /// Every file the graph depends on: its sources and imports, the presets that led to it
    /// and the textures its constants, defaults and overrides name (what a live preview
    /// watches and a gallery's cache hashes).
    pub fn dependencies(&self) -> Vec<PathBuf> {
        let mut files: Vec<PathBuf> = self.lib.sources.iter().map(|f| f.path.clone()).collect();
        files.extend(self.files.iter().cloned());
        let g = &self.graph;
        let consts = g
            .dag
            .node_weights()
            .flat_map(|n| &n.inputs)
            .filter_map(|i| match i {
                Input::Const(v) => Some(v),
                Input::Connected => None,
            });
        let values = consts
            .chain(g.params.iter().map(|p| &p.default))
            .chain(self.options.params.iter().map(|(_, v)| v));
        files.extend(values.filter_map(|v| match v {
            Value::Texture(p) => Some(PathBuf::from(p)),
            _ => None,
        }));
        files.retain(|f| !f.starts_with("<built-in>"));
        files.sort();
        files.dedup();
        files
    }

    /// Compiles the graph with its overrides and environment.
    pub fn program(&self) -> Result<Program, LoadError> {
        compile(&self.graph, &self.options)
            .map_err(|d| LoadError::Diagnostics(render_all(&d, &self.lib.sources)))
    }
}

/// Loads `path` (a `.shade`, preset `.toml` or graph `.json`), picks `shader` (default: the
/// first), applies `sets` and allows textures under `env`'s folders plus the file's own
/// (an unrestricted `env` stays unrestricted).
pub fn load(
    path: &Path,
    shader: Option<&str>,
    sets: Sets,
    env: &BuildEnv,
) -> Result<Loaded, LoadError> {
    let mut loaded = load_any(Library::default(), path, shader)?;
    finish(&mut loaded, sets, env)?;
    Ok(loaded)
}

/// Like [`load`] for a `.shade` text that is not on disk (the built-in default graph),
/// reported under `path`.
pub fn load_text(path: &Path, text: &str, sets: Sets, env: &BuildEnv) -> Result<Loaded, LoadError> {
    let mut lib = Library::default();
    lib.sources.add(path.to_path_buf(), text.to_string());
    let mut loaded = load_shade(lib, path, None)?;
    loaded.files.clear();
    finish(&mut loaded, sets, env)?;
    Ok(loaded)
}

/// Reads `path` and its imports and checks the file-level rules: the library, the file's id
/// (if it could be read) and every diagnostic so far. For commands that work on a whole
/// file (`check`, `test`) rather than one graph.
pub fn open(path: &Path) -> (Library, Option<FileId>, Diagnostics) {
    let mut lib = Library::default();
    let (file, mut diags) = lib.load(path);
    if let Some(f) = file {
        diags.extend(lib.validate(f));
    }
    (lib, file, diags)
}

/// The graph of `shader` (default: the first) in `file`, with the diagnostics of building it.
pub fn load_shader(
    lib: &Library,
    file: FileId,
    shader: Option<&str>,
) -> Option<(Graph, Diagnostics)> {
    let name = match shader {
        Some(s) => s.to_string(),
        None => lib.shaders(file).next()?.name.name.clone(),
    };
    Some(build_shader(lib, file, &name))
}

/// The environment and the overrides.
fn finish(loaded: &mut Loaded, sets: Sets, env: &BuildEnv) -> Result<(), LoadError> {
    let mut env = env.clone();
    if !env.roots.is_empty() {
        for p in &loaded.files {
            let dir = folder_of(p);
            env.roots.push(std::fs::canonicalize(&dir).unwrap_or(dir));
        }
    }
    loaded.options.env = env;
    apply_sets(loaded, sets)
}

/// Applies `sets` after the overrides `loaded` has (a later value of a name wins): for
/// values of another origin, whose texture files resolve against another folder.
pub fn apply_sets(loaded: &mut Loaded, sets: Sets) -> Result<(), LoadError> {
    for (name, text) in sets.values {
        let value = set_value(&loaded.graph, name, text, sets.base)?;
        loaded.options.params.push((name.trim().to_string(), value));
    }
    Ok(())
}

/// One override, typed by the graph's parameter of that name (if any).
fn set_value(g: &Graph, name: &str, text: &str, base: Option<&Path>) -> Result<Value, LoadError> {
    let fail = |message: String| LoadError::Set {
        name: name.to_string(),
        value: text.to_string(),
        message,
    };
    let ty = g.param(name.trim()).map(|i| g.params[i].ty);
    let value = parse_literal(text, ty).map_err(fail)?;
    if value
        .components()
        .is_some_and(|c| c.iter().any(|x| !x.is_finite()))
    {
        return Err(fail(format!(
            "`{}` is not a finite number (parameters take no nan or inf)",
            text.trim()
        )));
    }
    Ok(match (value, base) {
        (Value::Texture(f), Some(base)) if Path::new(&f).is_relative() => {
            let joined = base.join(&f);
            let full = std::path::absolute(&joined).unwrap_or(joined);
            Value::Texture(full.to_string_lossy().into_owned())
        }
        (v, _) => v,
    })
}

/// `lib` may already hold the texts of presets that led here (so their errors can quote them).
fn load_any(mut lib: Library, path: &Path, shader: Option<&str>) -> Result<Loaded, LoadError> {
    match path.extension().and_then(|e| e.to_str()) {
        Some("toml") => load_presets(lib, path, shader),
        Some("json") => {
            let text = crate::io::current()
                .read_text(path, "a JSON graph")
                .map_err(|e| LoadError::Read(format!("cannot read `{}`: {e}", path.display())))?;
            let graph = json::read(&mut lib.sources, path, text)
                .map_err(|d| LoadError::Diagnostics(render_all(&d, &lib.sources)))?;
            Ok(Loaded {
                graph,
                options: CompileOptions::default(),
                lib,
                warnings: String::new(),
                files: vec![path.to_path_buf()],
            })
        }
        _ => load_shade(lib, path, shader),
    }
}

/// A preset, and the presets it names in turn, followed in a loop (a chain cannot overflow
/// the stack, and a chain that comes back is an error naming it). Values of an inner preset
/// come after (so override) those of the preset that names it.
fn load_presets(mut lib: Library, path: &Path, shader: Option<&str>) -> Result<Loaded, LoadError> {
    let mut presets: Vec<Preset> = Vec::new();
    let mut chain: Vec<PathBuf> = Vec::new();
    let mut at = path.to_path_buf();
    while at.extension().and_then(|e| e.to_str()) == Some("toml") {
        let key = std::fs::canonicalize(&at).unwrap_or_else(|_| at.clone());
        if let Some(from) = chain.iter().position(|c| *c == key) {
            let last = presets.last().expect("a cycle has a preset that names it");
            let names: Vec<String> = presets[from..]
                .iter()
                .map(|p| lib.sources.get(p.file).path.display().to_string())
                .chain(std::iter::once(at.display().to_string()))
                .collect();
            let d = Diagnostic::error("E0312", format!("preset cycle: {}", names.join(" -> ")))
                .at(
                    last.graph_span,
                    "this leads back to a preset already in the chain",
                )
                .hint(
                    "a preset names a .shade or .json graph, or a preset that does not lead back",
                );
            return Err(LoadError::Diagnostics(render_all(&one(d), &lib.sources)));
        }
        chain.push(key);
        let text = crate::io::current()
            .read_text(&at, "a preset")
            .map_err(|e| LoadError::Read(format!("cannot read preset `{}`: {e}", at.display())))?;
        let p = Preset::read(&mut lib.sources, &at, text)
            .map_err(|d| LoadError::Diagnostics(render_all(&one(d), &lib.sources)))?;
        at = p.graph.clone();
        presets.push(p);
    }
    let shader = shader.or_else(|| presets.iter().find_map(|p| p.shader.as_deref()));
    let mut loaded = load_any(lib, &at, shader)?;
    let g = &loaded.graph;
    let mut values = Vec::new();
    for p in &presets {
        let v = p
            .values(|n| g.param(n).map(|i| g.params[i].ty))
            .map_err(|d| LoadError::Diagnostics(render_all(&one(d), &loaded.lib.sources)))?;
        values.extend(v);
    }
    loaded.options.params.splice(0..0, values);
    loaded.files.extend(chain);
    Ok(loaded)
}

fn one(d: Diagnostic) -> Diagnostics {
    let mut ds = Diagnostics::default();
    ds.push(d);
    ds
}

/// A `.shade` file: read with its imports, checked, its shader built.
fn load_shade(mut lib: Library, path: &Path, shader: Option<&str>) -> Result<Loaded, LoadError> {
    let (file, mut diags) = lib.load(path);
    let Some(file) = file else {
        return Err(LoadError::Diagnostics(render_all(&diags, &lib.sources)));
    };
    diags.extend(lib.validate(file));
    let Some((graph, build_diags)) = load_shader(&lib, file, shader) else {
        return Err(LoadError::NoShader {
            path: path.to_path_buf(),
            diagnostics: render_all(&diags, &lib.sources),
        });
    };
    diags.extend(build_diags);
    let text = render_all(&diags, &lib.sources);
    if diags.has_errors() {
        return Err(LoadError::Diagnostics(text));
    }
    Ok(Loaded {
        graph,
        options: CompileOptions::default(),
        lib,
        warnings: text,
        files: vec![path.to_path_buf()],
    })
}
