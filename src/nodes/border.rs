//! `border(radius, samples)`: O'Keeffe border, the visibility of a disk light at the eye
//! (NODES.md §15). Reference text: [`DOC`].

use super::ports::ports;
use super::util_ports::{positive, sample_count};
use super::{BuildArgs, BuildError, Default, NodeDef, Output, Port, PortType};
use crate::eval::{Frame, Kernel, Service};
use crate::types::Type;

/// The reference shown by `shadetree nodes border`.
pub const DOC: &str = "\
The visibility of a disk light of `radius` centred at the eye and facing along the view axis
(NODES.md §15): 1 where the whole disk is visible from the shaded point, falling towards 0 on
background surfaces just behind a silhouette, which the foreground object partly hides from
the disk. Rendered as a dark (or light) band that follows contours, as in O'Keeffe's
paintings: `lerp(ink, paper, border())`.

    border(p) = (1/N) Σ_k V(p, x_k),  x_k = E + r·√ξ1·(cos 2πξ2·x̂ + sin 2πξ2·ŷ)

with `V` = 1 for an unoccluded segment from `p` (offset along the face-forwarded normal) to the
disk sample `x_k`. Unlike the other layer parameters, 1 means *visible* (no effect).

Ports (constants): `radius` (float, default 0.05, > 0, world units: the band widens with it and
with the depth gap behind the silhouette), `samples` (int, default 16, 0..4096).
Output `out` (float, in [0, 1]).
Edge case: `samples: 0` gives 1 (NODES.md §15) without tracing. In tests: `given border = ...`
(default 1).";

ports! {
    /// The inputs of `border`.
    struct Border {
        RADIUS = Port::new(
            "radius",
            PortType::Fixed(Type::Float),
            Default::Float(0.05),
            "disk radius in world units (> 0)",
        )
        .constant(),
        SAMPLES = Port::new(
            "samples",
            PortType::Fixed(Type::Int),
            Default::Int(16),
            "shadow rays per hit (0..4096)",
        )
        .constant(),
    }
}

pub static BORDER: NodeDef = NodeDef {
    name: "border",
    aliases: &[],
    category: "context",
    summary: "visibility of a disk light at the eye (O'Keeffe border; 1 visible)",
    doc: DOC,
    inputs: &Border::PORTS,
    variadic: None,
    outputs: &[Output {
        name: "out",
        ty: PortType::Fixed(Type::Float),
        doc: "1 fully visible .. 0 hidden",
    }],
    services: &[Service::Border],
    context: true,
    build: |args: &BuildArgs| -> Result<Box<dyn Kernel>, BuildError> {
        Ok(Box::new(BorderKernel {
            radius: positive(args, Border::RADIUS, "radius")?,
            samples: sample_count(args, Border::SAMPLES)?,
        }))
    },
};

struct BorderKernel {
    radius: f32,
    samples: u32,
}

impl Kernel for BorderKernel {
    fn eval(&self, f: &mut Frame<'_>) {
        let b = if self.samples == 0 {
            1.0
        } else {
            f.ctx().border(self.radius, self.samples)
        };
        f.set_float(0, b);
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
            border: 0.195501,
            ..GivenContext::default()
        };
        close(
            eval_in("border", &[f(2.0), Value::Int(16)], &ctx)[0].x,
            0.195501,
            0.0,
        );
        // the given default is "fully visible"
        let r = eval_in(
            "border",
            &[f(0.05), Value::Int(16)],
            &GivenContext::default(),
        );
        close(r[0].x, 1.0, 0.0);
    }

    #[test]
    fn parameters_reach_the_service() {
        close(
            eval_probe("border", &[f(0.5), Value::Int(32)])[0].x,
            32.5,
            0.0,
        );
        close(
            eval_probe("border", &[f(0.5), Value::Int(0)])[0].x,
            1.0,
            0.0,
        );
    }

    #[test]
    fn bad_parameters_are_build_errors() {
        assert_eq!(
            build_error("border", &[f(-0.1), Value::Int(16)]).input,
            Some(0)
        );
        assert_eq!(
            build_error("border", &[f(0.1), Value::Int(-3)]).input,
            Some(1)
        );
    }
}
