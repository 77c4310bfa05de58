//! Reading and atomically writing tone textures.
//!
//! Files hold sRGB-encoded 8-bit values; in memory they become `[0, 1]` floats with the same
//! encoding (no decode), because brightness is equalised on the encoded values.

use super::{Image, SynthError};
use crate::io::PngLayout;
use std::fs;
use std::path::{Path, PathBuf};

/// Loads any PNG/JPEG as an RGBA float image with the file's encoded values scaled to `[0, 1]`.
pub fn load_image(path: &Path) -> Result<Image, SynthError> {
    Ok(crate::io::read_image(path)?.to_rgba32f())
}

/// Quantises to 8 bits and encodes PNG bytes: grey (L8) when every pixel is an opaque grey,
/// RGBA8 otherwise, so tone images stay small and stroke textures keep their alpha.
fn encode_png(img: &Image, path: &Path) -> Result<Vec<u8>, SynthError> {
    let q = |v: f32| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
    let grey = img
        .pixels()
        .all(|p| p.0[3] >= 1.0 && p.0[0] == p.0[1] && p.0[1] == p.0[2]);
    let (w, h) = img.dimensions();
    let (layout, samples): (_, Vec<u8>) = if grey {
        (PngLayout::Gray, img.pixels().map(|p| q(p.0[0])).collect())
    } else {
        let samples = img.pixels().flat_map(|p| p.0.map(q)).collect();
        (PngLayout::Rgba, samples)
    };
    // Through the product's one PNG encoder, so tones carry its sRGB chunk and metadata.
    crate::io::png8_bytes(w, h, layout, &samples).map_err(|e| SynthError::Encode {
        path: path.to_path_buf(),
        source: image::ImageError::Encoding(image::error::EncodingError::new(
            image::ImageFormat::Png.into(),
            e.to_string(),
        )),
    })
}

/// Temp name beside the target, so the final rename never crosses a file system.
fn temp_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.{}.tmp", std::process::id()))
}

/// A PNG encoded in memory and written to a temp file beside its target, not yet visible
/// under its final name.
pub(crate) struct StagedFile {
    temp: PathBuf,
    target: PathBuf,
}

impl StagedFile {
    /// Moves the file to its final name (atomic on one file system).
    pub(crate) fn commit(self) -> Result<(), SynthError> {
        fs::rename(&self.temp, &self.target).map_err(|source| {
            let _ = fs::remove_file(&self.temp);
            SynthError::Io {
                action: "renaming temp file to",
                path: self.target.clone(),
                source,
            }
        })
    }

    /// Deletes the temp file (used when a later file of the same batch failed).
    pub(crate) fn discard(self) {
        let _ = fs::remove_file(&self.temp);
    }
}

/// Encodes and writes `img` to a temp file beside `path`.
pub(crate) fn stage_png(path: &Path, img: &Image) -> Result<StagedFile, SynthError> {
    crate::io::check_output(path)?;
    let bytes = encode_png(img, path)?;
    let temp = temp_path(path);
    fs::write(&temp, &bytes).map_err(|source| {
        let _ = fs::remove_file(&temp);
        SynthError::Io {
            action: "writing",
            path: temp.clone(),
            source,
        }
    })?;
    Ok(StagedFile {
        temp,
        target: path.to_path_buf(),
    })
}

/// Writes `img` as an 8-bit PNG at `path` atomically: temp file in the same directory, then
/// rename, so a reader never sees a half-written texture.
pub fn save_png(path: &Path, img: &Image) -> Result<(), SynthError> {
    stage_png(path, img)?.commit()
}

/// Writes a batch of PNGs so that either all appear or none does: every file is staged
/// first; only when all are staged are they renamed into place.
pub(crate) fn save_all(files: &[(PathBuf, &Image)]) -> Result<(), SynthError> {
    let mut staged = Vec::with_capacity(files.len());
    for (path, img) in files {
        match stage_png(path, img) {
            Ok(s) => staged.push(s),
            Err(e) => {
                staged.into_iter().for_each(StagedFile::discard);
                return Err(e);
            }
        }
    }
    for s in staged {
        s.commit()?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::Rgba;

    #[test]
    fn grey_round_trip_is_8bit_exact() {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("g.png");
        let img = Image::from_fn(4, 3, |x, y| {
            let v = ((x + 4 * y) * 20) as f32 / 255.0;
            Rgba([v, v, v, 1.0])
        });
        save_png(&path, &img).expect("save");
        let back = load_image(&path).expect("load");
        assert_eq!(back.dimensions(), (4, 3));
        for (a, b) in img.pixels().zip(back.pixels()) {
            for c in 0..4 {
                assert!((a.0[c] - b.0[c]).abs() < 1e-6);
            }
        }
        // No temp file left behind.
        assert_eq!(fs::read_dir(dir.path()).expect("ls").count(), 1);
    }

    #[test]
    fn alpha_survives() {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("a.png");
        let img = Image::from_pixel(2, 2, Rgba([0.2, 0.2, 0.2, 0.4]));
        save_png(&path, &img).expect("save");
        let back = load_image(&path).expect("load");
        assert!((back.get_pixel(1, 1).0[3] - 102.0 / 255.0).abs() < 1e-6);
    }

    #[test]
    fn errors_name_the_path() {
        let dir = tempfile::tempdir().expect("tempdir");
        let missing = dir.path().join("nope.png");
        let e = load_image(&missing).expect_err("missing file");
        assert!(matches!(e, SynthError::Image(_)), "{e}");
        assert!(e.to_string().contains("nope.png"), "{e}");
        let junk = dir.path().join("junk.png");
        fs::write(&junk, b"not a png").expect("write");
        let e = load_image(&junk).expect_err("junk");
        assert!(matches!(e, SynthError::Image(_)), "{e}");
        assert!(e.to_string().contains("junk.png"), "{e}");
        let e = save_png(&dir.path().join("no/such/dir/x.png"), &Image::new(1, 1))
            .expect_err("bad dir");
        assert!(e.to_string().contains("x.png"), "{e}");
    }
}
