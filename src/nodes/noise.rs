//! `noise` — seeded 2-D fractal noise over a uv, in [0, 1]. Reference: [`DOC`]. The lattice
//! noise itself is `crate::math::noise` (the texture generators' noise too), so a graph and a
//! generated texture with the same seed see the same pattern.

use super::ports::ports;
use super::{BuildArgs, BuildError, Default, NodeDef, Output, Port, PortType};
use crate::eval::{Frame, Kernel};
use crate::math::{fbm2, NoiseBasis};
use crate::types::Type;

const DOC: &str = "\
Seeded fractal (fBm) lattice noise over a 2-D coordinate, in [0, 1]: a cheap irregularity
for paper grain, wobbling thresholds or jittered layer visibility.

    let grain = noise(frequency: 40, octaves: 3, seed: 7)

**Ports.** `uv` vec2 (default: the surface uv), `frequency` float 1 (lattice cells per uv
unit), `octaves` (constant whole number 1..=16, default 1), `gain` float 0.5 (amplitude
factor per octave), `seed` (constant whole number, default 0), `basis` (constant: `value`
default, or `perlin`). Output `out` float.

**Math.** `n = Σ_o gain^o · basis(2^o · frequency · uv, seed_o) / Σ_o gain^o` (octave seeds
derived from `seed` by hashing). `value` noise is already in [0, 1]; `perlin` noise in
[-1, 1] is remapped by `(n + 1) / 2` (so it is 0.5 on the lattice). Deterministic: the value
depends only on the inputs and the seed, never on the thread or the evaluation order. A
non-finite uv gives 0.5 (shadetree choice: the middle of the range, not NaN). The uv
footprint is ignored (no band limiting: keep `frequency · 2^octaves` below the texel rate).";

const F: PortType = PortType::Fixed(Type::Float);
const I: PortType = PortType::Fixed(Type::Int);

/// Most octaves: beyond 16 the finest octave is below f32 resolution of a unit uv.
const MAX_OCTAVES: i64 = 16;

ports! {
    /// The inputs of `noise`.
    struct Noise {
        UV = Port::new(
            "uv",
            PortType::Fixed(Type::Vec2),
            Default::Context("uv"),
            "where to sample (default: the surface uv)",
        ),
        FREQUENCY = Port::new(
            "frequency",
            F,
            Default::Float(1.0),
            "lattice cells per uv unit",
        ),
        OCTAVES = Port::new(
            "octaves",
            I,
            Default::Int(1),
            "number of octaves, 1 to 16 (a constant)",
        )
        .constant(),
        GAIN = Port::new(
            "gain",
            F,
            Default::Float(0.5),
            "amplitude factor from one octave to the next",
        ),
        SEED = Port::new(
            "seed",
            I,
            Default::Int(0),
            "which pattern (a constant whole number)",
        )
        .constant(),
        BASIS = Port::new(
            "basis",
            PortType::Enum(BASES),
            Default::Enum("value"),
            "value (hashed lattice values) or perlin (gradient noise)",
        )
        .constant(),
    }
}

pub static NOISE: NodeDef = NodeDef {
    name: "noise",
    aliases: &[],
    category: "texture",
    summary: "seeded 2-D fractal value/Perlin noise in [0, 1]",
    doc: DOC,
    inputs: &Noise::PORTS,
    variadic: None,
    outputs: &[Output {
        name: "out",
        ty: F,
        doc: "the noise, in [0, 1]",
    }],
    services: &[],
    context: false,
    build,
};

const BASES: &[&str] = &["value", "perlin"];

fn build(args: &BuildArgs) -> Result<Box<dyn Kernel>, BuildError> {
    let octaves = match args.consts[Noise::OCTAVES] {
        None => 1,
        Some(_) => match args.int(Noise::OCTAVES) {
            Some(n @ 1..=MAX_OCTAVES) => n as u32,
            _ => {
                return Err(BuildError::at(
                    Noise::OCTAVES,
                    format!("`octaves` must be a whole number from 1 to {MAX_OCTAVES}"),
                ))
            }
        },
    };
    let seed = match args.consts[Noise::SEED] {
        None => 0,
        Some(_) => args
            .int(4)
            .and_then(|s| u32::try_from(s).ok())
            .ok_or_else(|| {
                BuildError::at(
                    Noise::SEED,
                    "`seed` must be a whole number from 0 to 4294967295",
                )
            })?,
    };
    let basis = match args.name(Noise::BASIS).unwrap_or("value") {
        "value" => NoiseBasis::Value,
        "perlin" => NoiseBasis::Perlin,
        other => {
            return Err(
                BuildError::at(Noise::BASIS, format!("unknown basis `{other}`"))
                    .hint("use value or perlin"),
            )
        }
    };
    Ok(Box::new(NoiseKernel {
        octaves,
        seed,
        basis,
    }))
}

