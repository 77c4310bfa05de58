//! Every layer of an OpenEXR file, as `io::write_exr` lays them out (the inverse of it): the
//! unprefixed channels of a part form the layer the part is named after (`Ci`: R, G, B, A;
//! `beauty` when the part has no name) and `layer.channel` channels the layer before the last
//! dot (`T00.R`, `sunlight.Y`, `depth.Z`). Samples of any type are read as f32, row 0 at the
//! top.

use std::io::Cursor;
use std::path::Path;

use super::TextureError;
use crate::io::ExrLayer;

/// An EXR's size and layers, in the order their first channels appear (unprefixed first).
#[derive(Debug, Clone, PartialEq)]
pub struct ExrLayers {
    pub width: u32,
    pub height: u32,
    pub layers: Vec<ExrLayer>,
}

/// The name of a part's unprefixed layer when the part has none.
pub const UNNAMED_LAYER: &str = "beauty";

/// Reads every channel of `path` (through the path policy, size-capped, its pixel count checked
/// against the budget before decoding). All parts of a multi-part file must have one size.
pub fn read_exr_layers(path: &Path) -> Result<ExrLayers, TextureError> {
    use exr::prelude::{read, ReadChannels, ReadLayers};
    let bytes = crate::io::policy::current()
        .read(path, crate::io::policy::cap::IMAGE, "an image")
        .map_err(|e| match e {
            crate::io::PathError::Missing { .. } => TextureError::Missing {
                path: path.to_path_buf(),
            },
            other => TextureError::Refused(other),
        })?;
    let meta = exr::meta::MetaData::read_from_buffered(Cursor::new(&bytes), false)
        .map_err(|e| undecodable(path, e))?;
    for h in &meta.headers {
        let s = h.layer_size;
        super::load::check_pixels(path, s.width() as u64, s.height() as u64)?;
    }
    let image = read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .all_layers()
        .all_attributes()
        .from_buffered(Cursor::new(bytes))
        .map_err(|e| undecodable(path, e))?;
    let mut size = None;
    let mut layers: Vec<ExrLayer> = Vec::new();
    for part in &image.layer_data {
        let s = (part.size.width(), part.size.height());
        if *size.get_or_insert(s) != s {
            return Err(TextureError::Unsupported {
                path: path.to_path_buf(),
                message: "parts of different sizes".into(),
            });
        }
        let own = part
            .attributes
            .layer_name
            .as_ref()
            .map_or_else(|| UNNAMED_LAYER.to_string(), |t| t.to_string());
        let mut channels: Vec<_> = part.channel_data.list.iter().collect();
        // Unprefixed channels (the part's own layer) first, then by name.
        channels.sort_by_key(|c| (c.name.to_string().contains('.'), c.name.to_string()));
        for c in channels {
            let full = c.name.to_string();
            let (layer, channel) = match full.rsplit_once('.') {
                Some((l, ch)) => (l.to_string(), ch.to_string()),
                None => (own.clone(), full.clone()),
            };
            let samples = c.sample_data.values_as_f32().collect();
            match layers.iter_mut().find(|l| l.name == layer) {
                Some(l) => l.channels.push((channel, samples)),
                None => layers.push(ExrLayer {
                    name: layer,
                    channels: vec![(channel, samples)],
                }),
            }
        }
    }
    let (w, h) = size.unwrap_or((0, 0));
    let dim = |n: usize| u32::try_from(n).unwrap_or(u32::MAX);
    Ok(ExrLayers {
        width: dim(w),
        height: dim(h),
        layers,
    })
}

fn undecodable(path: &Path, e: exr::error::Error) -> TextureError {
    match e {
        exr::error::Error::NotSupported(message) => TextureError::Unsupported {
            path: path.to_path_buf(),
            message: format!("OpenEXR feature not supported: {message}"),
        },
        other => TextureError::Undecodable {
            path: path.to_path_buf(),
            message: other.to_string(),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::write_exr;

    #[test]
    fn layers_read_back_as_written() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("l.exr");
        let ch = |n: &str, v: &[f32]| (n.to_string(), v.to_vec());
        let written = vec![
            ExrLayer {
                name: "Ci".into(),
                channels: vec![
                    ch("R", &[0.25, 0.5]),
                    ch("G", &[1.0, 2.0]),
                    ch("B", &[-1.0, 0.0]),
                    ch("A", &[1.0, 1.0]),
                ],
            },
            ExrLayer {
                name: "S".into(),
                channels: vec![ch("Y", &[0.125, 0.75])],
            },
            ExrLayer {
                name: "a.b".into(),
                channels: vec![ch("X", &[3.0, 4.0]), ch("Y", &[5.0, 6.0])],
            },
        ];
        write_exr(&path, 2, 1, &written).unwrap();
        let got = read_exr_layers(&path).unwrap();
        assert_eq!((got.width, got.height), (2, 1));
        let names: Vec<&str> = got.layers.iter().map(|l| l.name.as_str()).collect();
        assert_eq!(names, ["Ci", "S", "a.b"]);
        let channels: Vec<&str> = got.layers[0].channels.iter().map(|c| c.0.as_str()).collect();
        assert_eq!(channels, ["A", "B", "G", "R"]);
        assert_eq!(got.layers[0].channels[3].1, [0.25, 0.5]);
        assert_eq!(got.layers[1].channels, [ch("Y", &[0.125, 0.75])]);
        assert_eq!(got.layers[2].channels[1], ch("Y", &[5.0, 6.0]));
    }

    #[test]
    fn a_file_that_is_not_an_exr_is_named() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("not.exr");
        std::fs::write(&path, b"hello").unwrap();
        let e = read_exr_layers(&path).unwrap_err();
        assert!(e.to_string().contains("not.exr"), "{e}");
        let missing = read_exr_layers(&dir.path().join("none.exr")).unwrap_err();
        assert!(matches!(missing, TextureError::Missing { .. }), "{missing}");
    }
}
