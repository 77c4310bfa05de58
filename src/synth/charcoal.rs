//! Charcoal tones drawn on paper (thesis ch. 3): a tooth height field and passes of soft
//! directional strokes whose pressure sets how much pigment the tooth takes.
//!
//! Charcoal is a dry medium: a light stroke leaves pigment mostly on the peaks of the paper's
//! tooth; pressing harder pushes it into the valleys until the sheet fills. The model
//! (docs/charcoal.md says where it comes from) is that and little more: a band-passed tooth
//! `h` rank-equalised to `[0, 1]`; per pass a pressure field of soft strokes at the pass's
//! angle; the pigment a pass leaves is `q (1 + a (2h - 1))`, peaks taking up to `1 + a` times
//! the mean, with `a` falling as pressure rises; the stick drags it a few pixels along the
//! stroke; passes layer as transparent films; a stump smudges the lightest tones into a haze
//! and grinds the darkest into the sheet. One strength per tone is bisected until the tone's
//! mean brightness is its target, so the nine tones keep equal steps.

use super::measure::{box_blur as smear, mean_brightness, remap_to_mean};
use super::noise::{fbm2_periodic, hash2, rand01, NoiseBasis};
use super::stroke::{best_candidate, InkPlane, Stroke};
use super::tones::{
    check, make_tileable, tileable_source, tone_targets, CHARCOAL_DARKEST, CHARCOAL_LIGHTEST,
};
use super::{Image, SynthError};
use glam::Vec2;
use image::Rgba;
use std::num::NonZeroU32;

/// One sheet of paper shared by all tones of a set: tones drawn on the same sheet show the
/// same tooth, so neighbouring tones on the ramp blend without the grain jumping.
pub struct Paper {
    size: u32,
    /// Tooth height, rank-equalised to a uniform distribution over `[0, 1]`.
    height: Vec<f32>,
    /// Paper brightness before any pigment, ~0.94..0.96 (a scanned sheet varies by ~0.01).
    shade: Vec<f32>,
}

