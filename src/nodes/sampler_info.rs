//! `samplerInfo` — Maya's samplerInfo utility: every per-hit geometric quantity as one node
//! with named outputs (NODES.md §12). Reference: [`DOC`]. The single-output context nodes in
//! geom.rs (`facingRatio`, `uv`, `position`, ...) read the same fields.

use super::{BuildArgs, BuildError, NodeDef, Output, PortType};
use crate::eval::{Frame, Kernel};
use crate::types::Type;
use glam::Vec4;

const DOC: &str = "\
Maya `samplerInfo`: the geometry of the point being shaded, as named outputs:
`samplerInfo().facingRatio`, `samplerInfo().pointCamera`. \"Camera space\" is Maya's: the
camera at the origin looking down -Z, +Y up. No ports; nothing is traced.

| output | type | value |
|---|---|---|
| `facingRatio` | float | abs(N·V) in [0, 1] with the face-forwarded normal |
| `flippedNormal` | bool | the ray hit the back face (the normals were flipped towards the eye) |
| `uvCoord` | vec2 | surface uv (bottom-left origin) with its pixel footprint |
| `pointWorld` | vec3 | hit point, world space |
| `pointObj` | vec3 | hit point, object space |
| `pointCamera` | vec3 | hit point, camera space (`world_to_camera P`) |
| `normalWorld` | vec3 | unit shading normal, world space (face-forwarded) |
| `normalObj` | vec3 | shading normal, object space |
| `normalCamera` | vec3 | unit shading normal, camera space |
| `rayDirection` | vec3 | unit vector from the hit towards the viewer, camera space (shadetree choice, as appleseed's `-I`; Maya's wording suggests eye to point, NODES.md §17.15) |
| `pixelCenter` | vec2 | raster pixel centre, bottom-left origin, `(x + 0.5, H - y - 0.5)`; footprint one pixel |
| `depth` | float | distance from the eye along the ray |
| `footprint` | float | world-space width of the pixel at the hit (what mip-mapped projections use) |

Camera-space directions are normalised after the transform (a degenerate one is 0). In
tests set the geometry with `given` (facing, uv, position, pobject, normal, nobject, view,
depth, pixel); the camera is the identity there, so camera space equals world space.";

const fn out(name: &'static str, ty: Type, doc: &'static str) -> Output {
    Output {
        name,
        ty: PortType::Fixed(ty),
        doc,
    }
}

pub static SAMPLER_INFO: NodeDef = NodeDef {
    name: "samplerInfo",
    aliases: &[],
    category: "context",
    summary:
        "Maya samplerInfo: facing ratio, points and normals in world/object/camera space, uv, pixel",
    doc: DOC,
    inputs: &[],
    variadic: None,
    outputs: &[
        out(
            "facingRatio",
            Type::Float,
            "abs(N·V), 1 facing the eye .. 0 edge-on",
        ),
        out("flippedNormal", Type::Bool, "true on back faces"),
        out("uvCoord", Type::Vec2, "surface uv with its footprint"),
        out("pointWorld", Type::Vec3, "hit point, world space"),
        out("pointObj", Type::Vec3, "hit point, object space"),
        out("pointCamera", Type::Vec3, "hit point, camera space"),
        out(
            "normalWorld",
            Type::Vec3,
            "unit shading normal, world space",
        ),
        out("normalObj", Type::Vec3, "shading normal, object space"),
        out(
            "normalCamera",
            Type::Vec3,
            "unit shading normal, camera space",
        ),
        out(
            "rayDirection",
            Type::Vec3,
            "unit vector towards the viewer, camera space",
        ),
        out(
            "pixelCenter",
            Type::Vec2,
            "pixel centre, bottom-left origin",
        ),
        out("depth", Type::Float, "distance from the eye"),
        out(
            "footprint",
            Type::Float,
            "world-space pixel width at the hit",
        ),
    ],
    services: &[],
    context: true,
    build,
};

fn build(_: &BuildArgs) -> Result<Box<dyn Kernel>, BuildError> {
    Ok(Box::new(SamplerInfo))
}

struct SamplerInfo;

