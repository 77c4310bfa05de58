//! Brightness measurements and tone-preserving remaps shared by the generators and the filter.
//!
//! All values are the sRGB-encoded numbers stored in the image, in `[0, 1]`; see the module
//! documentation of [`crate::synth`] for why brightness is measured there.

use super::Image;

/// Rec. 709 luma of an encoded RGB triple (exactly `r` for greys, so grey images round-trip).
pub fn luma(rgb: [f32; 3]) -> f32 {
    let [r, g, b] = rgb;
    if r == g && g == b {
        r
    } else {
        0.2126 * r + 0.7152 * g + 0.0722 * b
    }
}

/// Displayed brightness of one pixel: its luma composited over white paper by its alpha, so a
/// transparent stroke texture measures the tone it shows on the page.
pub fn brightness(p: &image::Rgba<f32>) -> f32 {
    let a = p.0[3];
    a * luma([p.0[0], p.0[1], p.0[2]]) + (1.0 - a)
}

/// Per-pixel brightness plane, row-major.
pub fn brightness_plane(img: &Image) -> Vec<f32> {
    img.pixels().map(brightness).collect()
}

/// Mean of a plane (accumulated in f64 so large images do not drift).
pub fn mean(values: &[f32]) -> f32 {
    if values.is_empty() {
        return 0.0;
    }
    (values.iter().map(|&v| v as f64).sum::<f64>() / values.len() as f64) as f32
}

/// Population standard deviation of a plane: the "contrast" of a texture.
pub fn std_dev(values: &[f32]) -> f32 {
    if values.is_empty() {
        return 0.0;
    }
    let m = mean(values) as f64;
    let var = values.iter().map(|&v| (v as f64 - m).powi(2)).sum::<f64>() / values.len() as f64;
    var.sqrt() as f32
}

/// Box blur of radius `r` (a `2r + 1` square) of a `size x size` plane on the torus, as a
/// seamless tile wraps.
pub fn box_blur(plane: &[f32], size: u32, r: u32) -> Vec<f32> {
    let n = size as usize;
    let r = r as usize;
    let norm = 1.0 / (2 * r + 1) as f32;
    let pass = |src: &[f32], horizontal: bool| -> Vec<f32> {
        let at = |line: usize, k: usize| {
            if horizontal {
                src[line * n + k % n]
            } else {
                src[(k % n) * n + line]
            }
        };
        let mut out = vec![0.0; n * n];
        for line in 0..n {
            for k in 0..n {
                let sum: f32 = (k + n - r..=k + n + r).map(|j| at(line, j)).sum();
                let i = if horizontal {
                    line * n + k
                } else {
                    k * n + line
                };
                out[i] = sum * norm;
            }
        }
        out
    };
    pass(&pass(plane, true), false)
}

/// Fine grain of a seamless `size x size` tile: the standard deviation of what a 9 px box
/// blur removes (a scanned sheet of drawing paper measures 0.009).
pub fn fine_grain(plane: &[f32], size: u32) -> f32 {
    let high: Vec<f32> = plane
        .iter()
        .zip(box_blur(plane, size, 4))
        .map(|(v, low)| v - low)
        .collect();
    std_dev(&high)
}

/// Pearson correlation of the top and bottom halves of a `size x size` tile: near 1 when the
/// tile repeats itself inside (an echo), near 0 when it does not.
pub fn half_tile_correlation(plane: &[f32], size: u32) -> f32 {
    let half = (size / 2 * size) as usize;
    let (a, b) = (&plane[..half], &plane[half..2 * half]);
    let (ma, mb) = (mean(a) as f64, mean(b) as f64);
    let (mut ab, mut aa, mut bb) = (0.0, 0.0, 0.0);
    for (&x, &y) in a.iter().zip(b) {
        let (x, y) = (x as f64 - ma, y as f64 - mb);
        ab += x * y;
        aa += x * x;
        bb += y * y;
    }
    if aa == 0.0 || bb == 0.0 {
        return 0.0;
    }
    (ab / (aa * bb).sqrt()) as f32
}

/// Mean displayed brightness of an image.
pub fn mean_brightness(img: &Image) -> f32 {
    mean(&brightness_plane(img))
}

/// The image as [`super::save_png`] stores it: every channel rounded to 8 bits.
pub fn quantize_8bit(img: &Image) -> Image {
    let mut out = img.clone();
    for p in out.pixels_mut() {
        p.0 = p.0.map(|v| (v.clamp(0.0, 1.0) * 255.0).round() / 255.0);
    }
    out
}

/// Mean displayed brightness after 8-bit quantisation, i.e. the tone a renderer will
/// actually see from the written file.
pub fn mean_brightness_8bit(img: &Image) -> f32 {
    mean_brightness(&quantize_8bit(img))
}

/// Applies the tone curve `v -> v^gamma` to the colour channels (alpha untouched).
fn apply_gamma(img: &Image, gamma: f32) -> Image {
    let mut out = img.clone();
    for p in out.pixels_mut() {
        for c in &mut p.0[..3] {
            *c = c.clamp(0.0, 1.0).powf(gamma);
        }
    }
    out
}

