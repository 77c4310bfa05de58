//! Strokes drawn anti-aliased into per-pixel coverage.
//!
//! A stroke is a union of tapered capsules (round-capped segments whose radius varies
//! linearly). Each pixel's coverage is the exact box filter of the capsule's nearest edge,
//! treated as a straight line at the pixel (and of the opposite edge too when the line is
//! thin), so a straight band's coverage sums to its true area. Work is per segment over the
//! rows it can touch, in horizontal bands of rows drawn in parallel: each band owns its rows,
//! so the result is the same at any thread count.

use glam::Vec2;
use rayon::prelude::*;

use super::{Stroke, StrokePoint};

/// Per-pixel ink coverage in [0, 1], row-major, row 0 at the top.
#[derive(Clone, Debug, PartialEq)]
pub struct Coverage {
    pub width: u32,
    pub height: u32,
    pub data: Vec<f32>,
}

impl Coverage {
    /// An empty (inkless) frame.
    pub fn new(width: u32, height: u32) -> Coverage {
        Coverage {
            width,
            height,
            data: vec![0.0; width as usize * height as usize],
        }
    }

    /// The coverage of pixel `(x, y)`; 0 outside the frame.
    pub fn at(&self, x: u32, y: u32) -> f32 {
        if x >= self.width || y >= self.height {
            return 0.0;
        }
        self.data[y as usize * self.width as usize + x as usize]
    }
}

/// What the ink looks like along and across a stroke: a multiplier in [0, 1] of the coverage
/// at arc length `s` (pixels from the stroke's start) and across position `v` (-1 .. 1, edge
/// to edge; `v > 0` on the stroke's left, which is up for a stroke going right on screen).
/// Plain ink is `|_, _| 1.0`.
pub trait Brush: Sync {
    fn ink(&self, s: f32, v: f32) -> f32;
}

impl<F: Fn(f32, f32) -> f32 + Sync> Brush for F {
    fn ink(&self, s: f32, v: f32) -> f32 {
        self(s, v)
    }
}

/// Rows per band: few enough that a 1920 px band's cells stay in a core's L2 cache (strokes
/// land at random places in it), many enough that most segments fall in one or two bands.
const BAND_ROWS: u32 = 8;

/// How far past a shape's outline a pixel centre can still see it: half the pixel's diagonal.
const FILTER_REACH: f32 = 0.7072;

/// Draws every stroke into `cov` (union: a pixel keeps the most ink any stroke gives it, so
/// joins and crossings never darken twice and the result does not depend on order).
pub fn draw(cov: &mut Coverage, strokes: &[Stroke], brush: &dyn Brush) {
    let (w, h) = (cov.width, cov.height);
    if w == 0 || h == 0 {
        return;
    }
    let bins = bin(&segments(strokes, w, h), h);
    let band_len = w as usize * BAND_ROWS as usize;
    cov.data
        .par_chunks_mut(band_len)
        .zip(bins.par_iter())
        .enumerate()
        .for_each_init(Scratch::default, |scratch, (b, (rows, segs))| {
            let band = Band {
                width: w,
                y0: b as u32 * BAND_ROWS,
                rows: (rows.len() / w as usize) as u32,
            };
            band.draw(rows, scratch, segs, brush);
        });
}

/// One tapered capsule of a stroke, ready to draw.
#[derive(Clone, Copy, Debug)]
struct Seg {
    /// The stroke it belongs to: nearest-segment brush lookups are within one stroke.
    stroke: u32,
    a: Vec2,
    /// Unit direction from `a` to the far end (any unit vector for a disc).
    d: Vec2,
    len: f32,
    /// 1 / len, or 0 for a disc.
    inv_len: f32,
    ra: f32,
    rb: f32,
    /// Cosine and sine of the outline's slope against the axis (taper).
    cos: f32,
    sin: f32,
    /// The box filter on the flanks, whose normal is fixed.
    flank: Filter,
    /// Ink scale at each end: a line thinner than a pixel is drawn 1 px wide and this faint.
    ka: f32,
    kb: f32,
    /// Arc length at `a`.
    s0: f32,
}

