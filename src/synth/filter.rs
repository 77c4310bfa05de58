//! The texture-synthesis filter of the thesis, chapter 5 (Du, "Barycentric shading with
//! transparent multi-textures", 2017, §5.2–5.3).
//!
//! For every pixel `(u, v)` a region is laid around it by a kernel; with `avg` the kernel-
//! weighted mean brightness of the region, `max` / `min` its brightest / dimmest pixel and
//! `goal` the user's goal brightness, the thesis's equation is applied *exactly*:
//!
//! ```text
//! C'(u,v) = C(u,v) + avg - max    if avg >= goal   (region too bright: darken)
//! C'(u,v) = C(u,v) + avg - min    if avg <  goal   (region too dark: lighten)
//! ```
//!
//! Since `avg <= max` the first case never brightens and since `avg >= min` the second never
//! darkens, matching §5.2's "brighter areas become darker and darker areas become brighter".
//! (The §5.2 prose says "set to a lighter color" in both branches; the equation and the figure
//! show the second branch is a typo for "darker", so the equation is what is implemented.)
//!
//! Decisions the thesis leaves open, and why they were made this way:
//! - **Clamping.** The result is clamped to `[0, 1]` after every iteration: the thesis ran in
//!   Processing, whose colour values saturate at 0 and 255, and a pixel at the region minimum
//!   of a high-contrast region can otherwise leave the range (`min + avg - max < 0`).
//! - **Jacobi iteration.** Each iteration reads only the previous iteration's whole image and
//!   writes a new one (a filter pass, as Processing's `filter()` does). Updating in place would
//!   make the result depend on scan order and thread count; Jacobi keeps it deterministic.
//! - **Toroidal borders.** Regions wrap around the edges. Tone textures tile, so the pixel to
//!   the left of column 0 *is* the last column; any other border rule would treat the edges
//!   differently from the interior and print a seam into a seamless tile.
//! - **Region statistics.** `avg` uses the kernel's weights; `max`/`min` range over the
//!   kernel's support (every pixel with a non-zero weight), unweighted, as a dilation/erosion
//!   structuring element does (§5.3 describes the filter as dilation or erosion).
//! - **Colour.** `C` is "the pixel brightness" (§5.3), so the equation runs on the Rec. 709
//!   luma of the encoded RGB values and the resulting brightness change is added equally to
//!   R, G and B. Running it per channel would pull every channel to the same grey goal and
//!   wash the colour out; a luma shift keeps the hue differences the thesis's Fig. 6.2 shows
//!   surviving. Alpha is left untouched.
//! - **Encoding.** Values are the image's sRGB-encoded numbers: the goal is a brightness as the
//!   user sees it on screen (the thesis's goals 58 and 127 are 8-bit encoded values; pass
//!   `58.0 / 255.0`).
//!
//! Behaviour under iteration (measured on generated hatching and on the pencil hatching
//! scans in `shared/assets`, pinned by tests in `tests/it/synth_filter.rs`): the correction of a
//! pass is a local contrast (`max - avg` or `avg - min`), not the distance to the goal, so one
//! pass moves the mean towards the goal by up to the texture's local contrast and with a 5x5
//! kernel typically *overshoots* it; the next pass flips branch and the mean oscillates around
//! the goal without converging. §5.3 says many iterations end in "a completely gray" texture;
//! with the equation as stated and clamping, the measured trend beyond a few passes is the
//! opposite: contrast grows as pixels saturate at 0 and 1 (without the clamp the values
//! diverge, reaching +-50 after 8 passes on the pencil scan). Few passes (1–4) are the useful
//! range.

use super::measure::{luma, mean, std_dev};
use super::{Image, SynthError};
use rayon::prelude::*;

/// The shape of the region around each pixel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KernelShape {
    /// Every pixel of the `k x k` square, equal weights.
    Box,
    /// Pixels with `dx^2 + dy^2 <= r^2`, `r = (k - 1) / 2`, equal weights (a 3-wide disk is a
    /// plus sign).
    Disk,
    /// The whole `k x k` square weighted by `exp(-d^2 / (2 sigma^2))`, `sigma = k / 6`, so the
    /// square spans +-3 sigma.
    Gauss,
}

/// What one run of the filter did, for a CLI to print.
#[derive(Debug, Clone, PartialEq)]
pub struct SynthReport {
    /// Mean brightness of the result.
    pub mean: f32,
    /// Contrast of the result: the standard deviation of its brightness.
    pub contrast: f32,
    /// Mean brightness before the first iteration (index 0) and after each iteration
    /// (index `i`), `iterations + 1` entries.
    pub iteration_means: Vec<f32>,
}

