//! How a line set is drawn: which edges, and the weight, taper, wobble and overshoot of its
//! strokes. A [`Style`] is what one `strokes(...)` node asks for; [`Style::stroke`] turns a
//! chain of visible samples into the points the rasteriser draws.
//!
//! Everything random here is a function of world position (3-D value noise), never of the
//! screen or of where a chain happens to start, so a turntable's lines do not crawl.

use glam::{Vec2, Vec3};

use super::{KindSet, Stroke, StrokePoint};
use crate::math::value3;

/// Widest line a style may ask for, in pixels: past this a typo, not a look, and the cost of
/// drawing grows with the square of the width.
pub const MAX_WIDTH: f32 = 256.0;

/// Most passes a style may draw.
pub const MAX_PASSES: u32 = 8;

/// One line set and its look, as a `strokes(...)` node sets it.
#[derive(Clone, Debug, PartialEq)]
pub struct Style {
    pub kinds: KindSet,
    /// Dihedral angle in degrees under which an edge is a crease (Freestyle's measure).
    pub crease_angle: f32,
    /// Draw the hidden parts of the lines instead of the visible ones.
    pub hidden: bool,
    /// Full width in pixels before the modifiers below.
    pub width: f32,
    /// Pixels over which each end of a stroke thins to nothing.
    pub taper: f32,
    /// Width multipliers at the start, middle and end of a stroke (a quadratic through the
    /// three), the pen's pressure along the stroke.
    pub profile: [f32; 3],
    /// Exponent of `reference depth / depth`: near lines heavier, far lines lighter.
    pub by_distance: f32,
    /// 0..1: lines heavier where the surface is dark, lighter where it is lit.
    pub by_light: f32,
    /// Extra weight on bends: `1 + byCurvature * bend`, the bend saturating at a right angle
    /// turned within ten pixels.
    pub by_curvature: f32,
    /// Sideways wobble in pixels, and the length of one wobble in pixels.
    pub jitter: f32,
    pub wavelength: f32,
    /// Pixels a stroke runs on past each of its ends, as a quick pen does.
    pub overshoot: f32,
    /// Strokes drawn over each other, each with its own wobble.
    pub passes: u32,
    /// 0 solid ink .. 1 a dry brush: streaks along the stroke and breaks across it.
    pub grain: f32,
    pub seed: u32,
}

impl Default for Style {
    fn default() -> Style {
        Style {
            kinds: super::Kind::ALL.into_iter().collect(),
            crease_angle: 134.43,
            hidden: false,
            width: 1.5,
            taper: 0.0,
            profile: [1.0; 3],
            by_distance: 0.0,
            by_light: 0.0,
            by_curvature: 0.0,
            jitter: 0.0,
            wavelength: 40.0,
            overshoot: 0.0,
            passes: 1,
            grain: 0.0,
            seed: 0,
        }
    }
}

/// One visible point of a chain: where it is in the world and on screen, and what the
/// modifiers read there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    pub world: Vec3,
    /// Raster pixels.
    pub screen: Vec2,
    pub depth: f32,
    /// Unit surface normal (the mean of the faces along the edge).
    pub normal: Vec3,
    /// Light at the point, 0 dark .. 1 lit (read only when `by_light` is set).
    pub light: f32,
}

/// Scales shared by a frame's strokes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scales {
    /// Depth at which `by_distance` leaves the width alone (the scene's centre).
    pub depth: f32,
    /// World size of a pixel at that depth: turns pixel wavelengths into world ones.
    pub pixel: f32,
}

impl Style {
    /// The stroke of pass `pass` along `chain`: widths from the modifiers, the wobble and the
    /// overshoot. An empty chain gives an empty stroke.
    pub fn stroke(&self, chain: &[Sample], pass: u32, scales: Scales) -> Stroke {
        let along = arc_lengths(chain);
        let length = along.last().copied().unwrap_or(0.0);
        let bends = bends(chain);
        let seed = self.seed.wrapping_mul(0x9e37_79b9) ^ pass.wrapping_mul(0x85eb_ca6b);
        let world_wave = (self.wavelength * scales.pixel).max(1e-12);
        let mut stroke: Stroke = chain
            .iter()
            .enumerate()
            .map(|(i, s)| {
                let width = self.width
                    * self.along(along[i], length)
                    * self.distance(s.depth, scales.depth)
                    * (1.0 + self.by_light * (1.0 - 2.0 * s.light.clamp(0.0, 1.0)))
                    * (1.0 + self.by_curvature * bends[i]);
                let wobble = self.jitter * (2.0 * value3(s.world / world_wave, seed) - 1.0);
                StrokePoint {
                    p: s.screen + normal(chain, i) * wobble,
                    width: width.clamp(0.0, MAX_WIDTH),
                }
            })
            .collect();
        if self.overshoot > 0.0 && stroke.len() >= 2 {
            let run = |s: &Sample| self.overshoot * (0.5 + value3(s.world / world_wave, !seed));
            let (first, last) = (chain[0], chain[chain.len() - 1]);
            extend(&mut stroke, run(&first), run(&last));
        }
        stroke
    }

