//! `bilinear` and `nlinear` — n-linear Barycentric interpolation of 2^d controls by d
//! parameters (NODES.md §3.3); `bilinear` is the time-lapse shader P(S, F). Reference:
//! [`BILINEAR_DOC`], [`NLINEAR_DOC`]. Both share one kernel.

use super::lookup::unit;
use super::ports::ports;
use super::{
    BuildArgs, BuildError, Default, NodeDef, Output, Port, PortType, Variadic, VariadicSyntax,
};
use crate::eval::{Frame, Kernel};
use crate::types::Type;
use glam::Vec4;

const BILINEAR_DOC: &str = "\
The bilinear Barycentric shader of the time-lapse paintings:
`P(S, F) = T00 (1-S)(1-F) + T01 (1-S) F + T10 S (1-F) + T11 S F`,
evaluated as `lerp(lerp(T00, T01, F), lerp(T10, T11, F), S)`. (MaterialX `ramp4` is the same
form.)

    bilinear(sunlight, timeOfDay, shadeSunset, shadeNoon, sunSunset, sunNoon)

**Ports.** `s`, `f` floats, each clamped to [0, 1] (shadetree choice, as MaterialX ramp4),
NaN reads as 0. `t00`, `t01`, `t10`, `t11`: the corner values or images (floats, vec2s,
vec3s or colours; the first digit is s, the second f). Output `out`.

Controls with zero weight are not computed: at s = 0 the `t1*` images are skipped, at f = 1
the `t*0` ones.";

const NLINEAR_DOC: &str = "\
d-linear Barycentric interpolation:
`C = sum_b T_b prod_k (s_k if b_k = 1 else 1 - s_k)` over b in {0,1}^d, evaluated as nested
lerps (the first parameter outermost).

    nlinear(s1, s2, s3, T000, T001, T010, T011, T100, T101, T110, T111)

**Arguments.** d parameters, then 2^d controls; d is inferred from the count, which must be
d + 2^d: 3 (linear), 6 (bilinear), 11 (trilinear), 20, 37, 70, 135 or 264 (d = 8 at most).
Control order is binary with the first parameter as the most significant bit: control index
`b = b_1 2^(d-1) + ... + b_d`, so `T011` (index 3) is s1 = 0, s2 = 1, s3 = 1.
Parameters are read as floats (the first component), clamped to [0, 1], NaN reads as 0.
Controls are floats, vec2s, vec3s or colours; output `out`. With d = 2 this is `bilinear`.

Controls with zero weight are not computed (a parameter at 0 or 1 halves the work).";

const MAX_DIMS: usize = 8;

const OUT: &[Output] = &[Output {
    name: "out",
    ty: PortType::Generic,
    doc: "the interpolated value",
}];

const fn corner(name: &'static str, doc: &'static str) -> Port {
    Port::new(name, PortType::Generic, Default::Required, doc).lazy()
}

ports! {
    /// The inputs of `bilinear`.
    struct Bilinear {
        S = Port::new(
            "s",
            PortType::Fixed(Type::Float),
            Default::Required,
            "first parameter (time-lapse: sunlight fraction), clamped to [0, 1]",
        ),
        F = Port::new(
            "f",
            PortType::Fixed(Type::Float),
            Default::Required,
            "second parameter (time-lapse: time, noon 1, sunset 0), clamped to [0, 1]",
        ),
        T00 = corner("t00", "value at s = 0, f = 0"),
        T01 = corner("t01", "value at s = 0, f = 1"),
        T10 = corner("t10", "value at s = 1, f = 0"),
        T11 = corner("t11", "value at s = 1, f = 1"),
    }
}

pub static BILINEAR: NodeDef = NodeDef {
    name: "bilinear",
    aliases: &[],
    category: "barycentric",
    summary: "bilinear Barycentric mix of four controls (time-lapse P(S, F))",
    doc: BILINEAR_DOC,
    inputs: &Bilinear::PORTS,
    variadic: None,
    outputs: OUT,
    services: &[],
    context: false,
    build: |_| {
        Ok(Box::new(NLinear {
            dims: 2,
            params: Bilinear::S,
            controls: Bilinear::T00,
        }))
    },
};

pub static NLINEAR: NodeDef = NodeDef {
    name: "nlinear",
    aliases: &[],
    category: "barycentric",
    summary: "d-linear Barycentric mix: d parameters, then 2^d controls in binary order",
    doc: NLINEAR_DOC,
    inputs: &[],
    variadic: Some(Variadic {
        name: "arguments",
        syntax: VariadicSyntax::Positional,
        fields: &[Port::new(
            "arg",
            PortType::Generic,
            Default::Required,
            "the d parameters, then the 2^d controls (computed only where their weight is non-zero)",
        )
        .lazy()],
        min: 3,
    }),
    outputs: OUT,
    services: &[],
    context: false,
    build: build_nlinear,
};

fn build_nlinear(args: &BuildArgs) -> Result<Box<dyn Kernel>, BuildError> {
    let n = args.entries;
    let dims = (1..=MAX_DIMS).find(|&d| d + (1 << d) == n).ok_or_else(|| {
        let counts: Vec<String> = (1..=MAX_DIMS).map(|d| (d + (1 << d)).to_string()).collect();
        BuildError::at(
            n.saturating_sub(1),
            format!("nlinear takes d parameters and 2^d controls, but got {n} arguments"),
        )
        .hint(format!("valid counts: {}", counts.join(", ")))
    })?;
    Ok(Box::new(NLinear {
        dims,
        params: 0,
        controls: dims,
    }))
}

