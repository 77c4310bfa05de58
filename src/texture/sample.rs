//! Filtered texture lookup: address modes, nearest/bilinear/trilinear and anisotropic taps.

use glam::{Vec2, Vec4};

use super::mip::Level;
use super::Texture;

/// Address mode of one texture axis (NODES.md §10, MaterialX `uaddressmode`/`vaddressmode`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Wrap {
    /// Tile: the coordinate is taken modulo 1 (Maya file nodes always tile).
    #[default]
    Periodic,
    /// Clamp the coordinate to `[0, 1]`: the edge texels extend outwards.
    Clamp,
    /// Reflect at every integer: `-0.01 -> 0.01`, `1.01 -> 0.99`.
    Mirror,
    /// Outside `[0, 1]` the lookup yields `None` so the caller uses its default colour; inside,
    /// filter taps that reach past the edge use the edge texels.
    Constant,
}

impl Wrap {
    /// The glTF sampler `wrapS`/`wrapT` code: 10497 REPEAT, 33071 CLAMP_TO_EDGE,
    /// 33648 MIRRORED_REPEAT; `None` for any other value.
    pub fn from_gltf(code: u32) -> Option<Wrap> {
        match code {
            10497 => Some(Wrap::Periodic),
            33071 => Some(Wrap::Clamp),
            33648 => Some(Wrap::Mirror),
            _ => None,
        }
    }

    /// Folds a coordinate into `[0, 1]`; periodic and mirror are exact symmetries of the tiled
    /// image, so filtering the folded coordinate equals filtering the original one.
    #[inline(always)]
    fn fold(self, x: f32) -> f32 {
        match self {
            Wrap::Periodic => x - floor(x),
            Wrap::Mirror => {
                let m = x - 2.0 * floor(x * 0.5);
                if m > 1.0 {
                    2.0 - m
                } else {
                    m
                }
            }
            Wrap::Clamp | Wrap::Constant => x.clamp(0.0, 1.0),
        }
    }

    /// Maps a texel index of a folded coordinate (always in `[-1, n]`) into `[0, n)`.
    #[inline(always)]
    fn index(self, i: i32, n: i32) -> usize {
        let i = match self {
            Wrap::Periodic if i < 0 => i + n,
            Wrap::Periodic if i >= n => i - n,
            // Mirror reflects about the texel edge, so index -1 reads 0 and n reads n - 1,
            // exactly like clamping.
            _ => i.clamp(0, n - 1),
        };
        i as usize
    }
}

/// Reconstruction filter of a lookup.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Filter {
    /// The texel containing the point, level 0.
    Nearest,
    /// Bilinear interpolation of the four nearest texel centres, level 0.
    #[default]
    Bilinear,
    /// Mip-mapped: bilinear on two levels chosen by the footprint and blended, with up to
    /// [`MAX_ANISOTROPY`] taps along the major axis of an anisotropic footprint.
    Trilinear,
}

/// `x.floor()` for finite `x`, without the libm call that baseline x86-64 (no SSE4.1) makes.
#[inline(always)]
pub(super) fn floor(x: f32) -> f32 {
    let t = x as i32 as f32;
    // Truncation rounds negative non-integers up: take 1 off there. Written as a subtraction of
    // the comparison (not a branch), as texture coordinates' signs do not follow a pattern the
    // branch predictor could learn; `t - 0.0` is `t` (never -0.0, it came from an integer).
    let down = t - (t > x) as i32 as f32;
    // Every f32 of magnitude >= 2^23 is an integer already.
    if x.abs() >= 8_388_608.0 {
        x
    } else {
        down
    }
}

/// A texel of one to four channels: the filters read [`Texture`]'s RGBA texels and the
/// narrower planes stochastic tiling keeps (a grey tone's lookups read one channel of four).
pub(super) trait Texel:
    Copy
    + std::ops::Add<Output = Self>
    + std::ops::Sub<Output = Self>
    + std::ops::Mul<f32, Output = Self>
    + std::ops::Div<f32, Output = Self>
{
    /// `a (1 - s) + b s`, glam's `lerp`, so every width gives the same bits per channel.
    #[inline(always)]
    fn lerp(self, b: Self, s: f32) -> Self {
        self * (1.0 - s) + b * s
    }
}

impl Texel for f32 {}
impl Texel for Vec2 {}
impl Texel for Vec4 {}

