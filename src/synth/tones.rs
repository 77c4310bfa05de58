//! Tone sets: generated charcoal tones (thesis ch. 3), a transparent stroke texture for the
//! layered method (ch. 4), and normalisation of a user's own scans.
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
use super::noise::{fbm2_periodic, hash2, rand01, NoiseBasis};
use super::stroke::{best_candidate, InkPlane, Stroke};
use super::{Image, SynthError};
use glam::Vec2;
use image::Rgba;
use std::num::NonZeroU32;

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

fn check(tones: usize, size: u32) -> Result<(), SynthError> {
    if tones < 2 {
        return Err(SynthError::TooFewTones(tones));
    }
    if size < MIN_SIZE {
        return Err(SynthError::SizeTooSmall {
            got: size,
            min: MIN_SIZE,
        });
    }
    Ok(())
}

/// Periodic fBm sampled at pixel centres: `cells` lattice cells across the tile.
fn tile_noise(size: u32, cells: u32, seed: u32, octaves: u32) -> Vec<f32> {
    let cells = NonZeroU32::new(cells.max(1)).unwrap_or(NonZeroU32::MIN);
    let k = cells.get() as f32 / size as f32;
    (0..size * size)
        .map(|i| {
            let p = Vec2::new((i % size) as f32 + 0.5, (i / size) as f32 + 0.5) * k;
            fbm2_periodic(p, cells, seed, NoiseBasis::Value, octaves, 0.5)
        })
        .collect()
}

fn smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// One broad, soft charcoal stroke (a stick dragged on its side), random but index-derived.
fn charcoal_stroke(i: u32, cross: bool, size: u32, seed: u32) -> Stroke {
    let r = |stream| rand01(i, stream, seed);
    let base = if cross { -0.87 } else { 0.70 }; // ~40 deg strokes, crossed at ~-50 deg
    let angle = base + (r(0) - 0.5) * 0.5;
    let half_width = size as f32 * (0.035 + 0.035 * r(1));
    Stroke {
        start: Vec2::new(r(2), r(3)),
        dir: Vec2::new(angle.cos(), angle.sin()),
        length: 0.35 + 0.35 * r(4),
        half_width,
        softness: half_width * 0.5 + 1.0,
        wobble: 0.015,
        pressure: 0.45 + 0.4 * r(5),
        grain: 0.5,
        taper: 0.3,
        seed: hash2(i as i32, 6, seed),
    }
}

/// Paper shared by all tones of a set: they are drawn on the same sheet, so neighbouring
/// tones on the ramp show the same tooth.
struct Paper {
    /// Paper brightness, ~0.92..0.97.
    shade: Vec<f32>,
    /// Tooth height in `[0, 1]`: charcoal catches on the peaks first.
    tooth: Vec<f32>,
    /// Low-frequency unevenness of smudged charcoal, `[0, 1]`.
    smudge: Vec<f32>,
}

impl Paper {
    fn new(size: u32, seed: u32) -> Paper {
        let shade = tile_noise(size, 4, seed ^ 0x51, 3)
            .into_iter()
            .map(|n| 0.975 - 0.06 * n)
            .collect();
        let tooth = tile_noise(size, (size / 5).max(2), seed ^ 0x70, 3)
            .into_iter()
            .map(|n| smoothstep(0.2, 0.8, n))
            .collect();
        let smudge = tile_noise(size, 3, seed ^ 0x5d, 3);
        Paper {
            shade,
            tooth,
            smudge,
        }
    }
}

/// Renders tone `k`'s strokes as charcoal on `paper` with deposit strength `s`.
fn deposit(paper: &Paper, raw: &[f32], s: f32, size: u32) -> Image {
    Image::from_fn(size, size, |x, y| {
        let i = (y * size + x) as usize;
        let v = paper.shade[i] * (1.0 - 0.94 * (s * raw[i]).clamp(0.0, 1.0));
        Rgba([v, v, v, 1.0])
    })
}

