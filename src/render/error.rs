//! Why a render could not be set up or written.

use std::path::PathBuf;

/// Errors of the renderer and its recipe; each names the file or the setting at fault.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// The scene could not be loaded or a camera was not found.
    #[error(transparent)]
    Scene(#[from] crate::scene::SceneError),
    /// A graph did not load or compile; `diagnostics` is the rendered report.
    #[error("{file}: the graph has errors:\n{diagnostics}")]
    Graph {
        /// The `.shade` file.
        file: PathBuf,
        /// The diagnostics, rendered with source excerpts.
        diagnostics: String,
    },
    /// A recipe file is invalid.
    #[error(transparent)]
    Recipe(#[from] crate::scene::recipe::RecipeError),
    /// A setting is out of range (zero size, bad thread count, ...).
    #[error("{0}")]
    Settings(String),
    /// The job asks for more than the resource budget allows.
    #[error(transparent)]
    Budget(#[from] crate::budget::OverBudget),
    /// The render was cancelled before it finished (a live preview's newer edit).
    #[error("the render was cancelled")]
    Cancelled,
    /// Writing an output failed.
    #[error(transparent)]
    Io(#[from] crate::io::IoError),
}
