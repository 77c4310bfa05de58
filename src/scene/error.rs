//! The one error type of the scene module: every variant names the file and the problem.

use std::path::PathBuf;

/// Why a scene could not be loaded or queried.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// The file (or a resource it references) could not be read.
    #[error("{file}: cannot read {what}: {source}")]
    Io {
        /// The glTF file being loaded.
        file: PathBuf,
        /// What was being read (the file itself, or a buffer/image URI).
        what: String,
        /// The operating-system error.
        source: std::io::Error,
    },
    /// The path policy refuses the file or a resource it names (outside the allowed folders,
    /// not a regular file, over the size cap).
    #[error("{}: cannot read {what}: {problem}", file.display())]
    Refused {
        /// The glTF file being loaded.
        file: PathBuf,
        /// What was being read.
        what: String,
        problem: crate::io::PathError,
    },
    /// The file is not valid glTF 2.0 (syntax, GLB container, or the `gltf` crate's validation).
    #[error("{file}: not a valid glTF 2.0 file: {reason}")]
    Parse {
        /// The glTF file being loaded.
        file: PathBuf,
        /// What is wrong.
        reason: String,
    },
    /// The file lists an extension in `extensionsRequired` that shadetree does not implement.
    #[error("{file}: requires unsupported glTF extension `{extension}`")]
    UnsupportedExtension {
        /// The glTF file being loaded.
        file: PathBuf,
        /// The extension name.
        extension: String,
    },
    /// The file parses but its content is unusable for rendering (bad reference, index out of
    /// range, NaN position, degenerate camera, bad spot cone, ...).
    #[error("{file}: {location}: {problem}")]
    Invalid {
        /// The glTF file being loaded.
        file: PathBuf,
        /// Where in the document, e.g. `mesh 0 'Cube' primitive 1`.
        location: String,
        /// What is wrong.
        problem: String,
    },
    /// A line of a text scene (an OBJ or its MTL) that cannot be used: an index out of range,
    /// a number that is not finite, a file it names that cannot be read.
    #[error("{}:{line}: {problem}{}", file.display(), hint.as_ref().map_or(String::new(), |h| format!("\n  hint: {h}")))]
    Line {
        /// The OBJ or MTL file.
        file: PathBuf,
        /// The 1-based line.
        line: usize,
        /// What is wrong.
        problem: String,
        /// What to do about it.
        hint: Option<String>,
    },
    /// The file asks for more than the budget allows (counted before anything is allocated).
    #[error("{}: {source}", file.display())]
    Budget {
        /// The scene file.
        file: PathBuf,
        source: crate::budget::OverBudget,
    },
    /// The `gltf` crate panicked on this file; the panic was caught and turned into this error.
    #[error("{file}: malformed glTF (the glTF parser failed: {message})")]
    ParserPanic {
        /// The glTF file being loaded.
        file: PathBuf,
        /// The panic message.
        message: String,
    },
    /// A camera was requested that the scene does not have.
    #[error("no camera {wanted} in the scene; available cameras: {available}")]
    NoSuchCamera {
        /// The requested name or index.
        wanted: String,
        /// The available camera names, comma separated (or "none").
        available: String,
    },
    /// `Scene::add_object` named a material that is not in the scene.
    #[error("no material named '{name}' in the scene; available materials: {available}")]
    NoSuchMaterial {
        /// The requested material name.
        name: String,
        /// The available material names, comma separated (or "none").
        available: String,
    },
}
