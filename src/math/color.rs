//! Colour math every layer shares: the sRGB transfer functions (IEC 61966-2-1, exactly as
//! NODES.md §1) and Maya's luminance weighting `lumMaya` (NODES.md §0). The one
//! implementation of each: texture decoding, `#rrggbb` literals, the PNG encoder, the
//! `srgbToLinear` / `linearToSrgb` nodes, ramps and the renderer's light sums all call these.
//!
//! The transfer functions apply to colour channels only; alpha is never encoded or decoded.

use glam::Vec3;

/// Maya's luminance weights `0.3 r + 0.59 g + 0.11 b` (NODES.md §0 `lumMaya`), the weighting
/// every luminance-driven parameter uses so ramp positions authored in Maya reproduce.
#[inline]
pub fn lum_maya(c: Vec3) -> f32 {
    0.3 * c.x + 0.59 * c.y + 0.11 * c.z
}

/// An sRGB-encoded byte (a `#rrggbb` digit pair, an 8-bit texel) decoded to scene-linear.
#[inline]
pub fn srgb_byte_to_linear(b: u8) -> f32 {
    srgb_to_linear(b as f32 / 255.0)
}

/// Decodes one sRGB-encoded channel value to scene-linear (the sRGB EOTF).
///
/// `x / 12.92` for `x <= 0.04045`, else `((x + 0.055) / 1.055)^2.4`.
#[inline]
pub fn srgb_to_linear(x: f32) -> f32 {
    if x <= 0.04045 {
        x / 12.92
    } else {
        ((x + 0.055) / 1.055).powf(2.4)
    }
}

/// Encodes one scene-linear channel value to sRGB (the inverse of [`srgb_to_linear`]).
///
/// `12.92 y` for `y <= 0.0031308`, else `1.055 y^(1/2.4) - 0.055`.
#[inline]
pub fn linear_to_srgb(y: f32) -> f32 {
    if y <= 0.0031308 {
        12.92 * y
    } else {
        1.055 * y.powf(1.0 / 2.4) - 0.055
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f32, b: f32) -> bool {
        (a - b).abs() <= 1e-5
    }

    #[test]
    fn lum_maya_weights() {
        assert_eq!(lum_maya(Vec3::new(1.0, 0.0, 0.0)), 0.3);
        assert!(close(lum_maya(Vec3::new(1.0, 0.5, 0.25)), 0.6225));
        assert!(close(lum_maya(Vec3::ONE), 1.0));
    }

    #[test]
    fn bytes_decode_like_channels() {
        assert_eq!(srgb_byte_to_linear(0), 0.0);
        assert_eq!(srgb_byte_to_linear(255), 1.0);
        assert_eq!(srgb_byte_to_linear(128), srgb_to_linear(128.0 / 255.0));
        assert!(close(srgb_byte_to_linear(10), 10.0 / 255.0 / 12.92));
    }

    #[test]
    fn decode_vectors_from_nodes_md() {
        assert_eq!(srgb_to_linear(0.0), 0.0);
        assert!(close(srgb_to_linear(0.02), 0.001548));
        assert!(close(srgb_to_linear(0.04045), 0.003131));
        assert!(close(srgb_to_linear(0.5), 0.214041));
        assert!(close(srgb_to_linear(1.0), 1.0));
    }

    #[test]
    fn encode_vectors_from_nodes_md() {
        assert!(close(linear_to_srgb(0.5), 0.735357));
        assert!(close(linear_to_srgb(0.214041), 0.5));
        assert_eq!(linear_to_srgb(0.0), 0.0);
        assert!(close(linear_to_srgb(1.0), 1.0));
    }

    #[test]
    fn round_trip_over_the_unit_range() {
        for i in 0..=255 {
            let x = i as f32 / 255.0;
            assert!(close(linear_to_srgb(srgb_to_linear(x)), x), "x = {x}");
        }
    }
}
