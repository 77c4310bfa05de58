//! `projection` — Maya's projection node: uvs for an image from a 3D point (NODES.md §9.1).
//! Reference: [`DOC`].

use super::balance::{FileBalance, FileBalancePorts};
use super::ports::ports;
use super::util_texture::{self, COLORSPACE, DEFAULT_COLOR, FILTER};
use super::{BuildArgs, BuildError, Default, NodeDef, Output, Port, PortType};
use crate::eval::{Frame, Kernel, Service};
use crate::scene::{DepthMap, Projector};
use crate::texture::{Filter, Texture, Wrap};
use crate::types::Type;
use glam::{Mat4, Vec2, Vec3};
use std::sync::Arc;

const DOC: &str = "\
Maya `projection`: computes the uv of an image from a 3D point in texture space and returns
the image's colour. Place it with `place3d` (Maya wires `place3dTexture.worldInverseMatrix`
into `placementMatrix`; shadetree transforms the point instead):

    projection(image(\"map.png\"), place3d(scale: vec3(5, 5, 5)), type: spherical)

**Ports.** `file` texture (constant, required). `point` vec3 (default `position`; usually a
`place3d`). `normal` vec3 (default `normal`; only `type: triplanar` reads it: give it in the
space of `point`). `uv` vec2 (default the surface uv; only `type: off` reads it). `type`
(constant, default `planar`): `off planar spherical cylindrical ball cubic triplanar
concentric perspective` (Maya's enum; `concentric` is Maya's noise-driven rings, not
reproducible from public sources: a build error). `uAngle` 180, `vAngle` 90 (degrees;
spherical and cylindrical). `fov` 54.43 (degrees, constant; perspective: the horizontal
field of view of the projecting camera, Maya's default 35 mm camera). `footprintScale` 1
(texture-space units per world unit along `point`: 1/s under a `place3d` of uniform scale
s; it only scales the pixel footprint that picks the mip level). `colorspace`, `filter`
(default trilinear), `wrap` (default periodic; a perspective projection usually wants
`constant`), `defaultColor` (0.5 grey) and the colour balance of `image`.

**Projectors.** `camera` (string, constant, default empty) names a recipe `[[projector]]`: a
camera fixed in the scene, independent of the render camera, so the render camera may move
while the image stays on the geometry (the time-lapse paintings' camera projection):

    projection(image(\"noon.png\"), camera: \"painting\", occlusion: true, wrap: constant)

The point (world space) is seen through the projector as `perspective` sees it through the
render camera, with the projector's vertical `fov` and `aspect` (absent: the image's);
`type` must be left out or `perspective`, and `fov` is not read. `occlusion` (bool,
constant, default false): a ray from the hit to the projector's eye decides whether the
projector sees the point; where it does not (something in between, or the surface faces
away) the result is `defaultColor`. A projector with a `depth` image (what it saw when the
image was made) keeps a texel on the surface it was painted on: a hit outside the depths of
the 2 x 2 texels around its uv (give or take the projector's `tolerance`, a fraction of the
distance) takes the nearest texel within 8 that agrees with its distance, else
`defaultColor` (a boat that bobbed off its painted place, a proxy edge that misses the
painted one). A name the recipe has no projector for is a build error
naming the recipe and the name. Where there is no recipe (check, test, eval, swatch, a glTF
render) there are no projectors and the node gives `defaultColor`; `given seen = 0` makes
`occlusion` hide the point in tests.

**Outputs.** `outColor`, `outAlpha`, as `image`.

**Math.** `p = point`, `r(x) = (1 + x) / 2`:

| type | (u, v) |
|---|---|
| `off` | the `uv` port |
| `planar` | (r(p.x), r(p.y)): along texture Z |
| `spherical` | q = normalize(p); (r(atan2(q.x, q.z) / uAngle), r(atan2(q.y, hypot(q.x, q.z)) / vAngle)) |
| `cylindrical` | q = normalize(p); (r(atan2(q.x, q.z) / uAngle), r(q.y)) (shadetree choice, NODES.md §17.11) |
| `ball` | q = normalize(normalize(p) + (0,0,1)); (r(q.x), r(q.y)) |
| `cubic` | the dominant axis of abs(p) (ties X, Y, Z): X (p.z, p.y), Y (p.x, p.z), Z (p.x, p.y), each divided by that abs component, then r |
| `triplanar` | as cubic but the axis is the normal's dominant one and nothing is divided: a hard switch (Maya's); for a blend use the `triplanar` node |
| `perspective` | the render camera's view of `point` (world space): `p_c = world_to_camera p`; `p_c.z >= 0` (behind the camera) gives `defaultColor`; else `(r(x / -z / tan(fov/2)), r(y / -z / tan(vfov/2)))` with the image fitted horizontally: `tan(vfov/2) = tan(fov/2) / aspect`, aspect = image width / height |

A point that has no direction (the origin for spherical, cylindrical, ball, cubic) gives a
NaN uv, hence `defaultColor`, as does any non-finite uv or a `constant` wrap outside [0, 1].

**Filtering.** The uv footprint is the pixel's world-space footprint times `footprintScale`
times the projection's rate of change of uv at `p` (isotropic estimates: planar 1/2;
spherical 1/(2 uAngle hypot(p.x, p.z)) by 1/(2 vAngle |p|); cylindrical the same by 1/(2|p|);
ball 1/(2|p|); cubic 1/(2a); triplanar 1/2; perspective 1/(2 (-z) tan(fov/2)) by
1/(2 (-z) tan(vfov/2))); `off` uses the uv's own footprint.";

const TYPES: &[&str] = &[
    "off",
    "planar",
    "spherical",
    "cylindrical",
    "ball",
    "cubic",
    "triplanar",
    "concentric",
    "perspective",
];

const F: PortType = PortType::Fixed(Type::Float);

ports! {
    /// The inputs of `projection`.
    struct Projection {
        FILE = util_texture::file_port("the image to project"),
        POINT = Port::new(
            "point",
            PortType::Fixed(Type::Vec3),
            Default::Context("position"),
            "the point in texture space (usually a place3d); read unless type is off",
        )
        .lazy(),
        NORMAL = Port::new(
            "normal",
            PortType::Fixed(Type::Vec3),
            Default::Context("normal"),
            "the normal in the space of point; read by type triplanar only",
        )
        .lazy(),
        UV = Port::new(
            "uv",
            PortType::Fixed(Type::Vec2),
            Default::Context("uv"),
            "the uv passed through by type off",
        )
        .lazy(),
        TYPE = Port::new(
            "type",
            PortType::Enum(TYPES),
            Default::Enum("planar"),
            "off, planar, spherical, cylindrical, ball, cubic, triplanar, perspective",
        )
        .constant(),
        U_ANGLE = Port::new(
            "uAngle",
            F,
            Default::Float(180.0),
            "degrees of longitude the image spans (spherical, cylindrical)",
        ),
        V_ANGLE = Port::new(
            "vAngle",
            F,
            Default::Float(90.0),
            "degrees of latitude the image spans (spherical)",
        ),
        FOV = Port::new(
            "fov",
            F,
            Default::Float(54.43),
            "horizontal field of view in degrees of the projecting camera (perspective)",
        )
        .constant(),
        FOOTPRINT_SCALE = Port::new(
            "footprintScale",
            F,
            Default::Float(1.0),
            "texture-space units per world unit along point (1/s under a place3d of scale s), for mip selection",
        ),
        CAMERA = Port::new(
            "camera",
            PortType::Fixed(Type::String),
            Default::Str(""),
            "a recipe [[projector]] to project from (fixed in the scene); empty: type decides",
        )
        .constant(),
        OCCLUSION = Port::new(
            "occlusion",
            PortType::Fixed(Type::Bool),
            Default::Bool(false),
            "with camera: points the projector cannot see get defaultColor (a ray to its eye)",
        )
        .constant(),
        COLORSPACE = COLORSPACE,
        FILTER = FILTER,
        WRAP = util_texture::wrap_port(
            "wrap",
            "address mode of both axes: periodic, clamp, mirror, constant",
        ),
        DEFAULT_COLOR = DEFAULT_COLOR,
        BALANCE: FileBalancePorts,
    }
}

pub static PROJECTION: NodeDef = NodeDef {
    name: "projection",
    aliases: &[],
    category: "texture",
    summary: "Maya projection: planar, spherical, cylindrical, ball, cubic, triplanar or camera uvs for an image",
    doc: DOC,
    inputs: &Projection::PORTS,
    variadic: None,
    outputs: &[
        Output {
            name: "outColor",
            ty: PortType::Fixed(Type::Color),
            doc: "the projected image's colour after colour balance",
        },
        Output {
            name: "outAlpha",
            ty: F,
            doc: "its alpha after colour balance",
        },
    ],
    services: &[Service::Seen],
    context: true,
    build,
};

/// Where the projected point is seen from.
#[derive(Clone, Debug)]
enum Eye {
    /// The mapping works on the point as given (or the render camera's view, `perspective`).
    Own,
    /// A recipe projector: world to projector space, its eye, whether to test occlusion,
    /// and what it saw when the image was made (`[[projector]] depth`).
    Projector {
        world_to_projector: Mat4,
        position: Vec3,
        occlusion: bool,
        depth: Option<Arc<DepthMap>>,
    },
    /// `camera` names a projector but the build has no scene: always `defaultColor`.
    Nowhere,
}

/// How the point becomes a uv.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Mapping {
    Off,
    Planar,
    Spherical,
    Cylindrical,
    Ball,
    Cubic,
    Triplanar,
    /// `tan(hfov/2)` and `tan(vfov/2)`.
    Perspective {
        tan_h: f32,
        tan_v: f32,
    },
}

/// `[-1, 1] -> [0, 1]`.
#[inline]
fn r(x: f32) -> f32 {
    (1.0 + x) * 0.5
}

/// The plane coordinates `(s, t)` of the dominant axis of `d` (ties: X, then Y, then Z) and
/// the absolute value of that component.
#[inline]
fn dominant(d: Vec3, p: Vec3) -> (Vec2, f32) {
    let a = d.abs();
    if a.x >= a.y && a.x >= a.z {
        (Vec2::new(p.z, p.y), a.x)
    } else if a.y >= a.z {
        (Vec2::new(p.x, p.z), a.y)
    } else {
        (Vec2::new(p.x, p.y), a.z)
    }
}

impl Mapping {
    /// The uv of texture-space point `p` (camera-space for perspective) and the rate of change
    /// of uv per unit of `p`, for the footprint. `angles` are `(uAngle, vAngle)` in radians;
    /// `n` is the normal (triplanar only).
    pub(crate) fn uv(self, p: Vec3, n: Vec3, angles: Vec2) -> (Vec2, Vec2) {
        match self {
            Mapping::Off => (Vec2::ZERO, Vec2::ZERO),
            Mapping::Planar => (Vec2::new(r(p.x), r(p.y)), Vec2::splat(0.5)),
            Mapping::Spherical | Mapping::Cylindrical => {
                let len = p.length();
                let q = p / len;
                let rho = q.x.hypot(q.z);
                let u = r(q.x.atan2(q.z) / angles.x);
                let du = 0.5 / (angles.x * rho * len);
                if self == Mapping::Spherical {
                    let v = r(q.y.atan2(rho) / angles.y);
                    (Vec2::new(u, v), Vec2::new(du, 0.5 / (angles.y * len)))
                } else {
                    (Vec2::new(u, r(q.y)), Vec2::new(du, 0.5 / len))
                }
            }
            Mapping::Ball => {
                let len = p.length();
                let q = (p / len + Vec3::Z).normalize();
                (Vec2::new(r(q.x), r(q.y)), Vec2::splat(0.5 / len))
            }
            Mapping::Cubic => {
                let (st, a) = dominant(p, p);
                let uv = st / a;
                (Vec2::new(r(uv.x), r(uv.y)), Vec2::splat(0.5 / a))
            }
            Mapping::Triplanar => {
                let (st, _) = dominant(n, p);
                (Vec2::new(r(st.x), r(st.y)), Vec2::splat(0.5))
            }
            Mapping::Perspective { tan_h, tan_v } => {
                // On or behind the camera plane (NaN falls through to a NaN uv anyway).
                if p.z >= 0.0 {
                    return (Vec2::NAN, Vec2::ZERO);
                }
                let depth = -p.z;
                let uv = Vec2::new(r(p.x / depth / tan_h), r(p.y / depth / tan_v));
                (uv, Vec2::new(0.5 / (depth * tan_h), 0.5 / (depth * tan_v)))
            }
        }
    }
}

fn build(args: &BuildArgs) -> Result<Box<dyn Kernel>, BuildError> {
    // The type is checked before the file loads: it is wrong whatever the file holds.
    let mut projection = match args.name(Projection::TYPE).unwrap_or("planar") {
        "off" => Mapping::Off,
        "planar" => Mapping::Planar,
        "spherical" => Mapping::Spherical,
        "cylindrical" => Mapping::Cylindrical,
        "ball" => Mapping::Ball,
        "cubic" => Mapping::Cubic,
        "triplanar" => Mapping::Triplanar,
        "perspective" => {
            let fov = args.float(Projection::FOV).unwrap_or(54.43);
            if !(fov > 0.0 && fov < 180.0) {
                return Err(BuildError::at(
                    Projection::FOV,
                    format!("`fov` is {fov}, but must be between 0 and 180 degrees"),
                )
                .hint("the horizontal field of view of the projecting camera, e.g. `fov: 54.43`"));
            }
            let tan_h = (fov.to_radians() * 0.5).tan();
            // tan_v follows from the image's aspect once it is loaded.
            Mapping::Perspective {
                tan_h,
                tan_v: tan_h,
            }
        }
        "concentric" => return Err(BuildError::at(
            Projection::TYPE,
            "`concentric` projection is not supported: Maya's noise-driven rings are not published",
        )
        .hint("use spherical or cylindrical, or build rings with a ramp of the distance")),
        other => {
            return Err(BuildError::at(
                Projection::TYPE,
                format!("`{other}` is not a valid `type`"),
            )
            .hint(format!("choose one of {}", TYPES.join(", "))))
        }
    };
    let projector = projector(args, projection)?;
    let cs = util_texture::colorspace(args, Projection::COLORSPACE)?;
    let texture = args.texture(Projection::FILE, cs)?;
    let image_aspect = texture.width() as f32 / texture.height() as f32;
    let eye = match projector {
        Some(Some(p)) => {
            let (tan_h, tan_v) = p.tangents(image_aspect);
            projection = Mapping::Perspective { tan_h, tan_v };
            Eye::Projector {
                world_to_projector: p.world_to_projector,
                position: p.position,
                occlusion: args.bool(Projection::OCCLUSION).unwrap_or(false),
                depth: p.depth.clone(),
            }
        }
        Some(None) => Eye::Nowhere,
        None => {
            if let Mapping::Perspective { tan_h, tan_v } = &mut projection {
                // Fitted horizontally: the image's aspect sets the vertical field of view.
                *tan_v = *tan_h * texture.height() as f32 / texture.width() as f32;
            }
            Eye::Own
        }
    };
    Ok(Box::new(ProjectionKernel {
        projection,
        eye,
        filter: util_texture::filter(args, Projection::FILTER)?,
        wrap: [util_texture::wrap(args, Projection::WRAP)?; 2],
        balance: FileBalance::build(args, Projection::BALANCE)?,
        texture,
    }))
}

/// The projector `camera` names: `None` when it names none, `Some(None)` when the build has
/// no scene to look in.
fn projector(args: &BuildArgs, projection: Mapping) -> Result<Option<Option<Projector>>, BuildError> {
    let name = args.name(Projection::CAMERA).unwrap_or("");
    if name.is_empty() {
        return Ok(None);
    }
    if !matches!(projection, Mapping::Planar | Mapping::Perspective { .. }) {
        return Err(BuildError::at(
            Projection::TYPE,
            "a projection from a `camera` is a perspective one; `type` cannot be another",
        )
        .hint("leave `type` out (or write `type: perspective`) when naming a camera"));
    }
    let Some(all) = args.env.projectors.as_ref() else {
        return Ok(Some(None));
    };
    match all.find(name) {
        Some(p) => Ok(Some(Some(p.clone()))),
        None => Err(BuildError::at(
            Projection::CAMERA,
            format!(
                "no projector '{name}' in recipe `{}` (it has {})",
                all.recipe.display(),
                crate::io::listing(all.list.iter().map(|p| p.name.as_str()))
            ),
        )
        .hint(format!(
            "add a [[projector]] with name = \"{name}\" to the recipe, or name one it has"
        ))),
    }
}

struct ProjectionKernel {
    texture: Arc<Texture>,
    projection: Mapping,
    eye: Eye,
    filter: Filter,
    wrap: [Wrap; 2],
    balance: FileBalance,
}

impl Kernel for ProjectionKernel {
    fn eval(&self, f: &mut Frame<'_>) {
        let (uv, footprint) = match self.projection {
            Mapping::Off => {
                let r = f.get(Projection::UV);
                (Vec2::new(r.x, r.y), Vec2::new(r.z, r.w))
            }
            _ if matches!(self.eye, Eye::Nowhere) => (Vec2::NAN, Vec2::ZERO),
            projection => {
                let mut p = f.get(Projection::POINT).truncate();
                let mut depth = None;
                if let Eye::Projector {
                    world_to_projector,
                    position,
                    occlusion,
                    depth: map,
                } = &self.eye
                {
                    if *occlusion && f.ctx().seen(*position) < 0.5 {
                        return util_texture::write_default(f, Projection::DEFAULT_COLOR);
                    }
                    p = world_to_projector.transform_point3(p);
                    depth = map.as_deref();
                } else if let Mapping::Perspective { .. } = projection {
                    p = f.ctx().geom().world_to_camera.transform_point3(p);
                }
                let geom = f.ctx().geom();
                let n = match projection {
                    Mapping::Triplanar => f.get(Projection::NORMAL).truncate(),
                    _ => Vec3::ZERO,
                };
                let angles = Vec2::new(f.float(Projection::U_ANGLE), f.float(Projection::V_ANGLE))
                    * (std::f32::consts::PI / 180.0);
                let (mut uv, rate) = projection.uv(p, n, angles);
                if let Some(map) = depth {
                    // A texel painted on another surface than the hit is not smeared onto
                    // it: the nearest texel painted at the hit's distance, else the default.
                    match map.consistent(uv, -p.z) {
                        Some(agrees) => uv = agrees,
                        None => return util_texture::write_default(f, Projection::DEFAULT_COLOR),
                    }
                }
                let world = geom.footprint * f.float(Projection::FOOTPRINT_SCALE);
                (uv, (rate * world).abs())
            }
        };
        match self.texture.sample(uv, footprint, self.filter, self.wrap) {
            Some(t) => {
                let balanced = self.balance.apply(f, t);
                util_texture::write(f, balanced);
            }
            None => util_texture::write_default(f, Projection::DEFAULT_COLOR),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eval::GivenContext;
    use crate::nodes::testing::{abcd, close4, execute_in, png, run, try_run, Input};
    use crate::nodes::BuildEnv;
    use crate::scene::Projectors;
    use crate::nodes::testing::{c, e, f};
    use crate::types::Value;
    use glam::{Mat4, Vec4};
    use std::f32::consts::{FRAC_PI_2, PI};

    const ANGLES: Vec2 = Vec2::new(PI, FRAC_PI_2);

    #[track_caller]
    fn uv(p: Mapping, point: [f32; 3], want: [f32; 2]) {
        let got = p.uv(Vec3::from_array(point), Vec3::ZERO, ANGLES).0;
        assert!(
            (got - Vec2::from_array(want)).abs().max_element() <= 1e-5,
            "{p:?} at {point:?}: expected {want:?}, got {got}"
        );
    }

    #[test]
    fn planar_vectors() {
        uv(Mapping::Planar, [0.0, 0.0, 0.0], [0.5, 0.5]);
        uv(Mapping::Planar, [1.0, -1.0, 5.0], [1.0, 0.0]);
    }

    #[test]
    fn spherical_vectors() {
        uv(Mapping::Spherical, [0.0, 0.0, 1.0], [0.5, 0.5]);
        uv(Mapping::Spherical, [1.0, 0.0, 0.0], [0.75, 0.5]);
        let v = Mapping::Spherical.uv(Vec3::Y, Vec3::ZERO, ANGLES).0;
        assert!((v.y - 1.0).abs() <= 1e-6, "{v}");
        let back = Mapping::Spherical.uv(Vec3::NEG_Z, Vec3::ZERO, ANGLES).0;
        assert!((back.x - 1.0).abs() <= 1e-6, "{back}");
        // the length of p does not matter
        uv(Mapping::Spherical, [4.0, 0.0, 0.0], [0.75, 0.5]);
    }

    #[test]
    fn cylindrical_vectors() {
        uv(Mapping::Cylindrical, [1.0, 0.0, 0.0], [0.75, 0.5]);
        // q = normalize(0, 1, 1) -> v = r(0.707107) = 0.853553, u = r(0) = 0.5
        uv(Mapping::Cylindrical, [0.0, 1.0, 1.0], [0.5, 0.853553]);
    }

    #[test]
    fn ball_vectors() {
        uv(Mapping::Ball, [0.0, 0.0, 1.0], [0.5, 0.5]);
        uv(Mapping::Ball, [1.0, 0.0, 0.0], [0.853553, 0.5]);
    }

    #[test]
    fn cubic_vectors() {
        uv(Mapping::Cubic, [2.0, 1.0, 0.5], [0.625, 0.75]);
        // ties go to X: (1, 1, 0.5) -> X plane (p.z, p.y) / 1
        uv(Mapping::Cubic, [1.0, 1.0, 0.5], [0.75, 1.0]);
        // Y dominant: (p.x, p.z) / |p.y|
        uv(Mapping::Cubic, [0.5, -2.0, 1.0], [0.625, 0.75]);
    }

    #[test]
    fn maya_triplanar_switches_on_the_normal() {
        let p = Vec3::new(0.2, 0.4, 0.6);
        let got = Mapping::Triplanar.uv(p, Vec3::new(0.1, 0.9, 0.3), ANGLES).0;
        // Y dominant: (p.x, p.z) not divided -> (r(0.2), r(0.6))
        assert!(
            (got - Vec2::new(0.6, 0.8)).abs().max_element() <= 1e-6,
            "{got}"
        );
    }

    #[test]
    fn perspective_vectors() {
        let t = (45f32).to_radians().tan();
        let p = Mapping::Perspective { tan_h: t, tan_v: t };
        uv(p, [1.0, 0.5, -2.0], [0.75, 0.625]);
        let behind = p.uv(Vec3::new(0.0, 0.0, 1.0), Vec3::ZERO, ANGLES).0;
        assert!(behind.is_nan());
        let on_plane = p.uv(Vec3::new(1.0, 0.0, 0.0), Vec3::ZERO, ANGLES).0;
        assert!(on_plane.is_nan());
    }

    #[test]
    fn directionless_points_give_nan() {
        for p in [
            Mapping::Spherical,
            Mapping::Cylindrical,
            Mapping::Ball,
            Mapping::Cubic,
        ] {
            assert!(!p.uv(Vec3::ZERO, Vec3::ZERO, ANGLES).0.is_finite(), "{p:?}");
        }
    }

    fn inputs(file: Value, point: Vec3, ty: &str, fov: f32) -> Vec<Input> {
        vec![
            file.into(),
            Input::Reg(point.extend(0.0)),
            Input::Reg(Vec4::Z),
            Input::Reg(Vec4::new(0.25, 0.75, 0.0, 0.0)),
            e(ty).into(),
            f(180.0).into(),
            f(90.0).into(),
            f(fov).into(),
            f(1.0).into(),
            Value::String(String::new()).into(),
            Value::Bool(false).into(),
            e("linear").into(),
            e("nearest").into(),
            e("periodic").into(),
            c(0.5, 0.5, 0.5).into(),
            c(1.0, 1.0, 1.0).into(),
            c(0.0, 0.0, 0.0).into(),
            f(1.0).into(),
            f(0.0).into(),
            Value::Bool(false).into(),
            Value::Bool(false).into(),
            f(0.0).into(),
        ]
    }

    const A: Vec4 = Vec4::new(1.0, 0.0, 0.0, 0.0);
    const D: Vec4 = Vec4::new(1.0, 1.0, 1.0, 0.0);
    const GREY: Vec4 = Vec4::new(0.5, 0.5, 0.5, 0.0);

    #[test]
    fn the_node_reads_the_image_at_the_projected_uv() {
        let dir = tempfile::tempdir().unwrap();
        let t = abcd(dir.path());
        let ctx = GivenContext::default();
        // planar (-0.5, 0.5, 3) -> uv (0.25, 0.75) -> A
        let out = run(
            "projection",
            inputs(t.clone(), Vec3::new(-0.5, 0.5, 3.0), "planar", 90.0),
            &ctx,
        );
        assert_eq!(out, [A, Vec4::ONE]);
        // off passes the uv port: (0.25, 0.75) -> A
        let out = run(
            "projection",
            inputs(t.clone(), Vec3::NAN, "off", 90.0),
            &ctx,
        );
        assert_eq!(out[0], A);
        // cubic at the origin has no direction: default
        let out = run("projection", inputs(t, Vec3::ZERO, "cubic", 90.0), &ctx);
        assert_eq!(out, [GREY, Vec4::splat(0.5)]);
    }

    #[test]
    fn perspective_uses_the_render_camera() {
        let dir = tempfile::tempdir().unwrap();
        let t = abcd(dir.path());
        let mut ctx = GivenContext::default();
        // camera at world (0, 0, 5) looking down -Z: world (1, -1, 3) -> camera (1, -1, -2)
        // -> with fov 90 and a square image: uv (r(0.5), r(-0.5)) = (0.75, 0.25) -> D
        ctx.geom.world_to_camera = Mat4::from_translation(Vec3::new(0.0, 0.0, -5.0));
        let out = run(
            "projection",
            inputs(t.clone(), Vec3::new(1.0, -1.0, 3.0), "perspective", 90.0),
            &ctx,
        );
        assert_eq!(out[0], D);
        // behind the camera: default colour
        let out = run(
            "projection",
            inputs(t, Vec3::new(0.0, 0.0, 6.0), "perspective", 90.0),
            &ctx,
        );
        assert_eq!(out, [GREY, Vec4::splat(0.5)]);
    }

    #[test]
    fn perspective_fits_the_image_horizontally() {
        let dir = tempfile::tempdir().unwrap();
        // 2 wide, 4 high: the top row white, the rest black; aspect 0.5 -> tan(vfov/2) = 2
        let (w, b) = ([255, 255, 255, 255], [0, 0, 0, 255]);
        let t = png(dir.path(), "tall.png", 2, 4, &[w, w, b, b, b, b, b, b]);
        let ctx = GivenContext::default();
        // camera space (0, 1.2, -1): y / -z / 2 = 0.6 -> v = 0.8, the top row (a square fit
        // would give v = r(1.2) = 1.1, wrapping to the bottom row)
        let out = run(
            "projection",
            inputs(t, Vec3::new(0.0, 1.2, -1.0), "perspective", 90.0),
            &ctx,
        );
        assert_eq!(out[0], D);
    }

    #[test]
    fn footprint_follows_the_projection() {
        let dir = tempfile::tempdir().unwrap();
        let t = abcd(dir.path());
        let mut ctx = GivenContext::default();
        // planar: uv rate 1/2; world footprint 2 -> uv footprint 1 = two texels -> the 1x1
        // mip, the average grey.
        ctx.geom.footprint = 2.0;
        let mut ins = inputs(t, Vec3::new(-0.5, 0.5, 0.0), "planar", 90.0);
        ins[Projection::FILTER] = e("trilinear").into();
        close4(run("projection", ins, &ctx)[0], GREY, 1e-6);
    }

    #[test]
    fn concentric_and_bad_fov_are_build_errors() {
        let dir = tempfile::tempdir().unwrap();
        let t = abcd(dir.path());
        let ctx = GivenContext::default();
        let err = try_run(
            "projection",
            inputs(t.clone(), Vec3::ZERO, "concentric", 90.0),
            &ctx,
        )
        .unwrap_err();
        assert_eq!(err.input, Some(Projection::TYPE));
        assert!(err.message.contains("concentric"), "{}", err.message);
        let err = try_run(
            "projection",
            inputs(t, Vec3::ZERO, "perspective", 180.0),
            &ctx,
        )
        .unwrap_err();
        assert_eq!(err.input, Some(Projection::FOV));
    }

    fn projector_env() -> BuildEnv {
        // At (0, 0, 5) looking at the origin, vertical fov 90, the image's own aspect.
        let p = Projector::look_at("paint", Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, Vec3::Y, 90.0, None)
            .unwrap();
        BuildEnv::default().with_projectors(Projectors {
            recipe: "harbour.toml".into(),
            list: vec![p],
        })
    }

    fn from_projector(file: Value, point: Vec3, name: &str, occlusion: bool) -> Vec<Input> {
        let mut ins = inputs(file, point, "planar", 90.0);
        ins[Projection::CAMERA] = Value::String(name.into()).into();
        ins[Projection::OCCLUSION] = Value::Bool(occlusion).into();
        ins
    }

    fn run_with(ins: Vec<Input>, ctx: &GivenContext, env: &BuildEnv) -> Result<Vec<Vec4>, BuildError> {
        execute_in(&PROJECTION, &ins, 0, Type::Float, ctx, env).map(|o| o.outputs)
    }

    #[test]
    fn a_projector_throws_the_texel_it_sees() {
        let dir = tempfile::tempdir().unwrap();
        let t = abcd(dir.path());
        let env = projector_env();
        let mut ctx = GivenContext::default();
        // The render camera is elsewhere: it does not matter.
        ctx.geom.world_to_camera = Mat4::from_translation(Vec3::new(3.0, 1.0, -7.0));
        // world (1, -1, 3) -> projector (1, -1, -2) -> uv (r(0.5), r(-0.5)) = (0.75, 0.25): D
        let ins = from_projector(t.clone(), Vec3::new(1.0, -1.0, 3.0), "paint", false);
        assert_eq!(run_with(ins, &ctx, &env).unwrap()[0], D);
        // world (-0.5, 0.5, 4) -> projector (-0.5, 0.5, -1) -> uv (0.25, 0.75): A
        let ins = from_projector(t.clone(), Vec3::new(-0.5, 0.5, 4.0), "paint", true);
        assert_eq!(run_with(ins, &ctx, &env).unwrap(), [A, Vec4::ONE]);
        // behind the projector: the default
        let ins = from_projector(t, Vec3::new(0.0, 0.0, 6.0), "paint", false);
        assert_eq!(run_with(ins, &ctx, &env).unwrap(), [GREY, Vec4::splat(0.5)]);
    }

    #[test]
    fn points_the_projector_cannot_see_get_the_default() {
        let dir = tempfile::tempdir().unwrap();
        let t = abcd(dir.path());
        let env = projector_env();
        let hidden = GivenContext {
            seen: 0.0,
            ..GivenContext::default()
        };
        let p = Vec3::new(1.0, -1.0, 3.0);
        let ins = from_projector(t.clone(), p, "paint", true);
        assert_eq!(run_with(ins, &hidden, &env).unwrap(), [GREY, Vec4::splat(0.5)]);
        // without occlusion the projector throws through whatever is in the way
        let ins = from_projector(t, p, "paint", false);
        assert_eq!(run_with(ins, &hidden, &env).unwrap()[0], D);
    }

    #[test]
    fn without_a_scene_a_named_projector_gives_the_default() {
        let dir = tempfile::tempdir().unwrap();
        let t = abcd(dir.path());
        let ins = from_projector(t, Vec3::new(1.0, -1.0, 3.0), "paint", false);
        let out = run_with(ins, &GivenContext::default(), BuildEnv::unrestricted()).unwrap();
        assert_eq!(out, [GREY, Vec4::splat(0.5)]);
    }

    #[test]
    fn an_unknown_projector_is_an_error_naming_the_recipe_and_the_name() {
        let dir = tempfile::tempdir().unwrap();
        let t = abcd(dir.path());
        let env = projector_env();
        let ins = from_projector(t.clone(), Vec3::ZERO, "paintng", false);
        let err = run_with(ins, &GivenContext::default(), &env).unwrap_err();
        assert_eq!(err.input, Some(Projection::CAMERA));
        assert_eq!(
            err.message,
            "no projector 'paintng' in recipe `harbour.toml` (it has 'paint')"
        );
        let mut ins = from_projector(t, Vec3::ZERO, "paint", false);
        ins[Projection::TYPE] = e("spherical").into();
        let err = run_with(ins, &GivenContext::default(), &env).unwrap_err();
        assert_eq!(err.input, Some(Projection::TYPE));
    }
}
