//! `lerp(a, b, t)` (alias `mix`): linear interpolation, MaterialX `mix` / Maya blendColors.
//! Reference text: [`DOC`].

use super::ports::ports;
use super::{BuildArgs, BuildError, Default, NodeDef, Output, Port, PortType};
use crate::eval::{Frame, Kernel};
use crate::types::Type;
use glam::Vec4;

/// The reference shown by `shadetree nodes lerp`.
pub const DOC: &str = "\
Linear interpolation between `a` and `b` (MaterialX `mix`, Maya `blendColors`; NODES.md §0, §5).

Ports: `a`, `b` (float, vec2, vec3 or color, required), `t` (float, required).
Output `out`: the type of `a` and `b`.

    out = a·(1 − t) + b·t        (component-wise, t NOT clamped)

`t = 0` gives exactly `a` and `t = 1` exactly `b` (this form, rather than `a + (b − a)·t`, keeps
the end points bit-exact, so `lerp(x, ink, outline())` is exactly `ink` on a line).
`t` outside [0, 1] extrapolates: `lerp(0, 1, 1.5) = 1.5`.

`a` and `b` are lazy: where `t` is exactly 0 only `a` is computed, where it is exactly 1 only
`b`. Layering a style as `lerp(base, dark, ao())`, `lerp(x, ink, outline())` therefore costs
the upper layer only where its parameter is non-zero (the chain rule of NODES.md §3.4).

Edge cases (shadetree choice): a NaN `t` is treated as 0 (gives `a`), as ramps treat a NaN
coordinate. For vec2 inputs the screen-space footprint is blended with the weights' magnitudes,
`|1 − t|·fa + |t|·fb`, so it never becomes negative.";

const G: PortType = PortType::Generic;

ports! {
    /// The inputs of `lerp`.
    struct Lerp {
        A = Port::new(
            "a",
            G,
            Default::Required,
            "value at t = 0 (not computed where t = 1)",
        )
        .lazy(),
        B = Port::new(
            "b",
            G,
            Default::Required,
            "value at t = 1 (not computed where t = 0)",
        )
        .lazy(),
        T = Port::new(
            "t",
            PortType::Fixed(Type::Float),
            Default::Required,
            "blend weight of b (not clamped; NaN reads as 0)",
        ),
    }
}

pub static LERP: NodeDef = NodeDef {
    name: "lerp",
    aliases: &["mix"],
    category: "math",
    summary: "a·(1 − t) + b·t, no clamping of t",
    doc: DOC,
    inputs: &Lerp::PORTS,
    variadic: None,
    outputs: &[Output {
        name: "out",
        ty: G,
        doc: "the blend",
    }],
    services: &[],
    context: false,
    build: |args: &BuildArgs| -> Result<Box<dyn Kernel>, BuildError> {
        Ok(Box::new(LerpKernel {
            footprint: args.generic == Type::Vec2,
        }))
    },
};

/// `lerp` of two registers; public so other nodes blend exactly like this one.
#[inline]
pub fn lerp4(a: Vec4, b: Vec4, t: f32) -> Vec4 {
    let t = if t.is_nan() { 0.0 } else { t };
    a * (1.0 - t) + b * t
}

struct LerpKernel {
    /// The zw lanes hold a vec2 footprint rather than values.
    footprint: bool,
}

impl Kernel for LerpKernel {
    fn eval(&self, f: &mut Frame<'_>) {
        let t = f.float(Lerp::T);
        let t = if t.is_nan() { 0.0 } else { t };
        // The end points copy one input whole (footprint included) without running the other.
        if t == 0.0 {
            let a = f.get(Lerp::A);
            return f.set(0, a);
        }
        if t == 1.0 {
            let b = f.get(Lerp::B);
            return f.set(0, b);
        }
        let (a, b) = (f.get(Lerp::A), f.get(Lerp::B));
        let mut r = lerp4(a, b, t);
        if self.footprint {
            r.z = (1.0 - t).abs() * a.z + t.abs() * b.z;
            r.w = (1.0 - t).abs() * a.w + t.abs() * b.w;
        }
        f.set(0, r);
    }
}

#[cfg(test)]
mod tests {
    use super::LERP;
    use crate::nodes::testing::{c, close, close3, counted, eval, f, run_regs, Input};
    use crate::types::Type;
    use glam::{Vec3, Vec4};

    #[test]
    fn nodes_md_vectors() {
        close(eval("lerp", &[f(0.2), f(0.6), f(0.25)])[0].x, 0.3, 1e-6);
        close(eval("lerp", &[f(0.0), f(1.0), f(1.5)])[0].x, 1.5, 0.0);
        close(eval("lerp", &[f(0.0), f(1.0), f(-0.5)])[0].x, -0.5, 0.0);
    }

    #[test]
    fn end_points_are_exact() {
        let (a, b) = (c(0.1, 0.7, 0.3), c(0.9, 0.2, 0.6));
        assert_eq!(
            eval("lerp", &[a.clone(), b.clone(), f(0.0)])[0].truncate(),
            Vec3::new(0.1, 0.7, 0.3)
        );
        assert_eq!(
            eval("lerp", &[a, b, f(1.0)])[0].truncate(),
            Vec3::new(0.9, 0.2, 0.6)
        );
    }

    #[test]
    fn colours_and_broadcast_floats() {
        let r = eval("mix", &[c(1.0, 0.0, 0.5), f(0.0), f(0.5)]);
        close3(r[0], Vec3::new(0.5, 0.0, 0.25));
    }

    #[test]
    fn nan_t_gives_a() {
        close(eval("lerp", &[f(0.2), f(0.6), f(f32::NAN)])[0].x, 0.2, 0.0);
    }

    /// Runs `lerp(A, B, t)` where A and B are counted lazy blocks; returns (result, runs of A,
    /// runs of B).
    fn lazy_lerp(t: f32) -> (f32, usize, usize) {
        let inputs = [
            Input::Counted(f(0.2)),
            Input::Counted(f(0.6)),
            Input::Reg(Vec4::splat(t)),
        ];
        let (out, runs) = counted(&LERP, &inputs, 0, Type::Float);
        (out[0].x, runs[0], runs[1])
    }

    #[test]
    fn only_the_needed_side_runs() {
        assert_eq!(lazy_lerp(0.0), (0.2, 1, 0));
        assert_eq!(lazy_lerp(1.0), (0.6, 0, 1));
        assert_eq!(lazy_lerp(f32::NAN), (0.2, 1, 0));
        let (r, na, nb) = lazy_lerp(0.25);
        close(r, 0.3, 1e-6);
        assert_eq!((na, nb), (1, 1));
    }

    #[test]
    fn vec2_footprint_blends_by_weight_magnitude() {
        let a = Vec4::new(0.0, 0.0, 0.01, 0.02);
        let b = Vec4::new(1.0, 2.0, 0.03, 0.04);
        let t = Vec4::splat(-1.0);
        let r = run_regs("lerp", &[a, b, t], &[None, None, None], Type::Vec2)[0];
        // values extrapolate: 2a - b; footprints: 2·fa + 1·fb
        close(r.x, -1.0, 0.0);
        close(r.y, -2.0, 0.0);
        close(r.z, 0.05, 1e-7);
        close(r.w, 0.08, 1e-7);
    }
}
