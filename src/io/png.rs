//! 8-bit PNG output.

use std::path::Path;

use image::codecs::png::PngEncoder;
use image::{ExtendedColorType, ImageEncoder};

use super::{write_atomic, IoError};
use crate::math::color::linear_to_srgb;

/// Channel layout of the bytes given to [`write_png8`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PngLayout {
    /// One grey byte per pixel.
    Gray,
    /// Grey then alpha.
    GrayAlpha,
    /// Red, green, blue.
    Rgb,
    /// Red, green, blue, alpha.
    Rgba,
}

impl PngLayout {
    /// Bytes per pixel.
    pub fn channels(self) -> usize {
        match self {
            PngLayout::Gray => 1,
            PngLayout::GrayAlpha => 2,
            PngLayout::Rgb => 3,
            PngLayout::Rgba => 4,
        }
    }

    fn color_type(self) -> ExtendedColorType {
        match self {
            PngLayout::Gray => ExtendedColorType::L8,
            PngLayout::GrayAlpha => ExtendedColorType::La8,
            PngLayout::Rgb => ExtendedColorType::Rgb8,
            PngLayout::Rgba => ExtendedColorType::Rgba8,
        }
    }
}

/// Writes linear RGBA pixels (row 0 at the top, straight alpha) as an 8-bit sRGB PNG, atomically.
///
/// Colour is clamped to `[0, 1]`, sRGB-encoded and rounded; alpha is clamped and rounded but never
/// encoded. With `alpha == false` the file is RGB and alpha is ignored. NaN becomes 0.
pub fn write_png(
    path: &Path,
    width: u32,
    height: u32,
    pixels: &[[f32; 4]],
    alpha: bool,
) -> Result<(), IoError> {
    check_len(path, width, height, 1, pixels.len())?;
    let (layout, bytes) = srgb8(pixels, alpha);
    write_png8(path, width, height, layout, &bytes)
}

/// Linear RGBA pixels as 8-bit sRGB samples (alpha kept linear), RGB or RGBA.
fn srgb8(pixels: &[[f32; 4]], alpha: bool) -> (PngLayout, Vec<u8>) {
    let layout = if alpha {
        PngLayout::Rgba
    } else {
        PngLayout::Rgb
    };
    let mut bytes = Vec::with_capacity(pixels.len() * layout.channels());
    for &[r, g, b, a] in pixels {
        bytes.extend([r, g, b].map(|c| quantize(linear_to_srgb(c.clamp(0.0, 1.0)))));
        if alpha {
            bytes.push(quantize(a.clamp(0.0, 1.0)));
        }
    }
    (layout, bytes)
}

/// Writes already-encoded 8-bit samples (row-major, row 0 at the top) as a PNG, atomically.
///
/// The bytes are stored as given: use this for data images such as masks, or when the caller
/// has done its own colour encoding.
pub fn write_png8(
    path: &Path,
    width: u32,
    height: u32,
    layout: PngLayout,
    bytes: &[u8],
) -> Result<(), IoError> {
    check_len(path, width, height, layout.channels(), bytes.len())?;
    write_atomic(path, |w| {
        PngEncoder::new(w)
            .write_image(bytes, width, height, layout.color_type())
            .map_err(std::io::Error::other)
    })
}

/// Linear RGBA pixels as the bytes of an 8-bit sRGB PNG, encoded as [`write_png`] writes them
/// (for images sent rather than saved, like a live preview's frames).
pub fn png_bytes(
    width: u32,
    height: u32,
    pixels: &[[f32; 4]],
    alpha: bool,
) -> Result<Vec<u8>, IoError> {
    check_len(Path::new("<memory>"), width, height, 1, pixels.len())?;
    let (layout, bytes) = srgb8(pixels, alpha);
    let mut out = Vec::new();
    PngEncoder::new(&mut out)
        .write_image(&bytes, width, height, layout.color_type())
        .map_err(|e| IoError::InvalidImage {
            path: "<memory>".into(),
            reason: e.to_string(),
        })?;
    Ok(out)
}

