//! The frame loop of a job: which frames this call renders (a sequence `A..B:STEP`, a chunk
//! `I/N` of it), which of them are finished already (skip-existing), and where each goes
//! (whole frames and their manifest, or one tile of each).
//!
//! The job — scene, compiled graphs, texture cache, BVH — is built once per process and
//! reused by every frame; what is redone per frame is listed in `docs/farm.md`.

use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::time::Instant;

use crate::budget::{check, Limit};
use crate::eval::ServiceSet;
use crate::io::{self, write_atomic, IoError};
use crate::lines::{svg, Stroke};
use crate::render::{Image, MaterialTextures, Progress, RenderError};
use crate::texture::TextureCache;

use super::error::JobError;
use super::manifest::{self, Entry, Inputs, Manifest, Output};
use super::merge::{tile_path, write_exr_tile, write_png_tile};
use super::output::{frame_path, write_exr, write_png};
use super::recipe::{Job, Rendered};
use super::split::{FrameRange, Slice};

/// What one call asks of a job besides the job itself (a command's flags, read).
#[derive(Clone, Debug, Default)]
pub struct Request {
    /// A still's scene time in seconds (`--time`).
    pub time: Option<f32>,
    /// The sequence asked for (`--frames`), over the recipe's.
    pub frames: Option<FrameRange>,
    /// This call's share of the sequence (`--chunk`).
    pub chunk: Option<Slice>,
    /// The band of each frame this call renders (`--tile`).
    pub tile: Option<Slice>,
    /// Frames the manifest records as finished are not rendered again (`--skip-existing`).
    pub skip_existing: bool,
    /// Which of `-o`, `--exr` and `--svg` the command line named (messages say whose name
    /// is at fault).
    pub named: [bool; 3],
    /// The digest of what decides the pixels besides the files (the command and the flags
    /// that change pixels), for the manifest.
    pub settings: String,
}

/// Where a call's notes, warnings and progress go.
pub trait Report: Sync {
    /// A line for the user (a warning, a note, a file written).
    fn note(&self, line: &str);
    /// A frame starts; its tiles report to what this returns, finished when the frame is.
    fn frame(&self) -> Box<dyn FrameProgress + '_>;
}

/// The tiles of one frame as they finish.
pub trait FrameProgress: Sync {
    fn tiles(&self, done: u64, total: u64);
    fn finish(&self);
}

/// What one call renders, read from the job and the request.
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

/// One call of a job: the request and where its reports go.
struct Call<'a> {
    job: &'a Job,
    req: &'a Request,
    report: &'a dyn Report,
}

impl Job {
    /// Renders the frames `req` asks for and writes their outputs.
    pub fn run(&self, req: &Request, report: &dyn Report) -> Result<(), JobError> {
        let call = Call {
            job: self,
            req,
            report,
        };
        call.run()
    }

    /// Renders a still at `time` seconds (0 when `None`), checked as [`Job::run`] checks a
    /// job before it starts (budget, finite numbers), and returns it instead of writing it:
    /// for callers that keep the pixels (the Python module). Stops with
    /// [`RenderError::Cancelled`](crate::render::RenderError::Cancelled) once `cancel` is set.
    pub fn render_still(
        &self,
        time: Option<f32>,
        progress: Progress<'_>,
        cancel: &AtomicBool,
    ) -> Result<Rendered, JobError> {
        super::limits::check_job(self, time)?;
        let cache = TextureCache::new();
        let t = time.unwrap_or(0.0);
        Ok(self.render_numbered(None, t, &cache, progress, cancel)?)
    }

    /// Renders frame `number` of a sequence (at `number / fps` seconds), else the still at
    /// `time` seconds: each frame [`Job::run`] writes and each still [`Job::render_still`]
    /// returns.
    pub fn render_numbered(
        &self,
        number: Option<i64>,
        time: f32,
        cache: &TextureCache,
        progress: Progress<'_>,
        cancel: &AtomicBool,
    ) -> Result<Rendered, RenderError> {
        let (frame, t) = match number {
            Some(f) => (f as f32, f as f32 / self.fps),
            None => (time * self.fps, time),
        };
        self.render_frame(frame, t, cache, progress, cancel)
    }

    /// The frame sequence this job renders for `req`: the request's, else the recipe's
    /// `frames` unless a still's time is asked; several frames need `####` in every output
    /// name.
    pub fn sequence(&self, req: &Request) -> Result<Option<FrameRange>, JobError> {
        let sequence = match req.frames {
            Some(f) => Some(f),
            None if req.time.is_some() => None,
            None => self.frames.map(|(a, b)| FrameRange::new(a, b)),
        };
        match sequence {
            Some(seq) if seq.count() > 1 => patterns(self, req, seq)?,
            _ => {}
        }
        Ok(sequence)
    }
}

