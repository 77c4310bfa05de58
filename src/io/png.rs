//! 8-bit PNG output: every PNG the product writes carries an sRGB chunk and the text of what
//! made it ([`install_text`]: the version, the command line, the graphs' content hash).

use std::path::Path;
use std::sync::RwLock;

use rayon::prelude::*;

use super::{write_atomic, IoError, Reads};
use crate::math::linear_to_srgb;

/// The tEXt keywords of the metadata (the PNG spec's `Software`, and two of our own).
pub const KEY_SOFTWARE: &str = "Software";
pub const KEY_COMMAND: &str = "shadetree command";
pub const KEY_GRAPH: &str = "shadetree graph";

/// What the process's PNGs say made them.
enum Text {
    /// This command: its line and the files it read, of which the graphs are hashed.
    Live { command: String, reads: Reads },
    /// The chunks of the files a command assembles (`merge`'s tiles), as they are.
    Copied(Vec<(String, String)>),
}

static TEXT: RwLock<Option<Text>> = RwLock::new(None);

/// Makes every PNG this process writes from now on carry `command` (the command line that
/// made it, as the caller wants it recorded) and the content hash of the graph files `reads`
/// has seen by the time of the write. Without it a PNG carries only the version.
pub fn install_text(command: String, reads: Reads) {
    *TEXT.write().unwrap_or_else(|e| e.into_inner()) = Some(Text::Live { command, reads });
}

/// Makes every PNG this process writes from now on carry `chunks` as they are: an assembled
/// frame says what its pieces say, so it has the bytes the whole render would have.
pub fn install_copied_text(chunks: Vec<(String, String)>) {
    *TEXT.write().unwrap_or_else(|e| e.into_inner()) = Some(Text::Copied(chunks));
}

/// The text chunks of a PNG written now, in order: version, command, graph hash.
pub fn text_chunks() -> Vec<(String, String)> {
    let text = TEXT.read().unwrap_or_else(|e| e.into_inner());
    if let Some(Text::Copied(chunks)) = text.as_ref() {
        return chunks.clone();
    }
    let mut out = vec![(
        KEY_SOFTWARE.to_string(),
        format!("shadetree {}", env!("CARGO_PKG_VERSION")),
    )];
    if let Some(Text::Live { command, reads }) = text.as_ref() {
        out.push((KEY_COMMAND.into(), command.clone()));
        if let Some(hash) = graph_hash(reads) {
            out.push((KEY_GRAPH.into(), hash));
        }
    }
    out
}

/// Whether `path` is a graph file: a `.shade`, or a `.json` that is not a sequence's manifest
/// (`OUT.frames.json`) or a tile's sidecar (`OUT.tileIofN.json`), which change from run to run.
fn is_graph_file(path: &Path) -> bool {
    let name = path
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    if name.ends_with(".shade") {
        return true;
    }
    let Some(stem) = name.strip_suffix(".json") else {
        return false;
    };
    let tile = stem.rsplit_once(".tile").is_some_and(|(_, t)| {
        t.split_once("of").is_some_and(|(i, n)| {
            [i, n]
                .iter()
                .all(|x| !x.is_empty() && x.bytes().all(|b| b.is_ascii_digit()))
        })
    });
    !stem.ends_with(".frames") && !tile
}

/// SHA-256 over the sorted digests of the graph files read (`.shade`, `.json`): the graphs'
/// content, whatever their names or folders. `None` when no graph file was read.
fn graph_hash(reads: &Reads) -> Option<String> {
    let mut digests: Vec<String> = reads
        .files()
        .iter()
        .filter(|p| is_graph_file(p))
        .filter_map(|p| super::digest::sha256_file(p).ok().map(|(_, d)| d))
        .collect();
    if digests.is_empty() {
        return None;
    }
    digests.sort();
    Some(format!(
        "sha256:{}",
        super::digest::sha256(digests.join("\n").as_bytes())
    ))
}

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

    fn color_type(self) -> ::png::ColorType {
        match self {
            PngLayout::Gray => ::png::ColorType::Grayscale,
            PngLayout::GrayAlpha => ::png::ColorType::GrayscaleAlpha,
            PngLayout::Rgb => ::png::ColorType::Rgb,
            PngLayout::Rgba => ::png::ColorType::Rgba,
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
    // Over the cores in runs of rows' worth of pixels: a 1024x1024 frame is three million
    // `powf`s, the larger part of writing its PNG.
    const RUN: usize = 4096;
    let ch = layout.channels();
    let mut bytes = vec![0u8; pixels.len() * ch];
    bytes
        .par_chunks_mut(RUN * ch)
        .zip(pixels.par_chunks(RUN))
        .for_each(|(out, run)| {
            for (o, &[r, g, b, a]) in out.chunks_exact_mut(ch).zip(run) {
                for (o, c) in o.iter_mut().zip([r, g, b]) {
                    *o = quantize(linear_to_srgb(c.clamp(0.0, 1.0)));
                }
                if alpha {
                    o[3] = quantize(a.clamp(0.0, 1.0));
                }
            }
        });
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
        encode(w, width, height, layout, bytes).map_err(std::io::Error::other)
    })
}

/// Already-encoded 8-bit samples as the bytes of a PNG, as [`write_png8`] writes them (for a
/// writer that stages its files itself).
pub fn png8_bytes(
    width: u32,
    height: u32,
    layout: PngLayout,
    bytes: &[u8],
) -> Result<Vec<u8>, IoError> {
    check_len(
        Path::new("<memory>"),
        width,
        height,
        layout.channels(),
        bytes.len(),
    )?;
    let mut out = Vec::new();
    encode(&mut out, width, height, layout, bytes).map_err(|e| IoError::InvalidImage {
        path: "<memory>".into(),
        reason: e.to_string(),
    })?;
    Ok(out)
}

