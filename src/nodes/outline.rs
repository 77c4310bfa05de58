//! `outline(width)`: traced silhouette, crease and object-boundary lines. Reference: [`DOC`].

use super::ports::ports;
use super::util_ports::non_negative;
use super::{BuildArgs, BuildError, Default, NodeDef, Output, Port, PortType};
use crate::eval::{Frame, Kernel, Service};
use crate::types::Type;

/// The reference shown by `shadetree nodes outline`.
pub const DOC: &str = "\
1 where the shaded point lies on a line of `width` pixels: a silhouette (the neighbouring rays
hit something much farther, or nothing), a crease (their normals turn sharply) or a boundary
between objects (their object ids differ); 0 elsewhere. Unlike the facing-ratio outline
(`facingRatio() < θ`, NODES.md §14) the width is constant on screen. A layer parameter:
`lerp(base, ink, outline(width: 1.5))`.

Port (constant): `width` (float, default 1.5, >= 0, in pixels). Output `out` (float, 0 or 1;
fractional where the tracer anti-aliases).
Edge case (shadetree choice): `width: 0` gives 0 (no line) without tracing.
In tests: `given outline = ...`.";

ports! {
    /// The inputs of `outline`.
    struct Outline {
        WIDTH = Port::new(
            "width",
            PortType::Fixed(Type::Float),
            Default::Float(1.5),
            "line width in pixels (>= 0)",
        )
        .constant(),
    }
}

pub static OUTLINE: NodeDef = NodeDef {
    name: "outline",
    aliases: &[],
    category: "context",
    summary: "1 on silhouette/crease/boundary lines of a pixel width (traced)",
    doc: DOC,
    inputs: &Outline::PORTS,
    variadic: None,
    outputs: &[Output {
        name: "out",
        ty: PortType::Fixed(Type::Float),
        doc: "1 on a line, 0 elsewhere",
    }],
    services: &[Service::Outline],
    context: true,
    build: |args: &BuildArgs| -> Result<Box<dyn Kernel>, BuildError> {
        Ok(Box::new(OutlineKernel(non_negative(
            args,
            Outline::WIDTH,
            "width",
        )?)))
    },
};

struct OutlineKernel(f32);

impl Kernel for OutlineKernel {
    fn eval(&self, f: &mut Frame<'_>) {
        let o = if self.0 == 0.0 {
            0.0
        } else {
            f.ctx().outline(self.0)
        };
        f.set_float(0, o);
    }
}

#[cfg(test)]
mod tests {
    use crate::eval::GivenContext;
    use crate::nodes::testing::{build_error, eval_probe};
    use crate::nodes::testing::{close, eval_in, f};

    #[test]
    fn reads_the_context() {
        let ctx = GivenContext {
            outline: 1.0,
            ..GivenContext::default()
        };
        close(eval_in("outline", &[f(1.5)], &ctx)[0].x, 1.0, 0.0);
    }

    #[test]
    fn width_reaches_the_service() {
        close(eval_probe("outline", &[f(2.5)])[0].x, 2.5, 0.0);
        close(eval_probe("outline", &[f(0.0)])[0].x, 0.0, 0.0);
        let e = build_error("outline", &[f(-1.0)]);
        assert_eq!(e.input, Some(0));
        assert!(e.message.contains("negative"), "{}", e.message);
    }
}
