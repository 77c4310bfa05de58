//! `place3d` — Maya `place3dTexture`: moves a point into texture space (NODES.md §8).
//! Reference: [`DOC`].

use super::ports::ports;
use super::util_texture::const_vec3;
use super::{BuildArgs, BuildError, Default, NodeDef, Output, Port, PortType};
use crate::eval::{Frame, Kernel};
use crate::types::Type;
use glam::{Mat3, Vec3};

const DOC: &str = "\
Maya `place3dTexture`: the placement of a 3D texture or projection. Maya's node outputs its
`worldInverseMatrix`, which a projection reads as `placementMatrix`; shadetree has no matrix
type (every runtime value is one vec4 register), so `place3d` applies the inverse itself and
outputs the transformed point, which a projection (or any 3D texture) then reads:

    projection(image(\"decal.png\"), place3d(translate: vec3(0, 1, 0), scale: vec3(2, 2, 2)))

**Ports.** `point` vec3 (default `position`, the world hit point). `translate` vec3 (0,0,0),
`rotate` vec3 in degrees (0,0,0; rotate order xyz), `scale` vec3 (1,1,1): constants, so the
inverse is computed once when the graph is built. Output `out` vec3.

**Math.** The placement's world matrix is `M = T R S` (scale, then rotate, then translate;
xyz order: `R = Rz Ry Rx` on column vectors); `out = M^-1 point = S^-1 R^T (point - T)`. The
default texture volume is the cube [-1, 1]^3 in texture space, so a projection with default
placement covers a 2x2x2 region at the origin.

**Edge cases.** A zero scale component makes `M` singular: a build error at `scale`.
Normals are not transformed (the output is a point; a projection's `normal` port takes the
normal in the space of its point).";

ports! {
    /// The inputs of `place3d`.
    struct Place3d {
        POINT = Port::new(
            "point",
            PortType::Fixed(Type::Vec3),
            Default::Context("position"),
            "the point to place (world hit point by default)",
        ),
        TRANSLATE = Port::new(
            "translate",
            PortType::Fixed(Type::Vec3),
            Default::Vec3(0.0, 0.0, 0.0),
            "where the texture volume's centre sits (constant)",
        )
        .constant(),
        ROTATE = Port::new(
            "rotate",
            PortType::Fixed(Type::Vec3),
            Default::Vec3(0.0, 0.0, 0.0),
            "rotation of the volume in degrees, xyz order (constant)",
        )
        .constant(),
        SCALE = Port::new(
            "scale",
            PortType::Fixed(Type::Vec3),
            Default::Vec3(1.0, 1.0, 1.0),
            "size of the volume; no component may be 0 (constant)",
        )
        .constant(),
    }
}

pub static PLACE3D: NodeDef = NodeDef {
    name: "place3d",
    aliases: &["place3dTexture"],
    category: "texture",
    summary: "Maya place3dTexture: the point moved into texture space (inverse of T R S)",
    doc: DOC,
    inputs: &Place3d::PORTS,
    variadic: None,
    outputs: &[Output {
        name: "out",
        ty: PortType::Fixed(Type::Vec3),
        doc: "the point in texture space",
    }],
    services: &[],
    context: false,
    build,
};

/// The inverse placement `p -> S^-1 R^T (p - T)`, precomputed as one 3x3 and a translation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Placement {
    linear: Mat3,
    translate: Vec3,
}

impl Placement {
    /// `None` when a scale component is zero (the placement matrix is singular).
    pub(crate) fn new(translate: Vec3, rotate_degrees: Vec3, scale: Vec3) -> Option<Placement> {
        if scale.cmpeq(Vec3::ZERO).any() {
            return None;
        }
        let r = rotate_degrees * (std::f32::consts::PI / 180.0);
        let rot =
            Mat3::from_rotation_z(r.z) * Mat3::from_rotation_y(r.y) * Mat3::from_rotation_x(r.x);
        Some(Placement {
            linear: Mat3::from_diagonal(scale.recip()) * rot.transpose(),
            translate,
        })
    }

    #[inline]
    pub(crate) fn apply(&self, p: Vec3) -> Vec3 {
        self.linear * (p - self.translate)
    }
}

