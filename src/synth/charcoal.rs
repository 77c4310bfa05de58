//! Charcoal tones drawn on paper (thesis ch. 3): a tooth height field and soft directional
//! strokes whose pressure sets how deep into the tooth the pigment reaches.
//!
//! Charcoal is a dry medium: a light stroke leaves pigment only on the peaks of the paper's
//! tooth, so light tones read as grain; pressing harder pushes it into the valleys until the
//! sheet fills, so dark tones read as smudged fill with the strokes' direction still in it.
//! The model is exactly that: a pixel takes pigment when its tooth height `h` is above
//! `1 - q`, where `q` is the local pressure (strokes plus a smudge that grows with darkness)
//! times one strength per tone. Heights are rank-equalised to a uniform `[0, 1]`, so the
//! covered share of a pixel neighbourhood is the pressure itself and the look does not depend
//! on how contrasty a scan is.

use super::measure::{mean_brightness, remap_to_mean};
use super::noise::{fbm2_periodic, hash2, rand01, NoiseBasis};
use super::stroke::{best_candidate, InkPlane, Stroke};
use super::tones::{
    check, make_tileable, tileable_source, tone_targets, CHARCOAL_DARKEST, CHARCOAL_LIGHTEST,
};
use super::{Image, SynthError};
use glam::Vec2;
use image::Rgba;
use std::num::NonZeroU32;

/// Half-width of the soft edge of "pigment reaches this height", in height units: grain
/// edges stay soft at the texture's own resolution.
const REACH_SOFTNESS: f32 = 0.14;

/// One sheet of paper shared by all tones of a set: tones drawn on the same sheet show the
/// same tooth, so neighbouring tones on the ramp blend without the grain jumping.
pub struct Paper {
    size: u32,
    /// Tooth height, rank-equalised to a uniform distribution over `[0, 1]`.
    height: Vec<f32>,
    /// Paper brightness before any pigment, ~0.92..0.975.
    shade: Vec<f32>,
    /// Low-frequency unevenness of smudged charcoal, `[0, 1]`.
    smudge: Vec<f32>,
}

/// Periodic fBm sampled at pixel centres: `cells` lattice cells across the tile, and
/// `aspect` (an integer, so the tile stays periodic) times as many down it.
fn tile_noise(size: u32, cells: u32, aspect: f32, seed: u32, octaves: u32) -> Vec<f32> {
    let cells = NonZeroU32::new(cells.max(1)).unwrap_or(NonZeroU32::MIN);
    let k = cells.get() as f32 / size as f32;
    (0..size * size)
        .map(|i| {
            let p = Vec2::new((i % size) as f32 + 0.5, (i / size) as f32 + 0.5) * k;
            fbm2_periodic(
                p * Vec2::new(1.0, aspect),
                cells,
                seed,
                NoiseBasis::Value,
                octaves,
                0.5,
            )
        })
        .collect()
}

/// Replaces every value by its rank in `[0, 1]` (ties broken by position, so it is
/// deterministic).
fn equalise(values: &[f32]) -> Vec<f32> {
    let mut order: Vec<usize> = (0..values.len()).collect();
    order.sort_by(|&a, &b| values[a].total_cmp(&values[b]).then(a.cmp(&b)));
    let top = (values.len().max(2) - 1) as f32;
    let mut out = vec![0.0; values.len()];
    for (rank, &i) in order.iter().enumerate() {
        out[i] = rank as f32 / top;
    }
    out
}

impl Paper {
    /// A generated tooth: grain elongated along x (~4 x 2 px cells), the way a sheet's tooth
    /// runs with its fibres, over a faint larger-scale unevenness.
    pub fn generated(size: u32, seed: u32) -> Paper {
        let fine = tile_noise(size, (size / 4).max(2), 2.0, seed ^ 0x70, 3);
        let broad = tile_noise(size, (size / 24).max(1), 1.0, seed ^ 0xf1, 2);
        let height: Vec<f32> = fine
            .iter()
            .zip(&broad)
            .map(|(f, b)| 0.8 * f + 0.2 * b)
            .collect();
        Paper::from_height(size, seed, &height)
    }

    /// A scanned sheet: its blue channel is the height (the MNPR substrate convention). The
    /// centre pixels are used at the scan's own resolution, so the grain keeps its photographed
    /// size, and cross-faded to a seamless `size x size` tile; a smaller scan is enlarged.
    pub fn from_scan(scan: &Image, size: u32, seed: u32) -> Result<Paper, SynthError> {
        let (w, h) = scan.dimensions();
        if w == 0 || h == 0 {
            return Err(SynthError::EmptyImage(format!("paper scan ({w}x{h})")));
        }
        let n = tileable_source(size);
        let fitted = if w < n || h < n {
            image::imageops::resize(scan, n, n, image::imageops::FilterType::Triangle)
        } else {
            image::imageops::crop_imm(scan, (w - n) / 2, (h - n) / 2, n, n).to_image()
        };
        let tiled = make_tileable(&fitted);
        let height: Vec<f32> = tiled.pixels().map(|p| p.0[2]).collect();
        Ok(Paper::from_height(size, seed, &height))
    }

    fn from_height(size: u32, seed: u32, height: &[f32]) -> Paper {
        let shade = tile_noise(size, 4, 1.0, seed ^ 0x51, 3)
            .into_iter()
            .map(|n| 0.975 - 0.055 * n)
            .collect();
        Paper {
            size,
            height: equalise(height),
            shade,
            smudge: tile_noise(size, 3, 1.0, seed ^ 0x5d, 3),
        }
    }

    /// The tooth height at pixel `(x, y)`, in `[0, 1]`.
    pub fn height(&self, x: u32, y: u32) -> f32 {
        self.height[(y * self.size + x) as usize]
    }
}

