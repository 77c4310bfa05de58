//! What the preview renders: the scene and its graphs loaded afresh from disk, the focus
//! graph (the one the page's controls and node picker work on) compiled with the page's
//! overrides and viewed value, and every file all of it read (for the watcher).

use std::path::{Path, PathBuf};

use crate::graph::view::{view, viewables, Viewable};
use crate::graph::{self, Graph, Loaded, Sets};
use crate::job::recipe::{height_image, Job};
use crate::nodes::BuildEnv;
use crate::render::{RenderSettings, Shading, DEFAULT_GRAPH};
use crate::scene::recipe::{Binding, GraphSpec, Recipe};
use crate::scene::Scene;
use crate::types::Type;

use super::params::{param_infos, ParamInfo};

/// The command line's part: fixed for the whole session.
#[derive(Clone, Debug)]
pub struct Spec {
    pub scene: PathBuf,
    pub graph: Option<PathBuf>,
    pub sets: Vec<(String, String)>,
    pub env: BuildEnv,
    pub width: Option<u32>,
    pub height: Option<u32>,
    pub spp: Option<u32>,
}

/// The page's part: parameter values and the value being viewed.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Choice {
    pub sets: Vec<(String, String)>,
    pub view: Option<String>,
}

impl Choice {
    /// Sets parameter `name` to `value` (replacing an earlier value of it).
    pub fn set(&mut self, name: &str, value: &str) {
        self.sets.retain(|(n, _)| n != name);
        self.sets.push((name.to_string(), value.to_string()));
    }
}

/// The focus graph as the page shows it.
#[derive(Clone, Debug)]
pub struct Focus {
    /// The graph file (`None`: the built-in default graph).
    pub path: Option<PathBuf>,
    pub params: Vec<ParamInfo>,
    pub views: Vec<Viewable>,
    /// The viewed value and its type, when one is viewed.
    pub view: Option<(String, Type)>,
}

pub struct Prepared {
    pub job: Job,
    pub focus: Focus,
    pub watched: Vec<PathBuf>,
}

/// Why nothing can be rendered, and the files to watch for a fix.
pub struct Failed {
    pub text: String,
    pub watched: Vec<PathBuf>,
}

const BUILT_IN: &str = "<built-in>/default.shade";

/// The graphs of the scene, which one is the focus, the folder the scene's and the page's
/// texture overrides resolve against, and the command line's overrides of the focus graph
/// (whose relative texture files resolve against the working folder, as in `render`).
struct Graphs {
    specs: Vec<GraphSpec>,
    focus: usize,
    dir: PathBuf,
    cli: Vec<(String, String)>,
}

enum Source {
    Recipe(Box<Recipe>),
    Gltf(Box<Scene>),
}

pub fn prepare(spec: &Spec, choice: &Choice) -> Result<Prepared, Failed> {
    let mut watched: Vec<PathBuf> = std::iter::once(spec.scene.clone())
        .chain(spec.graph.clone())
        .collect();
    let fail = |text: String, watched: Vec<PathBuf>| Failed { text, watched };
    let (source, graphs) = match load_scene(spec, &mut watched) {
        Ok(s) => s,
        Err(text) => return Err(fail(text, watched)),
    };
    let (shading, focus) = match build_shading(&graphs, choice, &spec.env, &mut watched) {
        Ok(s) => s,
        Err(text) => return Err(fail(text, watched)),
    };
    let mut job = match source {
        Source::Recipe(r) => match Job::from_parts(*r, shading, &spec.env) {
            Ok(j) => j,
            Err(e) => return Err(fail(e.to_string(), watched)),
        },
        Source::Gltf(scene) => Job::new(*scene, shading, RenderSettings::default()),
    };
    // The preview shows one still: keyed parameters would override the page's values.
    job.keyed = None;
    let s = &mut job.settings;
    s.width = spec.width.unwrap_or(s.width).max(1);
    s.height = spec.height.unwrap_or(s.height).max(1);
    s.spp = spec.spp.unwrap_or(s.spp);
    if let Err(e) = super::super::limits::budget(&job) {
        return Err(fail(format!("error: {e}"), watched));
    }
    watched.sort();
    watched.dedup();
    Ok(Prepared {
        job,
        focus,
        watched,
    })
}

/// The scene (recipe or glTF) and its graphs, the focus graph with the command line's
/// overrides.
fn load_scene(spec: &Spec, watched: &mut Vec<PathBuf>) -> Result<(Source, Graphs), String> {
    let is_recipe = spec.scene.extension().and_then(|e| e.to_str()) == Some("toml");
    let flag = spec.graph.as_ref().map(|g| GraphSpec {
        path: Some(g.clone()),
        sets: Vec::new(),
        binding: Binding::Default,
    });
    let cli = spec.sets.clone();
    if !is_recipe {
        watched.extend(scene_files(&spec.scene));
        let scene = Scene::load(&spec.scene).map_err(|e| e.to_string())?;
        let specs = vec![flag.unwrap_or(GraphSpec {
            path: None,
            sets: Vec::new(),
            binding: Binding::Default,
        })];
        let dir = PathBuf::from(".");
        return Ok((
            Source::Gltf(Box::new(scene)),
            Graphs {
                specs,
                focus: 0,
                dir,
                cli,
            },
        ));
    }
    watched.extend(recipe_files(&spec.scene));
    let recipe = Recipe::load(&spec.scene, &height_image).map_err(|e| e.to_string())?;
    let dir = recipe.source.dir().to_path_buf();
    let (specs, focus) = match flag {
        Some(f) => (vec![f], 0),
        None => {
            let specs = recipe.graphs.clone();
            let focus = specs.iter().position(|g| g.path.is_some()).unwrap_or(0);
            (specs, focus)
        }
    };
    let specs = if specs.is_empty() {
        vec![GraphSpec {
            path: None,
            sets: Vec::new(),
            binding: Binding::Default,
        }]
    } else {
        specs
    };
    Ok((
        Source::Recipe(Box::new(recipe)),
        Graphs {
            specs,
            focus,
            dir,
            cli,
        },
    ))
}

