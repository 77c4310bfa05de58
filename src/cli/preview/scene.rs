//! What the preview renders: the scene and its graphs loaded afresh from disk, the focus
//! graph (the one the page's controls and node picker work on) compiled with the page's
//! overrides and viewed value, and every file all of it read (for the watcher).

use std::path::{Path, PathBuf};

use crate::graph::{self, Graph, Loaded, Sets};
use crate::graph::{view, viewables, Viewable};
use crate::io::Reads;
use crate::job::{Job, Source};
use crate::nodes::BuildEnv;
use crate::render::{Shading, DEFAULT_GRAPH};
use crate::scene::recipe::{Binding, GraphSpec};
use crate::scene::SceneLight;
use crate::types::Type;

use super::edits::{Edits, Own};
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

/// The page's part: parameter values (by graph), the value being viewed, the graph the
/// controls drive, the lights and camera moved by hand, and the frame shown.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Choice {
    /// Graph index (in the scene's order), name, value.
    pub sets: Vec<(usize, String, String)>,
    pub view: Option<String>,
    /// The graph the controls drive (`None`: the first with a file).
    pub focus: Option<usize>,
    pub edits: Edits,
    /// The frame number shown (`None`: frame 0 at time 0).
    pub frame: Option<f32>,
}

impl Choice {
    /// Sets parameter `name` of graph `graph` to `value` (replacing an earlier value of it).
    pub fn set(&mut self, graph: usize, name: &str, value: &str) {
        self.sets.retain(|(g, n, _)| *g != graph || n != name);
        self.sets.push((graph, name.to_string(), value.to_string()));
    }

    /// The page's values of graph `graph`.
    fn sets_of(&self, graph: usize) -> Vec<(String, String)> {
        let of = self.sets.iter().filter(|(g, _, _)| *g == graph);
        of.map(|(_, n, v)| (n.clone(), v.clone())).collect()
    }
}

/// The focus graph as the page shows it.
#[derive(Clone, Debug)]
pub struct Focus {
    /// Its index in the scene's graphs.
    pub index: usize,
    /// Every graph of the scene (file, what it shades): what the page may pick instead.
    pub graphs: Vec<(Option<PathBuf>, Binding)>,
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
    /// The files named on the command line, watched even while they are missing.
    named: Vec<PathBuf>,
    graphs: Graphs,
    /// Every graph loaded, with the scene's and the command line's overrides: the page's
    /// values are applied over them at each compile, with no read from disk.
    loaded: Vec<Loaded>,
    own: Own,
}

impl Prepared {
    /// The files to watch: those named and every file the job read or tried to read so far
    /// (asked again after a render, which reads the material textures).
    pub fn watched(&self) -> Vec<PathBuf> {
        watched(&self.named, &self.job.reads)
    }

    /// Compiles the graphs again with the page's values, in memory; the job keeps its
    /// shading when one fails (the error says why).
    pub fn shade(&mut self, choice: &Choice) -> Result<(), String> {
        let (shading, focus) = compile(&self.graphs, &mut self.loaded, choice)?;
        self.job.shading = shading;
        self.focus = focus;
        Ok(())
    }

    /// The page's lights and camera over the scene's own.
    pub fn edit(&mut self, edits: &Edits) {
        super::edits::apply(&mut self.job, &self.own, edits);
    }

