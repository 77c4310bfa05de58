//! Writing a rendered [`Image`]: PNG (8-bit sRGB beauty) and EXR (linear f32, the beauty
//! first, then one layer per graph output and AOV). Both are written atomically.

use std::path::{Path, PathBuf};

use crate::io::{write_exr as write_exr_layers, write_png as write_png_pixels, ExrLayer, IoError};
use crate::types::Type;

use crate::render::{Image, Layer};

/// Writes the beauty as an 8-bit sRGB PNG, with alpha when `alpha` (transparent background).
pub fn write_png(path: &Path, image: &Image, alpha: bool) -> Result<(), IoError> {
    write_png_pixels(
        path,
        image.width,
        image.height,
        &image.beauty_straight(),
        alpha,
    )
}

/// The channels of `layer` as the EXR names them (`Z` of depth, `R`, `G`, `B` of a colour...):
/// how many of a pixel's four values it holds, in order.
pub fn layer_channels(layer: &Layer) -> &'static [&'static str] {
    channel_names(layer.ty, &layer.name)
}

fn channel_names(ty: Type, name: &str) -> &'static [&'static str] {
    match (ty, name) {
        (_, "depth") => &["Z"],
        (_, "objectid") => &["id"],
        (Type::Color, _) => &["R", "G", "B"],
        (Type::Vec2, _) => &["X", "Y"],
        (Type::Vec3, _) => &["X", "Y", "Z"],
        _ => &["Y"],
    }
}

fn exr_layer(layer: &Layer) -> ExrLayer {
    let names = layer_channels(layer);
    ExrLayer {
        name: layer.name.clone(),
        channels: names
            .iter()
            .enumerate()
            .map(|(c, n)| (n.to_string(), layer.pixels.iter().map(|p| p[c]).collect()))
            .collect(),
    }
}

/// Writes a linear f32 EXR: the beauty as the default layer (premultiplied R, G, B, A, named
/// after its graph output), then every other layer as `layer.channel` (`lum.Y`, `depth.Z`,
/// `normal.X`...).
pub fn write_exr(path: &Path, image: &Image) -> Result<(), IoError> {
    write_exr_layers(path, image.width, image.height, &exr_layers(image))
}

/// The layers [`write_exr`] writes, beauty first.
pub(super) fn exr_layers(image: &Image) -> Vec<ExrLayer> {
    let mut layers = vec![ExrLayer {
        name: image.beauty_name.clone(),
        channels: ["R", "G", "B", "A"]
            .iter()
            .enumerate()
            .map(|(c, n)| (n.to_string(), image.beauty.iter().map(|p| p[c]).collect()))
            .collect(),
    }];
    layers.extend(
        image
            .layers
            .iter()
            .filter(|l| l.name != image.beauty_name)
            .map(exr_layer),
    );
    layers
}

/// `path` with its run of `#` replaced by `frame`, zero-padded to the run's length.
pub fn frame_path(path: &Path, frame: i64) -> PathBuf {
    let s = path.to_string_lossy();
    let Some(start) = s.find('#') else {
        return path.to_path_buf();
    };
    let len = s[start..].chars().take_while(|&c| c == '#').count();
    let n = format!("{frame:0len$}");
    PathBuf::from(format!("{}{}{}", &s[..start], n, &s[start + len..]))
}
