//! File access: the path policy every reader and writer goes through, atomic file replacement,
//! PNG/JPEG decoding inside the budget, 8-bit sRGB PNG and multi-layer f32 OpenEXR.

mod atomic;
mod decode;
mod error;
mod exr;
mod png;
pub mod policy;

pub use atomic::write_atomic;
pub use decode::{check_header, check_size, decode, read_image, ImageError};
pub use error::IoError;
pub use exr::{write_exr, ExrLayer};
pub use png::{png_bytes, write_png, write_png8, PngLayout};
pub use policy::{PathError, Policy};
