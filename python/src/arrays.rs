//! Rendered and read layers as numpy arrays: (H, W, C) float32, row 0 at the top, or (H, W)
//! for a one-channel layer (depth, luminance). A layer is copied once, from the film into the
//! array's own buffer, which numpy then owns.

use numpy::ndarray::{Array2, Array3};
use numpy::{IntoPyArray, PyArrayDyn};
use pyo3::prelude::*;

/// `pixels` (four values each, `channels` of them used) as an array of `height` rows.
pub fn from_pixels<'py>(
    py: Python<'py>,
    pixels: &[[f32; 4]],
    channels: usize,
    (width, height): (usize, usize),
) -> Bound<'py, PyArrayDyn<f32>> {
    let data: Vec<f32> = if channels == 4 {
        pixels.as_flattened().to_vec()
    } else {
        pixels
            .iter()
            .flat_map(|p| p[..channels].iter().copied())
            .collect()
    };
    shaped(py, data, channels, (width, height))
}

/// Planar channels (an EXR's) interleaved into one array.
pub fn from_planes<'py>(
    py: Python<'py>,
    planes: &[&[f32]],
    (width, height): (usize, usize),
) -> Bound<'py, PyArrayDyn<f32>> {
    let n = width * height;
    let mut data = Vec::with_capacity(n * planes.len());
    for i in 0..n {
        data.extend(planes.iter().map(|p| p.get(i).copied().unwrap_or(0.0)));
    }
    shaped(py, data, planes.len(), (width, height))
}

fn shaped(
    py: Python<'_>,
    data: Vec<f32>,
    channels: usize,
    (width, height): (usize, usize),
) -> Bound<'_, PyArrayDyn<f32>> {
    if channels == 1 {
        let a = Array2::from_shape_vec((height, width), data).expect("one value per pixel");
        a.into_dyn().into_pyarray(py)
    } else {
        let a = Array3::from_shape_vec((height, width, channels), data)
            .expect("channels values per pixel");
        a.into_dyn().into_pyarray(py)
    }
}
