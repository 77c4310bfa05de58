//! `chain` — the higher-dimensional sequential Barycentric chain of the O'Keeffe paintings
//! (NODES.md §3.4). Reference: [`DOC`].

use super::lookup::unit;
use super::ports::ports;
use super::{
    BuildArgs, BuildError, Default, NodeDef, Output, Port, PortType, Variadic, VariadicSyntax,
};
use crate::eval::{Frame, Kernel};
use crate::types::Type;

const DOC: &str = "\
A left fold of lerps: `Y_0 = X_0`, `Y_k = Y_k-1 (1 - s_k) + X_k s_k`, output `Y_K`. Each step
keeps the convex-hull property; the order is the artist's priority (later terms win where
their s is 1), e.g. diffuse, then shadow, then ambient occlusion, then outline.

    chain(base, term(shadowColor, shadow()), term(ink, outline(width: 1.5)))

**Ports.** `x0` the base value; then any number of `term(x, s)`: `x` a value or image, `s`
its float weight, clamped to [0, 1], NaN reads as 0. Values are floats, vec2s, vec3s or
colours (the widest wins); output `out`. No terms returns `x0`.

Work skipped: a term with s = 0 does not compute its `x`; the last term with s = 1 hides
everything before it, so neither `x0` nor the earlier terms' values are computed.";

ports! {
    /// The inputs of `chain`.
    struct Chain {
        X0 = Port::new(
            "x0",
            PortType::Generic,
            Default::Required,
            "the base (Y_0), computed only if no later term fully covers it",
        )
        .lazy(),
    }
}

ports! {
    /// The fields of one `term(x, s)`.
    struct Term {
        X = Port::new(
            "x",
            PortType::Generic,
            Default::Required,
            "the term's value, computed only where s > 0",
        )
        .lazy(),
        S = Port::new(
            "s",
            PortType::Fixed(Type::Float),
            Default::Required,
            "how much of x covers the chain so far, clamped to [0, 1]",
        ),
    }
}

pub static CHAIN: NodeDef = NodeDef {
    name: "chain",
    aliases: &[],
    category: "barycentric",
    summary: "sequential Barycentric chain: Y_k = lerp(Y_k-1, X_k, s_k)",
    doc: DOC,
    inputs: &Chain::PORTS,
    variadic: Some(Variadic {
        name: "terms",
        syntax: VariadicSyntax::Record("term"),
        fields: &Term::PORTS,
        min: 0,
    }),
    outputs: &[Output {
        name: "out",
        ty: PortType::Generic,
        doc: "Y_K",
    }],
    services: &[],
    context: false,
    build,
};

fn build(args: &BuildArgs) -> Result<Box<dyn Kernel>, BuildError> {
    Ok(Box::new(ChainKernel {
        terms: args.entries,
    }))
}

struct ChainKernel {
    terms: usize,
}

/// Input indices of term k's value and weight.
fn x(k: usize) -> usize {
    Chain::COUNT + Term::COUNT * k + Term::X
}
fn s(k: usize) -> usize {
    Chain::COUNT + Term::COUNT * k + Term::S
}

impl Kernel for ChainKernel {
    fn eval(&self, f: &mut Frame<'_>) {
        // Start at the last fully opaque term: nothing before it shows.
        let start = (0..self.terms)
            .rev()
            .find(|&k| unit(f.float(s(k))) >= 1.0)
            .map_or(0, |k| k + 1);
        let mut y = if start == 0 {
            f.get(Chain::X0)
        } else {
            f.get(x(start - 1))
        };
        for k in start..self.terms {
            let w = unit(f.float(s(k)));
            if w > 0.0 {
                let xk = f.get(x(k));
                y += (xk - y) * w;
            }
        }
        f.set(0, y);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nodes::testing::{c, close, close3, eval, f};
    use crate::nodes::testing::{counted, Input};
    use glam::Vec3;

    fn chain(x: &[f32], s: &[f32]) -> f32 {
        let mut inputs = vec![f(x[0])];
        for (xk, sk) in x[1..].iter().zip(s) {
            inputs.extend([f(*xk), f(*sk)]);
        }
        eval("chain", &inputs)[0].x
    }

    #[test]
    fn vectors() {
        close(chain(&[0.0, 1.0, 0.5], &[0.5, 0.5]), 0.5, 1e-6);
        close(chain(&[0.0, 1.0, 0.5], &[1.0, 0.25]), 0.875, 1e-6);
        close(chain(&[0.2, 0.9], &[0.0]), 0.2, 0.0);
        close(chain(&[0.7], &[]), 0.7, 0.0);
    }

    #[test]
    fn weights_are_clamped_and_nan_is_zero() {
        close(chain(&[0.2, 0.9], &[4.0]), 0.9, 0.0);
        close(chain(&[0.2, 0.9], &[-4.0]), 0.2, 0.0);
        close(chain(&[0.2, 0.9], &[f32::NAN]), 0.2, 0.0);
    }

    #[test]
    fn colours_and_a_float_base_broadcast() {
        let out = eval("chain", &[f(0.5), c(1.0, 0.0, 0.0), f(0.5)]);
        close3(out[0], Vec3::new(0.75, 0.25, 0.25));
    }

    #[test]
    fn hidden_values_are_not_computed() {
        let run = |s: [f32; 3]| {
            let mut inputs = vec![Input::Counted(f(0.0))];
            for (k, sk) in s.iter().enumerate() {
                inputs.extend([Input::Counted(f(k as f32 + 1.0)), Input::Value(f(*sk))]);
            }
            counted(&CHAIN, &inputs, 3, Type::Float)
        };
        // Counted inputs in order: x0, x1, x2, x3.
        let (out, runs) = run([0.0, 0.5, 0.0]);
        assert_eq!((out[0].x, runs), (1.0, vec![1, 0, 1, 0]));
        let (out, runs) = run([0.5, 1.0, 0.5]);
        assert_eq!((out[0].x, runs), (2.5, vec![0, 0, 1, 1]));
        let (out, runs) = run([0.0, 0.0, 1.0]);
        assert_eq!((out[0].x, runs), (3.0, vec![0, 0, 0, 1]));
    }
}
