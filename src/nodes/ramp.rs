//! `ramp` — Maya's ramp texture driven by a scalar, the workhorse of Barycentric shading
//! (NODES.md §2). The full reference is [`DOC`]; `uvRamp` (uv_ramp.rs) is the same lookup
//! driven by a uv coordinate and a ramp type.
//! The pieces both ramps share live in their own modules: the sorted-stops lookup
//! ([`super::lookup`]) and the colour balance ([`super::balance`]).

use super::balance::{Balance, BalancePorts};
use super::lookup::{Lookup, ENTRIES, INTERPOLATION, OUTPUTS};
use super::ports::ports;
use super::{BuildArgs, BuildError, Default, NodeDef, Port, PortType};
use crate::eval::{Frame, Kernel};
use crate::types::Type;

const DOC: &str = "\
Maya `ramp` driven by a scalar: maps `t` through a sorted list of `position: color` stops.
With `interpolation: none` and n stops at `i/n` it is the zero-degree B-spline basis
(`Ci = T_k`, `k = min(floor(n t), n-1)`, the charcoal wiring); with `linear` the hat basis.

    ramp(lum, interpolation: none) { 0.0: dark, 0.5: mid, 0.8: light }

**Ports.** `t` float (required): the driver, clamped to [0, 1], NaN reads as 0 (shadetree
choice: Maya/appleseed wrap with fmod, which turns an over-bright 1.2 into the tone of 0.2).
`interpolation` (constant, default `linear`), colour balance `colorGain` (1,1,1),
`colorOffset` (0,0,0), `alphaGain` 1, `alphaOffset` 0, `invert` false, `alphaIsLuminance`
true (constant switches). Stops: `position` (a constant, any finite number, any order) and
`color` (a colour or any colour node — a control image; computed only when the lookup needs
it). Outputs `outColor`, `outAlpha`.

**Lookup** (stops sorted by position, ties keep their written order): no stops gives black;
one stop gives its colour. Maya-style modes: `t <= p_0` gives `C_0`, `t >= p_last` gives the
last colour, otherwise the span `p_k <= t < p_k+1` gives `C_k + (C_k+1 - C_k) w(d)`,
`d = (t - p_k) / (p_k+1 - p_k)`:

| interpolation | w(d) |
|---|---|
| `none` (Blender Constant) | 0: `C_k`, piecewise constant, right-continuous |
| `linear` | d |
| `exponentialUp` | d^2 |
| `exponentialDown` | 1 - (1-d)^2 |
| `smooth` | (1 - cos(pi d)) / 2 |
| `bump` | sin(pi d/2) if lumMaya(C_k) < lumMaya(C_k+1), else 1 - cos(pi d/2) |
| `spike` | sin(pi d/2) if lumMaya(C_k) > lumMaya(C_k+1), else 1 - cos(pi d/2) |
| `ease` (Blender) | 3d^2 - 2d^3 |

Coincident stops make a step: exactly at the shared position the later stop wins; no span
of zero length is ever used. lumMaya = 0.3 r + 0.59 g + 0.11 b.

Blender ColorRamp modes `bspline` and `cardinal` blend four stops `P_-1, L, R, P_2` around
the span (`R` = first stop after t, missing neighbours duplicated, a missing left end a copy
of the first stop at 0, a missing right end a copy of the last at 1), with no hold beyond
the end stops; uniform cubic B-spline weights `(1-s)^3/6, (3s^3-6s^2+4)/6,
(-3s^3+3s^2+3s+1)/6, s^3/6`, or a cardinal spline with tension c = 0.71; the result is
clamped to [0, 1] as Blender does.

Only the stops a lookup needs are computed: `none` one, the Maya modes two, the Blender
splines at most four.

**Colour balance** (appleseed `maya_colorBalance` order): alpha starts at 1 (a ramp has no
alpha of its own); `invert` flips colour and alpha; `alphaIsLuminance` sets alpha to
lumMaya(colour); then `colour * colorGain + colorOffset`, `alpha * alphaGain + alphaOffset`.";

ports! {
    /// The fixed inputs of `ramp`; the stops follow.
    struct Ramp {
        T = Port::new(
            "t",
            PortType::Fixed(Type::Float),
            Default::Required,
            "the driver (luminance, facing ratio, ...), clamped to [0, 1]; NaN reads as 0",
        ),
        INTERPOLATION = INTERPOLATION,
        BALANCE: BalancePorts,
    }
}

