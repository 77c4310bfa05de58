//! Arithmetic, comparison and logic operators, and the component-wise math functions.
//!
//! The operators of the language become these nodes (`a + b` is `add(a, b)`). They work
//! component-wise on float, vec2, vec3 and colour; a float operand broadcasts. Comparisons and
//! logic give 1.0 or 0.0 and compare the first component (the checker only lets floats in).
//! No clamping anywhere (NODES.md §1.6). Division by zero gives 0, not inf or NaN: a shading
//! parameter must stay finite (shadetree choice).

use super::{BuildArgs, BuildError, Default, NodeDef, Output, Port, PortType};
use crate::eval::{Frame, Kernel};
use crate::types::Type;
use glam::Vec4;

const G: PortType = PortType::Generic;
const F: PortType = PortType::Fixed(Type::Float);
const BINARY_IN: &[Port] = &[
    Port::new("a", G, Default::Required, "left operand"),
    Port::new("b", G, Default::Required, "right operand"),
];
const UNARY_IN: &[Port] = &[Port::new("x", G, Default::Required, "operand")];
const CMP_IN: &[Port] = &[
    Port::new("a", F, Default::Required, "left operand"),
    Port::new("b", F, Default::Required, "right operand"),
];
const G_OUT: &[Output] = &[Output {
    name: "out",
    ty: G,
    doc: "the result",
}];
const F_OUT: &[Output] = &[Output {
    name: "out",
    ty: F,
    doc: "1.0 if true, else 0.0",
}];

/// A component-wise function of the registers of its inputs.
struct Map<const N: usize>(fn([Vec4; N]) -> Vec4);

impl Kernel for Map<1> {
    fn eval(&self, f: &mut Frame<'_>) {
        let a = f.get(0);
        f.set(0, (self.0)([a]));
    }
}

impl Kernel for Map<2> {
    fn eval(&self, f: &mut Frame<'_>) {
        let (a, b) = (f.get(0), f.get(1));
        f.set(0, (self.0)([a, b]));
    }
}

impl Kernel for Map<3> {
    fn eval(&self, f: &mut Frame<'_>) {
        let (a, b, c) = (f.get(0), f.get(1), f.get(2));
        f.set(0, (self.0)([a, b, c]));
    }
}

fn truth(b: bool) -> Vec4 {
    Vec4::splat(if b { 1.0 } else { 0.0 })
}

/// `a / b` per component, 0 where `b` is 0.
pub fn safe_div(a: Vec4, b: Vec4) -> Vec4 {
    Vec4::select(b.cmpeq(Vec4::ZERO), Vec4::ZERO, a / b)
}

/// Defines a node whose kernel is a pure component-wise function.
macro_rules! map_node {
    ($id:ident, $name:literal, $summary:literal, $inputs:expr, $outputs:expr, $n:literal, $f:expr) => {
        pub static $id: NodeDef = NodeDef {
            name: $name,
            aliases: &[],
            category: "math",
            summary: $summary,
            doc: $summary,
            inputs: $inputs,
            variadic: None,
            outputs: $outputs,
            services: &[],
            context: false,
            build: |_: &BuildArgs| -> Result<Box<dyn Kernel>, BuildError> {
                Ok(Box::new(Map::<$n>($f)))
            },
        };
    };
}

