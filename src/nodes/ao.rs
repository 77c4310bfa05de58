//! `ao(samples, radius)`: ambient occlusion as a shading parameter. Reference text: [`DOC`].

use super::ports::ports;
use super::util_ports::{positive, sample_count};
use super::{BuildArgs, BuildError, Default, NodeDef, Output, Port, PortType};
use crate::eval::{Frame, Kernel, Service};
use crate::types::Type;

/// The reference shown by `shadetree nodes ao`.
pub const DOC: &str = "\
The fraction of the hemisphere above the shaded point that is occluded within `radius`:
0 open, 1 fully enclosed (cosine-weighted, like Maya's mental ray `mib_amb_occlusion`
inverted). A layer parameter: `lerp(base, dark, ao())` darkens creases and contacts.

Ports (constants): `samples` (int, default 8, 0..4096: rays per hit, traced about the
face-forwarded normal), `radius` (float, default 0.25,
> 0, world units: occluders farther away do not count). Output `out` (float, in [0, 1]).

Edge case (shadetree choice): `samples: 0` gives 0 (nothing is known to occlude) without
tracing. In tests: `given ao = ...`.";

ports! {
    /// The inputs of `ao`.
    struct Ao {
        SAMPLES = Port::new(
            "samples",
            PortType::Fixed(Type::Int),
            Default::Int(8),
            "rays per hit (0..4096)",
        )
        .constant(),
        RADIUS = Port::new(
            "radius",
            PortType::Fixed(Type::Float),
            Default::Float(0.25),
            "farthest occluder that counts, world units (> 0)",
        )
        .constant(),
    }
}

pub static AO: NodeDef = NodeDef {
    name: "ao",
    aliases: &["ambientOcclusion"],
    category: "context",
    summary: "ambient occlusion (0 open, 1 occluded)",
    doc: DOC,
    inputs: &Ao::PORTS,
    variadic: None,
    outputs: &[Output {
        name: "out",
        ty: PortType::Fixed(Type::Float),
        doc: "0 open .. 1 occluded",
    }],
    services: &[Service::Ao],
    context: true,
    build: |args: &BuildArgs| -> Result<Box<dyn Kernel>, BuildError> {
        Ok(Box::new(AoKernel {
            samples: sample_count(args, Ao::SAMPLES)?,
            radius: positive(args, Ao::RADIUS, "radius")?,
        }))
    },
};

struct AoKernel {
    samples: u32,
    radius: f32,
}

impl Kernel for AoKernel {
    fn eval(&self, f: &mut Frame<'_>) {
        let a = if self.samples == 0 {
            0.0
        } else {
            f.ctx().ao(self.samples, self.radius)
        };
        f.set_float(0, a);
    }
}

#[cfg(test)]
mod tests {
    use crate::eval::GivenContext;
    use crate::nodes::testing::{build_error, eval_probe};
    use crate::nodes::testing::{close, eval_in, f};
    use crate::types::Value;

    #[test]
    fn reads_the_context() {
        let ctx = GivenContext {
            ao: 0.4,
            ..GivenContext::default()
        };
        close(
            eval_in("ao", &[Value::Int(8), f(0.25)], &ctx)[0].x,
            0.4,
            0.0,
        );
    }

    #[test]
    fn parameters_reach_the_service() {
        close(eval_probe("ao", &[Value::Int(16), f(0.5)])[0].x, 16.5, 0.0);
        // no samples: open, no rays
        close(eval_probe("ao", &[Value::Int(0), f(0.5)])[0].x, 0.0, 0.0);
    }

    #[test]
    fn bad_parameters_are_build_errors() {
        let e = build_error("ao", &[Value::Int(-1), f(0.25)]);
        assert_eq!(e.input, Some(0));
        assert!(e.message.contains("samples"), "{}", e.message);
        let e = build_error("ao", &[Value::Int(8), f(0.0)]);
        assert_eq!(e.input, Some(1));
        assert!(e.message.contains("greater than 0"), "{}", e.message);
        let e = build_error("ao", &[Value::Int(8), f(f32::INFINITY)]);
        assert_eq!(e.input, Some(1));
        assert_eq!(
            build_error("ao", &[Value::Int(100_000), f(0.25)]).input,
            Some(0)
        );
    }
}
