//! Which compiled graph shades what: a table from object and material names to [`Program`]s,
//! each graph compiled once per render.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use crate::eval::Program;
use crate::graph::{self, LoadError, Sets};
use crate::nodes::BuildEnv;
use crate::scene::{Material, Object};
use crate::types::Type;

use super::RenderError;

/// The text of `graphs/default.shade`, used when no graph is given (so any model renders out
/// of the box, even from an installed binary).
pub const DEFAULT_GRAPH: &str = include_str!("../../graphs/default.shade");

/// The path the built-in default graph is reported under.
const DEFAULT_PATH: &str = "<built-in>/default.shade";

/// Loads and compiles the first shader of `path` (or of the built-in default graph when
/// `path` is `None`) through [`graph::load`]. `sets` are `NAME=VALUE` parameter overrides; a
/// texture file among them resolves against `base` (the recipe's folder, or `.` for the
/// command line). The graph may read textures under its own folder as well as those `env`
/// allows. Errors carry the rendered diagnostics.
pub fn load_graph(
    path: Option<&Path>,
    sets: &[(String, String)],
    base: &Path,
    env: &BuildEnv,
) -> Result<Program, RenderError> {
    let shown = path.map_or_else(|| PathBuf::from(DEFAULT_PATH), Path::to_path_buf);
    let sets = Sets {
        values: sets,
        base: Some(base),
    };
    let loaded = match path {
        Some(p) => graph::load(p, None, sets, env),
        None => graph::load_text(&shown, DEFAULT_GRAPH, sets, env),
    };
    loaded
        .and_then(|l| l.program())
        .map_err(|e| graph_error(shown, e))
}

/// A load error as the render reports it: the file, then what is wrong with it.
fn graph_error(file: PathBuf, e: LoadError) -> RenderError {
    let diagnostics = match e {
        LoadError::NoShader { diagnostics, .. } => {
            format!("{diagnostics}the file defines no shader\n")
        }
        e => e.to_string(),
    };
    RenderError::Graph { file, diagnostics }
}

/// Graphs of a render and who uses which. Lookup order for an object: its own name, then its
/// material's name, then the default graph.
pub struct Shading {
    programs: Vec<Program>,
    default: usize,
    by_object: HashMap<String, usize>,
    by_material: HashMap<String, usize>,
}

impl Shading {
    /// One graph for everything.
    pub fn single(program: Program) -> Shading {
        Shading {
            programs: vec![program],
            default: 0,
            by_object: HashMap::new(),
            by_material: HashMap::new(),
        }
    }

    /// Adds a program; returns its index for [`Shading::assign_object`] and friends.
    pub fn add(&mut self, program: Program) -> usize {
        self.programs.push(program);
        self.programs.len() - 1
    }

    /// Objects called `name` use program `index`.
    pub fn assign_object(&mut self, name: &str, index: usize) {
        self.by_object.insert(name.to_string(), index);
    }

    /// Objects with material `name` use program `index`.
    pub fn assign_material(&mut self, name: &str, index: usize) {
        self.by_material.insert(name.to_string(), index);
    }

    /// The default program is `index`.
    pub fn set_default(&mut self, index: usize) {
        self.default = index.min(self.programs.len() - 1);
    }

    pub fn programs(&self) -> &[Program] {
        &self.programs
    }

    pub fn program(&self, index: usize) -> &Program {
        &self.programs[index]
    }

    /// The program index shading `object`.
    pub fn program_for(&self, object: &Object, materials: &[Material]) -> usize {
        if let Some(&i) = self.by_object.get(&object.name) {
            return i;
        }
        let node_name = object.name.split(['[', '.']).next().unwrap_or("");
        if let Some(&i) = self.by_object.get(node_name) {
            return i;
        }
        object
            .material
            .and_then(|m| materials.get(m as usize))
            .and_then(|m| self.by_material.get(&m.name))
            .copied()
            .unwrap_or(self.default)
    }

    /// Every output name of every program (first occurrence order, default program first) and
    /// its type: the layers of the image.
    pub fn layers(&self) -> Vec<(String, Type)> {
        let mut out: Vec<(String, Type)> = Vec::new();
        let order = std::iter::once(self.default)
            .chain((0..self.programs.len()).filter(|&i| i != self.default));
        for i in order {
            for o in &self.programs[i].outputs {
                if !out.iter().any(|(n, _)| *n == o.name) {
                    out.push((o.name.clone(), o.ty));
                }
            }
        }
        out
    }
}

/// The output a program's beauty comes from: its first colour output, else its first output.
pub fn beauty_output(p: &Program) -> Option<usize> {
    p.outputs
        .iter()
        .position(|o| o.ty == Type::Color)
        .or(if p.outputs.is_empty() { None } else { Some(0) })
}
