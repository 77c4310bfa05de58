//! Decoding image files (PNG/JPEG via `image`, OpenEXR via `exr`) into linear textures.

use std::io::Cursor;
use std::path::Path;

use image::DynamicImage;

use super::color::srgb_to_linear;
use super::{Texture, TextureError};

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
        let bytes = std::fs::read(path).map_err(|source| match source.kind() {
            std::io::ErrorKind::NotFound => TextureError::Missing {
                path: path.to_path_buf(),
            },
            _ => TextureError::Read {
                path: path.to_path_buf(),
                source,
            },
        })?;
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

type Decoded = (u32, u32, Vec<[f32; 4]>);

fn decode_image(path: &Path, bytes: &[u8], cs: ColorSpace) -> Result<Decoded, TextureError> {
    let reader = image::ImageReader::new(Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|source| TextureError::Read {
            path: path.to_path_buf(),
            source,
        })?;
    if reader.format().is_none() {
        return Err(TextureError::Unsupported {
            path: path.to_path_buf(),
            message: "not a PNG, JPEG or OpenEXR file (unrecognised signature)".into(),
        });
    }
    let img = reader.decode().map_err(|e| match e {
        image::ImageError::Unsupported(u) => TextureError::Unsupported {
            path: path.to_path_buf(),
            message: u.to_string(),
        },
        other => TextureError::Undecodable {
            path: path.to_path_buf(),
            message: other.to_string(),
        },
    })?;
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