    /// The scene's own lights (what the page may move).
    pub fn own_lights(&self) -> &[SceneLight] {
        &self.own.lights
    }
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

fn watched(named: &[PathBuf], reads: &Reads) -> Vec<PathBuf> {
    let mut all: Vec<PathBuf> = named.iter().cloned().chain(reads.watched()).collect();
    all.sort();
    all.dedup();
    all
}

/// The job the page shows: loaded as `render` loads it ([`Source`]), the focus graph with the
/// page's overrides and viewed value, the page's lights and camera; every file it read noted
/// for the watcher.
pub fn prepare(spec: &Spec, choice: &Choice) -> Result<Prepared, Failed> {
    let reads = Reads::start();
    let named: Vec<PathBuf> = std::iter::once(spec.scene.clone())
        .chain(spec.graph.clone())
        .collect();
    let fail = |text: String| Failed {
        text,
        watched: watched(&named, &reads),
    };
    let source = Source::load(&spec.scene).map_err(|e| fail(e.to_string()))?;
    let (specs, dir) = source.graphs(spec.graph.as_deref());
    let graphs = Graphs {
        focus: specs.iter().position(|g| g.path.is_some()).unwrap_or(0),
        specs,
        dir,
        cli: spec.sets.clone(),
    };
    let env = source.env(&spec.env);
    let mut loaded = load_all(&graphs, &env).map_err(fail)?;
    let (shading, focus) = compile(&graphs, &mut loaded, choice).map_err(fail)?;
    let mut job = source
        .into_job(shading, &env)
        .map_err(|e| fail(e.to_string()))?;
    job.reads = reads.clone();
    // The preview shows one state: keyed parameters would override the page's values.
    job.keyed = None;
    let s = &mut job.settings;
    s.width = spec.width.unwrap_or(s.width).max(1);
    s.height = spec.height.unwrap_or(s.height).max(1);
    s.spp = spec.spp.unwrap_or(s.spp);
    if let Err(e) = crate::job::budget(&job) {
        return Err(fail(format!("error: {e}")));
    }
    let own = Own::of(&job);
    let mut p = Prepared {
        job,
        focus,
        named,
        graphs,
        loaded,
        own,
    };
    p.edit(&choice.edits);
    Ok(p)
}

/// Every graph of the scene through the front door, with the scene's and the command line's
/// overrides (the latter on the focus graph only).
fn load_all(graphs: &Graphs, env: &BuildEnv) -> Result<Vec<Loaded>, String> {
    let specs = graphs.specs.iter().enumerate();
    specs
        .map(|(i, g)| {
            let cli: &[(String, String)] = if i == graphs.focus { &graphs.cli } else { &[] };
            load(g, cli, &graphs.dir, env)
        })
        .collect()
}

/// Every graph compiled with the page's values over its own (the focus graph retargeted to
/// the viewed value), bound as the scene says.
fn compile(
    graphs: &Graphs,
    loaded: &mut [Loaded],
    choice: &Choice,
) -> Result<(Shading, Focus), String> {
    let focus_at = choice
        .focus
        .filter(|&i| i < graphs.specs.len())
        .unwrap_or(graphs.focus);
    let mut shading: Option<Shading> = None;
    let mut focus = None;
    for (i, (g, l)) in graphs.specs.iter().zip(loaded.iter_mut()).enumerate() {
        let page = Sets {
            values: &choice.sets_of(i),
            base: Some(&graphs.dir),
        };
        let (options, graph) = (l.options.clone(), l.graph.clone());
        let program = graph::apply_sets(l, page)
            .map_err(|e| shown(g, e))
            .and_then(|()| {
                if i == focus_at {
                    let (mut f, viewed) = focus_of(g.path.clone(), l, choice);
                    f.index = i;
                    let specs = graphs.specs.iter();
                    f.graphs = specs.map(|g| (g.path.clone(), g.binding.clone())).collect();
                    if let Some(v) = viewed {
                        l.graph = v;
                    }
                    focus = Some(f);
                }
                l.program().map_err(|e| shown(g, e))
            });
        (l.options, l.graph) = (options, graph);
        let program = program?;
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

/// One graph through the front door (its files, sources, presets and textures, noted by the
/// job's recorder even when it fails). The scene's overrides come first, then the command
/// line's, whose texture files resolve against the working folder (the scene's against `dir`).
fn load(
    spec: &GraphSpec,
    cli: &[(String, String)],
    dir: &Path,
    env: &BuildEnv,
) -> Result<Loaded, String> {
    let path = spec.path.as_deref();
    let sets = Sets {
        values: &spec.sets,
        base: Some(dir),
    };
    let loaded = match path {
        Some(p) => graph::load(p, None, sets, env),
        None => graph::load_text(Path::new(BUILT_IN), DEFAULT_GRAPH, sets, env),
    };
    let loaded = loaded.and_then(|mut l| {
        let cli = Sets {
            values: cli,
            base: Some(Path::new(".")),
        };
        graph::apply_sets(&mut l, cli)?;
        Ok(l)
    });
    loaded.map_err(|e| shown(spec, e))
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
        index: 0,
        graphs: Vec::new(),
        path,
        params: param_infos(g, &loaded.options.params),
        views: viewables(g),
        view,
    };
    (focus, viewed)
}
