//! File access: the path policy every reader and writer goes through, atomic file replacement,
//! file locks and digests, PNG/JPEG decoding inside the budget, 8-bit sRGB PNG and multi-layer
//! f32 OpenEXR.

mod atomic;
mod decode;
mod digest;
mod error;
mod exr;
mod lock;
mod png;
mod policy;
mod text;

pub use atomic::write_atomic;
pub use decode::{check_header, check_size, decode, read_image, ImageError};
pub use digest::{sha256, sha256_file};
pub use error::IoError;
pub use exr::{decode_flat, read_exr, write_exr, write_exr_window, ExrLayer, ExrPart, ExrWindow};
pub use lock::{lock, FileLock};
pub use png::{
    install_copied_text, install_text, png8_bytes, png_bytes, read_png8, read_png_info,
    text_chunks, write_png, write_png8, PngInfo, PngLayout, KEY_COMMAND, KEY_GRAPH, KEY_SOFTWARE,
};
pub use policy::{
    canonical_form, cap, check_output, check_output_apart, check_regular, current, folder, install,
    output_within, resolve, root_of, same_file, PathError, Policy, Reads, PROJECT_FILE,
};
pub use text::{escape_line, is_unsafe, listing};
