//! `specular(model, exponent, eccentricity)`: a specular highlight term as a shading
//! parameter (NODES.md §13). The per-light terms the ray tracer
//! evaluates live in [`crate::math::shading`]. Reference text: [`DOC`].

use super::ports::ports;
use super::util_ports::{non_negative, positive};
use super::{BuildArgs, BuildError, Default, NodeDef, Output, Port, PortType};
use crate::eval::{Frame, Kernel, Service, SpecularModel};
use crate::types::Type;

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

const MODELS: &[&str] = &["phong", "blinnphong", "blinn"];

ports! {
    /// The inputs of `specular`.
    struct Specular {
        MODEL = Port::new(
            "model",
            PortType::Enum(MODELS),
            Default::Enum("phong"),
            "phong, blinnphong or blinn",
        )
        .constant(),
        EXPONENT = Port::new(
            "exponent",
            PortType::Fixed(Type::Float),
            Default::Float(20.0),
            "cosine power of phong and blinnphong (>= 0; larger is a smaller spot)",
        )
        .constant(),
        ECCENTRICITY = Port::new(
            "eccentricity",
            PortType::Fixed(Type::Float),
            Default::Float(0.3),
            "highlight size of blinn, in (0, 1]",
        )
        .constant(),
    }
}

pub static SPECULAR: NodeDef = NodeDef {
    name: "specular",
    aliases: &[],
    category: "context",
    summary: "specular highlight term in [0, 1] (Phong, Blinn-Phong, Maya Blinn)",
    doc: DOC,
    inputs: &Specular::PORTS,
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
    let name = args.name(Specular::MODEL).unwrap_or("");
    let model = match name {
        "phong" => SpecularModel::Phong,
        "blinnphong" => SpecularModel::BlinnPhong,
        "blinn" => SpecularModel::Blinn,
        _ => {
            return Err(BuildError::at(
                Specular::MODEL,
                format!("`{name}` is not a specular model"),
            )
            .hint("use one of: phong, blinnphong, blinn"))
        }
    };
    let exponent = non_negative(args, Specular::EXPONENT, "exponent")?;
    let eccentricity = positive(args, Specular::ECCENTRICITY, "eccentricity")?;
    if eccentricity > 1.0 {
        return Err(BuildError::at(
            Specular::ECCENTRICITY,
            format!("`eccentricity` is {eccentricity}, but must be at most 1"),
        )
        .hint("Maya Blinn's eccentricity runs from 0 (tiny spot) to 1 (broad sheen)"));
    }
    let parameter = match model {
        SpecularModel::Blinn => eccentricity,
        SpecularModel::Phong | SpecularModel::BlinnPhong => exponent,
    };
    Ok(Box::new(SpecularKernel { model, parameter }))
}

struct SpecularKernel {
    model: SpecularModel,
    /// The exponent, or the eccentricity for Blinn.
    parameter: f32,
}

impl Kernel for SpecularKernel {
    fn eval(&self, f: &mut Frame<'_>) {
        let s = f.ctx().specular(self.model, self.parameter);
        f.set_float(0, s);
    }
}

#[cfg(test)]
mod tests {
    use crate::eval::GivenContext;
    use crate::nodes::testing::{build_error, eval_probe};
    use crate::nodes::testing::{close, e, eval_in, f};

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