impl Kernel for SamplerInfo {
    fn eval(&self, f: &mut Frame<'_>) {
        let g = f.ctx().geom();
        let cam = g.world_to_camera;
        f.set_float(0, g.facing);
        f.set_bool(1, g.flipped);
        f.set_vec2(2, g.uv, g.uv_footprint);
        f.set_color(3, g.p);
        f.set_color(4, g.p_object);
        f.set_color(5, cam.transform_point3(g.p));
        f.set_color(6, g.n);
        f.set_color(7, g.n_object);
        f.set_color(8, cam.transform_vector3(g.n).normalize_or_zero());
        f.set_color(9, cam.transform_vector3(g.view).normalize_or_zero());
        f.set(10, Vec4::new(g.pixel.x, g.pixel.y, 1.0, 1.0));
        f.set_float(11, g.depth);
        f.set_float(12, g.footprint);
    }
}

#[cfg(test)]
mod tests {
    use crate::eval::GivenContext;
    use crate::nodes::testing::eval_in;
    use glam::{Mat4, Vec2, Vec3, Vec4};

    fn info(ctx: &GivenContext) -> Vec<Vec4> {
        eval_in("samplerInfo", &[], ctx)
    }

    #[test]
    fn facing_ratio_and_flipped_normal() {
        let mut ctx = GivenContext::default();
        ctx.geom.facing = 0.8;
        assert_eq!(info(&ctx)[0], Vec4::splat(0.8));
        assert_eq!(info(&ctx)[1], Vec4::ZERO);
        // back face: N = (0,0,1) seen from V = (0,0,-1): flipped, facing ratio 1
        ctx.geom.flipped = true;
        ctx.geom.facing = 1.0;
        assert_eq!(info(&ctx)[0], Vec4::ONE);
        assert_eq!(info(&ctx)[1], Vec4::ONE);
    }

    #[test]
    fn camera_space_vectors() {
        // camera at world (0, 0, 5) looking down -Z: world (1, 2, 0) -> camera (1, 2, -5)
        let mut ctx = GivenContext::default();
        ctx.geom.world_to_camera = Mat4::from_translation(Vec3::new(0.0, 0.0, -5.0));
        ctx.geom.p = Vec3::new(1.0, 2.0, 0.0);
        let out = info(&ctx);
        assert_eq!(out[3], Vec4::new(1.0, 2.0, 0.0, 0.0));
        assert_eq!(out[5], Vec4::new(1.0, 2.0, -5.0, 0.0));
        // A camera turned +90 degrees about Y looks down world -X; its +X axis is world -Z.
        ctx.geom.world_to_camera = Mat4::from_rotation_y(std::f32::consts::FRAC_PI_2).inverse();
        ctx.geom.n = Vec3::new(0.0, 0.0, 2.0);
        ctx.geom.view = Vec3::X;
        let out = info(&ctx);
        let near = |a: Vec4, b: Vec3| (a.truncate() - b).abs().max_element() <= 1e-6;
        // world +Z is camera -X (and the normal comes out unit length)
        assert!(near(out[8], Vec3::NEG_X), "{}", out[8]);
        // the hit faces the camera: towards the viewer is camera +Z
        assert!(near(out[9], Vec3::Z), "{}", out[9]);
    }

    #[test]
    fn uv_pixel_and_the_rest() {
        let mut ctx = GivenContext::default();
        ctx.geom.uv = Vec2::new(0.25, 0.75);
        ctx.geom.uv_footprint = Vec2::new(0.01, 0.02);
        ctx.geom.pixel = Vec2::new(10.5, 49.5); // raster (10, 0) in a 100x50 image
        ctx.geom.p_object = Vec3::new(-1.0, 0.5, 0.0);
        ctx.geom.n_object = Vec3::X;
        ctx.geom.depth = 12.5;
        ctx.geom.footprint = 0.003;
        let out = info(&ctx);
        assert_eq!(out[2], Vec4::new(0.25, 0.75, 0.01, 0.02));
        assert_eq!(out[4], Vec4::new(-1.0, 0.5, 0.0, 0.0));
        assert_eq!(out[6], Vec4::new(0.0, 0.0, 1.0, 0.0));
        assert_eq!(out[7], Vec4::new(1.0, 0.0, 0.0, 0.0));
        assert_eq!(out[10], Vec4::new(10.5, 49.5, 1.0, 1.0));
        assert_eq!(out[11], Vec4::splat(12.5));
        assert_eq!(out[12], Vec4::splat(0.003));
    }
}
