//! Watching the files a render read. Their folders are watched (editors save by writing a
//! new file and renaming it over the old, which a watch on the file itself would lose), and
//! an event counts when it names one of the files. Events are debounced: a save that writes
//! several times re-renders once, when the folder has been quiet for a moment.

use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{channel, Receiver, RecvTimeoutError};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use notify::{RecursiveMode, Watcher};

/// Quiet time after the last event before a re-render.
const DEBOUNCE: Duration = Duration::from_millis(40);

#[derive(Default)]
struct Watched {
    files: HashSet<PathBuf>,
    folders: HashSet<PathBuf>,
}

/// The watcher; [`Watch::follow`] sets the files, and `changed` is called (from the
/// watcher's thread) after each debounced change.
pub struct Watch {
    watcher: Mutex<notify::RecommendedWatcher>,
    watched: Arc<Mutex<Watched>>,
}

/// `path` as the watcher reports it: the canonical folder joined with the file name (the
/// file itself may be missing between a delete and a write).
fn key(path: &Path) -> Option<(PathBuf, PathBuf)> {
    let folder = crate::graph::folder_of(path);
    let folder = std::fs::canonicalize(&folder).ok()?;
    let file = folder.join(path.file_name()?);
    Some((folder, file))
}

impl Watch {
    pub fn start(changed: impl Fn() + Send + 'static) -> Result<Watch, String> {
        let (tx, rx) = channel();
        let watcher = notify::recommended_watcher(move |e| {
            let _ = tx.send(e);
        })
        .map_err(|e| format!("cannot watch files: {e}"))?;
        let watched = Arc::new(Mutex::new(Watched::default()));
        let w = watched.clone();
        std::thread::spawn(move || debounce(rx, &w, changed));
        Ok(Watch {
            watcher: Mutex::new(watcher),
            watched,
        })
    }

    /// Watches exactly `files` from now on (their folders are added as needed).
    pub fn follow(&self, files: &[PathBuf]) {
        let keys: Vec<(PathBuf, PathBuf)> = files.iter().filter_map(|f| key(f)).collect();
        let mut watched = self.watched.lock().unwrap_or_else(|e| e.into_inner());
        watched.files = keys.iter().map(|(_, f)| f.clone()).collect();
        let mut watcher = self.watcher.lock().unwrap_or_else(|e| e.into_inner());
        for (folder, _) in keys {
            if !watched.folders.contains(&folder)
                && watcher.watch(&folder, RecursiveMode::NonRecursive).is_ok()
            {
                watched.folders.insert(folder);
            }
        }
    }
}

type Events = Receiver<notify::Result<notify::Event>>;

fn debounce(rx: Events, watched: &Mutex<Watched>, changed: impl Fn()) {
    let relevant = |e: &notify::Result<notify::Event>| {
        let Ok(e) = e else { return false };
        if e.kind.is_access() {
            return false;
        }
        let w = watched.lock().unwrap_or_else(|e| e.into_inner());
        e.paths.iter().any(|p| w.files.contains(p))
    };
    while let Ok(e) = rx.recv() {
        if !relevant(&e) {
            continue;
        }
        loop {
            match rx.recv_timeout(DEBOUNCE) {
                Ok(_) => continue,
                Err(RecvTimeoutError::Timeout) => break,
                Err(RecvTimeoutError::Disconnected) => return,
            }
        }
        changed();
    }
}