fn charcoal_tone(
    k: usize,
    tones: usize,
    size: u32,
    seed: u32,
    paper: &Paper,
    target: f32,
) -> Result<Image, SynthError> {
    let tone_seed = hash2(k as i32, 0x70e, seed);
    let darkness = 1.0 - target;
    // One layer of strokes covers the tile about once at ~20 strokes; darker tones get more
    // layers, and past half darkness a second, crossing direction (how the tones are drawn).
    let count = ((darkness * 44.0).round() as u32).max(2);
    let mut pressure = InkPlane::new(size);
    for i in 0..count {
        let cross = darkness > 0.5 && i % 2 == 1;
        let candidates: Vec<Stroke> = (0..4)
            .map(|c| charcoal_stroke(i * 4 + c, cross, size, tone_seed))
            .collect();
        if let Some(s) = best_candidate(std::slice::from_ref(&pressure), &candidates) {
            pressure.draw(&s);
        }
    }
    // Dark tones are worked over with smudged charcoal everywhere, not only under strokes.
    let smudge = darkness * darkness * 0.6;
    let raw: Vec<f32> = (0..pressure.ink.len())
        .map(|i| {
            let p = pressure.ink[i];
            let p = p + (1.0 - p) * smudge * (0.6 + 0.4 * paper.smudge[i]);
            p * (0.25 + 0.75 * paper.tooth[i])
        })
        .collect();
    // Deposit strength is found by bisection (mean brightness falls monotonically with it);
    // a power-curve remap absorbs whatever the strength range cannot reach.
    let (mut lo, mut hi) = (-6.0f32, 6.0f32);
    let mut img = deposit(paper, &raw, 1.0, size);
    for _ in 0..50 {
        let mid = 0.5 * (lo + hi);
        img = deposit(paper, &raw, mid.exp(), size);
        let m = mean_brightness(&img);
        if (m - target).abs() < 2e-6 {
            return Ok(img);
        }
        if m > target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    remap_to_mean(&img, target).ok_or_else(|| SynthError::ToneUnreachable {
        what: format!("charcoal tone {k} of {tones}"),
        target,
        achieved: mean_brightness(&img),
    })
}

/// Generates `tones` seamless charcoal tone textures of `size x size` pixels, darkest first.
///
/// Each tone is charcoal grain on one shared sheet of paper: a tooth height field (periodic
/// value-noise fBm, ~5 px cells) catches charcoal from broad, soft, directional strokes laid
/// with best-of-candidates spacing; dark tones add a crossing direction and smudge. Mean
/// brightness runs from [`CHARCOAL_DARKEST`] to [`CHARCOAL_LIGHTEST`] in equal steps: the
/// deposit strength of each tone is bisected until its mean is within `2e-6` of its target.
pub fn generate_charcoal(tones: usize, size: u32, seed: u32) -> Result<Vec<Image>, SynthError> {
    check(tones, size)?;
    let paper = Paper::new(size, seed);
    tone_targets(tones, CHARCOAL_DARKEST, CHARCOAL_LIGHTEST)
        .into_iter()
        .enumerate()
        .map(|(k, target)| charcoal_tone(k, tones, size, seed, &paper, target))
        .collect()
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

/// Makes an image tile seamlessly by blending it with a copy shifted by half its size, one
/// axis at a time.
///
/// Along x, the output is `w a + (1 - w) b` with `b` the copy shifted by `W/2` and
/// `w = sin^2(pi (x + 0.5) / W)`: near the left and right edges it is almost entirely `b`,
/// whose columns there are neighbours in the original (columns `W/2 - 1` and `W/2`), and `b`'s
/// own seam sits mid-tile where `w` is almost 1. The y pass repeats this on the result. Doing
/// the axes separately avoids the corners where one 2-D weight would have to be 0 and 1 at
/// once. Blending two unrelated textures halves the variance at `w = 1/2`, which would print
/// a grey cross; the blend is therefore divided by `sqrt(w^2 + (1 - w)^2)` around the mean,
/// which keeps the grain's contrast constant across the tile.
pub fn make_tileable(img: &Image) -> Image {
    let pass = |src: &Image, horizontal: bool| -> Image {
        let (w, h) = src.dimensions();
        let n = if horizontal { w } else { h };
        if n < 2 {
            return src.clone();
        }
        let count = (w as f64) * (h as f64);
        let mut m = [0.0f64; 4];
        for p in src.pixels() {
            for (mc, &v) in m.iter_mut().zip(&p.0) {
                *mc += v as f64 / count;
            }
        }
        Image::from_fn(w, h, |x, y| {
            let (i, shifted) = if horizontal {
                (x, src.get_pixel((x + w / 2) % w, y))
            } else {
                (y, src.get_pixel(x, (y + h / 2) % h))
            };
            let a = src.get_pixel(x, y);
            let wt = (std::f32::consts::PI * (i as f32 + 0.5) / n as f32)
                .sin()
                .powi(2);
            let norm = (wt * wt + (1.0 - wt) * (1.0 - wt)).sqrt();
            let mut out = [0.0f32; 4];
            for c in 0..4 {
                let mc = m[c] as f32;
                let v = mc + (wt * (a.0[c] - mc) + (1.0 - wt) * (shifted.0[c] - mc)) / norm;
                out[c] = v.clamp(0.0, 1.0);
            }
            Rgba(out)
        })
    };
    pass(&pass(img, true), false)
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