/// The texel of level `l` containing image-space point `p`.
#[inline(always)]
pub(super) fn nearest_in<T: Texel>(texels: &[T], l: &Level, p: Vec2, wrap: [Wrap; 2]) -> T {
    let x = floor(wrap[0].fold(p.x) * l.size.x) as i32;
    let y = floor(wrap[1].fold(p.y) * l.size.y) as i32;
    let (w, h) = (l.width as i32, l.height as i32);
    texels[l.offset + wrap[1].index(y, h) * l.width as usize + wrap[0].index(x, w)]
}

/// Bilinear interpolation of the four texel centres of level `l` around image-space `p`.
#[inline(always)]
pub(super) fn bilinear_in<T: Texel>(texels: &[T], l: &Level, p: Vec2, wrap: [Wrap; 2]) -> T {
    let s = Vec2::new(wrap[0].fold(p.x), wrap[1].fold(p.y)) * l.size - 0.5;
    let s0 = Vec2::new(floor(s.x), floor(s.y));
    let f = s - s0;
    let (x0, y0) = (s0.x as i32, s0.y as i32);
    let (w, h) = (l.width as i32, l.height as i32);
    let (xa, xb) = (wrap[0].index(x0, w), wrap[0].index(x0 + 1, w));
    let (ya, yb) = (wrap[1].index(y0, h), wrap[1].index(y0 + 1, h));
    let at = |x: usize, y: usize| texels[l.offset + y * l.width as usize + x];
    let top = at(xa, ya).lerp(at(xb, ya), f.x);
    let bottom = at(xa, yb).lerp(at(xb, yb), f.x);
    top.lerp(bottom, f.y)
}

/// Most trilinear taps one anisotropic lookup takes; beyond this ratio the level is raised.
pub const MAX_ANISOTROPY: f32 = 8.0;

/// Footprints within this relative excess of isotropic take a single tap.
const ANISOTROPY_SLACK: f32 = 1e-3;

impl Texture {
    /// Samples the texture at a Maya-convention `uv` (origin bottom-left, texel centres at
    /// half-integers: `x = u W - 0.5`, `y = (1 - v) H - 0.5`).
    ///
    /// `footprint` is the uv extent `(du, dv)` of one pixel; zero means unknown and samples
    /// level 0. Only [`Filter::Trilinear`] uses it. `wrap` holds the u and v address modes.
    /// Returns `None` for a non-finite `uv` or when a [`Wrap::Constant`] axis is outside
    /// `[0, 1]`; the caller then uses its default colour.
    #[inline]
    pub fn sample(
        &self,
        uv: Vec2,
        footprint: Vec2,
        filter: Filter,
        wrap: [Wrap; 2],
    ) -> Option<Vec4> {
        if !uv.is_finite() {
            return None;
        }
        for (x, w) in [(uv.x, wrap[0]), (uv.y, wrap[1])] {
            if w == Wrap::Constant && !(0.0..=1.0).contains(&x) {
                return None;
            }
        }
        // Image space: x right, y down from the top row, both in [0, 1] over the image.
        let p = Vec2::new(uv.x, 1.0 - uv.y);
        Some(match filter {
            Filter::Nearest => self.nearest(&self.levels[0], p, wrap),
            Filter::Bilinear => self.bilinear(&self.levels[0], p, wrap),
            Filter::Trilinear => self.trilinear(p, footprint.abs(), wrap),
        })
    }

    #[inline(always)]
    pub(super) fn nearest(&self, l: &Level, p: Vec2, wrap: [Wrap; 2]) -> Vec4 {
        nearest_in(&self.texels, l, p, wrap)
    }

    #[inline(always)]
    pub(super) fn bilinear(&self, l: &Level, p: Vec2, wrap: [Wrap; 2]) -> Vec4 {
        bilinear_in(&self.texels, l, p, wrap)
    }

    /// Bilinear at a fractional level of detail, blending the two nearest levels.
    #[inline(always)]
    fn at_lod(&self, p: Vec2, lod: f32, wrap: [Wrap; 2]) -> Vec4 {
        let last = self.levels.len() - 1;
        let base = floor(lod);
        let i = base as usize;
        if i >= last {
            return self.bilinear(&self.levels[last], p, wrap);
        }
        let t = lod - base;
        let fine = self.bilinear(&self.levels[i], p, wrap);
        if t == 0.0 {
            return fine;
        }
        fine.lerp(self.bilinear(&self.levels[i + 1], p, wrap), t)
    }

