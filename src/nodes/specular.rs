//! `specular(model, exponent, eccentricity)`: a specular highlight term as a shading
//! parameter (NODES.md §13). Owns [`phong`], [`blinn_phong`], [`blinn77`] and [`blinn`], the
//! per-light terms the ray tracer evaluates. Reference text: [`DOC`].

use super::util_ports::{non_negative, positive};
use super::{BuildArgs, BuildError, Default, NodeDef, Output, Port, PortType};
use crate::eval::{Frame, Kernel, Service, SpecularModel};
use crate::types::Type;
use glam::Vec3;

/// The reference shown by `shadetree nodes specular`.
pub const DOC: &str = "\
A specular highlight term in [0, 1], for use as a Barycentric parameter (`t` of a highlight
ramp, or `specular() > 0.9` for a hard toon spot), not as an energy-conserving BRDF
(NODES.md §13). With several lights the strongest term counts: `t = max_l t_l`.

Ports (constants): `model` (`phong | blinnphong | blinn`, default `phong`), `exponent` (float,
default 20, >= 0: Phong's `cosinePower`, used by phong and blinnphong), `eccentricity` (float,
default 0.3, in (0, 1]: Maya Blinn's highlight size, used by blinn). Output `out` (float).

With `N` the face-forwarded unit normal, `L` the unit direction to the light, `V` to the eye,
and every term 0 when `N·L <= 0` (light below the horizon):

- `phong`:      `R = 2(N·L)N − L`,  `t = max(0, R·V)^exponent`
- `blinnphong`: `H = normalize(L + V)`,  `t = max(0, N·H)^exponent`
- `blinn`:      Blinn (1977) Trowbridge–Reitz distribution with `c = eccentricity`,
                `t = D = (c² / ((N·H)²(c² − 1) + 1))²`, which is 1 at `N·H = 1`. Maya's
                `specularRollOff` (unpublished) is not applied.

Test vectors (`N = (0,0,1)`, `L = (0, 0.6, 0.8)`): `V = (0, −0.6, 0.8)` → phong 1, blinnphong 1;
`V = (0,0,1)` → phong(20) 0.011529, phong(1) 0.8, blinnphong(20) 0.348678; blinn D with
c = 0.3 at N·H = 1, 0.948683, 0.5 → 1, 0.247244, 0.013573. In tests: `given specular = ...`.";

/// Phong: `max(0, R·V)^n` with `R = 2(N·L)N − L`; 0 when `N·L <= 0`.
pub fn phong(n: Vec3, l: Vec3, v: Vec3, exponent: f32) -> f32 {
    let nl = n.dot(l);
    if nl <= 0.0 {
        return 0.0;
    }
    let r = 2.0 * nl * n - l;
    r.dot(v).max(0.0).powf(exponent)
}

/// The unit half vector, `None` when `L` and `V` are opposite.
fn half(l: Vec3, v: Vec3) -> Option<Vec3> {
    (l + v).try_normalize()
}

/// Blinn–Phong: `max(0, N·H)^n` with `H = normalize(L + V)`; 0 when `N·L <= 0`.
pub fn blinn_phong(n: Vec3, l: Vec3, v: Vec3, exponent: f32) -> f32 {
    match half(l, v) {
        Some(h) if n.dot(l) > 0.0 => n.dot(h).max(0.0).powf(exponent),
        _ => 0.0,
    }
}

/// Blinn (1977) Trowbridge–Reitz distribution `D(N·H) = (c² / ((N·H)²(c² − 1) + 1))²`.
pub fn blinn77(n_dot_h: f32, eccentricity: f32) -> f32 {
    let c2 = eccentricity * eccentricity;
    let d = c2 / (n_dot_h * n_dot_h * (c2 - 1.0) + 1.0);
    d * d
}

/// Maya Blinn as a parameter: [`blinn77`] at `N·H`; 0 when `N·L <= 0`.
pub fn blinn(n: Vec3, l: Vec3, v: Vec3, eccentricity: f32) -> f32 {
    match half(l, v) {
        Some(h) if n.dot(l) > 0.0 => blinn77(n.dot(h).max(0.0), eccentricity),
        _ => 0.0,
    }
}

/// The term of `model` for one light; `exponent` is the eccentricity for [`SpecularModel::Blinn`]
/// (as [`crate::eval::ShadingContext::specular`] receives it).
pub fn specular_term(model: SpecularModel, n: Vec3, l: Vec3, v: Vec3, exponent: f32) -> f32 {
    match model {
        SpecularModel::Phong => phong(n, l, v, exponent),
        SpecularModel::BlinnPhong => blinn_phong(n, l, v, exponent),
        SpecularModel::Blinn => blinn(n, l, v, exponent),
    }
}

const MODELS: &[&str] = &["phong", "blinnphong", "blinn"];

pub static SPECULAR: NodeDef = NodeDef {
    name: "specular",
    aliases: &[],
    category: "context",
    summary: "specular highlight term in [0, 1] (Phong, Blinn-Phong, Maya Blinn)",
    doc: DOC,
    inputs: &[
        Port::new(
            "model",
            PortType::Enum(MODELS),
            Default::Enum("phong"),
            "phong, blinnphong or blinn",
        )
        .constant(),
        Port::new(
            "exponent",
            PortType::Fixed(Type::Float),
            Default::Float(20.0),
            "cosine power of phong and blinnphong (>= 0; larger is a smaller spot)",
        )
        .constant(),
        Port::new(
            "eccentricity",
            PortType::Fixed(Type::Float),
            Default::Float(0.3),
            "highlight size of blinn, in (0, 1]",
        )
        .constant(),
    ],
    variadic: None,
    outputs: &[Output {
        name: "out",
        ty: PortType::Fixed(Type::Float),
        doc: "the strongest term over the lights, 0..1",
    }],
    services: &[Service::Specular],
    context: true,
    build: build_specular,
};

fn build_specular(args: &BuildArgs) -> Result<Box<dyn Kernel>, BuildError> {
    let name = args.name(0).unwrap_or("");
    let model = match name {
        "phong" => SpecularModel::Phong,
        "blinnphong" => SpecularModel::BlinnPhong,
        "blinn" => SpecularModel::Blinn,
        _ => {
            return Err(
                BuildError::at(0, format!("`{name}` is not a specular model"))
                    .hint("use one of: phong, blinnphong, blinn"),
            )
        }
    };
    let exponent = non_negative(args, 1, "exponent")?;
    let eccentricity = positive(args, 2, "eccentricity")?;
    if eccentricity > 1.0 {
        return Err(BuildError::at(
            2,
            format!("`eccentricity` is {eccentricity}, but must be at most 1"),
        )
        .hint("Maya Blinn's eccentricity runs from 0 (tiny spot) to 1 (broad sheen)"));
    }
    let parameter = match model {
        SpecularModel::Blinn => eccentricity,
        SpecularModel::Phong | SpecularModel::BlinnPhong => exponent,
    };
    Ok(Box::new(Specular { model, parameter }))
}

struct Specular {
    model: SpecularModel,
    /// The exponent, or the eccentricity for Blinn.
    parameter: f32,
}

impl Kernel for Specular {
    fn eval(&self, f: &mut Frame<'_>) {
        let s = f.ctx().specular(self.model, self.parameter);
        f.set_float(0, s);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eval::GivenContext;
    use crate::nodes::testing::{close, e, eval_in, f};
    use crate::nodes::util_test::{build_error, eval_probe};

    const N: Vec3 = Vec3::Z;
    const L: Vec3 = Vec3::new(0.0, 0.6, 0.8);
    const MIRROR: Vec3 = Vec3::new(0.0, -0.6, 0.8);

    #[test]
    fn phong_vectors() {
        close(phong(N, L, MIRROR, 20.0), 1.0, 1e-5);
        close(phong(N, L, Vec3::Z, 20.0), 0.011529, 1e-5);
        close(phong(N, L, Vec3::Z, 1.0), 0.8, 1e-6);
    }

    #[test]
    fn blinn_phong_vectors() {
        close(blinn_phong(N, L, MIRROR, 20.0), 1.0, 1e-5);
        close(blinn_phong(N, L, Vec3::Z, 20.0), 0.348678, 1e-5);
    }

    #[test]
    fn blinn77_vectors() {
        close(blinn77(1.0, 0.3), 1.0, 1e-6);
        close(blinn77(0.948683, 0.3), 0.247244, 1e-5);
        close(blinn77(0.5, 0.3), 0.013573, 1e-5);
        // through the vectors: N·H = 0.948683 for V = N
        close(blinn(N, L, Vec3::Z, 0.3), 0.247244, 1e-5);
        close(blinn(N, L, MIRROR, 0.3), 1.0, 1e-5);
    }

    #[test]
    fn light_below_the_horizon_gives_zero() {
        let below = Vec3::new(0.0, 0.6, -0.8);
        for m in [
            SpecularModel::Phong,
            SpecularModel::BlinnPhong,
            SpecularModel::Blinn,
        ] {
            close(specular_term(m, N, below, Vec3::Z, 0.3), 0.0, 0.0);
        }
        // L opposite V: no half vector
        close(blinn_phong(N, Vec3::Z, -Vec3::Z, 20.0), 0.0, 0.0);
    }

    #[test]
    fn node_reads_the_context() {
        let ctx = GivenContext {
            specular: 0.95,
            ..GivenContext::default()
        };
        let r = eval_in("specular", &[e("phong"), f(20.0), f(0.3)], &ctx);
        close(r[0].x, 0.95, 0.0);
    }

    #[test]
    fn parameters_reach_the_service() {
        close(
            eval_probe("specular", &[e("phong"), f(40.0), f(0.3)])[0].x,
            40.0,
            0.0,
        );
        close(
            eval_probe("specular", &[e("blinnphong"), f(8.0), f(0.3)])[0].x,
            108.0,
            0.0,
        );
        // blinn passes the eccentricity, not the exponent
        close(
            eval_probe("specular", &[e("blinn"), f(20.0), f(0.25)])[0].x,
            200.25,
            0.0,
        );
    }

    #[test]
    fn bad_parameters_are_build_errors() {
        assert_eq!(
            build_error("specular", &[e("cook"), f(20.0), f(0.3)]).input,
            Some(0)
        );
        assert_eq!(
            build_error("specular", &[e("phong"), f(-1.0), f(0.3)]).input,
            Some(1)
        );
        assert_eq!(
            build_error("specular", &[e("blinn"), f(20.0), f(0.0)]).input,
            Some(2)
        );
        let err = build_error("specular", &[e("blinn"), f(20.0), f(1.5)]);
        assert_eq!(err.input, Some(2));
        assert!(err.message.contains("at most 1"), "{}", err.message);
    }
}
