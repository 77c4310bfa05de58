//! Texture synthesis and tone sets (thesis chapters 3–5): the chapter-5 synthesis filter,
//! generated charcoal tones, a transparent stroke texture, tonal art maps, normalisation of a
//! user's scans, and the seeded noise they are built from.
//!
//! **Pixel values** are [`Image`]s (`Rgba32FImage`) holding the *sRGB-encoded* values of the
//! files, scaled to `[0, 1]`, never decoded to linear here. Tone textures are authored and
//! judged as sRGB images: the thesis equalises "average brightness" of scans, i.e. what the
//! file shows, and its filter goals (58, 127) are 8-bit encoded values. So every mean, step and
//! goal in this module is measured on encoded values (equal steps of *displayed* brightness);
//! the renderer decodes sRGB when it loads the written PNGs, which is where linear light
//! belongs.
//!
//! Everything is deterministic: random choices are hashes of indices and the seed
//! ([`noise`]), so the same options give the same bytes at any thread count.

pub mod charcoal;
pub mod commands;
pub mod edgemap;
mod error;
mod file;
pub mod filter;
pub mod measure;
pub mod noise;
pub mod palette;
mod rig;
pub mod roles;
mod stroke;
pub mod sunset;
pub mod tam;
pub mod tones;

/// The image type of this module: RGBA, `f32` sRGB-encoded values in `[0, 1]`.
pub type Image = image::Rgba32FImage;

pub use charcoal::{generate_charcoal, Paper};
pub use error::SynthError;
pub use file::{load_image, save_png};
pub use filter::{synth, KernelShape, SynthReport};
pub use rig::{rig, RigRequest};
pub use tam::{generate_tam, TamTone};
pub use tones::{
    generate_strokes, make_tileable, normalize_tones, tileable_source, tone_targets, ToneSet,
};
