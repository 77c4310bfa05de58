//! `smoothstep(lo, hi, x)`: Hermite step, MaterialX `smoothstep`. Reference text: [`DOC`].

use super::ports::ports;
use super::{BuildArgs, BuildError, Default, NodeDef, Output, Port, PortType};
use crate::eval::{Frame, Kernel};
use crate::types::Type;
use glam::Vec4;

/// The reference shown by `shadetree nodes smoothstep`.
pub const DOC: &str = "\
Smooth Hermite step from 0 at `lo` to 1 at `hi`, component-wise (MaterialX `smoothstep`;
NODES.md §0, §14).

Ports: `lo`, `hi`, `x` (float, vec2, vec3 or color; `lo` default 0, `hi` default 1, `x`
required). Output `out`: their type.

    out = 0                      if x <= lo
        = 1                      else if x >= hi
        = t·t·(3 − 2t)           with t = (x − lo) / (hi − lo) otherwise

The two comparisons come first (as MaterialX `mx_smoothstep_float`), so `lo == hi` is a hard
step that is 0 up to and including the edge and 1 above it, with no division by zero; and
`lo > hi` is the same hard step at `lo` (never a reversed curve).
Test vector: `smoothstep(0, 1, 0.25) = 0.15625`. The facing-ratio outline of NODES.md §14 is
`smoothstep(θ − w, θ + w, facingRatio())`.

Edge cases (shadetree choice): a NaN component of `x` gives 0. For vec2 inputs the footprint of
`x` passes through unchanged.";

const G: PortType = PortType::Generic;

ports! {
    /// The inputs of `smoothstep`.
    struct Smoothstep {
        LO = Port::new(
            "lo",
            G,
            Default::Float(0.0),
            "edge where the output leaves 0",
        ),
        HI = Port::new(
            "hi",
            G,
            Default::Float(1.0),
            "edge where the output reaches 1",
        ),
        X = Port::new("x", G, Default::Required, "the value to step"),
    }
}

pub static SMOOTHSTEP: NodeDef = NodeDef {
    name: "smoothstep",
    aliases: &[],
    category: "math",
    summary: "Hermite step from 0 at lo to 1 at hi",
    doc: DOC,
    inputs: &Smoothstep::PORTS,
    variadic: None,
    outputs: &[Output {
        name: "out",
        ty: G,
        doc: "the step, in [0, 1]",
    }],
    services: &[],
    context: false,
    build: |args: &BuildArgs| -> Result<Box<dyn Kernel>, BuildError> {
        Ok(Box::new(SmoothstepKernel {
            footprint: args.generic == Type::Vec2,
        }))
    },
};

/// NODES.md §0 `smoothstep` of one component.
#[inline]
pub fn smoothstep(lo: f32, hi: f32, x: f32) -> f32 {
    if x.is_nan() || x <= lo {
        0.0
    } else if x >= hi {
        1.0
    } else {
        let t = (x - lo) / (hi - lo);
        t * t * (3.0 - 2.0 * t)
    }
}

struct SmoothstepKernel {
    footprint: bool,
}

impl Kernel for SmoothstepKernel {
    fn eval(&self, f: &mut Frame<'_>) {
        let (lo, hi, x) = (
            f.get(Smoothstep::LO),
            f.get(Smoothstep::HI),
            f.get(Smoothstep::X),
        );
        let s = |i: usize| smoothstep(lo[i], hi[i], x[i]);
        let r = if self.footprint {
            Vec4::new(s(0), s(1), x.z, x.w)
        } else {
            Vec4::new(s(0), s(1), s(2), s(3))
        };
        f.set(0, r);
    }
}

#[cfg(test)]
mod tests {
    use crate::nodes::testing::run_regs;
    use crate::nodes::testing::{c, close, close3, eval, f};
    use crate::types::Type;
    use glam::{Vec3, Vec4};

    fn ss(lo: f32, hi: f32, x: f32) -> f32 {
        eval("smoothstep", &[f(lo), f(hi), f(x)])[0].x
    }

    #[test]
    fn nodes_md_vectors() {
        close(ss(0.0, 1.0, 0.25), 0.15625, 1e-7);
        // §14: θ = 0.3, w = 0.1
        close(ss(0.2, 0.4, 0.3), 0.5, 1e-6);
        close(ss(0.2, 0.4, 0.25), 0.15625, 1e-5);
    }

    #[test]
    fn outside_the_edges() {
        close(ss(0.0, 1.0, -1.0), 0.0, 0.0);
        close(ss(0.0, 1.0, 0.0), 0.0, 0.0);
        close(ss(0.0, 1.0, 1.0), 1.0, 0.0);
        close(ss(0.0, 1.0, 7.0), 1.0, 0.0);
    }

    #[test]
    fn equal_edges_are_a_hard_step() {
        close(ss(0.5, 0.5, 0.5), 0.0, 0.0);
        close(ss(0.5, 0.5, 0.50001), 1.0, 0.0);
        close(ss(0.5, 0.5, 0.4), 0.0, 0.0);
    }

    #[test]
    fn reversed_edges_never_divide() {
        close(ss(1.0, 0.0, 0.5), 0.0, 0.0);
        close(ss(1.0, 0.0, 2.0), 1.0, 0.0);
    }

    #[test]
    fn nan_gives_zero() {
        close(ss(0.0, 1.0, f32::NAN), 0.0, 0.0);
    }

    #[test]
    fn colour_component_wise() {
        let r = eval("smoothstep", &[f(0.0), f(1.0), c(0.25, 0.5, 2.0)]);
        close3(r[0], Vec3::new(0.15625, 0.5, 1.0));
    }

    #[test]
    fn vec2_footprint_passes_through() {
        let x = Vec4::new(0.25, 0.5, 0.01, 0.02);
        let r = run_regs(
            "smoothstep",
            &[Vec4::ZERO, Vec4::ONE, x],
            &[None, None, None],
            Type::Vec2,
        )[0];
        close(r.x, 0.15625, 1e-7);
        close(r.y, 0.5, 1e-7);
        assert_eq!((r.z, r.w), (0.01, 0.02));
    }
}
