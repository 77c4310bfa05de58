//! `luma(c, weights)`: Maya's Luminance utility node, MaterialX `luminance`.
//! Its `maya` weights are [`crate::math::lum_maya`], the weighting every
//! luminance-driven parameter uses. Reference: [`DOC`].

use super::ports::ports;
use super::{BuildArgs, BuildError, Default, NodeDef, Output, Port, PortType};
use crate::eval::{Frame, Kernel};
use crate::types::Type;
use glam::Vec3;

/// The reference shown by `shadetree nodes luma`.
pub const DOC: &str = "\
The luminance of a colour: a weighted sum of its linear channels (Maya `luminance` utility
node, MaterialX `luminance`; NODES.md §0). Not to be confused with `luminance()`, Maya's
surfaceLuminance, which measures the light arriving at the surface.

Ports: `c` (color, required); `weights` (constant, `maya | rec709 | acescg | rec601`, default
`maya`). Output `out` (float).

    out = wr·r + wg·g + wb·b

| weights | wr, wg, wb |
|---|---|
| `maya` | 0.3, 0.59, 0.11 (printed on Maya's Luminance node page) |
| `rec709` | 0.2126, 0.7152, 0.0722 (physically right for linear sRGB) |
| `acescg` | 0.2722287, 0.6740818, 0.0536895 (MaterialX's default) |
| `rec601` | 0.299, 0.587, 0.114 (appleseed's Maya port) |

shadetree uses `maya` for every luminance-driven parameter so ramp positions authored in Maya
reproduce. Not clamped; a NaN channel gives NaN, as arithmetic does.
Test vectors: maya (1, 0.5, 0.25) → 0.6225; rec601 (0.2, 0.4, 0.6) → 0.363;
rec709 (0.2, 0.4, 0.6) → 0.37192.";

/// A set of luminance weights.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LumaWeights {
    Maya,
    Rec709,
    Acescg,
    Rec601,
}

impl LumaWeights {
    /// The port's enum names, in the order of the variants.
    pub const NAMES: &'static [&'static str] = &["maya", "rec709", "acescg", "rec601"];

    pub fn from_name(name: &str) -> Option<LumaWeights> {
        Some(match name {
            "maya" => LumaWeights::Maya,
            "rec709" => LumaWeights::Rec709,
            "acescg" => LumaWeights::Acescg,
            "rec601" => LumaWeights::Rec601,
            _ => return None,
        })
    }

    /// `(wr, wg, wb)`.
    pub fn coefficients(self) -> Vec3 {
        match self {
            LumaWeights::Maya => Vec3::new(0.3, 0.59, 0.11),
            LumaWeights::Rec709 => Vec3::new(0.2126, 0.7152, 0.0722),
            LumaWeights::Acescg => Vec3::new(0.2722287, 0.6740818, 0.0536895),
            LumaWeights::Rec601 => Vec3::new(0.299, 0.587, 0.114),
        }
    }

    /// The luminance of `c` under these weights.
    #[inline]
    pub fn luminance(self, c: Vec3) -> f32 {
        c.dot(self.coefficients())
    }
}

ports! {
    /// The inputs of `luma`.
    struct Luma {
        C = Port::new(
            "c",
            PortType::Fixed(Type::Color),
            Default::Required,
            "the colour (linear)",
        ),
        WEIGHTS = Port::new(
            "weights",
            PortType::Enum(LumaWeights::NAMES),
            Default::Enum("maya"),
            "channel weights: maya (0.3, 0.59, 0.11), rec709, acescg or rec601",
        )
        .constant(),
    }
}

pub static LUMA: NodeDef = NodeDef {
    name: "luma",
    aliases: &[],
    category: "color",
    summary: "weighted luminance of a colour (Maya Luminance node)",
    doc: DOC,
    inputs: &Luma::PORTS,
    variadic: None,
    outputs: &[Output {
        name: "out",
        ty: PortType::Fixed(Type::Float),
        doc: "the luminance",
    }],
    services: &[],
    context: false,
    build: build_luma,
};

fn build_luma(args: &BuildArgs) -> Result<Box<dyn Kernel>, BuildError> {
    let name = args.name(Luma::WEIGHTS).unwrap_or("");
    let weights = LumaWeights::from_name(name).ok_or_else(|| {
        BuildError::at(
            Luma::WEIGHTS,
            format!("`{name}` is not a set of luminance weights"),
        )
        .hint("use one of: maya, rec709, acescg, rec601")
    })?;
    Ok(Box::new(LumaKernel(weights.coefficients())))
}

struct LumaKernel(Vec3);

impl Kernel for LumaKernel {
    fn eval(&self, f: &mut Frame<'_>) {
        let c = f.color(Luma::C);
        f.set_float(0, c.dot(self.0));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eval::GivenContext;
    use crate::nodes::testing::{c, close, e, eval};
    use crate::nodes::{evaluate, find};

    #[test]
    fn nodes_md_vectors() {
        let maya = |c: Vec3| crate::math::lum_maya(c);
        close(maya(Vec3::new(1.0, 0.5, 0.25)), 0.6225, 1e-6);
        close(maya(Vec3::new(0.5, 0.0, 0.0)), 0.15, 1e-6);
        // The node's `maya` weights are the shared lumMaya, bit for bit.
        let grey = Vec3::new(0.37, 0.81, 0.13);
        assert_eq!(LumaWeights::Maya.luminance(grey), maya(grey));
        close(
            eval("luma", &[c(1.0, 0.5, 0.25), e("maya")])[0].x,
            0.6225,
            1e-6,
        );
        close(
            eval("luma", &[c(0.2, 0.4, 0.6), e("rec601")])[0].x,
            0.363,
            1e-6,
        );
        close(
            eval("luma", &[c(0.2, 0.4, 0.6), e("rec709")])[0].x,
            0.37192,
            1e-6,
        );
        // acescg: 0.2·0.2722287 + 0.4·0.6740818 + 0.6·0.0536895
        //       = 0.0544457 + 0.2696327 + 0.0322137 = 0.3562922
        close(
            eval("luma", &[c(0.2, 0.4, 0.6), e("acescg")])[0].x,
            0.3562922,
            1e-6,
        );
    }

    #[test]
    fn weights_sum_to_one() {
        for name in LumaWeights::NAMES {
            let w = LumaWeights::from_name(name).unwrap();
            close(w.luminance(Vec3::ONE), 1.0, 1e-6);
        }
    }

    #[test]
    fn unknown_weights_are_a_build_error() {
        let err = evaluate(
            find("luma").unwrap(),
            &[c(1.0, 1.0, 1.0), e("srgb")],
            0,
            Type::Float,
            &GivenContext::default(),
        )
        .unwrap_err();
        assert_eq!(err.input, Some(1));
        assert!(err.message.contains("srgb"));
    }
}
