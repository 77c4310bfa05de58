//! Multi-layer f32 OpenEXR output.
//!
//! **Layout.** One single-part scanline file (ZIP, 16 lines per block) in which layers follow the
//! classic OpenEXR naming convention: the *first* layer's channels are written unprefixed
//! (`R`, `G`, `B`, `A`) and every other layer's as `layer.channel` (`depth.Z`, `normal.X`). The
//! part's `name` attribute is the first layer's name.
//!
//! **Why not one part per layer.** The `exr` crate writes each of its `Layer`s as a separate part
//! of a multi-part (OpenEXR 2) file, and the format requires every part to be named, so a
//! nameless "default" part is not possible there; viewers then show part 0 and many older tools
//! read only part 0 at all. A single part with unprefixed RGBA is what every OpenEXR reader since
//! 1.0 displays by default (exrdisplay, Nuke, Blender, RV, oiiotool), while the prefixed
//! channels appear as selectable layers. The first layer is therefore the beauty.

use std::io::Cursor;
use std::path::Path;

use exr::prelude::{
    read, AnyChannel, AnyChannels, Encoding, FlatSamples, Image, ImageAttributes, IntegerBounds,
    Layer, LayerAttributes, ReadChannels, ReadLayers, SmallVec, Text, Vec2, WritableImage,
};

use super::{write_atomic, IoError};

/// One named group of same-sized f32 channels (e.g. `beauty`: R, G, B, A; `depth`: Z).
#[derive(Debug, Clone, PartialEq)]
pub struct ExrLayer {
    /// Layer name; the first layer of a file is the default (beauty) layer, see the module docs.
    pub name: String,
    /// `(channel name, row-major samples, row 0 at the top)`; each has `width * height` values.
    pub channels: Vec<(String, Vec<f32>)>,
}

/// Writes `layers` as one linear f32 OpenEXR file, atomically.
///
/// The first layer's channels are unprefixed so tools show it by default; later layers are
/// stored as `name.channel`. Fails with [`IoError::InvalidImage`] for empty sizes or layer
/// lists, wrongly sized channels, empty or non-Latin-1 names, or duplicate channel names.
pub fn write_exr(path: &Path, width: u32, height: u32, layers: &[ExrLayer]) -> Result<(), IoError> {
    let layer = exr_layer(path, width, height, layers)?;
    encode(path, Image::from_layer(layer))
}

/// Where a partial image sits in its frame: the OpenEXR display window (the whole frame,
/// `width x height` from the origin) and the data window's top-left corner in it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ExrWindow {
    pub frame: (u32, u32),
    pub origin: (u32, u32),
}

/// Writes `layers` (`width x height` samples each) as the data window at `at.origin` of a
/// frame `at.frame` in size: one tile of a split frame, as [`write_exr`] otherwise.
pub fn write_exr_window(
    path: &Path,
    width: u32,
    height: u32,
    at: ExrWindow,
    layers: &[ExrLayer],
) -> Result<(), IoError> {
    let mut layer = exr_layer(path, width, height, layers)?;
    layer.attributes.layer_position = Vec2(at.origin.0 as i32, at.origin.1 as i32);
    let frame = IntegerBounds::new((0, 0), (at.frame.0 as usize, at.frame.1 as usize));
    encode(path, Image::new(ImageAttributes::new(frame), layer))
}

/// The one part of an f32 OpenEXR file: its windows, its name and every channel by its full
/// name (`R`, `depth.Z`), row-major over the data window.
#[derive(Debug, Clone, PartialEq)]
pub struct ExrPart {
    pub window: ExrWindow,
    pub width: u32,
    pub height: u32,
    pub name: String,
    pub channels: Vec<(String, Vec<f32>)>,
}

/// Reads a single-part f32 OpenEXR file as this module writes them (a file named on the
/// command line: any folder, capped as an image, its size inside the pixel budget).
pub fn read_exr(path: &Path) -> Result<ExrPart, IoError> {
    let bad = |message: String| IoError::Decode {
        path: path.to_path_buf(),
        message,
    };
    let bytes =
        super::policy::Policy::anywhere().read(path, super::policy::cap::IMAGE, "an image")?;
    let meta = exr::meta::MetaData::read_from_buffered(Cursor::new(&bytes), false)
        .map_err(|e| bad(e.to_string()))?;
    for h in &meta.headers {
        let size = h.layer_size;
        super::check_size(path, size.0 as u64, size.1 as u64)?;
    }
    let image = decode_flat(bytes).map_err(|e| bad(e.to_string()))?;
    let [layer] = image.layer_data.as_slice() else {
        return Err(bad(format!(
            "{} parts; a tile has one",
            image.layer_data.len()
        )));
    };
    let display = image.attributes.display_window;
    let pos = layer.attributes.layer_position - display.position;
    if pos.0 < 0 || pos.1 < 0 {
        return Err(bad(
            "the data window starts outside the display window".into()
        ));
    }
    let mut channels = Vec::new();
    for c in &layer.channel_data.list {
        let FlatSamples::F32(v) = &c.sample_data else {
            return Err(bad(format!("channel '{}' is not 32-bit float", c.name)));
        };
        channels.push((c.name.to_string(), v.clone()));
    }
    Ok(ExrPart {
        window: ExrWindow {
            frame: (display.size.0 as u32, display.size.1 as u32),
            origin: (pos.0 as u32, pos.1 as u32),
        },
        width: layer.size.0 as u32,
        height: layer.size.1 as u32,
        name: layer
            .attributes
            .layer_name
            .as_ref()
            .map_or(String::new(), |t| t.to_string()),
        channels,
    })
}

