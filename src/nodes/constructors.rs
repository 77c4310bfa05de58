//! Value constructors: `rgb(r, g, b)`, `vec2(x, y)`, `vec3(x, y, z)` and `constant(value)`.
//! Reference texts: [`RGB_DOC`], [`VEC2_DOC`], [`VEC3_DOC`], [`CONSTANT_DOC`].

use super::{BuildArgs, BuildError, Default, NodeDef, Output, Port, PortType};
use crate::eval::{Frame, Kernel};
use crate::types::Type;
use glam::Vec4;

/// The reference shown by `shadetree nodes rgb`.
pub const RGB_DOC: &str = "\
A colour from three LINEAR channels: `rgb(0.5, 0.5, 0.5)` is scene-linear mid grey (it displays
as sRGB #bcbcbc). Unlike a `#rrggbb` literal, nothing is decoded: what you write is what the
node math sees, which makes hand-computed test expectations easy.

Ports: `r`, `g`, `b` (float, required; not clamped). Output `out` (color).";

/// The reference shown by `shadetree nodes vec2`.
pub const VEC2_DOC: &str = "\
A 2D vector (a uv coordinate) from two floats.

Ports: `x`, `y` (float, required). Output `out` (vec2).
A constructed vec2 has no screen-space footprint (zero: textures sampled at it are not
pre-filtered); transform `uv()` with `place2d` or `remap` instead where filtering matters.";

/// The reference shown by `shadetree nodes vec3`.
pub const VEC3_DOC: &str = "\
A 3D vector (a point or direction) from three floats.

Ports: `x`, `y`, `z` (float, required). Output `out` (vec3).";

/// The reference shown by `shadetree nodes constant`.
pub const CONSTANT_DOC: &str = "\
The identity: outputs its input unchanged (MaterialX `constant`). It gives a value a node of its
own, so a preset can expose a literal as a named node, and a test can probe it.

Port: `value` (float, vec2, vec3 or color, required). Output `out`: the same type (a vec2's
footprint included).";

const F: PortType = PortType::Fixed(Type::Float);

/// Packs the inputs into the lanes of one register, in order; unused lanes are 0.
struct Pack<const N: usize>;

impl<const N: usize> Kernel for Pack<N> {
    fn eval(&self, f: &mut Frame<'_>) {
        let mut r = Vec4::ZERO;
        for i in 0..N {
            r[i] = f.float(i);
        }
        f.set(0, r);
    }
}

fn pack<const N: usize>(_: &BuildArgs) -> Result<Box<dyn Kernel>, BuildError> {
    Ok(Box::new(Pack::<N>))
}

pub static RGB: NodeDef = NodeDef {
    name: "rgb",
    aliases: &[],
    category: "value",
    summary: "a colour from linear r, g, b",
    doc: RGB_DOC,
    inputs: &[
        Port::new("r", F, Default::Required, "linear red"),
        Port::new("g", F, Default::Required, "linear green"),
        Port::new("b", F, Default::Required, "linear blue"),
    ],
    variadic: None,
    outputs: &[Output {
        name: "out",
        ty: PortType::Fixed(Type::Color),
        doc: "the colour",
    }],
    services: &[],
    context: false,
    build: pack::<3>,
};

pub static VEC2: NodeDef = NodeDef {
    name: "vec2",
    aliases: &[],
    category: "value",
    summary: "a vec2 from x, y (no footprint)",
    doc: VEC2_DOC,
    inputs: &[
        Port::new("x", F, Default::Required, "first component (u)"),
        Port::new("y", F, Default::Required, "second component (v)"),
    ],
    variadic: None,
    outputs: &[Output {
        name: "out",
        ty: PortType::Fixed(Type::Vec2),
        doc: "the vector, footprint zero",
    }],
    services: &[],
    context: false,
    build: pack::<2>,
};

pub static VEC3: NodeDef = NodeDef {
    name: "vec3",
    aliases: &[],
    category: "value",
    summary: "a vec3 from x, y, z",
    doc: VEC3_DOC,
    inputs: &[
        Port::new("x", F, Default::Required, "first component"),
        Port::new("y", F, Default::Required, "second component"),
        Port::new("z", F, Default::Required, "third component"),
    ],
    variadic: None,
    outputs: &[Output {
        name: "out",
        ty: PortType::Fixed(Type::Vec3),
        doc: "the vector",
    }],
    services: &[],
    context: false,
    build: pack::<3>,
};

struct Identity;

impl Kernel for Identity {
    fn eval(&self, f: &mut Frame<'_>) {
        let v = f.get(0);
        f.set(0, v);
    }
}

pub static CONSTANT: NodeDef = NodeDef {
    name: "constant",
    aliases: &[],
    category: "value",
    summary: "outputs its input unchanged (names a value)",
    doc: CONSTANT_DOC,
    inputs: &[Port::new(
        "value",
        PortType::Generic,
        Default::Required,
        "the value to pass on",
    )],
    variadic: None,
    outputs: &[Output {
        name: "out",
        ty: PortType::Generic,
        doc: "the same value",
    }],
    services: &[],
    context: false,
    build: |_: &BuildArgs| -> Result<Box<dyn Kernel>, BuildError> { Ok(Box::new(Identity)) },
};

#[cfg(test)]
mod tests {
    use crate::nodes::testing::run_regs;
    use crate::nodes::testing::{c, eval, f};
    use crate::types::Type;
    use glam::Vec4;

    #[test]
    fn constructors_pack_in_order() {
        assert_eq!(
            eval("rgb", &[f(0.1), f(0.2), f(0.3)])[0],
            Vec4::new(0.1, 0.2, 0.3, 0.0)
        );
        assert_eq!(
            eval("vec3", &[f(-1.0), f(2.0), f(3.5)])[0],
            Vec4::new(-1.0, 2.0, 3.5, 0.0)
        );
        // vec2: zero footprint in zw
        assert_eq!(
            eval("vec2", &[f(0.25), f(0.75)])[0],
            Vec4::new(0.25, 0.75, 0.0, 0.0)
        );
    }

    #[test]
    fn rgb_is_not_decoded_or_clamped() {
        assert_eq!(
            eval("rgb", &[f(0.5), f(1.5), f(-0.25)])[0],
            Vec4::new(0.5, 1.5, -0.25, 0.0)
        );
    }

    #[test]
    fn constant_is_the_identity() {
        assert_eq!(eval("constant", &[f(0.3)])[0], Vec4::splat(0.3));
        assert_eq!(
            eval("constant", &[c(0.1, 0.2, 0.3)])[0],
            Vec4::new(0.1, 0.2, 0.3, 0.0)
        );
        let uv = Vec4::new(0.5, 0.25, 0.01, 0.02);
        assert_eq!(run_regs("constant", &[uv], &[None], Type::Vec2)[0], uv);
    }
}
