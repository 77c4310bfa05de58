//! Render recipes: a TOML file ([`schema`] documents the format) assembled into a [`Recipe`]:
//! the scene, its lights and camera, the graphs to load, the settings and the animation tracks.
//!
//! The recipe never compiles graphs or renders: it names graph files and their parameter
//! overrides ([`GraphSpec`]), and the renderer's job runner loads them.

mod assemble;
mod closeup;
mod error;
pub mod schema;
mod target;

use std::path::{Path, PathBuf};

pub use error::{RecipeError, Source};
pub use target::{
    apply_light_or_camera, euler_degrees, sampler, CameraProperty, FrameState, LightProperty,
    Target, Track, TrsProperty,
};

use super::procedural::Water;
use super::{CameraChoice, Projectors, Scene, SceneLight};

/// Reads the grey image of a height field: heights row by row from the top row, its width and
/// its height. Image decoding lives above the scene, so the caller supplies it.
pub type HeightImage<'a> = &'a dyn Fn(&Path) -> Result<(Vec<f32>, usize, usize), String>;

/// Who a graph shades.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Binding {
    /// Everything no other graph claims.
    Default,
    /// Objects with this material.
    Material(String),
    /// Objects with this name.
    Object(String),
}

/// A graph the recipe asks for: its file (`None`: the built-in graph), `--set` style overrides,
/// and what it shades.
#[derive(Debug, Clone, PartialEq)]
pub struct GraphSpec {
    pub path: Option<PathBuf>,
    pub sets: Vec<(String, String)>,
    pub binding: Binding,
}

/// Render settings a recipe gives (absent ones keep the renderer's defaults).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Settings {
    pub width: Option<u32>,
    pub height: Option<u32>,
    pub spp: Option<u32>,
    pub seed: Option<u32>,
    pub depth: Option<u32>,
    pub background: Option<[f32; 3]>,
    /// AOV names with their byte spans (the renderer knows which exist).
    pub aovs: Vec<(String, std::ops::Range<usize>)>,
}

/// A recipe, assembled.
pub struct Recipe {
    pub source: Source,
    pub scene: Scene,
    /// Graphs in load order: the default first.
    pub graphs: Vec<GraphSpec>,
    pub settings: Settings,
    /// Lights the recipe adds (on top of the scene's own).
    pub lights: Vec<SceneLight>,
    pub camera: CameraChoice,
    pub tracks: Vec<Track>,
    /// The byte span of each track's target.
    pub track_spans: Vec<std::ops::Range<usize>>,
    /// Animated water surfaces: mesh index and waves (regenerated at every frame's time).
    pub water: Vec<(u32, Water)>,
    /// The `[[projector]]`s, fixed in the scene.
    pub projectors: Projectors,
    /// Inclusive frame range.
    pub frames: Option<(i64, i64)>,
    pub fps: Option<f32>,
    pub output: Option<PathBuf>,
    pub exr: Option<PathBuf>,
}

impl Recipe {
    /// Reads and assembles the recipe at `path`; height-field images are read by `images`.
    pub fn load(path: &Path, images: HeightImage) -> Result<Recipe, RecipeError> {
        let text = crate::io::current()
            .read_text(path, "a recipe")
            .map_err(|e| RecipeError::Read {
                file: path.to_path_buf(),
                source: std::io::Error::other(e),
            })?;
        let source = Source {
            file: path.to_path_buf(),
            text,
        };
        assemble::assemble(source, images)
    }
}