/// Every part of an OpenEXR file held in memory, every channel at its largest resolution
/// level with its attributes (callers check the sizes in its header first).
pub fn decode_flat(bytes: Vec<u8>) -> exr::error::Result<exr::image::FlatImage> {
    read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .all_layers()
        .all_attributes()
        .from_buffered(Cursor::new(bytes))
}

/// Checks `layers` and gathers them into one part of `width x height` (see the module docs).
fn exr_layer(
    path: &Path,
    width: u32,
    height: u32,
    layers: &[ExrLayer],
) -> Result<Layer<AnyChannels<FlatSamples>>, IoError> {
    let invalid = |reason: String| IoError::InvalidImage {
        path: path.to_path_buf(),
        reason,
    };
    let first = layers
        .first()
        .ok_or_else(|| invalid("no layers to write".into()))?;
    if width == 0 || height == 0 {
        return Err(invalid(format!("image size {width}x{height} is empty")));
    }
    let area = (width as usize) * (height as usize);
    let mut channels = SmallVec::new();
    let mut names = std::collections::HashSet::new();
    for (index, layer) in layers.iter().enumerate() {
        if index > 0 && layer.name.is_empty() {
            return Err(invalid(format!(
                "layer {index} has no name (only the first layer is stored unprefixed)"
            )));
        }
        for (channel, samples) in &layer.channels {
            if channel.is_empty() {
                return Err(invalid(format!(
                    "layer '{}' has an unnamed channel",
                    layer.name
                )));
            }
            let full = if index == 0 {
                channel.clone()
            } else {
                format!("{}.{channel}", layer.name)
            };
            if samples.len() != area {
                return Err(invalid(format!(
                    "channel '{full}' has {} samples, {width}x{height} needs {area}",
                    samples.len()
                )));
            }
            let text = Text::new_or_none(&full)
                .ok_or_else(|| invalid(format!("channel name '{full}' is not Latin-1")))?;
            if !names.insert(full.clone()) {
                return Err(invalid(format!("channel '{full}' appears twice")));
            }
            channels.push(AnyChannel::new(text, FlatSamples::F32(samples.clone())));
        }
    }
    if channels.is_empty() {
        return Err(invalid("the layers hold no channels".into()));
    }
    let attributes = if first.name.is_empty() {
        LayerAttributes::default()
    } else {
        let name = Text::new_or_none(&first.name)
            .ok_or_else(|| invalid(format!("layer name '{}' is not Latin-1", first.name)))?;
        LayerAttributes::named(name)
    };
    Ok(Layer::new(
        (width as usize, height as usize),
        attributes,
        Encoding::SMALL_LOSSLESS,
        AnyChannels::sort(channels),
    ))
}