/// The capsules of all strokes that can reach the frame, in stroke order.
fn segments(strokes: &[Stroke], w: u32, h: u32) -> Vec<Seg> {
    let mut out = Vec::new();
    for (i, stroke) in strokes.iter().enumerate() {
        let Ok(id) = u32::try_from(i) else { break };
        let mut s = 0.0;
        for run in stroke.split(|p| !valid(p)) {
            match run {
                [] => {}
                [p] => push_piece(&mut out, id, *p, *p, s, w, h),
                _ => {
                    for pair in run.windows(2) {
                        let len = pair[0].p.distance(pair[1].p);
                        push_piece(&mut out, id, pair[0], pair[1], s, w, h);
                        s += len;
                    }
                }
            }
        }
    }
    out
}

fn valid(p: &StrokePoint) -> bool {
    p.p.is_finite() && p.width.is_finite() && p.width >= 0.0
}

/// The segment `p -> q`, split where its width crosses 1 px so that each part has either a
/// linear radius (wide) or a linear ink scale at radius 0.5 (thin).
fn push_piece(
    out: &mut Vec<Seg>,
    id: u32,
    p: StrokePoint,
    q: StrokePoint,
    s0: f32,
    w: u32,
    h: u32,
) {
    let (wp, wq) = (p.width, q.width);
    if (wp - 1.0) * (wq - 1.0) < 0.0 {
        let t = (1.0 - wp) / (wq - wp);
        let m = StrokePoint {
            p: p.p.lerp(q.p, t),
            width: 1.0,
        };
        let sm = s0 + p.p.distance(m.p);
        push_seg(out, id, p, m, s0, w, h);
        push_seg(out, id, m, q, sm, w, h);
    } else {
        push_seg(out, id, p, q, s0, w, h);
    }
}

fn push_seg(out: &mut Vec<Seg>, id: u32, p: StrokePoint, q: StrokePoint, s0: f32, w: u32, h: u32) {
    let (ka, kb) = (p.width.min(1.0), q.width.min(1.0));
    if ka <= 0.0 && kb <= 0.0 {
        return;
    }
    let (mut a, mut ra, mut rb) = (p.p, p.width.max(1.0) * 0.5, q.width.max(1.0) * 0.5);
    let mut len = p.p.distance(q.p);
    let mut d = if len > 0.0 {
        (q.p - p.p) / len
    } else {
        Vec2::X
    };
    let mut s0 = s0;
    // One end's disc holds the other: the capsule is that disc.
    if len <= (ra - rb).abs() {
        if rb > ra {
            a = q.p;
            ra = rb;
            s0 += len;
        }
        rb = ra;
        len = 0.0;
        d = Vec2::X;
    }
    let sin = (ra - rb) / len.max(f32::MIN_POSITIVE);
    let sin = if len > 0.0 { sin } else { 0.0 };
    let cos = (1.0 - sin * sin).max(0.0).sqrt();
    let seg = Seg {
        stroke: id,
        a,
        d,
        len,
        inv_len: if len > 0.0 { 1.0 / len } else { 0.0 },
        ra,
        rb,
        cos,
        sin,
        ka,
        kb,
        s0,
        flank: Filter::new(Vec2::new(d.y, -d.x) * cos + d * sin),
    };
    if !(seg.len.is_finite() && seg.ra.is_finite() && seg.rb.is_finite() && seg.s0.is_finite()) {
        return;
    }
    let (lo, hi) = seg.bounds();
    if hi.x < 0.0 || hi.y < 0.0 || lo.x > w as f32 || lo.y > h as f32 {
        return;
    }
    out.push(seg);
}

/// For each band, the segments whose bounds reach its rows, in order: copies, so that a band
/// reads its segments from contiguous memory.
fn bin(segs: &[Seg], h: u32) -> Vec<Vec<Seg>> {
    let bands = h.div_ceil(BAND_ROWS) as usize;
    let mut bins = vec![Vec::new(); bands];
    for s in segs {
        let (lo, hi) = s.bounds();
        let first = (lo.y.max(0.0) / BAND_ROWS as f32) as usize;
        let last = ((hi.y.max(0.0) / BAND_ROWS as f32) as usize).min(bands - 1);
        for b in &mut bins[first.min(bands)..=last] {
            b.push(*s);
        }
    }
    bins
}

