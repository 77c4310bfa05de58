//! `render`: a scene rendered by the library's job (as `shadetree render` opens and checks
//! it) into numpy arrays instead of files. The work runs on its own thread with the GIL
//! released; the calling thread wakes every few milliseconds to let Python handle signals
//! (Ctrl-C sets the job's cancel flag, then `KeyboardInterrupt` is raised again) and to hand
//! the tile progress to an optional callback, which cancels the render by returning true.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc::{self, RecvTimeoutError};
use std::time::{Duration, Instant};

use pyo3::prelude::*;
use pyo3::types::PyDict;

use shadetree::graph::folder_of;
use shadetree::job::{layer_channels, Job, Open};
use shadetree::nodes::BuildEnv;
use shadetree::render::{Aov, Image, Progress};
use shadetree::scene::{CameraChoice, CameraSelect};
use shadetree::texture::read_exr_layers;

use crate::arrays::{from_pixels, from_planes};
use crate::errors::Failure;
use crate::guard::{caught, Scope, ONE_CALL};

/// How often the calling thread looks at signals and progress while a render runs.
const POLL: Duration = Duration::from_millis(20);

/// What `render(...)` sets over the scene's own settings, as the CLI's flags do.
struct Overrides {
    width: Option<u32>,
    height: Option<u32>,
    spp: Option<u32>,
    seed: Option<u32>,
    threads: Option<usize>,
    camera: Option<String>,
    aovs: Vec<String>,
}

impl Overrides {
    /// Applied with the messages of `shadetree render`'s flags.
    fn apply(&self, job: &mut Job) -> Result<(), Failure> {
        let usage = |m: &str| Failure::Usage(m.to_string());
        let s = &mut job.settings;
        s.width = self.width.unwrap_or(s.width);
        s.height = self.height.unwrap_or(s.height);
        s.spp = self.spp.unwrap_or(s.spp);
        s.seed = self.seed.unwrap_or(s.seed);
        if self.threads == Some(0) {
            return Err(usage("--threads must be at least 1"));
        }
        s.threads = self.threads.or(s.threads);
        if s.width == 0 || s.height == 0 {
            return Err(usage("--width and --height must be at least 1"));
        }
        for a in &self.aovs {
            let aov = Aov::from_name(a.trim()).ok_or_else(|| {
                Failure::Usage(format!(
                    "--aov: unknown `{a}`; known: depth, normal, objectid, luminance, shadow, ao"
                ))
            })?;
            if !s.aovs.contains(&aov) {
                s.aovs.push(aov);
            }
        }
        if let Some(c) = &self.camera {
            job.camera = CameraChoice::Scene(match c.parse::<usize>() {
                Ok(i) => CameraSelect::Index(i),
                Err(_) => CameraSelect::Name(c.clone()),
            });
        }
        // The arrays are the output: a recipe's own file names are neither checked nor written.
        job.output = None;
        job.exr = None;
        Ok(())
    }
}

/// The folders a render's graphs may read: the graph's, the scene's and `allow_paths`.
fn env_of(scene: &Path, graph: Option<&Path>, allow_paths: &[PathBuf]) -> BuildEnv {
    let roots = graph.map(folder_of).into_iter().chain([folder_of(scene)]);
    BuildEnv::allowing(roots.chain(allow_paths.iter().cloned()))
}

/// `render(scene, ...)`: a dict of arrays, the beauty under its output's name (`Ci`: (H, W,
/// 4) linear premultiplied RGBA) and every other layer (graph outputs, AOVs).
#[pyfunction]
#[pyo3(signature = (scene, graph = None, set = Vec::new(), width = None, height = None, spp = None, time = None, aovs = Vec::new(), seed = None, threads = None, camera = None, allow_paths = Vec::new(), no_limits = false, progress = None))]
#[allow(clippy::too_many_arguments)]
pub fn render<'py>(
    py: Python<'py>,
    scene: PathBuf,
    graph: Option<PathBuf>,
    set: Vec<(String, String)>,
    width: Option<u32>,
    height: Option<u32>,
    spp: Option<u32>,
    time: Option<f32>,
    aovs: Vec<String>,
    seed: Option<u32>,
    threads: Option<usize>,
    camera: Option<String>,
    allow_paths: Vec<PathBuf>,
    no_limits: bool,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let overrides = Overrides {
        width,
        height,
        spp,
        seed,
        threads,
        camera,
        aovs,
    };
    let scope = Scope {
        files: std::iter::once(scene.as_path())
            .chain(graph.as_deref())
            .collect(),
        allow_paths: &allow_paths,
        no_limits,
    };
    let image = cancellable(py, &scope, progress, |cancel, report| {
        let start = Instant::now();
        let image = render_job(
            &scene,
            graph.as_deref(),
            &set,
            &allow_paths,
            &overrides,
            time,
            cancel,
            report,
        );
        LIBRARY_NANOS.store(start.elapsed().as_nanos() as u64, Ordering::Relaxed);
        image
    })?;
    arrays_of(py, &image)
}

/// The library's part of [`render`]: the job opened as `shadetree render` opens it, the
/// overrides applied, the still rendered.
#[allow(clippy::too_many_arguments)]
fn render_job(
    scene: &Path,
    graph: Option<&Path>,
    set: &[(String, String)],
    allow_paths: &[PathBuf],
    overrides: &Overrides,
    time: Option<f32>,
    cancel: &AtomicBool,
    report: Progress<'_>,
) -> Result<Image, Failure> {
    let env = env_of(scene, graph, allow_paths);
    let open = Open {
        scene,
        graph,
        sets: set,
        env: &env,
    };
    let mut job = Job::open(&open)?;
    overrides.apply(&mut job)?;
    Ok(job.render_still(time, report, cancel)?.image)
}

