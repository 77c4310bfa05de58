//! The frame loop of `render` and `swatch`: which frames this call renders (`--frames
//! A..B:STEP`, `--chunk I/N`), which of them are finished already (`--skip-existing`), and
//! where each goes (whole frames and their manifest, or one tile of each).
//!
//! The job — scene, compiled graphs, texture cache, BVH — is built once per process and
//! reused by every frame; what is redone per frame is listed in `docs/farm.md`.

use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::time::Instant;

use crate::budget::{check, Limit};
use crate::eval::ServiceSet;
use crate::io::{policy, write_atomic, IoError};
use crate::job::manifest::{self, Entry, Inputs, Manifest, Output};
use crate::job::merge::{tile_path, write_exr_tile, write_png_tile};
use crate::job::output::{write_exr, write_png};
use crate::job::recipe::Job;
use crate::lines::{svg, Stroke};
use crate::render::split::{FrameRange, Slice};
use crate::render::{Image, MaterialTextures};
use crate::texture::TextureCache;

use super::exit::usage;
use super::render::{
    code_of, frame_path, frames_flag, job_of, slice_flag, ProgressBar, RenderArgs,
};

/// What one call renders, read from the job and the flags.
struct Plan {
    /// The whole sequence (`None`: one still at `--time`).
    sequence: Option<FrameRange>,
    /// The positions of the sequence this call renders.
    share: std::ops::Range<u64>,
    chunk: Option<Slice>,
    tile: Option<Slice>,
}

/// The manifest of a sequence and the inputs its frames are rendered from.
struct Record {
    path: PathBuf,
    dir: PathBuf,
    inputs: Inputs,
    key: String,
}

/// `shadetree render SCENE [flags]`.
pub fn render(scene: &Path, args: &RenderArgs) -> u8 {
    match job_of(scene, args) {
        Ok(job) => run(&job, args, "render"),
        Err(c) => c,
    }
}

/// Renders the frames of `job` this call asks for and writes their outputs; `command` names
/// the command in the inputs' digest. Returns the exit code.
pub(crate) fn run(job: &Job, args: &RenderArgs, command: &str) -> u8 {
    match run_plan(job, args, command) {
        Ok(()) => 0,
        Err(code) => code,
    }
}

fn run_plan(job: &Job, args: &RenderArgs, command: &str) -> Result<(), u8> {
    if job.output.is_none() && job.exr.is_none() {
        return Err(usage("no output: give -o OUT.png and/or --exr OUT.exr"));
    }
    super::limits::check_job(job, args.time)?;
    make_output_folders(job)?;
    let plan = plan(job, args)?;
    for w in job.scene.warnings.iter().filter(|_| !args.quiet) {
        eprintln!("warning: {w}");
    }
    let mut frames: Vec<Option<i64>> = match plan.sequence {
        Some(seq) => seq.frames(plan.share.clone()).map(Some).collect(),
        None => vec![None],
    };
    if let Some(c) = plan.chunk.filter(|_| frames.is_empty()) {
        if !args.quiet {
            eprintln!("note: chunk {c} of this sequence holds no frame; nothing to do");
        }
        return Ok(());
    }
    let cache = TextureCache::new();
    let record = match (plan.sequence, plan.tile) {
        (Some(_), None) => Some(record(job, args, command, &cache)?),
        _ => None,
    };
    if let (true, Some(r)) = (args.skip_existing, &record) {
        frames = unfinished(job, r, frames, args.quiet)?;
    }
    // Each frame's files are checked as they are written too; checked here, a symlink or a
    // folder in a frame's place stops the call before its first frame.
    for &number in &frames {
        let svg = svg_of(job, &plan, number);
        for p in outputs_of(job, &plan, number)
            .into_iter()
            .chain([svg])
            .flatten()
        {
            policy::check_output(&p).map_err(usage)?;
        }
    }
    for number in frames {
        one_frame(job, args, &plan, record.as_ref(), number, &cache)?;
    }
    Ok(())
}

