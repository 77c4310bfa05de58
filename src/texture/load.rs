//! Decoding image files (PNG/JPEG via `image`, OpenEXR via `exr`) into linear textures.

use std::io::Cursor;
use std::path::Path;

use image::DynamicImage;

use super::{Texture, TextureError};
use crate::math::srgb_to_linear;

/// How the colour channels of a file are encoded; alpha is always linear.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum ColorSpace {
    /// sRGB-encoded: decode RGB with the sRGB EOTF at load.
    Srgb,
    /// Already linear ("Raw"): data textures, masks, normal maps.
    Linear,
    /// sRGB for 8/16-bit integer PNG/JPEG, linear for float images (EXR).
    #[default]
    Auto,
}

impl ColorSpace {
    fn is_srgb(self, integer_file: bool) -> bool {
        match self {
            ColorSpace::Srgb => true,
            ColorSpace::Linear => false,
            ColorSpace::Auto => integer_file,
        }
    }
}

/// The 4-byte magic number that starts every OpenEXR file.
const EXR_MAGIC: [u8; 4] = [0x76, 0x2f, 0x31, 0x01];

impl Texture {
    /// Loads and mip-maps an image file, detecting the format from its contents.
    ///
    /// Prefer [`super::TextureCache::get`], which loads each file once.
    pub fn load(path: &Path, cs: ColorSpace) -> Result<Texture, TextureError> {
        let bytes = crate::io::Policy::anywhere()
            .read(path, crate::io::cap::IMAGE, "an image")
            .map_err(|e| refused(path, e))?;
        let (width, height, texels) = if bytes.starts_with(&EXR_MAGIC) {
            decode_exr(path, bytes, cs)?
        } else {
            decode_image(path, &bytes, cs)?
        };
        Texture::from_rgba_f32(width, height, texels).map_err(|e| TextureError::Undecodable {
            path: path.to_path_buf(),
            message: e.to_string(),
        })
    }
}

/// A file the path policy refuses, as a texture error (a missing file is [`TextureError::Missing`]).
pub(super) fn refused(path: &Path, e: crate::io::PathError) -> TextureError {
    match e {
        crate::io::PathError::Missing { .. } => TextureError::Missing {
            path: path.to_path_buf(),
        },
        other => TextureError::Refused(other),
    }
}

type Decoded = (u32, u32, Vec<[f32; 4]>);

fn decode_image(path: &Path, bytes: &[u8], cs: ColorSpace) -> Result<Decoded, TextureError> {
    let img = crate::io::decode(path, bytes)?;
    let (width, height) = (img.width(), img.height());
    let texels = match img {
        DynamicImage::ImageLuma8(_)
        | DynamicImage::ImageLumaA8(_)
        | DynamicImage::ImageRgb8(_)
        | DynamicImage::ImageRgba8(_) => {
            let lut = decode_table(256, cs.is_srgb(true));
            let raw = img.into_rgba8();
            raw.pixels()
                .map(|p| {
                    let [r, g, b, a] = p.0;
                    let c = |v: u8| lut[v as usize];
                    [c(r), c(g), c(b), a as f32 / 255.0]
                })
                .collect()
        }
        DynamicImage::ImageLuma16(_)
        | DynamicImage::ImageLumaA16(_)
        | DynamicImage::ImageRgb16(_)
        | DynamicImage::ImageRgba16(_) => {
            let lut = decode_table(65536, cs.is_srgb(true));
            let raw = img.into_rgba16();
            raw.pixels()
                .map(|p| {
                    let [r, g, b, a] = p.0;
                    let c = |v: u16| lut[v as usize];
                    [c(r), c(g), c(b), a as f32 / 65535.0]
                })
                .collect()
        }
        // Float images (and any future variant): linear unless the caller says otherwise.
        other => {
            let srgb = cs.is_srgb(false);
            other
                .into_rgba32f()
                .pixels()
                .map(|p| decode_rgb(p.0, srgb))
                .collect()
        }
    };
    Ok((width, height, texels))
}

/// Refuses in-memory image bytes (a glTF embedded image, named `name` in messages) whose
/// header declares more pixels than the budget allows, before anything is decoded.
pub fn check_encoded(bytes: &[u8], name: &Path) -> Result<(), TextureError> {
    match crate::io::check_header(name, bytes) {
        // The decoder reports what it cannot read.
        Err(crate::io::ImageError::Unsupported { .. }) => Ok(()),
        other => other.map(|_| ()).map_err(TextureError::from),
    }
}

