//! One preview session: the command line's scene, the page's choices, and the render worker.
//! Every request (a file changed, a control moved, a light or the camera dragged, the time
//! scrubbed) queues a render saying what changed; the worker skips to the newest request it
//! has, reloads from disk only when a file changed, and otherwise applies the change to the
//! loaded job in memory. A newer request does not throw away a one-sample pass already
//! started: that pass is shown, then the render stops (so a hand that keeps moving sees
//! images at the rate they render); a many-sample refinement is cancelled at once.

use std::collections::BTreeSet;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::mpsc::{channel, Receiver, Sender};
use std::sync::{Arc, Mutex};

use base64::Engine;
use serde_json::{json, Value as Json};

use crate::graph::ViewKind;
use crate::render::RenderError;
use crate::scene::recipe::Binding;
use crate::scene::SceneLight;

use super::clock::{self, Timing};
use super::edits::{self, CameraEdit, LightEdit};
use super::events::Hub;
use super::params::{preset_toml, to_json};
use super::passes::{self, Change, Frame, Reshader};
use super::scene::{prepare, Choice, Focus, Prepared, Spec};

/// One queued render: its generation, what changed, and its stop flags.
pub struct Task {
    gen: u64,
    change: Change,
    flags: Arc<Flags>,
}

/// How a render learns it is superseded: `cancel` stops it at the next tile; `superseded`
/// with a one-sample pass in progress lets that pass finish and be shown first.
#[derive(Default)]
struct Flags {
    cancel: AtomicBool,
    superseded: AtomicBool,
    /// Passes sent so far.
    sent: AtomicUsize,
    /// How many of the render's passes are one-sample passes (set when it starts).
    quick: AtomicUsize,
}

impl Flags {
    /// A newer request came: stop now, or after the one-sample pass in progress.
    fn supersede(&self) {
        self.superseded.store(true, Ordering::SeqCst);
        if self.sent.load(Ordering::SeqCst) >= self.quick.load(Ordering::SeqCst) {
            self.cancel.store(true, Ordering::SeqCst);
        }
    }

    /// A pass was sent: a superseded render stops here.
    fn sent_one(&self) {
        self.sent.fetch_add(1, Ordering::SeqCst);
        if self.superseded.load(Ordering::SeqCst) {
            self.cancel.store(true, Ordering::SeqCst);
        }
    }
}

/// Called with every file the latest load read (the watcher follows them).
pub type OnWatched = Box<dyn Fn(&[PathBuf]) + Send>;

pub struct Session {
    spec: Spec,
    pub hub: Hub,
    choice: Mutex<Choice>,
    focus: Mutex<Option<Focus>>,
    /// The scene's own lights as last loaded (what `/light` may name).
    lights: Mutex<Option<Vec<SceneLight>>>,
    timing: Mutex<Option<Timing>>,
    /// The day length (seconds) the time follows, when the clock runs.
    clock: Mutex<Option<f64>>,
    tasks: Mutex<Sender<Task>>,
    current: Mutex<Arc<Flags>>,
    gen: AtomicU64,
    /// The presets this session saved: the only existing files Save may replace.
    written: Mutex<BTreeSet<PathBuf>>,
}

/// What a preset's name ends with: Save writes nothing else.
const PRESET_SUFFIX: &str = ".preset.toml";
/// The longest preset file name saved.
const MAX_PRESET_NAME: usize = 128;

/// Why `file` is not a name Save writes: `NAME.preset.toml`, NAME a plain file name.
fn bad_preset_name(file: &str) -> Option<String> {
    let stem = file.strip_suffix(PRESET_SUFFIX).unwrap_or("");
    let plain = !stem.is_empty()
        && !stem.starts_with('.')
        && file.len() <= MAX_PRESET_NAME
        && stem
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'));
    (!plain).then(|| {
        format!(
            "`{}`: a preset is saved beside the graph as NAME{PRESET_SUFFIX}, NAME of letters, \
             digits, `_`, `-` and `.` (not first), at most {MAX_PRESET_NAME} bytes in all",
            crate::io::escape_line(file)
        )
    })
}

impl Session {
    /// A session and the receiving end of its render queue (for [`Session::work`]).
    pub fn new(spec: Spec) -> (Arc<Session>, Receiver<Task>) {
        let (tx, rx) = channel();
        let s = Session {
            spec,
            hub: Hub::default(),
            choice: Mutex::new(Choice::default()),
            focus: Mutex::new(None),
            lights: Mutex::new(None),
            timing: Mutex::new(None),
            clock: Mutex::new(None),
            tasks: Mutex::new(tx),
            current: Mutex::new(Arc::new(Flags::default())),
            gen: AtomicU64::new(0),
            written: Mutex::new(BTreeSet::new()),
        };
        (Arc::new(s), rx)
    }

