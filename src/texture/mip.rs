//! The mip-mapped linear RGBA image and the construction of its mip chain.

use glam::Vec4;

use super::TextureError;

/// One mip level: its size and where its texels start in [`Texture::texels`].
#[derive(Debug, Clone, Copy)]
pub(super) struct Level {
    pub(super) width: u32,
    pub(super) height: u32,
    /// `width` and `height` as `f32`, cached because every lookup scales by them.
    pub(super) size: glam::Vec2,
    pub(super) offset: usize,
}

/// A scene-linear f32 RGBA image (straight alpha) with a full mip chain down to 1x1.
///
/// Row 0 is the top of the image (as in PNG); [`Texture::sample`] maps Maya-convention UVs onto
/// it. All levels live in one buffer so a lookup touches no extra allocations.
#[derive(Debug, Clone)]
pub struct Texture {
    pub(super) levels: Vec<Level>,
    pub(super) texels: Vec<Vec4>,
}

impl Texture {
    /// Builds a texture from linear RGBA texels in row-major order, row 0 at the top.
    ///
    /// Fails when a side is 0 or `texels.len() != width * height`.
    pub fn from_rgba_f32(
        width: u32,
        height: u32,
        texels: Vec<[f32; 4]>,
    ) -> Result<Texture, TextureError> {
        let expected = (width as u64) * (height as u64);
        if width == 0 || height == 0 || texels.len() as u64 != expected {
            return Err(TextureError::BadSize {
                width,
                height,
                texels: texels.len(),
            });
        }
        let base: Vec<Vec4> = texels.into_iter().map(Vec4::from_array).collect();
        Ok(Self::with_mips(width, height, base))
    }

    /// Appends the mip chain to an already validated level 0.
    pub(super) fn with_mips(width: u32, height: u32, base: Vec<Vec4>) -> Texture {
        let mut levels = vec![level(width, height, 0)];
        let (mut w, mut h) = (width, height);
        let mut total = base.len();
        while w > 1 || h > 1 {
            (w, h) = ((w / 2).max(1), (h / 2).max(1));
            levels.push(level(w, h, total));
            total += (w as usize) * (h as usize);
        }
        let mut texels = base;
        texels.reserve_exact(total - texels.len());
        for pair in levels.windows(2) {
            let (src, dst) = (pair[0], pair[1]);
            let next = downsample(
                &texels[src.offset..dst.offset],
                (src.width as usize, src.height as usize),
                (dst.width as usize, dst.height as usize),
            );
            texels.extend_from_slice(&next);
        }
        Texture { levels, texels }
    }

    /// Width of level 0 in texels.
    pub fn width(&self) -> u32 {
        self.levels[0].width
    }

    /// Height of level 0 in texels.
    pub fn height(&self) -> u32 {
        self.levels[0].height
    }

    /// Number of mip levels, level 0 included (1 for a 1x1 texture).
    pub fn mip_count(&self) -> usize {
        self.levels.len()
    }

    /// Size `(width, height)` of mip level `level`, or `None` past the last level.
    pub fn mip_size(&self, level: usize) -> Option<(u32, u32)> {
        self.levels.get(level).map(|l| (l.width, l.height))
    }

    /// The texel at column `x`, row `y` (row 0 at the top) of mip level `level`, unfiltered.
    pub fn texel(&self, level: usize, x: u32, y: u32) -> Option<Vec4> {
        let l = self.levels.get(level)?;
        (x < l.width && y < l.height).then(|| self.at(l, x as usize, y as usize))
    }

    /// Texel access for in-range indices (callers have wrapped them already).
    #[inline(always)]
    pub(super) fn at(&self, l: &Level, x: usize, y: usize) -> Vec4 {
        self.texels[l.offset + y * l.width as usize + x]
    }
}

fn level(width: u32, height: u32, offset: usize) -> Level {
    Level {
        width,
        height,
        size: glam::Vec2::new(width as f32, height as f32),
        offset,
    }
}

/// Halves an image (each side `n` to `max(1, n / 2)`) by area-weighted box filtering of linear values.
///
/// Even sides give exactly the 2x2 box average. Odd sides use a box slightly wider than two
/// texels with fractional edge weights, so every source texel contributes its full area and the
/// image mean is preserved (a plain 2x2 box would drop the last row or column).
fn downsample(src: &[Vec4], (w, h): (usize, usize), (nw, nh): (usize, usize)) -> Vec<Vec4> {
    let wx = box_weights(w, nw);
    let wy = box_weights(h, nh);
    let mut rows = vec![Vec4::ZERO; nw * h];
    for y in 0..h {
        let src_row = &src[y * w..(y + 1) * w];
        for (x, taps) in wx.iter().enumerate() {
            rows[y * nw + x] = taps.iter().map(|&(i, k)| src_row[i] * k).sum();
        }
    }
    let mut out = vec![Vec4::ZERO; nw * nh];
    for (y, taps) in wy.iter().enumerate() {
        for x in 0..nw {
            out[y * nw + x] = taps.iter().map(|&(j, k)| rows[j * nw + x] * k).sum();
        }
    }
    out
}

