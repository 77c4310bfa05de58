//! `remap(x, inMin, inMax, outMin, outMax)`: linear range mapping, MaterialX `remap`, Maya
//! `setRange` without its clamp. Reference text: [`DOC`].

use super::ports::ports;
use super::{BuildArgs, BuildError, Default, NodeDef, Output, Port, PortType};
use crate::eval::{Frame, Kernel};
use crate::types::Type;
use glam::Vec4;

/// The reference shown by `shadetree nodes remap`.
pub const DOC: &str = "\
Maps `x` linearly from [`inMin`, `inMax`] to [`outMin`, `outMax`], component-wise
(MaterialX `remap`; Maya `setRange` clamps, this does not — add `clamp` for that).

Ports: `x` (float, vec2, vec3 or color, required); `inMin`, `inMax`, `outMin`, `outMax`
(same type, defaults 0, 1, 0, 1). Output `out`: their type.

    out = outMin + (x − inMin) / (inMax − inMin) · (outMax − outMin)      (not clamped)

Edge cases (shadetree choice): where `inMin == inMax` the input range is empty and the result is
`outMin` (the `0/0 := 0` rule of the division operator); a NaN component of `x` gives `outMin`.
For vec2 inputs (uv remapping) the footprint of `x` is scaled by
`|(outMax − outMin) / (inMax − inMin)|` per axis, like place2d scales it.";

const G: PortType = PortType::Generic;

ports! {
    /// The inputs of `remap`.
    struct Remap {
        X = Port::new("x", G, Default::Required, "the value to map"),
        IN_MIN = Port::new(
            "inMin",
            G,
            Default::Float(0.0),
            "input value that maps to outMin",
        ),
        IN_MAX = Port::new(
            "inMax",
            G,
            Default::Float(1.0),
            "input value that maps to outMax",
        ),
        OUT_MIN = Port::new("outMin", G, Default::Float(0.0), "output at x = inMin"),
        OUT_MAX = Port::new("outMax", G, Default::Float(1.0), "output at x = inMax"),
    }
}

pub static REMAP: NodeDef = NodeDef {
    name: "remap",
    aliases: &[],
    category: "math",
    summary: "map x from [inMin, inMax] to [outMin, outMax], unclamped",
    doc: DOC,
    inputs: &Remap::PORTS,
    variadic: None,
    outputs: &[Output {
        name: "out",
        ty: G,
        doc: "the mapped value",
    }],
    services: &[],
    context: false,
    build: |args: &BuildArgs| -> Result<Box<dyn Kernel>, BuildError> {
        Ok(Box::new(RemapKernel {
            footprint: args.generic == Type::Vec2,
        }))
    },
};

/// The slope `(outMax − outMin) / (inMax − inMin)` per lane, 0 where the input range is empty.
#[inline]
fn slope(in_min: Vec4, in_max: Vec4, out_min: Vec4, out_max: Vec4) -> Vec4 {
    let span = in_max - in_min;
    Vec4::select(
        span.cmpeq(Vec4::ZERO),
        Vec4::ZERO,
        (out_max - out_min) / span,
    )
}

struct RemapKernel {
    footprint: bool,
}

impl Kernel for RemapKernel {
    fn eval(&self, f: &mut Frame<'_>) {
        let x = f.get(Remap::X);
        let (in_min, in_max, out_min, out_max) = (
            f.get(Remap::IN_MIN),
            f.get(Remap::IN_MAX),
            f.get(Remap::OUT_MIN),
            f.get(Remap::OUT_MAX),
        );
        let k = slope(in_min, in_max, out_min, out_max);
        let mapped = out_min + (x - in_min) * k;
        let mut r = Vec4::select(x.is_nan_mask(), out_min, mapped);
        if self.footprint {
            r.z = x.z * k.x.abs();
            r.w = x.w * k.y.abs();
        }
        f.set(0, r);
    }
}

#[cfg(test)]
mod tests {
    use crate::nodes::testing::run_regs;
    use crate::nodes::testing::{c, close, close3, eval, f};
    use crate::types::Type;
    use glam::{Vec3, Vec4};

    fn remap(x: f32, a: f32, b: f32, c: f32, d: f32) -> f32 {
        eval("remap", &[f(x), f(a), f(b), f(c), f(d)])[0].x
    }

    #[test]
    fn maps_linearly_without_clamping() {
        close(remap(0.5, 0.0, 1.0, 2.0, 4.0), 3.0, 1e-6);
        close(remap(0.25, 0.2, 0.3, 0.0, 1.0), 0.5, 1e-5);
        close(remap(2.0, 0.0, 1.0, 0.0, 10.0), 20.0, 1e-5);
        // reversed output range inverts
        close(remap(0.25, 0.0, 1.0, 1.0, 0.0), 0.75, 1e-6);
    }

    #[test]
    fn empty_input_range_gives_out_min() {
        close(remap(0.7, 0.5, 0.5, 0.2, 0.9), 0.2, 0.0);
    }

    #[test]
    fn nan_gives_out_min() {
        close(remap(f32::NAN, 0.0, 1.0, 0.3, 0.9), 0.3, 0.0);
    }

    #[test]
    fn colour_component_wise() {
        let r = eval(
            "remap",
            &[c(0.0, 0.5, 1.0), f(0.0), f(1.0), f(1.0), c(3.0, 3.0, 5.0)],
        );
        close3(r[0], Vec3::new(1.0, 2.0, 5.0));
    }

    #[test]
    fn vec2_footprint_scales_with_the_slope() {
        let x = Vec4::new(0.5, 0.5, 0.01, 0.02);
        let r = run_regs(
            "remap",
            &[
                x,
                Vec4::ZERO,
                Vec4::ONE,
                Vec4::ZERO,
                Vec4::new(4.0, -2.0, 0.0, 0.0),
            ],
            &[None, None, None, None, None],
            Type::Vec2,
        )[0];
        close(r.x, 2.0, 1e-6);
        close(r.y, -1.0, 1e-6);
        close(r.z, 0.04, 1e-7);
        close(r.w, 0.04, 1e-7);
    }
}