/// One long, soft charcoal stroke (a stick dragged on its side), random but index-derived.
/// Pressure per stroke is low, so strokes build up where they cross and blend into each other
/// instead of printing as separate dabs.
fn charcoal_stroke(i: u32, cross: bool, size: u32, seed: u32) -> Stroke {
    let r = |stream| rand01(i, stream, seed);
    let base = if cross { -0.87 } else { 0.70 }; // ~40 deg strokes, crossed at ~-50 deg
    let angle = base + (r(0) - 0.5) * 0.3;
    let half_width = size as f32 * (0.03 + 0.04 * r(1));
    Stroke {
        start: Vec2::new(r(2), r(3)),
        dir: Vec2::new(angle.cos(), angle.sin()),
        length: 0.5 + 0.4 * r(4),
        half_width,
        softness: half_width * 1.2 + 1.0,
        wobble: 0.012,
        pressure: 0.3 + 0.25 * r(5),
        grain: 0.35,
        taper: 0.35,
        seed: hash2(i as i32, 6, seed),
    }
}

/// Periodic separable box blur of radius `r`: charcoal dust smeared by the hand.
fn smear(plane: &[f32], size: u32, r: u32) -> Vec<f32> {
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

/// The pressure field of one tone: strokes (a second, crossing direction past half
/// darkness, as the tones are drawn by hand), smeared, plus smudge that grows with darkness.
fn pressure(darkness: f32, paper: &Paper, seed: u32) -> Vec<f32> {
    let size = paper.size;
    let count = ((darkness * 60.0).round() as u32).max(3);
    let mut plane = InkPlane::new(size);
    for i in 0..count {
        let cross = darkness > 0.5 && i % 2 == 1;
        let candidates: Vec<Stroke> = (0..4)
            .map(|c| charcoal_stroke(i * 4 + c, cross, size, seed))
            .collect();
        if let Some(s) = best_candidate(std::slice::from_ref(&plane), &candidates) {
            plane.draw(&s);
        }
    }
    let smeared = smear(&plane.ink, size, (size / 128).max(1));
    let smudge = darkness * darkness * 0.95;
    smeared
        .iter()
        .zip(&paper.smudge)
        .map(|(&p, &n)| p + (1.0 - p) * smudge * (0.75 + 0.25 * n))
        .collect()
}

/// Lays pigment with pressure `q = strength * p`: a pixel takes it where its tooth is above
/// `1 - q`, and from `q` = 0.6 on into the valleys too (all of them at 1.4), and harder pressure deposits more densely.
fn deposit(paper: &Paper, p: &[f32], strength: f32) -> Image {
    let size = paper.size;
    Image::from_fn(size, size, |x, y| {
        let i = (y * size + x) as usize;
        let q = strength * p[i];
        let tooth = ((paper.height[i] - (1.0 - q)) / (2.0 * REACH_SOFTNESS) + 0.5).clamp(0.0, 1.0);
        // Heavy pressure grinds pigment into the valleys as well: smudged fill.
        let ground = ((q - 0.6) / 0.8).clamp(0.0, 1.0);
        let reach = tooth.max(ground);
        let density = 0.35 + 0.65 * q.min(1.0);
        let v = paper.shade[i] * (1.0 - 0.94 * reach * density);
        Rgba([v, v, v, 1.0])
    })
}

fn charcoal_tone(
    k: usize,
    tones: usize,
    seed: u32,
    paper: &Paper,
    target: f32,
) -> Result<Image, SynthError> {
    let p = pressure(1.0 - target, paper, hash2(k as i32, 0x70e, seed));
    // Mean brightness falls monotonically with the strength, so bisect it; a power-curve
    // remap absorbs whatever the strength range cannot reach.
    let (mut lo, mut hi) = (-6.0f32, 6.0f32);
    let mut img = deposit(paper, &p, 1.0);
    for _ in 0..50 {
        let mid = 0.5 * (lo + hi);
        img = deposit(paper, &p, mid.exp());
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

/// Generates `tones` seamless charcoal tone textures of `size x size` pixels on `paper`
/// (a generated tooth when `None`), darkest first, with mean brightness from
/// [`CHARCOAL_DARKEST`] to [`CHARCOAL_LIGHTEST`] in equal steps: each tone's strength is
/// bisected until its mean is within `2e-6` of its target.
pub fn generate_charcoal(
    tones: usize,
    size: u32,
    seed: u32,
    paper: Option<&Image>,
) -> Result<Vec<Image>, SynthError> {
    check(tones, size)?;
    let paper = match paper {
        Some(scan) => Paper::from_scan(scan, size, seed)?,
        None => Paper::generated(size, seed),
    };
    tone_targets(tones, CHARCOAL_DARKEST, CHARCOAL_LIGHTEST)
        .into_iter()
        .enumerate()
        .map(|(k, target)| charcoal_tone(k, tones, seed, &paper, target))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equalised_heights_are_ranks() {
        assert_eq!(
            equalise(&[0.5, -2.0, 9.0, 0.5]),
            vec![1.0 / 3.0, 0.0, 1.0, 2.0 / 3.0]
        );
    }

    #[test]
    fn smear_keeps_the_mean_and_wraps() {
        let mut plane = vec![0.0; 16];
        plane[0] = 9.0;
        let out = smear(&plane, 4, 1);
        assert!((out.iter().sum::<f32>() - 9.0).abs() < 1e-5);
        // The corner spreads across both wrapped edges: (3, 3) is a neighbour of (0, 0).
        assert!((out[15] - 1.0).abs() < 1e-6);
        assert_eq!(out[2 * 4 + 2], 0.0);
    }
}