    fn trilinear(&self, p: Vec2, footprint: Vec2, wrap: [Wrap; 2]) -> Vec4 {
        let plan = self.plan(footprint);
        if plan.taps == 1 {
            return self.at_lod(p, plan.lod, wrap);
        }
        let mut q = p - 0.5 * plan.extent + 0.5 * plan.step;
        let mut sum = Vec4::ZERO;
        for _ in 0..plan.taps {
            sum += self.at_lod(q, plan.lod, wrap);
            q += plan.step;
        }
        sum / plan.taps as f32
    }

    /// How a trilinear lookup with `footprint` (uv extent, non-negative) filters: the level of
    /// detail and the taps along the major axis of an anisotropic footprint.
    #[inline(always)]
    pub(super) fn plan(&self, footprint: Vec2) -> Plan {
        // Footprint in level-0 texels; NaN counts as unknown (max/min drop NaN).
        let texels = footprint * self.levels[0].size;
        let (du, dv) = (texels.x.max(0.0), texels.y.max(0.0));
        let (major, minor, along_u) = if du >= dv {
            (du, dv, true)
        } else {
            (dv, du, false)
        };
        if major.is_nan() || major <= 0.0 {
            return Plan::single(0.0);
        }
        // Filter at the minor axis' level unless that needs more than MAX_ANISOTROPY taps.
        let width = minor.max(major / MAX_ANISOTROPY);
        let last = (self.levels.len() - 1) as f32;
        if width == f32::INFINITY {
            return Plan::single(last);
        }
        let lod = width.log2().clamp(0.0, last);
        let taps = (major / width - ANISOTROPY_SLACK)
            .ceil()
            .clamp(1.0, MAX_ANISOTROPY);
        if taps <= 1.0 {
            return Plan::single(lod);
        }
        // Taps at the centres of `taps` equal slices of the major axis, in image space.
        let extent = if along_u {
            Vec2::new(footprint.x, 0.0)
        } else {
            Vec2::new(0.0, footprint.y)
        };
        let step = extent / taps;
        Plan {
            lod,
            taps: taps as u32,
            extent,
            step,
        }
    }
}

/// The filtering of one trilinear lookup: `taps` bilinear reads at level of detail `lod` at the
/// centres of `taps` equal slices of `extent` (image space, centred on the point), `step` apart.
#[derive(Debug, Clone, Copy)]
pub(super) struct Plan {
    pub(super) lod: f32,
    pub(super) taps: u32,
    pub(super) extent: Vec2,
    pub(super) step: Vec2,
}