/// Remaps an image to mean displayed brightness `target` with a power curve `v^gamma`.
///
/// A power curve keeps black and white where they are and never reorders two pixels, so the
/// grain, the strokes and the histogram's shape survive; only the mid-tones move. The mean is
/// monotone in `gamma`, found by bisection on `ln gamma` to within `1e-5`. Returns `None` when
/// the target lies outside what the curve can reach (e.g. a pure black-and-white image).
pub fn remap_to_mean(img: &Image, target: f32) -> Option<Image> {
    let (mut lo, mut hi) = (-6.0f32, 6.0f32); // ln gamma; brightness falls as gamma grows
    let mut best = None;
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        let candidate = apply_gamma(img, mid.exp());
        let m = mean_brightness(&candidate);
        let err = (m - target).abs();
        if best.as_ref().is_none_or(|(e, _)| err < *e) {
            best = Some((err, candidate));
        }
        if err < 1e-5 {
            break;
        }
        if m > target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    best.filter(|(e, _)| *e < 1e-4).map(|(_, img)| img)
}

/// How visible the wrap-around seams of a tile are, as mean absolute brightness differences
/// across a pixel boundary (averaged along the boundary).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeamReport {
    /// Across the wrap-around boundary from the last column to the first.
    pub seam_x: f32,
    /// Mean over the interior column boundaries.
    pub interior_x_mean: f32,
    /// Largest interior column boundary.
    pub interior_x_max: f32,
    /// Across the wrap-around boundary from the last row to the first.
    pub seam_y: f32,
    /// Mean over the interior row boundaries.
    pub interior_y_mean: f32,
    /// Largest interior row boundary.
    pub interior_y_max: f32,
}

impl SeamReport {
    /// True when neither seam stands out more than `margin` above the most visible interior
    /// boundary. (A single interior boundary varies a lot: a vertical stroke edge can fall on
    /// it; a real seam cuts every mark and exceeds them all.)
    pub fn is_seamless(&self, margin: f32) -> bool {
        self.seam_x <= self.interior_x_max + margin && self.seam_y <= self.interior_y_max + margin
    }
}

/// Measures the seams of `img` on the torus; images narrower than 2 pixels report zeros.
pub fn seam_report(img: &Image) -> SeamReport {
    let (w, h) = img.dimensions();
    if w < 2 || h < 2 {
        return SeamReport {
            seam_x: 0.0,
            interior_x_mean: 0.0,
            interior_x_max: 0.0,
            seam_y: 0.0,
            interior_y_mean: 0.0,
            interior_y_max: 0.0,
        };
    }
    let b = brightness_plane(img);
    let at = |x: u32, y: u32| b[(y * w + x) as usize];
    let col = |x0: u32, x1: u32| {
        mean(
            &(0..h)
                .map(|y| (at(x0, y) - at(x1, y)).abs())
                .collect::<Vec<_>>(),
        )
    };
    let row = |y0: u32, y1: u32| {
        mean(
            &(0..w)
                .map(|x| (at(x, y0) - at(x, y1)).abs())
                .collect::<Vec<_>>(),
        )
    };
    let cols: Vec<f32> = (0..w - 1).map(|x| col(x, x + 1)).collect();
    let rows: Vec<f32> = (0..h - 1).map(|y| row(y, y + 1)).collect();
    SeamReport {
        seam_x: col(w - 1, 0),
        interior_x_mean: mean(&cols),
        interior_x_max: cols.iter().copied().fold(0.0, f32::max),
        seam_y: row(h - 1, 0),
        interior_y_mean: mean(&rows),
        interior_y_max: rows.iter().copied().fold(0.0, f32::max),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_blur_keeps_the_mean_and_wraps() {
        let mut plane = vec![0.0; 16];
        plane[0] = 9.0;
        let out = box_blur(&plane, 4, 1);
        assert!((out.iter().sum::<f32>() - 9.0).abs() < 1e-5);
        // The corner spreads across both wrapped edges: (3, 3) is a neighbour of (0, 0).
        assert!((out[15] - 1.0).abs() < 1e-6);
        assert_eq!(out[2 * 4 + 2], 0.0);
    }

    #[test]
    fn a_tile_that_repeats_inside_correlates_one_and_a_flat_one_has_no_grain() {
        // Rows 0..4 repeat as rows 4..8: the halves are one image.
        let plane: Vec<f32> = (0..64).map(|i| ((i % 32) * 7 % 11) as f32).collect();
        assert!((half_tile_correlation(&plane, 8) - 1.0).abs() < 1e-6);
        let inverted: Vec<f32> = (0..64)
            .map(|i| if i < 32 { plane[i] } else { -plane[i] })
            .collect();
        assert!((half_tile_correlation(&inverted, 8) + 1.0).abs() < 1e-6);
        assert_eq!(fine_grain(&[0.5; 64], 8), 0.0);
        assert_eq!(half_tile_correlation(&[0.5; 64], 8), 0.0);
    }
}
