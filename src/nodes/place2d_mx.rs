//! `place2dMx` — MaterialX `place2d` (NODES.md §7): an affine uv transform about a pivot.
//! Reference: [`DOC`].

use super::place2d::box_footprint;
use super::ports::ports;
use super::{BuildArgs, BuildError, Default, NodeDef, Output, Port, PortType};
use crate::eval::{Frame, Kernel};
use crate::types::{Type, Value};
use glam::{Mat2, Vec2};

const DOC: &str = "\
MaterialX `place2d` (`ND_place2d_vector2`): scale, rotate and offset a texture coordinate
about a pivot, for graphs exchanged with MaterialX. The transform moves the *image*: scale
divides the coordinate and offset is subtracted.

    image(\"paper.png\", uv: place2dMx(scale: vec2(2, 2), rotate: 30, pivot: vec2(0.5, 0.5)))

**Ports.** `texcoord` vec2 (default: the surface uv with its footprint — shadetree choice;
MaterialX defaults to (0, 0)), `pivot` (0,0), `scale` (1,1), `rotate` degrees 0 (clockwise on
the coordinates), `offset` (0,0), `operationorder` (constant: `srt` default, or `trs`).
Output `out`.

With `R'(q, θ) = (q.x cosθ + q.y sinθ, -q.x sinθ + q.y cosθ)` (MaterialX
`mx_rotate_vector2`, clockwise):

- `srt`: `out = R'((t - pivot) / scale, rotate) - offset + pivot`
- `trs`: `out = R'((t - pivot) - offset, rotate) / scale + pivot`

A constant zero scale component is rejected when the graph is built; a scale computed at run
time that reaches zero gives a non-finite coordinate, which textures treat as outside the
frame (their default colour). The footprint is carried through the linear part as in
`place2d` (bounding box of the transformed footprint).";

const V2: PortType = PortType::Fixed(Type::Vec2);

ports! {
    /// The inputs of `place2dMx`.
    struct Place2dMx {
        TEXCOORD = Port::new(
            "texcoord",
            V2,
            Default::Context("uv"),
            "the coordinate to transform (default: the surface uv)",
        ),
        PIVOT = Port::new(
            "pivot",
            V2,
            Default::Vec2(0.0, 0.0),
            "centre of scale and rotation",
        ),
        SCALE = Port::new(
            "scale",
            V2,
            Default::Vec2(1.0, 1.0),
            "divides the coordinate (2 shows the image twice as large); never 0",
        ),
        ROTATE = Port::new(
            "rotate",
            PortType::Fixed(Type::Float),
            Default::Float(0.0),
            "degrees, clockwise on the coordinates",
        ),
        OFFSET = Port::new(
            "offset",
            V2,
            Default::Vec2(0.0, 0.0),
            "subtracted from the coordinate (moves the image by +offset)",
        ),
        OPERATIONORDER = Port::new(
            "operationorder",
            PortType::Enum(ORDERS),
            Default::Enum("srt"),
            "srt: scale, rotate, then offset; trs: offset, rotate, then scale",
        )
        .constant(),
    }
}

pub static PLACE2D_MX: NodeDef = NodeDef {
    name: "place2dMx",
    aliases: &[],
    category: "texture",
    summary: "MaterialX place2d: pivot, scale, clockwise rotate, offset; srt or trs order",
    doc: DOC,
    inputs: &Place2dMx::PORTS,
    variadic: None,
    outputs: &[Output {
        name: "out",
        ty: V2,
        doc: "the transformed coordinate with its footprint",
    }],
    services: &[],
    context: false,
    build,
};

const ORDERS: &[&str] = &["srt", "trs"];

fn build(args: &BuildArgs) -> Result<Box<dyn Kernel>, BuildError> {
    if let Some(Value::Vec2(s)) = args.consts[Place2dMx::SCALE] {
        if s.x == 0.0 || s.y == 0.0 {
            return Err(BuildError::at(
                Place2dMx::SCALE,
                format!(
                    "`scale` is ({}, {}): a zero component divides by zero",
                    s.x, s.y
                ),
            )
            .hint("use a small non-zero scale, e.g. 0.001, or leave the axis at 1"));
        }
    }
    let trs = match args.name(Place2dMx::OPERATIONORDER).unwrap_or("srt") {
        "srt" => false,
        "trs" => true,
        other => {
            return Err(BuildError::at(
                Place2dMx::OPERATIONORDER,
                format!("unknown operationorder `{other}`"),
            )
            .hint("use srt or trs"))
        }
    };
    Ok(Box::new(Place2dMxKernel { trs }))
}

struct Place2dMxKernel {
    /// Offset before rotation and scale (MaterialX operationorder 1).
    trs: bool,
}

impl Kernel for Place2dMxKernel {
    fn eval(&self, f: &mut Frame<'_>) {
        let r = f.get(Place2dMx::TEXCOORD);
        let (t, fp) = (Vec2::new(r.x, r.y), Vec2::new(r.z, r.w));
        let pivot = f.vec2(Place2dMx::PIVOT);
        let scale = f.vec2(Place2dMx::SCALE);
        // Clockwise rotation = counter-clockwise by -θ.
        let rot = Mat2::from_angle(-f.float(Place2dMx::ROTATE).to_radians());
        let offset = f.vec2(Place2dMx::OFFSET);
        let inv_scale = Mat2::from_diagonal(Vec2::ONE / scale);
        let (out, m) = if self.trs {
            (rot * (t - pivot - offset) / scale + pivot, inv_scale * rot)
        } else {
            (
                rot * ((t - pivot) / scale) - offset + pivot,
                rot * inv_scale,
            )
        };
        f.set_vec2(0, out, box_footprint(m, fp));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nodes::testing::{build_error, run_regs};
    use crate::nodes::testing::{e, eval, f};
    use glam::Vec4;

    fn v(x: f32, y: f32) -> Value {
        Value::Vec2(Vec2::new(x, y))
    }

    fn place(t: Vec2, pivot: Vec2, scale: Vec2, rotate: f32, offset: Vec2, order: &str) -> Vec2 {
        let out = eval(
            "place2dMx",
            &[
                Value::Vec2(t),
                Value::Vec2(pivot),
                Value::Vec2(scale),
                f(rotate),
                Value::Vec2(offset),
                e(order),
            ],
        )[0];
        Vec2::new(out.x, out.y)
    }

    #[track_caller]
    fn near(got: Vec2, want: (f32, f32)) {
        assert!(
            (got - Vec2::new(want.0, want.1)).abs().max_element() <= 1e-5,
            "{got} != {want:?}"
        );
    }

    const H: Vec2 = Vec2::splat(0.5);

    #[test]
    fn vectors() {
        near(
            place(H, Vec2::ZERO, Vec2::splat(2.0), 0.0, Vec2::ZERO, "srt"),
            (0.25, 0.25),
        );
        near(
            place(Vec2::new(1.0, 0.5), H, Vec2::ONE, 90.0, Vec2::ZERO, "srt"),
            (0.5, 0.0),
        );
        near(
            place(H, Vec2::ZERO, Vec2::ONE, 0.0, Vec2::new(0.1, 0.2), "srt"),
            (0.4, 0.3),
        );
        let (s, o) = (Vec2::splat(2.0), Vec2::splat(0.1));
        near(place(H, Vec2::ZERO, s, 0.0, o, "srt"), (0.15, 0.15));
        near(place(H, Vec2::ZERO, s, 0.0, o, "trs"), (0.2, 0.2));
    }

    #[test]
    fn trs_rotates_after_the_offset() {
        // trs: R'((1, 0.5) - (0.5, 0.5) - (0.25, 0), 90) = R'((0.25, 0), 90) = (0, -0.25).
        near(
            place(
                Vec2::new(1.0, 0.5),
                H,
                Vec2::ONE,
                90.0,
                Vec2::new(0.25, 0.0),
                "trs",
            ),
            (0.5, 0.25),
        );
        // srt: R'((0.5, 0), 90) - (0.25, 0) + pivot = (0, -0.5) + (0.25, 0.5).
        near(
            place(
                Vec2::new(1.0, 0.5),
                H,
                Vec2::ONE,
                90.0,
                Vec2::new(0.25, 0.0),
                "srt",
            ),
            (0.25, 0.0),
        );
    }

    #[test]
    fn zero_scale_and_bad_order_are_build_errors() {
        let ins = |scale: Value, order: &str| {
            vec![
                v(0.5, 0.5),
                v(0.0, 0.0),
                scale,
                f(0.0),
                v(0.0, 0.0),
                e(order),
            ]
        };
        assert_eq!(
            build_error("place2dMx", &ins(v(0.0, 1.0), "srt")).input,
            Some(2)
        );
        assert_eq!(
            build_error("place2dMx", &ins(v(1.0, 1.0), "rts")).input,
            Some(5)
        );
    }

    #[test]
    fn runtime_zero_scale_is_non_finite() {
        let regs = [
            Vec4::new(0.5, 0.5, 0.0, 0.0),
            Vec4::ZERO,
            Vec4::new(0.0, 1.0, 0.0, 0.0),
            Vec4::ZERO,
            Vec4::ZERO,
            Vec4::ZERO,
        ];
        let consts = [None, None, None, None, None, Some(e("srt"))];
        let out = run_regs("place2dMx", &regs, &consts, Type::Vec2)[0];
        assert!(!Vec2::new(out.x, out.y).is_finite());
    }

    #[test]
    fn footprint_is_divided_by_scale_and_rotated() {
        let regs = [
            Vec4::new(0.5, 0.5, 0.01, 0.02),
            Vec4::ZERO,
            Vec4::new(2.0, 4.0, 0.0, 0.0),
            Vec4::splat(90.0),
            Vec4::ZERO,
            Vec4::ZERO,
        ];
        let consts = [None, None, None, None, None, Some(e("srt"))];
        let out = run_regs("place2dMx", &regs, &consts, Type::Vec2)[0];
        // Scaled to (0.005, 0.005), then a quarter turn swaps the axes.
        assert!(
            (out.z - 0.005).abs() < 1e-7 && (out.w - 0.005).abs() < 1e-7,
            "{out}"
        );
        let consts = [None, None, None, None, None, Some(e("trs"))];
        let out = run_regs("place2dMx", &regs, &consts, Type::Vec2)[0];
        // Rotated first to (0.02, 0.01), then divided by (2, 4).
        assert!(
            (out.z - 0.01).abs() < 1e-7 && (out.w - 0.0025).abs() < 1e-7,
            "{out}"
        );
    }
}