/// For each of `m` destination cells, the source cells of `[0, n)` it covers and their weights
/// (overlap length / box width, summing to 1).
fn box_weights(n: usize, m: usize) -> Vec<Vec<(usize, f32)>> {
    if n == 2 * m {
        return (0..m)
            .map(|i| vec![(2 * i, 0.5), (2 * i + 1, 0.5)])
            .collect();
    }
    let scale = n as f64 / m as f64;
    (0..m)
        .map(|i| {
            let (a, b) = (i as f64 * scale, (i + 1) as f64 * scale);
            let first = a.floor() as usize;
            let last = (b.ceil() as usize).min(n);
            (first..last)
                .map(|j| {
                    let overlap = (b.min(j as f64 + 1.0) - a.max(j as f64)).max(0.0);
                    (j, (overlap / scale) as f32)
                })
                .collect()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grey(v: f32) -> [f32; 4] {
        [v, v, v, 1.0]
    }

    #[test]
    fn rejects_bad_sizes() {
        assert!(matches!(
            Texture::from_rgba_f32(0, 1, vec![]),
            Err(TextureError::BadSize { .. })
        ));
        assert!(matches!(
            Texture::from_rgba_f32(2, 2, vec![grey(0.0); 3]),
            Err(TextureError::BadSize { texels: 3, .. })
        ));
    }

    #[test]
    fn checker_4x4_level_2_is_the_mean() {
        let texels = (0..16)
            .map(|i| grey(((i % 4 + i / 4) % 2) as f32))
            .collect();
        let t = Texture::from_rgba_f32(4, 4, texels).unwrap();
        assert_eq!(t.mip_count(), 3);
        assert_eq!(t.mip_size(1), Some((2, 2)));
        assert_eq!(t.mip_size(2), Some((1, 1)));
        assert_eq!(t.mip_size(3), None);
        for y in 0..2 {
            for x in 0..2 {
                assert_eq!(t.texel(1, x, y).unwrap(), Vec4::new(0.5, 0.5, 0.5, 1.0));
            }
        }
        assert_eq!(t.texel(2, 0, 0).unwrap(), Vec4::new(0.5, 0.5, 0.5, 1.0));
    }

    #[test]
    fn two_by_two_box_of_distinct_values() {
        let t = Texture::from_rgba_f32(
            2,
            2,
            vec![
                [1.0, 0.0, 0.0, 0.0],
                [0.0, 1.0, 0.0, 1.0],
                [0.0, 0.0, 1.0, 1.0],
                [1.0; 4],
            ],
        )
        .unwrap();
        assert_eq!(t.texel(1, 0, 0).unwrap(), Vec4::new(0.5, 0.5, 0.5, 0.75));
    }

    #[test]
    fn odd_width_uses_fractional_box_and_keeps_the_mean() {
        // 5 -> 2 -> 1: boxes [0, 2.5) and [2.5, 5).
        let t = Texture::from_rgba_f32(5, 1, (0..5).map(|i| grey(i as f32)).collect()).unwrap();
        assert_eq!(t.mip_count(), 3);
        assert_eq!(t.mip_size(1), Some((2, 1)));
        assert!((t.texel(1, 0, 0).unwrap().x - 0.8).abs() < 1e-5);
        assert!((t.texel(1, 1, 0).unwrap().x - 3.2).abs() < 1e-5);
        assert!((t.texel(2, 0, 0).unwrap().x - 2.0).abs() < 1e-5);
    }

    #[test]
    fn odd_non_square_chain_reaches_1x1_at_the_mean() {
        let (w, h) = (7u32, 3u32);
        let texels: Vec<[f32; 4]> = (0..w * h)
            .map(|i| [i as f32, (i * i) as f32 * 0.1, 1.0, (i % 2) as f32])
            .collect();
        let mean = texels.iter().map(|&t| Vec4::from_array(t)).sum::<Vec4>() / (w * h) as f32;
        let t = Texture::from_rgba_f32(w, h, texels).unwrap();
        let sizes: Vec<_> = (0..t.mip_count()).map(|l| t.mip_size(l).unwrap()).collect();
        assert_eq!(sizes, vec![(7, 3), (3, 1), (1, 1)]);
        let last = t.texel(2, 0, 0).unwrap();
        assert!((last - mean).abs().max_element() < 1e-4, "{last} vs {mean}");
        // Level 1 keeps the mean too.
        let l1 = (0..3).map(|x| t.texel(1, x, 0).unwrap()).sum::<Vec4>() / 3.0;
        assert!((l1 - mean).abs().max_element() < 1e-4);
    }

    #[test]
    fn one_pixel_texture_has_one_level() {
        let t = Texture::from_rgba_f32(1, 1, vec![grey(0.25)]).unwrap();
        assert_eq!(t.mip_count(), 1);
        assert_eq!((t.width(), t.height()), (1, 1));
        assert_eq!(t.texel(0, 1, 0), None);
    }
}
