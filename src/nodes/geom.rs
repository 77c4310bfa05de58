//! Per-hit geometric quantities (Maya `samplerInfo`, NODES.md §12): `facingRatio`, `uv`,
//! `uv1`, `normal`, `position`, `pobject`, `nobject`, `view`, `depth`, `pixel`, `time`,
//! `frame`, `objectId`, `vertexColor`, `baseColor`. Each reads one field of
//! [`Geom`]; none traces rays. `Default::Context("uv")` and friends name these nodes.

use super::{BuildArgs, BuildError, NodeDef, Output, PortType};
use crate::eval::{Frame, Geom, Kernel};
use crate::types::Type;
use glam::Vec4;

/// A node whose single output is a function of the hit's [`Geom`].
struct Read(fn(&Geom) -> Vec4);

impl Kernel for Read {
    fn eval(&self, f: &mut Frame<'_>) {
        let v = (self.0)(f.ctx().geom());
        f.set(0, v);
    }
}

/// A colour with alpha: output 0 the colour, output 1 the alpha as a float.
struct ReadRgba(fn(&Geom) -> Vec4);

impl Kernel for ReadRgba {
    fn eval(&self, f: &mut Frame<'_>) {
        let v = (self.0)(f.ctx().geom());
        f.set_color(0, v.truncate());
        f.set_float(1, v.w);
    }
}

const fn out(ty: Type, doc: &'static str) -> [Output; 1] {
    [Output {
        name: "out",
        ty: PortType::Fixed(ty),
        doc,
    }]
}

const RGBA_OUT: &[Output] = &[
    Output {
        name: "out",
        ty: PortType::Fixed(Type::Color),
        doc: "the colour (linear)",
    },
    Output {
        name: "alpha",
        ty: PortType::Fixed(Type::Float),
        doc: "its alpha",
    },
];

/// Defines a port-less context node reading the geometry through `$read`.
macro_rules! geom_node {
    ($id:ident, $name:literal, $aliases:expr, $kernel:ident, $outputs:expr, $summary:literal,
     $doc:expr, $read:expr) => {
        pub static $id: NodeDef = NodeDef {
            name: $name,
            aliases: $aliases,
            category: "context",
            summary: $summary,
            doc: $doc,
            inputs: &[],
            variadic: None,
            outputs: $outputs,
            services: &[],
            context: true,
            build: |_: &BuildArgs| -> Result<Box<dyn Kernel>, BuildError> {
                Ok(Box::new($kernel($read)))
            },
        };
    };
}

fn vec3(v: glam::Vec3) -> Vec4 {
    v.extend(0.0)
}

geom_node!(
    FACING_RATIO,
    "facingRatio",
    &["facing"],
    Read,
    &out(Type::Float, "abs(N·V), 1 facing the eye .. 0 edge-on"),
    "cosine between the normal and the view direction (Maya samplerInfo.facingRatio)",
    "\
The cosine between the face-forwarded shading normal and the direction to the eye (Maya
`samplerInfo.facingRatio`, NODES.md §12): `abs(N·V)`, 1 where the surface faces the camera, 0
where it is seen edge-on. No ports; output `out` (float, in [0, 1]). A degenerate normal gives
0. The facing-ratio outline of NODES.md §14 is `facingRatio() < θ` (ink below θ) or
`smoothstep(θ − w, θ + w, facingRatio())`. In tests: `given facing = ...`.
Test vectors: N = (0,0,1) with V = (0,0,1) → 1, V = (0, 0.6, 0.8) → 0.8, V = (1,0,0) → 0.",
    |g| Vec4::splat(g.facing)
);

geom_node!(
    UV,
    "uv",
    &["uvCoord"],
    Read,
    &out(Type::Vec2, "the uv with its footprint"),
    "surface uv with its per-pixel footprint (Maya samplerInfo.uvCoord)",
    "\
The surface texture coordinate of the first uv set (Maya `samplerInfo.uvCoord`, bottom-left
origin as in Maya), carrying its per-pixel screen
footprint so textures sampled at it are filtered. The default coordinate of 2D texture nodes.
No ports; output `out` (vec2). A mesh without uvs gives (0, 0). In tests: `given uv = vec2(...)`.",
    |g| Vec4::new(g.uv.x, g.uv.y, g.uv_footprint.x, g.uv_footprint.y)
);

geom_node!(
    UV1,
    "uv1",
    &[],
    Read,
    &out(Type::Vec2, "the second uv, footprint zero"),
    "second uv set (TEXCOORD_1)",
    "\
The second uv set (glTF `TEXCOORD_1`, bottom-left origin), e.g. a lightmap or stroke-direction
layout. No ports; output `out` (vec2). Its footprint is zero (shadetree tracks the footprint of
the first set only), so textures sampled at it are not pre-filtered. In tests: `given uv1 = ...`.",
    |g| Vec4::new(g.uv1.x, g.uv1.y, 0.0, 0.0)
);