fn encode(path: &Path, image: Image<Layer<AnyChannels<FlatSamples>>>) -> Result<(), IoError> {
    // The exr writer needs `Seek`, so encode in memory and hand the bytes to the atomic writer.
    let mut bytes = Vec::new();
    image
        .write()
        .to_buffered(Cursor::new(&mut bytes))
        .map_err(|e| IoError::Encode {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
    write_atomic(path, |w| w.write_all(&bytes))
}

#[cfg(test)]
mod tests {
    use super::*;
    use exr::prelude::{read_all_flat_layers_from_file, read_first_rgba_layer_from_file};

    fn ramp(n: usize, scale: f32) -> Vec<f32> {
        (0..n).map(|i| i as f32 * scale).collect()
    }

    fn three_layers(w: usize, h: usize) -> Vec<ExrLayer> {
        let n = w * h;
        let ch = |name: &str, v: Vec<f32>| (name.to_string(), v);
        vec![
            ExrLayer {
                name: "beauty".into(),
                channels: vec![
                    ch("R", ramp(n, 0.25)),
                    ch("G", ramp(n, -1.0)),
                    ch("B", vec![0.125; n]),
                    ch("A", vec![1.0; n]),
                ],
            },
            ExrLayer {
                name: "depth".into(),
                channels: vec![ch("Z", ramp(n, 10.0))],
            },
            ExrLayer {
                name: "normal".into(),
                channels: vec![
                    ch("X", vec![0.0; n]),
                    ch("Y", vec![1.0; n]),
                    ch("Z", ramp(n, 1e-3)),
                ],
            },
        ]
    }

    #[test]
    fn three_layers_round_trip_through_the_exr_crate() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("frame.exr");
        let (w, h) = (5, 3);
        write_exr(&path, w as u32, h as u32, &three_layers(w, h)).unwrap();

        let image = read_all_flat_layers_from_file(&path).unwrap();
        assert_eq!(image.layer_data.len(), 1);
        let part = &image.layer_data[0];
        assert_eq!(part.attributes.layer_name, Some(Text::from("beauty")));
        assert_eq!((part.size.width(), part.size.height()), (w, h));
        let names: Vec<String> = part
            .channel_data
            .list
            .iter()
            .map(|c| c.name.to_string())
            .collect();
        assert_eq!(
            names,
            ["A", "B", "G", "R", "depth.Z", "normal.X", "normal.Y", "normal.Z"]
        );
        let value = |name: &str, x: usize, y: usize| {
            let c = part
                .channel_data
                .list
                .iter()
                .find(|c| c.name == *name)
                .unwrap();
            match &c.sample_data {
                FlatSamples::F32(v) => v[y * w + x],
                other => panic!("{name} is not f32: {other:?}"),
            }
        };
        assert_eq!(value("R", 1, 0), 0.25);
        assert_eq!(value("G", 4, 2), -14.0);
        assert_eq!(value("depth.Z", 2, 1), 70.0);
        assert_eq!(value("normal.Y", 3, 2), 1.0);
        assert_eq!(value("normal.Z", 4, 2), 14.0 * 1e-3);
    }

    #[test]
    fn beauty_is_the_default_rgba_layer() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("frame.exr");
        write_exr(&path, 5, 3, &three_layers(5, 3)).unwrap();
        let image = read_first_rgba_layer_from_file(
            &path,
            |size, _| vec![[0.0f32; 4]; size.area()],
            |px: &mut Vec<[f32; 4]>, pos, (r, g, b, a): (f32, f32, f32, f32)| {
                px[pos.y() * 5 + pos.x()] = [r, g, b, a];
            },
        )
        .unwrap();
        assert_eq!(
            image.layer_data.channel_data.pixels[7],
            [1.75, -7.0, 0.125, 1.0]
        );
    }

    #[test]
    fn same_input_gives_the_same_bytes() {
        let dir = tempfile::tempdir().unwrap();
        let (a, b) = (dir.path().join("a.exr"), dir.path().join("b.exr"));
        write_exr(&a, 5, 3, &three_layers(5, 3)).unwrap();
        write_exr(&b, 5, 3, &three_layers(5, 3)).unwrap();
        assert_eq!(std::fs::read(a).unwrap(), std::fs::read(b).unwrap());
    }

    #[test]
    fn inconsistent_layers_are_rejected() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bad.exr");
        let mut layers = three_layers(2, 2);
        layers[1].channels[0].1.pop();
        let err = write_exr(&path, 2, 2, &layers).unwrap_err();
        assert!(err.to_string().contains("depth.Z") && err.to_string().contains("bad.exr"));

        let mut layers = three_layers(2, 2);
        layers[2].name = "depth".into();
        let err = write_exr(&path, 2, 2, &layers).unwrap_err();
        assert!(err.to_string().contains("depth.Z' appears twice"), "{err}");

        let mut layers = three_layers(2, 2);
        layers[1].name.clear();
        assert!(write_exr(&path, 2, 2, &layers).is_err());
        assert!(write_exr(&path, 2, 2, &[]).is_err());
        assert!(write_exr(&path, 0, 2, &three_layers(0, 2)).is_err());
        assert!(!path.exists());
    }

    #[test]
    fn a_window_reads_back_with_its_place_in_the_frame() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("tile.exr");
        let at = ExrWindow {
            frame: (5, 9),
            origin: (0, 6),
        };
        write_exr_window(&path, 5, 3, at, &three_layers(5, 3)).unwrap();
        let part = read_exr(&path).unwrap();
        assert_eq!((part.window, part.width, part.height), (at, 5, 3));
        assert_eq!(part.name, "beauty");
        let depth = part.channels.iter().find(|c| c.0 == "depth.Z").unwrap();
        assert_eq!(depth.1[7], 70.0);
        assert_eq!(part.channels.len(), 8);
    }
}
