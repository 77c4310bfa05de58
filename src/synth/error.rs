//! Errors of the texture-synthesis tools; every variant names what was wrong and where.

use std::path::PathBuf;

/// Anything that can go wrong while generating, filtering, reading or writing tone textures.
#[derive(Debug, thiserror::Error)]
pub enum SynthError {
    /// Reading, creating or renaming a file failed.
    #[error("{action} {path}: {source}")]
    Io {
        /// What was being done ("reading", "writing", "creating directory"...).
        action: &'static str,
        /// The file or directory involved.
        path: PathBuf,
        /// The operating-system error.
        #[source]
        source: std::io::Error,
    },
    /// An input image was refused by the path policy or budget, or could not be decoded.
    #[error(transparent)]
    Image(#[from] crate::io::ImageError),
    /// The path policy refuses to replace an output (a device, a symlink, read-only).
    #[error(transparent)]
    Refused(#[from] crate::io::PathError),
    /// PNG encoding failed (in practice: out of memory or an I/O error on the temp file).
    #[error("cannot encode PNG {path}: {source}")]
    Encode {
        /// The file being written.
        path: PathBuf,
        /// The encoder's error.
        #[source]
        source: image::ImageError,
    },
    /// A kernel size must be an odd pixel width in 1..=1025 so the region is centred on its
    /// pixel.
    #[error("kernel size {0} is invalid: use an odd width from 1 to 1025 (3 means 3x3 pixels)")]
    InvalidKernel(usize),
    /// The goal brightness is outside `[0, 1]` (8-bit goals such as the thesis's 58 or 127
    /// must be divided by 255).
    #[error("goal brightness {0} is outside [0, 1] (divide 8-bit values by 255)")]
    InvalidGoal(f32),
    /// A tone set needs at least two tones to have steps.
    #[error("a tone set needs at least 2 tones, got {0}")]
    TooFewTones(usize),
    /// Generated textures need room for their grain and strokes.
    #[error("texture size {got} px is too small: at least {min} px")]
    SizeTooSmall {
        /// Requested edge length.
        got: u32,
        /// Smallest supported edge length.
        min: u32,
    },
    /// An input image has no pixels.
    #[error("image {0} is empty (0 pixels)")]
    EmptyImage(String),
    /// A paper scan whose blue channel (the tooth height) is one value: no tooth to draw on.
    #[error(
        "paper scan: its blue channel (the tooth height) is flat, {0:.4} everywhere the tile reads; \
         a paper scan is a photograph or height map of the sheet, as MNPR's substrates"
    )]
    FlatPaper(f32),
    /// A remap could not reach the requested mean brightness (e.g. a pure black-and-white
    /// image, whose mean a tone curve cannot move).
    #[error("{what}: cannot reach mean brightness {target:.4}, got {achieved:.4}")]
    ToneUnreachable {
        /// Which image or tone.
        what: String,
        /// Requested mean brightness.
        target: f32,
        /// Closest mean reached.
        achieved: f32,
    },
    /// The request is over the resource budget (`--no-limits` lifts it).
    #[error(transparent)]
    Budget(#[from] crate::budget::OverBudget),
    /// A mask must cover the painting pixel for pixel.
    #[error("mask {path} is {}x{} px but the painting is {}x{} px", got.0, got.1, want.0, want.1)]
    SizeMismatch {
        /// The mask.
        path: PathBuf,
        /// The mask's size.
        got: (u32, u32),
        /// The painting's size.
        want: (u32, u32),
    },
}