geom_node!(
    NORMAL,
    "normal",
    &[],
    Read,
    &out(Type::Vec3, "unit normal, world space"),
    "world-space shading normal, face-forwarded (unit)",
    "\
The unit shading normal in world space, face-forwarded towards the viewer (so a back face seen
by the camera has its normal flipped, Maya's `flippedNormal`). No ports; output `out` (vec3).
In tests: `given normal = vec3(...)`.",
    |g| vec3(g.n)
);

geom_node!(
    POSITION,
    "position",
    &["pointWorld"],
    Read,
    &out(Type::Vec3, "the hit point, world space"),
    "world-space hit point (Maya samplerInfo.pointWorld)",
    "\
The hit point in world space (Maya `samplerInfo.pointWorld`). No ports; output `out` (vec3).
In tests: `given position = vec3(...)`.",
    |g| vec3(g.p)
);

geom_node!(
    POBJECT,
    "pobject",
    &["pointObj"],
    Read,
    &out(Type::Vec3, "the hit point, object space"),
    "object-space hit point (Maya samplerInfo.pointObj)",
    "\
The hit point in the object's own space (Maya `samplerInfo.pointObj`): 3D and triplanar
textures driven by it stick to a moving object. The default coordinate of 3D texture nodes.
No ports; output `out` (vec3). In tests: `given pobject = vec3(...)`.",
    |g| vec3(g.p_object)
);

geom_node!(
    NOBJECT,
    "nobject",
    &[],
    Read,
    &out(Type::Vec3, "the shading normal, object space"),
    "object-space shading normal",
    "\
The shading normal in the object's own space (unit, face-forwarded like `normal`), used for
triplanar blend weights that stick to the object. No ports; output `out` (vec3).
In tests: `given nobject = vec3(...)`.",
    |g| vec3(g.n_object)
);

geom_node!(
    VIEW,
    "view",
    &[],
    Read,
    &out(Type::Vec3, "unit vector towards the eye, world space"),
    "unit vector from the hit towards the eye, world space",
    "\
The unit vector from the hit point towards the eye, in world space (the sign of Maya
`samplerInfo.rayDirection` as appleseed outputs it, NODES.md §12). No ports; output `out`
(vec3). In tests: `given view = vec3(...)`.",
    |g| vec3(g.view)
);

geom_node!(
    DEPTH,
    "depth",
    &[],
    Read,
    &out(Type::Float, "distance from the eye"),
    "distance from the eye to the hit along the ray",
    "\
The distance from the eye to the hit point along the camera ray, in world units (drives
depth-cued line weight or fog-like tone). No ports; output `out` (float). In tests:
`given depth = ...`.",
    |g| Vec4::splat(g.depth)
);

geom_node!(
    PIXEL,
    "pixel",
    &["pixelCenter"],
    Read,
    &out(Type::Vec2, "pixel centre, footprint one pixel"),
    "raster pixel centre, bottom-left origin (Maya samplerInfo.pixelCenter)",
    "\
The raster position of the pixel centre, origin bottom-left (Maya `samplerInfo.pixelCenter`,
`(x + 0.5, H − y − 0.5)` for raster `(x, y)`), for screen-space paper textures. No ports;
output `out` (vec2, footprint one pixel). In tests: `given pixel = vec2(...)`.",
    |g| Vec4::new(g.pixel.x, g.pixel.y, 1.0, 1.0)
);

geom_node!(
    TIME,
    "time",
    &[],
    Read,
    &out(Type::Float, "seconds"),
    "scene time in seconds",
    "\
The scene time of the frame being rendered, in seconds (the animation clock; time-lapse styles
use it as a Barycentric parameter). No ports; output `out` (float). In tests: `given time = ...`.",
    |g| Vec4::splat(g.time)
);

geom_node!(
    FRAME,
    "frame",
    &[],
    Read,
    &out(Type::Float, "frame number"),
    "frame number being rendered",
    "\
The number of the frame being rendered (a float; whole numbers for whole frames). No ports;
output `out` (float). In tests: `given frame = ...`.",
    |g| Vec4::splat(g.frame)
);

geom_node!(
    OBJECT_ID,
    "objectId",
    &[],
    Read,
    &out(Type::Float, "object index, as a float"),
    "index of the object hit",
    "\
The index of the object (mesh instance) hit, in scene order, as a float (exact below 2^24), so
graphs can vary a style per object: `objectId() == 3`. No ports; output `out` (float).
In tests: `given objectid = ...`.",
    |g| Vec4::splat(g.object_id as f32)
);