/// What a segment gives one pixel.
struct Hit {
    coverage: f32,
    /// Signed distance from the pixel centre to the outline (negative inside).
    dist: f32,
    s: f32,
    v: f32,
}

impl Seg {
    fn reach(&self) -> f32 {
        self.ra.max(self.rb) + FILTER_REACH
    }

    fn b(&self) -> Vec2 {
        self.a + self.d * self.len
    }

    /// Bounds of the pixels centres it can touch.
    fn bounds(&self) -> (Vec2, Vec2) {
        let r = Vec2::splat(self.reach());
        let b = self.b();
        (self.a.min(b) - r, self.a.max(b) + r)
    }

    /// The x range of pixel centres in the row centred at `yc` it can touch: the row's cut
    /// through the (convex) capsule of radius `reach` around the axis, the hull of its cuts
    /// through the two end discs and the band between them.
    fn span(&self, yc: f32) -> Option<(f32, f32)> {
        let r = self.reach();
        let mut hull: Option<(f32, f32)> = None;
        let mut add = |lo: f32, hi: f32| {
            if lo <= hi {
                hull = Some(hull.map_or((lo, hi), |(l, h)| (l.min(lo), h.max(hi))));
            }
        };
        for e in [self.a, self.b()] {
            let dy = yc - e.y;
            if dy.abs() <= r {
                let h = (r * r - dy * dy).sqrt();
                add(e.x - h, e.x + h);
            }
        }
        if self.len > 0.0 {
            // Along and across the axis are linear in x on the row.
            let y = yc - self.a.y;
            let along = cut(y * self.d.y, self.d.x, 0.0, self.len);
            let across = cut(-y * self.d.x, self.d.y, -r, r);
            if let (Some(u), Some(v)) = (along, across) {
                add(self.a.x + u.0.max(v.0), self.a.x + u.1.min(v.1));
            }
        }
        hull
    }

    /// The uneven capsule's signed distance at `c` (after Inigo Quilez's `sdUnevenCapsule`),
    /// the outline's outward normal there, and where along and across the axis `c` lies.
    fn hit(&self, c: Vec2) -> Option<Hit> {
        let p = c - self.a;
        let along = p.dot(self.d);
        // The left of travel on a y-down screen.
        let left = p.dot(Vec2::new(self.d.y, -self.d.x));
        let across = left.abs();
        let k = self.cos * along - self.sin * across;
        let (dist, filter) = if k < 0.0 {
            self.cap(p, self.ra)?
        } else if k > self.cos * self.len {
            self.cap(p - self.d * self.len, self.rb)?
        } else {
            // On a flank the outline is straight, tilted by the taper.
            let dist = self.cos * across + self.sin * along - self.ra;
            if dist >= self.flank.h2 {
                return None;
            }
            (dist, self.flank)
        };
        let t = if self.len > 0.0 {
            (along * self.inv_len).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let r = self.ra + (self.rb - self.ra) * t;
        let k_ink = self.ka + (self.kb - self.ka) * t;
        let inside = filter.area(-dist) - filter.area(-dist - 2.0 * r);
        let coverage = (inside * k_ink).clamp(0.0, 1.0);
        if coverage <= 0.0 {
            return None;
        }
        Some(Hit {
            coverage,
            dist,
            s: self.s0 + t * self.len,
            v: (left / r).clamp(-1.0, 1.0),
        })
    }
}

impl Seg {
    /// Distance and filter at `q` from the centre of an end disc of radius `r`, or `None`
    /// where the disc cannot reach (checked before the square root).
    fn cap(&self, q: Vec2, r: f32) -> Option<(f32, Filter)> {
        let l2 = q.length_squared();
        let reach = r + FILTER_REACH;
        if l2 >= reach * reach {
            return None;
        }
        let l = l2.sqrt();
        let n = radial(q, l, self.d);
        let filter = Filter::new(n);
        let dist = l - r;
        (dist < filter.h2).then_some((dist, filter))
    }
}

/// The `x` where `c0 + c1 x` lies in `[lo, hi]`, as an interval (unbounded if `c1` is 0).
fn cut(c0: f32, c1: f32, lo: f32, hi: f32) -> Option<(f32, f32)> {
    if c1.abs() < 1e-6 {
        return (lo..=hi)
            .contains(&c0)
            .then_some((f32::NEG_INFINITY, f32::INFINITY));
    }
    let (u, v) = ((lo - c0) / c1, (hi - c0) / c1);
    Some((u.min(v), u.max(v)))
}

/// The unit vector along `p` of length `l`, or `fallback` at the centre.
fn radial(p: Vec2, l: f32, fallback: Vec2) -> Vec2 {
    if l > 1e-6 {
        p / l
    } else {
        fallback
    }
}

/// The box filter of a unit pixel against a straight edge of a given normal.
#[derive(Clone, Copy, Debug)]
struct Filter {
    h1: f32,
    /// How far from the edge a pixel centre still sees it.
    h2: f32,
    inv_a: f32,
    inv_2ab: f32,
}

impl Filter {
    fn new(n: Vec2) -> Filter {
        let (x, y) = (n.x.abs(), n.y.abs());
        let (a, b) = if x >= y { (x, y) } else { (y, x) };
        let a = a.max(1e-6);
        Filter {
            h1: 0.5 * (a - b),
            h2: 0.5 * (a + b),
            inv_a: 1.0 / a,
            // With b = 0 the corner ramps are empty and this is never used.
            inv_2ab: if b > 0.0 { 0.5 / (a * b) } else { 0.0 },
        }
    }

