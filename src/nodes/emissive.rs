//! `emissive()`: the material's emitted colour. Reference: [`DOC`].

use super::{BuildArgs, BuildError, NodeDef, Output, PortType};
use crate::eval::{Frame, Kernel, Service};
use crate::types::Type;

/// The reference shown by `shadetree nodes emissive`.
pub const DOC: &str = "\
The material's emissive colour (glTF `emissiveFactor` times `emissiveTexture`): the light a
surface gives off by itself, for glowing windows, screens and lamps that a look keeps bright
whatever the lighting: `Ci = base + emissive()`. Output `out` (color, linear). No ports.

    out = emissiveFactor · texel.rgb          texel decoded from sRGB (a colour texture)

The texture's uv set and `KHR_texture_transform` apply; it is filtered with the uv footprint.
No texture: the factor alone; no material, or the glTF default factor: black. In tests and
`shadetree eval`: `given emissive = rgb(...)`.

Test vectors: factor (1, 0.5, 0), no texture → (1, 0.5, 0); factor (1, 1, 1), texel sRGB
#808080 → 0.2159 per channel; factor (0, 0, 0) → black whatever the texture.";

pub static EMISSIVE: NodeDef = NodeDef {
    name: "emissive",
    aliases: &["emissiveColor"],
    category: "context",
    summary: "the material's emissive colour (factor x texture)",
    doc: DOC,
    inputs: &[],
    variadic: None,
    outputs: &[Output {
        name: "out",
        ty: PortType::Fixed(Type::Color),
        doc: "emitted colour, linear",
    }],
    services: &[Service::Emissive],
    context: true,
    build: |_: &BuildArgs| -> Result<Box<dyn Kernel>, BuildError> { Ok(Box::new(Emissive)) },
};

struct Emissive;

impl Kernel for Emissive {
    fn eval(&self, f: &mut Frame<'_>) {
        let c = f.ctx().emissive();
        f.set_color(0, c);
    }
}

#[cfg(test)]
mod tests {
    use crate::eval::GivenContext;
    use crate::nodes::testing::{close3, eval_in};
    use glam::Vec3;

    #[test]
    fn reads_the_context_and_defaults_to_black() {
        let ctx = GivenContext {
            emissive: Vec3::new(1.0, 0.5, 0.0),
            ..GivenContext::default()
        };
        close3(eval_in("emissive", &[], &ctx)[0], Vec3::new(1.0, 0.5, 0.0));
        close3(eval_in("emissive", &[], &GivenContext::default())[0], Vec3::ZERO);
    }
}
