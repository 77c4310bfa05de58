//! The job runner: a [`Job`] is everything one render (or animation) needs, made from a recipe
//! (`scene::recipe` reads and assembles the file) or from a glTF plus flags, and rendered a
//! frame at a time.

use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::sync::{Arc, Mutex, OnceLock};

use crate::io::Reads;
use crate::lines::Stroke;
use crate::nodes::BuildEnv;
use crate::scene::procedural::Water;
use crate::scene::recipe::{Binding, FrameState, GraphSpec, Recipe, Target, Track};
use crate::scene::{
    Bounds, Camera, CameraChoice, CameraSelect, Frame, Projectors, Scene, SceneLight,
};
use glam::Vec4;

use crate::texture::{ColorSpace, Texture, TextureCache};

use super::shared_bvh::{BvhUse, SharedBvh};
use crate::render::{
    load_graph, Aov, Image, Progress, RayCounts, RenderError, RenderSettings, Renderer, Shading,
    Stale, TracedFrame, View,
};

/// Everything one render (or animation) needs, from a recipe or from a glTF plus flags.
pub struct Job {
    pub scene: Scene,
    pub shading: Shading,
    pub settings: RenderSettings,
    pub camera: CameraChoice,
    /// Lights added on top of the scene's own.
    pub lights: Vec<SceneLight>,
    pub tracks: Vec<Track>,
    /// Inclusive frame range and frames per second (frame `f` is at time `f / fps`).
    pub frames: Option<(i64, i64)>,
    pub fps: f32,
    pub output: Option<PathBuf>,
    pub exr: Option<PathBuf>,
    /// Where the visible strokes go as SVG (`render --svg`).
    pub svg: Option<PathBuf>,
    /// Animated water surfaces: mesh index and waves.
    pub water: Vec<(u32, Water)>,
    /// The graphs again, for frames whose keyed parameters need them recompiled.
    pub keyed: Option<KeyedGraphs>,
    /// The BVH the frames share (built over frame 0, then reused, refitted or rebuilt).
    pub bvh: SharedBvh,
    /// The recipe's projectors (graphs loaded for this job resolve `camera:` against them).
    pub projectors: Projectors,
    /// The files the job read (started before it loaded anything when made by
    /// [`Job::open`]): the inputs its manifest digests.
    pub reads: Reads,
    /// What the framing camera of a scene without cameras frames: every pose of the job.
    framing: OnceLock<Bounds>,
}

/// Graph parameter overrides of one frame: graph index, name, value.
type Params = Vec<(usize, String, String)>;

/// Graphs with keyed parameters: rebuilt with the frame's values as overrides through the
/// usual graph loading, and kept while the values stay the same.
pub struct KeyedGraphs {
    pub graphs: Vec<GraphSpec>,
    /// The folder texture parameters resolve against.
    pub dir: PathBuf,
    pub env: BuildEnv,
    last: Mutex<Option<(Params, Arc<Shading>)>>,
}

impl KeyedGraphs {
    pub fn new(graphs: Vec<GraphSpec>, dir: PathBuf, env: BuildEnv) -> KeyedGraphs {
        KeyedGraphs {
            graphs,
            dir,
            env,
            last: Mutex::new(None),
        }
    }

    /// The shading for these parameter overrides (compiled unless the last frame had them).
    fn shading(&self, params: &[(usize, String, String)]) -> Result<Arc<Shading>, RenderError> {
        let mut last = self.last.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((p, s)) = last.as_ref() {
            if p == params {
                return Ok(s.clone());
            }
        }
        let s = Arc::new(build_shading(&self.graphs, params, &self.dir, &self.env)?);
        *last = Some((params.to_vec(), s.clone()));
        Ok(s)
    }
}

/// Loads every graph of `graphs` (each with its overrides from `params` after its own) and
/// binds them as the recipe says.
pub fn build_shading(
    graphs: &[GraphSpec],
    params: &[(usize, String, String)],
    dir: &Path,
    env: &BuildEnv,
) -> Result<Shading, RenderError> {
    let mut shading: Option<Shading> = None;
    for (gi, g) in graphs.iter().enumerate() {
        let mut sets = g.sets.clone();
        sets.extend(
            params
                .iter()
                .filter(|p| p.0 == gi)
                .map(|p| (p.1.clone(), p.2.clone())),
        );
        let program = load_graph(g.path.as_deref(), &sets, dir, env)?;
        let Some(s) = shading.as_mut() else {
            shading = Some(Shading::single(program));
            continue;
        };
        let i = s.add(program);
        match &g.binding {
            Binding::Default => s.set_default(i),
            Binding::Material(m) => s.assign_material(m, i),
            Binding::Object(o) => s.assign_object(o, i),
        }
    }
    match shading {
        Some(s) => Ok(s),
        None => Ok(Shading::single(load_graph(None, &[], dir, env)?)),
    }
}