/// `dims` parameters at inputs `params..`, 2^dims controls at `controls..`.
struct NLinear {
    dims: usize,
    params: usize,
    controls: usize,
}

impl NLinear {
    /// The lerp tree below `level`, for the controls whose higher bits are `base`.
    fn blend(&self, f: &mut Frame<'_>, s: &[f32], level: usize, base: usize) -> Vec4 {
        if level == self.dims {
            return f.get(self.controls + base);
        }
        let bit = 1 << (self.dims - 1 - level);
        match s[level] {
            0.0 => self.blend(f, s, level + 1, base),
            1.0 => self.blend(f, s, level + 1, base | bit),
            w => {
                let a = self.blend(f, s, level + 1, base);
                let b = self.blend(f, s, level + 1, base | bit);
                a + (b - a) * w
            }
        }
    }
}

impl Kernel for NLinear {
    fn eval(&self, f: &mut Frame<'_>) {
        let mut s = [0.0f32; MAX_DIMS];
        for (k, slot) in s.iter_mut().enumerate().take(self.dims) {
            *slot = unit(f.float(self.params + k));
        }
        let c = self.blend(f, &s[..self.dims], 0, 0);
        f.set(0, c);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nodes::testing::{c, close, close3, eval, f};
    use crate::nodes::testing::{counted, Input};
    use glam::Vec3;

    const T: [f32; 4] = [0.0, 1.0, 2.0, 4.0];

    fn bilinear(s: f32, fv: f32) -> f32 {
        let mut inputs = vec![f(s), f(fv)];
        inputs.extend(T.iter().map(|&x| f(x)));
        eval("bilinear", &inputs)[0].x
    }

    #[test]
    fn bilinear_vectors() {
        for (s, fv, want) in [
            (0.25, 0.5, 1.125),
            (0.0, 0.0, 0.0),
            (1.0, 1.0, 4.0),
            (0.5, 0.5, 1.75),
        ] {
            close(bilinear(s, fv), want, 1e-6);
        }
    }

    #[test]
    fn bilinear_clamps_parameters() {
        close(bilinear(-1.0, 2.0), 1.0, 0.0);
        close(bilinear(f32::NAN, f32::NAN), 0.0, 0.0);
        close(bilinear(5.0, 0.5), 3.0, 1e-6);
    }

    #[test]
    fn bilinear_colours() {
        let out = eval(
            "bilinear",
            &[
                f(0.5),
                f(0.25),
                c(1.0, 0.0, 0.0),
                c(0.0, 1.0, 0.0),
                c(0.0, 0.0, 1.0),
                c(1.0, 1.0, 1.0),
            ],
        );
        // 0.375 T00 + 0.125 T01 + 0.375 T10 + 0.125 T11
        close3(out[0], Vec3::new(0.5, 0.25, 0.5));
    }

    fn trilinear(s: [f32; 3]) -> f32 {
        let mut inputs: Vec<_> = s.iter().map(|&x| f(x)).collect();
        // T[i][j][k] = 4i + 2j + k: control b holds b itself.
        inputs.extend((0..8).map(|b| f(b as f32)));
        eval("nlinear", &inputs)[0].x
    }

    #[test]
    fn trilinear_vectors() {
        close(trilinear([0.5, 0.5, 0.5]), 3.5, 1e-6);
        close(trilinear([1.0, 0.0, 1.0]), 5.0, 0.0);
        close(trilinear([0.25, 0.5, 0.75]), 2.75, 1e-6);
    }

    #[test]
    fn nlinear_agrees_with_bilinear_and_linear() {
        let mut inputs = vec![f(0.25), f(0.5)];
        inputs.extend(T.iter().map(|&x| f(x)));
        close(eval("nlinear", &inputs)[0].x, 1.125, 1e-6);
        close(eval("nlinear", &[f(0.3), f(0.2), f(0.7)])[0].x, 0.35, 1e-6);
    }

    #[test]
    fn nlinear_rejects_other_counts() {
        let consts = vec![None; 7];
        let types = vec![Type::Float; 7];
        let err = (NLINEAR.build)(&BuildArgs {
            consts: &consts,
            entries: 7,
            types: &types,
            generic: Type::Float,
            env: crate::nodes::BuildEnv::unrestricted(),
        })
        .err()
        .expect("7 is not d + 2^d");
        assert!(err.hint.unwrap().contains("3, 6, 11"));
    }

    #[test]
    fn zero_weight_controls_are_skipped() {
        let run = |s: f32, fv: f32| {
            let mut inputs = vec![Input::Value(f(s)), Input::Value(f(fv))];
            inputs.extend(T.iter().map(|&x| Input::Counted(f(x))));
            counted(&BILINEAR, &inputs, 0, Type::Float)
        };
        let (out, runs) = run(0.0, 0.5);
        assert_eq!((out[0].x, runs), (0.5, vec![1, 1, 0, 0]));
        let (out, runs) = run(0.0, 1.0);
        assert_eq!((out[0].x, runs), (1.0, vec![0, 1, 0, 0]));
        let (_, runs) = run(0.5, 0.5);
        assert_eq!(runs, vec![1, 1, 1, 1]);
    }
}