impl Call<'_> {
    fn note(&self, line: &str) {
        self.report.note(line);
    }

    fn run(&self) -> Result<(), JobError> {
        let (job, req) = (self.job, self.req);
        if job.output.is_none() && job.exr.is_none() {
            return Err(JobError::usage(
                "no output: give -o OUT.png and/or --exr OUT.exr",
            ));
        }
        super::limits::check_job(job, req.time)?;
        make_output_folders(job)?;
        let plan = plan(job, req)?;
        for w in &job.scene.warnings {
            self.note(&format!("warning: {w}"));
        }
        let mut frames: Vec<Option<i64>> = match plan.sequence {
            Some(seq) => seq.frames(plan.share.clone()).map(Some).collect(),
            None => vec![None],
        };
        if let Some(c) = plan.chunk.filter(|_| frames.is_empty()) {
            self.note(&format!(
                "note: chunk {c} of this sequence holds no frame; nothing to do"
            ));
            return Ok(());
        }
        let cache = TextureCache::new();
        let record = match (plan.sequence, plan.tile) {
            (Some(_), None) => Some(record(job, &cache, &req.settings)?),
            _ => None,
        };
        if let (true, Some(r)) = (req.skip_existing, &record) {
            frames = self.unfinished(r, frames)?;
        }
        // Each frame's files are checked as they are written too; checked here, a symlink or
        // a folder in a frame's place stops the call before its first frame.
        for &number in &frames {
            let svg = svg_of(job, &plan, number);
            for p in outputs_of(job, &plan, number)
                .into_iter()
                .chain([svg])
                .flatten()
            {
                io::check_output(&p).map_err(JobError::usage)?;
            }
        }
        for number in frames {
            self.one_frame(&plan, record.as_ref(), number, &cache)?;
        }
        Ok(())
    }

    /// The frames of `frames` the manifest does not record as finished from these inputs.
    fn unfinished(
        &self,
        r: &Record,
        frames: Vec<Option<i64>>,
    ) -> Result<Vec<Option<i64>>, JobError> {
        let job = self.job;
        let m = Manifest::load(&r.path).map_err(JobError::input)?;
        let total = frames.len();
        let rest: Vec<Option<i64>> = frames
            .into_iter()
            .filter(|n| {
                let n = n.unwrap_or(0);
                let want = [&job.output, &job.exr].map(|p| p.as_ref().map(|p| frame_path(p, n)));
                !m.complete(n, &r.key, [want[0].as_deref(), want[1].as_deref()], &r.dir)
            })
            .collect();
        self.note(&format!(
            "skip-existing: {} of {total} frames finished, rendering {}",
            total - rest.len(),
            rest.len()
        ));
        Ok(rest)
    }

    /// Renders one frame (or its tile), writes it and records it in the manifest.
    fn one_frame(
        &self,
        plan: &Plan,
        record: Option<&Record>,
        number: Option<i64>,
        cache: &TextureCache,
    ) -> Result<(), JobError> {
        let job = self.job;
        let time = self.req.time.unwrap_or(0.0);
        let start = Instant::now();
        let bar = self.report.frame();
        let rendered = job.render_numbered(
            number,
            time,
            cache,
            &|done, total| bar.tiles(done, total),
            &AtomicBool::new(false),
        );
        bar.finish();
        let rendered = rendered?;
        for w in &rendered.warnings {
            self.note(&format!("note: {w}"));
        }
        let (png, exr) = self.write(plan, number, &rendered.image, start)?;
        self.write_svg(plan, number, &rendered.lines)?;
        let (Some(r), Some(n), Some(seq)) = (record, number, plan.sequence) else {
            return Ok(());
        };
        let out = |p: &Option<PathBuf>| p.as_deref().map(|p| Output::of(p, &r.dir)).transpose();
        let entry = Entry {
            inputs: r.key.clone(),
            seconds: (start.elapsed().as_secs_f64() * 1000.0).round() / 1000.0,
            samples: job.settings.effective_spp(),
            bvh: rendered.bvh.name().to_string(),
            png: out(&png).map_err(JobError::failed)?,
            exr: out(&exr).map_err(JobError::failed)?,
        };
        manifest::record(&r.path, seq, &r.inputs, n, entry).map_err(JobError::failed)
    }

    /// Writes a frame's visible strokes as SVG, when asked for.
    fn write_svg(
        &self,
        plan: &Plan,
        number: Option<i64>,
        lines: &[(String, Vec<Stroke>)],
    ) -> Result<(), JobError> {
        let job = self.job;
        let Some(p) = svg_of(job, plan, number) else {
            return Ok(());
        };
        let groups: Vec<svg::Group> = lines
            .iter()
            .map(|(name, strokes)| svg::Group { name, strokes })
            .collect();
        let doc = svg::write(job.settings.width, job.settings.height, &groups);
        write_atomic(&p, |w| w.write_all(doc.as_bytes())).map_err(JobError::failed)?;
        self.note(&format!("wrote {}", p.display()));
        Ok(())
    }

    /// Writes a rendered frame (or tile) to its PNG and EXR names; returns them.
    fn write(
        &self,
        plan: &Plan,
        number: Option<i64>,
        image: &Image,
        start: Instant,
    ) -> Result<(Option<PathBuf>, Option<PathBuf>), JobError> {
        let job = self.job;
        let failed = |e: IoError| JobError::failed(e);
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
            let secs = start.elapsed().as_secs_f32();
            self.note(&format!("wrote {} ({secs:.2} s)", p.display()));
        }
        if let Some(p) = &exr {
            match s.window {
                Some(w) => write_exr_tile(p, image, whole, w),
                None => write_exr(p, image),
            }
            .map_err(failed)?;
            self.note(&format!("wrote {}", p.display()));
        }
        Ok((png, exr))
    }
}

