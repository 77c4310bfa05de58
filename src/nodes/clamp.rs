//! `clamp(x, lo, hi)` and `saturate(x)`: MaterialX `clamp`, Maya `clamp` utility (per channel).
//! Reference text: [`CLAMP_DOC`], [`SATURATE_DOC`].

use super::ports::ports;
use super::{BuildArgs, BuildError, Default, NodeDef, Output, Port, PortType};
use crate::eval::{Frame, Kernel};
use crate::types::Type;
use glam::Vec4;

/// The reference shown by `shadetree nodes clamp`.
pub const CLAMP_DOC: &str = "\
Limits `x` to [`lo`, `hi`], component-wise (MaterialX `clamp`, Maya `clamp`; NODES.md §0).

Ports: `x` (float, vec2, vec3 or color, required), `lo` (same type, default 0),
`hi` (same type, default 1). Output `out`: the type of `x`.

    out = min(max(x, lo), hi)

So `lo > hi` gives `hi` (the formula's order, as GLSL and MaterialX).
Edge cases (shadetree choice): a NaN component of `x` gives `lo`. For vec2 inputs the footprint
of `x` passes through unchanged (clamping is not a change of scale).";

/// The reference shown by `shadetree nodes saturate`.
pub const SATURATE_DOC: &str = "\
Limits `x` to [0, 1], component-wise: `clamp(x, 0, 1)` (NODES.md §0 `sat`). Use it before a
ramp when the input can exceed 1 (two lights give a luminance above 1).

Port: `x` (float, vec2, vec3 or color, required). Output `out`: the type of `x`.
Edge cases: a NaN component gives 0; a vec2 footprint passes through.";

const G: PortType = PortType::Generic;
const OUT: &[Output] = &[Output {
    name: "out",
    ty: G,
    doc: "x limited to the range",
}];

ports! {
    /// The inputs of `clamp`.
    struct Clamp {
        X = Port::new("x", G, Default::Required, "the value to limit"),
        LO = Port::new("lo", G, Default::Float(0.0), "lower bound"),
        HI = Port::new("hi", G, Default::Float(1.0), "upper bound"),
    }
}

pub static CLAMP: NodeDef = NodeDef {
    name: "clamp",
    aliases: &[],
    category: "math",
    summary: "min(max(x, lo), hi), component-wise",
    doc: CLAMP_DOC,
    inputs: &Clamp::PORTS,
    variadic: None,
    outputs: OUT,
    services: &[],
    context: false,
    build: |args: &BuildArgs| -> Result<Box<dyn Kernel>, BuildError> {
        Ok(Box::new(ClampKernel {
            footprint: args.generic == Type::Vec2,
        }))
    },
};

pub static SATURATE: NodeDef = NodeDef {
    name: "saturate",
    aliases: &[],
    category: "math",
    summary: "clamp(x, 0, 1), component-wise",
    doc: SATURATE_DOC,
    inputs: &[Port::new("x", G, Default::Required, "the value to limit")],
    variadic: None,
    outputs: OUT,
    services: &[],
    context: false,
    build: |args: &BuildArgs| -> Result<Box<dyn Kernel>, BuildError> {
        Ok(Box::new(Saturate {
            footprint: args.generic == Type::Vec2,
        }))
    },
};

/// `clamp` of registers, NaN components of `x` giving `lo`.
#[inline]
pub fn clamp4(x: Vec4, lo: Vec4, hi: Vec4) -> Vec4 {
    Vec4::select(x.is_nan_mask(), lo, x.max(lo).min(hi))
}

/// Keeps `x`'s footprint lanes when the registers hold vec2s.
#[inline]
fn keep_footprint(footprint: bool, x: Vec4, mut r: Vec4) -> Vec4 {
    if footprint {
        r.z = x.z;
        r.w = x.w;
    }
    r
}

struct ClampKernel {
    footprint: bool,
}

impl Kernel for ClampKernel {
    fn eval(&self, f: &mut Frame<'_>) {
        let (x, lo, hi) = (f.get(Clamp::X), f.get(Clamp::LO), f.get(Clamp::HI));
        f.set(0, keep_footprint(self.footprint, x, clamp4(x, lo, hi)));
    }
}

struct Saturate {
    footprint: bool,
}

impl Kernel for Saturate {
    fn eval(&self, f: &mut Frame<'_>) {
        let x = f.get(0);
        let r = clamp4(x, Vec4::ZERO, Vec4::ONE);
        f.set(0, keep_footprint(self.footprint, x, r));
    }
}

#[cfg(test)]
mod tests {
    use crate::nodes::testing::run_regs;
    use crate::nodes::testing::{c, close, close3, eval, f};
    use crate::types::Type;
    use glam::{Vec3, Vec4};

    #[test]
    fn clamps_component_wise() {
        close(eval("clamp", &[f(1.5), f(0.0), f(1.0)])[0].x, 1.0, 0.0);
        close(eval("clamp", &[f(-0.5), f(0.0), f(1.0)])[0].x, 0.0, 0.0);
        close(eval("clamp", &[f(0.25), f(0.0), f(1.0)])[0].x, 0.25, 0.0);
        let r = eval("clamp", &[c(-1.0, 0.5, 2.0), f(0.1), f(0.9)]);
        close3(r[0], Vec3::new(0.1, 0.5, 0.9));
        let r = eval("saturate", &[c(-1.0, 0.5, 2.0)]);
        close3(r[0], Vec3::new(0.0, 0.5, 1.0));
    }

    #[test]
    fn per_channel_bounds() {
        let r = eval("clamp", &[f(0.5), c(0.0, 0.6, 0.0), c(0.4, 1.0, 1.0)]);
        close3(r[0], Vec3::new(0.4, 0.6, 0.5));
    }

    #[test]
    fn inverted_bounds_give_hi() {
        close(eval("clamp", &[f(0.5), f(0.8), f(0.2)])[0].x, 0.2, 0.0);
    }

    #[test]
    fn nan_gives_lo() {
        close(
            eval("clamp", &[f(f32::NAN), f(0.25), f(1.0)])[0].x,
            0.25,
            0.0,
        );
        close(eval("saturate", &[f(f32::NAN)])[0].x, 0.0, 0.0);
    }

    #[test]
    fn vec2_footprint_passes_through() {
        let x = Vec4::new(1.5, 0.5, 0.01, 0.02);
        let r = run_regs("saturate", &[x], &[None], Type::Vec2)[0];
        assert_eq!(r, Vec4::new(1.0, 0.5, 0.01, 0.02));
        let lo = Vec4::new(0.0, 0.6, 0.0, 0.0);
        let hi = Vec4::splat(1.0);
        let r = run_regs("clamp", &[x, lo, hi], &[None, None, None], Type::Vec2)[0];
        assert_eq!(r, Vec4::new(1.0, 0.6, 0.01, 0.02));
    }
}