    /// Supersedes the render in progress and queues a new one for `change`; returns its
    /// generation (the frames it renders carry it).
    pub fn request(&self, change: Change) -> u64 {
        let gen = self.gen.fetch_add(1, Ordering::SeqCst) + 1;
        let fresh = Arc::new(Flags::default());
        let old = std::mem::replace(&mut *lock(&self.current), fresh.clone());
        old.supersede();
        let _ = lock(&self.tasks).send(Task {
            gen,
            change,
            flags: fresh,
        });
        gen
    }

    /// A parameter value from the page, for the graph the controls drive.
    pub fn set(&self, name: &str, value: &str) -> u64 {
        let mut c = lock(&self.choice);
        let graph = self.focus_index(&c);
        c.set(graph, name, value);
        drop(c);
        self.request(Change::Params)
    }

    fn focus_index(&self, c: &Choice) -> usize {
        c.focus
            .or_else(|| lock(&self.focus).as_ref().map(|f| f.index))
            .unwrap_or(0)
    }

    /// Back to the command line's values.
    pub fn reset(&self) {
        lock(&self.choice).sets.clear();
        self.request(Change::Params);
    }

    /// Shows the value `name` (an output or `let` binding) instead of the beauty.
    pub fn view(&self, name: Option<String>) {
        lock(&self.choice).view = name;
        self.request(Change::Params);
    }

    /// The controls drive graph `index` of the scene's (see the signature's `graphs`).
    pub fn pick_graph(&self, index: usize) -> Result<(), String> {
        let count = lock(&self.focus).as_ref().map(|f| f.graphs.len());
        match count {
            None => return Err("no graph has loaded yet".into()),
            Some(n) if index >= n => {
                return Err(format!(
                    "no graph {index}: the scene has {n} (0 to {})",
                    n.saturating_sub(1)
                ))
            }
            Some(_) => {}
        }
        let mut c = lock(&self.choice);
        c.focus = Some(index);
        c.view = None;
        drop(c);
        self.request(Change::Params);
        Ok(())
    }

    /// Moves or turns a light of the scene (checked against its lights).
    pub fn light(&self, body: &Json) -> Result<(LightEdit, u64), String> {
        let lights = lock(&self.lights)
            .clone()
            .ok_or("the scene has not loaded yet")?;
        let e = edits::light_edit(body, &lights)?;
        lock(&self.choice).edits.light(e.clone());
        Ok((e, self.request(Change::Light)))
    }

    /// Sets the camera (`None`: back to the scene's, and its lights too: Reset view).
    pub fn camera(&self, edit: Option<CameraEdit>) -> u64 {
        let mut c = lock(&self.choice);
        c.edits.camera = edit;
        if edit.is_none() {
            c.edits.lights.clear();
        }
        drop(c);
        self.request(Change::Camera)
    }

    /// Shows frame `frame` (clamped to the animation's range).
    pub fn time(&self, frame: f64) -> Result<(f32, u64), String> {
        let t = (*lock(&self.timing)).ok_or("the scene has no animation to scrub")?;
        if !frame.is_finite() {
            return Err("`frame` must be a finite number".into());
        }
        let f = (frame as f32).clamp(t.first, t.last);
        lock(&self.choice).frame = Some(f);
        Ok((f, self.request(Change::Time)))
    }

    /// Runs the clock (the time follows the wall clock over a day of `day` seconds) or
    /// stops it (`None`).
    pub fn set_clock(&self, day: Option<f64>) {
        *lock(&self.clock) = day;
        self.tick();
    }

    /// The clock's frame now, if the clock runs and the scene is animated: the recipe's range
    /// is one day, and the wall clock (UTC) says how far into the day it is.
    fn clock_frame(&self) -> Option<f32> {
        let day = (*lock(&self.clock))?;
        let t = (*lock(&self.timing))?;
        let now = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .ok()?
            .as_secs_f64();
        Some(clock::frame_at(now, day, t))
    }

    /// Follows the clock: a new render when its frame moved enough to show.
    pub fn tick(&self) {
        let Some(f) = self.clock_frame() else {
            return;
        };
        let mut c = lock(&self.choice);
        if c.frame.is_some_and(|old| (old - f).abs() < clock::STEP) {
            return;
        }
        c.frame = Some(f);
        drop(c);
        self.request(Change::Time);
    }