map_node!(
    ADD,
    "add",
    "a + b, component-wise (the `+` operator)",
    BINARY_IN,
    G_OUT,
    2,
    |[a, b]| a + b
);
map_node!(
    SUB,
    "sub",
    "a - b, component-wise (the `-` operator)",
    BINARY_IN,
    G_OUT,
    2,
    |[a, b]| a - b
);
map_node!(
    MUL,
    "mul",
    "a * b, component-wise (the `*` operator)",
    BINARY_IN,
    G_OUT,
    2,
    |[a, b]| a * b
);
map_node!(
    DIV,
    "div",
    "a / b, component-wise; 0 where b is 0 (the `/` operator)",
    BINARY_IN,
    G_OUT,
    2,
    |[a, b]| safe_div(a, b)
);
map_node!(NEG, "neg", "-x (unary `-`)", UNARY_IN, G_OUT, 1, |[a]| -a);
map_node!(
    LT,
    "lt",
    "a < b (the `<` operator)",
    CMP_IN,
    F_OUT,
    2,
    |[a, b]| truth(a.x < b.x)
);
map_node!(
    LE,
    "le",
    "a <= b (the `<=` operator)",
    CMP_IN,
    F_OUT,
    2,
    |[a, b]| truth(a.x <= b.x)
);
map_node!(
    GT,
    "gt",
    "a > b (the `>` operator)",
    CMP_IN,
    F_OUT,
    2,
    |[a, b]| truth(a.x > b.x)
);
map_node!(
    GE,
    "ge",
    "a >= b (the `>=` operator)",
    CMP_IN,
    F_OUT,
    2,
    |[a, b]| truth(a.x >= b.x)
);
map_node!(
    EQ,
    "eq",
    "a == b (the `==` operator)",
    CMP_IN,
    F_OUT,
    2,
    |[a, b]| truth(a.x == b.x)
);
map_node!(
    NE,
    "ne",
    "a != b (the `!=` operator)",
    CMP_IN,
    F_OUT,
    2,
    |[a, b]| truth(a.x != b.x)
);
map_node!(
    AND,
    "and",
    "a && b: 1 if both are non-zero (the `&&` operator)",
    CMP_IN,
    F_OUT,
    2,
    |[a, b]| truth(a.x != 0.0 && b.x != 0.0)
);
map_node!(
    OR,
    "or",
    "a || b: 1 if either is non-zero (the `||` operator)",
    CMP_IN,
    F_OUT,
    2,
    |[a, b]| truth(a.x != 0.0 || b.x != 0.0)
);
map_node!(
    NOT,
    "not",
    "!x: 1 if x is 0 (unary `!`)",
    &[Port::new("x", F, Default::Required, "operand")],
    F_OUT,
    1,
    |[a]| truth(a.x == 0.0)
);
map_node!(
    MIN,
    "min",
    "the smaller of a and b, component-wise",
    BINARY_IN,
    G_OUT,
    2,
    |[a, b]| a.min(b)
);
map_node!(
    MAX,
    "max",
    "the larger of a and b, component-wise",
    BINARY_IN,
    G_OUT,
    2,
    |[a, b]| a.max(b)
);
map_node!(
    ABS,
    "abs",
    "|x|, component-wise",
    UNARY_IN,
    G_OUT,
    1,
    |[a]| a.abs()
);
map_node!(
    FLOOR,
    "floor",
    "the largest integer <= x, component-wise",
    UNARY_IN,
    G_OUT,
    1,
    |[a]| a.floor()
);
map_node!(
    FRACT,
    "fract",
    "x - floor(x), in [0, 1) (NODES.md fmod1)",
    UNARY_IN,
    G_OUT,
    1,
    |[a]| a - a.floor()
);
map_node!(
    SQRT,
    "sqrt",
    "square root, component-wise; 0 for negative x",
    UNARY_IN,
    G_OUT,
    1,
    |[a]| a.max(Vec4::ZERO).powf(0.5)
);
map_node!(
    POW,
    "pow",
    "a raised to b, component-wise; negative bases give 0",
    BINARY_IN,
    G_OUT,
    2,
    |[a, b]| {
        let a = a.max(Vec4::ZERO);
        Vec4::new(a.x.powf(b.x), a.y.powf(b.y), a.z.powf(b.z), a.w.powf(b.w))
    }
);
map_node!(
    MOD,
    "mod",
    "floored modulo a - b*floor(a/b) (NODES.md fmodp); 0 where b is 0",
    BINARY_IN,
    G_OUT,
    2,
    |[a, b]| { Vec4::select(b.cmpeq(Vec4::ZERO), Vec4::ZERO, a - b * (a / b).floor()) }
);
map_node!(SIN, "sin", "sine of x radians", UNARY_IN, G_OUT, 1, |[a]| {
    Vec4::new(a.x.sin(), a.y.sin(), a.z.sin(), a.w.sin())
});
map_node!(
    COS,
    "cos",
    "cosine of x radians",
    UNARY_IN,
    G_OUT,
    1,
    |[a]| Vec4::new(a.x.cos(), a.y.cos(), a.z.cos(), a.w.cos())
);

