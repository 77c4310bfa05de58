//! `shadetree render SCENE -o OUT.png [flags]`: SCENE is a .gltf/.glb or a recipe .toml.
//!
//! Flags override the recipe. `--frames A..B` renders frames A to B inclusive (time = frame /
//! fps) into outputs whose `####` is replaced by the zero-padded frame number; existing
//! frames are overwritten (re-running a range re-renders it).

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::nodes::BuildEnv;
use crate::render::output::{write_exr, write_png};
use crate::render::recipe::{Job, KeyedGraphs};
use crate::render::{load_graph, Aov, RenderError, RenderSettings, Shading};
use crate::scene::recipe::{Binding, GraphSpec, Target};
use crate::scene::{CameraChoice, CameraSelect, Scene};
use crate::texture::TextureCache;

/// Flags of `render` (and the shared part of `swatch`).
#[derive(clap::Args, Clone, Debug, Default)]
pub struct RenderArgs {
    /// Output PNG (8-bit sRGB beauty); `####` is replaced by the frame number
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// One .shade graph for every material (default: the recipe's, else the built-in toon)
    #[arg(long)]
    pub graph: Option<PathBuf>,
    /// Override a graph parameter: NAME=VALUE
    #[arg(long = "set", value_name = "PARAM=VALUE")]
    pub set: Vec<String>,
    /// Let graphs read textures under DIR too
    #[arg(long = "allow-path", value_name = "DIR")]
    pub allow_path: Vec<PathBuf>,
    #[arg(long)]
    pub width: Option<u32>,
    #[arg(long)]
    pub height: Option<u32>,
    /// Samples per pixel (rounded to a perfect square)
    #[arg(long)]
    pub spp: Option<u32>,
    #[arg(long)]
    pub seed: Option<u32>,
    /// Worker threads (default: every core); the image is identical for any count
    #[arg(long)]
    pub threads: Option<usize>,
    /// Camera by name or index (default: the first, else a framing camera)
    #[arg(long)]
    pub camera: Option<String>,
    /// Also write a linear EXR with every graph output and the AOVs
    #[arg(long)]
    pub exr: Option<PathBuf>,
    /// Extra EXR layers: depth, normal, objectid, luminance, shadow, ao
    #[arg(long, value_delimiter = ',')]
    pub aov: Vec<String>,
    /// Scene time in seconds (animations)
    #[arg(long)]
    pub time: Option<f32>,
    /// Frame range A..B (inclusive) at --fps
    #[arg(long)]
    pub frames: Option<String>,
    #[arg(long)]
    pub fps: Option<f32>,
    /// Reflection depth limit
    #[arg(long)]
    pub depth: Option<u32>,
    /// Background colour (e.g. "#ffffff" or "rgb(1,1,1)"); default transparent
    #[arg(long)]
    pub background: Option<String>,
    /// No progress bar or notes
    #[arg(short, long)]
    pub quiet: bool,
}

fn usage(msg: impl std::fmt::Display) -> u8 {
    eprintln!("error: {msg}");
    2
}

fn input(msg: impl std::fmt::Display) -> u8 {
    eprintln!("error: {msg}");
    1
}

/// Exit code of an error met while rendering: bad input 1, anything else a render failure 3.
fn code_of(e: &RenderError) -> u8 {
    match e {
        RenderError::Scene(_) | RenderError::Graph { .. } | RenderError::Recipe(_) => 1,
        RenderError::Settings(_) | RenderError::Io(_) | RenderError::Cancelled => 3,
        RenderError::Budget(_) => 2,
    }
}

pub(crate) fn parse_frames(s: &str) -> Option<(i64, i64)> {
    let (a, b) = s.split_once("..")?;
    let (a, b) = (a.trim().parse().ok()?, b.trim().parse().ok()?);
    (a <= b).then_some((a, b))
}

/// `path` with its run of `#` replaced by `frame`, zero-padded to the run's length.
pub fn frame_path(path: &Path, frame: i64) -> PathBuf {
    let s = path.to_string_lossy();
    let Some(start) = s.find('#') else {
        return path.to_path_buf();
    };
    let len = s[start..].chars().take_while(|&c| c == '#').count();
    let n = format!("{frame:0len$}");
    PathBuf::from(format!("{}{}{}", &s[..start], n, &s[start + len..]))
}

pub(crate) fn env_for(graph: Option<&Path>, extra: &[PathBuf], scene: &Path) -> BuildEnv {
    let folder = |p: &Path| match p.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let roots = graph
        .map(folder)
        .into_iter()
        .chain(std::iter::once(folder(scene)))
        .chain(extra.iter().cloned());
    BuildEnv::allowing(roots)
}