fn build(args: &BuildArgs) -> Result<Box<dyn Kernel>, BuildError> {
    let t = const_vec3(args, Place3d::TRANSLATE, "translate", Vec3::ZERO)?;
    let r = const_vec3(args, Place3d::ROTATE, "rotate", Vec3::ZERO)?;
    let s = const_vec3(args, Place3d::SCALE, "scale", Vec3::ONE)?;
    let placement = Placement::new(t, r, s).ok_or_else(|| {
        BuildError::at(
            Place3d::SCALE,
            format!("`scale` is {s}: a zero component flattens the texture volume"),
        )
        .hint("the placement is inverted to map points into texture space; use a small non-zero scale instead")
    })?;
    Ok(Box::new(Place3dKernel(placement)))
}

struct Place3dKernel(Placement);

impl Kernel for Place3dKernel {
    fn eval(&self, f: &mut Frame<'_>) {
        let p = f.get(Place3d::POINT).truncate();
        f.set_color(0, self.0.apply(p));
    }
}

#[cfg(test)]
mod tests {
    use crate::nodes::testing::eval;
    use crate::nodes::testing::{close4, try_run, Input};
    use crate::types::Value;
    use glam::{Vec3, Vec4};

    fn v(x: f32, y: f32, z: f32) -> Value {
        Value::Vec3(Vec3::new(x, y, z))
    }

    fn place(p: Value, t: Value, r: Value, s: Value) -> Vec4 {
        eval("place3d", &[p, t, r, s])[0]
    }

    #[test]
    fn nodes_md_vectors() {
        let (zero, one) = (v(0.0, 0.0, 0.0), v(1.0, 1.0, 1.0));
        let identity = place(v(0.3, -0.2, 0.9), zero.clone(), zero.clone(), one.clone());
        assert_eq!(identity, Vec4::new(0.3, -0.2, 0.9, 0.0));
        let moved = place(
            v(1.0, 2.0, 3.0),
            v(1.0, 2.0, 3.0),
            zero.clone(),
            one.clone(),
        );
        assert_eq!(moved, Vec4::ZERO);
        let scaled = place(
            v(1.0, 1.0, 1.0),
            zero.clone(),
            zero.clone(),
            v(2.0, 2.0, 2.0),
        );
        assert_eq!(scaled, Vec4::new(0.5, 0.5, 0.5, 0.0));
        let rotated = place(v(0.0, 1.0, 0.0), zero.clone(), v(0.0, 0.0, 90.0), one);
        close4(rotated, Vec4::new(1.0, 0.0, 0.0, 0.0), 1e-6);
    }

    #[test]
    fn order_is_scale_rotate_translate() {
        // M = T R S with S = (2, 1, 1), Rz 90, T = (1, 0, 0): texture point (1, 0, 0) goes to
        // S -> (2, 0, 0), R -> (0, 2, 0), T -> (1, 2, 0); so world (1, 2, 0) -> (1, 0, 0).
        let p = place(
            v(1.0, 2.0, 0.0),
            v(1.0, 0.0, 0.0),
            v(0.0, 0.0, 90.0),
            v(2.0, 1.0, 1.0),
        );
        close4(p, Vec4::new(1.0, 0.0, 0.0, 0.0), 1e-6);
        // xyz order: R = Rz Ry Rx, so X applies first. Rx 90 then Rz 90 sends texture +Y to
        // (Rx) +Z, then (Rz) +Z; texture +Z goes to -Y then (Rz) +X. So world +X -> +Z.
        let p = place(
            v(1.0, 0.0, 0.0),
            v(0.0, 0.0, 0.0),
            v(90.0, 0.0, 90.0),
            v(1.0, 1.0, 1.0),
        );
        close4(p, Vec4::new(0.0, 0.0, 1.0, 0.0), 1e-6);
    }

    #[test]
    fn zero_scale_is_a_build_error_at_scale() {
        let ctx = crate::eval::GivenContext::default();
        let ins = vec![
            Input::Reg(Vec4::ZERO),
            v(0.0, 0.0, 0.0).into(),
            v(0.0, 0.0, 0.0).into(),
            v(1.0, 0.0, 1.0).into(),
        ];
        let err = try_run("place3d", ins, &ctx).unwrap_err();
        assert_eq!(err.input, Some(3));
        assert!(err.message.contains("scale"), "{}", err.message);
        let ins = vec![
            Input::Reg(Vec4::ZERO),
            v(f32::NAN, 0.0, 0.0).into(),
            v(0.0, 0.0, 0.0).into(),
            v(1.0, 1.0, 1.0).into(),
        ];
        assert_eq!(try_run("place3d", ins, &ctx).unwrap_err().input, Some(1));
    }
}
