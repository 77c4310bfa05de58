//! Every layer of an OpenEXR file, as `io::write_exr` lays them out (the inverse of it): the
//! unprefixed channels of a part form the layer the part is named after (`Ci`: R, G, B, A;
//! `beauty` when the part has no name) and `layer.channel` channels the layer before the last
//! dot (`T00.R`, `sunlight.Y`, `depth.Z`). Samples of any type are read as f32, row 0 at the
//! top.

use std::io::Cursor;
use std::path::Path;

use super::load::refused;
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
    let bytes = crate::io::current()
        .read(path, crate::io::cap::IMAGE, "an image")
        .map_err(|e| refused(path, e))?;
    let meta = exr::meta::MetaData::read_from_buffered(Cursor::new(&bytes), false)
        .map_err(|e| undecodable(path, e))?;
    check_sizes(path, &meta)?;
    let image = crate::io::decode_flat(bytes).map_err(|e| undecodable(path, e))?;
    let parts = image.layer_data.iter().map(|part| {
        let channels = part
            .channel_data
            .list
            .iter()
            .map(|c| (c.name.to_string(), c.sample_data.values_as_f32().collect()));
        (part.attributes.layer_name.as_ref(), channels.collect())
    });
    Ok(group(meta_size(&meta), parts))
}

/// The layers of `path` as [`read_exr_layers`] gives them, from the header alone: every
/// channel named, none with samples. Cheap, for checking a sequence before it starts.
pub fn read_exr_header(path: &Path) -> Result<ExrLayers, TextureError> {
    let full = crate::io::current()
        .check(path)
        .map_err(|e| refused(path, e))?;
    let meta =
        exr::meta::MetaData::read_from_file(full, false).map_err(|e| undecodable(path, e))?;
    check_sizes(path, &meta)?;
    let parts = meta.headers.iter().map(|h| {
        let channels = h
            .channels
            .list
            .iter()
            .map(|c| (c.name.to_string(), Vec::new()));
        (h.own_attributes.layer_name.as_ref(), channels.collect())
    });
    Ok(group(meta_size(&meta), parts))
}

/// Every part's size within the budget, and one size for all.
fn check_sizes(path: &Path, meta: &exr::meta::MetaData) -> Result<(), TextureError> {
    for h in &meta.headers {
        let s = h.layer_size;
        crate::io::check_size(path, s.width() as u64, s.height() as u64)?;
    }
    if meta
        .headers
        .windows(2)
        .any(|w| w[0].layer_size != w[1].layer_size)
    {
        return Err(TextureError::Unsupported {
            path: path.to_path_buf(),
            message: "parts of different sizes".into(),
        });
    }
    Ok(())
}

fn meta_size(meta: &exr::meta::MetaData) -> (u32, u32) {
    let dim = |n: usize| u32::try_from(n).unwrap_or(u32::MAX);
    meta.headers.first().map_or((0, 0), |h| {
        (dim(h.layer_size.width()), dim(h.layer_size.height()))
    })
}

type Part<'a> = (Option<&'a exr::prelude::Text>, Vec<(String, Vec<f32>)>);

/// Channels grouped into layers: a part's unprefixed channels form the layer named after the
/// part (and come first), `layer.channel` channels the layer before the last dot.
fn group<'a>((width, height): (u32, u32), parts: impl Iterator<Item = Part<'a>>) -> ExrLayers {
    let mut layers: Vec<ExrLayer> = Vec::new();
    for (name, mut channels) in parts {
        let own = name.map_or_else(|| UNNAMED_LAYER.to_string(), |t| t.to_string());
        channels.sort_by(|a, b| (a.0.contains('.'), &a.0).cmp(&(b.0.contains('.'), &b.0)));
        for (full, samples) in channels {
            let (layer, channel) = match full.rsplit_once('.') {
                Some((l, ch)) => (l.to_string(), ch.to_string()),
                None => (own.clone(), full),
            };
            match layers.iter_mut().find(|l| l.name == layer) {
                Some(l) => l.channels.push((channel, samples)),
                None => layers.push(ExrLayer {
                    name: layer,
                    channels: vec![(channel, samples)],
                }),
            }
        }
    }
    ExrLayers {
        width,
        height,
        layers,
    }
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
        let channels: Vec<&str> = got.layers[0]
            .channels
            .iter()
            .map(|c| c.0.as_str())
            .collect();
        assert_eq!(channels, ["A", "B", "G", "R"]);
        assert_eq!(got.layers[0].channels[3].1, [0.25, 0.5]);
        assert_eq!(got.layers[1].channels, [ch("Y", &[0.125, 0.75])]);
        assert_eq!(got.layers[2].channels[1], ch("Y", &[5.0, 6.0]));
        // The header names the same layers and channels, without samples.
        let header = read_exr_header(&path).unwrap();
        assert_eq!((header.width, header.height), (2, 1));
        for (h, l) in header.layers.iter().zip(&got.layers) {
            assert_eq!(h.name, l.name);
            let names = |x: &ExrLayer| x.channels.iter().map(|c| c.0.clone()).collect::<Vec<_>>();
            assert_eq!(names(h), names(l));
            assert!(h.channels.iter().all(|c| c.1.is_empty()));
        }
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