pub static RAMP: NodeDef = NodeDef {
    name: "ramp",
    aliases: &[],
    category: "barycentric",
    summary: "Maya ramp driven by a scalar: sorted colour stops, lazily evaluated",
    doc: DOC,
    inputs: &Ramp::PORTS,
    variadic: Some(ENTRIES),
    outputs: OUTPUTS,
    services: &[],
    context: false,
    build: build_ramp,
};

fn build_ramp(args: &BuildArgs) -> Result<Box<dyn Kernel>, BuildError> {
    Ok(Box::new(RampKernel {
        lookup: Lookup::build(args, Ramp::COUNT, Ramp::INTERPOLATION)?,
        balance: Balance::build(args, Ramp::BALANCE, true)?,
    }))
}

struct RampKernel {
    lookup: Lookup,
    balance: Balance,
}

impl Kernel for RampKernel {
    fn eval(&self, f: &mut Frame<'_>) {
        let t = f.float(Ramp::T);
        let c = self.lookup.eval(t, &mut |i| f.get(i)).truncate();
        let (c, a) = self.balance.apply(f, c, 1.0);
        f.set_color(0, c);
        f.set_float(1, a);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::lum_maya;
    use crate::nodes::lookup::INTERPOLATIONS;
    use crate::nodes::testing::{c, close, close3, e, eval, f};
    use crate::nodes::testing::{counted, Input};
    use crate::types::Value;
    use glam::{Vec3, Vec4};

    fn b(x: bool) -> Value {
        Value::Bool(x)
    }

    /// `ramp(t, interpolation: mode) { stops }` with default colour balance.
    fn ramp(t: f32, mode: &str, stops: &[(f32, Value)]) -> Vec<Vec4> {
        let mut inputs = vec![
            f(t),
            e(mode),
            c(1.0, 1.0, 1.0),
            c(0.0, 0.0, 0.0),
            f(1.0),
            f(0.0),
            b(false),
            b(true),
        ];
        for (p, v) in stops {
            inputs.push(f(*p));
            inputs.push(v.clone());
        }
        eval("ramp", &inputs)
    }

    fn grey(x: f32) -> Value {
        c(x, x, x)
    }

    fn level(t: f32, mode: &str, stops: &[(f32, f32)]) -> f32 {
        let stops: Vec<(f32, Value)> = stops.iter().map(|&(p, x)| (p, grey(x))).collect();
        let out = ramp(t, mode, &stops);
        // grey in, grey out: every channel must agree.
        close(out[0].y, out[0].x, 1e-6);
        close(out[0].z, out[0].x, 1e-6);
        out[0].x
    }

    #[test]
    fn maya_modes_match_the_table() {
        let stops = [(0.2, 0.1), (0.8, 0.9)];
        let ts = [0.0, 0.35, 0.5, 0.65, 1.0];
        let table: [(&str, [f32; 5]); 7] = [
            ("none", [0.1, 0.1, 0.1, 0.1, 0.9]),
            ("linear", [0.1, 0.3, 0.5, 0.7, 0.9]),
            ("exponentialUp", [0.1, 0.15, 0.3, 0.55, 0.9]),
            ("exponentialDown", [0.1, 0.45, 0.7, 0.85, 0.9]),
            ("smooth", [0.1, 0.217157, 0.5, 0.782843, 0.9]),
            ("bump", [0.1, 0.406147, 0.665685, 0.839104, 0.9]),
            ("spike", [0.1, 0.160896, 0.334315, 0.593853, 0.9]),
        ];
        for (mode, row) in table {
            for (t, want) in ts.iter().zip(row) {
                let got = level(*t, mode, &stops);
                assert!((got - want).abs() <= 1e-5, "{mode} at {t}: {got} != {want}");
            }
        }
    }

    #[test]
    fn bump_and_spike_swap_on_descending_stops() {
        // Descending: lum(C_k) > lum(C_k+1), so bump eases in and spike eases out.
        let stops = [(0.2, 0.9), (0.8, 0.1)];
        close(level(0.35, "bump", &stops), 0.9 - 0.8 * 0.076120, 1e-5);
        close(level(0.35, "spike", &stops), 0.9 - 0.8 * 0.382683, 1e-5);
    }

    #[test]
    fn none_at_an_exact_stop_takes_that_stop() {
        close(
            level(0.5, "none", &[(0.0, 0.0), (0.5, 0.5), (1.0, 1.0)]),
            0.5,
            1e-6,
        );
    }

    #[test]
    fn coincident_stops_step_to_the_later_one() {
        let stops = [(0.0, 0.0), (0.5, 0.2), (0.5, 0.8), (1.0, 1.0)];
        for (t, want) in [(0.25, 0.1), (0.4999, 0.19996), (0.5, 0.8), (0.75, 0.9)] {
            close(level(t, "linear", &stops), want, 1e-5);
        }
        // Every mode stays finite at the shared position.
        for mode in INTERPOLATIONS {
            assert!(level(0.5, mode, &stops).is_finite(), "{mode}");
        }
    }

    #[test]
    fn stops_are_sorted_and_ties_keep_written_order() {
        // Written out of order; the tie at 0.5 keeps 0.2 before 0.8.
        let stops = [(1.0, 1.0), (0.5, 0.2), (0.0, 0.0), (0.5, 0.8)];
        close(level(0.25, "linear", &stops), 0.1, 1e-6);
        close(level(0.5, "linear", &stops), 0.8, 1e-6);
    }

    #[test]
    fn charcoal_nine_tones() {
        let stops: Vec<(f32, f32)> = (0..9).map(|i| (i as f32 / 9.0, i as f32)).collect();
        for (t, k) in [
            (0.0, 0.0),
            (0.1, 0.0),
            (0.1112, 1.0),
            (0.5, 4.0),
            (0.999, 8.0),
        ] {
            close(level(t, "none", &stops), k, 0.0);
        }
        close(level(1.0, "none", &stops), 8.0, 0.0);
    }

    #[test]
    fn t_outside_unit_range_and_nan() {
        let stops = [(0.2, 0.1), (0.8, 0.9)];
        close(level(-3.0, "linear", &stops), 0.1, 0.0);
        close(level(7.0, "linear", &stops), 0.9, 0.0);
        close(level(f32::NAN, "linear", &stops), 0.1, 0.0);
        // Clamped, not wrapped: an over-bright 1.2 is the light end, not the tone of 0.2.
        let wide = [(0.0, 0.0), (1.0, 1.0)];
        close(level(1.2, "linear", &wide), 1.0, 0.0);
        close(level(f32::NAN, "linear", &wide), 0.0, 0.0);
    }

    #[test]
    fn degenerate_stop_counts() {
        assert_eq!(ramp(0.5, "linear", &[])[0], Vec4::ZERO);
        for mode in INTERPOLATIONS {
            close3(
                ramp(0.9, mode, &[(0.3, c(0.2, 0.4, 0.6))])[0],
                Vec3::new(0.2, 0.4, 0.6),
            );
        }
    }

    #[test]
    fn colours_interpolate_per_channel() {
        let out = ramp(
            0.25,
            "linear",
            &[(0.0, c(1.0, 0.0, 0.0)), (1.0, c(0.0, 0.0, 1.0))],
        );
        close3(out[0], Vec3::new(0.75, 0.0, 0.25));
        close(out[1].x, lum_maya(Vec3::new(0.75, 0.0, 0.25)), 1e-6);
    }

    #[test]
    fn blender_two_stop_table() {
        let stops = [(0.25, 0.0), (0.75, 1.0)];
        let xs = [0.1, 0.25, 0.375, 0.5, 0.625, 0.75, 0.9];
        let table: [(&str, [f32; 7]); 4] = [
            ("none", [0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0]),
            ("linear", [0.0, 0.0, 0.25, 0.5, 0.75, 1.0, 1.0]),
            ("ease", [0.0, 0.0, 0.15625, 0.5, 0.84375, 1.0, 1.0]),
            (
                "bspline",
                [
                    0.010667, 0.166667, 0.317708, 0.5, 0.682292, 0.833333, 0.989333,
                ],
            ),
        ];
        for (mode, row) in table {
            for (x, want) in xs.iter().zip(row) {
                let got = level(*x, mode, &stops);
                assert!((got - want).abs() <= 1e-5, "{mode} at {x}: {got} != {want}");
            }
        }
        let cardinal = [0.0, 0.0, 0.222813, 0.5, 0.777188, 1.0, 1.0];
        for (x, want) in xs.iter().zip(cardinal) {
            // Appendix A rounds the cardinal values to 6 digits.
            close(level(*x, "cardinal", &stops), want, 2e-6);
        }
    }

    #[test]
    fn blender_three_stop_table() {
        let stops = [(0.0, 0.0), (0.5, 1.0), (1.0, 0.0)];
        let xs = [0.0, 0.25, 0.5, 0.75, 1.0];
        let table: [(&str, [f32; 5]); 5] = [
            ("none", [0.0, 0.0, 1.0, 1.0, 0.0]),
            ("linear", [0.0, 0.5, 1.0, 0.5, 0.0]),
            ("ease", [0.0, 0.5, 1.0, 0.5, 0.0]),
            (
                "bspline",
                [0.166667, 0.479167, 0.666667, 0.479167, 0.166667],
            ),
            ("cardinal", [0.0, 0.58875, 1.0, 0.58875, 0.0]),
        ];
        for (mode, row) in table {
            for (x, want) in xs.iter().zip(row) {
                let got = level(*x, mode, &stops);
                assert!((got - want).abs() <= 1e-5, "{mode} at {x}: {got} != {want}");
            }
        }
    }

    #[test]
    fn colour_balance_order() {
        let mut inputs = vec![
            f(0.0),
            e("none"),
            c(2.0, 1.0, 0.5),
            c(0.1, 0.0, 0.0),
            f(0.5),
            f(0.25),
            b(true),
            b(true),
        ];
        inputs.extend([f(0.0), c(0.2, 0.4, 0.6)]);
        let out = eval("ramp", &inputs);
        // invert -> (0.8, 0.6, 0.4); alpha = lumMaya = 0.24 + 0.354 + 0.044 = 0.638;
        // gain/offset -> (1.7, 0.6, 0.2); alpha 0.638 * 0.5 + 0.25 = 0.569.
        close3(out[0], Vec3::new(1.7, 0.6, 0.2));
        close(out[1].x, 0.569, 1e-5);
        // Without alphaIsLuminance the ramp is opaque (and inverted, transparent).
        inputs[7] = b(false);
        close(eval("ramp", &inputs)[1].x, 0.25, 1e-6);
        inputs[6] = b(false);
        close(eval("ramp", &inputs)[1].x, 0.75, 1e-6);
    }

    #[test]
    fn bad_constants_are_build_errors() {
        let def = &RAMP;
        let consts = [
            Some(f(0.5)),
            Some(e("cubic")),
            None,
            None,
            None,
            None,
            None,
            None,
        ];
        let types = [Type::Float; 8];
        let err = (def.build)(&BuildArgs {
            consts: &consts,
            entries: 0,
            types: &types,
            generic: Type::Float,
            env: crate::nodes::BuildEnv::unrestricted(),
        })
        .err()
        .expect("unknown interpolation");
        assert_eq!(err.input, Some(1));
        let mut consts = consts.to_vec();
        consts[1] = Some(e("linear"));
        consts.extend([None, Some(c(1.0, 0.0, 0.0))]);
        let types = [Type::Float; 10];
        let err = (def.build)(&BuildArgs {
            consts: &consts,
            entries: 1,
            types: &types,
            generic: Type::Float,
            env: crate::nodes::BuildEnv::unrestricted(),
        })
        .err()
        .expect("position not constant");
        assert_eq!(err.input, Some(8));
    }

    /// Runs the ramp in a real program where every stop colour is a counting block.
    fn runs(t: f32, mode: &str, stops: &[(f32, f32)]) -> (f32, Vec<usize>) {
        let mut inputs = vec![
            Input::Value(f(t)),
            Input::Value(e(mode)),
            Input::Value(c(1.0, 1.0, 1.0)),
            Input::Value(c(0.0, 0.0, 0.0)),
            Input::Value(f(1.0)),
            Input::Value(f(0.0)),
            Input::Value(b(false)),
            Input::Value(b(true)),
        ];
        for &(p, x) in stops {
            inputs.push(Input::Value(f(p)));
            inputs.push(Input::Counted(grey(x)));
        }
        let (out, runs) = counted(&RAMP, &inputs, stops.len(), Type::Color);
        (out[0].x, runs)
    }

    #[test]
    fn none_evaluates_only_the_selected_stop() {
        // Written out of order to check the sorted index maps back to the right block.
        let stops = [(1.0, 1.0), (0.0, 0.0), (0.5, 0.5)];
        assert_eq!(runs(0.6, "none", &stops), (0.5, vec![0, 0, 1]));
        assert_eq!(runs(0.2, "none", &stops), (0.0, vec![0, 1, 0]));
        assert_eq!(runs(1.0, "none", &stops), (1.0, vec![1, 0, 0]));
    }

    #[test]
    fn blends_evaluate_only_the_span_ends() {
        let stops: Vec<(f32, f32)> = (0..6).map(|i| (i as f32 / 5.0, i as f32)).collect();
        let (v, r) = runs(0.5, "linear", &stops);
        close(v, 2.5, 1e-5);
        assert_eq!(r, vec![0, 0, 1, 1, 0, 0]);
        // On a stop only that stop is needed.
        assert_eq!(runs(0.4, "smooth", &stops).1, vec![0, 0, 1, 0, 0, 0]);
        let (_, r) = runs(0.5, "bspline", &stops);
        assert_eq!(r, vec![0, 1, 1, 1, 1, 0]);
    }
}
