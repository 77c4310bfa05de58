//! `luminance(shadows, light)` (alias `surfaceLuminance`): Maya's surfaceLuminance, the light
//! arriving at the surface. The sum the ray tracer evaluates is
//! [`crate::math::surface_luminance`].
//! Reference text: [`DOC`].

use super::ports::ports;
use super::util_ports::{light_index, LIGHT_PORT};
use super::{BuildArgs, BuildError, Default, NodeDef, Output, Port, PortType};
use crate::eval::{Frame, Kernel, Service};
use crate::types::Type;

/// The reference shown by `shadetree nodes luminance`.
pub const DOC: &str = "\
The luminance of the light arriving at the shaded point (Maya `surfaceLuminance`,
NODES.md §11): all the light sources shining on it and the angle at which they shine, without
specular and without the surface's own colour. The `t` of luminance ramps (charcoal tones,
hatching density, toon bands).

Ports (constants): `shadows` (bool, default true: blocked light does not count), `light` (int,
default -1: every light; `n`: only light `n`, in scene order).
Output `outValue` (float), as Maya's node (it has no `outColor`).

    E = Σ_lights [ambient_l]·I_l + [diffuse_l]·I_l·max(0, N·L_l)
    outValue = lumMaya(E) = 0.3·E.r + 0.59·E.g + 0.11·E.b

`N` is the face-forwarded unit shading normal, `L_l` the unit direction to light `l`, `I_l` its
colour × intensity × distance falloff (inverse square for point and spot lights), times
`1 − shadowFraction` when `shadows` is true.

Not clamped: two lights can give more than 1, so put `saturate` before a ramp. No lights: 0.
A back-facing hit uses the face-forwarded normal, so a thin sheet lit from behind is dark on
the side the camera sees. In tests and `shadetree eval` the value is `given luminance = ...`.

Test vectors (one directional light): white, N·L = 0.5 → 0.5; red, N·L = 0.5 → 0.15;
light behind → 0; N·L = 1 with half shadow → 0.5 (1.0 with `shadows: false`); two white
lights at N·L = 0.8 → 1.6; ambient-only white light of intensity 0.2 → 0.2.";

ports! {
    /// The inputs of `luminance`.
    struct Luminance {
        SHADOWS = Port::new(
            "shadows",
            PortType::Fixed(Type::Bool),
            Default::Bool(true),
            "whether blocked light is left out",
        )
        .constant(),
        LIGHT = LIGHT_PORT,
    }
}

pub static LUMINANCE: NodeDef = NodeDef {
    name: "luminance",
    aliases: &["surfaceLuminance"],
    category: "context",
    summary: "luminance of the incident light (Maya surfaceLuminance), unclamped",
    doc: DOC,
    inputs: &Luminance::PORTS,
    variadic: None,
    outputs: &[Output {
        name: "outValue",
        ty: PortType::Fixed(Type::Float),
        doc: "lumMaya of the incident light (0 dark, 1 a white light head-on)",
    }],
    services: &[Service::Luminance],
    context: true,
    build: build_luminance,
};

fn build_luminance(args: &BuildArgs) -> Result<Box<dyn Kernel>, BuildError> {
    let shadows = args.bool(0).ok_or_else(|| {
        BuildError::at(
            Luminance::SHADOWS,
            "`shadows` must be a constant true or false",
        )
    })?;
    Ok(Box::new(LuminanceKernel {
        shadows,
        light: light_index(args, Luminance::LIGHT)?,
    }))
}

struct LuminanceKernel {
    shadows: bool,
    light: Option<u32>,
}

impl Kernel for LuminanceKernel {
    fn eval(&self, f: &mut Frame<'_>) {
        let l = f.ctx().luminance(self.shadows, self.light);
        f.set_float(0, l);
    }
}

#[cfg(test)]
mod tests {
    use crate::eval::GivenContext;
    use crate::nodes::testing::{build_error, eval_probe};
    use crate::nodes::testing::{close, eval_in, f};
    use crate::types::Value;

    #[test]
    fn node_reads_the_context() {
        let ctx = GivenContext {
            luminance: 0.3,
            ..GivenContext::default()
        };
        let r = eval_in("luminance", &[Value::Bool(true), Value::Int(-1)], &ctx);
        assert_eq!(r[0], glam::Vec4::splat(0.3));
        let r = eval_in(
            "surfaceLuminance",
            &[Value::Bool(false), Value::Int(0)],
            &ctx,
        );
        close(r[0].x, 0.3, 0.0);
    }

    #[test]
    fn parameters_reach_the_service() {
        close(
            eval_probe("luminance", &[Value::Bool(true), Value::Int(-1)])[0].x,
            -9.0,
            0.0,
        );
        close(
            eval_probe("luminance", &[Value::Bool(false), Value::Int(2)])[0].x,
            20.0,
            0.0,
        );
    }

    #[test]
    fn bad_light_index_is_a_build_error() {
        let e = build_error("luminance", &[Value::Bool(true), Value::Int(-2)]);
        assert_eq!(e.input, Some(1));
        assert!(e.message.contains("-2"), "{}", e.message);
        let e = build_error("luminance", &[Value::Bool(true), f(1.5)]);
        assert_eq!(e.input, Some(1));
        assert!(e.message.contains("whole number"), "{}", e.message);
    }
}
