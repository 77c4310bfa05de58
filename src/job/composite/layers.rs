//! Image layers as parameter values: each binding's file read (once per file), its layer
//! picked and shaped to the parameter's type, as one register per pixel.
//!
//! Shapes: a colour parameter takes a layer's R, G and B (a render's `Ci`, `T00`), or a
//! one-channel layer as grey (the language's own float-to-colour broadcast); a float
//! parameter takes a one-channel layer (`sunlight`: Y) or one named channel (`Ci.A`). A PNG
//! (or JPEG) gives a colour parameter its sRGB-decoded RGB and a float parameter its first
//! channel (grey, or red) as stored, 0..1 without decoding, as masks are painted. Values are
//! read as stored: a render's layers are premultiplied by coverage, which is 1 wherever
//! geometry fills the pixel.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use glam::Vec4;

use crate::io::ExrLayer;
use crate::texture::{
    read_exr_header, read_exr_layers, ColorSpace, ExrLayers, Texture, TextureError,
};
use crate::types::Type;

use super::{Binding, CompositeError, Source};

/// How much of each file to read.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(super) enum Read {
    /// Every pixel.
    #[default]
    Pixels,
    /// EXR headers only: layers, channels and sizes are checked, their planes are empty (a
    /// PNG or JPEG is decoded either way, for its errors in plain words).
    Headers,
}

/// The files read so far: each EXR once, each image once per decoding.
#[derive(Default)]
struct Files {
    read: Read,
    exrs: HashMap<PathBuf, ExrLayers>,
    images: HashMap<(PathBuf, ColorSpace), Texture>,
}

/// The values of each binding (in order) as registers, row 0 at the top, and the size they
/// share (with [`Read::Headers`], every check and empty EXR planes).
pub(super) fn planes(
    bindings: &[Binding],
    types: &[Type],
    read: Read,
) -> Result<(u32, u32, Vec<Vec<Vec4>>), CompositeError> {
    let mut files = Files {
        read,
        ..Files::default()
    };
    let mut size: Option<(PathBuf, u32, u32)> = None;
    let mut out = Vec::with_capacity(bindings.len());
    for (b, &ty) in bindings.iter().zip(types) {
        let file = b.source.file();
        let (w, h, plane) = match &b.source {
            Source::Exr { layer, .. } => exr_plane(&mut files, file, layer, &b.param, ty)?,
            Source::Image { .. } => image_plane(&mut files, file, ty)?,
        };
        match &size {
            Some((first, fw, fh)) if (*fw, *fh) != (w, h) => {
                return Err(CompositeError::Sizes {
                    first: first.clone(),
                    first_size: (*fw, *fh),
                    file: file.to_path_buf(),
                    size: (w, h),
                })
            }
            Some(_) => {}
            None => size = Some((file.to_path_buf(), w, h)),
        }
        out.push(plane);
    }
    let (_, w, h) = size.ok_or(CompositeError::NoLayers)?;
    Ok((w, h, out))
}

type Plane = (u32, u32, Vec<Vec4>);

fn file_error(file: &Path) -> impl Fn(TextureError) -> CompositeError + '_ {
    move |error| CompositeError::File {
        file: file.to_path_buf(),
        error,
    }
}

/// Parameter `param` (of type `ty`) from `layer` of the EXR `file`.
fn exr_plane(
    files: &mut Files,
    file: &Path,
    layer: &str,
    param: &str,
    ty: Type,
) -> Result<Plane, CompositeError> {
    if !files.exrs.contains_key(file) {
        let exr = match files.read {
            Read::Pixels => read_exr_layers(file),
            Read::Headers => read_exr_header(file),
        };
        let exr = exr.map_err(file_error(file))?;
        files.exrs.insert(file.to_path_buf(), exr);
    }
    let exr = &files.exrs[file];
    let channels = pick(exr, file, layer)?;
    let regs = shape(&channels, ty).ok_or_else(|| CompositeError::Shape {
        param: param.to_string(),
        ty,
        file: file.to_path_buf(),
        layer: layer.to_string(),
        channels: channels.iter().map(|c| c.0.to_string()).collect(),
    })?;
    Ok((exr.width, exr.height, regs))
}

