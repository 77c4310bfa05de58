//! `shadow(light)`: the fraction of the light blocked at the hit (Maya `lightShadowFraction`,
//! as a shading parameter). Reference text: [`DOC`].

use super::ports::ports;
use super::util_ports::{light_index, LIGHT_PORT};
use super::{BuildArgs, BuildError, NodeDef, Output, PortType};
use crate::eval::{Frame, Kernel, Service};
use crate::types::Type;

/// The reference shown by `shadetree nodes shadow`.
pub const DOC: &str = "\
The fraction of the light that is blocked at the shaded point: 0 fully lit, 1 in full shadow,
fractional in the penumbra of area lights (Maya's `lightShadowFraction`). A layer parameter:
`lerp(lit, shadowTone, shadow())` puts an artist-chosen tone in cast shadows.

Port (constant): `light` (int, default -1). With -1 the blocked fraction of the light of all
lights together (each weighted by its luminance contribution `lumMaya(I)·max(0, N·L)`); with
`n`, of light `n` only.
Output `out` (float, in [0, 1]). Points facing away from every light count as unshadowed
(their darkness is the luminance's business). In tests: `given shadow = ...`.";

ports! {
    /// The inputs of `shadow`.
    struct Shadow {
        LIGHT = LIGHT_PORT,
    }
}

pub static SHADOW: NodeDef = NodeDef {
    name: "shadow",
    aliases: &[],
    category: "context",
    summary: "fraction of the light blocked (0 lit, 1 shadowed)",
    doc: DOC,
    inputs: &Shadow::PORTS,
    variadic: None,
    outputs: &[Output {
        name: "out",
        ty: PortType::Fixed(Type::Float),
        doc: "0 lit .. 1 in full shadow",
    }],
    services: &[Service::Shadow],
    context: true,
    build: |args: &BuildArgs| -> Result<Box<dyn Kernel>, BuildError> {
        Ok(Box::new(ShadowKernel(light_index(args, Shadow::LIGHT)?)))
    },
};

struct ShadowKernel(Option<u32>);

impl Kernel for ShadowKernel {
    fn eval(&self, f: &mut Frame<'_>) {
        let s = f.ctx().shadow(self.0);
        f.set_float(0, s);
    }
}

#[cfg(test)]
mod tests {
    use crate::eval::GivenContext;
    use crate::nodes::testing::{build_error, eval_probe};
    use crate::nodes::testing::{close, eval_in};
    use crate::types::Value;

    #[test]
    fn reads_the_context() {
        let ctx = GivenContext {
            shadow: 0.75,
            ..GivenContext::default()
        };
        close(eval_in("shadow", &[Value::Int(-1)], &ctx)[0].x, 0.75, 0.0);
    }

    #[test]
    fn light_reaches_the_service() {
        close(eval_probe("shadow", &[Value::Int(-1)])[0].x, -1.0, 0.0);
        close(eval_probe("shadow", &[Value::Int(3)])[0].x, 3.0, 0.0);
        assert_eq!(build_error("shadow", &[Value::Int(-5)]).input, Some(0));
    }
}