fn sets(args: &RenderArgs) -> Result<Vec<(String, String)>, u8> {
    args.set
        .iter()
        .map(|s| {
            s.split_once('=')
                .map(|(k, v)| (k.trim().to_string(), v.trim().to_string()))
                .ok_or_else(|| usage(format!("--set `{s}`: write NAME=VALUE")))
        })
        .collect()
}

/// Applies the command-line flags over a job's settings.
pub(crate) fn apply_flags(job: &mut Job, args: &RenderArgs) -> Result<(), u8> {
    let s = &mut job.settings;
    if let Some(v) = args.width {
        s.width = v;
    }
    if let Some(v) = args.height {
        s.height = v;
    }
    if let Some(v) = args.spp {
        s.spp = v;
    }
    if let Some(v) = args.seed {
        s.seed = v;
    }
    if let Some(v) = args.depth {
        s.max_depth = v;
    }
    if args.threads == Some(0) {
        return Err(usage("--threads must be at least 1"));
    }
    s.threads = args.threads.or(s.threads);
    if s.width == 0 || s.height == 0 {
        return Err(usage("--width and --height must be at least 1"));
    }
    if let Some(bg) = &args.background {
        let v = crate::types::parse_literal(bg, Some(crate::types::Type::Color))
            .map_err(|e| usage(format!("--background: {e}")))?;
        let r = v
            .to_register()
            .ok_or_else(|| usage("--background takes a colour"))?;
        s.background = Some(r.truncate());
    }
    for a in &args.aov {
        let aov = Aov::from_name(a.trim()).ok_or_else(|| {
            usage(format!(
                "--aov: unknown `{a}`; known: depth, normal, objectid, luminance, shadow, ao"
            ))
        })?;
        if !s.aovs.contains(&aov) {
            s.aovs.push(aov);
        }
    }
    if let Some(c) = &args.camera {
        job.camera = CameraChoice::Scene(match c.parse::<usize>() {
            Ok(i) => CameraSelect::Index(i),
            Err(_) => CameraSelect::Name(c.clone()),
        });
    }
    if args.frames.is_some() && args.time.is_some() {
        return Err(usage(
            "--time and --frames both set the scene time; give one (frame N is at N / fps seconds)",
        ));
    }
    if let Some(f) = &args.frames {
        job.frames = Some(
            parse_frames(f)
                .ok_or_else(|| usage(format!("--frames `{f}`: write A..B with A <= B")))?,
        );
    }
    if let Some(fps) = args.fps {
        if fps.is_nan() || fps <= 0.0 {
            return Err(usage("--fps must be positive"));
        }
        job.fps = fps;
    }
    if args.output.is_some() {
        job.output = args.output.clone();
    }
    if args.exr.is_some() {
        job.exr = args.exr.clone();
    }
    if !args.aov.is_empty() && job.exr.is_none() {
        return Err(usage(
            "--aov layers are written to the EXR: add --exr OUT.exr",
        ));
    }
    let outputs = [
        (args.output.as_deref(), "-o"),
        (args.exr.as_deref(), "--exr"),
    ];
    super::limits::frame_names(args.frames.as_deref(), outputs)
}

/// Renders every frame of `job` and writes its outputs. Returns the exit code.
pub(crate) fn run_job(job: &Job, time: Option<f32>, quiet: bool) -> u8 {
    if job.output.is_none() && job.exr.is_none() {
        return usage("no output: give -o OUT.png and/or --exr OUT.exr");
    }
    if let Err(c) = super::limits::check_job(job, time) {
        return c;
    }
    for w in job.scene.warnings.iter().filter(|_| !quiet) {
        eprintln!("warning: {w}");
    }
    let frames: Vec<(f32, f32, Option<i64>)> = match job.frames {
        Some((a, b)) => (a..=b)
            .map(|f| (f as f32, f as f32 / job.fps, Some(f)))
            .collect(),
        None => vec![(time.unwrap_or(0.0) * job.fps, time.unwrap_or(0.0), None)],
    };
    let cache = TextureCache::new();
    for (frame, t, number) in frames {
        let start = Instant::now();
        let bar = ProgressBar::new(quiet);
        let rendered = job.render(frame, t, &cache, &|done, total| bar.show(done, total));
        bar.finish();
        let (image, warnings) = match rendered {
            Ok(r) => r,
            Err(e) => {
                eprintln!("error: {e}");
                return code_of(&e);
            }
        };
        if !quiet {
            for w in &warnings {
                eprintln!("note: {w}");
            }
        }
        let name = |p: &Path| number.map_or_else(|| p.to_path_buf(), |n| frame_path(p, n));
        if let Some(png) = &job.output {
            let p = name(png);
            if let Err(e) = write_png(&p, &image, job.settings.background.is_none()) {
                eprintln!("error: {e}");
                return 3;
            }
            if !quiet {
                eprintln!(
                    "wrote {} ({:.2} s)",
                    p.display(),
                    start.elapsed().as_secs_f32()
                );
            }
        }
        if let Some(exr) = &job.exr {
            let p = name(exr);
            if let Err(e) = write_exr(&p, &image) {
                eprintln!("error: {e}");
                return 3;
            }
            if !quiet {
                eprintln!("wrote {}", p.display());
            }
        }
    }
    0
}

