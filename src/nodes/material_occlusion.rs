//! `materialOcclusion()`: the material's baked occlusion texture. Reference: [`DOC`].

use super::{BuildArgs, BuildError, NodeDef, Output, PortType};
use crate::eval::{Frame, Kernel, Service};
use crate::types::Type;

/// The reference shown by `shadetree nodes materialOcclusion`.
pub const DOC: &str = "\
The material's occlusion texture (glTF `occlusionTexture`): how open the point is to ambient
light, as baked by the artist, next to the traced `ao()`. Output `out` (float, 1 open .. 0
occluded). No ports.

    out = 1 + strength · (texel.r − 1)        texel read linear, strength = occlusionTexture.strength

The texture's uv set and `KHR_texture_transform` apply; it is filtered with the uv footprint.
Without an occlusion texture (or without a material) `out` is 1. Note the sense is the opposite
of `ao()` (1 = occluded): `1 - materialOcclusion()` darkens like `ao()` does. In tests and
`shadetree eval`: `given occlusion = ...`.

Test vectors: red 0.2, strength 1 → 0.2; red 0.2, strength 0.5 → 0.6; strength 0 → 1.";

pub static MATERIAL_OCCLUSION: NodeDef = NodeDef {
    name: "materialOcclusion",
    aliases: &["occlusionTexture"],
    category: "context",
    summary: "the material's occlusion texture (1 open, 0 occluded)",
    doc: DOC,
    inputs: &[],
    variadic: None,
    outputs: &[Output {
        name: "out",
        ty: PortType::Fixed(Type::Float),
        doc: "1 + strength (red - 1); 1 without a texture",
    }],
    services: &[Service::Occlusion],
    context: true,
    build: |_: &BuildArgs| -> Result<Box<dyn Kernel>, BuildError> { Ok(Box::new(Occlusion)) },
};

struct Occlusion;

impl Kernel for Occlusion {
    fn eval(&self, f: &mut Frame<'_>) {
        let v = f.ctx().occlusion();
        f.set_float(0, v);
    }
}

#[cfg(test)]
mod tests {
    use crate::eval::GivenContext;
    use crate::nodes::testing::eval_in;

    #[test]
    fn reads_the_context_and_defaults_to_open() {
        let ctx = GivenContext {
            occlusion: 0.25,
            ..GivenContext::default()
        };
        assert_eq!(eval_in("materialOcclusion", &[], &ctx)[0].x, 0.25);
        let open = eval_in("materialOcclusion", &[], &GivenContext::default())[0].x;
        assert_eq!(open, 1.0);
    }
}
