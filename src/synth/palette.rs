//! Picking a painting's control colours (seed 002, "analysis of given paintings"): k-means over
//! the pixels in Oklab, where equal distances look like equal colour differences, so the
//! clusters are the colours a painter would name rather than the ones linear RGB happens to
//! separate.
//!
//! Deterministic: pixels are first counted into a sorted histogram of their 8-bit colours (so
//! pixel order cannot matter), the k-means++ seeding draws from a generator seeded by the
//! user's seed, and the best of a few restarts (least squared error) is kept. Colours come out
//! sorted dark to light by Oklab lightness.

use crate::math::{linear_to_srgb, srgb_to_linear};
use glam::Vec3;
use image::RgbaImage;
use std::collections::BTreeMap;

/// A pixel rectangle: left, top, width, height.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Region {
    pub x: u32,
    pub y: u32,
    pub w: u32,
    pub h: u32,
}

/// One colour of a palette.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Swatch {
    /// sRGB-encoded, each channel in `[0, 1]`.
    pub srgb: Vec3,
    /// Fraction of the counted pixels nearest this colour.
    pub share: f32,
}

impl Swatch {
    /// `#rrggbb`.
    pub fn hex(&self) -> String {
        let q = self
            .srgb
            .to_array()
            .map(|c| (c.clamp(0.0, 1.0) * 255.0).round() as u8);
        format!("#{:02x}{:02x}{:02x}", q[0], q[1], q[2])
    }
}

/// Why no palette came out.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PaletteError {
    #[error("--colors {0}: ask for 1 to 32 colours")]
    Colors(usize),
    #[error("region {x},{y},{w},{h} is not inside the {width}x{height} image")]
    Region {
        x: u32,
        y: u32,
        w: u32,
        h: u32,
        width: u32,
        height: u32,
    },
    #[error("the region has no opaque pixels")]
    Empty,
    #[error("the region has only {have} distinct colour(s); ask for at most {have}")]
    TooFewColours { have: usize },
}

/// Options of [`extract`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaletteOptions {
    pub colors: usize,
    pub region: Option<Region>,
    pub seed: u64,
}

/// Oklab is defined on linear light; the palette works on encoded colours, clamped so an
/// out-of-gamut mean encodes to a displayable one.
fn encode(c: f32) -> f32 {
    linear_to_srgb(c.clamp(0.0, 1.0))
}

/// sRGB-encoded colour to Oklab (Ottosson 2020).
pub fn oklab(srgb: Vec3) -> Vec3 {
    let [r, g, b] = srgb.to_array().map(srgb_to_linear);
    let l = 0.412_221_47 * r + 0.536_332_55 * g + 0.051_445_99 * b;
    let m = 0.211_903_5 * r + 0.680_699_5 * g + 0.107_396_96 * b;
    let s = 0.088_302_46 * r + 0.281_718_85 * g + 0.629_978_7 * b;
    let [l, m, s] = [l, m, s].map(f32::cbrt);
    Vec3::new(
        0.210_454_26 * l + 0.793_617_8 * m - 0.004_072_047 * s,
        1.977_998_5 * l - 2.428_592_2 * m + 0.450_593_7 * s,
        0.025_904_037 * l + 0.782_771_77 * m - 0.808_675_77 * s,
    )
}

/// Oklab back to an sRGB-encoded colour (clamped into the gamut).
pub fn srgb_from_oklab(lab: Vec3) -> Vec3 {
    let l = lab.x + 0.396_337_78 * lab.y + 0.215_803_76 * lab.z;
    let m = lab.x - 0.105_561_346 * lab.y - 0.063_854_17 * lab.z;
    let s = lab.x - 0.089_484_18 * lab.y - 1.291_485_5 * lab.z;
    let [l, m, s] = [l, m, s].map(|x| x * x * x);
    let r = 4.076_741_7 * l - 3.307_711_6 * m + 0.230_969_94 * s;
    let g = -1.268_438 * l + 2.609_757_4 * m - 0.341_319_38 * s;
    let b = -0.004_196_086_3 * l - 0.703_418_6 * m + 1.707_614_7 * s;
    Vec3::new(encode(r), encode(g), encode(b))
}

/// The opaque pixels of `region` as `(Oklab colour, count)`, sorted by their 8-bit colour.
pub fn histogram(img: &RgbaImage, region: Region) -> Vec<(Vec3, f32)> {
    let mut counts: BTreeMap<[u8; 3], u32> = BTreeMap::new();
    for y in region.y..region.y + region.h {
        for x in region.x..region.x + region.w {
            let p = img.get_pixel(x, y).0;
            if p[3] >= 128 {
                *counts.entry([p[0], p[1], p[2]]).or_default() += 1;
            }
        }
    }
    counts
        .into_iter()
        .map(|(c, n)| (oklab(Vec3::from(c.map(|v| v as f32 / 255.0))), n as f32))
        .collect()
}

/// SplitMix64: a tiny, well-mixed generator; only the seeding draws from it.
struct Rng(u64);