    /// The fraction of a unit pixel (centred at 0) on the inner side of the edge at distance
    /// `x` from its centre (`x > 0`: the centre is inside). Exact: the projection of a uniform
    /// square on the normal has a trapezoid density, and this is its distribution function.
    fn area(&self, x: f32) -> f32 {
        if x <= -self.h2 {
            0.0
        } else if x >= self.h2 {
            1.0
        } else if x < -self.h1 {
            let e = x + self.h2;
            e * e * self.inv_2ab
        } else if x > self.h1 {
            let e = self.h2 - x;
            1.0 - e * e * self.inv_2ab
        } else {
            0.5 + x * self.inv_a
        }
    }
}

/// `floor(x)` for `x >= 0` (0 below, saturating above): a cast, where `f32::floor` is a libm
/// call on baseline x86-64.
fn floor_u32(x: f32) -> u32 {
    x.max(0.0) as u32
}

/// A band of rows being drawn.
struct Band {
    width: u32,
    y0: u32,
    rows: u32,
}

/// Per pixel of a band, the stroke now being drawn there: coverage and ink are combined
/// within one stroke (ink from its nearest segment) before the union with other strokes.
#[derive(Clone, Copy, Default)]
struct Cell {
    /// Which stroke visit last touched the pixel ([`Scratch::visit`]); 0 for none.
    stamp: u32,
    /// The pixel's value before that stroke.
    base: f32,
    nearest: f32,
    coverage: f32,
    ink: f32,
}

/// One thread's cells, reused band after band without clearing: each run of a stroke's
/// segments in a band is a new visit number, never seen before by these cells.
#[derive(Default)]
struct Scratch {
    cells: Vec<Cell>,
    visit: u32,
}

impl Band {
    fn draw(&self, out: &mut [f32], sc: &mut Scratch, segs: &[Seg], brush: &dyn Brush) {
        if segs.is_empty() {
            return;
        }
        if sc.cells.len() < out.len() {
            sc.cells.resize(out.len(), Cell::default());
        }
        let mut stroke = None;
        for seg in segs {
            if stroke != Some(seg.stroke) {
                stroke = Some(seg.stroke);
                sc.visit = match sc.visit.checked_add(1) {
                    Some(v) => v,
                    None => {
                        // After 4 billion visits numbers would repeat: start the cells afresh.
                        sc.cells.fill(Cell::default());
                        1
                    }
                };
            }
            self.seg(out, &mut sc.cells, seg, sc.visit, brush);
        }
    }