/// Makes the missing folders of `-o` and `--exr` (as `mkdir -p`), so a render into
/// `renders/still.png` works on a fresh checkout. A folder that names the frame (`####`) is
/// left to fail at its first frame: one folder per frame is not made silently.
fn make_output_folders(job: &Job) -> Result<(), u8> {
    for p in [&job.output, &job.exr, &job.svg].into_iter().flatten() {
        let Some(dir) = p.parent().filter(|d| !d.as_os_str().is_empty()) else {
            continue;
        };
        if dir.exists() || dir.to_string_lossy().contains("####") {
            continue;
        }
        std::fs::create_dir_all(dir).map_err(|e| {
            usage(format!(
                "cannot make the output folder `{}`: {e}",
                dir.display()
            ))
        })?;
    }
    Ok(())
}

/// The frame sequence of a job: `--frames`, else the recipe's `frames` unless `--time` asks
/// for a still; several frames need `####` in every output name.
pub(crate) fn sequence_of(job: &Job, args: &RenderArgs) -> Result<Option<FrameRange>, u8> {
    let sequence = match frames_flag(args)? {
        Some(f) => Some(f),
        None if args.time.is_some() => None,
        None => job.frames.map(|(a, b)| FrameRange::new(a, b)),
    };
    match sequence {
        Some(seq) if seq.count() > 1 => patterns(job, args, seq)?,
        _ => {}
    }
    Ok(sequence)
}

/// Reads the sequence, the chunk and the tile, and checks them against each other.
fn plan(job: &Job, args: &RenderArgs) -> Result<Plan, u8> {
    let sequence = sequence_of(job, args)?;
    let chunk = slice_flag(args.chunk.as_deref(), "--chunk")?;
    let tile = slice_flag(args.tile.as_deref(), "--tile")?;
    let Some(seq) = sequence else {
        if args.chunk.is_some() || args.skip_existing {
            let flag = if args.chunk.is_some() {
                "--chunk"
            } else {
                "--skip-existing"
            };
            return Err(usage(format!(
                "{flag} works on a frame sequence: add --frames A..B"
            )));
        }
        return Ok(Plan {
            sequence,
            share: 0..1,
            chunk,
            tile,
        });
    };
    if tile.is_some() && args.skip_existing {
        return Err(usage(
            "--skip-existing works on whole frames; a tile of each frame is rendered anew",
        ));
    }
    let share = chunk.map_or(0..seq.count(), |c| c.of(seq.count()));
    let mut what = format!("frames {seq}");
    if let Some(c) = chunk {
        what.push_str(&format!(" chunk {c}"));
    }
    check(Limit::Frames, share.end - share.start, what).map_err(usage)?;
    Ok(Plan {
        sequence,
        share,
        chunk,
        tile,
    })
}

/// Several frames need `####` in every output name, else one file is written over and over.
fn patterns(job: &Job, args: &RenderArgs, seq: FrameRange) -> Result<(), u8> {
    let named = [
        (&job.output, args.output.is_some(), "-o", "output"),
        (&job.exr, args.exr.is_some(), "--exr", "exr"),
        (&job.svg, args.svg.is_some(), "--svg", "svg"),
    ];
    for (path, flag_given, flag, key) in named {
        let Some(p) = path.as_ref().filter(|p| !p.to_string_lossy().contains('#')) else {
            continue;
        };
        let by = if flag_given {
            flag.to_string()
        } else {
            format!("the recipe's `{key}`")
        };
        let hint = if args.frames.is_some() {
            String::new()
        } else {
            format!("; the recipe's frames are {seq}: give --frames N..N or --time T for one")
        };
        return Err(usage(format!(
            "{by} `{}`: several frames need `####` in the name (replaced by the frame number){hint}",
            p.display()
        )));
    }
    Ok(())
}