/// Kernel support as pixel offsets with their weights.
struct Kernel {
    taps: Vec<(i32, i32, f32)>,
    weight_sum: f32,
}

/// The widest kernel: a region of a million taps.
const MAX_KERNEL: usize = 1025;

/// An odd width from 1 to [`MAX_KERNEL`], so the region is centred on its pixel.
fn valid_width(size: usize) -> Result<(), SynthError> {
    if size == 0 || size.is_multiple_of(2) || size > MAX_KERNEL {
        return Err(SynthError::InvalidKernel(size));
    }
    Ok(())
}

impl Kernel {
    fn new(size: usize, shape: KernelShape) -> Result<Kernel, SynthError> {
        valid_width(size)?;
        let r = (size / 2) as i32;
        let sigma = size as f32 / 6.0;
        let mut taps = Vec::with_capacity(size * size);
        for dy in -r..=r {
            for dx in -r..=r {
                let d2 = (dx * dx + dy * dy) as f32;
                let w = match shape {
                    KernelShape::Box => 1.0,
                    KernelShape::Disk if dx * dx + dy * dy <= r * r => 1.0,
                    KernelShape::Disk => continue,
                    KernelShape::Gauss => (-d2 / (2.0 * sigma * sigma)).exp(),
                };
                taps.push((dx, dy, w));
            }
        }
        let weight_sum = taps.iter().map(|t| t.2).sum();
        Ok(Kernel { taps, weight_sum })
    }
}

/// One Jacobi pass of the chapter-5 equation over a brightness plane on the torus.
fn step(plane: &[f32], w: usize, h: usize, goal: f32, kernel: &Kernel) -> Vec<f32> {
    let mut out = vec![0.0; plane.len()];
    out.par_chunks_mut(w).enumerate().for_each(|(y, row)| {
        for (x, o) in row.iter_mut().enumerate() {
            let (mut sum, mut max, mut min) = (0.0f32, f32::MIN, f32::MAX);
            for &(dx, dy, wt) in &kernel.taps {
                let sx = (x as i64 + dx as i64).rem_euclid(w as i64) as usize;
                let sy = (y as i64 + dy as i64).rem_euclid(h as i64) as usize;
                let c = plane[sy * w + sx];
                sum += wt * c;
                max = max.max(c);
                min = min.min(c);
            }
            let avg = sum / kernel.weight_sum;
            let c = plane[y * w + x];
            let next = if avg >= goal {
                c + avg - max
            } else {
                c + avg - min
            };
            *o = next.clamp(0.0, 1.0);
        }
    });
    out
}

/// Refuses a run over the budget's filter work (every pass reads each of the kernel's taps,
/// at most `kernel`², for every pixel) or with a kernel that is not an odd width up to 1025:
/// known from the image's header, so checked before it is decoded.
pub fn check_work(size: (u32, u32), kernel: usize, iterations: u32) -> Result<(), SynthError> {
    valid_width(kernel)?;
    let pixels = u64::from(size.0) * u64::from(size.1);
    let work = pixels
        .saturating_mul((kernel * kernel) as u64)
        .saturating_mul(u64::from(iterations));
    let what = format!(
        "synth of a {} x {} image with a {kernel} px kernel, {iterations} passes",
        size.0, size.1
    );
    crate::budget::check(crate::budget::Limit::FilterWork, work, what)?;
    Ok(())
}