/// `--graph` replaces the recipe's graphs: keyed `param.NAME` tracks then key it, and a
/// track keying a graph it replaced is refused.
fn keyed_graph_flag(
    job: &mut Job,
    args: &RenderArgs,
    sets: &[(String, String)],
    env: &BuildEnv,
) -> Result<(), u8> {
    let Some(k) = &mut job.keyed else {
        return Ok(());
    };
    let replaced = job
        .tracks
        .iter()
        .any(|t| matches!(t.target, Target::Param { graph, .. } if graph > 0));
    if replaced {
        return Err(usage(
            "--graph replaces the recipe's graphs, but a param.WHO.NAME track keys one of them",
        ));
    }
    *k = KeyedGraphs::new(
        vec![GraphSpec {
            path: args.graph.clone(),
            sets: sets.to_vec(),
            binding: Binding::Default,
        }],
        PathBuf::from("."),
        env.clone(),
    );
    Ok(())
}

/// A tile progress bar on stderr, only when it is a terminal and not `--quiet`.
struct ProgressBar(Option<indicatif::ProgressBar>);

impl ProgressBar {
    fn new(quiet: bool) -> ProgressBar {
        ProgressBar((!quiet && std::io::stderr().is_terminal()).then(|| {
            let b = indicatif::ProgressBar::new(0);
            if let Ok(style) = indicatif::ProgressStyle::with_template(
                "{bar:40.cyan/blue} {pos}/{len} tiles  {elapsed_precise}  ETA {eta}",
            ) {
                b.set_style(style);
            }
            b
        }))
    }

    fn show(&self, done: u64, total: u64) {
        if let Some(b) = &self.0 {
            b.set_length(total);
            b.set_position(done);
        }
    }

    fn finish(&self) {
        if let Some(b) = &self.0 {
            b.finish_and_clear();
        }
    }
}

pub fn run(scene_path: &Path, args: &RenderArgs) -> u8 {
    let sets = match sets(args) {
        Ok(s) => s,
        Err(c) => return c,
    };
    let env = env_for(args.graph.as_deref(), &args.allow_path, scene_path);
    let is_recipe = scene_path.extension().and_then(|e| e.to_str()) == Some("toml");
    let mut job = if is_recipe {
        match Job::from_recipe(scene_path, &env) {
            Ok(mut j) => {
                if args.graph.is_none() && !sets.is_empty() {
                    return usage(
                        "--set with a recipe needs --graph; to tune the recipe's own graphs, \
                         put the values in its `set = { ... }` tables"
                            .to_string(),
                    );
                }
                if args.graph.is_some() {
                    match load_graph(args.graph.as_deref(), &sets, Path::new("."), &env) {
                        Ok(p) => j.shading = Shading::single(p),
                        Err(e) => return input(e),
                    }
                    if let Err(c) = keyed_graph_flag(&mut j, args, &sets, &env) {
                        return c;
                    }
                }
                j
            }
            Err(e) => {
                eprintln!("error: {e}");
                return code_of(&e);
            }
        }
    } else {
        let scene = match Scene::load(scene_path) {
            Ok(s) => s,
            Err(e) => return input(e),
        };
        let program = match load_graph(args.graph.as_deref(), &sets, Path::new("."), &env) {
            Ok(p) => p,
            Err(e) => return input(e),
        };
        Job::new(scene, Shading::single(program), RenderSettings::default())
    };
    if is_recipe {
        if let Err(c) = super::limits::recipe_outputs(
            scene_path,
            &job,
            [args.output.is_some(), args.exr.is_some()],
        ) {
            return c;
        }
    }
    if let Err(c) = apply_flags(&mut job, args) {
        return c;
    }
    run_job(&job, args.time, args.quiet)
}
