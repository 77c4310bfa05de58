//! Why a job could not run as asked. The kind says whose fault it is, so every command maps it
//! to the same exit code: the request (flags against each other or over the budget), an input,
//! or the render and its writes.

use crate::render::RenderError;

/// Errors of a job beyond the renderer's own; each message is whole (what, where, a hint).
#[derive(Debug, thiserror::Error)]
pub enum JobError {
    /// The request cannot be run as asked: settings against each other, a refused output.
    #[error("{0}")]
    Usage(String),
    /// The request asks for more than the resource budget allows.
    #[error("{0}")]
    Budget(String),
    /// An input failed to load (scene, graph, manifest).
    #[error("{0}")]
    Input(String),
    /// Rendering or writing a frame failed.
    #[error("{0}")]
    Failed(String),
    /// The renderer's own error (its kind says which of the above it is).
    #[error(transparent)]
    Render(#[from] RenderError),
}

impl JobError {
    pub(crate) fn usage(msg: impl std::fmt::Display) -> JobError {
        JobError::Usage(msg.to_string())
    }

    pub(crate) fn budget(msg: impl std::fmt::Display) -> JobError {
        JobError::Budget(msg.to_string())
    }

    pub(crate) fn input(msg: impl std::fmt::Display) -> JobError {
        JobError::Input(msg.to_string())
    }

    pub(crate) fn failed(msg: impl std::fmt::Display) -> JobError {
        JobError::Failed(msg.to_string())
    }
}
