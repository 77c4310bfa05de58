//! Hand-drawn-looking strokes rasterised on a torus, and the best-of-candidates placement that
//! keeps their density even.
//!
//! A stroke lives in unit tile coordinates (`[0,1)^2`, wrapping), so one stroke can be drawn
//! at every mip level of a tonal art map; its width is in *pixels*, which is Praun et al.'s
//! rule for TAM levels: a coarser level shows the same pen, hence darkens faster per stroke.

use super::noise::perlin2;
use glam::Vec2;

/// One stroke: a slightly wobbling band with soft edges, tapered ends and varying pressure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Stroke {
    /// Start of the centre line, unit tile coordinates.
    pub start: Vec2,
    /// Unit direction of travel.
    pub dir: Vec2,
    /// Length in tile units; kept below ~0.8 so a stroke never overlaps itself on the torus.
    pub length: f32,
    /// Half the band width, pixels.
    pub half_width: f32,
    /// Width of the edge ramp, pixels (>= 1 anti-aliases thin lines).
    pub softness: f32,
    /// Amplitude of the sideways drift of the centre line, tile units.
    pub wobble: f32,
    /// Peak opacity in `[0, 1]`.
    pub pressure: f32,
    /// How much the pressure fades and returns along the stroke, `[0, 1]`.
    pub grain: f32,
    /// Fraction of the length over which each end fades in/out (a pen lands crisply, a
    /// charcoal stick gradually).
    pub taper: f32,
    /// Seed of this stroke's wobble/pressure noise.
    pub seed: u32,
}

fn smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// Solves `lo <= a x + b <= hi` for `x`.
fn solve(a: f32, b: f32, lo: f32, hi: f32) -> Option<(f32, f32)> {
    if a.abs() < 1e-9 {
        return (lo <= b && b <= hi).then_some((f32::MIN, f32::MAX));
    }
    let (x0, x1) = ((lo - b) / a, (hi - b) / a);
    Some((x0.min(x1), x0.max(x1)))
}

impl Stroke {
    /// Calls `f(pixel_index, coverage)` for every pixel of a `size x size` torus the stroke
    /// touches, `coverage` in `(0, 1]` already including pressure.
    pub fn rasterise(&self, size: u32, mut f: impl FnMut(usize, f32)) {
        let s = size as f32;
        let n = Vec2::new(-self.dir.y, self.dir.x);
        let hw_max = self.half_width * 1.25 + self.softness;
        let margin = self.wobble + hw_max / s; // band half-width bound, tile units
        let end = self.start + self.dir * self.length;
        let lo = self.start.min(end) - Vec2::splat(margin);
        let hi = self.start.max(end) + Vec2::splat(margin);
        let y0 = (lo.y * s).floor() as i64;
        // Clip the scan to one period: lengths are kept short enough that this never cuts a
        // stroke, and it guarantees no pixel is visited twice (which would double its ink).
        let y1 = ((hi.y * s).ceil() as i64).min(y0 + size as i64 - 1);
        let bx0 = (lo.x * s).floor() as i64;
        let bx1 = ((hi.x * s).ceil() as i64).min(bx0 + size as i64 - 1);
        for py in y0..=y1 {
            let yc = (py as f32 + 0.5) / s - self.start.y;
            // x-range where the pixel centre is within the bounding band and the length.
            let Some((ax, bx)) = solve(n.x, n.y * yc, -margin, margin) else {
                continue;
            };
            let Some((cx, dx)) = solve(self.dir.x, self.dir.y * yc, 0.0, self.length) else {
                continue;
            };
            let xs = ((ax.max(cx) + self.start.x) * s - 0.5).floor() as i64;
            let xe = ((bx.min(dx) + self.start.x) * s - 0.5).ceil() as i64;
            let row = py.rem_euclid(size as i64) as usize * size as usize;
            for px in xs.max(bx0)..=xe.min(bx1) {
                let q = Vec2::new((px as f32 + 0.5) / s, (py as f32 + 0.5) / s) - self.start;
                let t = q.dot(self.dir);
                if !(0.0..=self.length).contains(&t) {
                    continue;
                }
                let u = t / self.length;
                let seed = self.seed;
                let drift = self.wobble * perlin2(Vec2::new(u * 1.7, 0.5), seed);
                let d = ((q.dot(n) - drift) * s).abs();
                let hw = self.half_width * (1.0 + 0.2 * perlin2(Vec2::new(u * 5.0, 3.5), seed));
                let edge = ((hw - d) / self.softness + 0.5).clamp(0.0, 1.0);
                if edge <= 0.0 {
                    continue;
                }
                let taper = smoothstep(0.0, self.taper, u) * smoothstep(0.0, self.taper, 1.0 - u);
                let fade = 0.5 + 0.5 * perlin2(Vec2::new(u * 3.0, 7.5), seed);
                let pressure = self.pressure * (1.0 - self.grain * fade);
                let c = edge * taper * pressure;
                if c > 0.0 {
                    f(row + px.rem_euclid(size as i64) as usize, c);
                }
            }
        }
    }
}

