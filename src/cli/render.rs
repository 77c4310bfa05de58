//! `shadetree render SCENE -o OUT.png [flags]`: SCENE is a .gltf/.glb or a recipe .toml.
//!
//! Flags override the recipe. `--frames A..B[:STEP]` renders frames A to B inclusive (time =
//! frame / fps) into outputs whose `####` is replaced by the zero-padded frame number;
//! `--chunk`, `--skip-existing` and `--tile` split the work. This file reads the flags into a
//! job and a request; the frame loop that runs them is the job's (`crate::job`).

use std::path::{Path, PathBuf};

use super::exit::{bad_usage, CliError};
use super::flags::{PathArgs, SetArgs, SizeArgs};
use crate::job::{recipe_outputs, FrameRange, Job, Open, Request, Slice};
use crate::render::Aov;
use crate::scene::{CameraChoice, CameraSelect};

/// Flags of `render` (and the shared part of `swatch`).
#[derive(clap::Args, Clone, Debug, Default)]
pub struct RenderArgs {
    /// Output PNG (8-bit sRGB beauty); `####` is replaced by the frame number
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// One .shade graph for every material (default: the recipe's, else the built-in toon)
    #[arg(long)]
    pub graph: Option<PathBuf>,
    #[command(flatten)]
    pub sets: SetArgs,
    #[command(flatten)]
    pub paths: PathArgs,
    #[command(flatten)]
    pub size: SizeArgs,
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

/// `--frames`, read.
pub(crate) fn frames_flag(args: &RenderArgs) -> Result<Option<FrameRange>, CliError> {
    args.frames
        .as_deref()
        .map(FrameRange::parse)
        .transpose()
        .map_err(|e| bad_usage(format!("--frames {e}")))
}

/// A `I/N` flag, read.
pub(crate) fn slice_flag(text: Option<&str>, flag: &str) -> Result<Option<Slice>, CliError> {
    text.map(Slice::parse)
        .transpose()
        .map_err(|e| bad_usage(format!("{flag} {e}")))
}

/// What `command` asks of its job: the frames, chunk, tile and the settings digest.
pub(crate) fn request(args: &RenderArgs, command: &str) -> Result<Request, CliError> {
    Ok(Request {
        time: args.time,
        frames: frames_flag(args)?,
        chunk: slice_flag(args.chunk.as_deref(), "--chunk")?,
        tile: slice_flag(args.tile.as_deref(), "--tile")?,
        skip_existing: args.skip_existing,
        named: [
            args.output.is_some(),
            args.exr.is_some(),
            args.svg.is_some(),
        ],
        settings: settings_digest(args, command),
    })
}

/// The digest of what decides the pixels besides the files: the program's version, the
/// command and its flags, less those that only say where, how fast or which frames. Written
/// out flag by flag (as the flags' debug text was when each was its own field), so a
/// sequence's manifest keeps its key however the flags are grouped.
fn settings_digest(a: &RenderArgs, command: &str) -> String {
    let flags = format!(
        "RenderArgs {{ output: None, graph: {:?}, set: {:?}, allow_path: [], width: {:?}, \
         height: {:?}, spp: {:?}, seed: {:?}, threads: None, camera: {:?}, exr: None, \
         svg: {:?}, aov: {:?}, time: {:?}, frames: None, chunk: None, skip_existing: false, \
         tile: None, fps: {:?}, depth: {:?}, background: {:?}, quiet: false }}",
        a.graph,
        a.sets.set,
        a.size.width,
        a.size.height,
        a.size.spp,
        a.seed,
        a.camera,
        a.svg,
        a.aov,
        a.time,
        a.fps,
        a.depth,
        a.background,
    );
    let version = env!("CARGO_PKG_VERSION");
    crate::io::sha256(format!("shadetree {version}\n{command}\n{flags}").as_bytes())
}

/// Applies the command-line flags over a job's settings.
pub(crate) fn apply_flags(job: &mut Job, args: &RenderArgs) -> Result<(), CliError> {
    let s = &mut job.settings;
    if let Some(v) = args.size.width {
        s.width = v;
    }
    if let Some(v) = args.size.height {
        s.height = v;
    }
    if let Some(v) = args.size.spp {
        s.spp = v;
    }
    if let Some(v) = args.seed {
        s.seed = v;
    }
    if let Some(v) = args.depth {
        s.max_depth = v;
    }
    if args.threads == Some(0) {
        return Err(bad_usage("--threads must be at least 1"));
    }
    s.threads = args.threads.or(s.threads);
    if s.width == 0 || s.height == 0 {
        return Err(bad_usage("--width and --height must be at least 1"));
    }
    if let Some(bg) = &args.background {
        let v = crate::types::parse_literal(bg, Some(crate::types::Type::Color))
            .map_err(|e| bad_usage(format!("--background: {e}")))?;
        let r = v
            .to_register()
            .ok_or_else(|| bad_usage("--background takes a colour"))?;
        s.background = Some(r.truncate());
    }
    for a in &args.aov {
        let aov = Aov::from_name(a.trim()).ok_or_else(|| {
            bad_usage(format!(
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
        return Err(bad_usage(
            "--time and --frames both set the scene time; give one (frame N is at N / fps seconds)",
        ));
    }
    if let Some(f) = frames_flag(args)? {
        job.frames = Some((f.first, f.last));
    }
    if let Some(fps) = args.fps {
        if fps.is_nan() || fps <= 0.0 {
            return Err(bad_usage("--fps must be positive"));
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
        return Err(bad_usage(
            "--aov layers are written to the EXR: add --exr OUT.exr",
        ));
    }
    tile_flag(job, args)
}

/// `--tile I/N`: only that band of rows is rendered.
fn tile_flag(job: &mut Job, args: &RenderArgs) -> Result<(), CliError> {
    if let Some(t) = slice_flag(args.tile.as_deref(), "--tile")? {
        let (w, h) = (job.settings.width, job.settings.height);
        let band = t.band(w, h).ok_or_else(|| {
            bad_usage(format!(
                "--tile {t}: a frame {h} rows high splits into at most {h} bands"
            ))
        })?;
        job.settings.window = Some(band);
    }
    Ok(())
}

/// The job `render SCENE [flags]` runs: the scene and graphs loaded, the flags applied.
pub(crate) fn job_of(scene: &Path, args: &RenderArgs) -> Result<Job, CliError> {
    let sets = args.sets.pairs()?;
    let env = args.paths.env(args.graph.as_deref(), scene);
    let open = Open {
        scene,
        graph: args.graph.as_deref(),
        sets: &sets,
        env: &env,
    };
    let mut job = Job::open(&open)?;
    if open.is_recipe() {
        let overridden = [args.output.is_some(), args.exr.is_some()];
        recipe_outputs(scene, &job, overridden)?;
    }
    apply_flags(&mut job, args)?;
    Ok(job)
}