/// Files a glTF names beside itself (buffers, images): watched, not read here.
fn scene_files(path: &Path) -> Vec<PathBuf> {
    let dir = graph::folder_of(path);
    let Ok(text) = std::fs::read_to_string(path) else {
        return Vec::new();
    };
    let Ok(json) = serde_json::from_str::<serde_json::Value>(&text) else {
        return Vec::new();
    };
    ["buffers", "images"]
        .iter()
        .filter_map(|k| json.get(k)?.as_array())
        .flatten()
        .filter_map(|b| b.get("uri")?.as_str())
        .filter(|u| !u.starts_with("data:"))
        .map(|u| dir.join(u))
        .collect()
}

/// Files a recipe names (its glTF, height-field images): watched, not read here.
fn recipe_files(path: &Path) -> Vec<PathBuf> {
    let dir = graph::folder_of(path);
    let Ok(text) = std::fs::read_to_string(path) else {
        return Vec::new();
    };
    let Ok(table) = text.parse::<toml::Table>() else {
        return Vec::new();
    };
    let gltf = table
        .get("gltf")
        .and_then(|v| v.as_str())
        .map(|g| dir.join(g));
    let images = table
        .get("object")
        .and_then(|o| o.as_array())
        .into_iter()
        .flatten()
        .filter_map(|o| o.get("image")?.as_str())
        .map(|i| dir.join(i));
    gltf.into_iter().chain(images).collect()
}

/// Every graph loaded and compiled, bound as the scene says; the focus graph with the page's
/// overrides and viewed value.
fn build_shading(
    graphs: &Graphs,
    choice: &Choice,
    env: &BuildEnv,
    watched: &mut Vec<PathBuf>,
) -> Result<(Shading, Focus), String> {
    let mut shading: Option<Shading> = None;
    let mut focus = None;
    for (i, g) in graphs.specs.iter().enumerate() {
        let later: [&[(String, String)]; 2] = match i == graphs.focus {
            true => [&graphs.cli, &choice.sets],
            false => [&[], &[]],
        };
        let mut loaded = load(g, later, &graphs.dir, env, watched)?;
        if i == graphs.focus {
            let (f, viewed) = focus_of(g.path.clone(), &loaded, choice);
            if let Some(v) = viewed {
                loaded.graph = v;
            }
            focus = Some(f);
        }
        let program = loaded.program().map_err(|e| shown(g, e))?;
        let Some(s) = shading.as_mut() else {
            shading = Some(Shading::single(program));
            continue;
        };
        let index = s.add(program);
        match &g.binding {
            Binding::Default => s.set_default(index),
            Binding::Material(m) => s.assign_material(m, index),
            Binding::Object(o) => s.assign_object(o, index),
        }
    }
    let shading = shading.ok_or("the scene names no graph")?;
    Ok((shading, focus.ok_or("the scene names no graph")?))
}

fn shown(g: &GraphSpec, e: graph::LoadError) -> String {
    let file = g
        .path
        .as_ref()
        .map_or_else(|| BUILT_IN.to_string(), |p| p.display().to_string());
    format!("{file}: the graph has errors:\n{e}")
}

/// One graph through the front door, its files (sources, presets, textures) noted for the
/// watcher even when it fails. The scene's overrides come first, then `[command line, page]`:
/// the command line's texture files resolve against the working folder, the others against
/// `dir`.
fn load(
    spec: &GraphSpec,
    [cli, page]: [&[(String, String)]; 2],
    dir: &Path,
    env: &BuildEnv,
    watched: &mut Vec<PathBuf>,
) -> Result<Loaded, String> {
    let path = spec.path.as_deref();
    let sets = Sets {
        values: &spec.sets,
        base: Some(dir),
    };
    let loaded = match path {
        Some(p) => {
            watched.push(p.to_path_buf());
            graph::load(p, None, sets, env)
        }
        None => graph::load_text(Path::new(BUILT_IN), DEFAULT_GRAPH, sets, env),
    };
    let loaded = loaded.and_then(|mut l| {
        let cli = Sets {
            values: cli,
            base: Some(Path::new(".")),
        };
        graph::apply_sets(&mut l, cli)?;
        graph::apply_sets(
            &mut l,
            Sets {
                values: page,
                base: Some(dir),
            },
        )?;
        Ok(l)
    });
    match loaded {
        Ok(l) => {
            watched.extend(l.dependencies());
            Ok(l)
        }
        Err(e) => {
            if let Some(p) = path.filter(|p| p.extension().is_some_and(|e| e == "shade")) {
                let (lib, _, _) = graph::load::open(p);
                watched.extend(lib.sources.iter().map(|f| f.path.clone()));
            }
            Err(shown(spec, e))
        }
    }
}

/// The page's view of the focus graph, and the graph retargeted to the viewed value.
fn focus_of(path: Option<PathBuf>, loaded: &Loaded, choice: &Choice) -> (Focus, Option<Graph>) {
    let g = &loaded.graph;
    // A viewed name the edited graph no longer has falls back to the beauty.
    let viewed = choice.view.as_deref().and_then(|name| view(g, name));
    let view = viewed
        .as_ref()
        .map(|v| (v.outputs[0].name.clone(), v.outputs[0].ty));
    let focus = Focus {
        path,
        params: param_infos(g, &loaded.options.params),
        views: viewables(g),
        view,
    };
    (focus, viewed)
}
