//! `luminance(shadows, light)` (alias `surfaceLuminance`): Maya's surfaceLuminance, the light
//! arriving at the surface. Owns [`surface_luminance`], the sum the ray tracer evaluates.
//! Reference text: [`DOC`].

use super::luma::lum_maya;
use super::util_ports::light_index;
use super::{BuildArgs, BuildError, Default, NodeDef, Output, Port, PortType};
use crate::eval::{Frame, Kernel, Service};
use crate::types::Type;
use glam::Vec3;

/// The reference shown by `shadetree nodes luminance`.
pub const DOC: &str = "\
The luminance of the light arriving at the shaded point (Maya `surfaceLuminance`,
NODES.md §11): all the light sources shining on it and the angle at which they shine, without
specular and without the surface's own colour. The `t` of luminance ramps (charcoal tones,
hatching density, toon bands).

Ports (constants): `shadows` (bool, default true: blocked light does not count), `light` (int,
default -1: every light; `n`: only light `n`, in scene order).
Output `outValue` (float), as Maya's node (it has no `outColor`).

    E = Σ_lights [ambient_l]·I_l + [diffuse_l]·I_l·max(0, N·L_l)
    outValue = lumMaya(E) = 0.3·E.r + 0.59·E.g + 0.11·E.b

`N` is the face-forwarded unit shading normal, `L_l` the unit direction to light `l`, `I_l` its
colour × intensity × distance falloff (inverse square for point and spot lights), times
`1 − shadowFraction` when `shadows` is true.

Not clamped: two lights can give more than 1, so put `saturate` before a ramp. No lights: 0.
A back-facing hit uses the face-forwarded normal, so a thin sheet lit from behind is dark on
the side the camera sees. In tests and `shadetree eval` the value is `given luminance = ...`.

Test vectors (one directional light): white, N·L = 0.5 → 0.5; red, N·L = 0.5 → 0.15;
light behind → 0; N·L = 1 with half shadow → 0.5 (1.0 with `shadows: false`); two white
lights at N·L = 0.8 → 1.6; ambient-only white light of intensity 0.2 → 0.2.";

/// One light as seen from the shaded point, for [`surface_luminance`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IncidentLight {
    /// Colour × intensity × distance falloff, before shadowing (Maya `preShadowIntensity`).
    pub intensity: Vec3,
    /// Unit direction from the point to the light (ignored by purely ambient lights).
    pub to_light: Vec3,
    /// Fraction of the light blocked, in [0, 1] (Maya `lightShadowFraction`).
    pub shadow: f32,
    /// Contributes regardless of direction (Maya `lightAmbient`).
    pub ambient: bool,
    /// Contributes `max(0, N·L)` (Maya `lightDiffuse`).
    pub diffuse: bool,
}

/// NODES.md §11: `lumMaya(Σ [ambient]·I + [diffuse]·I·max(0, N·L))`, with `I` the intensity
/// times `1 − shadow` when `shadows` is true. `n` is the face-forwarded unit shading normal.
pub fn surface_luminance(
    lights: impl IntoIterator<Item = IncidentLight>,
    n: Vec3,
    shadows: bool,
) -> f32 {
    let e: Vec3 = lights
        .into_iter()
        .map(|l| {
            let i = if shadows {
                l.intensity * (1.0 - l.shadow)
            } else {
                l.intensity
            };
            let ambient = if l.ambient { 1.0 } else { 0.0 };
            let diffuse = if l.diffuse {
                n.dot(l.to_light).max(0.0)
            } else {
                0.0
            };
            i * (ambient + diffuse)
        })
        .sum();
    lum_maya(e)
}

pub static LUMINANCE: NodeDef = NodeDef {
    name: "luminance",
    aliases: &["surfaceLuminance"],
    category: "context",
    summary: "luminance of the incident light (Maya surfaceLuminance), unclamped",
    doc: DOC,
    inputs: &[
        Port::new(
            "shadows",
            PortType::Fixed(Type::Bool),
            Default::Bool(true),
            "whether blocked light is left out",
        )
        .constant(),
        Port::new(
            "light",
            PortType::Fixed(Type::Int),
            Default::Int(-1),
            "-1 for every light, else the index of one light",
        )
        .constant(),
    ],
    variadic: None,
    outputs: &[Output {
        name: "outValue",
        ty: PortType::Fixed(Type::Float),
        doc: "lumMaya of the incident light (0 dark, 1 a white light head-on)",
    }],
    services: &[Service::Luminance],
    context: true,
    build: build_luminance,
};