geom_node!(
    VERTEX_COLOR,
    "vertexColor",
    &[],
    ReadRgba,
    RGBA_OUT,
    "mesh vertex colour (COLOR_0) and alpha",
    "\
The interpolated vertex colour of the mesh (glTF `COLOR_0`, linear), white with alpha 1 when
the mesh has none. No ports; outputs `out` (color) and `alpha` (float). In tests:
`given vertexcolor = rgb(...)` (alpha 1).",
    |g| g.vertex_color
);

geom_node!(
    BASE_COLOR,
    "baseColor",
    &[],
    ReadRgba,
    RGBA_OUT,
    "material base colour (factor × texture) and alpha",
    "\
The glTF material's base colour at the hit: `baseColorFactor` times the base-colour texture
(decoded to linear), white with alpha 1 when absent. Lets a style reuse the scene's own colours:
`lerp(shade, baseColor(), lit)`. No ports; outputs `out` (color) and `alpha` (float).
In tests: `given basecolor = rgb(...)` (alpha 1).",
    |g| g.base_color
);

#[cfg(test)]
mod tests {
    use crate::eval::GivenContext;
    use crate::nodes::testing::eval_in;
    use crate::types::Value;
    use glam::{Vec2, Vec3, Vec4};

    fn given(pairs: &[(&str, Value)]) -> GivenContext {
        let mut ctx = GivenContext::default();
        for (k, v) in pairs {
            ctx.set(k, v).unwrap();
        }
        ctx
    }

    fn read(name: &str, ctx: &GivenContext) -> Vec<Vec4> {
        eval_in(name, &[], ctx)
    }

    #[test]
    fn floats_broadcast() {
        let ctx = given(&[
            ("facing", Value::Float(0.8)),
            ("depth", Value::Float(12.5)),
            ("time", Value::Float(1.25)),
            ("frame", Value::Float(30.0)),
            ("objectid", Value::Int(3)),
        ]);
        assert_eq!(read("facingRatio", &ctx)[0], Vec4::splat(0.8));
        assert_eq!(read("facing", &ctx)[0], Vec4::splat(0.8));
        assert_eq!(read("depth", &ctx)[0], Vec4::splat(12.5));
        assert_eq!(read("time", &ctx)[0], Vec4::splat(1.25));
        assert_eq!(read("frame", &ctx)[0], Vec4::splat(30.0));
        assert_eq!(read("objectId", &ctx)[0], Vec4::splat(3.0));
    }

    #[test]
    fn uv_carries_its_footprint() {
        let mut ctx = given(&[("uv", Value::Vec2(Vec2::new(0.25, 0.75)))]);
        ctx.geom.uv_footprint = Vec2::new(0.01, 0.02);
        assert_eq!(read("uv", &ctx)[0], Vec4::new(0.25, 0.75, 0.01, 0.02));
        let ctx = given(&[("uv1", Value::Vec2(Vec2::new(0.5, 0.125)))]);
        assert_eq!(read("uv1", &ctx)[0], Vec4::new(0.5, 0.125, 0.0, 0.0));
        let ctx = given(&[("pixel", Value::Vec2(Vec2::new(10.5, 49.5)))]);
        assert_eq!(read("pixel", &ctx)[0], Vec4::new(10.5, 49.5, 1.0, 1.0));
    }

    #[test]
    fn vectors() {
        let v = |x, y, z| Value::Vec3(Vec3::new(x, y, z));
        let ctx = given(&[
            ("normal", v(0.0, 1.0, 0.0)),
            ("position", v(1.0, 2.0, 3.0)),
            ("pobject", v(-1.0, 0.5, 0.0)),
            ("nobject", v(1.0, 0.0, 0.0)),
            ("view", v(0.0, 0.6, 0.8)),
        ]);
        assert_eq!(read("normal", &ctx)[0], Vec4::new(0.0, 1.0, 0.0, 0.0));
        assert_eq!(read("position", &ctx)[0], Vec4::new(1.0, 2.0, 3.0, 0.0));
        assert_eq!(read("pobject", &ctx)[0], Vec4::new(-1.0, 0.5, 0.0, 0.0));
        assert_eq!(read("nobject", &ctx)[0], Vec4::new(1.0, 0.0, 0.0, 0.0));
        assert_eq!(read("view", &ctx)[0], Vec4::new(0.0, 0.6, 0.8, 0.0));
    }

    #[test]
    fn colours_with_alpha() {
        let mut ctx = GivenContext::default();
        // no vertex colours: white, opaque
        assert_eq!(
            read("vertexColor", &ctx),
            vec![Vec4::new(1.0, 1.0, 1.0, 0.0), Vec4::ONE]
        );
        ctx.geom.base_color = Vec4::new(0.2, 0.4, 0.6, 0.5);
        assert_eq!(
            read("baseColor", &ctx),
            vec![Vec4::new(0.2, 0.4, 0.6, 0.0), Vec4::splat(0.5)]
        );
    }
}