    /// Width multiplier at arc length `s` of a stroke `length` long: the profile, times the
    /// taper at both ends.
    fn along(&self, s: f32, length: f32) -> f32 {
        let u = if length > 0.0 { s / length } else { 0.5 };
        let [a, m, b] = self.profile;
        // The quadratic through (0, a), (0.5, m), (1, b), written from `a` so that a flat
        // profile is exact.
        let profile = a + (m - a) * 4.0 * u * (1.0 - u) + (b - a) * u * (2.0 * u - 1.0);
        let taper = if self.taper > 0.0 {
            let t = (s.min(length - s) / self.taper).clamp(0.0, 1.0);
            // A pen lifts off smoothly: the width falls as a quarter circle, not a wedge.
            (t * (2.0 - t)).sqrt()
        } else {
            1.0
        };
        profile.max(0.0) * taper
    }

    fn distance(&self, depth: f32, reference: f32) -> f32 {
        if self.by_distance == 0.0 || depth <= 0.0 || reference <= 0.0 {
            return 1.0;
        }
        (reference / depth).powf(self.by_distance).clamp(0.0, 16.0)
    }
}

/// Cumulative screen length at each sample.
fn arc_lengths(chain: &[Sample]) -> Vec<f32> {
    let mut s = 0.0;
    let mut out = Vec::with_capacity(chain.len());
    for (i, c) in chain.iter().enumerate() {
        if i > 0 {
            s += c.screen.distance(chain[i - 1].screen);
        }
        out.push(s);
    }
    out
}

/// How sharply the chain turns at each sample, 0 straight .. 1 a right angle within ten
/// pixels (or sharper).
fn bends(chain: &[Sample]) -> Vec<f32> {
    const REACH: f32 = 10.0;
    (0..chain.len())
        .map(|i| {
            if i == 0 || i + 1 == chain.len() {
                return 0.0;
            }
            let (a, b, c) = (chain[i - 1].screen, chain[i].screen, chain[i + 1].screen);
            let (d0, d1) = ((b - a).normalize_or_zero(), (c - b).normalize_or_zero());
            let angle = d0.dot(d1).clamp(-1.0, 1.0).acos();
            let span = 0.5 * (a.distance(b) + b.distance(c));
            (angle / std::f32::consts::FRAC_PI_2 * (REACH / span.max(REACH)).min(1.0)).min(1.0)
        })
        .collect()
}

/// The unit screen normal of the chain at sample `i` (left of the direction of travel).
fn normal(chain: &[Sample], i: usize) -> Vec2 {
    let a = chain[i.saturating_sub(1)].screen;
    let b = chain[(i + 1).min(chain.len() - 1)].screen;
    let d = (b - a).normalize_or_zero();
    Vec2::new(-d.y, d.x)
}