impl Rng {
    /// Uniform in `[0, 1)`.
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Index drawn with probability proportional to `weights` (none when they sum to 0).
fn draw(weights: &[f64], rng: &mut Rng) -> Option<usize> {
    let total: f64 = weights.iter().sum();
    if total <= 0.0 {
        return None;
    }
    let mut pick = rng.next() * total;
    for (i, w) in weights.iter().enumerate() {
        if pick < *w {
            return Some(i);
        }
        pick -= w;
    }
    weights.iter().rposition(|w| *w > 0.0)
}

fn nearest(p: Vec3, centres: &[Vec3]) -> (usize, f32) {
    centres
        .iter()
        .enumerate()
        .map(|(i, c)| (i, (p - *c).length_squared()))
        .fold((0, f32::MAX), |a, b| if b.1 < a.1 { b } else { a })
}

/// k-means++ seeding: the first centre by pixel count, each next by count times squared
/// distance to the centres so far.
fn seed_centres(points: &[(Vec3, f32)], k: usize, rng: &mut Rng) -> Vec<Vec3> {
    let counts: Vec<f64> = points.iter().map(|p| p.1 as f64).collect();
    let mut centres = vec![points[draw(&counts, rng).unwrap_or(0)].0];
    while centres.len() < k {
        let w: Vec<f64> = points
            .iter()
            .map(|(p, n)| *n as f64 * nearest(*p, &centres).1 as f64)
            .collect();
        match draw(&w, rng) {
            Some(i) => centres.push(points[i].0),
            None => break,
        }
    }
    centres
}

/// Lloyd iterations from `centres` until no centre moves; returns centres, shares, error.
fn lloyd(points: &[(Vec3, f32)], mut centres: Vec<Vec3>) -> (Vec<Vec3>, Vec<f32>, f64) {
    let total: f32 = points.iter().map(|p| p.1).sum();
    for _ in 0..200 {
        let mut sums = vec![(Vec3::ZERO, 0.0f32); centres.len()];
        for (p, n) in points {
            let s = &mut sums[nearest(*p, &centres).0];
            s.0 += *p * *n;
            s.1 += n;
        }
        let next: Vec<Vec3> = sums
            .iter()
            .zip(&centres)
            .map(|((s, n), c)| if *n > 0.0 { *s / *n } else { *c })
            .collect();
        let still = next
            .iter()
            .zip(&centres)
            .all(|(a, b)| (*a - *b).length() < 1e-7);
        centres = next;
        if still {
            break;
        }
    }
    let mut shares = vec![0.0f32; centres.len()];
    let mut error = 0.0f64;
    for (p, n) in points {
        let (i, d) = nearest(*p, &centres);
        shares[i] += n / total;
        error += (*n * d) as f64;
    }
    (centres, shares, error)
}

/// Restarts of the seeding; the one with the least squared error wins.
const RESTARTS: u64 = 4;

/// `k` clusters of weighted Oklab `points` (at least one point, `k` >= 1): the best of a few
/// seeded k-means++ restarts, as (centre, share of the total weight).
pub fn kmeans(points: &[(Vec3, f32)], k: usize, seed: u64) -> Vec<(Vec3, f32)> {
    let mut best: Option<(Vec<Vec3>, Vec<f32>, f64)> = None;
    for r in 0..RESTARTS {
        let mut rng = Rng(seed.wrapping_mul(RESTARTS).wrapping_add(r));
        let run = lloyd(points, seed_centres(points, k, &mut rng));
        if best.as_ref().is_none_or(|b| run.2 < b.2) {
            best = Some(run);
        }
    }
    let (centres, shares, _) = best.expect("at least one restart ran");
    centres.into_iter().zip(shares).collect()
}

/// The index of the centre nearest `p` (Oklab).
pub fn nearest_centre(p: Vec3, centres: &[Vec3]) -> usize {
    nearest(p, centres).0
}

/// `region` (or the whole image) checked to lie inside `img`.
pub fn checked_region(img: &RgbaImage, region: Option<Region>) -> Result<Region, PaletteError> {
    let (width, height) = img.dimensions();
    let region = region.unwrap_or(Region {
        x: 0,
        y: 0,
        w: width,
        h: height,
    });
    let Region { x, y, w, h } = region;
    let inside = w > 0
        && h > 0
        && x.checked_add(w).is_some_and(|r| r <= width)
        && y.checked_add(h).is_some_and(|b| b <= height);
    if !inside {
        return Err(PaletteError::Region {
            x,
            y,
            w,
            h,
            width,
            height,
        });
    }
    Ok(region)
}

/// The `colors` main colours of the image (or of `region`), dark to light.
pub fn extract(img: &RgbaImage, opts: &PaletteOptions) -> Result<Vec<Swatch>, PaletteError> {
    if !(1..=32).contains(&opts.colors) {
        return Err(PaletteError::Colors(opts.colors));
    }
    let region = checked_region(img, opts.region)?;
    let points = histogram(img, region);
    if points.is_empty() {
        return Err(PaletteError::Empty);
    }
    if points.len() < opts.colors {
        return Err(PaletteError::TooFewColours { have: points.len() });
    }
    let mut out = kmeans(&points, opts.colors, opts.seed);
    out.sort_by(|a, b| {
        a.0.x
            .total_cmp(&b.0.x)
            .then(a.0.y.total_cmp(&b.0.y))
            .then(a.0.z.total_cmp(&b.0.z))
    });
    Ok(out
        .into_iter()
        .map(|(lab, share)| Swatch {
            srgb: srgb_from_oklab(lab),
            share,
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::Rgba;

    /// Four vertical fields, with a little deterministic noise so clusters are not points.
    fn four_fields(noise: u8) -> (RgbaImage, [[u8; 3]; 4]) {
        let fields = [
            [200u8, 40, 30],
            [30, 20, 60],
            [240, 230, 200],
            [90, 140, 60],
        ];
        let img = RgbaImage::from_fn(80, 40, |x, y| {
            let c = fields[(x / 20) as usize];
            let jitter = ((x * 7 + y * 13) % (2 * noise as u32 + 1)) as i32 - noise as i32;
            Rgba([
                (c[0] as i32 + jitter).clamp(0, 255) as u8,
                (c[1] as i32 - jitter).clamp(0, 255) as u8,
                (c[2] as i32 + jitter).clamp(0, 255) as u8,
                255,
            ])
        });
        (img, fields)
    }

    fn opts(colors: usize, seed: u64) -> PaletteOptions {
        PaletteOptions {
            colors,
            region: None,
            seed,
        }
    }

    #[test]
    fn oklab_round_trips_and_has_known_values() {
        // White is L = 1, a = b = 0; black is 0.
        let w = oklab(Vec3::ONE);
        assert!((w - Vec3::new(1.0, 0.0, 0.0)).length() < 1e-3, "{w}");
        assert!(oklab(Vec3::ZERO).length() < 1e-6);
        // sRGB red (1, 0, 0): Oklab (0.62796, 0.22486, 0.12585) (Ottosson's reference).
        let r = oklab(Vec3::X);
        assert!(
            (r - Vec3::new(0.62796, 0.22486, 0.12585)).length() < 1e-3,
            "{r}"
        );
        for c in [
            Vec3::new(0.8, 0.2, 0.1),
            Vec3::new(0.1, 0.5, 0.9),
            Vec3::splat(0.5),
        ] {
            assert!((srgb_from_oklab(oklab(c)) - c).length() < 1e-4);
        }
    }

    #[test]
    fn four_fields_give_back_their_four_colours_dark_to_light() {
        let (img, fields) = four_fields(6);
        let p = extract(&img, &opts(4, 1)).unwrap();
        assert_eq!(p.len(), 4);
        // Dark to light by Oklab lightness: navy (L 0.25), red (0.54), green (0.59), cream.
        let order = [1, 0, 3, 2];
        for (s, &f) in p.iter().zip(&order) {
            let want = Vec3::from(fields[f].map(|v| v as f32 / 255.0));
            let d = (s.srgb - want).abs().max_element();
            assert!(d < 0.06, "{} vs {:?}: {d}", s.hex(), fields[f]);
            assert!((s.share - 0.25).abs() < 1e-6);
        }
        let l: Vec<f32> = p.iter().map(|s| oklab(s.srgb).x).collect();
        assert!(l.windows(2).all(|w| w[0] <= w[1]), "{l:?}");
    }

    #[test]
    fn the_same_seed_gives_the_same_palette() {
        let img = RgbaImage::from_fn(50, 50, |x, y| {
            Rgba([(x * 5) as u8, (y * 5) as u8, ((x * y) % 256) as u8, 255])
        });
        let a = extract(&img, &opts(6, 7)).unwrap();
        assert_eq!(a, extract(&img, &opts(6, 7)).unwrap());
        // The shares are a partition of the pixels.
        let total: f32 = a.iter().map(|s| s.share).sum();
        assert!((total - 1.0).abs() < 1e-4);
    }

    #[test]
    fn a_region_limits_the_pixels_counted() {
        let (img, _) = four_fields(0);
        let only_red = Region {
            x: 0,
            y: 0,
            w: 20,
            h: 40,
        };
        let p = extract(
            &img,
            &PaletteOptions {
                region: Some(only_red),
                ..opts(1, 1)
            },
        )
        .unwrap();
        assert_eq!(p[0].hex(), "#c8281e");
        assert_eq!(p[0].share, 1.0);
    }

    #[test]
    fn bad_requests_are_refused() {
        let (img, _) = four_fields(0);
        assert_eq!(extract(&img, &opts(0, 1)), Err(PaletteError::Colors(0)));
        assert_eq!(
            extract(&img, &opts(5, 1)),
            Err(PaletteError::TooFewColours { have: 4 })
        );
        let outside = Region {
            x: 70,
            y: 0,
            w: 20,
            h: 10,
        };
        assert!(matches!(
            extract(
                &img,
                &PaletteOptions {
                    region: Some(outside),
                    ..opts(2, 1)
                }
            ),
            Err(PaletteError::Region {
                width: 80,
                height: 40,
                ..
            })
        ));
        let empty = RgbaImage::from_pixel(4, 4, Rgba([0, 0, 0, 0]));
        assert_eq!(extract(&empty, &opts(1, 1)), Err(PaletteError::Empty));
    }
}