/// The manifest of the sequence and the digest of this job's inputs: every file read so far
/// (the material textures are loaded first so they count) and the flags that change pixels.
fn record(job: &Job, args: &RenderArgs, command: &str, cache: &TextureCache) -> Result<Record, u8> {
    // The textures the render will read: those of the services its graphs use.
    let services = job
        .shading
        .programs()
        .iter()
        .fold(ServiceSet::default(), |s, p| s.union(p.services));
    let _ = MaterialTextures::load(&job.scene.materials, services, cache, &mut Vec::new());
    let files = policy::files_read();
    let inputs = Inputs::collect(&settings_digest(args, command), &files).map_err(|e| {
        eprintln!("error: {e}");
        1
    })?;
    let pattern = job.output.as_ref().or(job.exr.as_ref());
    let path = manifest::manifest_path(pattern.map_or(Path::new("out"), |p| p.as_path()));
    let dir = policy::folder(&path);
    // The manifest names only files beside it (a file elsewhere would be a path it must refuse).
    let named = [(&job.output, "-o"), (&job.exr, "--exr")];
    for (p, flag) in named.iter().filter_map(|(p, f)| Some((p.as_ref()?, f))) {
        if !manifest::in_folder(p, &dir) {
            return Err(usage(format!(
                "{flag} `{}`: a sequence's frames lie beside its manifest `{}`; give -o and --exr one folder",
                p.display(),
                path.display()
            )));
        }
    }
    // A manifest this call could not update is reported before any frame is rendered.
    manifest::check_replaceable(&path).map_err(usage)?;
    Manifest::load(&path).map_err(|e| {
        eprintln!("error: {e}");
        1
    })?;
    Ok(Record {
        dir,
        path,
        key: inputs.key(),
        inputs,
    })
}

/// The digest of what decides the pixels besides the files: the program's version, the
/// command and its flags, less those that only say where, how fast or which frames.
fn settings_digest(args: &RenderArgs, command: &str) -> String {
    let mut a = args.clone();
    a.output = None;
    a.exr = None;
    a.frames = None;
    a.chunk = None;
    a.tile = None;
    a.skip_existing = false;
    a.threads = None;
    a.quiet = false;
    a.allow_path.clear();
    let version = env!("CARGO_PKG_VERSION");
    crate::io::digest::sha256(format!("shadetree {version}\n{command}\n{a:?}").as_bytes())
}

/// The frames of `frames` the manifest does not record as finished from these inputs.
fn unfinished(
    job: &Job,
    r: &Record,
    frames: Vec<Option<i64>>,
    quiet: bool,
) -> Result<Vec<Option<i64>>, u8> {
    let m = Manifest::load(&r.path).map_err(|e| {
        eprintln!("error: {e}");
        1
    })?;
    let total = frames.len();
    let rest: Vec<Option<i64>> = frames
        .into_iter()
        .filter(|n| {
            let n = n.unwrap_or(0);
            let want = [&job.output, &job.exr].map(|p| p.as_ref().map(|p| frame_path(p, n)));
            !m.complete(n, &r.key, [want[0].as_deref(), want[1].as_deref()], &r.dir)
        })
        .collect();
    if !quiet {
        eprintln!(
            "skip-existing: {} of {total} frames finished, rendering {}",
            total - rest.len(),
            rest.len()
        );
    }
    Ok(rest)
}

