//! `reflect()`: the colour seen in the mirror direction. Reference text: [`DOC`].

use super::{BuildArgs, BuildError, NodeDef, Output, PortType};
use crate::eval::{Frame, Kernel, Service};
use crate::types::Type;

/// The reference shown by `shadetree nodes reflect`.
pub const DOC: &str = "\
The colour seen in the mirror direction `R = 2(N·V)N − V` from the shaded point: the ray
tracer follows `R`, shades the surface it hits with that surface's own graph (its `Ci`) and
returns the colour; the background colour when nothing is hit. Lets a style mirror its own
strokes (a drawn lake reflecting drawn trees): `lerp(water, reflect(), 0.3)`.

No ports. Output `out` (color, linear). Reflections of reflections stop at the tracer's depth
limit. In tests: `given reflect = rgb(...)`.";

pub static REFLECT: NodeDef = NodeDef {
    name: "reflect",
    aliases: &[],
    category: "context",
    summary: "colour seen in the mirror direction (traced)",
    doc: DOC,
    inputs: &[],
    variadic: None,
    outputs: &[Output {
        name: "out",
        ty: PortType::Fixed(Type::Color),
        doc: "the reflected colour",
    }],
    services: &[Service::Reflect],
    context: true,
    build: |_: &BuildArgs| -> Result<Box<dyn Kernel>, BuildError> { Ok(Box::new(Reflect)) },
};

struct Reflect;

impl Kernel for Reflect {
    fn eval(&self, f: &mut Frame<'_>) {
        let c = f.ctx().reflect();
        f.set_color(0, c);
    }
}

#[cfg(test)]
mod tests {
    use crate::eval::GivenContext;
    use crate::nodes::testing::{close3, eval_in};
    use glam::Vec3;

    #[test]
    fn reads_the_context() {
        let ctx = GivenContext {
            reflect: Vec3::new(0.1, 0.2, 0.3),
            ..GivenContext::default()
        };
        close3(eval_in("reflect", &[], &ctx)[0], Vec3::new(0.1, 0.2, 0.3));
    }
}
