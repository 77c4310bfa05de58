//! PNG and JPEG decoding inside the budget: the header's size is checked against the decoded
//! pixel limit before a pixel is decoded, and decoder errors are said in plain words (no
//! decoder internals such as `ChunkType { .. }`). Every reader of these images comes here:
//! textures, the synthesis tools, `gif` and `palette`.

use std::io::Cursor;
use std::path::{Path, PathBuf};

use image::{DynamicImage, ImageFormat, ImageReader};

use super::policy::{self, PathError};
use crate::budget::{self, Limit, OverBudget};

/// Why an image file could not be read or decoded; every variant names the file.
#[derive(Debug, thiserror::Error)]
pub enum ImageError {
    /// The path policy refused the file (outside the allowed folders, not a regular file,
    /// over the byte cap) or it could not be read.
    #[error(transparent)]
    Refused(PathError),
    /// Not an image format we read, or a feature of one we do not.
    #[error("`{}` is not a readable image: {message}", path.display())]
    Unsupported { path: PathBuf, message: String },
    /// A known format whose data is corrupt or truncated.
    #[error("cannot decode `{}`: {message}", path.display())]
    Undecodable { path: PathBuf, message: String },
    /// The header declares more pixels than the budget allows.
    #[error("image {0}")]
    TooLarge(OverBudget),
}

/// Reads and decodes an image the user named on the command line (so any folder, but only a
/// regular file under the byte cap); paths named inside files are checked against the
/// policy's folders by their loaders first.
pub fn read_image(path: &Path) -> Result<DynamicImage, ImageError> {
    let bytes = policy::Policy::anywhere()
        .read(path, policy::cap::IMAGE, "an image")
        .map_err(ImageError::Refused)?;
    decode(path, &bytes)
}

/// Decodes PNG or JPEG `bytes` (named `path` in messages) after checking the header's size.
pub fn decode(path: &Path, bytes: &[u8]) -> Result<DynamicImage, ImageError> {
    let format = check_header(path, bytes)?;
    if format == ImageFormat::Jpeg && !jpeg_ends(bytes) {
        return Err(ImageError::Undecodable {
            path: path.to_path_buf(),
            message: "the JPEG file is truncated (its last scan has no end-of-image marker)".into(),
        });
    }
    let mut reader = ImageReader::with_format(Cursor::new(bytes), format);
    let mut limits = image::Limits::default();
    // The header was checked against our budget; the decoder's own allocation limit would
    // only refuse images the budget allows.
    limits.max_alloc = None;
    reader.limits(limits);
    reader.decode().map_err(|e| plain(path, format, e))
}

/// Whether a JPEG's last scan is closed by an end-of-image marker. The decoder fills a cut
/// file's missing rows with grey and says nothing; scan data stuffs every 0xFF byte, so a
/// start-of-scan (FF DA) or end-of-image (FF D9) pair in it is always a real marker, and an
/// embedded thumbnail's own markers come before the image's scans.
fn jpeg_ends(bytes: &[u8]) -> bool {
    let last = |marker: u8| bytes.windows(2).rposition(|w| w == [0xFF, marker]);
    matches!((last(0xDA), last(0xD9)), (Some(scan), Some(end)) if end > scan)
}

/// The format of `bytes`, once the header's width x height is known to be inside the budget.
pub fn check_header(path: &Path, bytes: &[u8]) -> Result<ImageFormat, ImageError> {
    let format = ImageReader::new(Cursor::new(bytes))
        .with_guessed_format()
        .ok()
        .and_then(|r| r.format())
        .ok_or_else(|| ImageError::Unsupported {
            path: path.to_path_buf(),
            message: "not a PNG, JPEG or OpenEXR file (unrecognised signature)".into(),
        })?;
    let (w, h) = ImageReader::with_format(Cursor::new(bytes), format)
        .into_dimensions()
        .map_err(|e| plain(path, format, e))?;
    check_size(path, w as u64, h as u64)?;
    Ok(format)
}

/// Refuses an image of `width` x `height` pixels that is over the budget's pixel limit.
pub fn check_size(path: &Path, width: u64, height: u64) -> Result<(), ImageError> {
    let what = format!("`{}` ({width} x {height})", path.display());
    budget::check(Limit::TexturePixels, width * height, what).map_err(ImageError::TooLarge)
}

fn plain(path: &Path, format: ImageFormat, e: image::ImageError) -> ImageError {
    let name = format!("{format:?}").to_uppercase();
    let message = match e {
        image::ImageError::Unsupported(u) => {
            return ImageError::Unsupported {
                path: path.to_path_buf(),
                message: u.to_string(),
            }
        }
        image::ImageError::Limits(_) => format!("the {name} image is too large to decode"),
        image::ImageError::IoError(io) if io.kind() == std::io::ErrorKind::UnexpectedEof => {
            format!("the {name} file is truncated")
        }
        _ => format!("the {name} data is corrupt or truncated"),
    };
    ImageError::Undecodable {
        path: path.to_path_buf(),
        message,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn png(w: u32, h: u32) -> Vec<u8> {
        let mut bytes = Vec::new();
        image::RgbaImage::from_pixel(w, h, image::Rgba([10, 20, 30, 255]))
            .write_to(&mut Cursor::new(&mut bytes), ImageFormat::Png)
            .unwrap();
        bytes
    }

    #[test]
    fn a_small_png_decodes_to_its_pixels() {
        let img = decode(Path::new("a.png"), &png(3, 2)).unwrap().to_rgba8();
        assert_eq!(img.dimensions(), (3, 2));
        assert_eq!(img.get_pixel(2, 1).0, [10, 20, 30, 255]);
    }

    #[test]
    fn a_cut_jpeg_is_truncated_and_a_whole_one_decodes() {
        // Large enough that a third of it ends inside the scan data, past the header's tables.
        let mut bytes = Vec::new();
        let img = image::RgbImage::from_fn(256, 256, |x, y| {
            image::Rgb([x as u8, y as u8, (x ^ y) as u8])
        });
        img.write_to(&mut Cursor::new(&mut bytes), ImageFormat::Jpeg)
            .unwrap();
        let whole = decode(Path::new("a.jpg"), &bytes).unwrap();
        assert_eq!((whole.width(), whole.height()), (256, 256));
        let e = decode(Path::new("cut.jpg"), &bytes[..bytes.len() / 3]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "cannot decode `cut.jpg`: the JPEG file is truncated (its last scan has no end-of-image marker)"
        );
        // Bytes after the end marker (padding some cameras write) are harmless.
        bytes.extend_from_slice(&[0; 16]);
        assert!(decode(Path::new("padded.jpg"), &bytes).is_ok());
    }

    #[test]
    fn garbage_is_unsupported_and_a_cut_png_is_truncated() {
        let e = decode(Path::new("x.png"), b"hello").unwrap_err();
        assert!(matches!(e, ImageError::Unsupported { .. }), "{e}");
        let full = png(64, 64);
        let e = decode(Path::new("cut.png"), &full[..full.len() / 2]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "cannot decode `cut.png`: the PNG file is truncated"
        );
    }
}