impl Plan {
    /// One tap at the point itself.
    pub(super) fn single(lod: f32) -> Plan {
        Plan {
            lod,
            taps: 1,
            extent: Vec2::ZERO,
            step: Vec2::ZERO,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const A: [f32; 4] = [1.0, 0.0, 0.0, 1.0];
    const B: [f32; 4] = [0.0, 1.0, 0.0, 1.0];
    const C: [f32; 4] = [0.0, 0.0, 1.0, 1.0];
    const D: [f32; 4] = [1.0, 1.0, 1.0, 1.0];

    /// NODES.md §10: rows top -> bottom `[A, B]`, `[C, D]`.
    fn abcd() -> Texture {
        Texture::from_rgba_f32(2, 2, vec![A, B, C, D]).unwrap()
    }

    fn at(t: &Texture, u: f32, v: f32, filter: Filter, wrap: Wrap) -> Option<[f32; 4]> {
        t.sample(Vec2::new(u, v), Vec2::ZERO, filter, [wrap; 2])
            .map(|c| c.to_array())
    }

    fn assert_close(got: Vec4, want: Vec4, tol: f32) {
        assert!(
            (got - want).abs().max_element() <= tol,
            "got {got}, want {want}"
        );
    }

    #[test]
    fn nearest_vectors() {
        let t = abcd();
        assert_eq!(at(&t, 0.25, 0.75, Filter::Nearest, Wrap::Periodic), Some(A));
        assert_eq!(at(&t, 0.75, 0.25, Filter::Nearest, Wrap::Periodic), Some(D));
        assert_eq!(at(&t, 0.75, 0.75, Filter::Nearest, Wrap::Periodic), Some(B));
        assert_eq!(at(&t, 0.25, 0.25, Filter::Nearest, Wrap::Periodic), Some(C));
    }

    #[test]
    fn bilinear_centre_is_the_average() {
        let got = abcd()
            .sample(
                Vec2::splat(0.5),
                Vec2::ZERO,
                Filter::Bilinear,
                [Wrap::Periodic; 2],
            )
            .unwrap();
        assert_close(got, Vec4::new(0.5, 0.5, 0.5, 1.0), 1e-5);
    }

    #[test]
    fn bilinear_at_texel_centres_is_exact() {
        let t = abcd();
        for wrap in [Wrap::Periodic, Wrap::Clamp, Wrap::Mirror, Wrap::Constant] {
            assert_eq!(at(&t, 0.25, 0.75, Filter::Bilinear, wrap), Some(A));
            assert_eq!(at(&t, 0.75, 0.25, Filter::Bilinear, wrap), Some(D));
        }
    }

    #[test]
    fn periodic_vector() {
        let t = abcd();
        assert_eq!(at(&t, 1.25, 0.75, Filter::Nearest, Wrap::Periodic), Some(A));
        assert_eq!(
            at(&t, -0.75, 1.75, Filter::Nearest, Wrap::Periodic),
            Some(A)
        );
        // Bilinear across the seam blends the opposite edge: u = 0 is halfway between B and A.
        let seam = at(&t, 0.0, 0.75, Filter::Bilinear, Wrap::Periodic).unwrap();
        assert_close(Vec4::from_array(seam), Vec4::new(0.5, 0.5, 0.0, 1.0), 1e-5);
    }

    #[test]
    fn mirror_vector() {
        let t = abcd();
        assert_eq!(at(&t, 1.25, 0.75, Filter::Nearest, Wrap::Mirror), Some(B));
        assert_eq!(at(&t, -0.25, 0.75, Filter::Nearest, Wrap::Mirror), Some(A));
        assert_eq!(at(&t, 2.25, 0.75, Filter::Nearest, Wrap::Mirror), Some(A));
        // At the mirror edge the taps reflect onto the same texel: no blending with A.
        assert_eq!(at(&t, 1.0, 0.75, Filter::Bilinear, Wrap::Mirror), Some(B));
    }

    #[test]
    fn clamp_extends_edge_texels() {
        let t = abcd();
        assert_eq!(at(&t, 1.7, 0.75, Filter::Nearest, Wrap::Clamp), Some(B));
        assert_eq!(at(&t, -3.0, -3.0, Filter::Bilinear, Wrap::Clamp), Some(C));
    }

    #[test]
    fn constant_outside_unit_square_is_none() {
        let t = abcd();
        assert_eq!(at(&t, 1.2, 0.75, Filter::Nearest, Wrap::Constant), None);
        assert_eq!(at(&t, 0.5, -0.01, Filter::Bilinear, Wrap::Constant), None);
        assert_eq!(at(&t, 1.0, 0.75, Filter::Nearest, Wrap::Constant), Some(B));
        // Only the constant axis decides: u periodic, v constant.
        let mixed = t.sample(
            Vec2::new(1.25, 0.75),
            Vec2::ZERO,
            Filter::Nearest,
            [Wrap::Periodic, Wrap::Constant],
        );
        assert_eq!(mixed.map(|c| c.to_array()), Some(A));
    }

    #[test]
    fn non_finite_uv_is_none() {
        let t = abcd();
        for filter in [Filter::Nearest, Filter::Bilinear, Filter::Trilinear] {
            assert_eq!(at(&t, f32::NAN, 0.5, filter, Wrap::Periodic), None);
            assert_eq!(at(&t, 0.5, f32::INFINITY, filter, Wrap::Clamp), None);
        }
    }

    #[test]
    fn fast_floor_matches_std() {
        for x in [
            -2.5f32,
            -1.0,
            -0.25,
            -0.0,
            0.0,
            0.999_999_9,
            1.0,
            3.7,
            -1e-30,
            8_388_607.5,
            -8_388_609.0,
            1e30,
            -1e30,
        ] {
            assert_eq!(floor(x), x.floor(), "x = {x}");
        }
    }

    #[test]
    fn gltf_wrap_codes() {
        assert_eq!(Wrap::from_gltf(10497), Some(Wrap::Periodic));
        assert_eq!(Wrap::from_gltf(33071), Some(Wrap::Clamp));
        assert_eq!(Wrap::from_gltf(33648), Some(Wrap::Mirror));
        assert_eq!(Wrap::from_gltf(0), None);
    }

    /// Vertical stripes, `period` texels wide (half black, half white), on a square image.
    fn stripes(size: u32, period: u32) -> Texture {
        let texels = (0..size * size)
            .map(|i| {
                let v = if (i % size) % period < period / 2 {
                    0.0
                } else {
                    1.0
                };
                [v, v, v, 1.0]
            })
            .collect();
        Texture::from_rgba_f32(size, size, texels).unwrap()
    }

    #[test]
    fn trilinear_footprint_selects_the_level() {
        let t = stripes(64, 2);
        // Zero, NaN or sub-texel footprints read level 0 bilinearly.
        let uv = Vec2::new(0.5 / 64.0, 0.5);
        for fp in [Vec2::ZERO, Vec2::NAN, Vec2::splat(0.5 / 64.0)] {
            let got = t
                .sample(uv, fp, Filter::Trilinear, [Wrap::Periodic; 2])
                .unwrap();
            assert_eq!(got, Vec4::new(0.0, 0.0, 0.0, 1.0), "footprint {fp}");
        }
        // Two texels wide: level 1, where the 2-texel stripes have averaged to grey.
        let got = t
            .sample(
                uv,
                Vec2::splat(2.0 / 64.0),
                Filter::Trilinear,
                [Wrap::Periodic; 2],
            )
            .unwrap();
        assert_close(got, Vec4::new(0.5, 0.5, 0.5, 1.0), 1e-5);
        // Halfway in log2 between level 0 (black at this texel) and level 1 (grey).
        let got = t
            .sample(
                uv,
                Vec2::splat(2f32.sqrt() / 64.0),
                Filter::Trilinear,
                [Wrap::Periodic; 2],
            )
            .unwrap();
        assert_close(got, Vec4::new(0.25, 0.25, 0.25, 1.0), 1e-5);
    }

    #[test]
    fn anisotropic_footprint_averages_the_receding_hatch() {
        // 4-texel period: level 0 and level 1 still resolve the stripes, so an isotropic lookup
        // at the minor axis' level would alias to 0 or 1.
        let t = stripes(64, 4);
        let wide = stripes(64, 16);
        let mean = Vec4::new(0.5, 0.5, 0.5, 1.0);
        for k in 0..16 {
            let uv = Vec2::new(k as f32 / 37.0, 0.3);
            // 8 texels along u, 1 along v: 8 taps at level 0 span two whole periods.
            let got = t
                .sample(
                    uv,
                    Vec2::new(8.0 / 64.0, 1.0 / 64.0),
                    Filter::Trilinear,
                    [Wrap::Periodic; 2],
                )
                .unwrap();
            assert_close(got, mean, 1e-5);
            // Farther away, with wider stripes: ratio 64 exceeds MAX_ANISOTROPY, so the taps
            // read level 2 (stripes 4 texels wide there) and still converge to the mean.
            let got = wide
                .sample(
                    uv,
                    Vec2::new(0.5, 0.5 / 64.0),
                    Filter::Trilinear,
                    [Wrap::Periodic; 2],
                )
                .unwrap();
            assert_close(got, mean, 1e-5);
        }
    }

    #[test]
    fn anisotropic_major_axis_follows_v() {
        // Horizontal stripes (rows alternate every 2): the major axis is v.
        let size = 64u32;
        let texels = (0..size * size)
            .map(|i| {
                let v = if (i / size) % 4 < 2 { 0.0 } else { 1.0 };
                [v, v, v, 1.0]
            })
            .collect();
        let t = Texture::from_rgba_f32(size, size, texels).unwrap();
        for k in 0..8 {
            let uv = Vec2::new(0.4, k as f32 / 29.0);
            let got = t
                .sample(
                    uv,
                    Vec2::new(1.0 / 64.0, 8.0 / 64.0),
                    Filter::Trilinear,
                    [Wrap::Clamp, Wrap::Periodic],
                )
                .unwrap();
            assert_close(got, Vec4::new(0.5, 0.5, 0.5, 1.0), 1e-5);
        }
    }

    #[test]
    fn huge_footprint_reads_the_coarsest_level() {
        let t = stripes(64, 4);
        let got = t
            .sample(
                Vec2::new(0.1, 0.2),
                Vec2::splat(1e9),
                Filter::Trilinear,
                [Wrap::Periodic; 2],
            )
            .unwrap();
        assert_close(got, Vec4::new(0.5, 0.5, 0.5, 1.0), 1e-5);
        let got = t
            .sample(
                Vec2::new(0.1, 0.2),
                Vec2::splat(f32::INFINITY),
                Filter::Trilinear,
                [Wrap::Periodic; 2],
            )
            .unwrap();
        assert_close(got, Vec4::new(0.5, 0.5, 0.5, 1.0), 1e-5);
    }
}
