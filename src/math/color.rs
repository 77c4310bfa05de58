//! Colour math every layer shares: the sRGB transfer functions (IEC 61966-2-1, exactly as
//! NODES.md §1), Maya's luminance weighting `lumMaya` (NODES.md §0) and the hexcone HSV
//! conversions (the HSV nodes and `gen sunset`). The one implementation of each: texture
//! decoding, `#rrggbb` literals, the PNG encoder, the colour nodes, ramps and the renderer's
//! light sums all call these.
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

/// `(hue in degrees [0, 360), saturation, value)` of a colour (hexcone model).
pub fn rgb_to_hsv(c: Vec3) -> Vec3 {
    let v = c.max_element();
    let d = v - c.min_element();
    let s = if v > 0.0 { d / v } else { 0.0 };
    let h = if d == 0.0 || !d.is_finite() {
        0.0
    } else if c.x == v {
        60.0 * ((c.y - c.z) / d).rem_euclid(6.0)
    } else if c.y == v {
        60.0 * ((c.z - c.x) / d + 2.0)
    } else {
        60.0 * ((c.x - c.y) / d + 4.0)
    };
    // rem_euclid may round up to exactly 360 for tiny negative arguments.
    Vec3::new(if h >= 360.0 { 0.0 } else { h }, s, v)
}

/// The colour of `(hue in degrees, saturation, value)`; the hue wraps.
pub fn hsv_to_rgb(hsv: Vec3) -> Vec3 {
    let (h, s, v) = (hsv.x, hsv.y, hsv.z);
    let c = v * s;
    let hp = if h.is_finite() {
        h.rem_euclid(360.0) / 60.0
    } else {
        0.0
    };
    let x = c * (1.0 - ((hp.rem_euclid(2.0)) - 1.0).abs());
    let m = v - c;
    let rgb = match hp as u32 {
        0 => Vec3::new(c, x, 0.0),
        1 => Vec3::new(x, c, 0.0),
        2 => Vec3::new(0.0, c, x),
        3 => Vec3::new(0.0, x, c),
        4 => Vec3::new(x, 0.0, c),
        _ => Vec3::new(c, 0.0, x),
    };
    rgb + Vec3::splat(m)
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
