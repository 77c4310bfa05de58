//! `metallicRoughness()`: the material's metalness and roughness. Reference: [`DOC`].

use super::{BuildArgs, BuildError, NodeDef, Output, PortType};
use crate::eval::{Frame, Kernel, Service};
use crate::types::Type;

/// The reference shown by `shadetree nodes metallicRoughness`.
pub const DOC: &str = "\
The material's metalness and roughness (glTF `metallicFactor`, `roughnessFactor` and
`metallicRoughnessTexture`), for looks that draw metal differently from paint or keep
highlights off rough surfaces: `specular(exponent: 8) * (1 - metallicRoughness().roughness)`.
Outputs `metallic` and `roughness` (floats, 0 .. 1 for sane files). No ports.

    metallic  = metallicFactor  · texel.b       texel read linear (a data texture)
    roughness = roughnessFactor · texel.g

The texture's uv set and `KHR_texture_transform` apply; it is filtered with the uv footprint.
No texture: the factors alone (glTF's defaults are 1 and 1); no material: 1 and 1. In tests and
`shadetree eval`: `given metallic = ..., roughness = ...`.

Test vectors: factors (0.8, 0.5), texel (_, 0.4, 1) → metallic 0.8, roughness 0.2; factors
(0, 1), no texture → 0 and 1.";

pub static METALLIC_ROUGHNESS: NodeDef = NodeDef {
    name: "metallicRoughness",
    aliases: &[],
    category: "context",
    summary: "the material's metalness and roughness (factors x texture)",
    doc: DOC,
    inputs: &[],
    variadic: None,
    outputs: &[
        Output {
            name: "metallic",
            ty: PortType::Fixed(Type::Float),
            doc: "metalness: metallicFactor x blue",
        },
        Output {
            name: "roughness",
            ty: PortType::Fixed(Type::Float),
            doc: "roughness: roughnessFactor x green",
        },
    ],
    services: &[Service::Metallic, Service::Roughness],
    context: true,
    build: |_: &BuildArgs| -> Result<Box<dyn Kernel>, BuildError> {
        Ok(Box::new(MetallicRoughness))
    },
};

struct MetallicRoughness;

impl Kernel for MetallicRoughness {
    fn eval(&self, f: &mut Frame<'_>) {
        let ctx = f.ctx();
        let (m, r) = (ctx.metallic(), ctx.roughness());
        f.set_float(0, m);
        f.set_float(1, r);
    }
}

#[cfg(test)]
mod tests {
    use crate::eval::GivenContext;
    use crate::nodes::testing::eval_in;

    #[test]
    fn reads_both_outputs_from_the_context() {
        let ctx = GivenContext {
            metallic: 0.8,
            roughness: 0.2,
            ..GivenContext::default()
        };
        let out = eval_in("metallicRoughness", &[], &ctx);
        assert_eq!((out[0].x, out[1].x), (0.8, 0.2));
        let d = eval_in("metallicRoughness", &[], &GivenContext::default());
        assert_eq!((d[0].x, d[1].x), (1.0, 1.0));
    }
}