    /// Writes the focus graph's current values as the preset `file` beside the graph;
    /// returns the path written or why not. Only a new file or a preset this session wrote
    /// is replaced: a page must not be able to overwrite the scene, a graph or a preset of
    /// the user's.
    pub fn write_preset(&self, file: &str) -> Result<PathBuf, String> {
        if let Some(why) = bad_preset_name(file) {
            return Err(why);
        }
        let focus = lock(&self.focus).clone().ok_or("no graph has loaded yet")?;
        let graph = focus
            .path
            .ok_or("the built-in graph has no file to name: start the preview with --graph")?;
        let name = graph.file_name().ok_or("the graph has no file name")?;
        let path = crate::graph::folder_of(&graph).join(file);
        let mut written = lock(&self.written);
        if path.symlink_metadata().is_ok() && !written.contains(&path) {
            return Err(format!(
                "`{}` exists and this preview did not write it; Save replaces only presets it \
                 saved itself: give a new name",
                path.display()
            ));
        }
        let text = preset_toml(std::path::Path::new(name), &focus.params);
        crate::io::write_atomic(&path, |w| w.write_all(text.as_bytes()))
            .map_err(|e| e.to_string())?;
        written.insert(path.clone());
        Ok(path)
    }

    /// The render worker: runs until the session's queue closes.
    pub fn work(&self, tasks: Receiver<Task>, on_watched: OnWatched) {
        let mut reshader = Reshader::default();
        let mut live: Option<Prepared> = None;
        // What changed since the last render began (the skipped requests' too).
        let mut pending: Option<Change> = None;
        while let Ok(mut task) = tasks.recv() {
            let mut change = task.change;
            while let Ok(newer) = tasks.try_recv() {
                change = change.max(newer.change);
                task = newer;
            }
            let change = pending.map_or(change, |p| p.max(change));
            if task.flags.cancel.load(Ordering::SeqCst) {
                pending = Some(change);
                continue;
            }
            pending = None;
            let choice = lock(&self.choice).clone();
            let change = match live.as_mut() {
                Some(p) if change != Change::Reload => match self.update(p, change, &choice) {
                    Ok(()) => change,
                    Err(text) => {
                        self.failure(task.gen, &text);
                        continue;
                    }
                },
                _ => Change::Reload,
            };
            if change == Change::Reload {
                live = match prepare(&self.spec, &choice) {
                    Err(f) => {
                        on_watched(&f.watched);
                        self.failure(task.gen, &f.text);
                        None
                    }
                    Ok(mut p) => {
                        on_watched(&p.watched());
                        self.loaded(&mut p, &choice);
                        Some(p)
                    }
                };
            }
            if let Some(p) = live.as_mut() {
                self.render(&task, change, p, &mut reshader);
                // The render read the material textures: watched from now on too.
                on_watched(&p.watched());
            }
        }
    }

    /// A fresh load: what the page may edit, and the frame shown.
    fn loaded(&self, p: &mut Prepared, choice: &Choice) {
        *lock(&self.lights) = Some(p.own_lights().to_vec());
        *lock(&self.timing) = timing(&p.job);
        p.job.settings.frame_number = choice.frame.unwrap_or(0.0);
    }

    /// `change` applied to the loaded job in memory.
    fn update(&self, p: &mut Prepared, change: Change, choice: &Choice) -> Result<(), String> {
        match change {
            Change::Params => p.shade(choice),
            Change::Light | Change::Camera => {
                p.edit(&choice.edits);
                Ok(())
            }
            Change::Time => {
                p.job.settings.frame_number = choice.frame.unwrap_or(0.0);
                Ok(())
            }
            Change::Reload => unreachable!("a reload loads afresh"),
        }
    }

    fn render(&self, task: &Task, change: Change, p: &mut Prepared, reshader: &mut Reshader) {
        // The focus first: a page that saw the signature may save a preset from it at once.
        let frame = p.job.settings.frame_number;
        let time = frame / p.job.fps.max(f32::MIN_POSITIVE);
        let focus = p.focus.clone();
        *lock(&self.focus) = Some(focus.clone());
        let posed = edits::posed(&p.job, frame, time);
        let timing = *lock(&self.timing);
        let clock = *lock(&self.clock);
        self.hub
            .signature(&signature(&focus, posed, timing, frame, clock));
        let view = p.focus.view.clone();
        let gen = task.gen;
        let flags = &task.flags;
        let quick = passes::passes(&p.job.settings)
            .iter()
            .filter(|(_, _, spp)| *spp == 1)
            .count();
        flags.quick.store(quick, Ordering::SeqCst);
        let mut send = |f: Frame| {
            self.hub
                .frame(&frame_json(gen, &f, view.as_ref(), change, frame));
            flags.sent_one();
        };
        match passes::render(
            &mut p.job,
            view.as_ref(),
            change,
            reshader,
            &flags.cancel,
            &mut send,
        ) {
            Ok(()) | Err(RenderError::Cancelled) => {}
            Err(e) => self.failure(gen, &format!("error: {e}")),
        }
    }

