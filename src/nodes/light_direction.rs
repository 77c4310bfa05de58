//! `lightDirection(space)`: the unit direction towards the lights at the hit, a direction
//! field for strokes that follow the light (`triplanar(..., direction: ...)`).
//! Reference text: [`DOC`].

use super::ports::ports;
use super::{BuildArgs, BuildError, Default, NodeDef, Output, Port, PortType};
use crate::eval::{Frame, Kernel, Service};
use crate::types::Type;

/// The reference shown by `shadetree nodes lightDirection`.
pub const DOC: &str = "\
The unit direction from the shaded point towards the lights: every light's unit direction
`L_l` weighted by the luminance of its colour × intensity × falloff at the point (spot cones
included, shadows not), summed and normalised:

    out = normalize(Σ_l lumMaya(I_l) · L_l)      (0, 0, 0) without lights

Its part along the surface is the way the light falls across the form, the gradient of
`N·L` on a sphere: hatching drawn along it (or across it, `rotate` 90 in `triplanar`) wraps
around the form as an engraver's lines do, where strokes fixed to the tri-planar planes
stay straight.

Port (constant): `space` (`world | object`, default `object`). `object` carries the direction
into the object's own space, as `pobject()` and `nobject()` are: its part along the surface
is written in the hit triangle's edges, which the object's transform (and skinning) carries,
and its part along the normal becomes `nobject()`'s; then normalised. So a field fed to a
`triplanar` in object space turns with the object, and the strokes stay on the surface.
Output `out` (vec3). In tests and `shadetree eval` it is `given lightdir = ...`.";

const SPACES: &[&str] = &["world", "object"];

ports! {
    /// The inputs of `lightDirection`.
    struct LightDirection {
        SPACE = Port::new(
            "space",
            PortType::Enum(SPACES),
            Default::Enum("object"),
            "world, or object (the space of pobject() and nobject())",
        )
        .constant(),
    }
}

pub static LIGHT_DIRECTION: NodeDef = NodeDef {
    name: "lightDirection",
    aliases: &[],
    category: "context",
    summary: "unit direction towards the lights (brightness-weighted), world or object space",
    doc: DOC,
    inputs: &LightDirection::PORTS,
    variadic: None,
    outputs: &[Output {
        name: "out",
        ty: PortType::Fixed(Type::Vec3),
        doc: "the unit direction towards the lights",
    }],
    services: &[Service::LightDir],
    context: true,
    build,
};

fn build(args: &BuildArgs) -> Result<Box<dyn Kernel>, BuildError> {
    let object = match args.name(LightDirection::SPACE).unwrap_or("") {
        "object" => true,
        "world" => false,
        other => {
            return Err(BuildError::at(
                LightDirection::SPACE,
                format!("`{other}` is not a space"),
            )
            .hint("use world or object"))
        }
    };
    Ok(Box::new(LightDirectionKernel { object }))
}

struct LightDirectionKernel {
    object: bool,
}

impl Kernel for LightDirectionKernel {
    fn eval(&self, f: &mut Frame<'_>) {
        let d = f.ctx().lightdir(self.object);
        f.set(0, d.extend(0.0));
    }
}

#[cfg(test)]
mod tests {
    use crate::eval::GivenContext;
    use crate::nodes::testing::{build_error, e, eval_in, eval_probe};
    use glam::{Vec3, Vec4};

    #[test]
    fn node_reads_the_context() {
        let ctx = GivenContext {
            lightdir: Vec3::new(0.0, 0.6, 0.8),
            ..GivenContext::default()
        };
        let r = eval_in("lightDirection", &[e("world")], &ctx);
        assert_eq!(r[0], Vec4::new(0.0, 0.6, 0.8, 0.0));
    }

    #[test]
    fn the_space_reaches_the_service() {
        assert_eq!(eval_probe("lightDirection", &[e("object")])[0], Vec4::X);
        assert_eq!(eval_probe("lightDirection", &[e("world")])[0], Vec4::Y);
    }

    #[test]
    fn a_bad_space_is_a_build_error() {
        assert_eq!(build_error("lightDirection", &[e("camera")]).input, Some(0));
    }
}
