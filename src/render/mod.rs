//! The renderer: compiled shade trees evaluated at every hit of the CPU ray tracer.
//!
//! [`Renderer::new`] takes a [`Frame`](crate::scene::Frame) (the scene at one time), a
//! [`Shading`] table (which compiled graph shades which material or object) and
//! [`RenderSettings`]; [`Renderer::render`] returns an [`Image`] with the beauty, one layer per
//! graph output and the requested [`Aov`]s, which [`crate::job`] writes as PNG and EXR.
//!
//! Determinism: every random number is a hash of (pixel, sample, dimension, seed) and every
//! sample stays inside its pixel (filter importance sampling), so tiles are independent and
//! the bytes are identical at any thread count.

mod aov;
mod camera;
mod context;
mod error;
mod film;
mod hit;
mod lights;
mod outline;
mod pixel_ao;
mod renderer;
mod reshade;
mod settings;
mod shading;
mod strokes;
mod surface;
mod textures;
mod tiles;
mod window;

pub use aov::Aov;
pub use camera::{RasterCamera, RayDiff};
pub use context::{Machines, TraceContext};
pub use error::RenderError;
pub use film::{film_offset, Image, Layer};
pub use lights::{AreaLight, AreaShape, SceneLight};
pub use renderer::{Renderer, View};
pub use reshade::{RayCounts, Stale, TracedFrame};
pub use settings::RenderSettings;
pub use shading::{beauty_output, load_graph, Shading, DEFAULT_GRAPH};
pub use textures::{texture_from_encoded, MaterialTextures, Uvs};
pub use tiles::Progress;
pub use window::Window;
