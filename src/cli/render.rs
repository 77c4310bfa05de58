//! `shadetree render SCENE -o OUT.png [flags]`: SCENE is a .gltf/.glb or a recipe .toml.
//!
//! Flags override the recipe. `--frames A..B[:STEP]` renders frames A to B inclusive (time =
//! frame / fps) into outputs whose `####` is replaced by the zero-padded frame number;
//! `--chunk`, `--skip-existing` and `--tile` split the work. This file reads the flags and
//! builds the job; the frame loop that runs it is `frames.rs`.

use super::exit::{input, usage};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use crate::job::recipe::{Job, KeyedGraphs};
use crate::nodes::BuildEnv;
use crate::render::split::{FrameRange, Slice, Window};
use crate::render::{load_graph, Aov, RenderError, RenderSettings, Shading};
use crate::scene::recipe::{Binding, GraphSpec, Target};
use crate::scene::{CameraChoice, CameraSelect, Scene};

/// Flags of `render` (and the shared part of `swatch`).
#[derive(clap::Args, Clone, Debug, Default)]
pub struct RenderArgs {
    /// Output PNG (8-bit sRGB beauty); `####` is replaced by the frame number
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// One .shade graph for every material (default: the recipe's, else the built-in toon)
    #[arg(long)]
    pub graph: Option<PathBuf>,
    /// Override a graph parameter: NAME=VALUE (a relative texture file resolves against the
    /// working folder)
    #[arg(long = "set", value_name = "PARAM=VALUE")]
    pub set: Vec<String>,
    /// Let graphs read textures under DIR too
    #[arg(long = "allow-path", value_name = "DIR")]
    pub allow_path: Vec<PathBuf>,
    /// Image width in pixels (default: the recipe's, else 640)
    #[arg(long)]
    pub width: Option<u32>,
    /// Image height in pixels (default: the recipe's, else 480)
    #[arg(long)]
    pub height: Option<u32>,
    /// Samples per pixel (rounded to a perfect square)
    #[arg(long)]
    pub spp: Option<u32>,
    /// Sampling seed: the same seed gives the same bytes (default: the recipe's, else 0)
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
    /// Also write the visible strokes of the graphs' `strokes(...)` as SVG, one group per
    /// line style (`####` in the name for --frames)
    #[arg(long)]
    pub svg: Option<PathBuf>,
    /// Extra EXR layers: depth, normal, objectid, luminance, shadow, ao
    #[arg(long, value_delimiter = ',')]
    pub aov: Vec<String>,
    /// Scene time in seconds (animations)
    #[arg(long)]
    pub time: Option<f32>,
    /// Frame range A..B (inclusive) at --fps; A..B:STEP renders every STEP-th frame
    #[arg(long, value_name = "A..B[:STEP]")]
    pub frames: Option<String>,
    /// Render only the I-th of N equal contiguous slices of the frames (1-based, e.g. a
    /// scheduler's array index); any split gives the same bytes
    #[arg(long, value_name = "I/N")]
    pub chunk: Option<String>,
    /// Skip frames the sequence's manifest (OUT.frames.json) records as finished from the
    /// same inputs, with their files intact
    #[arg(long)]
    pub skip_existing: bool,
    /// Render only the I-th of N horizontal bands of the frame, to OUT.tileIofN.png/.exr
    /// (`shadetree merge` joins them)
    #[arg(long, value_name = "I/N")]
    pub tile: Option<String>,
    /// Frames per second of --frames: frame F is at time F / fps (default: the recipe's, else 24)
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

/// Exit code of an error met while rendering: bad input 1, anything else a render failure 3.
pub(crate) fn code_of(e: &RenderError) -> u8 {
    match e {
        RenderError::Scene(_) | RenderError::Graph { .. } | RenderError::Recipe(_) => 1,
        RenderError::Settings(_) | RenderError::Io(_) | RenderError::Cancelled => 3,
        RenderError::Budget(_) => 2,
    }
}

/// `--frames`, read.
pub(crate) fn frames_flag(args: &RenderArgs) -> Result<Option<FrameRange>, u8> {
    args.frames
        .as_deref()
        .map(FrameRange::parse)
        .transpose()
        .map_err(|e| usage(format!("--frames {e}")))
}

/// A `I/N` flag, read.
pub(crate) fn slice_flag(text: Option<&str>, flag: &str) -> Result<Option<Slice>, u8> {
    text.map(Slice::parse)
        .transpose()
        .map_err(|e| usage(format!("{flag} {e}")))
}

/// `A..B` with A <= B (the `composite` command's frames, without a step).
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
    if let Some(f) = frames_flag(args)? {
        job.frames = Some((f.first, f.last));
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
    if args.svg.is_some() {
        job.svg = args.svg.clone();
    }
    if !args.aov.is_empty() && job.exr.is_none() {
        return Err(usage(
            "--aov layers are written to the EXR: add --exr OUT.exr",
        ));
    }
    tile_flag(job, args)
}

/// `--tile I/N`: only that band of rows is rendered.
fn tile_flag(job: &mut Job, args: &RenderArgs) -> Result<(), u8> {
    if let Some(t) = slice_flag(args.tile.as_deref(), "--tile")? {
        let (w, h) = (job.settings.width, job.settings.height);
        let band = Window::band(t, w, h).ok_or_else(|| {
            usage(format!(
                "--tile {t}: a frame {h} rows high splits into at most {h} bands"
            ))
        })?;
        job.settings.window = Some(band);
    }
    Ok(())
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
pub(crate) struct ProgressBar(Option<indicatif::ProgressBar>);

impl ProgressBar {
    pub(crate) fn new(quiet: bool) -> ProgressBar {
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

    pub(crate) fn show(&self, done: u64, total: u64) {
        if let Some(b) = &self.0 {
            b.set_length(total);
            b.set_position(done);
        }
    }

    pub(crate) fn finish(&self) {
        if let Some(b) = &self.0 {
            b.finish_and_clear();
        }
    }
}

/// The job `render SCENE [flags]` runs: the scene and graphs loaded, the flags applied.
pub(crate) fn job_of(scene_path: &Path, args: &RenderArgs) -> Result<Job, u8> {
    let sets = sets(args)?;
    let env = env_for(args.graph.as_deref(), &args.allow_path, scene_path);
    let is_recipe = scene_path.extension().and_then(|e| e.to_str()) == Some("toml");
    let mut job = if is_recipe {
        let mut j = Job::from_recipe(scene_path, &env).map_err(|e| {
            eprintln!("error: {e}");
            code_of(&e)
        })?;
        if args.graph.is_none() && !sets.is_empty() {
            return Err(usage(
                "--set with a recipe needs --graph; to tune the recipe's own graphs, \
                 put the values in its `set = { ... }` tables",
            ));
        }
        if args.graph.is_some() {
            let p =
                load_graph(args.graph.as_deref(), &sets, Path::new("."), &env).map_err(input)?;
            j.shading = Shading::single(p);
            keyed_graph_flag(&mut j, args, &sets, &env)?;
        }
        j
    } else {
        let scene = Scene::load(scene_path).map_err(input)?;
        let program =
            load_graph(args.graph.as_deref(), &sets, Path::new("."), &env).map_err(input)?;
        Job::new(scene, Shading::single(program), RenderSettings::default())
    };
    if is_recipe {
        let overridden = [args.output.is_some(), args.exr.is_some()];
        super::limits::recipe_outputs(scene_path, &job, overridden)?;
    }
    apply_flags(&mut job, args)?;
    Ok(job)
}