impl From<crate::io::ImageError> for TextureError {
    fn from(e: crate::io::ImageError) -> TextureError {
        use crate::io::ImageError as E;
        match e {
            E::Refused(p) => TextureError::Refused(p),
            E::Unsupported { path, message } => TextureError::Unsupported { path, message },
            E::Undecodable { path, message } => TextureError::Undecodable { path, message },
            E::TooLarge(over) => TextureError::TooLarge(over),
        }
    }
}

/// Linear value of every integer code `0..levels`, so decoding costs one lookup per channel.
fn decode_table(levels: usize, srgb: bool) -> Vec<f32> {
    let max = (levels - 1) as f32;
    (0..levels)
        .map(|i| {
            let x = i as f32 / max;
            if srgb {
                srgb_to_linear(x)
            } else {
                x
            }
        })
        .collect()
}

fn decode_rgb([r, g, b, a]: [f32; 4], srgb: bool) -> [f32; 4] {
    if srgb {
        [srgb_to_linear(r), srgb_to_linear(g), srgb_to_linear(b), a]
    } else {
        [r, g, b, a]
    }
}

/// Reads the first layer with R, G and B channels (A optional, default 1) at full resolution.
fn decode_exr(path: &Path, bytes: Vec<u8>, cs: ColorSpace) -> Result<Decoded, TextureError> {
    use exr::prelude::{read, ReadChannels, ReadLayers};
    if let Ok(meta) = exr::meta::MetaData::read_from_buffered(Cursor::new(&bytes), false) {
        for h in &meta.headers {
            let s = h.layer_size;
            crate::io::check_size(path, s.width() as u64, s.height() as u64)?;
        }
    }
    let image = read()
        .no_deep_data()
        .largest_resolution_level()
        .rgba_channels(
            |size, _| (size.width(), vec![[0.0f32; 4]; size.area()]),
            |(width, texels): &mut (usize, Vec<[f32; 4]>),
             pos,
             (r, g, b, a): (f32, f32, f32, f32)| {
                texels[pos.y() * *width + pos.x()] = [r, g, b, a];
            },
        )
        .first_valid_layer()
        .all_attributes()
        .from_buffered(Cursor::new(bytes))
        .map_err(|e| match e {
            exr::error::Error::NotSupported(message) => TextureError::Unsupported {
                path: path.to_path_buf(),
                message: format!("OpenEXR feature not supported: {message}"),
            },
            other => TextureError::Undecodable {
                path: path.to_path_buf(),
                message: other.to_string(),
            },
        })?;
    let size = image.layer_data.size;
    let (_, texels) = image.layer_data.channel_data.pixels;
    let srgb = cs.is_srgb(false);
    let texels = texels.into_iter().map(|t| decode_rgb(t, srgb)).collect();
    let dim = |n: usize| u32::try_from(n).unwrap_or(u32::MAX);
    Ok((dim(size.width()), dim(size.height()), texels))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::{write_exr, ExrLayer};
    use glam::{Vec2, Vec4};
    use image::{ImageBuffer, Luma, LumaA, Rgb, Rgba};

    fn assert_close(got: Vec4, want: [f32; 4], tol: f32) {
        let want = Vec4::from_array(want);
        assert!(
            (got - want).abs().max_element() <= tol,
            "got {got}, want {want}"
        );
    }

    fn texel(t: &Texture, x: u32, y: u32) -> Vec4 {
        t.texel(0, x, y).unwrap()
    }

    #[test]
    fn png_8bit_rgb_is_srgb_decoded_under_auto() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("rgb8.png");
        let img: ImageBuffer<Rgb<u8>, _> =
            ImageBuffer::from_raw(2, 1, vec![0u8, 128, 255, 10, 20, 30]).unwrap();
        img.save(&path).unwrap();
        let t = Texture::load(&path, ColorSpace::Auto).unwrap();
        let l = |v: u8| srgb_to_linear(v as f32 / 255.0);
        assert_eq!(texel(&t, 0, 0), Vec4::new(0.0, l(128), 1.0, 1.0));
        assert_eq!(texel(&t, 1, 0), Vec4::new(l(10), l(20), l(30), 1.0));
        assert!((l(128) - 0.215861).abs() < 1e-5);
        let t = Texture::load(&path, ColorSpace::Linear).unwrap();
        assert_eq!(texel(&t, 0, 0), Vec4::new(0.0, 128.0 / 255.0, 1.0, 1.0));
    }

    #[test]
    fn png_alpha_is_never_decoded() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("rgba8.png");
        let img: ImageBuffer<Rgba<u8>, _> =
            ImageBuffer::from_raw(1, 1, vec![128u8, 128, 128, 128]).unwrap();
        img.save(&path).unwrap();
        let t = Texture::load(&path, ColorSpace::Srgb).unwrap();
        let l = srgb_to_linear(128.0 / 255.0);
        assert_eq!(texel(&t, 0, 0), Vec4::new(l, l, l, 128.0 / 255.0));
    }

    #[test]
    fn png_16bit_and_grey_alpha_expand_to_rgba() {
        let dir = tempfile::tempdir().unwrap();
        let rgb16 = dir.path().join("rgb16.png");
        let img: ImageBuffer<Rgb<u16>, _> =
            ImageBuffer::from_raw(1, 1, vec![0u16, 32768, 65535]).unwrap();
        img.save(&rgb16).unwrap();
        let t = Texture::load(&rgb16, ColorSpace::Auto).unwrap();
        assert_close(
            texel(&t, 0, 0),
            [0.0, srgb_to_linear(32768.0 / 65535.0), 1.0, 1.0],
            1e-6,
        );
        let t = Texture::load(&rgb16, ColorSpace::Linear).unwrap();
        assert_close(texel(&t, 0, 0), [0.0, 32768.0 / 65535.0, 1.0, 1.0], 1e-6);

        let la8 = dir.path().join("la8.png");
        let img: ImageBuffer<LumaA<u8>, _> =
            ImageBuffer::from_raw(2, 1, vec![128u8, 64, 255, 255]).unwrap();
        img.save(&la8).unwrap();
        let t = Texture::load(&la8, ColorSpace::Auto).unwrap();
        let l = srgb_to_linear(128.0 / 255.0);
        assert_eq!(texel(&t, 0, 0), Vec4::new(l, l, l, 64.0 / 255.0));
        assert_eq!(texel(&t, 1, 0), Vec4::ONE);

        let la16 = dir.path().join("la16.png");
        let img: ImageBuffer<LumaA<u16>, _> =
            ImageBuffer::from_raw(1, 1, vec![65535u16, 0]).unwrap();
        img.save(&la16).unwrap();
        let t = Texture::load(&la16, ColorSpace::Linear).unwrap();
        assert_eq!(texel(&t, 0, 0), Vec4::new(1.0, 1.0, 1.0, 0.0));
    }

    #[test]
    fn png_row_zero_is_the_top_of_maya_uv_space() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("abcd.png");
        // Rows top -> bottom: [A = red, B = green], [C = blue, D = white] (NODES.md §10).
        let img: ImageBuffer<Luma<u8>, _> =
            ImageBuffer::from_raw(2, 2, vec![10u8, 20, 30, 40]).unwrap();
        img.save(&path).unwrap();
        let t = Texture::load(&path, ColorSpace::Linear).unwrap();
        let at = |u, v| {
            t.sample(
                Vec2::new(u, v),
                Vec2::ZERO,
                crate::texture::Filter::Nearest,
                [crate::texture::Wrap::Clamp; 2],
            )
            .unwrap()
            .x
        };
        assert_eq!(at(0.25, 0.75), 10.0 / 255.0);
        assert_eq!(at(0.75, 0.75), 20.0 / 255.0);
        assert_eq!(at(0.25, 0.25), 30.0 / 255.0);
        assert_eq!(at(0.75, 0.25), 40.0 / 255.0);
    }

    #[test]
    fn jpeg_is_srgb_decoded() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("flat.jpg");
        let img: ImageBuffer<Rgb<u8>, _> = ImageBuffer::from_pixel(8, 8, Rgb([200u8, 100, 50]));
        let file = std::fs::File::create(&path).unwrap();
        image::codecs::jpeg::JpegEncoder::new_with_quality(file, 100)
            .encode_image(&img)
            .unwrap();
        let t = Texture::load(&path, ColorSpace::Auto).unwrap();
        let l = |v: f32| srgb_to_linear(v / 255.0);
        // JPEG is lossy: allow two code values around the expected colour.
        let got = texel(&t, 3, 3);
        for (c, want) in [(got.x, 200.0), (got.y, 100.0), (got.z, 50.0)] {
            assert!(c >= l(want - 2.0) && c <= l(want + 2.0), "{got}");
        }
        assert_eq!(got.w, 1.0);
    }

    #[test]
    fn exr_loads_linear_and_missing_alpha_is_one() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("rgb.exr");
        let channel = |name: &str, v: [f32; 2]| (name.to_string(), v.to_vec());
        let layers = [
            ExrLayer {
                name: "beauty".into(),
                channels: vec![
                    channel("R", [0.5, 4.0]),
                    channel("G", [0.25, 0.0]),
                    channel("B", [-1.0, 0.125]),
                ],
            },
            ExrLayer {
                name: "depth".into(),
                channels: vec![channel("Z", [7.0, 8.0])],
            },
        ];
        write_exr(&path, 2, 1, &layers).unwrap();
        let t = Texture::load(&path, ColorSpace::Auto).unwrap();
        assert_eq!((t.width(), t.height()), (2, 1));
        assert_eq!(texel(&t, 0, 0), Vec4::new(0.5, 0.25, -1.0, 1.0));
        assert_eq!(texel(&t, 1, 0), Vec4::new(4.0, 0.0, 0.125, 1.0));
        // An explicit sRGB request still decodes colour, not alpha.
        let t = Texture::load(&path, ColorSpace::Srgb).unwrap();
        assert_close(
            texel(&t, 0, 0),
            [0.214041, srgb_to_linear(0.25), -1.0 / 12.92, 1.0],
            1e-5,
        );
    }

    #[test]
    fn exr_with_alpha_keeps_it() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("rgba.exr");
        let c = |name: &str, v: f32| (name.to_string(), vec![v]);
        let layer = ExrLayer {
            name: String::new(),
            channels: vec![c("R", 1.0), c("G", 2.0), c("B", 3.0), c("A", 0.25)],
        };
        write_exr(&path, 1, 1, &[layer]).unwrap();
        let t = Texture::load(&path, ColorSpace::Auto).unwrap();
        assert_eq!(texel(&t, 0, 0), Vec4::new(1.0, 2.0, 3.0, 0.25));
    }

    #[test]
    fn errors_name_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let missing = dir.path().join("nope.png");
        let err = Texture::load(&missing, ColorSpace::Auto).unwrap_err();
        assert!(matches!(&err, TextureError::Missing { path } if path == &missing));
        assert!(err.to_string().contains("nope.png"));

        let corrupt = dir.path().join("corrupt.png");
        let mut bytes = b"\x89PNG\r\n\x1a\n".to_vec();
        bytes.extend_from_slice(&[0u8, 0, 0, 13, b'I', b'H', b'D', b'R', 1, 2, 3]);
        std::fs::write(&corrupt, bytes).unwrap();
        let err = Texture::load(&corrupt, ColorSpace::Auto).unwrap_err();
        assert!(matches!(err, TextureError::Undecodable { .. }), "{err}");
        assert!(err.to_string().contains("corrupt.png"));

        let text = dir.path().join("notes.png");
        std::fs::write(&text, "just some text").unwrap();
        let err = Texture::load(&text, ColorSpace::Auto).unwrap_err();
        assert!(matches!(err, TextureError::Unsupported { .. }), "{err}");
        assert!(err.to_string().contains("notes.png"));

        let exr = dir.path().join("truncated.exr");
        std::fs::write(&exr, [0x76, 0x2f, 0x31, 0x01, 2, 0, 0, 0, b'c']).unwrap();
        let err = Texture::load(&exr, ColorSpace::Auto).unwrap_err();
        assert!(matches!(err, TextureError::Undecodable { .. }), "{err}");
        assert!(err.to_string().contains("truncated.exr"));

        let folder = dir.path().join("folder.png");
        std::fs::create_dir(&folder).unwrap();
        let err = Texture::load(&folder, ColorSpace::Auto).unwrap_err();
        assert_eq!(
            err.to_string(),
            format!(
                "`{}` is not a regular file (it is a folder)",
                folder.display()
            )
        );
    }
}