#[cfg(test)]
mod tests {
    use crate::nodes::testing::{c, close, eval, f};
    use glam::Vec3;

    #[test]
    fn arithmetic_broadcasts_floats() {
        close(eval("add", &[f(0.25), f(0.5)])[0].x, 0.75, 0.0);
        let r = eval("mul", &[c(1.0, 0.5, 0.25), f(2.0)])[0];
        assert_eq!(r.truncate(), Vec3::new(2.0, 1.0, 0.5));
        close(eval("sub", &[f(1.0), f(0.25)])[0].x, 0.75, 0.0);
        close(eval("neg", &[f(0.5)])[0].x, -0.5, 0.0);
    }

    #[test]
    fn division_by_zero_is_zero() {
        close(eval("div", &[f(1.0), f(0.0)])[0].x, 0.0, 0.0);
        close(eval("div", &[f(1.0), f(4.0)])[0].x, 0.25, 0.0);
        close(eval("mod", &[f(1.0), f(0.0)])[0].x, 0.0, 0.0);
    }

    #[test]
    fn nodes_md_helpers() {
        // NODES.md §0: fmod1(1.25) = 0.25, fmod1(-0.25) = 0.75, fmodp(2.1, 2.0) = 0.1
        close(eval("fract", &[f(1.25)])[0].x, 0.25, 1e-6);
        close(eval("fract", &[f(-0.25)])[0].x, 0.75, 1e-6);
        close(eval("mod", &[f(2.1), f(2.0)])[0].x, 0.1, 1e-5);
    }

    #[test]
    fn comparisons_and_logic() {
        assert_eq!(eval("lt", &[f(0.2), f(0.3)])[0].x, 1.0);
        assert_eq!(eval("ge", &[f(0.2), f(0.3)])[0].x, 0.0);
        assert_eq!(eval("eq", &[f(0.5), f(0.5)])[0].x, 1.0);
        assert_eq!(eval("ne", &[f(0.5), f(0.5)])[0].x, 0.0);
        assert_eq!(eval("and", &[f(1.0), f(0.0)])[0].x, 0.0);
        assert_eq!(eval("or", &[f(1.0), f(0.0)])[0].x, 1.0);
        assert_eq!(eval("not", &[f(0.0)])[0].x, 1.0);
        // NaN compares false everywhere, so a NaN parameter selects the "else" side.
        assert_eq!(eval("gt", &[f(f32::NAN), f(0.0)])[0].x, 0.0);
    }

    #[test]
    fn functions() {
        close(eval("pow", &[f(0.5), f(2.0)])[0].x, 0.25, 1e-7);
        close(eval("pow", &[f(-1.0), f(2.0)])[0].x, 0.0, 0.0);
        close(eval("sqrt", &[f(-4.0)])[0].x, 0.0, 0.0);
        close(eval("min", &[f(0.2), f(0.3)])[0].x, 0.2, 0.0);
        close(eval("max", &[f(0.2), f(0.3)])[0].x, 0.3, 0.0);
        close(eval("abs", &[f(-0.2)])[0].x, 0.2, 0.0);
        close(eval("floor", &[f(-0.2)])[0].x, -1.0, 0.0);
        close(eval("sin", &[f(0.0)])[0].x, 0.0, 0.0);
        close(eval("cos", &[f(0.0)])[0].x, 1.0, 0.0);
    }
}
