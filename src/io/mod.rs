//! File access: the path policy every reader and writer goes through, atomic file replacement,
//! file locks and digests, PNG/JPEG decoding inside the budget, 8-bit sRGB PNG and multi-layer
//! f32 OpenEXR.

mod atomic;
mod decode;
pub mod digest;
mod error;
mod exr;
pub mod lock;
mod png;
pub mod policy;
pub mod text;

pub use atomic::write_atomic;
pub use decode::{check_header, check_size, decode, read_image, ImageError};
pub use error::IoError;
pub use exr::{decode_flat, read_exr, write_exr, write_exr_window, ExrLayer, ExrPart, ExrWindow};
pub use png::{
    install_copied_text, install_text, png8_bytes, png_bytes, read_png8, read_png_info,
    text_chunks, write_png, write_png8, PngInfo, PngLayout, KEY_COMMAND, KEY_GRAPH, KEY_SOFTWARE,
};
pub use policy::{PathError, Policy, Reads};
