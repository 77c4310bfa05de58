//! `materialNormal()` (alias `normalMap`): the material's normal-mapped shading normal, and
//! the graph-level switch that makes every normal-reading node see it. Reference: [`DOC`].

use super::{BuildArgs, BuildError, NodeDef, Output, PortType};
use crate::eval::{Frame, Kernel, Service};
use crate::types::Type;

/// The reference shown by `shadetree nodes materialNormal`.
pub const DOC: &str = "\
The shading normal bent by the material's normal texture (glTF `normalTexture`, tangent
space), in world space, face-forwarded. Output `out` (vec3, unit). No ports.

It is also the graph's switch for normal mapping: a graph that uses `materialNormal()` (so
that its value reaches an output) is shaded with the mapped normal EVERYWHERE — `luminance`,
`shadow`, `specular`, `facingRatio`, `normal`, `reflect` and outlines all see it. A graph
without it sees the interpolated vertex normal and pays nothing for the map. To switch a look
over to the map without using the normal itself, give it an output, for instance
`out vec3 mappedNormal = materialNormal()`.

    t  = (2 · texel.rgb − 1) · (scale, scale, 1)       texel read linear, scale = normalTexture.scale
    T' = normalize(T − N (N·T)),  B = w · (N × T')      T, w: the vertex tangent (xyz, sign)
    out = normalize(t.x T' + t.y B + t.z N)

`N` is the interpolated unit vertex normal, `T` the interpolated tangent: the file's TANGENT,
or MikkTSpace tangents generated at load from the positions, normals and the uv set the
normal texture reads (glTF asks for MikkTSpace). `B` points along +v of the texture. The
texture's `KHR_texture_transform` applies. Without a normal texture (or without that uv set)
`out` is the plain shading normal. In tests and `shadetree eval`: `given normalmap = vec3(...)`.

Test vectors (N = +Z, T = +X, w = 1): texel (1, 0.5, 1) at scale 1 → t = (1, 0, 1) →
(0.7071, 0, 0.7071); texel (0.5, 0.5, 1) → +Z; the same texel (1, 0.5, 1) at scale 0 → +Z.";

pub static MATERIAL_NORMAL: NodeDef = NodeDef {
    name: "materialNormal",
    aliases: &["normalMap"],
    category: "context",
    summary: "normal-mapped shading normal; using it shades the whole graph with it",
    doc: DOC,
    inputs: &[],
    variadic: None,
    outputs: &[Output {
        name: "out",
        ty: PortType::Fixed(Type::Vec3),
        doc: "unit normal, world space, bent by the material's normal texture",
    }],
    services: &[Service::NormalMap],
    context: true,
    build: |_: &BuildArgs| -> Result<Box<dyn Kernel>, BuildError> { Ok(Box::new(MaterialNormal)) },
};

struct MaterialNormal;

impl Kernel for MaterialNormal {
    fn eval(&self, f: &mut Frame<'_>) {
        let n = f.ctx().normalmap();
        f.set(0, n.extend(0.0));
    }
}

#[cfg(test)]
mod tests {
    use crate::eval::GivenContext;
    use crate::nodes::testing::{close3, eval_in};
    use glam::Vec3;

    #[test]
    fn reads_the_context_under_both_names() {
        let ctx = GivenContext {
            normalmap: Vec3::new(0.6, 0.0, 0.8),
            ..GivenContext::default()
        };
        close3(eval_in("materialNormal", &[], &ctx)[0], Vec3::new(0.6, 0.0, 0.8));
        close3(eval_in("normalMap", &[], &ctx)[0], Vec3::new(0.6, 0.0, 0.8));
    }
}
