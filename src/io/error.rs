//! Errors raised while writing output files (and reading back the images they hold).

use std::path::PathBuf;

/// Why an output file could not be written; every variant names the file or directory.
#[derive(Debug, thiserror::Error)]
pub enum IoError {
    /// The directory that should hold the output does not exist (it is not created for you).
    #[error("output directory does not exist: {}", dir.display())]
    MissingDir {
        /// The missing directory.
        dir: PathBuf,
    },
    /// The path has no file name (it ends in `..` or is a root).
    #[error("output path has no file name: {}", path.display())]
    NoFileName {
        /// The offending path.
        path: PathBuf,
    },
    /// An operating-system error during one step of writing.
    #[error("cannot {step} {}: {source}", path.display())]
    Os {
        /// The output file being written.
        path: PathBuf,
        /// What was being done ("create a temporary file for", "write", "sync", "rename into").
        step: &'static str,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// The pixel data handed to a writer is inconsistent (sizes, channel names).
    #[error("invalid image for {}: {reason}", path.display())]
    InvalidImage {
        /// The output file.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },
    /// The path policy refuses to replace the target (a device, a symlink, read-only).
    #[error(transparent)]
    Refused(#[from] super::PathError),
    /// An image file was refused or could not be decoded by the checked decoder.
    #[error(transparent)]
    Image(#[from] super::ImageError),
    /// An image file could not be decoded.
    #[error("cannot read {}: {message}", path.display())]
    Decode {
        /// The file read.
        path: PathBuf,
        /// The decoder's message.
        message: String,
    },
    /// The encoder rejected the image.
    #[error("cannot encode {}: {message}", path.display())]
    Encode {
        /// The output file.
        path: PathBuf,
        /// The encoder's message.
        message: String,
    },
}
