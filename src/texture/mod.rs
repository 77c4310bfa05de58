//! Textures: sRGB conversion, file loading, mip-maps, filtered lookup with wrap modes or
//! stochastic tiling, and a shared cache (NODES.md §1 and §10).
//!
//! All texel data is scene-linear f32 RGBA with straight alpha; sRGB files are decoded once at
//! load, before mip-mapping and filtering.

mod cache;
mod error;
mod layers;
mod load;
mod mip;
mod sample;
mod stochastic;

pub use crate::math::{linear_to_srgb, srgb_to_linear};
pub use cache::TextureCache;
pub use error::TextureError;
pub use layers::{read_exr_header, read_exr_layers, ExrLayers, UNNAMED_LAYER};
pub use load::{check_encoded, ColorSpace};
pub use mip::Texture;
pub use sample::{Filter, Wrap, MAX_ANISOTROPY};
pub use stochastic::{Stochastic, Tiling};