/// Periodic fBm sampled at pixel centres, `cells` lattice cells across the tile in both
/// directions: one period per tile, so no half of a tile echoes the other.
fn tile_noise(size: u32, cells: u32, seed: u32, basis: NoiseBasis, octaves: u32) -> Vec<f32> {
    let cells = NonZeroU32::new(cells.max(1)).unwrap_or(NonZeroU32::MIN);
    let k = cells.get() as f32 / size as f32;
    (0..size * size)
        .map(|i| {
            let p = Vec2::new((i % size) as f32 + 0.5, (i / size) as f32 + 0.5) * k;
            fbm2_periodic(p, cells, seed, basis, octaves, 0.5)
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
    /// A generated tooth: band-passed white noise (a difference of two blurs, pitch ~2-6 px,
    /// the scale of a medium drawing paper at one texel a pixel) with a little finer grit.
    /// A band-pass has no energy at low frequencies, so at arm's length the sheet is even,
    /// and no lattice shows as it would through gradient noise.
    pub fn generated(size: u32, seed: u32) -> Paper {
        let n = size * size;
        let white: Vec<f32> = (0..n).map(|i| rand01(i, 0x70, seed) - 0.5).collect();
        let fine = smear(&white, size, 1);
        let broad = smear(&white, size, 3);
        let height: Vec<f32> = (0..n as usize)
            .map(|i| (fine[i] - broad[i]) + 0.15 * (white[i] - fine[i]))
            .collect();
        Paper::from_height(size, seed, &height)
    }

    /// A scanned sheet: its blue channel is the height (the MNPR substrate convention); alpha
    /// is ignored and a 16-bit scan is read at full precision. The centre pixels are used at
    /// the scan's own resolution, so the grain keeps its photographed size, and cross-faded
    /// to a seamless `size x size` tile; a smaller scan is enlarged. A flat blue channel is
    /// refused ([`SynthError::FlatPaper`]).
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
        // Ranking a flat height would turn the ties' order into a ramp across the tile.
        if super::measure::std_dev(&height) < 0.5 / 255.0 {
            return Err(SynthError::FlatPaper(super::measure::mean(&height)));
        }
        Ok(Paper::from_height(size, seed, &height))
    }

    fn from_height(size: u32, seed: u32, height: &[f32]) -> Paper {
        let height = equalise(height);
        // Valleys sit in the sheet's own shadow, so a scan is a little darker there.
        let broad = tile_noise(size, 4, seed ^ 0x51, NoiseBasis::Perlin, 3);
        let shade = height
            .iter()
            .zip(&broad)
            .map(|(h, b)| 0.95 + 0.012 * (h - 0.5) + 0.008 * b)
            .collect();
        Paper {
            size,
            height,
            shade,
        }
    }

    /// The tooth height at pixel `(x, y)`, in `[0, 1]`.
    pub fn height(&self, x: u32, y: u32) -> f32 {
        self.height[(y * self.size + x) as usize]
    }
}

/// The direction (radians) of the strokes of each pass: an artist lays a tone in passes at
/// different angles, the first along the hand's natural ~40 degrees.
const LAYER_ANGLES: [f32; 4] = [0.70, -0.87, 0.25, -0.45];

/// One long, soft charcoal stroke of pass `layer` (a stick dragged on its side), random but
/// index-derived. Its soft edges are what the pass's pressure field shows of it.
fn charcoal_stroke(i: u32, layer: usize, size: u32, seed: u32) -> Stroke {
    let r = |stream| rand01(i, stream + 16 * layer as u32, seed);
    let angle = LAYER_ANGLES[layer % LAYER_ANGLES.len()] + (r(0) - 0.5) * 0.25;
    let half_width = size as f32 * (0.025 + 0.03 * r(1));
    Stroke {
        start: Vec2::new(r(2), r(3)),
        dir: Vec2::new(angle.cos(), angle.sin()),
        length: 0.45 + 0.4 * r(4),
        half_width,
        softness: half_width + 2.0,
        wobble: 0.01,
        pressure: 0.45 + 0.25 * r(5),
        grain: 0.3,
        taper: 0.3,
        seed: hash2(i as i32, 6 + layer as i32, seed),
    }
}

/// How many passes a tone of `darkness` is laid in: one for the lightest, four for the darkest.
fn layers(darkness: f32) -> usize {
    1 + (darkness * 3.0).round().clamp(0.0, 3.0) as usize
}

/// The pressure field of pass `layer`: strokes drawn until the sheet is evenly covered (each
/// the best of four candidates at filling gaps), over a base pressure of 1/4, so the tone is
/// even at arm's length while the strokes' soft edges show up close.
fn pass_pressure(layer: usize, size: u32, seed: u32) -> Vec<f32> {
    let mut plane = InkPlane::new(size);
    let mut i = 0;
    while plane.mean() < 0.85 && i < 400 {
        let candidates: Vec<Stroke> = (0..4)
            .map(|c| charcoal_stroke(i * 4 + c, layer, size, seed))
            .collect();
        if let Some(s) = best_candidate(std::slice::from_ref(&plane), &candidates) {
            plane.draw(&s);
        }
        i += 1;
    }
    smear(&plane.ink, size, 3)
        .into_iter()
        .map(|ink| 0.25 + 0.75 * ink)
        .collect()
}

/// How far (px) a stick drags the pigment it leaves along its stroke.
const DRAG: i32 = 2;

/// `plane` averaged along `angle` over `2 DRAG + 1` whole-pixel steps on the torus: grain
/// pulled out into short streaks in the direction of the pass.
fn drag(plane: &[f32], size: u32, angle: f32) -> Vec<f32> {
    let n = size as i32;
    let steps: Vec<(i32, i32)> = (-DRAG..=DRAG)
        .map(|t| {
            let (s, c) = angle.sin_cos();
            ((t as f32 * c).round() as i32, (t as f32 * s).round() as i32)
        })
        .collect();
    let norm = 1.0 / steps.len() as f32;
    (0..n * n)
        .map(|i| {
            let (x, y) = (i % n, i / n);
            let sum: f32 = steps
                .iter()
                .map(|&(dx, dy)| {
                    plane[((y + dy).rem_euclid(n) * n + (x + dx).rem_euclid(n)) as usize]
                })
                .sum();
            sum * norm
        })
        .collect()
}

/// Share of the pigment a blending stump spreads, by darkness: the lightest tones are
/// rubbed into a haze and the darkest ground into the sheet; mid tones keep their grain.
fn smudging(darkness: f32) -> f32 {
    0.6 * (1.0 - darkness).powi(3) + 0.7 * darkness * darkness
}

/// The pigment one pass leaves at pressure `q` on tooth height `h` (after Sousa and
/// Buchanan's graphite model: the peaks catch pigment first). Peaks take up to `1 + a`
/// times the mean and valleys down to `1 - a`, with `a` falling as pressure pushes the
/// pigment into the valleys, until the sheet fills.
fn take(q: f32, h: f32) -> f32 {
    let q = q.clamp(0.0, 1.0);
    let a = 2.4 - 1.6 * q;
    (q * (1.0 + a * (2.0 * h - 1.0))).clamp(0.0, 1.0)
}

/// Lays the passes `passes` of a tone at pressure `strength` times theirs: each pass's
/// pigment ([`take`]) dragged along its strokes, the passes layered as transparent films, and
/// [`smudging`] of the result spread by the stump.
fn deposit(paper: &Paper, passes: &[Vec<f32>], strength: f32, darkness: f32) -> Image {
    let size = paper.size;
    let mut bare = vec![1.0f32; (size * size) as usize];
    for (layer, p) in passes.iter().enumerate() {
        let pigment: Vec<f32> = p
            .iter()
            .zip(&paper.height)
            .map(|(&p, &h)| take(strength * p, h))
            .collect();
        let angle = LAYER_ANGLES[layer % LAYER_ANGLES.len()];
        for (b, m) in bare.iter_mut().zip(drag(&pigment, size, angle)) {
            *b *= 1.0 - m;
        }
    }
    let pigment: Vec<f32> = bare.iter().map(|b| 1.0 - b).collect();
    let spread = smear(&smear(&pigment, size, 2), size, 2);
    let s = smudging(darkness);
    Image::from_fn(size, size, |x, y| {
        let i = (y * size + x) as usize;
        let m = pigment[i] * (1.0 - s) + spread[i] * s;
        let v = paper.shade[i] * (1.0 - 0.95 * m);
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
    let darkness = 1.0 - target;
    let tone_seed = hash2(k as i32, 0x70e, seed);
    let p: Vec<Vec<f32>> = (0..layers(darkness))
        .map(|layer| pass_pressure(layer, paper.size, tone_seed))
        .collect();
    // Mean brightness falls monotonically with the strength, so bisect it; a power-curve
    // remap absorbs whatever the strength range cannot reach.
    let (mut lo, mut hi) = (-8.0f32, 6.0f32);
    let mut img = deposit(paper, &p, 1.0, darkness);
    for _ in 0..50 {
        let mid = 0.5 * (lo + hi);
        img = deposit(paper, &p, mid.exp(), darkness);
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
}
