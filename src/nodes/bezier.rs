//! `bezier` — a Bernstein (Bézier) curve of any degree over control values or images
//! (NODES.md §3.1). Reference: [`DOC`].

use super::lookup::unit;
use super::ports::ports;
use super::{
    BuildArgs, BuildError, Default, NodeDef, Output, Port, PortType, Variadic, VariadicSyntax,
};
use crate::eval::{Frame, Kernel};
use crate::types::Type;
use glam::Vec4;

const DOC: &str = "\
Bernstein curve of degree n = (number of controls) - 1:
`Y(t) = sum_i binom(n, i) t^i (1-t)^(n-i) C_i`, evaluated by de Casteljau (repeated lerps).
The cubic case is the O'Keeffe diffuse shader
`Y0 = C3 t^3 + 3 C2 t^2 (1-t) + 3 C1 t (1-t)^2 + C0 (1-t)^3`.

    bezier(luminance(), #2b1a3d, #8c2f39, #e8a33d, #fbe7c6)

**Ports.** `t` float, clamped to [0, 1] (outside, the Bernstein weights go negative and the
result leaves the convex hull of the controls; shadetree choice), NaN reads as 0. Then 1 to
64 controls, all floats, vec2s, vec3s or colours (the widest connected type wins). Output
`out`, the controls' type.

The curve passes through the first and last control only; the inner ones pull it. One
control is a constant. At t = 0 only the first control is computed and at t = 1 only the
last (the others have zero weight there).";

/// The de Casteljau scratch lives on the stack; more controls than this are rejected when the
/// graph is built (use `bspline` for long control lists).
const MAX_CONTROLS: usize = 64;

ports! {
    /// The inputs of `bezier`.
    struct Bezier {
        T = Port::new(
            "t",
            PortType::Fixed(Type::Float),
            Default::Required,
            "curve parameter, clamped to [0, 1]; NaN reads as 0",
        ),
    }
}

pub static BEZIER: NodeDef = NodeDef {
    name: "bezier",
    aliases: &[],
    category: "barycentric",
    summary: "Bezier (Bernstein) curve of any degree over controls, by de Casteljau",
    doc: DOC,
    inputs: &Bezier::PORTS,
    variadic: Some(Variadic {
        name: "controls",
        syntax: VariadicSyntax::Positional,
        fields: &[Port::new(
            "control",
            PortType::Generic,
            Default::Required,
            "a control value or image; C_0 at t = 0, the last at t = 1",
        )
        .lazy()],
        min: 1,
    }),
    outputs: &[Output {
        name: "out",
        ty: PortType::Generic,
        doc: "the curve point",
    }],
    services: &[],
    context: false,
    build,
};

fn build(args: &BuildArgs) -> Result<Box<dyn Kernel>, BuildError> {
    if args.entries == 0 {
        return Err(BuildError::at(
            Bezier::T,
            "bezier needs at least one control",
        ));
    }
    if args.entries > MAX_CONTROLS {
        return Err(BuildError::at(
            Bezier::COUNT + MAX_CONTROLS,
            format!(
                "bezier takes at most {MAX_CONTROLS} controls, got {}",
                args.entries
            ),
        )
        .hint("a long control list is better served by bspline(t, ..., degree: 3)"));
    }
    Ok(Box::new(BezierKernel {
        controls: args.entries,
    }))
}

struct BezierKernel {
    controls: usize,
}

impl Kernel for BezierKernel {
    fn eval(&self, f: &mut Frame<'_>) {
        let t = unit(f.float(Bezier::T));
        let n = self.controls;
        // Only an end control has non-zero weight at an end of the curve.
        if t == 0.0 || n == 1 {
            let c = f.get(Bezier::COUNT);
            f.set(0, c);
            return;
        }
        if t == 1.0 {
            let c = f.get(Bezier::COUNT + n - 1);
            f.set(0, c);
            return;
        }
        let mut c = [Vec4::ZERO; MAX_CONTROLS];
        for (i, slot) in c.iter_mut().enumerate().take(n) {
            *slot = f.get(Bezier::COUNT + i);
        }
        for level in (1..n).rev() {
            for i in 0..level {
                c[i] += (c[i + 1] - c[i]) * t;
            }
        }
        f.set(0, c[0]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nodes::testing::{c, close, close3, eval, f};
    use crate::nodes::testing::{counted, Input};
    use glam::Vec3;

    fn scalar(t: f32, controls: &[f32]) -> f32 {
        let mut inputs = vec![f(t)];
        inputs.extend(controls.iter().map(|&x| f(x)));
        eval("bezier", &inputs)[0].x
    }

    #[test]
    fn cubic_ease_equals_smoothstep() {
        for (t, want) in [
            (0.0, 0.0),
            (0.25, 0.15625),
            (0.5, 0.5),
            (0.75, 0.84375),
            (1.0, 1.0),
        ] {
            close(scalar(t, &[0.0, 0.0, 1.0, 1.0]), want, 1e-6);
        }
    }

    #[test]
    fn cubic_colours() {
        let at = |t| {
            eval(
                "bezier",
                &[
                    f(t),
                    c(1.0, 0.0, 0.0),
                    c(0.0, 1.0, 0.0),
                    c(0.0, 0.0, 1.0),
                    c(1.0, 1.0, 1.0),
                ],
            )[0]
        };
        close3(at(0.5), Vec3::new(0.25, 0.5, 0.5));
        close3(at(0.25), Vec3::new(0.4375, 0.4375, 0.15625));
    }

    #[test]
    fn quadratic_and_degenerate_degrees() {
        close(scalar(0.25, &[0.0, 1.0, 0.0]), 0.375, 1e-6);
        close(scalar(0.5, &[0.0, 1.0, 0.0]), 0.5, 1e-6);
        close(scalar(0.7, &[0.42]), 0.42, 0.0);
        close(scalar(0.3, &[0.2, 0.6]), 0.32, 1e-6);
    }

    #[test]
    fn t_is_clamped_and_nan_is_zero() {
        let k = [0.1, 0.9, -0.4, 0.6];
        close(scalar(-2.0, &k), 0.1, 0.0);
        close(scalar(3.0, &k), 0.6, 0.0);
        close(scalar(f32::NAN, &k), 0.1, 0.0);
    }

    #[test]
    fn too_many_controls_is_a_build_error() {
        let consts = vec![None; 1 + MAX_CONTROLS + 1];
        let types = vec![Type::Float; consts.len()];
        let err = (BEZIER.build)(&BuildArgs {
            consts: &consts,
            entries: MAX_CONTROLS + 1,
            types: &types,
            generic: Type::Float,
            env: crate::nodes::BuildEnv::unrestricted(),
        })
        .err()
        .expect("too many controls");
        assert_eq!(err.input, Some(1 + MAX_CONTROLS));
    }

    #[test]
    fn curve_ends_compute_one_control() {
        let run = |t| {
            let mut inputs = vec![Input::Value(f(t))];
            inputs.extend((0..4).map(|i| Input::Counted(f(i as f32))));
            counted(&BEZIER, &inputs, 4, Type::Float)
        };
        let (out, runs) = run(0.0);
        assert_eq!((out[0].x, runs), (0.0, vec![1, 0, 0, 0]));
        let (out, runs) = run(1.0);
        assert_eq!((out[0].x, runs), (3.0, vec![0, 0, 0, 1]));
        let (out, runs) = run(0.5);
        assert_eq!((out[0].x, runs), (1.5, vec![1, 1, 1, 1]));
    }
}