/// Renders one frame (or its tile), writes it and records it in the manifest.
fn one_frame(
    job: &Job,
    args: &RenderArgs,
    plan: &Plan,
    record: Option<&Record>,
    number: Option<i64>,
    cache: &TextureCache,
) -> Result<(), u8> {
    let time = args.time.unwrap_or(0.0);
    let (frame, t) = match number {
        Some(f) => (f as f32, f as f32 / job.fps),
        None => (time * job.fps, time),
    };
    let start = Instant::now();
    let bar = ProgressBar::new(args.quiet);
    let rendered = job.render_frame(
        frame,
        t,
        cache,
        &|done, total| bar.show(done, total),
        &AtomicBool::new(false),
    );
    bar.finish();
    let rendered = rendered.map_err(|e| {
        eprintln!("error: {e}");
        code_of(&e)
    })?;
    for w in rendered.warnings.iter().filter(|_| !args.quiet) {
        eprintln!("note: {w}");
    }
    let (png, exr) = write(job, args, plan, number, &rendered.image, start)?;
    write_svg(job, args, plan, number, &rendered.lines)?;
    let (Some(r), Some(n), Some(seq)) = (record, number, plan.sequence) else {
        return Ok(());
    };
    let failed = |e: &dyn std::fmt::Display| {
        eprintln!("error: {e}");
        3
    };
    let out = |p: &Option<PathBuf>| p.as_deref().map(|p| Output::of(p, &r.dir)).transpose();
    let entry = Entry {
        inputs: r.key.clone(),
        seconds: (start.elapsed().as_secs_f64() * 1000.0).round() / 1000.0,
        samples: job.settings.effective_spp(),
        bvh: rendered.bvh.name().to_string(),
        png: out(&png).map_err(|e| failed(&e))?,
        exr: out(&exr).map_err(|e| failed(&e))?,
    };
    manifest::record(&r.path, seq, &r.inputs, n, entry).map_err(|e| failed(&e))
}

/// The PNG and EXR names of a frame (or of its tile).
fn outputs_of(job: &Job, plan: &Plan, number: Option<i64>) -> [Option<PathBuf>; 2] {
    let name = |p: &Path| {
        let p = number.map_or_else(|| p.to_path_buf(), |n| frame_path(p, n));
        plan.tile.map_or(p.clone(), |t| tile_path(&p, t))
    };
    [
        job.output.as_deref().map(name),
        job.exr.as_deref().map(name),
    ]
}

/// The SVG name of a frame; none for a tile (a tile's lines are the whole frame's).
fn svg_of(job: &Job, plan: &Plan, number: Option<i64>) -> Option<PathBuf> {
    let p = job.svg.as_deref().filter(|_| plan.tile.is_none())?;
    Some(number.map_or_else(|| p.to_path_buf(), |n| frame_path(p, n)))
}

/// Writes a frame's visible strokes as SVG, when asked for.
fn write_svg(
    job: &Job,
    args: &RenderArgs,
    plan: &Plan,
    number: Option<i64>,
    lines: &[(String, Vec<Stroke>)],
) -> Result<(), u8> {
    let Some(p) = svg_of(job, plan, number) else {
        return Ok(());
    };
    let groups: Vec<svg::Group> = lines
        .iter()
        .map(|(name, strokes)| svg::Group { name, strokes })
        .collect();
    let doc = svg::write(job.settings.width, job.settings.height, &groups);
    write_atomic(&p, |w| w.write_all(doc.as_bytes())).map_err(|e| {
        eprintln!("error: {e}");
        3
    })?;
    if !args.quiet {
        eprintln!("wrote {}", p.display());
    }
    Ok(())
}

/// Writes a rendered frame (or tile) to its PNG and EXR names; returns them.
fn write(
    job: &Job,
    args: &RenderArgs,
    plan: &Plan,
    number: Option<i64>,
    image: &Image,
    start: Instant,
) -> Result<(Option<PathBuf>, Option<PathBuf>), u8> {
    let failed = |e: IoError| {
        eprintln!("error: {e}");
        3
    };
    let s = &job.settings;
    let whole = (s.width, s.height);
    let [png, exr] = outputs_of(job, plan, number);
    if let Some(p) = &png {
        let alpha = s.background.is_none();
        match s.window {
            Some(w) => write_png_tile(p, image, alpha, whole, w),
            None => write_png(p, image, alpha),
        }
        .map_err(failed)?;
        if !args.quiet {
            let secs = start.elapsed().as_secs_f32();
            eprintln!("wrote {} ({secs:.2} s)", p.display());
        }
    }
    if let Some(p) = &exr {
        match s.window {
            Some(w) => write_exr_tile(p, image, whole, w),
            None => write_exr(p, image),
        }
        .map_err(failed)?;
        if !args.quiet {
            eprintln!("wrote {}", p.display());
        }
    }
    Ok((png, exr))
}