/// Makes the missing folders of the outputs (as `mkdir -p`), so a render into
/// `renders/still.png` works on a fresh checkout. A folder that names the frame (`####`) is
/// left to fail at its first frame: one folder per frame is not made silently.
fn make_output_folders(job: &Job) -> Result<(), JobError> {
    for p in [&job.output, &job.exr, &job.svg].into_iter().flatten() {
        let Some(dir) = p.parent().filter(|d| !d.as_os_str().is_empty()) else {
            continue;
        };
        if dir.exists() || dir.to_string_lossy().contains("####") {
            continue;
        }
        std::fs::create_dir_all(dir).map_err(|e| {
            JobError::usage(format!(
                "cannot make the output folder `{}`: {e}",
                dir.display()
            ))
        })?;
    }
    Ok(())
}

/// Reads the sequence, the chunk and the tile, and checks them against each other.
fn plan(job: &Job, req: &Request) -> Result<Plan, JobError> {
    let sequence = job.sequence(req)?;
    let (chunk, tile) = (req.chunk, req.tile);
    let Some(seq) = sequence else {
        if chunk.is_some() || req.skip_existing {
            let flag = if chunk.is_some() {
                "--chunk"
            } else {
                "--skip-existing"
            };
            return Err(JobError::usage(format!(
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
    if tile.is_some() && req.skip_existing {
        return Err(JobError::usage(
            "--skip-existing works on whole frames; a tile of each frame is rendered anew",
        ));
    }
    let share = chunk.map_or(0..seq.count(), |c| c.of(seq.count()));
    let mut what = format!("frames {seq}");
    if let Some(c) = chunk {
        what.push_str(&format!(" chunk {c}"));
    }
    check(Limit::Frames, share.end - share.start, what).map_err(JobError::budget)?;
    Ok(Plan {
        sequence,
        share,
        chunk,
        tile,
    })
}

/// Several frames need `####` in every output name, else one file is written over and over.
fn patterns(job: &Job, req: &Request, seq: FrameRange) -> Result<(), JobError> {
    let named = [
        (&job.output, req.named[0], "-o", "output"),
        (&job.exr, req.named[1], "--exr", "exr"),
        (&job.svg, req.named[2], "--svg", "svg"),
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
        let hint = if req.frames.is_some() {
            String::new()
        } else {
            format!("; the recipe's frames are {seq}: give --frames N..N or --time T for one")
        };
        return Err(JobError::usage(format!(
            "{by} `{}`: several frames need `####` in the name (replaced by the frame number){hint}",
            p.display()
        )));
    }
    Ok(())
}

/// The manifest of the sequence and the digest of this job's inputs: every file the job read
/// so far (the material textures are loaded first so they count) and `settings`, the digest of
/// what else decides the pixels.
fn record(job: &Job, cache: &TextureCache, settings: &str) -> Result<Record, JobError> {
    // The textures the render will read: those of the services its graphs use.
    let services = job
        .shading
        .programs()
        .iter()
        .fold(ServiceSet::default(), |s, p| s.union(p.services));
    let _ = MaterialTextures::load(&job.scene.materials, services, cache, &mut Vec::new());
    let files = job.reads.files();
    let inputs = Inputs::collect(settings, &files).map_err(JobError::input)?;
    let pattern = job.output.as_ref().or(job.exr.as_ref());
    let path = manifest::manifest_path(pattern.map_or(Path::new("out"), |p| p.as_path()));
    let dir = io::folder(&path);
    // The manifest names only files beside it (a file elsewhere would be a path it must refuse).
    let named = [(&job.output, "-o"), (&job.exr, "--exr")];
    for (p, flag) in named.iter().filter_map(|(p, f)| Some((p.as_ref()?, f))) {
        if !manifest::in_folder(p, &dir) {
            return Err(JobError::usage(format!(
                "{flag} `{}`: a sequence's frames lie beside its manifest `{}`; give -o and --exr one folder",
                p.display(),
                path.display()
            )));
        }
    }
    // A manifest this call could not update is reported before any frame is rendered.
    manifest::check_replaceable(&path).map_err(JobError::usage)?;
    Manifest::load(&path).map_err(JobError::input)?;
    Ok(Record {
        dir,
        path,
        key: inputs.key(),
        inputs,
    })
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