impl Job {
    /// A job rendering `scene` with `shading` and `settings` through the scene's camera.
    pub fn new(scene: Scene, shading: Shading, settings: RenderSettings) -> Job {
        Job {
            scene,
            shading,
            settings,
            camera: CameraChoice::Scene(CameraSelect::Default),
            lights: Vec::new(),
            tracks: Vec::new(),
            frames: None,
            fps: 24.0,
            output: None,
            exr: None,
            svg: None,
            water: Vec::new(),
            keyed: None,
            bvh: SharedBvh::default(),
            reads: Reads::start(),
            framing: OnceLock::new(),
            projectors: Projectors::default(),
        }
    }

    /// Loads a recipe file and everything it names.
    pub fn from_recipe(path: &Path, env: &BuildEnv) -> Result<Job, RenderError> {
        let recipe = Recipe::load(path, &height_image)?;
        let dir = recipe.source.dir().to_path_buf();
        // The recipe's projectors are fixed in the scene: graphs resolve them once, here.
        let env = &env.with_projectors(recipe.projectors.clone());
        let shading = build_shading(&recipe.graphs, &[], &dir, env)?;
        Job::from_parts(recipe, shading, env)
    }

    /// A job from a loaded recipe and the shading its graphs compiled to (a live preview
    /// compiles them itself, with its own overrides).
    pub fn from_parts(
        recipe: Recipe,
        shading: Shading,
        env: &BuildEnv,
    ) -> Result<Job, RenderError> {
        let dir = recipe.source.dir().to_path_buf();
        let keys_params = recipe
            .tracks
            .iter()
            .any(|t| matches!(t.target, Target::Param { .. }));
        if keys_params {
            check_params(&recipe, &dir, env)?;
        }
        let settings = settings(&recipe)?;
        Ok(Job {
            scene: recipe.scene,
            shading,
            settings,
            camera: recipe.camera,
            lights: recipe.lights,
            tracks: recipe.tracks,
            frames: recipe.frames,
            fps: recipe.fps.unwrap_or(24.0),
            output: recipe.output,
            exr: recipe.exr,
            svg: None,
            water: recipe.water,
            keyed: keys_params.then(|| KeyedGraphs::new(recipe.graphs, dir, env.clone())),
            bvh: SharedBvh::default(),
            reads: Reads::start(),
            framing: OnceLock::new(),
            projectors: recipe.projectors,
        })
    }

    /// Renders frame number `frame` at `time` seconds (scene animations at `time`, recipe
    /// tracks at `frame`), reporting tiles to `progress`. Returns the image and the
    /// renderer's warnings.
    pub fn render(
        &self,
        frame: f32,
        time: f32,
        cache: &TextureCache,
        progress: Progress<'_>,
    ) -> Result<(Image, Vec<String>), RenderError> {
        self.render_frame(frame, time, cache, progress, &AtomicBool::new(false))
            .map(|r| (r.image, r.warnings))
    }

    /// [`Job::render`], also saying how the frame got its BVH, and stopping with
    /// [`RenderError::Cancelled`] once `cancel` is set.
    pub fn render_frame(
        &self,
        frame: f32,
        time: f32,
        cache: &TextureCache,
        progress: Progress<'_>,
        cancel: &AtomicBool,
    ) -> Result<Rendered, RenderError> {
        self.render_frame_traced(frame, time, cache, progress, cancel, None)
    }