/// The one PNG encoder: 8-bit samples, an sRGB chunk (perceptual intent) and the
/// [`text_chunks`] (tEXt when Latin-1 can hold them, else iTXt).
fn encode(
    w: impl std::io::Write,
    width: u32,
    height: u32,
    layout: PngLayout,
    bytes: &[u8],
) -> Result<(), ::png::EncodingError> {
    let mut enc = ::png::Encoder::new(w, width, height);
    enc.set_color(layout.color_type());
    enc.set_depth(::png::BitDepth::Eight);
    enc.set_source_srgb(::png::SrgbRenderingIntent::Perceptual);
    for (key, text) in text_chunks() {
        let text = crate::io::text::escape_line(&text).into_owned();
        if text.is_ascii() {
            enc.add_text_chunk(key, text)?;
        } else {
            enc.add_itxt_chunk(key, text)?;
        }
    }
    let mut writer = enc.write_header()?;
    writer.write_image_data(bytes)?;
    writer.finish()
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
    png8_bytes(width, height, layout, &bytes)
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

/// What a PNG's header and chunks say (`shadetree info`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PngInfo {
    pub width: u32,
    pub height: u32,
    /// Samples per pixel (1 grey, 2 grey + alpha, 3 RGB, 4 RGBA; 1 for a palette).
    pub channels: usize,
    /// Bits per sample.
    pub bit_depth: u8,
    /// The colour type's name: `grey`, `grey+alpha`, `rgb`, `rgba` or `palette`.
    pub color: &'static str,
    /// The sRGB chunk's rendering intent, if the file has one.
    pub srgb: Option<&'static str>,
    /// Every text chunk (tEXt, zTXt, iTXt), keyword and text, in file order by kind.
    pub text: Vec<(String, String)>,
}

/// Reads a PNG's header and every chunk (a file named on the command line: any folder,
/// under the image cap and, for its pixels, the budget).
pub fn read_png_info(path: &Path) -> Result<PngInfo, IoError> {
    let bytes =
        super::policy::Policy::anywhere().read(path, super::policy::cap::IMAGE, "an image")?;
    let bad = |message: String| IoError::Decode {
        path: path.to_path_buf(),
        message,
    };
    if !bytes.starts_with(b"\x89PNG\r\n\x1a\n") {
        return Err(bad("not a PNG file (no PNG signature)".into()));
    }
    super::decode::check_header(path, &bytes)?;
    let mut reader = ::png::Decoder::new(std::io::Cursor::new(&bytes[..]))
        .read_info()
        .map_err(|e| bad(e.to_string()))?;
    // The whole image is read so that text chunks after the image data are seen too.
    let mut pixels = vec![0; reader.output_buffer_size().unwrap_or(0)];
    reader
        .next_frame(&mut pixels)
        .and_then(|_| reader.finish())
        .map_err(|e| bad(e.to_string()))?;
    let info = reader.info();
    use ::png::ColorType as C;
    let color = match info.color_type {
        C::Grayscale => "grey",
        C::GrayscaleAlpha => "grey+alpha",
        C::Rgb => "rgb",
        C::Rgba => "rgba",
        C::Indexed => "palette",
    };
    use ::png::SrgbRenderingIntent as I;
    let srgb = info.srgb.map(|i| match i {
        I::Perceptual => "perceptual",
        I::RelativeColorimetric => "relative colorimetric",
        I::Saturation => "saturation",
        I::AbsoluteColorimetric => "absolute colorimetric",
    });
    let mut text: Vec<(String, String)> = info
        .uncompressed_latin1_text
        .iter()
        .map(|t| (t.keyword.clone(), t.text.clone()))
        .collect();
    for t in &info.compressed_latin1_text {
        text.push((t.keyword.clone(), t.get_text().unwrap_or_default()));
    }
    for t in &info.utf8_text {
        text.push((t.keyword.clone(), t.get_text().unwrap_or_default()));
    }
    Ok(PngInfo {
        width: info.width,
        height: info.height,
        channels: info.color_type.samples(),
        bit_depth: info.bit_depth as u8,
        color,
        srgb,
        text,
    })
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
    #[test]
    fn every_png_has_an_srgb_chunk_and_the_version() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("meta.png");
        write_png8(&path, 2, 1, PngLayout::Gray, &[0, 255]).unwrap();
        let info = read_png_info(&path).unwrap();
        assert_eq!(
            (info.width, info.height, info.channels, info.bit_depth),
            (2, 1, 1, 8)
        );
        assert_eq!((info.color, info.srgb), ("grey", Some("perceptual")));
        let version = format!("shadetree {}", env!("CARGO_PKG_VERSION"));
        assert!(
            info.text.contains(&(KEY_SOFTWARE.to_string(), version)),
            "{:?}",
            info.text
        );
    }

    #[test]
    fn manifests_and_tile_sidecars_are_not_graphs() {
        for (name, graph) in [
            ("look.shade", true),
            ("look.json", true),
            ("f####.frames.json", false),
            ("f.tile2of3.json", false),
            ("my.tile.json", true),
            ("scene.toml", false),
        ] {
            assert_eq!(is_graph_file(Path::new(name)), graph, "{name}");
        }
    }

    #[test]
    fn a_file_that_is_not_a_png_is_refused_by_name() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("fake.png");
        std::fs::write(&path, b"GIF89a").unwrap();
        let err = read_png_info(&path).unwrap_err().to_string();
        assert!(
            err.contains("fake.png") && err.contains("not a PNG"),
            "{err}"
        );
    }
}