/// Runs the stroke on past its ends along its end directions.
fn extend(stroke: &mut Stroke, before: f32, after: f32) {
    let n = stroke.len();
    let start = stroke[0];
    let dir = (start.p - stroke[1].p).normalize_or_zero();
    let end = stroke[n - 1];
    let dir_end = (end.p - stroke[n - 2].p).normalize_or_zero();
    stroke.insert(
        0,
        StrokePoint {
            p: start.p + dir * before,
            width: start.width,
        },
    );
    stroke.push(StrokePoint {
        p: end.p + dir_end * after,
        width: end.width,
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(n: usize, step: f32) -> Vec<Sample> {
        (0..n)
            .map(|i| Sample {
                world: Vec3::new(i as f32 * 0.01, 0.0, 0.0),
                screen: Vec2::new(i as f32 * step, 10.0),
                depth: 5.0,
                normal: Vec3::Z,
                light: 0.5,
            })
            .collect()
    }

    const SCALES: Scales = Scales {
        depth: 5.0,
        pixel: 0.01,
    };

    fn widths(s: &Stroke) -> Vec<f32> {
        s.iter().map(|p| p.width).collect()
    }

    #[test]
    fn plain_style_is_its_width_everywhere() {
        let s = Style::default().stroke(&line(5, 2.0), 0, SCALES);
        assert_eq!(widths(&s), vec![1.5; 5]);
        assert_eq!(s[3].p, Vec2::new(6.0, 10.0));
    }

    #[test]
    fn taper_is_a_quarter_circle_at_each_end() {
        let style = Style {
            width: 2.0,
            taper: 4.0,
            ..Style::default()
        };
        // Samples every 2 px over 20 px: ends 0, then t = 0.5 -> sqrt(0.75), then full.
        let w = widths(&style.stroke(&line(11, 2.0), 0, SCALES));
        let mid = 2.0 * 0.75f32.sqrt();
        assert_eq!(w[0], 0.0);
        assert!(
            (w[1] - mid).abs() < 1e-6 && (w[9] - mid).abs() < 1e-6,
            "{w:?}"
        );
        assert_eq!(&w[2..9], &[2.0; 7]);
        assert_eq!(w[10], 0.0);
    }

    #[test]
    fn profile_passes_through_its_three_values() {
        let style = Style {
            width: 1.0,
            profile: [0.5, 2.0, 1.0],
            ..Style::default()
        };
        let w = widths(&style.stroke(&line(5, 1.0), 0, SCALES));
        assert!(
            (w[0] - 0.5).abs() < 1e-6 && (w[2] - 2.0).abs() < 1e-6 && (w[4] - 1.0).abs() < 1e-6
        );
        // u = 0.25: 0.5 + 1.5 * 4 * 0.25 * 0.75 + 0.5 * 0.25 * -0.5 = 1.5625.
        assert!((w[1] - 1.5625).abs() < 1e-6, "{w:?}");
    }

    #[test]
    fn distance_and_light_scale_the_width() {
        let mut chain = line(3, 1.0);
        chain[1].depth = 10.0;
        chain[1].light = 1.0;
        chain[2].light = 0.0;
        let far = Style {
            width: 1.0,
            by_distance: 1.0,
            ..Style::default()
        };
        assert_eq!(widths(&far.stroke(&chain, 0, SCALES)), vec![1.0, 0.5, 1.0]);
        let light = Style {
            width: 1.0,
            by_light: 0.5,
            ..Style::default()
        };
        assert_eq!(
            widths(&light.stroke(&chain, 0, SCALES)),
            vec![1.0, 0.5, 1.5]
        );
    }

    #[test]
    fn a_right_angle_is_a_full_bend() {
        let mut chain = line(3, 10.0);
        chain[2].screen = Vec2::new(10.0, 20.0);
        let style = Style {
            width: 1.0,
            by_curvature: 1.0,
            ..Style::default()
        };
        let w = widths(&style.stroke(&chain, 0, SCALES));
        assert!((w[1] - 2.0).abs() < 1e-5, "{w:?}");
        assert_eq!((w[0], w[2]), (1.0, 1.0));
    }

    #[test]
    fn wobble_follows_the_world_not_the_chain() {
        let style = Style {
            jitter: 2.0,
            wavelength: 5.0,
            ..Style::default()
        };
        let chain = line(30, 1.0);
        let whole = style.stroke(&chain, 0, SCALES);
        let tail = style.stroke(&chain[10..], 0, SCALES);
        // The same world point wobbles the same whatever the chain starts with.
        assert_eq!(whole[15].p, tail[5].p);
        assert!(whole.iter().all(|p| (p.p.y - 10.0).abs() <= 2.0));
        assert!(whole.iter().any(|p| (p.p.y - 10.0).abs() > 0.2));
        let other_pass = style.stroke(&chain, 1, SCALES);
        assert_ne!(whole[15].p, other_pass[15].p);
    }

    #[test]
    fn overshoot_runs_on_past_both_ends() {
        let style = Style {
            overshoot: 4.0,
            ..Style::default()
        };
        let s = style.stroke(&line(3, 2.0), 0, SCALES);
        assert_eq!(s.len(), 5);
        // Between 0.5 and 1.5 times the overshoot, along the line.
        assert!(
            s[0].p.x <= -2.0 && s[0].p.x >= -6.0 && s[0].p.y == 10.0,
            "{:?}",
            s[0]
        );
        assert!(s[4].p.x >= 6.0 && s[4].p.x <= 10.0, "{:?}", s[4]);
    }

    #[test]
    fn widths_are_capped() {
        let style = Style {
            width: 200.0,
            profile: [4.0; 3],
            ..Style::default()
        };
        assert_eq!(
            widths(&style.stroke(&line(2, 1.0), 0, SCALES)),
            vec![MAX_WIDTH; 2]
        );
    }
}
