//! `uvRamp` — Maya's ramp texture read through a uv coordinate and a ramp `type`
//! (NODES.md §2.1). Reference: [`DOC`]. The lookup itself is `ramp`'s ([`super::lookup::Lookup`]).

use super::balance::{Balance, BalancePorts};
use super::lookup::{unit, weighted_sum, Lookup, ENTRIES, INTERPOLATION, OUTPUTS};
use super::ports::ports;
use super::{BuildArgs, BuildError, Default, NodeDef, Port, PortType};
use crate::eval::{Frame, Kernel};
use crate::math::lum_maya;
use crate::types::Type;
use glam::{Vec3, Vec4};
use std::f32::consts::{SQRT_2, TAU};

const DOC: &str = "\
Maya `ramp` as a 2D texture: the uv coordinate is collapsed to the ramp parameter by `type`,
then looked up exactly like `ramp` (same stops block, interpolation modes, laziness and
colour balance; see `shadetree nodes ramp`). Use `ramp(t)` to drive a ramp by a shading
parameter; use `uvRamp` for gradients laid out on the surface.

    uvRamp(type: circular, interpolation: smooth) { 0.0: #ffffff, 1.0: #203040 }

**Ports.** `uv` vec2 (default: the surface uv), `type` (constant, default `v`),
`interpolation` (default `linear`), `defaultColor` (0.5, 0.5, 0.5), and the colour balance
ports of `ramp`.

| type | ramp parameter / colour |
|---|---|
| `v` | t = v |
| `u` | t = u |
| `diagonal` | t = (u + v) / 2 |
| `radial` | t = atan2(u - 0.5, v - 0.5) / 2pi + 0.5; 0 at the centre |
| `circular` | t = sqrt(2) hypot(u - 0.5, v - 0.5): 0 at the centre, 1 at the corners |
| `box` | t = 2 max(abs(u - 0.5), abs(v - 0.5)) (shadetree choice: centred) |
| `uv` | C = R(2 abs(u - 0.5)) * R(2 abs(v - 0.5)), per channel |
| `fourCorner` | C = E0 (1-u)(1-v) + E1 u(1-v) + E2 (1-u)v + E3 uv over the first four stops by position, u and v clamped to [0, 1] (shadetree choice: the bilinear Barycentric form; with fewer than four stops the last repeats) |
| `tartan` | C = (R(2 abs(v - 0.5)) + R(2 abs(u - 0.5))) / 2 |

`R` clamps its parameter to [0, 1]. A non-finite uv (place2d's outside-the-frame marker)
gives `defaultColor` with alpha lumMaya(defaultColor), without colour balance. Each stop is
computed at most once per hit, also for `uv` and `tartan`, which look up twice.";

/// The type names, in Maya's enum order.
const TYPES: &[&str] = &[
    "v",
    "u",
    "diagonal",
    "radial",
    "circular",
    "box",
    "uv",
    "fourCorner",
    "tartan",
];

ports! {
    /// The fixed inputs of `uvRamp`; the stops follow.
    struct UvRamp {
        UV = Port::new(
            "uv",
            PortType::Fixed(Type::Vec2),
            Default::Context("uv"),
            "the coordinate; the surface uv unless connected",
        ),
        TYPE = Port::new(
            "type",
            PortType::Enum(TYPES),
            Default::Enum("v"),
            "how uv becomes the ramp parameter",
        )
        .constant(),
        INTERPOLATION = INTERPOLATION,
        DEFAULT_COLOR = Port::new(
            "defaultColor",
            PortType::Fixed(Type::Color),
            Default::Color(0.5, 0.5, 0.5),
            "the colour outside the texture frame (non-finite uv)",
        ),
        BALANCE: BalancePorts,
    }
}

pub static UV_RAMP: NodeDef = NodeDef {
    name: "uvRamp",
    aliases: &[],
    category: "texture",
    summary:
        "Maya ramp texture over uv: v, u, diagonal, radial, circular, box, uv, fourCorner, tartan",
    doc: DOC,
    inputs: &UvRamp::PORTS,
    variadic: Some(ENTRIES),
    outputs: OUTPUTS,
    services: &[],
    context: false,
    build,
};

#[derive(Clone, Copy, Debug)]
enum RampType {
    /// One lookup at a parameter computed from (u, v).
    Param(fn(f32, f32) -> f32),
    Uv,
    FourCorner,
    Tartan,
}

fn ramp_type(name: &str) -> Option<RampType> {
    Some(match name {
        "v" => RampType::Param(|_, v| v),
        "u" => RampType::Param(|u, _| u),
        "diagonal" => RampType::Param(|u, v| (u + v) / 2.0),
        "radial" => RampType::Param(|u, v| {
            if u == 0.5 && v == 0.5 {
                0.0
            } else {
                (u - 0.5).atan2(v - 0.5) / TAU + 0.5
            }
        }),
        "circular" => RampType::Param(|u, v| SQRT_2 * (u - 0.5).hypot(v - 0.5)),
        "box" => RampType::Param(|u, v| 2.0 * (u - 0.5).abs().max((v - 0.5).abs())),
        "uv" => RampType::Uv,
        "fourCorner" => RampType::FourCorner,
        "tartan" => RampType::Tartan,
        _ => return None,
    })
}

fn build(args: &BuildArgs) -> Result<Box<dyn Kernel>, BuildError> {
    let name = args.name(UvRamp::TYPE).unwrap_or("v");
    let ty = ramp_type(name).ok_or_else(|| {
        BuildError::at(UvRamp::TYPE, format!("unknown ramp type `{name}`"))
            .hint(format!("use one of: {}", TYPES.join(", ")))
    })?;
    Ok(Box::new(UvRampKernel {
        ty,
        lookup: Lookup::build(args, UvRamp::COUNT, UvRamp::INTERPOLATION)?,
        balance: Balance::build(args, UvRamp::BALANCE, true)?,
    }))
}

struct UvRampKernel {
    ty: RampType,
    lookup: Lookup,
    balance: Balance,
}

/// Remembers the stops already computed in this hit, so two lookups share them. Two lookups
/// need at most eight stops.
struct Memo<'f, 'a> {
    f: &'f mut Frame<'a>,
    keys: [usize; 8],
    vals: [Vec4; 8],
    len: usize,
}

impl<'f, 'a> Memo<'f, 'a> {
    fn new(f: &'f mut Frame<'a>) -> Self {
        Memo {
            f,
            keys: [0; 8],
            vals: [Vec4::ZERO; 8],
            len: 0,
        }
    }

    fn get(&mut self, i: usize) -> Vec4 {
        if let Some(j) = self.keys[..self.len].iter().position(|&k| k == i) {
            return self.vals[j];
        }
        let v = self.f.get(i);
        if self.len < self.keys.len() {
            self.keys[self.len] = i;
            self.vals[self.len] = v;
            self.len += 1;
        }
        v
    }
}

impl UvRampKernel {
    fn color(&self, f: &mut Frame<'_>, u: f32, v: f32) -> Vec4 {
        let lookup = &self.lookup;
        let (fu, fv) = (2.0 * (u - 0.5).abs(), 2.0 * (v - 0.5).abs());
        match self.ty {
            RampType::Param(t) => lookup.eval(t(u, v), &mut |i| f.get(i)),
            RampType::Uv | RampType::Tartan => {
                let mut memo = Memo::new(f);
                let a = lookup.eval(fu, &mut |i| memo.get(i));
                let b = lookup.eval(fv, &mut |i| memo.get(i));
                if matches!(self.ty, RampType::Uv) {
                    a * b
                } else {
                    (a + b) / 2.0
                }
            }
            RampType::FourCorner => {
                if lookup.len() == 0 {
                    return Vec4::ZERO;
                }
                let (u, v) = (unit(u), unit(v));
                let w = [(1.0 - u) * (1.0 - v), u * (1.0 - v), (1.0 - u) * v, u * v];
                let idx = [0, 1, 2, 3].map(|k| lookup.color_input(k));
                weighted_sum(&idx, &w, &mut |i| f.get(i))
            }
        }
    }
}

impl Kernel for UvRampKernel {
    fn eval(&self, f: &mut Frame<'_>) {
        let uv = f.vec2(UvRamp::UV);
        if !uv.is_finite() {
            let c = f.color(UvRamp::DEFAULT_COLOR);
            f.set_color(0, c);
            f.set_float(1, lum_maya(c));
            return;
        }
        let c: Vec3 = self.color(f, uv.x, uv.y).truncate();
        let (c, a) = self.balance.apply(f, c, 1.0);
        f.set_color(0, c);
        f.set_float(1, a);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nodes::testing::{c, close, close3, e, eval, f};
    use crate::nodes::testing::{counted, Input};
    use crate::types::Value;
    use glam::Vec2;

    fn balance_defaults() -> Vec<Value> {
        vec![
            c(1.0, 1.0, 1.0),
            c(0.0, 0.0, 0.0),
            f(1.0),
            f(0.0),
            Value::Bool(false),
            Value::Bool(true),
        ]
    }

    fn uv_ramp(u: f32, v: f32, ty: &str, mode: &str, stops: &[(f32, f32)]) -> Vec<Vec4> {
        let mut inputs = vec![
            Value::Vec2(Vec2::new(u, v)),
            e(ty),
            e(mode),
            c(0.5, 0.5, 0.5),
        ];
        inputs.extend(balance_defaults());
        for &(p, x) in stops {
            inputs.extend([f(p), c(x, x, x)]);
        }
        eval("uvRamp", &inputs)
    }

    /// The ramp parameter itself: an identity linear ramp returns it.
    fn param(u: f32, v: f32, ty: &str) -> f32 {
        uv_ramp(u, v, ty, "linear", &[(0.0, 0.0), (1.0, 1.0)])[0].x
    }

    #[test]
    fn types_map_uv_to_the_parameter() {
        for (ty, want) in [
            ("v", 0.7),
            ("u", 0.2),
            ("diagonal", 0.45),
            ("radial", 0.343584),
            ("circular", 0.509902),
            ("box", 0.6),
        ] {
            close(param(0.2, 0.7, ty), want, 1e-5);
        }
        close(param(1.0, 0.5, "radial"), 0.75, 1e-5);
        close(param(0.5, 1.0, "radial"), 0.5, 1e-5);
        close(param(0.0, 0.0, "radial"), 0.125, 1e-5);
        close(param(0.5, 0.5, "radial"), 0.0, 0.0);
        close(param(0.5, 0.5, "circular"), 0.0, 0.0);
        close(param(0.0, 0.0, "circular"), 1.0, 1e-6);
        close(
            param(1.0, 0.5, "circular"),
            std::f32::consts::FRAC_1_SQRT_2,
            1e-5,
        );
    }

    #[test]
    fn two_lookup_types() {
        // R(0.6) * R(0.4) and their mean on the identity ramp.
        close(param(0.2, 0.7, "uv"), 0.24, 1e-6);
        close(param(0.2, 0.7, "tartan"), 0.5, 1e-6);
    }

    #[test]
    fn four_corner_is_bilinear_over_sorted_stops() {
        let stops = [(1.0, 4.0), (0.0, 0.0), (0.66, 2.0), (0.33, 1.0)];
        let out = uv_ramp(0.5, 0.25, "fourCorner", "linear", &stops);
        close(out[0].x, 1.125, 1e-5);
        // Fewer stops: the last one repeats; one stop is constant.
        let two = uv_ramp(1.0, 1.0, "fourCorner", "linear", &[(0.0, 0.3), (1.0, 0.9)]);
        close(two[0].x, 0.9, 1e-6);
        let one = uv_ramp(0.3, 0.8, "fourCorner", "linear", &[(0.5, 0.4)]);
        close(one[0].x, 0.4, 1e-6);
    }

    #[test]
    fn outside_marker_gives_default_colour() {
        let out = uv_ramp(f32::NAN, 0.5, "v", "linear", &[(0.0, 0.0), (1.0, 1.0)]);
        close3(out[0], Vec3::splat(0.5));
        close(out[1].x, 0.5, 1e-6);
    }

    #[test]
    fn uv_outside_unit_square_holds_the_ends() {
        close(param(0.2, 1.7, "v"), 1.0, 0.0);
        close(param(0.2, -0.7, "v"), 0.0, 0.0);
    }

    #[test]
    fn two_lookups_compute_each_stop_once() {
        let mut inputs = vec![
            Input::Value(Value::Vec2(Vec2::new(0.2, 0.7))),
            Input::Value(e("uv")),
            Input::Value(e("linear")),
            Input::Value(c(0.5, 0.5, 0.5)),
        ];
        inputs.extend(balance_defaults().into_iter().map(Input::Value));
        for (p, x) in [(0.0, 0.0), (1.0, 1.0)] {
            inputs.extend([Input::Value(f(p)), Input::Counted(c(x, x, x))]);
        }
        let (out, runs) = counted(&UV_RAMP, &inputs, 2, Type::Color);
        close(out[0].x, 0.24, 1e-6);
        assert_eq!(runs, vec![1, 1]);
    }
}
