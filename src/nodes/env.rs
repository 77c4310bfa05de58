//! What kernels may reach outside the graph while they are built: texture files, through a
//! shared cache, inside the folders the user allows, and the projectors of the scene.

use crate::scene::Projectors;
use crate::texture::{ColorSpace, Texture, TextureCache};
use std::path::{Path, PathBuf};
use std::sync::{Arc, LazyLock};

/// Texture access for one compilation (shared by every graph of a render, so nine tones used
/// by many materials load once).
#[derive(Clone, Debug, Default)]
pub struct BuildEnv {
    pub cache: Arc<TextureCache>,
    /// Folders textures may come from; empty = anywhere (library use and unit tests). The CLI
    /// sets the folder of the file it was given plus every `--allow-path`, so a preset from
    /// someone else cannot read files outside its own tree.
    pub roots: Vec<PathBuf>,
    /// The projectors of the recipe being rendered; `None` where there is no recipe (check,
    /// test, eval, swatch, a glTF render), so `projection(camera: ...)` falls back there.
    pub projectors: Option<Arc<Projectors>>,
}

static UNRESTRICTED: LazyLock<BuildEnv> = LazyLock::new(BuildEnv::default);

impl BuildEnv {
    /// An environment with no folder restriction and its own cache.
    pub fn unrestricted() -> &'static BuildEnv {
        &UNRESTRICTED
    }

    /// An environment that allows `roots` (made absolute) only.
    pub fn allowing(roots: impl IntoIterator<Item = PathBuf>) -> BuildEnv {
        BuildEnv {
            cache: Arc::default(),
            roots: roots
                .into_iter()
                .map(|r| std::fs::canonicalize(&r).unwrap_or(r))
                .collect(),
            projectors: None,
        }
    }

    /// The same environment with a recipe's projectors.
    pub fn with_projectors(&self, projectors: Projectors) -> BuildEnv {
        BuildEnv {
            projectors: Some(Arc::new(projectors)),
            ..self.clone()
        }
    }

    /// Loads a texture, or says why not: `(message, hint)`. The path policy decides what may
    /// be read: these roots when set, else the process's installed policy.
    pub fn texture(&self, path: &Path, cs: ColorSpace) -> Result<Arc<Texture>, (String, String)> {
        let hint =
            "a texture named in a .shade file or preset is relative to that file; one given \
            with --set on the command line, to the working folder"
                .to_string();
        let policy = if self.roots.is_empty() {
            crate::io::current()
        } else {
            crate::io::Policy::within(self.roots.iter().cloned())
        };
        match policy.check(path) {
            Ok(_) => {}
            Err(crate::io::PathError::Missing { .. }) => {
                return Err((format!("texture `{}` does not exist", path.display()), hint))
            }
            Err(crate::io::PathError::Outside { dir, .. }) => {
                return Err((
                    format!("texture `{}` is outside the folders this graph may read", path.display()),
                    format!(
                        "a shared graph reads only files under its own folder; pass `--allow-path {}` to allow it",
                        dir.display()
                    ),
                ))
            }
            Err(e) => return Err((e.to_string(), hint)),
        }
        self.cache.get(path, cs).map_err(|e| (e.to_string(), hint))
    }
}
