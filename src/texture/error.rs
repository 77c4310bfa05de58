//! Errors raised while building or loading textures.

use std::path::PathBuf;

/// Why a texture could not be created; every file-related variant names the file.
#[derive(Debug, thiserror::Error)]
pub enum TextureError {
    /// The file does not exist.
    #[error("texture file not found: {}", path.display())]
    Missing {
        /// The path as given by the caller.
        path: PathBuf,
    },
    /// The file exists but could not be read (permissions, I/O error).
    #[error("cannot read texture {}: {source}", path.display())]
    Read {
        /// The file that failed.
        path: PathBuf,
        /// The underlying I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The file is of a known format but its contents are corrupt or truncated.
    #[error("cannot decode texture {}: {message}", path.display())]
    Undecodable {
        /// The file that failed.
        path: PathBuf,
        /// The decoder's message.
        message: String,
    },
    /// The file is not a PNG, JPEG or OpenEXR image, or uses a feature we do not read.
    #[error("unsupported texture format in {}: {message}", path.display())]
    Unsupported {
        /// The file that failed.
        path: PathBuf,
        /// What is unsupported.
        message: String,
    },
    /// The path policy refuses the file (a device, a folder, over the size cap).
    #[error(transparent)]
    Refused(crate::io::PathError),
    /// The decoded image would be over the budget's pixel limit.
    #[error("texture {0}")]
    TooLarge(crate::budget::OverBudget),
    /// In-memory construction with a texel count that does not match the size.
    #[error(
        "invalid texture size {width}x{height} with {texels} texels \
         (need width, height >= 1 and width * height texels)"
    )]
    BadSize {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
        /// Number of texels supplied.
        texels: usize,
    },
}
