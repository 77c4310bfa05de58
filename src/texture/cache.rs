//! Shared, load-once texture storage.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, PoisonError};

use super::{ColorSpace, Texture, TextureError};

type Slot = Arc<Mutex<Option<Arc<Texture>>>>;

/// Thread-safe cache of loaded textures keyed by canonical path and colour space, so a file
/// used by many materials (or named by different relative paths) is decoded once.
///
/// Each key has its own lock: concurrent requests for one file wait for a single load, while
/// different files load in parallel. Failed loads are not cached, so a later `get` retries.
#[derive(Debug, Default)]
pub struct TextureCache {
    slots: Mutex<HashMap<(PathBuf, ColorSpace), Slot>>,
    loads: AtomicUsize,
}

impl TextureCache {
    /// An empty cache.
    pub fn new() -> TextureCache {
        TextureCache::default()
    }

    /// The texture at `path` decoded with `cs`, loading it on first use.
    pub fn get(&self, path: &Path, cs: ColorSpace) -> Result<Arc<Texture>, TextureError> {
        let key = std::fs::canonicalize(path).map_err(|source| match source.kind() {
            std::io::ErrorKind::NotFound => TextureError::Missing {
                path: path.to_path_buf(),
            },
            _ => TextureError::Read {
                path: path.to_path_buf(),
                source,
            },
        })?;
        let slot = {
            // A panic while holding the map lock cannot leave the map inconsistent.
            let mut slots = self.slots.lock().unwrap_or_else(PoisonError::into_inner);
            Arc::clone(slots.entry((key, cs)).or_default())
        };
        let mut texture = slot.lock().unwrap_or_else(PoisonError::into_inner);
        if let Some(t) = texture.as_ref() {
            return Ok(Arc::clone(t));
        }
        let loaded = Arc::new(Texture::load(path, cs)?);
        self.loads.fetch_add(1, Ordering::Relaxed);
        *texture = Some(Arc::clone(&loaded));
        Ok(loaded)
    }

    /// How many files this cache has decoded successfully.
    pub fn loads(&self) -> usize {
        self.loads.load(Ordering::Relaxed)
    }
}
