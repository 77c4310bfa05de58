//! `bspline` — an open-uniform (clamped) B-spline of any degree over control values or images
//! (NODES.md §3.2(a)). Reference: [`DOC`].

use super::lookup::unit;
use super::ports::ports;
use super::{
    BuildArgs, BuildError, Default, NodeDef, Output, Port, PortType, Variadic, VariadicSyntax,
};
use crate::eval::{Frame, Kernel};
use crate::types::Type;
use glam::Vec4;

const DOC: &str = "\
Open-uniform B-spline of degree p over m controls, `Y(t) = sum_i N_i,p(t) C_i`:
knots `(0 x (p+1), 1/(m-p), ..., (m-p-1)/(m-p), 1 x (p+1))`, Cox-de Boor recursion with every
0/0 term taken as 0, and t = 1 counted in the last span. A partition of unity, so the result
stays in the convex hull of the controls.

    bspline(luminance(), t0, t1, t2, t3, t4, degree: 2)

- degree 0 with m controls is the Maya `none` ramp with stops at i/m (the charcoal tones);
- degree 1 is the `linear` ramp with stops at i/(m-1);
- degree m-1 (one span) is the Bezier curve of the controls.

**Ports.** `t` float, clamped to [0, 1], NaN reads as 0; `degree` constant int, default 3,
0 to 32, and fewer than the number of controls (a build error otherwise: degree p needs at
least p+1 controls). Then the controls, floats, vec2s, vec3s or colours. Output `out`.

Only the p+1 controls whose basis function is non-zero at t are computed (fewer on a knot).";

/// Largest degree (the basis scratch lives on the stack).
const MAX_DEGREE: usize = 32;

ports! {
    /// The inputs of `bspline`.
    struct Bspline {
        T = Port::new(
            "t",
            PortType::Fixed(Type::Float),
            Default::Required,
            "curve parameter, clamped to [0, 1]; NaN reads as 0",
        ),
        DEGREE = Port::new(
            "degree",
            PortType::Fixed(Type::Int),
            Default::Int(3),
            "polynomial degree p, below the number of controls",
        )
        .constant(),
    }
}