/// How long the library took over the last [`render`] (job opened and rendered), in
/// nanoseconds: what the binding adds is the rest of the call.
static LIBRARY_NANOS: AtomicU64 = AtomicU64::new(0);

/// `_native.last_render_seconds()`: the library's own time in the last `render` call.
#[pyfunction]
pub fn last_render_seconds() -> f64 {
    LIBRARY_NANOS.load(Ordering::Relaxed) as f64 * 1e-9
}

fn arrays_of<'py>(py: Python<'py>, image: &Image) -> PyResult<Bound<'py, PyDict>> {
    let size = (image.width as usize, image.height as usize);
    let out = PyDict::new(py);
    out.set_item(&image.beauty_name, from_pixels(py, &image.beauty, 4, size))?;
    for l in image.layers.iter().filter(|l| l.name != image.beauty_name) {
        let channels = layer_channels(l).len();
        out.set_item(&l.name, from_pixels(py, &l.pixels, channels, size))?;
    }
    Ok(out)
}

/// Runs `work` on a thread of its own in `scope`, one call at a time, while this thread
/// (holding the GIL only between waits) handles signals and reports progress.
fn cancellable<T: Send>(
    py: Python<'_>,
    scope: &Scope<'_>,
    progress: Option<Py<PyAny>>,
    work: impl FnOnce(&AtomicBool, Progress<'_>) -> Result<T, Failure> + Send,
) -> Result<T, Failure> {
    let cancel = AtomicBool::new(false);
    let tiles = [AtomicU64::new(0), AtomicU64::new(0)];
    let mut stopped: Option<PyErr> = None;
    let result = py.allow_threads(|| {
        let _one = ONE_CALL.lock().unwrap_or_else(|e| e.into_inner());
        scope.install();
        let (tx, rx) = mpsc::channel();
        std::thread::scope(|s| {
            let (cancel, tiles) = (&cancel, &tiles);
            s.spawn(move || {
                let report = |done: u64, total: u64| {
                    tiles[0].store(done, Ordering::Relaxed);
                    tiles[1].store(total, Ordering::Relaxed);
                };
                let _ = tx.send(caught(|| work(cancel, &report)));
            });
            loop {
                match rx.recv_timeout(POLL) {
                    Ok(r) => return r,
                    Err(RecvTimeoutError::Disconnected) => {
                        return Err(Failure::Internal("the render thread ended".into()))
                    }
                    Err(RecvTimeoutError::Timeout) => {}
                }
                let done = tiles.each_ref().map(|t| t.load(Ordering::Relaxed));
                if stopped.is_some() {
                    continue;
                }
                Python::with_gil(|py| {
                    if let Err(e) = poll(py, progress.as_ref(), done) {
                        stopped = Some(e);
                        cancel.store(true, Ordering::Relaxed);
                    }
                });
            }
        })
    });
    match stopped {
        Some(e) => Err(Failure::Interrupted(e)),
        None => result,
    }
}

/// Lets Python handle signals, then hands the progress to the callback. An error (Ctrl-C's
/// `KeyboardInterrupt`, the callback's own) stops the render; so does a callback returning
/// true, which is reported as the renderer's cancellation.
fn poll(py: Python<'_>, progress: Option<&Py<PyAny>>, [done, total]: [u64; 2]) -> PyResult<()> {
    py.check_signals()?;
    let Some(cb) = progress else {
        return Ok(());
    };
    if cb.call1(py, (done, total))?.is_truthy(py)? {
        return Err(crate::errors::RenderError_::new_err(
            "the render was cancelled",
        ));
    }
    Ok(())
}

/// `read_exr(path)`: every layer of an EXR as [`render`] gives them (the beauty under its
/// part's name, `Ci` for shadetree's own files).
#[pyfunction]
#[pyo3(signature = (path, allow_paths = Vec::new()))]
pub fn read_exr<'py>(
    py: Python<'py>,
    path: PathBuf,
    allow_paths: Vec<PathBuf>,
) -> PyResult<Bound<'py, PyDict>> {
    let scope = Scope {
        files: vec![&path],
        allow_paths: &allow_paths,
        no_limits: false,
    };
    let exr = crate::guard::run(py, &scope, || {
        read_exr_layers(&path).map_err(|e| Failure::Input(e.to_string()))
    })?;
    let size = (exr.width as usize, exr.height as usize);
    let out = PyDict::new(py);
    for layer in &exr.layers {
        let mut channels: Vec<&(String, Vec<f32>)> = layer.channels.iter().collect();
        channels.sort_by_key(|(n, _)| rank(n));
        let planes: Vec<&[f32]> = channels.iter().map(|(_, v)| v.as_slice()).collect();
        out.set_item(&layer.name, from_planes(py, &planes, size))?;
    }
    Ok(out)
}

/// Channels in the order the renderer's pixels hold them (EXR stores them sorted by name).
fn rank(name: &str) -> usize {
    ["R", "G", "B", "A", "X", "Y", "Z"]
        .iter()
        .position(|&c| c == name)
        .unwrap_or(usize::MAX)
}