/// Accumulated ink coverage of a square tile: 0 = bare paper, 1 = opaque ink. Strokes combine
/// like layered transparent marks, `a' = a + (1 - a) c`, so ink only ever increases.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct InkPlane {
    pub size: u32,
    pub ink: Vec<f32>,
}

impl InkPlane {
    pub fn new(size: u32) -> InkPlane {
        InkPlane {
            size,
            ink: vec![0.0; size as usize * size as usize],
        }
    }

    /// Mean coverage.
    pub fn mean(&self) -> f32 {
        super::measure::mean(&self.ink)
    }

    /// Coverage `stroke` would add to the mean, without drawing it.
    pub fn gain(&self, stroke: &Stroke) -> f32 {
        let mut sum = 0.0f64;
        stroke.rasterise(self.size, |i, c| sum += ((1.0 - self.ink[i]) * c) as f64);
        (sum / self.ink.len() as f64) as f32
    }

    pub fn draw(&mut self, stroke: &Stroke) {
        let ink = &mut self.ink;
        stroke.rasterise(self.size, |i, c| ink[i] += (1.0 - ink[i]) * c);
    }
}

/// Of several candidate strokes, the one adding the most ink summed over `levels`: it overlaps
/// existing ink least, which spreads strokes evenly (Praun et al.'s "best of candidates"
/// rule, and the thesis's demand that marks be evenly dispersed).
pub(crate) fn best_candidate(levels: &[InkPlane], candidates: &[Stroke]) -> Option<Stroke> {
    let score = |s: &Stroke| levels.iter().map(|l| l.gain(s)).sum::<f32>();
    let mut best: Option<(f32, Stroke)> = None;
    for c in candidates {
        let g = score(c);
        // Strict ">" keeps the first of equal candidates, so the choice is deterministic.
        if best.as_ref().is_none_or(|(b, _)| g > *b) {
            best = Some((g, *c));
        }
    }
    best.map(|(_, s)| s)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(start: Vec2, dir: Vec2, length: f32) -> Stroke {
        Stroke {
            start,
            dir: dir.normalize(),
            length,
            half_width: 2.0,
            softness: 1.0,
            wobble: 0.0,
            pressure: 1.0,
            grain: 0.0,
            taper: 0.06,
            seed: 0,
        }
    }

    #[test]
    fn horizontal_line_covers_its_rows() {
        let mut p = InkPlane::new(32);
        p.draw(&line(Vec2::new(0.1, 0.5), Vec2::X, 0.5));
        // Pixel centres at y = 15.5 and 16.5 are 0.5 px from the centre line at 16.0: edge
        // coverage (hw - 0.5) / 1 + 0.5 >= 1 for hw >= 1.6 (2 px +-20% width jitter), away
        // from the tapered ends.
        assert!((p.ink[15 * 32 + 10] - 1.0).abs() < 1e-5);
        assert!((p.ink[16 * 32 + 10] - 1.0).abs() < 1e-5);
        assert_eq!(p.ink[10 * 32 + 10], 0.0);
        assert_eq!(p.ink[15 * 32 + 25], 0.0); // beyond the end (x = 0.6 * 32 = 19.2)
    }

    #[test]
    fn strokes_wrap_around_the_torus() {
        let mut p = InkPlane::new(16);
        p.draw(&line(Vec2::new(0.8, 0.25), Vec2::X, 0.5));
        let row = 3 * 16;
        assert!(p.ink[row + 14] > 0.5, "before the seam");
        assert!(p.ink[row + 2] > 0.5, "after the seam");
        assert_eq!(p.ink[row + 8], 0.0);
    }

    #[test]
    fn ink_never_exceeds_one_and_best_candidate_avoids_overlap() {
        let mut p = InkPlane::new(32);
        let a = line(Vec2::new(0.1, 0.5), Vec2::X, 0.6);
        for _ in 0..5 {
            p.draw(&a);
        }
        assert!(p.ink.iter().all(|&v| (0.0..=1.0).contains(&v)));
        let b = line(Vec2::new(0.1, 0.2), Vec2::X, 0.6);
        let best = best_candidate(std::slice::from_ref(&p), &[a, b]);
        assert_eq!(best, Some(b));
    }
}
