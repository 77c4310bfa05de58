//! Tone sets: the targets of generated charcoal tones (thesis ch. 3, drawn in
//! [`super::charcoal`]), a transparent stroke texture for the layered method (ch. 4), and
//! normalisation of a user's own scans.
//!
//! Conventions shared by every function here:
//! - **Order.** Tone 0 is the *darkest*, the last tone the lightest, matching the ramp in
//!   which luminance 0 selects `T_0` (`NODES.md` §2.3).
//! - **Brightness** is the mean displayed brightness of the sRGB-encoded values
//!   ([`super::measure::mean_brightness`]); the thesis's tones "have been adjusted in brightness
//!   so that average brightness difference between textures are consistent" (§3.1.1), which is
//!   a statement about what the scans show, i.e. encoded values.
//! - **Seamless.** Everything generated is built on a torus (periodic noise, wrapping strokes),
//!   so the wrap-around seam is statistically identical to any interior pixel boundary.

use super::measure::{mean_brightness, remap_to_mean};
use super::noise::{hash2, rand01};
use super::stroke::{best_candidate, InkPlane, Stroke};
use super::{Image, SynthError};
use glam::Vec2;
use image::Rgba;

/// Mean brightness of the darkest generated charcoal tone.
pub const CHARCOAL_DARKEST: f32 = 0.12;
/// Mean brightness of the lightest generated charcoal tone (paper with a few light strokes).
pub const CHARCOAL_LIGHTEST: f32 = 0.88;
/// Mean alpha (ink coverage) of the generated transparent stroke texture: one copy covers
/// 30 %, three layered copies `1 - 0.7^3 = 66 %`.
pub const STROKE_COVERAGE: f32 = 0.3;
/// Smallest edge length the generators accept: below this, grain and strokes are sub-pixel.
pub const MIN_SIZE: u32 = 16;

/// `tones` mean brightness values from `darkest` to `lightest` in equal steps.
pub fn tone_targets(tones: usize, darkest: f32, lightest: f32) -> Vec<f32> {
    let n = tones.max(2) - 1;
    (0..tones)
        .map(|k| darkest + (lightest - darkest) * k as f32 / n as f32)
        .collect()
}

pub(super) fn check(tones: usize, size: u32) -> Result<(), SynthError> {
    if tones < 2 {
        return Err(SynthError::TooFewTones(tones));
    }
    if size < MIN_SIZE {
        return Err(SynthError::SizeTooSmall {
            got: size,
            min: MIN_SIZE,
        });
    }
    generated_pixels(tones as u64, size)
}

/// Refuses `count` images of `size` x `size` pixels over the budget's frame pixels: the most
/// one generated set may hold in memory.
pub(super) fn generated_pixels(count: u64, size: u32) -> Result<(), SynthError> {
    let pixels = count.saturating_mul(u64::from(size) * u64::from(size));
    let what = format!("{count} textures of {size} x {size} px");
    crate::budget::check(crate::budget::Limit::FramePixels, pixels, what)?;
    Ok(())
}

/// Generates a seamless transparent stroke texture for the layered method of chapter 4:
/// near-black hand-drawn lines (ink 0.1) on alpha, mean alpha [`STROKE_COVERAGE`].
///
/// Strokes run mostly in one direction (horizontal +-6 deg), so copies rotated by the
/// layering node cross-hatch; each has a slight wobble, width jitter and pressure variation.
/// Every stroke is the best of 8 candidates (least overlap with the ink so far), which keeps
/// the density even across the tile, as §4.2 asks ("relative uniformity in density").
pub fn generate_strokes(size: u32, seed: u32) -> Result<Image, SynthError> {
    check(2, size)?;
    let half_width = (size as f32 / 256.0 * 1.1).max(0.6);
    let stroke = |i: u32| {
        let r = |stream| rand01(i, stream, seed ^ 0x57);
        let angle: f32 = (r(0) - 0.5) * 0.2;
        Stroke {
            start: Vec2::new(r(1), r(2)),
            dir: Vec2::new(angle.cos(), angle.sin()),
            length: 0.25 + 0.25 * r(3),
            half_width: half_width * (0.8 + 0.4 * r(4)),
            softness: 1.0,
            wobble: 0.004,
            pressure: 0.75 + 0.2 * r(5),
            grain: 0.3,
            taper: 0.06,
            seed: hash2(i as i32, 7, seed),
        }
    };
    let mut ink = InkPlane::new(size);
    let mut i = 0u32;
    while ink.mean() < STROKE_COVERAGE {
        let candidates: Vec<Stroke> = (0..8).map(|c| stroke(i * 8 + c)).collect();
        match best_candidate(std::slice::from_ref(&ink), &candidates) {
            Some(s) if ink.gain(&s) > 0.0 => ink.draw(&s),
            _ => {
                return Err(SynthError::ToneUnreachable {
                    what: "stroke texture coverage".into(),
                    target: STROKE_COVERAGE,
                    achieved: ink.mean(),
                })
            }
        }
        i += 1;
    }
    Ok(Image::from_fn(size, size, |x, y| {
        Rgba([0.1, 0.1, 0.1, ink.ink[(y * size + x) as usize]])
    }))
}

