//! Component extraction: `split(c)` → `r, g, b`; `splitVec3(v)` → `x, y, z`;
//! `splitVec2(v)` → `x, y`. Reference texts: [`SPLIT_DOC`], [`SPLIT3_DOC`], [`SPLIT2_DOC`].
//!
//! Three nodes rather than one generic node, because an output has one name: a colour's
//! channels read `split(c).g`, a vector's components `splitVec3(normal()).y` (shadetree choice).

use super::{BuildArgs, BuildError, Default, NodeDef, Output, Port, PortType};
use crate::eval::{Frame, Kernel};
use crate::types::Type;

/// The reference shown by `shadetree nodes split`.
pub const SPLIT_DOC: &str = "\
The channels of a colour as floats (MaterialX `separate3`, Maya's `outColorR/G/B`).

Port: `c` (color, required; a vec3 is accepted). Outputs `r`, `g`, `b` (float):
`split(c).g` is the green channel. For vectors use `splitVec3` (`x, y, z`) or `splitVec2`.";

/// The reference shown by `shadetree nodes splitVec3`.
pub const SPLIT3_DOC: &str = "\
The components of a vec3 as floats (MaterialX `separate3`).

Port: `v` (vec3, required; a colour is accepted). Outputs `x`, `y`, `z` (float):
`splitVec3(normal()).y` is the world normal's up component.";

/// The reference shown by `shadetree nodes splitVec2`.
pub const SPLIT2_DOC: &str = "\
The components of a vec2 as floats (MaterialX `separate2`, Maya's `uCoord`/`vCoord`).

Port: `v` (vec2, required). Outputs `x`, `y` (float): `splitVec2(uv()).y` is the v coordinate.
The footprint is dropped (a float carries none).";

const F: PortType = PortType::Fixed(Type::Float);

/// Writes lane `i` of the input to output `i`, as a broadcast float.
struct Split<const N: usize>;

impl<const N: usize> Kernel for Split<N> {
    fn eval(&self, f: &mut Frame<'_>) {
        let v = f.get(0);
        for i in 0..N {
            f.set_float(i, v[i]);
        }
    }
}

fn split<const N: usize>(_: &BuildArgs) -> Result<Box<dyn Kernel>, BuildError> {
    Ok(Box::new(Split::<N>))
}

const fn out(name: &'static str, doc: &'static str) -> Output {
    Output { name, ty: F, doc }
}

pub static SPLIT: NodeDef = NodeDef {
    name: "split",
    aliases: &[],
    category: "value",
    summary: "the r, g, b channels of a colour",
    doc: SPLIT_DOC,
    inputs: &[Port::new(
        "c",
        PortType::Fixed(Type::Color),
        Default::Required,
        "the colour",
    )],
    variadic: None,
    outputs: &[
        out("r", "red channel"),
        out("g", "green channel"),
        out("b", "blue channel"),
    ],
    services: &[],
    context: false,
    build: split::<3>,
};

pub static SPLIT_VEC3: NodeDef = NodeDef {
    name: "splitVec3",
    aliases: &[],
    category: "value",
    summary: "the x, y, z components of a vec3",
    doc: SPLIT3_DOC,
    inputs: &[Port::new(
        "v",
        PortType::Fixed(Type::Vec3),
        Default::Required,
        "the vector",
    )],
    variadic: None,
    outputs: &[
        out("x", "first component"),
        out("y", "second component"),
        out("z", "third component"),
    ],
    services: &[],
    context: false,
    build: split::<3>,
};

pub static SPLIT_VEC2: NodeDef = NodeDef {
    name: "splitVec2",
    aliases: &[],
    category: "value",
    summary: "the x, y components of a vec2",
    doc: SPLIT2_DOC,
    inputs: &[Port::new(
        "v",
        PortType::Fixed(Type::Vec2),
        Default::Required,
        "the vector",
    )],
    variadic: None,
    outputs: &[
        out("x", "first component (u)"),
        out("y", "second component (v)"),
    ],
    services: &[],
    context: false,
    build: split::<2>,
};

#[cfg(test)]
mod tests {
    use crate::nodes::find;
    use crate::nodes::testing::{c, eval};
    use crate::types::Value;
    use glam::{Vec2, Vec3, Vec4};

    #[test]
    fn split_colour_channels_by_name() {
        let r = eval("split", &[c(0.1, 0.2, 0.3)]);
        let def = find("split").unwrap();
        assert_eq!(r[def.output("g").unwrap()], Vec4::splat(0.2));
        assert_eq!(
            r,
            vec![Vec4::splat(0.1), Vec4::splat(0.2), Vec4::splat(0.3)]
        );
    }

    #[test]
    fn split_vectors() {
        let r = eval("splitVec3", &[Value::Vec3(Vec3::new(-1.0, 2.0, 3.0))]);
        assert_eq!(
            r,
            vec![Vec4::splat(-1.0), Vec4::splat(2.0), Vec4::splat(3.0)]
        );
        let r = eval("splitVec2", &[Value::Vec2(Vec2::new(0.25, 0.75))]);
        assert_eq!(r, vec![Vec4::splat(0.25), Vec4::splat(0.75)]);
    }
}