    fn failure(&self, gen: u64, text: &str) {
        eprintln!("{text}");
        self.hub.error(&json!({"gen": gen, "text": text}));
    }
}

/// The frames a job's animation spans: the recipe's range, else the scene's own animation
/// at the job's frame rate; `None` for a still.
fn timing(job: &crate::job::Job) -> Option<Timing> {
    let fps = job.fps;
    if !(fps.is_finite() && fps > 0.0) {
        return None;
    }
    let (first, last) = match job.frames {
        Some((a, b)) => (a as f32, b as f32),
        None => (0.0, (job.scene.duration() * fps).ceil()),
    };
    (last > first).then_some(Timing { first, last, fps })
}

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

fn signature(
    f: &Focus,
    posed: Json,
    timing: Option<Timing>,
    frame: f32,
    clock: Option<f64>,
) -> Json {
    let views: Vec<Json> = f
        .views
        .iter()
        .map(|v| {
            let kind = match v.kind {
                ViewKind::Output => "out",
                ViewKind::Binding => "let",
            };
            json!({"name": v.name, "type": v.ty.to_string(), "kind": kind})
        })
        .collect();
    let graphs: Vec<Json> = f
        .graphs
        .iter()
        .map(|(path, binding)| {
            let shades = match binding {
                Binding::Default => "everything else".to_string(),
                Binding::Material(m) => format!("material {m}"),
                Binding::Object(o) => format!("object {o}"),
            };
            let file = path.as_ref().map(|p| p.display().to_string());
            json!({"graph": file, "shades": shades})
        })
        .collect();
    json!({
        "graph": f.path.as_ref().map(|p| p.display().to_string()),
        "graphs": graphs,
        "focus": f.index,
        "params": to_json(&f.params),
        "views": views,
        "view": f.view.as_ref().map(|v| &v.0),
        "lights": posed["lights"],
        "camera": posed["camera"],
        "timing": timing.map(|t| json!({"first": t.first, "last": t.last, "fps": t.fps})),
        "frame": frame,
        "clock": clock,
    })
}

fn frame_json(
    gen: u64,
    f: &Frame,
    view: Option<&(String, crate::types::Type)>,
    change: Change,
    frame: f32,
) -> Json {
    json!({
        "gen": gen,
        "change": format!("{change:?}").to_lowercase(),
        "frame": frame,
        "pass": f.pass,
        "passes": f.passes,
        "width": f.width,
        "height": f.height,
        "full_width": f.full.0,
        "full_height": f.full.1,
        "spp": f.spp,
        "ms": (f.elapsed.as_secs_f64() * 1000.0 * 10.0).round() / 10.0,
        "view": view.map(|v| &v.0),
        "png": base64::engine::general_purpose::STANDARD.encode(&f.png),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_superseded_one_sample_pass_is_shown_then_the_render_stops() {
        let f = Flags::default();
        f.quick.store(2, Ordering::SeqCst);
        f.supersede();
        assert!(
            !f.cancel.load(Ordering::SeqCst),
            "the coarse pass in progress goes on"
        );
        f.sent_one();
        assert!(f.cancel.load(Ordering::SeqCst), "and stops once it is sent");
    }

    #[test]
    fn a_many_sample_pass_or_a_queued_render_is_cancelled_at_once() {
        let refining = Flags::default();
        refining.quick.store(2, Ordering::SeqCst);
        refining.sent_one();
        refining.sent_one();
        refining.supersede();
        assert!(refining.cancel.load(Ordering::SeqCst));
        let queued = Flags::default();
        queued.supersede();
        assert!(queued.cancel.load(Ordering::SeqCst));
    }

    #[test]
    fn skipped_changes_widen_to_the_largest() {
        assert_eq!(Change::Params.max(Change::Light), Change::Light);
        assert_eq!(Change::Camera.max(Change::Params), Change::Camera);
        assert_eq!(Change::Time.max(Change::Reload), Change::Reload);
    }
}