struct NoiseKernel {
    octaves: u32,
    seed: u32,
    basis: NoiseBasis,
}

impl Kernel for NoiseKernel {
    fn eval(&self, f: &mut Frame<'_>) {
        let p = f.vec2(Noise::UV) * f.float(Noise::FREQUENCY);
        let gain = f.float(Noise::GAIN);
        let n = if p.is_finite() {
            let n = fbm2(p, self.seed, self.basis, self.octaves, gain);
            match self.basis {
                NoiseBasis::Value => n,
                NoiseBasis::Perlin => (n + 1.0) * 0.5,
            }
        } else {
            0.5
        };
        // A negative gain can push the normalised sum out of range: keep the promise.
        f.set_float(
            0,
            if n.is_finite() {
                n.clamp(0.0, 1.0)
            } else {
                0.5
            },
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nodes::testing::build_error;
    use crate::nodes::testing::{e, eval};
    use crate::types::Value;
    use glam::Vec2;

    /// The uv at which a `noise` of `frequency` reads lattice point `(i, j)`.
    fn lattice(i: f32, j: f32, frequency: f32) -> Vec2 {
        Vec2::new(i, j) / frequency
    }

    fn noise(uv: Vec2, freq: f32, octaves: i64, gain: f32, seed: i64, basis: &str) -> f32 {
        eval(
            "noise",
            &[
                Value::Vec2(uv),
                Value::Float(freq),
                Value::Int(octaves),
                Value::Float(gain),
                Value::Int(seed),
                e(basis),
            ],
        )[0]
        .x
    }

    #[test]
    fn it_is_the_synth_fbm_remapped() {
        let uv = Vec2::new(0.37, 0.81);
        for seed in [0, 3] {
            let v = noise(uv, 5.0, 1, 0.5, seed, "value");
            let want = fbm2(uv * 5.0, seed as u32, NoiseBasis::Value, 1, 0.5);
            assert_eq!(v.to_bits(), want.to_bits());
            let p = noise(uv, 5.0, 1, 0.5, seed, "perlin");
            let want = (fbm2(uv * 5.0, seed as u32, NoiseBasis::Perlin, 1, 0.5) + 1.0) * 0.5;
            assert_eq!(p.to_bits(), want.to_bits());
        }
    }

    #[test]
    fn perlin_is_one_half_on_the_lattice() {
        for (i, j) in [(0.0, 0.0), (3.0, -2.0), (7.0, 11.0)] {
            assert_eq!(noise(lattice(i, j, 4.0), 4.0, 1, 0.5, 9, "perlin"), 0.5);
        }
    }

    #[test]
    fn deterministic() {
        let uv = Vec2::new(0.123, 0.456);
        let a = noise(uv, 8.0, 4, 0.5, 42, "perlin");
        let b = noise(uv, 8.0, 4, 0.5, 42, "perlin");
        assert_eq!(a.to_bits(), b.to_bits());
    }

    #[test]
    fn range_over_many_points() {
        let (mut lo, mut hi) = (1.0f32, 0.0f32);
        for k in 0..500 {
            let uv = Vec2::new(k as f32 * 0.0731, k as f32 * 0.0419 - 7.0);
            for basis in ["value", "perlin"] {
                let n = noise(uv, 3.0, 3, 0.5, 1, basis);
                assert!((0.0..=1.0).contains(&n), "{basis} {n} at {uv}");
                lo = lo.min(n);
                hi = hi.max(n);
            }
        }
        assert!(lo < 0.25 && hi > 0.75, "range [{lo}, {hi}] is too narrow");
    }

    #[test]
    fn seed_changes_the_value() {
        let uv = Vec2::new(0.3, 0.7);
        for basis in ["value", "perlin"] {
            assert_ne!(
                noise(uv, 6.0, 2, 0.5, 0, basis),
                noise(uv, 6.0, 2, 0.5, 1, basis),
                "{basis}"
            );
        }
    }

    #[test]
    fn non_finite_uv_is_one_half() {
        assert_eq!(noise(Vec2::NAN, 1.0, 1, 0.5, 0, "value"), 0.5);
    }

    #[test]
    fn bad_constants_are_build_errors() {
        let ins = |oct: i64, seed: i64, basis: &str| {
            vec![
                Value::Vec2(Vec2::ZERO),
                Value::Float(1.0),
                Value::Int(oct),
                Value::Float(0.5),
                Value::Int(seed),
                e(basis),
            ]
        };
        assert_eq!(build_error("noise", &ins(0, 0, "value")).input, Some(2));
        assert_eq!(build_error("noise", &ins(17, 0, "value")).input, Some(2));
        assert_eq!(build_error("noise", &ins(1, -3, "value")).input, Some(4));
        assert_eq!(build_error("noise", &ins(1, 0, "simplex")).input, Some(5));
    }
}
