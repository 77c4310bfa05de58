//! `reflect()`: the colour seen in the mirror direction. Reference text: [`DOC`].

use super::{BuildArgs, BuildError, Default, NodeDef, Output, Port, PortType};
use crate::eval::{Frame, Kernel, Service};
use crate::types::Type;

/// The reference shown by `shadetree nodes reflect`.
pub const DOC: &str = "\
The colour seen in the mirror direction `R = 2(N·V)N − V` from the shaded point: the ray
tracer follows `R`, shades the surface it hits with that surface's own graph (its `Ci`) and
returns the colour; the background colour when nothing is hit. Lets a style mirror its own
strokes (a drawn lake reflecting drawn trees): `lerp(water, reflect(), 0.3)`.

Port `output` (string, constant, default empty: the hit's beauty, its first colour output):
another output of the hit's graph, by name, so a mirror can carry what its reflection is made
of rather than only its colour. The time-lapse water (`graphs/timelapse.shade`) mixes
`reflect(output: \"T00\")` .. `\"T11\"` and `reflect(output: \"sunlight\")` into its own
control colours and sunlit fraction, so shadows on the boats show in the water. All the
`reflect` calls of one hit share one reflection ray. A float output reads as a grey colour
(`split(...).r` takes it back); an output the hit's graph does not have (or past its 16th)
gives its beauty. Output `out` (color, linear); the background colour (black when
transparent) for every output when the ray hits nothing. The ray follows the interpolated
shading normal, so it follows an animated water surface's analytic normals. Reflections of
reflections stop at the tracer's depth limit. In tests: `given reflect = rgb(...)` (any
`output`).";

const OUTPUT: usize = 0;

pub static REFLECT: NodeDef = NodeDef {
    name: "reflect",
    aliases: &[],
    category: "context",
    summary: "colour seen in the mirror direction (traced)",
    doc: DOC,
    inputs: &[Port::new(
        "output",
        PortType::Fixed(Type::String),
        Default::Str(""),
        "the output of the hit's graph to return; empty: its beauty (first colour output)",
    )
    .constant()],
    variadic: None,
    outputs: &[Output {
        name: "out",
        ty: PortType::Fixed(Type::Color),
        doc: "the reflected colour",
    }],
    services: &[Service::Reflect],
    context: true,
    build,
};

fn build(args: &BuildArgs) -> Result<Box<dyn Kernel>, BuildError> {
    let output = args.name(OUTPUT).unwrap_or("");
    Ok(Box::new(Reflect {
        output: (!output.is_empty()).then(|| output.into()),
    }))
}

struct Reflect {
    output: Option<Box<str>>,
}

impl Kernel for Reflect {
    fn eval(&self, f: &mut Frame<'_>) {
        let c = f.ctx().reflect(self.output.as_deref());
        f.set_color(0, c);
    }
}

#[cfg(test)]
mod tests {
    use crate::eval::GivenContext;
    use crate::nodes::testing::{close3, eval_in, Probe};
    use crate::types::Value;
    use glam::Vec3;

    #[test]
    fn reads_the_context() {
        let ctx = GivenContext {
            reflect: Vec3::new(0.1, 0.2, 0.3),
            ..GivenContext::default()
        };
        let beauty = [Value::String(String::new())];
        close3(eval_in("reflect", &beauty, &ctx)[0], Vec3::new(0.1, 0.2, 0.3));
        let named = [Value::String("sunlight".into())];
        close3(eval_in("reflect", &named, &ctx)[0], Vec3::new(0.1, 0.2, 0.3));
    }

    #[test]
    fn the_output_name_reaches_the_service() {
        let probe = Probe(Default::default());
        let named = [Value::String("sunlight".into())];
        close3(eval_in("reflect", &named, &probe)[0], Vec3::new(8.0, 0.0, 0.0));
        let beauty = [Value::String(String::new())];
        close3(eval_in("reflect", &beauty, &probe)[0], Vec3::new(1.0, 2.0, 3.0));
    }
}