/// Reads an 8-bit PNG back as stored: `(width, height, layout, bytes)`, through the one
/// checked decoder (a file named on the command line: any folder). Other bit depths are
/// refused: shadetree writes only 8-bit files.
pub fn read_png8(path: &Path) -> Result<(u32, u32, PngLayout, Vec<u8>), IoError> {
    let image = super::decode::read_image(path)?;
    let (w, h) = (image.width(), image.height());
    let layout = match image.color() {
        image::ColorType::L8 => PngLayout::Gray,
        image::ColorType::La8 => PngLayout::GrayAlpha,
        image::ColorType::Rgb8 => PngLayout::Rgb,
        image::ColorType::Rgba8 => PngLayout::Rgba,
        other => {
            return Err(IoError::Decode {
                path: path.to_path_buf(),
                message: format!("{other:?} samples; an 8-bit PNG was expected"),
            })
        }
    };
    Ok((w, h, layout, image.into_bytes()))
}

/// Maps `[0, 1]` to the nearest byte; NaN saturates to 0.
fn quantize(x: f32) -> u8 {
    (x * 255.0 + 0.5) as u8
}

fn check_len(
    path: &Path,
    width: u32,
    height: u32,
    per_pixel: usize,
    len: usize,
) -> Result<(), IoError> {
    let expected = (width as u64) * (height as u64) * per_pixel as u64;
    if width == 0 || height == 0 || len as u64 != expected {
        return Err(IoError::InvalidImage {
            path: path.to_path_buf(),
            reason: format!(
                "{width}x{height} image needs {expected} samples and non-zero sides, got {len}"
            ),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_encodes_colour_but_not_alpha() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.png");
        let pixels = [
            [0.0, 0.5, 1.0, 0.5],
            [0.2, 2.0, -1.0, 1.0],
            [f32::NAN, 0.0031308, 0.5, 0.0],
        ];
        write_png(&path, 3, 1, &pixels, true).unwrap();
        let img = image::open(&path).unwrap();
        assert_eq!(img.color(), image::ColorType::Rgba8);
        let raw = img.into_rgba8().into_raw();
        // enc(0.5) = 0.735357 -> 187.52 -> 188; enc(0.2) = 0.48453 -> 124; alpha 0.5 -> 128.
        assert_eq!(raw, vec![0, 188, 255, 128, 124, 255, 0, 255, 0, 10, 188, 0]);
    }

    #[test]
    fn png_bytes_are_the_bytes_write_png_writes() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("same.png");
        let pixels = [[0.0, 0.5, 1.0, 0.5], [0.2, 2.0, -1.0, 1.0]];
        write_png(&path, 2, 1, &pixels, true).unwrap();
        let bytes = png_bytes(2, 1, &pixels, true).unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), bytes);
    }

    #[test]
    fn without_alpha_writes_rgb() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("rgb.png");
        write_png(
            &path,
            1,
            2,
            &[[1.0, 0.0, 0.0, 0.1], [0.0, 0.0, 1.0, 0.9]],
            false,
        )
        .unwrap();
        let img = image::open(&path).unwrap();
        assert_eq!(img.color(), image::ColorType::Rgb8);
        assert_eq!(img.into_rgb8().into_raw(), vec![255, 0, 0, 0, 0, 255]);
    }

    #[test]
    fn raw_gray_bytes_are_stored_as_given() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("mask.png");
        write_png8(&path, 2, 2, PngLayout::Gray, &[0, 64, 128, 255]).unwrap();
        let img = image::open(&path).unwrap();
        assert_eq!(img.color(), image::ColorType::L8);
        assert_eq!(img.into_luma8().into_raw(), vec![0, 64, 128, 255]);
    }

    #[test]
    fn wrong_sizes_are_rejected_naming_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bad.png");
        let err = write_png(&path, 2, 2, &[[0.0; 4]; 3], true).unwrap_err();
        assert!(err.to_string().contains("bad.png"), "{err}");
        let err = write_png8(&path, 0, 1, PngLayout::Rgba, &[]).unwrap_err();
        assert!(matches!(err, IoError::InvalidImage { .. }));
        assert!(!path.exists());
    }
}