/// A parameter of type `ty` from the PNG or JPEG `file` (see the module docs).
fn image_plane(files: &mut Files, file: &Path, ty: Type) -> Result<Plane, CompositeError> {
    let cs = if ty == Type::Color {
        ColorSpace::Auto
    } else {
        ColorSpace::Linear
    };
    let key = (file.to_path_buf(), cs);
    if !files.images.contains_key(&key) {
        // The texture loader reads anywhere; a layer file is confined like every input.
        crate::io::current()
            .check(file)
            .map_err(|e| file_error(file)(TextureError::Refused(e)))?;
        let t = Texture::load(file, cs).map_err(file_error(file))?;
        files.images.insert(key.clone(), t);
    }
    let t = &files.images[&key];
    let (w, h) = (t.width(), t.height());
    let regs = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .map(|(x, y)| {
            let v = t.texel(0, x, y).unwrap_or(Vec4::ZERO);
            match ty {
                Type::Color => v.truncate().extend(0.0),
                _ => Vec4::splat(v.x),
            }
        })
        .collect();
    Ok((w, h, regs))
}

/// The channels `layer` names: a layer, or one channel of one (`Ci.A`).
fn pick<'a>(
    exr: &'a ExrLayers,
    file: &Path,
    layer: &str,
) -> Result<Vec<(&'a str, &'a [f32])>, CompositeError> {
    let all = |l: &'a ExrLayer| {
        l.channels
            .iter()
            .map(|(n, v)| (n.as_str(), v.as_slice()))
            .collect()
    };
    if let Some(l) = exr.layers.iter().find(|l| l.name == layer) {
        return Ok(all(l));
    }
    let one = layer.rsplit_once('.').and_then(|(l, c)| {
        let l = exr.layers.iter().find(|x| x.name == l)?;
        l.channels
            .iter()
            .find(|(n, _)| n == c)
            .map(|(n, v)| vec![(n.as_str(), v.as_slice())])
    });
    one.ok_or_else(|| CompositeError::NoLayer {
        file: file.to_path_buf(),
        layer: layer.to_string(),
        layers: exr.layers.iter().map(|l| l.name.clone()).collect(),
    })
}

/// The registers of a parameter of type `ty` read from `channels`, if their shape fits it.
fn shape(channels: &[(&str, &[f32])], ty: Type) -> Option<Vec<Vec4>> {
    let named = |n: &str| channels.iter().find(|c| c.0 == n).map(|c| c.1);
    match (ty, channels) {
        (Type::Float, [(_, v)]) => Some(v.iter().map(|&x| Vec4::splat(x)).collect()),
        (Type::Color, [(_, v)]) => Some(v.iter().map(|&x| Vec4::new(x, x, x, 0.0)).collect()),
        (Type::Color, _) => {
            let (r, g, b) = (named("R")?, named("G")?, named("B")?);
            Some(
                r.iter()
                    .zip(g)
                    .zip(b)
                    .map(|((&r, &g), &b)| Vec4::new(r, g, b, 0.0))
                    .collect(),
            )
        }
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shapes_fit_their_types_or_nothing() {
        let y = [0.5f32, 0.25];
        let (r, g, b, a) = ([1.0f32, 2.0], [3.0f32, 4.0], [5.0f32, 6.0], [1.0f32, 1.0]);
        let one = [("Y", &y[..])];
        let rgba = [("A", &a[..]), ("B", &b[..]), ("G", &g[..]), ("R", &r[..])];
        assert_eq!(
            shape(&one, Type::Float).unwrap(),
            [Vec4::splat(0.5), Vec4::splat(0.25)]
        );
        assert_eq!(
            shape(&one, Type::Color).unwrap(),
            [
                Vec4::new(0.5, 0.5, 0.5, 0.0),
                Vec4::new(0.25, 0.25, 0.25, 0.0)
            ]
        );
        assert_eq!(
            shape(&rgba, Type::Color).unwrap(),
            [Vec4::new(1.0, 3.0, 5.0, 0.0), Vec4::new(2.0, 4.0, 6.0, 0.0)]
        );
        assert_eq!(shape(&rgba, Type::Float), None);
        let xy = [("X", &r[..]), ("Y", &g[..])];
        assert_eq!(shape(&xy, Type::Color), None);
    }
}
