//! Shared, load-once texture storage.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, PoisonError};

use super::{ColorSpace, Stochastic, Texture, TextureError};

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
    /// Stochastic-tiling data, keyed by the address of the cached texture it was built from
    /// (each entry holds that texture, so the address cannot be reused while the entry lives).
    stochastic: Mutex<HashMap<usize, StochasticSlot>>,
}

type StochasticSlot = Arc<Mutex<Option<Arc<Stochastic>>>>;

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

    /// `texture` ready for stochastic tiling: its Gaussianised copy and tables, built on the
    /// first request for that texture (only textures some node samples stochastically pay
    /// for them) and shared by every later one.
    pub fn stochastic(&self, texture: &Arc<Texture>) -> Arc<Stochastic> {
        let slot = {
            let mut slots = self
                .stochastic
                .lock()
                .unwrap_or_else(PoisonError::into_inner);
            Arc::clone(slots.entry(Arc::as_ptr(texture) as usize).or_default())
        };
        let mut built = slot.lock().unwrap_or_else(PoisonError::into_inner);
        match built.as_ref() {
            Some(s) if Arc::ptr_eq(s.texture(), texture) => Arc::clone(s),
            _ => {
                let s = Arc::new(Stochastic::new(Arc::clone(texture)));
                *built = Some(Arc::clone(&s));
                s
            }
        }
    }

    /// How many files this cache has decoded successfully.
    pub fn loads(&self) -> usize {
        self.loads.load(Ordering::Relaxed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write_png(path: &Path) {
        crate::io::write_png(path, 2, 1, &[[0.5, 0.5, 0.5, 1.0], [1.0; 4]], true).unwrap();
    }

    #[test]
    fn second_get_does_not_reload() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.png");
        write_png(&path);
        let cache = TextureCache::new();
        let first = cache.get(&path, ColorSpace::Auto).unwrap();
        let again = cache.get(&path, ColorSpace::Auto).unwrap();
        // A different spelling of the same file shares the entry too.
        let dotted = cache
            .get(&dir.path().join(".").join("a.png"), ColorSpace::Auto)
            .unwrap();
        assert!(Arc::ptr_eq(&first, &again) && Arc::ptr_eq(&first, &dotted));
        assert_eq!(cache.loads(), 1);
        // The colour space is part of the key.
        let raw = cache.get(&path, ColorSpace::Linear).unwrap();
        assert!(!Arc::ptr_eq(&first, &raw));
        assert_eq!(cache.loads(), 2);
    }

    #[test]
    fn stochastic_data_is_built_once_per_texture() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.png");
        write_png(&path);
        let cache = TextureCache::new();
        let t = cache.get(&path, ColorSpace::Auto).unwrap();
        let first = cache.stochastic(&t);
        assert!(Arc::ptr_eq(&first, &cache.stochastic(&t)));
        assert!(Arc::ptr_eq(first.texture(), &t));
        let raw = cache.get(&path, ColorSpace::Linear).unwrap();
        assert!(!Arc::ptr_eq(&first, &cache.stochastic(&raw)));
    }

    #[test]
    fn concurrent_gets_load_once() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("shared.png");
        write_png(&path);
        let cache = TextureCache::new();
        std::thread::scope(|s| {
            for _ in 0..4 {
                s.spawn(|| cache.get(&path, ColorSpace::Srgb).unwrap());
            }
        });
        assert_eq!(cache.loads(), 1);
    }

    #[test]
    fn failures_are_reported_and_not_cached() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("later.png");
        let cache = TextureCache::new();
        let err = cache.get(&path, ColorSpace::Auto).unwrap_err();
        assert!(matches!(err, TextureError::Missing { .. }));
        std::fs::write(&path, "garbage").unwrap();
        assert!(matches!(
            cache.get(&path, ColorSpace::Auto),
            Err(TextureError::Unsupported { .. })
        ));
        write_png(&path);
        assert!(cache.get(&path, ColorSpace::Auto).is_ok());
        assert_eq!(cache.loads(), 1);
    }
}