    /// [`Job::render_frame`], reading and filling `traced` (a live preview's cache of what it
    /// traced, and what changed since it was filled): the same image.
    pub fn render_frame_traced(
        &self,
        frame: f32,
        time: f32,
        cache: &TextureCache,
        progress: Progress<'_>,
        cancel: &AtomicBool,
        traced: Option<(&mut TracedFrame, Stale)>,
    ) -> Result<Rendered, RenderError> {
        let (state, f) = self.pose(frame, time);
        let (accel, bvh) = self.bvh.for_frame(&f, || Ok(self.pose(0.0, 0.0).1))?;
        let (lights, camera) = (state.lights, state.camera);
        let aspect = self.settings.width as f32 / self.settings.height.max(1) as f32;
        let cam = match &camera {
            CameraChoice::Scene(CameraSelect::Default) if f.cameras.is_empty() => {
                Camera::framing(self.framing_bounds(), aspect)
            }
            CameraChoice::Scene(sel) => f.camera(sel, aspect)?,
            CameraChoice::LookAt {
                position,
                look_at,
                up,
                fov,
            } => Camera::look_at(*position, *look_at, *up, *fov),
        };
        let mut all: Vec<SceneLight> = if f.lights.is_empty() && !lights.is_empty() {
            Vec::new()
        } else {
            f.lights_or_default()
                .into_iter()
                .map(SceneLight::Punctual)
                .collect()
        };
        all.extend(lights);
        let mut settings = self.settings.clone();
        settings.frame_number = frame;
        let keyed = match &self.keyed {
            Some(k) => Some(k.shading(&state.params)?),
            None => None,
        };
        let materials = state.materials.as_ref().unwrap_or(&self.scene.materials);
        let shading = keyed.as_deref().unwrap_or(&self.shading);
        let view = View {
            camera: &cam,
            lights: all,
            settings,
        };
        let r = Renderer::with_accel(f, accel, materials, view, shading, cache)?;
        let image = match traced {
            Some((t, stale)) => r.render_traced(t, stale, progress, cancel)?,
            None => r.render_cancellable(progress, cancel)?,
        };
        let rays = r.rays();
        Ok(Rendered {
            image,
            lines: r.strokes.map(|s| s.groups()).unwrap_or_default(),
            rays,
            warnings: r.warnings,
            bvh,
        })
    }

    /// The bounds of every pose the scene's animation and the recipe's tracks can take,
    /// sampled at 33 evenly spaced times over their keys, so a framing camera holds still over
    /// a walking character instead of refitting to each frame. It depends on the keys alone,
    /// never on the frames asked for, so every split of a sequence frames it the same.
    fn framing_bounds(&self) -> &Bounds {
        self.framing.get_or_init(|| {
            let keys = self.tracks.iter().flat_map(|t| &t.sampler.times);
            let (first, last) = keys.fold((0.0f32, 0.0f32), |(a, b), &k| (a.min(k), b.max(k)));
            let start = first / self.fps;
            let end = self.scene.duration().max(last / self.fps);
            let steps = if end > start { 32 } else { 0 };
            let mut bounds = Bounds::EMPTY;
            for i in 0..=steps {
                let t = start + (end - start) * i as f32 / steps.max(1) as f32;
                let b = self.pose(t * self.fps, t).1.bounds;
                if !b.is_empty() {
                    bounds.grow(b.min);
                    bounds.grow(b.max);
                }
            }
            bounds
        })
    }

    /// The scene posed for frame number `frame` at `time` seconds: the tracks' state and
    /// the world-space geometry.
    fn pose(&self, frame: f32, time: f32) -> (FrameState, Frame) {
        let mut state = FrameState::new(&self.lights, &self.camera);
        state.apply(&self.tracks, frame, &self.scene);
        for (mesh, water) in &self.water {
            water.pose(*mesh, time, &mut state.edits);
        }
        let f = self.scene.frame_edited(time, &state.edits);
        (state, f)
    }
}

/// One rendered frame.
pub struct Rendered {
    pub image: Image,
    /// The visible strokes of each line style the graphs draw, named (for `--svg`).
    pub lines: Vec<(String, Vec<Stroke>)>,
    /// Things the renderer ignored (unreadable textures), one line each.
    pub warnings: Vec<String>,
    /// How the frame got its BVH.
    pub bvh: BvhUse,
    /// The rays its shading traced, by kind.
    pub rays: RayCounts,
}