/// Runs the chapter-5 synthesis filter for `iterations` passes with a `kernel x kernel`
/// region (`kernel` odd, >= 1) of the given `shape`, pulling the image's brightness towards
/// `goal` (in `[0, 1]`, sRGB-encoded) while keeping its marks. Returns the filtered image and a
/// report of its mean, contrast and the mean after every pass.
pub fn synth(
    img: &Image,
    goal: f32,
    kernel: usize,
    iterations: u32,
    shape: KernelShape,
) -> Result<(Image, SynthReport), SynthError> {
    if !(0.0..=1.0).contains(&goal) {
        return Err(SynthError::InvalidGoal(goal));
    }
    let (w, h) = img.dimensions();
    if w == 0 || h == 0 {
        return Err(SynthError::EmptyImage(format!("{w}x{h}")));
    }
    check_work((w, h), kernel, iterations)?;
    let kernel = Kernel::new(kernel, shape)?;
    let start: Vec<f32> = img
        .pixels()
        .map(|p| luma([p.0[0], p.0[1], p.0[2]]).clamp(0.0, 1.0))
        .collect();
    let mut plane = start.clone();
    let mut iteration_means = vec![mean(&plane)];
    for _ in 0..iterations {
        plane = step(&plane, w as usize, h as usize, goal, &kernel);
        iteration_means.push(mean(&plane));
    }
    let mut out = img.clone();
    for ((p, &before), &after) in out.pixels_mut().zip(&start).zip(&plane) {
        let delta = after - before;
        for c in &mut p.0[..3] {
            *c = (*c + delta).clamp(0.0, 1.0);
        }
    }
    let report = SynthReport {
        mean: mean(&plane),
        contrast: std_dev(&plane),
        iteration_means,
    };
    Ok((out, report))
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::Rgba;

    fn grey(w: u32, h: u32, f: impl Fn(u32, u32) -> f32) -> Image {
        Image::from_fn(w, h, |x, y| {
            let v = f(x, y);
            Rgba([v, v, v, 1.0])
        })
    }

    fn close(a: f32, b: f32) -> bool {
        (a - b).abs() < 1e-5
    }

    #[test]
    fn hand_computed_5x5_box_3x3() {
        // C(x, y) = a[x] + b[y], a = [0.0, 0.1, 0.2, 0.3, 0.4], b = [0.0, 0.2, 0.4, 0.1, 0.3].
        // For a sum image the 3x3 region statistics split by axis (columns x-1..x+1 and rows
        // y-1..y+1, wrapped):
        //   x: cols      mean(a)  max(a) min(a)     y: rows     mean(b)  max(b) min(b)
        //   0: 4,0,1     0.5/3    0.4    0.0        0: 4,0,1    0.5/3    0.3    0.0
        //   1: 0,1,2     0.1      0.2    0.0        1: 0,1,2    0.2      0.4    0.0
        //   2: 1,2,3     0.2      0.3    0.1        2: 1,2,3    0.7/3    0.4    0.1
        //   3: 2,3,4     0.3      0.4    0.2        3: 2,3,4    0.8/3    0.4    0.1
        //   4: 3,4,0     0.7/3    0.4    0.0        4: 3,4,0    0.4/3    0.3    0.0
        // avg = mean(a)+mean(b), max = max(a)+max(b), min = min(a)+min(b).
        // Goal 0.42: "avg >= goal" holds for (x,y) with mean(a)[x] + mean(b)[y] >= 0.42 (no
        // sum lies within 0.01 of the goal, so float rounding cannot flip a branch).
        let a = [0.0f32, 0.1, 0.2, 0.3, 0.4];
        let b = [0.0f32, 0.2, 0.4, 0.1, 0.3];
        let img = grey(5, 5, |x, y| a[x as usize] + b[y as usize]);
        let (out, report) = synth(&img, 0.42, 3, 1, KernelShape::Box).expect("synth");
        // Five pixels worked through in full:
        // (0,0): C=0.0, avg=0.5/3+0.5/3=1/3 < 0.42 -> C + avg - min = 0 + 1/3 - 0 = 1/3.
        // (3,3): C=0.4, avg=0.3+0.8/3=0.5667 >= 0.42 -> 0.4 + 0.5667 - (0.4+0.4) = 0.1667.
        // (2,1): C=0.4, avg=0.2+0.2=0.4 < 0.42 -> 0.4 + 0.4 - (0.1+0.0) = 0.7.
        // (4,2): C=0.8, avg=0.7/3+0.7/3=0.4667 >= 0.42 -> 0.8 + 0.4667 - 0.8 = 0.4667.
        // (1,4): C=0.4, avg=0.1+0.4/3=0.2333 < 0.42 -> 0.4 + 0.2333 - (0+0) = 0.6333.
        let px = |x, y| out.get_pixel(x, y).0[0];
        assert!(close(px(0, 0), 1.0 / 3.0), "{}", px(0, 0));
        assert!(
            close(px(3, 3), 0.4 + (0.3 + 0.8 / 3.0) - 0.8),
            "{}",
            px(3, 3)
        );
        assert!(close(px(2, 1), 0.7), "{}", px(2, 1));
        assert!(close(px(4, 2), 0.8 + 1.4 / 3.0 - 0.8), "{}", px(4, 2));
        assert!(close(px(1, 4), 0.4 + 0.1 + 0.4 / 3.0), "{}", px(1, 4));
        // The whole table from the same column/row statistics.
        let (ma, xa, na) = (
            [0.5 / 3.0, 0.1, 0.2, 0.3, 0.7 / 3.0],
            [0.4, 0.2, 0.3, 0.4, 0.4],
            [0.0, 0.0, 0.1, 0.2, 0.0],
        );
        let (mb, xb, nb) = (
            [0.5 / 3.0, 0.2, 0.7 / 3.0, 0.8 / 3.0, 0.4 / 3.0],
            [0.3, 0.4, 0.4, 0.4, 0.3],
            [0.0, 0.0, 0.1, 0.1, 0.0],
        );
        for y in 0..5 {
            for x in 0..5 {
                let c = a[x] + b[y];
                let avg: f32 = ma[x] + mb[y];
                let want = if avg >= 0.42 {
                    c + avg - (xa[x] + xb[y])
                } else {
                    c + avg - (na[x] + nb[y])
                };
                let got = px(x as u32, y as u32);
                assert!(
                    close(got, want.clamp(0.0, 1.0)),
                    "({x},{y}): {got} vs {want}"
                );
            }
        }
        assert_eq!(report.iteration_means.len(), 2);
        // Input mean: mean(a) + mean(b) = 0.2 + 0.2.
        assert!(close(report.iteration_means[0], 0.4));
        assert!(close(report.mean, report.iteration_means[1]));
    }

    #[test]
    fn flat_image_is_a_fixed_point() {
        // avg = max = min = C, so both branches give C for any goal.
        let img = grey(7, 6, |_, _| 0.37);
        for goal in [0.0, 0.37, 1.0] {
            for shape in [KernelShape::Box, KernelShape::Disk, KernelShape::Gauss] {
                let (out, r) = synth(&img, goal, 5, 3, shape).expect("synth");
                assert!(out.pixels().all(|p| close(p.0[0], 0.37)));
                assert!(close(r.mean, 0.37) && r.contrast < 1e-6);
            }
        }
    }

    #[test]
    fn disk_kernel_is_a_plus_at_width_3() {
        // Single bright pixel, goal 1: every region is too dark, so C' = C + avg - min.
        // With the 5-tap plus, pixels whose plus contains the spike get avg = 1/5, min = 0.
        let img = grey(5, 5, |x, y| if (x, y) == (2, 2) { 1.0 } else { 0.0 });
        let (out, _) = synth(&img, 1.0, 3, 1, KernelShape::Disk).expect("synth");
        assert!(close(out.get_pixel(2, 1).0[0], 0.2));
        assert!(close(out.get_pixel(1, 1).0[0], 0.0)); // diagonal: outside the plus
        assert!(close(out.get_pixel(2, 2).0[0], 1.0)); // 1 + 0.2 - 0, clamped
    }

    #[test]
    fn colour_shifts_all_channels_by_the_luma_change() {
        let img = Image::from_fn(4, 4, |x, y| {
            let v = ((x + y) % 2) as f32 * 0.2;
            Rgba([0.2 + v, 0.3 + v * 0.5, 0.1, 0.6])
        });
        // Goal 1: every region is too dark, so each pixel brightens by avg - min of the luma
        // (< 0.2 here, so no channel clips) and all three channels move together.
        let (out, _) = synth(&img, 1.0, 3, 1, KernelShape::Box).expect("synth");
        let mut moved = false;
        for (a, b) in img.pixels().zip(out.pixels()) {
            let d0 = b.0[0] - a.0[0];
            assert!(close(b.0[1] - a.0[1], d0) && close(b.0[2] - a.0[2], d0));
            assert_eq!(a.0[3], b.0[3]);
            moved |= d0 > 0.01;
        }
        assert!(moved);
    }

    #[test]
    fn bad_parameters_are_errors() {
        let img = grey(3, 3, |_, _| 0.5);
        assert!(matches!(
            synth(&img, 0.5, 4, 1, KernelShape::Box),
            Err(SynthError::InvalidKernel(4))
        ));
        assert!(matches!(
            synth(&img, 0.5, 0, 1, KernelShape::Box),
            Err(SynthError::InvalidKernel(0))
        ));
        assert!(matches!(
            synth(&img, 127.0, 3, 1, KernelShape::Box),
            Err(SynthError::InvalidGoal(_))
        ));
    }
}