fn build_luminance(args: &BuildArgs) -> Result<Box<dyn Kernel>, BuildError> {
    let shadows = args
        .bool(0)
        .ok_or_else(|| BuildError::at(0, "`shadows` must be a constant true or false"))?;
    Ok(Box::new(Luminance {
        shadows,
        light: light_index(args, 1)?,
    }))
}

struct Luminance {
    shadows: bool,
    light: Option<u32>,
}

impl Kernel for Luminance {
    fn eval(&self, f: &mut Frame<'_>) {
        let l = f.ctx().luminance(self.shadows, self.light);
        f.set_float(0, l);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eval::GivenContext;
    use crate::nodes::testing::{close, eval_in, f};
    use crate::nodes::util_test::{build_error, eval_probe};
    use crate::types::Value;

    /// A directional light at `N·L = cos` for `N = +Z`.
    fn directional(rgb: Vec3, cos: f32, shadow: f32) -> IncidentLight {
        IncidentLight {
            intensity: rgb,
            to_light: Vec3::new((1.0 - cos * cos).max(0.0).sqrt(), 0.0, cos),
            shadow,
            ambient: false,
            diffuse: true,
        }
    }

    const N: Vec3 = Vec3::Z;

    #[test]
    fn nodes_md_vectors() {
        let lum = |ls: &[IncidentLight], s| surface_luminance(ls.iter().copied(), N, s);
        close(lum(&[directional(Vec3::ONE, 0.5, 0.0)], true), 0.5, 1e-6);
        close(lum(&[directional(Vec3::X, 0.5, 0.0)], true), 0.15, 1e-6);
        close(lum(&[directional(Vec3::ONE, -0.3, 0.0)], true), 0.0, 0.0);
        close(lum(&[directional(Vec3::ONE, 1.0, 0.5)], true), 0.5, 1e-6);
        close(lum(&[directional(Vec3::ONE, 1.0, 0.5)], false), 1.0, 1e-6);
        let two = [directional(Vec3::ONE, 0.8, 0.0); 2];
        close(lum(&two, true), 1.6, 1e-5);
        let ambient = IncidentLight {
            intensity: Vec3::splat(0.2),
            to_light: -Vec3::Z,
            shadow: 0.0,
            ambient: true,
            diffuse: false,
        };
        close(lum(&[ambient], true), 0.2, 1e-6);
        close(lum(&[], true), 0.0, 0.0);
    }

    #[test]
    fn node_reads_the_context() {
        let ctx = GivenContext {
            luminance: 0.3,
            ..GivenContext::default()
        };
        let r = eval_in("luminance", &[Value::Bool(true), Value::Int(-1)], &ctx);
        assert_eq!(r[0], glam::Vec4::splat(0.3));
        let r = eval_in(
            "surfaceLuminance",
            &[Value::Bool(false), Value::Int(0)],
            &ctx,
        );
        close(r[0].x, 0.3, 0.0);
    }

    #[test]
    fn parameters_reach_the_service() {
        close(
            eval_probe("luminance", &[Value::Bool(true), Value::Int(-1)])[0].x,
            -9.0,
            0.0,
        );
        close(
            eval_probe("luminance", &[Value::Bool(false), Value::Int(2)])[0].x,
            20.0,
            0.0,
        );
    }

    #[test]
    fn bad_light_index_is_a_build_error() {
        let e = build_error("luminance", &[Value::Bool(true), Value::Int(-2)]);
        assert_eq!(e.input, Some(1));
        assert!(e.message.contains("-2"), "{}", e.message);
        let e = build_error("luminance", &[Value::Bool(true), f(1.5)]);
        assert_eq!(e.input, Some(1));
        assert!(e.message.contains("whole number"), "{}", e.message);
    }
}
