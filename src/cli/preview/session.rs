//! One preview session: the command line's scene, the page's choices, and the render worker.
//! Every request (a file changed, a slider moved, a value picked) cancels the render in
//! progress and queues a new one; the worker skips to the newest request it has.

use std::collections::BTreeSet;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc::{channel, Receiver, Sender};
use std::sync::{Arc, Mutex};

use base64::Engine;
use serde_json::json;

use crate::graph::ViewKind;
use crate::render::RenderError;

use super::events::Hub;
use super::params::{preset_toml, to_json};
use super::passes::{self, Frame};
use super::scene::{prepare, Choice, Focus, Prepared, Spec};

/// One queued render: its generation and the flag a newer request sets.
pub struct Task {
    gen: u64,
    cancel: Arc<AtomicBool>,
}

/// Called with every file the latest load read (the watcher follows them).
pub type OnWatched = Box<dyn Fn(&[PathBuf]) + Send>;

pub struct Session {
    spec: Spec,
    pub hub: Hub,
    choice: Mutex<Choice>,
    focus: Mutex<Option<Focus>>,
    tasks: Mutex<Sender<Task>>,
    cancel: Mutex<Arc<AtomicBool>>,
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
            tasks: Mutex::new(tx),
            cancel: Mutex::new(Arc::new(AtomicBool::new(false))),
            gen: AtomicU64::new(0),
            written: Mutex::new(BTreeSet::new()),
        };
        (Arc::new(s), rx)
    }

    /// Cancels the render in progress and queues a new one.
    pub fn request(&self) {
        let gen = self.gen.fetch_add(1, Ordering::SeqCst) + 1;
        let fresh = Arc::new(AtomicBool::new(false));
        let old = std::mem::replace(&mut *lock(&self.cancel), fresh.clone());
        old.store(true, Ordering::SeqCst);
        let _ = lock(&self.tasks).send(Task { gen, cancel: fresh });
    }

    /// A parameter value from the page.
    pub fn set(&self, name: &str, value: &str) {
        lock(&self.choice).set(name, value);
        self.request();
    }

    /// Back to the command line's values.
    pub fn reset(&self) {
        lock(&self.choice).sets.clear();
        self.request();
    }

    /// Shows the value `name` (an output or `let` binding) instead of the beauty.
    pub fn view(&self, name: Option<String>) {
        lock(&self.choice).view = name;
        self.request();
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
        while let Ok(mut task) = tasks.recv() {
            while let Ok(newer) = tasks.try_recv() {
                task = newer;
            }
            if task.cancel.load(Ordering::SeqCst) {
                continue;
            }
            let choice = lock(&self.choice).clone();
            match prepare(&self.spec, &choice) {
                Err(f) => {
                    on_watched(&f.watched);
                    self.failure(task.gen, &f.text);
                }
                Ok(mut p) => {
                    on_watched(&p.watched());
                    self.render(&task, &mut p);
                    // The render read the material textures: watched from now on too.
                    on_watched(&p.watched());
                }
            }
        }
    }

    fn render(&self, task: &Task, p: &mut Prepared) {
        // The focus first: a page that saw the signature may save a preset from it at once.
        *lock(&self.focus) = Some(p.focus.clone());
        self.hub.signature(&signature(&p.focus));
        let view = p.focus.view.clone();
        let gen = task.gen;
        let mut send = |f: Frame| self.hub.frame(&frame_json(gen, &f, view.as_ref()));
        match passes::render(&mut p.job, view.as_ref(), &task.cancel, &mut send) {
            Ok(()) | Err(RenderError::Cancelled) => {}
            Err(e) => self.failure(gen, &format!("error: {e}")),
        }
    }

    fn failure(&self, gen: u64, text: &str) {
        eprintln!("{text}");
        self.hub.error(&json!({"gen": gen, "text": text}));
    }
}

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

fn signature(f: &Focus) -> serde_json::Value {
    let views: Vec<serde_json::Value> = f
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
    json!({
        "graph": f.path.as_ref().map(|p| p.display().to_string()),
        "params": to_json(&f.params),
        "views": views,
        "view": f.view.as_ref().map(|v| &v.0),
    })
}

fn frame_json(
    gen: u64,
    f: &Frame,
    view: Option<&(String, crate::types::Type)>,
) -> serde_json::Value {
    json!({
        "gen": gen,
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
