//! `srgbToLinear(c)` and `linearToSrgb(c)`: the IEC 61966-2-1 transfer functions (NODES.md §1).
//! Reference texts: [`TO_LINEAR_DOC`], [`TO_SRGB_DOC`].

use super::{BuildArgs, BuildError, Default, NodeDef, Output, Port, PortType};
use crate::eval::{Frame, Kernel};
use crate::math;
use crate::types::Type;
use glam::Vec3;

/// The reference shown by `shadetree nodes srgbToLinear`.
pub const TO_LINEAR_DOC: &str = "\
Decodes sRGB-encoded channels to scene-linear (the sRGB EOTF, IEC 61966-2-1; MaterialX
`srgb_texture_to_lin_rec709`; NODES.md §1). Use it on colours that arrive encoded through a
data path (a vertex colour authored in sRGB); `#rrggbb` literals and 8-bit images are already
decoded.

Port: `c` (color, required). Output `out` (color). Per channel:

    lin(x) = x / 12.92                      if x <= 0.04045
           = ((x + 0.055) / 1.055)^2.4      otherwise

Not clamped: values above 1 follow the power curve, negative values the linear segment.
A NaN channel gives 0 (shadetree choice).
Test vectors: lin(0.02) = 0.001548, lin(0.04045) = 0.003131, lin(0.5) = 0.214041, lin(1) = 1.";

/// The reference shown by `shadetree nodes linearToSrgb`.
pub const TO_SRGB_DOC: &str = "\
Encodes scene-linear channels to sRGB (the inverse of `srgbToLinear`; NODES.md §1). Useful to
build effects in display space (posterising the displayed value); the film encodes the final
image itself, so do not apply it to `Ci`.

Port: `c` (color, required). Output `out` (color). Per channel:

    enc(y) = 12.92 · y                      if y <= 0.0031308
           = 1.055 · y^(1/2.4) − 0.055      otherwise

Not clamped; a NaN channel gives 0. Test vectors: enc(0.5) = 0.735357, enc(0.214041) = 0.5.";

/// sRGB decode of one channel; a NaN channel gives 0 (a graph value may be NaN, a texel
/// never is).
#[inline]
pub fn srgb_to_linear(x: f32) -> f32 {
    if x.is_nan() {
        0.0
    } else {
        math::srgb_to_linear(x)
    }
}

/// sRGB encode of one channel; a NaN channel gives 0.
#[inline]
pub fn linear_to_srgb(y: f32) -> f32 {
    if y.is_nan() {
        0.0
    } else {
        math::linear_to_srgb(y)
    }
}

const C: PortType = PortType::Fixed(Type::Color);

struct Transfer(fn(f32) -> f32);

impl Kernel for Transfer {
    fn eval(&self, f: &mut Frame<'_>) {
        let c = f.color(0);
        f.set_color(0, Vec3::new((self.0)(c.x), (self.0)(c.y), (self.0)(c.z)));
    }
}

pub static SRGB_TO_LINEAR: NodeDef = NodeDef {
    name: "srgbToLinear",
    aliases: &[],
    category: "color",
    summary: "decode sRGB-encoded channels to linear",
    doc: TO_LINEAR_DOC,
    inputs: &[Port::new("c", C, Default::Required, "sRGB-encoded colour")],
    variadic: None,
    outputs: &[Output {
        name: "out",
        ty: C,
        doc: "the linear colour",
    }],
    services: &[],
    context: false,
    build: |_: &BuildArgs| -> Result<Box<dyn Kernel>, BuildError> {
        Ok(Box::new(Transfer(srgb_to_linear)))
    },
};

pub static LINEAR_TO_SRGB: NodeDef = NodeDef {
    name: "linearToSrgb",
    aliases: &[],
    category: "color",
    summary: "encode linear channels to sRGB",
    doc: TO_SRGB_DOC,
    inputs: &[Port::new("c", C, Default::Required, "linear colour")],
    variadic: None,
    outputs: &[Output {
        name: "out",
        ty: C,
        doc: "the sRGB-encoded colour",
    }],
    services: &[],
    context: false,
    build: |_: &BuildArgs| -> Result<Box<dyn Kernel>, BuildError> {
        Ok(Box::new(Transfer(linear_to_srgb)))
    },
};

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nodes::testing::{c, close, close3, eval};

    #[test]
    fn nodes_md_decode_vectors() {
        close(srgb_to_linear(0.0), 0.0, 0.0);
        close(srgb_to_linear(0.02), 0.001548, 1e-6);
        close(srgb_to_linear(0.04045), 0.003131, 1e-6);
        close(srgb_to_linear(0.5), 0.214041, 1e-6);
        close(srgb_to_linear(1.0), 1.0, 1e-6);
    }

    #[test]
    fn nodes_md_encode_vectors() {
        close(linear_to_srgb(0.5), 0.735357, 1e-6);
        close(linear_to_srgb(0.214041), 0.5, 1e-5);
        close(linear_to_srgb(0.001), 0.01292, 1e-7);
    }

    #[test]
    fn nodes_work_per_channel() {
        let r = eval("srgbToLinear", &[c(0.5, 1.0, 0.02)]);
        close3(r[0], Vec3::new(0.214041, 1.0, 0.001548));
        let r = eval("linearToSrgb", &[c(0.214041, 0.5, 0.0)]);
        close3(r[0], Vec3::new(0.5, 0.735357, 0.0));
    }

    #[test]
    fn round_trip_and_out_of_range() {
        for x in [0.0, 0.01, 0.04045, 0.2, 0.5, 0.9, 1.0, 2.0] {
            close(linear_to_srgb(srgb_to_linear(x)), x, 1e-5);
        }
        close(srgb_to_linear(-0.1292), -0.01, 1e-7);
        assert!(srgb_to_linear(2.0) > 1.0);
    }

    #[test]
    fn nan_gives_zero() {
        close(srgb_to_linear(f32::NAN), 0.0, 0.0);
        close(linear_to_srgb(f32::NAN), 0.0, 0.0);
    }
}