pub static BSPLINE: NodeDef = NodeDef {
    name: "bspline",
    aliases: &[],
    category: "barycentric",
    summary: "open-uniform B-spline of any degree over controls (Cox-de Boor)",
    doc: DOC,
    inputs: &Bspline::PORTS,
    variadic: Some(Variadic {
        name: "controls",
        syntax: VariadicSyntax::Positional,
        fields: &[Port::new(
            "control",
            PortType::Generic,
            Default::Required,
            "a control value or image, computed only where its basis is non-zero",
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
    let m = args.entries;
    let p = args.int(Bspline::DEGREE).unwrap_or(3);
    if p < 0 || p as usize > MAX_DEGREE {
        return Err(BuildError::at(
            Bspline::DEGREE,
            format!("degree {p} is outside 0..={MAX_DEGREE}"),
        ));
    }
    let p = p as usize;
    if p >= m {
        return Err(BuildError::at(
            Bspline::DEGREE,
            format!(
                "a degree-{p} B-spline needs at least {} controls, got {m}",
                p + 1
            ),
        )
        .hint(format!(
            "add controls or lower the degree to {}",
            m.saturating_sub(1)
        )));
    }
    let spans = (m - p) as f32;
    let knots = (0..m + p + 1)
        .map(|j| {
            if j <= p {
                0.0
            } else if j >= m {
                1.0
            } else {
                (j - p) as f32 / spans
            }
        })
        .collect();
    Ok(Box::new(BSpline {
        degree: p,
        controls: m,
        knots,
    }))
}

struct BSpline {
    degree: usize,
    controls: usize,
    knots: Box<[f32]>,
}

impl BSpline {
    /// The span `k` (`U_k <= t < U_k+1`, t = 1 in the last) and the p+1 basis values
    /// `N_k-p..=k` there (Piegl & Tiller's BasisFuns).
    fn basis(&self, t: f32, n: &mut [f32; MAX_DEGREE + 1]) -> usize {
        let (p, u) = (self.degree, &self.knots);
        let k = (u.partition_point(|&x| x <= t) - 1).min(self.controls - 1);
        let mut left = [0.0f32; MAX_DEGREE + 1];
        let mut right = [0.0f32; MAX_DEGREE + 1];
        n[0] = 1.0;
        for j in 1..=p {
            left[j] = t - u[k + 1 - j];
            right[j] = u[k + j] - t;
            let mut saved = 0.0;
            for r in 0..j {
                let den = right[r + 1] + left[j - r];
                let tmp = if den == 0.0 { 0.0 } else { n[r] / den };
                n[r] = saved + right[r + 1] * tmp;
                saved = left[j - r] * tmp;
            }
            n[j] = saved;
        }
        k
    }
}

impl Kernel for BSpline {
    fn eval(&self, f: &mut Frame<'_>) {
        let t = unit(f.float(Bspline::T));
        let mut n = [0.0f32; MAX_DEGREE + 1];
        let k = self.basis(t, &mut n);
        let first = Bspline::COUNT + k - self.degree;
        let mut acc = Vec4::ZERO;
        for (i, &w) in n.iter().enumerate().take(self.degree + 1) {
            if w != 0.0 {
                acc += f.get(first + i) * w;
            }
        }
        f.set(0, acc);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nodes::testing::{close, eval, f};
    use crate::nodes::testing::{counted, Input};
    use crate::types::Value;

    /// The basis weights at t: the curve of one-hot controls, one control at a time.
    fn weights(t: f32, m: usize, p: i64) -> Vec<f32> {
        (0..m)
            .map(|j| {
                let mut inputs = vec![f(t), Value::Int(p)];
                inputs.extend((0..m).map(|i| f(if i == j { 1.0 } else { 0.0 })));
                eval("bspline", &inputs)[0].x
            })
            .collect()
    }

    #[track_caller]
    fn assert_weights(t: f32, m: usize, p: i64, want: &[f32]) {
        let got = weights(t, m, p);
        for (g, w) in got.iter().zip(want) {
            assert!(
                (g - w).abs() <= 1e-5,
                "p={p} m={m} t={t}: {got:?} != {want:?}"
            );
        }
        close(got.iter().sum(), 1.0, 1e-5);
    }

    fn one_hot(k: usize, m: usize) -> Vec<f32> {
        (0..m).map(|i| if i == k { 1.0 } else { 0.0 }).collect()
    }

    #[test]
    fn degree_zero_is_the_charcoal_ramp() {
        for (t, k) in [(0.0, 0), (0.1, 0), (0.12, 1), (0.5, 4), (1.0, 8)] {
            assert_weights(t, 9, 0, &one_hot(k, 9));
        }
    }

    #[test]
    fn degree_one_is_the_linear_ramp() {
        assert_weights(0.25, 3, 1, &[0.5, 0.5, 0.0]);
        assert_weights(0.75, 3, 1, &[0.0, 0.5, 0.5]);
    }

    #[test]
    fn degree_two() {
        assert_weights(0.25, 4, 2, &[0.25, 0.625, 0.125, 0.0]);
        assert_weights(0.5, 4, 2, &[0.0, 0.5, 0.5, 0.0]);
        assert_weights(0.0, 4, 2, &[1.0, 0.0, 0.0, 0.0]);
        assert_weights(1.0, 4, 2, &[0.0, 0.0, 0.0, 1.0]);
    }

    #[test]
    fn degree_three() {
        assert_weights(0.25, 5, 3, &[0.125, 0.59375, 0.25, 0.03125, 0.0]);
        assert_weights(0.5, 5, 3, &[0.0, 0.25, 0.5, 0.25, 0.0]);
        // One span: the cubic Bernstein basis.
        assert_weights(0.5, 4, 3, &[0.125, 0.375, 0.375, 0.125]);
    }

    #[test]
    fn single_control_is_constant_and_t_is_clamped() {
        assert_weights(0.3, 1, 0, &[1.0]);
        assert_weights(-1.0, 4, 2, &[1.0, 0.0, 0.0, 0.0]);
        assert_weights(2.0, 4, 2, &[0.0, 0.0, 0.0, 1.0]);
        assert_weights(f32::NAN, 4, 2, &[1.0, 0.0, 0.0, 0.0]);
    }

    #[test]
    fn degree_must_be_below_the_control_count() {
        let build = |p: i64, m: usize| {
            let mut consts = vec![None, Some(Value::Int(p))];
            consts.extend((0..m).map(|_| None));
            let types = vec![Type::Float; consts.len()];
            (BSPLINE.build)(&BuildArgs {
                consts: &consts,
                entries: m,
                types: &types,
                generic: Type::Float,
                env: crate::nodes::BuildEnv::unrestricted(),
            })
            .err()
        };
        assert_eq!(build(3, 3).map(|e| e.input), Some(Some(1)));
        assert_eq!(build(3, 1).map(|e| e.input), Some(Some(1)));
        assert_eq!(build(-1, 4).map(|e| e.input), Some(Some(1)));
        assert!(build(2, 3).is_none());
    }

    #[test]
    fn only_supported_controls_are_computed() {
        let run = |t: f32, p: i64| {
            let mut inputs = vec![Input::Value(f(t)), Input::Value(Value::Int(p))];
            inputs.extend((0..6).map(|i| Input::Counted(f(i as f32))));
            counted(&BSPLINE, &inputs, 6, Type::Float).1
        };
        assert_eq!(run(0.3, 1), vec![0, 1, 1, 0, 0, 0]);
        assert_eq!(run(0.5, 3), vec![0, 1, 1, 1, 1, 0]);
        assert_eq!(run(0.5, 0), vec![0, 0, 0, 1, 0, 0]);
    }
}