/// Makes an image tile seamlessly by cross-fading the last quarter of each side into the first
/// quarter, one axis at a time; the tile is that quarter smaller on each axis
/// ([`tileable_source`] gives the side to start from for a wanted size).
///
/// Along x, with `n` the width and `m = n / 4`, the output has `n - m` columns: column `i >= m`
/// is the input's column `i`, and column `i < m` is `w a_i + (1 - w) a_(i + n - m)` with `w`
/// rising smoothly from 0 to 1 over the margin. The first column is then almost `a_(n - m)`,
/// the neighbour of the last column kept (`a_(n - m - 1)`), so the tile wraps without a seam,
/// and every input column appears once: blending with a copy shifted by half the width
/// instead makes the result repeat itself every half tile. Blending two unrelated textures
/// halves the variance at `w = 1/2`, which would print a grey band; the blend is therefore
/// divided by `sqrt(w^2 + (1 - w)^2)` around the mean, keeping the grain's contrast. The y
/// pass repeats this on the result.
pub fn make_tileable(img: &Image) -> Image {
    pass_tileable(&pass_tileable(img, true), false)
}

/// The side to give [`make_tileable`] for a tile of `size`: `n - n / 4 == size`.
pub fn tileable_source(size: u32) -> u32 {
    4 * (size / 3) + size % 3
}

fn pass_tileable(src: &Image, horizontal: bool) -> Image {
    let (w, h) = src.dimensions();
    let n = if horizontal { w } else { h };
    let m = n / 4;
    if m == 0 {
        return src.clone();
    }
    let count = (w as f64) * (h as f64);
    let mut mean = [0.0f64; 4];
    for p in src.pixels() {
        for (mc, &v) in mean.iter_mut().zip(&p.0) {
            *mc += v as f64 / count;
        }
    }
    let (ow, oh) = if horizontal { (w - m, h) } else { (w, h - m) };
    Image::from_fn(ow, oh, |x, y| {
        let i = if horizontal { x } else { y };
        let a = src.get_pixel(x, y);
        if i >= m {
            return *a;
        }
        let far = if horizontal {
            src.get_pixel(x + n - m, y)
        } else {
            src.get_pixel(x, y + n - m)
        };
        let t = (i as f32 + 0.5) / m as f32;
        let wt = t * t * (3.0 - 2.0 * t);
        let norm = (wt * wt + (1.0 - wt) * (1.0 - wt)).sqrt();
        let mut out = [0.0f32; 4];
        for c in 0..4 {
            let mc = mean[c] as f32;
            let v = mc + (wt * (a.0[c] - mc) + (1.0 - wt) * (far.0[c] - mc)) / norm;
            out[c] = v.clamp(0.0, 1.0);
        }
        Rgba(out)
    })
}

/// A user's tone set after [`normalize_tones`], darkest first.
#[derive(Debug, Clone)]
pub struct ToneSet {
    /// The tones, darkest first.
    pub images: Vec<Image>,
    /// For each tone, its index in the input list.
    pub source_index: Vec<usize>,
    /// Mean brightness of each tone.
    pub means: Vec<f32>,
}

/// Prepares a user's own scans as a tone set: optionally makes each one tile seamlessly
/// ([`make_tileable`]) and optionally equalises the brightness steps, and always orders them
/// darkest first.
///
/// Equalising keeps the darkest and the lightest scan's mean brightness and moves every other
/// scan to an equal step between them with a power curve `v^gamma` ([`remap_to_mean`]), which
/// preserves the order of pixel values and so the marks. Tileability is applied first, since
/// the blend shifts the mean slightly. Errors on an empty list, on a single image when
/// normalising, on empty images and on scans whose mean a tone curve cannot move.
pub fn normalize_tones(
    images: Vec<Image>,
    tileable: bool,
    normalize: bool,
) -> Result<ToneSet, SynthError> {
    if images.is_empty() || (normalize && images.len() < 2) {
        return Err(SynthError::TooFewTones(images.len()));
    }
    if let Some((i, img)) = images
        .iter()
        .enumerate()
        .find(|(_, img)| img.width() == 0 || img.height() == 0)
    {
        return Err(SynthError::EmptyImage(format!(
            "#{i} ({}x{})",
            img.width(),
            img.height()
        )));
    }
    let images: Vec<Image> = if tileable {
        images.iter().map(make_tileable).collect()
    } else {
        images
    };
    let mut order: Vec<(usize, f32)> = images.iter().map(mean_brightness).enumerate().collect();
    order.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
    let targets = match (order.first(), order.last()) {
        (Some(d), Some(l)) if normalize => tone_targets(order.len(), d.1, l.1),
        _ => order.iter().map(|o| o.1).collect(),
    };
    let mut out = Vec::with_capacity(order.len());
    for (&(index, m), &target) in order.iter().zip(&targets) {
        let img = &images[index];
        if (m - target).abs() < 1e-5 {
            out.push(img.clone());
            continue;
        }
        out.push(
            remap_to_mean(img, target).ok_or_else(|| SynthError::ToneUnreachable {
                what: format!("input image #{index}"),
                target,
                achieved: m,
            })?,
        );
    }
    Ok(ToneSet {
        means: out.iter().map(mean_brightness).collect(),
        images: out,
        source_index: order.iter().map(|o| o.0).collect(),
    })
}
