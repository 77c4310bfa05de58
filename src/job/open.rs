//! [`Job::open`]: the one way a command turns a scene file (a recipe `.toml` or a glTF) and an
//! optional graph into a job, so `render`, `farm` and `preview` load alike.

use std::path::{Path, PathBuf};

use crate::io::Reads;
use crate::nodes::BuildEnv;
use crate::render::{load_graph, RenderError, RenderSettings, Shading};
use crate::scene::recipe::{Binding, GraphSpec, Recipe, Target};
use crate::scene::Scene;

use super::error::JobError;
use super::recipe::{height_image, Job, KeyedGraphs};

/// What a job is opened from.
pub struct Open<'a> {
    /// A recipe (`.toml`), a glTF (`.gltf`, `.glb`) or an OBJ (`.obj`).
    pub scene: &'a Path,
    /// One graph for every material, replacing a recipe's (`--graph`).
    pub graph: Option<&'a Path>,
    /// Overrides of that graph's parameters (`--set`); relative files resolve against the
    /// working folder.
    pub sets: &'a [(String, String)],
    pub env: &'a BuildEnv,
}

impl Open<'_> {
    pub fn is_recipe(&self) -> bool {
        self.scene.extension().and_then(|e| e.to_str()) == Some("toml")
    }
}

impl Job {
    /// The job of a scene file: a recipe with everything it names, or a glTF shaded by the
    /// graph (the built-in default without one).
    pub fn open(o: &Open) -> Result<Job, JobError> {
        let reads = Reads::start();
        let mut job = Job::open_unrecorded(o)?;
        job.reads = reads;
        Ok(job)
    }

    fn open_unrecorded(o: &Open) -> Result<Job, JobError> {
        let graph = || load_graph(o.graph, o.sets, Path::new("."), o.env).map_err(JobError::input);
        if !o.is_recipe() {
            let source = Source::load(o.scene)?;
            return source.into_job(Shading::single(graph()?), o.env);
        }
        let mut job = Job::from_recipe(o.scene, o.env)?;
        if o.graph.is_none() && !o.sets.is_empty() {
            return Err(JobError::usage(
                "--set with a recipe needs --graph; to tune the recipe's own graphs, \
                 put the values in its `set = { ... }` tables",
            ));
        }
        if o.graph.is_some() {
            job.shading = Shading::single(graph()?);
            replace_keyed(&mut job, o)?;
        }
        Ok(job)
    }
}

/// A scene file read, before its graphs are compiled: what a job is made of, for callers that
/// compile the graphs themselves (a live preview, with its page's overrides).
pub enum Source {
    Recipe(Box<Recipe>),
    /// A glTF or an OBJ, as `Scene::load` read it.
    Gltf(Box<Scene>),
}

impl Source {
    /// A recipe (`.toml`, with everything it names), or a glTF or OBJ (`Scene::load` picks
    /// by the extension).
    pub fn load(path: &Path) -> Result<Source, JobError> {
        if path.extension().and_then(|e| e.to_str()) != Some("toml") {
            let scene = Scene::load(path).map_err(JobError::input)?;
            return Ok(Source::Gltf(Box::new(scene)));
        }
        let recipe = Recipe::load(path, &height_image).map_err(RenderError::from)?;
        Ok(Source::Recipe(Box::new(recipe)))
    }

    /// The graphs that shade the scene — `graph` alone when given, else the recipe's, else
    /// the built-in one — and the folder their own overrides resolve against.
    pub fn graphs(&self, graph: Option<&Path>) -> (Vec<GraphSpec>, PathBuf) {
        let spec = |path: Option<&Path>| GraphSpec {
            path: path.map(Path::to_path_buf),
            sets: Vec::new(),
            binding: Binding::Default,
        };
        let (specs, dir) = match self {
            Source::Recipe(r) => (r.graphs.clone(), r.source.dir().to_path_buf()),
            Source::Gltf(_) => (Vec::new(), PathBuf::from(".")),
        };
        let specs = match graph {
            Some(g) => vec![spec(Some(g))],
            None if specs.is_empty() => vec![spec(None)],
            None => specs,
        };
        (specs, dir)
    }

    /// The environment the graphs load in: `env` with the recipe's projectors, which are
    /// fixed in the scene, so graphs resolve them once.
    pub fn env(&self, env: &BuildEnv) -> BuildEnv {
        match self {
            Source::Recipe(r) => env.with_projectors(r.projectors.clone()),
            Source::Gltf(_) => env.clone(),
        }
    }

    /// The job of this scene shaded by `shading` (compiled in [`Source::env`]).
    pub fn into_job(self, shading: Shading, env: &BuildEnv) -> Result<Job, JobError> {
        match self {
            Source::Recipe(r) => Ok(Job::from_parts(*r, shading, env)?),
            Source::Gltf(scene) => Ok(Job::new(*scene, shading, RenderSettings::default())),
        }
    }
}

/// A graph replacing the recipe's: keyed `param.NAME` tracks then key it, and a track keying
/// a graph it replaced is refused.
fn replace_keyed(job: &mut Job, o: &Open) -> Result<(), JobError> {
    let Some(k) = &mut job.keyed else {
        return Ok(());
    };
    let replaced = job
        .tracks
        .iter()
        .any(|t| matches!(t.target, Target::Param { graph, .. } if graph > 0));
    if replaced {
        return Err(JobError::usage(
            "--graph replaces the recipe's graphs, but a param.WHO.NAME track keys one of them",
        ));
    }
    *k = KeyedGraphs::new(
        vec![GraphSpec {
            path: o.graph.map(Path::to_path_buf),
            sets: o.sets.to_vec(),
            binding: Binding::Default,
        }],
        PathBuf::from("."),
        o.env.clone(),
    );
    Ok(())
}