/// Each keyed graph parameter compiles with its first key's value; a failure is reported at
/// the track's target in the recipe, with the graph's own diagnostics.
fn check_params(recipe: &Recipe, dir: &Path, env: &BuildEnv) -> Result<(), RenderError> {
    for (t, span) in recipe.tracks.iter().zip(&recipe.track_spans) {
        let Target::Param { graph, name } = &t.target else {
            continue;
        };
        let mut state = FrameState::new(&[], &CameraChoice::Scene(CameraSelect::Default));
        state.apply(std::slice::from_ref(t), t.sampler.times[0], &recipe.scene);
        let g = &recipe.graphs[*graph];
        let mut sets = g.sets.clone();
        sets.extend(state.params.into_iter().map(|p| (p.1, p.2)));
        if let Err(e) = load_graph(g.path.as_deref(), &sets, dir, env) {
            let shown = g
                .path
                .as_ref()
                .map_or("the built-in graph".into(), |p| p.display().to_string());
            return Err(recipe
                .source
                .error(
                    span.clone(),
                    format!("animate 'param' `{name}` does not fit {shown}: {e}"),
                )
                .into());
        }
    }
    Ok(())
}

/// A height field's grey image: the mean of each texel's linear RGB, row by row from the top.
pub fn height_image(path: &Path) -> Result<(Vec<f32>, usize, usize), String> {
    crate::io::current()
        .check(path)
        .map_err(|e| e.to_string())?;
    let t = Texture::load(path, ColorSpace::Linear).map_err(|e| e.to_string())?;
    let (w, h) = (t.width(), t.height());
    let mut heights = Vec::with_capacity((w * h) as usize);
    for y in 0..h {
        for x in 0..w {
            let v = t.texel(0, x, y).unwrap_or(Vec4::ZERO);
            heights.push((v.x + v.y + v.z) / 3.0);
        }
    }
    Ok((heights, w as usize, h as usize))
}

/// The recipe's settings over the renderer's defaults.
fn settings(recipe: &Recipe) -> Result<RenderSettings, RenderError> {
    let given = &recipe.settings;
    let mut s = RenderSettings::default();
    s.width = given.width.unwrap_or(s.width);
    s.height = given.height.unwrap_or(s.height);
    s.spp = given.spp.unwrap_or(s.spp);
    s.seed = given.seed.unwrap_or(s.seed);
    s.max_depth = given.depth.unwrap_or(s.max_depth);
    s.background = given.background.map(glam::Vec3::from);
    for (a, span) in &given.aovs {
        let aov = Aov::from_name(a).ok_or_else(|| {
            recipe.source.error(
                span.clone(),
                format!("unknown aov `{a}`; known: depth, normal, objectid, luminance, shadow, ao"),
            )
        })?;
        s.aovs.push(aov);
    }
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn recipe_error(text: &str) -> String {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("r.toml");
        std::fs::write(&p, text).unwrap();
        Job::from_recipe(&p, BuildEnv::unrestricted())
            .err()
            .unwrap()
            .to_string()
    }

    #[test]
    fn unknown_keys_are_refused_with_their_name_and_position() {
        let e = recipe_error("width = 3\nwidht = 3\n");
        assert!(e.contains("widht") && e.contains("r.toml:2:1:"), "{e}");
    }

    #[test]
    fn a_field_of_another_shape_is_refused() {
        let e = recipe_error("[[object]]\nshape = \"box\"\nradius = 2\n");
        assert!(
            e.contains("r.toml:") && e.contains("unknown field `radius`"),
            "{e}"
        );
    }

    #[test]
    fn an_unknown_aov_is_refused_where_it_is_written() {
        let e = recipe_error("aov = [\"depth\", \"dpeth\"]\n");
        assert!(
            e.contains("r.toml:1:17:") && e.contains("unknown aov `dpeth`"),
            "{e}"
        );
    }

    #[test]
    fn keyed_graphs_recompile_only_when_the_values_change() {
        let k = KeyedGraphs::new(
            vec![GraphSpec {
                path: None,
                sets: Vec::new(),
                binding: Binding::Default,
            }],
            PathBuf::from("."),
            BuildEnv::unrestricted().clone(),
        );
        let p = |v: &str| vec![(0, "lineWidth".to_string(), v.to_string())];
        let a = k.shading(&p("2")).unwrap();
        let b = k.shading(&p("2")).unwrap();
        let c = k.shading(&p("3")).unwrap();
        assert!(Arc::ptr_eq(&a, &b), "same values, same compiled graphs");
        assert!(!Arc::ptr_eq(&a, &c), "new values, recompiled");
    }
}