    fn seg(&self, out: &mut [f32], cells: &mut [Cell], seg: &Seg, stamp: u32, brush: &dyn Brush) {
        let wf = self.width as f32;
        let (lo, hi) = seg.bounds();
        let y0 = self.y0 as f32;
        let first_row = floor_u32(lo.y - y0 - 0.5);
        let end_row = (floor_u32((hi.y - y0 + 0.5).min(self.rows as f32)) + 1).min(self.rows);
        for row in first_row..end_row {
            let yc = (self.y0 + row) as f32 + 0.5;
            let Some((x0, x1)) = seg.span(yc) else {
                continue;
            };
            if x1 < 0.0 || x0 > wf {
                continue;
            }
            // Pixel x has its centre at x + 0.5.
            let first = floor_u32(x0 - 0.5);
            let last = (floor_u32((x1 - 0.5).min(wf)) + 1).min(self.width - 1);
            let line = (row * self.width) as usize;
            for x in first..=last {
                let Some(hit) = seg.hit(Vec2::new(x as f32 + 0.5, yc)) else {
                    continue;
                };
                let i = line + x as usize;
                let c = &mut cells[i];
                if c.stamp != stamp {
                    *c = Cell {
                        stamp,
                        base: out[i],
                        nearest: f32::INFINITY,
                        coverage: 0.0,
                        ink: 0.0,
                    };
                }
                c.coverage = c.coverage.max(hit.coverage);
                if hit.dist < c.nearest {
                    c.nearest = hit.dist;
                    let ink = brush.ink(hit.s, hit.v);
                    c.ink = if ink.is_nan() {
                        0.0
                    } else {
                        ink.clamp(0.0, 1.0)
                    };
                }
                out[i] = c.base.max(c.coverage * c.ink);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pt(x: f32, y: f32, width: f32) -> StrokePoint {
        StrokePoint {
            p: Vec2::new(x, y),
            width,
        }
    }

    fn plain(_: f32, _: f32) -> f32 {
        1.0
    }

    fn drawn(w: u32, h: u32, strokes: &[Stroke]) -> Coverage {
        let mut cov = Coverage::new(w, h);
        draw(&mut cov, strokes, &plain);
        cov
    }

    fn column_sum(cov: &Coverage, x: u32) -> f32 {
        (0..cov.height).map(|y| cov.at(x, y)).sum()
    }

    #[test]
    fn horizontal_3px_line_covers_three_rows_exactly() {
        let cov = drawn(40, 20, &[vec![pt(2.0, 10.5, 3.0), pt(38.0, 10.5, 3.0)]]);
        for x in 5..35 {
            for y in 0..20 {
                let want = if (9..=11).contains(&y) { 1.0 } else { 0.0 };
                assert_eq!(cov.at(x, y), want, "pixel ({x}, {y})");
            }
        }
    }

    #[test]
    fn column_sums_are_the_width_at_any_angle() {
        for width in [0.5, 1.0, 1.5, 4.0] {
            for degrees in [0.0f32, 30.0, 45.0] {
                let (sin, cos) = degrees.to_radians().sin_cos();
                let c = Vec2::new(100.3, 100.7);
                let d = Vec2::new(cos, sin) * 90.0;
                let stroke = vec![
                    pt((c - d).x, (c - d).y, width),
                    pt((c + d).x, (c + d).y, width),
                ];
                let cov = drawn(200, 200, &[stroke]);
                // A band of width w crosses a 1 px column over w / cos of its slope.
                let want = width / cos;
                for x in 70..130 {
                    let got = column_sum(&cov, x);
                    assert!(
                        (got - want).abs() <= 0.02 * want,
                        "width {width} at {degrees} deg, column {x}: {got} vs {want}"
                    );
                }
            }
        }
    }

    #[test]
    fn thin_line_is_faint_not_dotted() {
        let (sin, cos) = 30f32.to_radians().sin_cos();
        let stroke = vec![
            pt(10.0, 10.0, 0.3),
            pt(10.0 + 150.0 * cos, 10.0 + 150.0 * sin, 0.3),
        ];
        let cov = drawn(160, 100, &[stroke]);
        assert!(cov.data.iter().all(|&c| c <= 0.3 + 1e-6));
        for x in 20..120 {
            let got = column_sum(&cov, x);
            assert!(
                (got - 0.3 / cos).abs() < 0.02 * 0.3 / cos,
                "column {x}: {got}"
            );
        }
    }

    #[test]
    fn tapered_stroke_fades_along_its_length() {
        let cov = drawn(120, 20, &[vec![pt(10.0, 10.5, 4.0), pt(110.0, 10.5, 0.0)]]);
        let sums: Vec<f32> = (14..108).map(|x| column_sum(&cov, x)).collect();
        for (i, w) in sums.windows(2).enumerate() {
            assert!(w[1] < w[0], "column {}: {} then {}", 14 + i, w[0], w[1]);
        }
        assert!(sums[0] > 3.5 && sums[sums.len() - 1] < 0.2, "{sums:?}");
    }

    #[test]
    fn crossing_pixel_is_one_not_two() {
        let across = vec![pt(2.0, 20.5, 3.0), pt(38.0, 20.5, 3.0)];
        let down = vec![pt(20.5, 2.0, 3.0), pt(20.5, 38.0, 3.0)];
        let cov = drawn(40, 40, &[across, down]);
        assert_eq!(cov.at(20, 20), 1.0);
        assert!(cov.data.iter().all(|&c| (0.0..=1.0).contains(&c)));
    }

    #[test]
    fn joins_do_not_darken_twice() {
        let thin = vec![pt(5.0, 10.5, 0.5), pt(20.0, 10.5, 0.5), pt(35.0, 10.5, 0.5)];
        let cov = drawn(40, 20, &[thin]);
        for x in 10..30 {
            assert!((column_sum(&cov, x) - 0.5).abs() < 0.01, "column {x}");
        }
    }

    #[test]
    fn order_does_not_matter() {
        let a = vec![pt(3.0, 4.0, 2.5), pt(30.0, 25.0, 1.0), pt(12.0, 33.0, 0.4)];
        let b = vec![pt(1.0, 30.0, 3.0), pt(37.0, 2.0, 0.7)];
        let ab = drawn(40, 40, &[a.clone(), b.clone()]);
        let ba = drawn(40, 40, &[b, a]);
        assert_eq!(ab, ba);
    }

    #[test]
    fn stroke_outside_the_frame_draws_nothing_and_costs_nothing() {
        let far = vec![pt(-5000.0, -5000.0, 3.0), pt(-4000.0, -4500.0, 3.0)];
        let huge = vec![pt(1e30, 1e30, 2.0), pt(2e30, -1e30, 2.0)];
        let below = vec![pt(0.0, 50.0, 4.0), pt(40.0, 60.0, 4.0)];
        let strokes = [far, huge, below];
        assert!(segments(&strokes, 40, 40).is_empty());
        let cov = drawn(40, 40, &strokes);
        assert!(cov.data.iter().all(|&c| c == 0.0));
    }

    #[test]
    fn bad_numbers_are_skipped() {
        let stroke = vec![
            pt(2.0, 10.5, 2.0),
            pt(f32::NAN, 10.5, 2.0),
            pt(20.0, 10.5, f32::INFINITY),
            pt(25.0, 10.5, -1.0),
            pt(30.0, f32::INFINITY, 2.0),
            pt(30.0, 10.5, 2.0),
            pt(38.0, 10.5, 2.0),
        ];
        let cov = drawn(40, 20, &[stroke, vec![pt(f32::NAN, f32::NAN, f32::NAN)]]);
        assert!(cov.data.iter().all(|c| c.is_finite()));
        assert_eq!(cov.at(34, 10), 1.0, "the valid part is drawn");
        assert_eq!(cov.at(15, 10), 0.0, "nothing joins across the bad points");
    }

    #[test]
    fn zero_width_draws_nothing() {
        let cov = drawn(
            20,
            20,
            &[
                vec![pt(10.0, 10.0, 0.0)],
                vec![pt(2.0, 2.0, 0.0), pt(18.0, 9.0, 0.0)],
            ],
        );
        assert!(cov.data.iter().all(|&c| c == 0.0));
    }

    #[test]
    fn round_cap_point_is_a_disc() {
        let cov = drawn(20, 20, &[vec![pt(10.3, 9.8, 4.0)]]);
        let area: f32 = cov.data.iter().sum();
        let want = std::f32::consts::PI * 4.0;
        assert!((area - want).abs() < 0.05 * want, "{area} vs {want}");
    }

    #[test]
    fn huge_width_fills_only_the_frame() {
        let cov = drawn(30, 20, &[vec![pt(15.0, 10.0, 1e9)]]);
        assert!(cov.data.iter().all(|&c| c == 1.0));
    }

    #[test]
    fn one_sided_brush_inks_one_side() {
        let mut cov = Coverage::new(40, 20);
        let lower = |_: f32, v: f32| if v > 0.0 { 0.0 } else { 1.0 };
        draw(
            &mut cov,
            &[vec![pt(2.0, 10.0, 6.0), pt(38.0, 10.0, 6.0)]],
            &lower,
        );
        for x in 8..32 {
            assert_eq!(cov.at(x, 8), 0.0, "above ({x}, 8): v > 0 is the left, up");
            assert_eq!(cov.at(x, 11), 1.0, "below ({x}, 11)");
        }
    }

    #[test]
    fn brush_sees_arc_length_from_the_stroke_start() {
        let mut cov = Coverage::new(60, 20);
        let first_half = |s: f32, _: f32| if s < 25.0 { 1.0 } else { 0.0 };
        let stroke = vec![pt(5.0, 10.5, 3.0), pt(20.0, 10.5, 3.0), pt(55.0, 10.5, 3.0)];
        draw(&mut cov, &[stroke], &first_half);
        assert_eq!(cov.at(25, 10), 1.0);
        assert_eq!(cov.at(35, 10), 0.0);
    }

    /// A deterministic scatter of short wobbly strokes over a frame.
    fn scatter(n: usize, w: f32, h: f32) -> Vec<Stroke> {
        let mut state = 0x2545_f491_u32;
        let mut rnd = move || {
            state ^= state << 13;
            state ^= state >> 17;
            state ^= state << 5;
            state as f32 / u32::MAX as f32
        };
        (0..n)
            .map(|_| {
                let mut p = Vec2::new(rnd() * w, rnd() * h);
                let mut a = rnd() * std::f32::consts::TAU;
                (0..11)
                    .map(|_| {
                        let q = pt(p.x, p.y, 1.0 + rnd());
                        a += rnd() - 0.5;
                        p += Vec2::from_angle(a) * (4.0 + 8.0 * rnd());
                        q
                    })
                    .collect()
            })
            .collect()
    }

    #[test]
    fn same_bytes_at_one_and_two_threads() {
        let strokes = scatter(300, 200.0, 150.0);
        let wavy = |s: f32, v: f32| 0.5 + 0.5 * (s * 0.3 + v).sin();
        let run = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("a thread pool");
            pool.install(|| {
                let mut cov = Coverage::new(200, 150);
                draw(&mut cov, &strokes, &wavy);
                cov.data.iter().map(|c| c.to_bits()).collect::<Vec<_>>()
            })
        };
        assert_eq!(run(1), run(2));
    }

    /// The 1080p budget: `cargo test --release --lib lines::raster -- --ignored --nocapture`.
    #[test]
    #[ignore]
    fn frame_1080p_timing() {
        let strokes = scatter(20_000, 1920.0, 1080.0);
        let mut cov = Coverage::new(1920, 1080);
        draw(&mut cov, &strokes, &plain);
        let runs = 10;
        let cpu0 = cpu_seconds();
        let start = std::time::Instant::now();
        for _ in 0..runs {
            let mut cov = Coverage::new(1920, 1080);
            draw(&mut cov, &strokes, &plain);
        }
        let per = start.elapsed().as_secs_f64() / runs as f64;
        let cpu = (cpu_seconds() - cpu0) / runs as f64;
        let segs: usize = strokes.iter().map(|s| s.len() - 1).sum();
        println!(
            "{} strokes, {segs} segments at 1920x1080 on {} threads: {:.1} ms per frame \
             (wall), {:.1} ms of CPU",
            strokes.len(),
            rayon::current_num_threads(),
            per * 1e3,
            cpu * 1e3
        );
    }

    /// CPU time of the whole process: on a shared machine, wall time says more about the
    /// neighbours than about the drawing.
    fn cpu_seconds() -> f64 {
        let mut t = libc::timespec {
            tv_sec: 0,
            tv_nsec: 0,
        };
        // SAFETY: `t` is a valid timespec for the call to fill.
        unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut t) };
        t.tv_sec as f64 + t.tv_nsec as f64 * 1e-9
    }
}
