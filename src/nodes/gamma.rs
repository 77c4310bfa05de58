//! `gamma(c, gamma)` (alias `gammaCorrect`): Maya's gammaCorrect utility node, a per-channel
//! power curve to brighten or darken mid-tones while keeping black and white. Reference: [`DOC`].

use super::ports::ports;
use super::{BuildArgs, BuildError, Default, NodeDef, Output, Port, PortType};
use crate::eval::{Frame, Kernel};
use crate::types::Type;
use glam::Vec3;

/// The reference shown by `shadetree nodes gamma`.
pub const DOC: &str = "\
A power curve per channel (Maya `gammaCorrect`): `gamma > 1` lifts the mid-tones, `gamma < 1`
deepens them, 0 and 1 stay where they are. Use it to bend a tone ramp's driver or a control
image without moving its ends:

    ramp(gamma(luminance(), 1.8)) { 0.0: dark, 1.0: light }

Ports: `c` (color, required; a float broadcasts), `gamma` (constant float, default 1, must be
finite and > 0). Output `out` (color). Per channel:

    out = x^(1/gamma)    if x > 0
        = 0              otherwise (negative or NaN channels: a fractional power of a
                         negative number is undefined; shadetree choice)

Not clamped: values above 1 follow the curve (`8` with gamma 1/3 gives 512). Test vectors:
0.25 with gamma 2 -> 0.5; 0.25 with gamma 0.5 -> 0.0625; 1 -> 1 and 0 -> 0 for any gamma.";

ports! {
    /// The inputs of `gamma`.
    struct Gamma {
        C = Port::new(
            "c",
            PortType::Fixed(Type::Color),
            Default::Required,
            "the colour (or a float, broadcast)",
        ),
        GAMMA = Port::new(
            "gamma",
            PortType::Fixed(Type::Float),
            Default::Float(1.0),
            "the curve: > 1 lifts mid-tones, < 1 deepens them (finite, > 0)",
        )
        .constant(),
    }
}

pub static GAMMA: NodeDef = NodeDef {
    name: "gamma",
    aliases: &["gammaCorrect"],
    category: "color",
    summary: "per-channel power curve x^(1/gamma) (Maya gammaCorrect)",
    doc: DOC,
    inputs: &Gamma::PORTS,
    variadic: None,
    outputs: &[Output {
        name: "out",
        ty: PortType::Fixed(Type::Color),
        doc: "the corrected colour",
    }],
    services: &[],
    context: false,
    build,
};

fn build(args: &BuildArgs) -> Result<Box<dyn Kernel>, BuildError> {
    match args.float(Gamma::GAMMA) {
        Some(g) if g.is_finite() && g > 0.0 => Ok(Box::new(GammaKernel { inverse: 1.0 / g })),
        Some(g) => Err(BuildError::at(
            Gamma::GAMMA,
            format!("`gamma` is {g}, but must be finite and > 0"),
        )
        .hint("1 leaves the colour as it is; 2.2 lifts mid-tones like a display")),
        None => Err(
            BuildError::at(Gamma::GAMMA, "`gamma` must be a constant number")
                .hint("the curve is fixed when the graph is built; blend two gammas with `lerp`"),
        ),
    }
}

/// Holds `1 / gamma`, so a hit costs three `powf`.
struct GammaKernel {
    inverse: f32,
}

impl GammaKernel {
    #[inline]
    fn channel(&self, x: f32) -> f32 {
        if x > 0.0 {
            x.powf(self.inverse)
        } else {
            0.0
        }
    }
}

impl Kernel for GammaKernel {
    fn eval(&self, f: &mut Frame<'_>) {
        let c = f.color(Gamma::C);
        let out = Vec3::new(self.channel(c.x), self.channel(c.y), self.channel(c.z));
        f.set_color(0, out);
    }
}

#[cfg(test)]
mod tests {
    use crate::nodes::testing::{build_error, c, close3, eval, f};
    use glam::Vec3;

    fn gamma(x: f32, g: f32) -> f32 {
        eval("gamma", &[c(x, x, x), f(g)])[0].x
    }

    #[test]
    fn doc_vectors() {
        assert_eq!(gamma(0.25, 2.0), 0.5);
        assert_eq!(gamma(0.25, 0.5), 0.0625);
        assert_eq!(gamma(8.0, 1.0 / 3.0), 512.0);
        for g in [0.3, 1.0, 2.2, 7.0] {
            assert_eq!(gamma(1.0, g), 1.0, "1 stays 1 at gamma {g}");
            assert_eq!(gamma(0.0, g), 0.0, "0 stays 0 at gamma {g}");
        }
    }

    #[test]
    fn channels_are_independent_and_the_default_is_identity() {
        let out = eval("gamma", &[c(0.25, 0.0625, 1.0), f(2.0)])[0];
        close3(out, Vec3::new(0.5, 0.25, 1.0));
        let same = eval("gammaCorrect", &[c(0.3, 0.6, 0.9), f(1.0)])[0];
        close3(same, Vec3::new(0.3, 0.6, 0.9));
    }

    #[test]
    fn negative_and_nan_channels_give_zero() {
        assert_eq!(gamma(-0.5, 2.0), 0.0);
        assert_eq!(gamma(f32::NAN, 2.0), 0.0);
        assert_eq!(gamma(f32::NEG_INFINITY, 0.5), 0.0);
    }

    #[test]
    fn bad_gamma_is_a_build_error_at_the_port() {
        for g in [0.0, -2.0, f32::INFINITY, f32::NAN] {
            let err = build_error("gamma", &[c(0.5, 0.5, 0.5), f(g)]);
            assert_eq!(err.input, Some(1), "gamma {g}");
            assert!(err.message.contains("finite and > 0"), "{}", err.message);
        }
    }
}
