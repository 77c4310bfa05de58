//! `triplanar` — one image blended over three axis-aligned planar projections weighted by the
//! normal (MaterialX `triplanarprojection`, NODES.md §9.2). Reference: [`DOC`].

use super::ports::ports;
use super::util_texture::{self, COLORSPACE, FILTER, SEED, TILING};
use super::{BuildArgs, BuildError, Default, NodeDef, Output, Port, PortType};
use crate::eval::{Frame, Kernel};
use crate::math::lum_maya;
use crate::texture::{Filter, Stochastic, Texture, Tiling, Wrap};
use crate::types::{Type, Value};
use glam::{Vec2, Vec3, Vec4};
use std::sync::Arc;

const DOC: &str = "\
Texture a surface without uvs: one image projected along X, Y and Z and blended by the normal
(MaterialX `triplanarprojection`). The charcoal tones use it:

    triplanar(image(\"textures/tone_3.png\"), scale: 4, blend: 0.5)

**Ports.** `file` texture (constant, required; one image for all three planes, the common NPR
case; shadetree choice: no per-axis images). `position` vec3 (default `pobject`, the
object-space hit point) and `normal` vec3 (default `nobject`): object space so the texture
sticks to a moving object; pass `position: position(), normal: normal()` for world space.
`scale` float 1 (the position is multiplied by it: 4 repeats the image four times per unit).
`blend` float 1 (0.03..1, higher = softer; NODES.md's `sharpness` k is `blend = 1/k`).
`upaxis` `x|y|z` (constant, default z). `colorspace`, `filter` (default trilinear), `wrap`
(default periodic) as `image`. `defaultColor` (0, 0, 0; MaterialX's default) for a plane
whose lookup finds no image (NaN position, constant wrap outside [0, 1]).

`pixels` float 0: when positive, the image is sized on the screen instead of in the world:
one tile spans about `pixels` pixels at any distance, so a mark keeps its width in pixels.
The world scale that would do it exactly, `L = log2(1 / (pixels * footprint))`, is rounded
down to a power of two and the lookups at `2^floor(L)` and `2^(floor(L) + 1)` are blended by
`fract(L)` (self-similar octaves, after Bénard et al., *Dynamic solid textures*, 2009), so
moving the camera never stretches the marks; `scale` is then ignored. Without a footprint (a
swatch, `eval`) the world `scale` holds.
`rotate` vec3 (0, 0, 0): degrees each of the X, Y and Z images turns about its origin, so
strokes can keep one direction on every face. `combine` `sum|patch` (constant, default sum):
`sum` is MaterialX's weighted sum; `patch` shows one plane per point, chosen where
`w_i + 0.3 (noise_i - 0.5)` is largest (`noise_i` lattice value noise of plane i's own
coordinates, seed i), so where projections meet the strokes of one plane or the other show
in irregular patches and their density never doubles (a weighted sum shows both sets of
strokes, each at partial strength).

`tiling` `repeat|stochastic` (constant, default repeat) and `seed` (constant, 0), as `image`:
`stochastic` lays every plane's image as randomly translated patches so no repeat shows (each
plane with a seed of its own, derived from `seed`); patches are translated, never turned, so
a `rotate`d stroke direction holds. It needs `wrap` periodic.

`direction` vec3 (0, 0, 0: off) turns every plane's image so its u axis (the strokes of a
`gen strokes` image) follows a direction field along the surface, in the space of `position`
(`lightDirection()` is one: hatching that wraps around the form), instead of holding one
direction per plane. The field's part along the surface, `t = d - (d·N̂) N̂`, is read in each
plane's (u, v) as the position is (mirroring included), `t_i`; the image then turns by
`θ_i = rotate_i - atan2(t_i.v, t_i.u)` (so `rotate` turns the strokes away from the field:
90 draws them across it). A turn that changes from pixel to pixel would bend the image about
the plane's origin and tear it, so `θ_i` is taken in steps of `angleStep` degrees (constant,
default 15, rounded so a whole number of steps makes 180: strokes have no head or tail): the
two copies turned to the steps either side of `θ_i` are each a rigid turn of the image, and
they are blended by where `θ_i` lies between them, cross-fading over the middle half of the
step (each copy alone over the outer quarters). Where the surface faces along the field
(`|t| < 0.02`) the turn eases back to the planes' own; where the field is (0, 0, 0) the point
is drawn as without one.

**Outputs.** `outColor`, `outAlpha`: the weighted sums of the three lookups' colour and alpha
(with `patch`, the chosen plane's lookup).

**Plane coordinates** (u, v of the X, Y and Z images) by `upaxis`:

| upaxis | X image | Y image | Z image |
|---|---|---|---|
| z | (P.y, P.z) | (P.x, P.z) | (P.x, P.y) |
| y | (P.z, P.y) | (P.x, P.z) | (P.x, P.y) |
| x | (P.z, P.y) | (P.z, P.x) | (-P.y, P.x) |

shadetree choice (MaterialX mirrors half the faces): `u` is negated on the faces where the
table's image would read mirrored seen from outside (where `(e_u x e_v) . N < 0`, `e_u`, `e_v`
the axes u and v follow), so an image or a stroke direction reads the same way round on
opposite faces; the table holds as written on the +X, -Y, +Z faces (upaxis z), -X, -Y, +Z
(upaxis y) and -X, +Y, +Z (upaxis x). Then `rotate` turns each plane's (u, v).

**Weights.** `a = abs(N)`, `w0 = a / (a.x + a.y + a.z)`, `k = 1 / clamp(blend, 0.03, 1)`,
`w = w0^k / sum(w0^k)`. A zero or non-finite normal gives (1/3, 1/3, 1/3) (shadetree choice;
NaN blend reads as 1). Weights below 1e-4 skip their lookup and the others are renormalised.

**Filtering.** Each plane is read with the footprint `footprint * |scale|` in both axes, where
`footprint` is the world-space width of the pixel at the hit: the plane coordinates are scaled
positions, and projecting a surface patch onto an axis plane never enlarges it, so this is the
largest extent the pixel can cover on any plane. (With object-space positions on a scaled
object the footprint is off by the object's scale.) In a render the lookup is made once per
pixel and object, at the first camera sample that asks for it, and the pixel's other samples
reuse it (as MSAA shades once per pixel): the filter already averages over the pixel, so the
extra samples would add cost, not detail; edges, shadows and lines stay per sample.";

const UPAXES: &[&str] = &["x", "y", "z"];

ports! {
    /// The inputs of `triplanar`.
    struct Triplanar {
        FILE = util_texture::file_port("the image for all three planes"),
        POSITION = Port::new(
            "position",
            PortType::Fixed(Type::Vec3),
            Default::Context("pobject"),
            "the point to project (object space by default)",
        ),
        NORMAL = Port::new(
            "normal",
            PortType::Fixed(Type::Vec3),
            Default::Context("nobject"),
            "the normal that weights the planes (object space by default)",
        ),
        SCALE = Port::new(
            "scale",
            PortType::Fixed(Type::Float),
            Default::Float(1.0),
            "repeats per unit: the position is multiplied by it",
        ),
        BLEND = Port::new(
            "blend",
            PortType::Fixed(Type::Float),
            Default::Float(1.0),
            "softness of the transitions, 0.03 (hard) .. 1 (linear in |n|)",
        ),
        UPAXIS = Port::new(
            "upaxis",
            PortType::Enum(UPAXES),
            Default::Enum("z"),
            "which axis is up: x, y, z (MaterialX upaxis)",
        )
        .constant(),
        COLORSPACE = COLORSPACE,
        FILTER = FILTER,
        WRAP = util_texture::wrap_port(
            "wrap",
            "address mode of every plane: periodic, clamp, mirror, constant",
        ),
        DEFAULT_COLOR = Port::new(
            "defaultColor",
            PortType::Fixed(Type::Color),
            Default::Color(0.0, 0.0, 0.0),
            "a plane's colour where it finds no image (alpha lumMaya of it)",
        ),
        ROTATE = Port::new(
            "rotate",
            PortType::Fixed(Type::Vec3),
            Default::Vec3(0.0, 0.0, 0.0),
            "degrees the X, Y and Z images turn (counter-clockwise as seen from outside)",
        ),
        PIXELS = Port::new(
            "pixels",
            PortType::Fixed(Type::Float),
            Default::Float(0.0),
            "screen-space scale: one image tile spans about this many pixels (0: use scale)",
        ),
        COMBINE = Port::new(
            "combine",
            PortType::Enum(COMBINES),
            Default::Enum("sum"),
            "how planes meet: sum (weighted sum) or patch (each point shows one plane)",
        )
        .constant(),
        TILING = TILING,
        SEED = SEED,
        DIRECTION = Port::new(
            "direction",
            PortType::Fixed(Type::Vec3),
            Default::Vec3(0.0, 0.0, 0.0),
            "a direction field the image's u axis follows along the surface (0: the planes')",
        ),
        ANGLE_STEP = Port::new(
            "angleStep",
            PortType::Fixed(Type::Float),
            Default::Float(15.0),
            "degrees between the turned copies a `direction` blends (1..90)",
        )
        .constant(),
    }
}

const COMBINES: &[&str] = &["sum", "patch"];

pub static TRIPLANAR: NodeDef = NodeDef {
    name: "triplanar",
    aliases: &["triplanarProjection"],
    category: "texture",
    summary: "one image projected along X, Y, Z and blended by the normal (no uvs needed)",
    doc: DOC,
    inputs: &Triplanar::PORTS,
    variadic: None,
    outputs: &[
        Output {
            name: "outColor",
            ty: PortType::Fixed(Type::Color),
            doc: "the blended colour (linear)",
        },
        Output {
            name: "outAlpha",
            ty: PortType::Fixed(Type::Float),
            doc: "the blended alpha",
        },
    ],
    services: &[],
    context: true,
    build,
};

/// Which world axis is up; decides how each plane's (u, v) is read from the point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum UpAxis {
    X,
    Y,
    Z,
}

/// The (u, v) of the X, Y and Z images for point `p` (NODES.md §9.2 table).
pub(crate) fn plane_coords(p: Vec3, up: UpAxis) -> [Vec2; 3] {
    match up {
        UpAxis::Z => [
            Vec2::new(p.y, p.z),
            Vec2::new(p.x, p.z),
            Vec2::new(p.x, p.y),
        ],
        UpAxis::Y => [
            Vec2::new(p.z, p.y),
            Vec2::new(p.x, p.z),
            Vec2::new(p.x, p.y),
        ],
        UpAxis::X => [
            Vec2::new(p.z, p.y),
            Vec2::new(p.z, p.x),
            Vec2::new(-p.y, p.x),
        ],
    }
}

/// Weights below this skip their lookup.
const SKIP: f32 = 1e-4;

/// The blend weights of the three planes for normal `n` (NODES.md §9.2), after dropping those
/// below [`SKIP`]; they sum to 1.
pub(crate) fn weights(n: Vec3, blend: f32) -> Vec3 {
    let a = n.abs();
    let sum = a.x + a.y + a.z;
    if !(sum.is_finite() && sum > 0.0) {
        return Vec3::splat(1.0 / 3.0);
    }
    let w0 = a / sum;
    let blend = if blend.is_nan() { 1.0 } else { blend };
    let k = 1.0 / blend.clamp(0.03, 1.0);
    let w = if k == 1.0 {
        w0
    } else {
        Vec3::new(w0.x.powf(k), w0.y.powf(k), w0.z.powf(k))
    };
    let w = w / (w.x + w.y + w.z);
    // The largest weight is at least 1/3, so something always survives.
    let kept = Vec3::select(w.cmpge(Vec3::splat(SKIP)), w, Vec3::ZERO);
    kept / (kept.x + kept.y + kept.z)
}

fn build(args: &BuildArgs) -> Result<Box<dyn Kernel>, BuildError> {
    let up = match args.name(Triplanar::UPAXIS).unwrap_or("z") {
        "x" => UpAxis::X,
        "y" => UpAxis::Y,
        "z" => UpAxis::Z,
        other => {
            return Err(BuildError::at(
                Triplanar::UPAXIS,
                format!("`{other}` is not a valid `upaxis`"),
            )
            .hint("choose one of x, y, z"))
        }
    };
    let cs = util_texture::colorspace(args, Triplanar::COLORSPACE)?;
    let wrap = util_texture::wrap(args, Triplanar::WRAP)?;
    let tiling = util_texture::tiling(
        args,
        Triplanar::TILING,
        Triplanar::SEED,
        &[(Triplanar::WRAP, wrap)],
    )?;
    let texture = args.texture(Triplanar::FILE, cs)?;
    let stochastic = match tiling {
        Tiling::Repeat => None,
        Tiling::Stochastic { seed } => Some((args.stochastic(&texture), plane_seeds(seed))),
    };
    Ok(Box::new(TriplanarKernel {
        up,
        follow: follow(args)?,
        patch: args.name(Triplanar::COMBINE) == Some("patch"),
        filter: util_texture::filter(args, Triplanar::FILTER)?,
        wrap: [wrap; 2],
        stochastic,
        texture,
    }))
}

/// The angle step of a `direction` field in degrees, or `None` where the field is the
/// constant zero (off).
fn follow(args: &BuildArgs) -> Result<Option<f32>, BuildError> {
    if let Some(Value::Vec3(d)) = &args.consts[Triplanar::DIRECTION] {
        if *d == Vec3::ZERO {
            return Ok(None);
        }
    }
    match args.float(Triplanar::ANGLE_STEP) {
        Some(step) if (1.0..=90.0).contains(&step) => Ok(Some(180.0 / (180.0 / step).round())),
        _ => Err(BuildError::at(
            Triplanar::ANGLE_STEP,
            "`angleStep` must be a constant from 1 to 90 degrees",
        )
        .hint("15 turns the strokes in 12 steps over a half turn")),
    }
}

/// The stochastic seed of each plane: planes get seeds of their own, so two planes that see
/// the same coordinates (the corner of a box) do not show the same layout.
fn plane_seeds(seed: u32) -> [u32; 3] {
    std::array::from_fn(|i| seed.wrapping_add(0x9e37_79b9u32.wrapping_mul(i as u32)))
}

struct TriplanarKernel {
    texture: Arc<Texture>,
    up: UpAxis,
    /// The angle step (degrees) of a `direction` field; `None` without one.
    follow: Option<f32>,
    patch: bool,
    filter: Filter,
    wrap: [Wrap; 2],
    /// Set for `tiling: stochastic`, with each plane's seed.
    stochastic: Option<(Arc<Stochastic>, [u32; 3])>,
}

/// The sign of `(e_u x e_v) . axis` of the X, Y and Z images of the table: +1 where the image
/// reads unmirrored from the positive side of its axis.
fn handedness(up: UpAxis) -> [f32; 3] {
    match up {
        UpAxis::Z => [1.0, -1.0, 1.0],
        UpAxis::Y => [-1.0, -1.0, 1.0],
        UpAxis::X => [-1.0, 1.0, 1.0],
    }
}

/// Plane coordinates unmirrored for normal `n` and turned by `degrees` per plane.
pub(crate) fn face_coords(p: Vec3, n: Vec3, up: UpAxis, degrees: Vec3) -> [Vec2; 3] {
    let mut c = plane_coords(p, up);
    let h = handedness(up);
    for i in 0..3 {
        if h[i] * n[i] < 0.0 {
            c[i].x = -c[i].x;
        }
        if degrees[i] != 0.0 {
            c[i] = Vec2::from_angle(degrees[i].to_radians()).rotate(c[i]);
        }
    }
    c
}

/// Where the surface faces along the field, the part of it along the surface below which
/// the turn eases back to the plane's own.
const FLAT_FIELD: f32 = 0.02;

/// The turn in degrees of each plane's image that lays its u axis along the field `d` at a
/// point of normal `n` (both in the space of the position), plus the planes' own `rotate`.
pub(crate) fn field_turns(d: Vec3, n: Vec3, up: UpAxis, degrees: Vec3) -> [f32; 3] {
    let n = n.normalize_or_zero();
    let d = d.normalize_or_zero();
    let along = d - n * n.dot(d);
    let t = face_coords(along, n, up, Vec3::ZERO);
    std::array::from_fn(|i| {
        let t = t[i] + Vec2::new(FLAT_FIELD, 0.0);
        degrees[i] - t.y.atan2(t.x).to_degrees()
    })
}

/// The two copies a turn of `theta` degrees is drawn with: the turns of the steps either side
/// (whole multiples of `step`, modulo 180) and their weights, which cross-fade over the middle
/// half of the step. A weight of 0 needs no lookup.
pub(crate) fn step_turns(theta: f32, step: f32) -> [(f32, f32); 2] {
    let x = theta.rem_euclid(180.0) / step;
    let (k, t) = (x.floor(), x - x.floor());
    let w = ((t - 0.25) * 2.0).clamp(0.0, 1.0);
    let steps = (180.0 / step).round();
    let next = if k + 1.0 >= steps { 0.0 } else { k + 1.0 };
    [(k * step, 1.0 - w), (next * step, w)]
}

/// `patch`: every weight but the one of the plane chosen at these coordinates set to 0.
fn patch(w: Vec3, coords: &[Vec2; 3]) -> Vec3 {
    if w.max_element() >= 1.0 {
        return w;
    }
    let score = |i: usize| {
        let jitter = crate::math::value2(coords[i], i as u32) - 0.5;
        if w[i] > 0.0 {
            w[i] + 0.3 * jitter
        } else {
            f32::NEG_INFINITY
        }
    };
    let best = (0..3)
        .max_by(|&a, &b| score(a).total_cmp(&score(b)))
        .unwrap_or(0);
    Vec3::from_array(std::array::from_fn(|i| if i == best { 1.0 } else { 0.0 }))
}

/// The world scales and their weights for the screen-space `pixels` size at a pixel of
/// `footprint` world units: two octaves, or the world `scale` alone.
pub(crate) fn octaves(pixels: f32, footprint: f32, scale: f32) -> [(f32, f32); 2] {
    let exact = 1.0 / (pixels * footprint);
    if !(pixels > 0.0 && exact.is_finite() && exact > 0.0) {
        return [(scale, 1.0), (scale, 0.0)];
    }
    let l = exact.log2();
    let (base, t) = (l.floor(), l - l.floor());
    [(base.exp2(), 1.0 - t), ((base + 1.0).exp2(), t)]
}

impl TriplanarKernel {
    /// Each plane's turn along the `direction` field at normal `n` and the angle step; `None`
    /// without a field, or where it is zero at this point (a graph's switch set to 0), which
    /// draws as without one. The same at every octave, so found once per evaluation.
    fn turns(&self, f: &mut Frame<'_>, n: Vec3) -> Option<([f32; 3], f32)> {
        let step = self.follow?;
        let d = f.get(Triplanar::DIRECTION).truncate();
        (d != Vec3::ZERO).then(|| {
            let rotate = f.get(Triplanar::ROTATE).truncate();
            (field_turns(d, n, self.up, rotate), step)
        })
    }

    /// The blended lookups of the three planes at world `scale`; `w` is [`weights`] of the
    /// normal (the same at every scale, so computed once per evaluation).
    fn lookup(
        &self,
        f: &mut Frame<'_>,
        scale: f32,
        mut w: Vec3,
        turns: Option<([f32; 3], f32)>,
    ) -> Vec4 {
        let p = f.get(Triplanar::POSITION).truncate() * scale;
        let n = f.get(Triplanar::NORMAL).truncate();
        let coords = match turns {
            None => face_coords(p, n, self.up, f.get(Triplanar::ROTATE).truncate()),
            Some(_) => face_coords(p, n, self.up, Vec3::ZERO),
        };
        if self.patch {
            w = patch(w, &coords);
        }
        let footprint = Vec2::splat(f.ctx().geom().footprint * scale.abs());
        let mut default = None;
        let mut sum = Vec4::ZERO;
        for (i, (uv, w)) in coords.into_iter().zip(w.to_array()).enumerate() {
            if w == 0.0 {
                continue;
            }
            let copies = match turns {
                None => [(uv, 1.0), (uv, 0.0)],
                Some((turns, step)) => step_turns(turns[i], step)
                    .map(|(deg, cw)| (Vec2::from_angle(deg.to_radians()).rotate(uv), cw)),
            };
            for (uv, cw) in copies {
                if cw == 0.0 {
                    continue;
                }
                let texel = match &self.stochastic {
                    None => self.texture.sample(uv, footprint, self.filter, self.wrap),
                    Some((s, seeds)) => s.sample(uv, footprint, self.filter, seeds[i]),
                };
                let texel = match texel {
                    Some(t) => t,
                    None => *default.get_or_insert_with(|| {
                        let c = f.color(Triplanar::DEFAULT_COLOR);
                        c.extend(lum_maya(c))
                    }),
                };
                sum += texel * (w * cw);
            }
        }
        sum
    }
}

impl Kernel for TriplanarKernel {
    fn eval(&self, f: &mut Frame<'_>) {
        let ctx = f.ctx();
        let sum = match ctx.pixel_memo() {
            Some((memo, pixel)) => {
                let node = self as *const Self as usize;
                memo.get_or(pixel, ctx.geom().object_id, node, || self.blend(f))
            }
            None => self.blend(f),
        };
        f.set_color(0, sum.truncate());
        f.set_float(1, sum.w);
    }
}

impl TriplanarKernel {
    /// Colour and alpha: the octaves' blended plane lookups.
    fn blend(&self, f: &mut Frame<'_>) -> Vec4 {
        let scale = f.float(Triplanar::SCALE);
        let footprint = f.ctx().geom().footprint;
        let n = f.get(Triplanar::NORMAL).truncate();
        let weights = weights(n, f.float(Triplanar::BLEND));
        let turns = self.turns(f, n);
        let mut sum = Vec4::ZERO;
        for (s, w) in octaves(f.float(Triplanar::PIXELS), footprint, scale) {
            if w > 0.0 {
                sum += self.lookup(f, s, weights, turns) * w;
            }
        }
        sum
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eval::GivenContext;
    use crate::nodes::testing::{c, e, f};
    use crate::nodes::testing::{close4, png, run, Input};
    use crate::types::Value;

    #[track_caller]
    fn w(n: [f32; 3], blend: f32, want: [f32; 3], tol: f32) {
        let got = weights(Vec3::from_array(n), blend);
        assert!(
            (got - Vec3::from_array(want)).abs().max_element() <= tol,
            "N = {n:?}, blend {blend}: expected {want:?}, got {got}"
        );
    }

    #[test]
    fn weight_vectors() {
        w([1.0, 1.0, 0.0], 1.0, [0.5, 0.5, 0.0], 1e-6);
        w([3.0, 1.0, 0.0], 1.0, [0.75, 0.25, 0.0], 1e-6);
        w([3.0, 1.0, 0.0], 0.5, [0.9, 0.1, 0.0], 1e-6);
        w([3.0, 1.0, 0.0], 0.01, [1.0, 0.0, 0.0], 1e-6);
        w([0.0, 0.0, -2.0], 1.0, [0.0, 0.0, 1.0], 0.0);
        w([1.0, 2.0, 2.0], 1.0, [0.2, 0.4, 0.4], 1e-6);
        w([1.0, 2.0, 2.0], 0.25, [0.030303, 0.484848, 0.484848], 1e-6);
    }

    #[test]
    fn degenerate_normals_weigh_equally() {
        let third = 1.0 / 3.0;
        w([0.0, 0.0, 0.0], 1.0, [third; 3], 0.0);
        w([f32::NAN, 0.0, 1.0], 1.0, [third; 3], 0.0);
        w([f32::INFINITY, 0.0, 1.0], 1.0, [third; 3], 0.0);
        // NaN blend reads as 1
        w([3.0, 1.0, 0.0], f32::NAN, [0.75, 0.25, 0.0], 1e-6);
        // blend above 1 is clamped to 1
        w([3.0, 1.0, 0.0], 4.0, [0.75, 0.25, 0.0], 1e-6);
    }

    #[test]
    fn tiny_weights_are_dropped_and_the_rest_renormalised() {
        // (1, 0.00005, 0) under k = 1: w = (0.99995, 0.00005, 0); the 0.00005 goes
        w([1.0, 0.00005, 0.0], 1.0, [1.0, 0.0, 0.0], 0.0);
    }

    #[test]
    fn coordinate_vectors() {
        let p = Vec3::new(0.25, 0.5, 0.75);
        let v = Vec2::new;
        assert_eq!(
            plane_coords(p, UpAxis::Z),
            [v(0.5, 0.75), v(0.25, 0.75), v(0.25, 0.5)]
        );
        assert_eq!(
            plane_coords(p, UpAxis::Y),
            [v(0.75, 0.5), v(0.25, 0.75), v(0.25, 0.5)]
        );
        assert_eq!(
            plane_coords(p, UpAxis::X),
            [v(0.75, 0.5), v(0.75, 0.25), v(-0.5, 0.25)]
        );
    }

    /// A 2x1 linear image: left texel black, right texel white, alpha 1 / 0.
    fn halves(dir: &std::path::Path) -> Value {
        png(dir, "h.png", 2, 1, &[[0, 0, 0, 255], [255, 255, 255, 0]])
    }

    fn inputs(file: Value, p: Vec3, n: Vec3, scale: f32, blend: f32, wrap: &str) -> Vec<Input> {
        vec![
            file.into(),
            Input::Reg(p.extend(0.0)),
            Input::Reg(n.extend(0.0)),
            f(scale).into(),
            f(blend).into(),
            e("z").into(),
            e("linear").into(),
            e("nearest").into(),
            e(wrap).into(),
            c(0.2, 0.2, 0.2).into(),
            Input::Reg(Vec4::ZERO),
            f(0.0).into(),
            e("sum").into(),
            e("repeat").into(),
            Value::Int(0).into(),
            Input::Reg(Vec4::ZERO),
            f(15.0).into(),
        ]
    }

    #[test]
    fn blends_the_planes_lookups() {
        let dir = tempfile::tempdir().unwrap();
        let t = halves(dir.path());
        let ctx = GivenContext::default();
        // P = (0.25, 0.75, 0.5): X image at (0.75, 0.5) -> white (alpha 0),
        // Y image at (0.25, 0.5) -> black (alpha 1), Z image at (0.25, 0.75) -> black, on the
        // faces where the table reads unmirrored (+X, -Y, +Z for upaxis z).
        let p = Vec3::new(0.25, 0.75, 0.5);
        let out = run(
            "triplanar",
            inputs(t.clone(), p, Vec3::X, 1.0, 1.0, "periodic"),
            &ctx,
        );
        assert_eq!(out, [Vec4::new(1.0, 1.0, 1.0, 0.0), Vec4::ZERO]);
        let out = run(
            "triplanar",
            inputs(t.clone(), p, Vec3::NEG_Y, 1.0, 1.0, "periodic"),
            &ctx,
        );
        assert_eq!(out, [Vec4::new(0.0, 0.0, 0.0, 0.0), Vec4::ONE]);
        // N = (3, -1, 0): 0.75 white + 0.25 black; alpha 0.75 * 0 + 0.25 * 1
        let n = Vec3::new(3.0, -1.0, 0.0);
        let out = run(
            "triplanar",
            inputs(t.clone(), p, n, 1.0, 1.0, "periodic"),
            &ctx,
        );
        close4(out[0], Vec4::new(0.75, 0.75, 0.75, 0.0), 1e-6);
        close4(out[1], Vec4::splat(0.25), 1e-6);
        // scale 2 doubles P: X image at (1.5, 1.0) -> periodic (0.5, 0) -> the right texel
        let p = Vec3::new(0.25, 0.75, 0.5);
        let out = run(
            "triplanar",
            inputs(t, p, Vec3::X, 2.0, 1.0, "periodic"),
            &ctx,
        );
        assert_eq!(out[0], Vec4::new(1.0, 1.0, 1.0, 0.0));
    }

    #[test]
    fn missing_lookups_use_the_default_colour() {
        let dir = tempfile::tempdir().unwrap();
        let t = halves(dir.path());
        let ctx = GivenContext::default();
        // constant wrap, X image at (1.5, 0.5) is outside: default 0.2 grey, alpha
        // lumMaya = 0.2; the Y image at (0.25, 0.5) is black, alpha 1; weights (0.5, 0.5, 0)
        let p = Vec3::new(0.25, 1.5, 0.5);
        let n = Vec3::new(1.0, -1.0, 0.0);
        let out = run(
            "triplanar",
            inputs(t.clone(), p, n, 1.0, 1.0, "constant"),
            &ctx,
        );
        close4(out[0], Vec4::new(0.1, 0.1, 0.1, 0.0), 1e-6);
        close4(out[1], Vec4::splat(0.6), 1e-6);
        // a NaN point finds no image anywhere
        let p = Vec3::NAN;
        let out = run("triplanar", inputs(t, p, n, 1.0, 1.0, "periodic"), &ctx);
        close4(out[0], Vec4::new(0.2, 0.2, 0.2, 0.0), 1e-6);
    }

    #[test]
    fn footprint_is_the_world_footprint_times_scale() {
        let dir = tempfile::tempdir().unwrap();
        // 2x2: rows [black, white], [white, black]; its 1x1 mip is 0.5 grey.
        let t = png(
            dir.path(),
            "checker.png",
            2,
            2,
            &[
                [0, 0, 0, 255],
                [255, 255, 255, 255],
                [255, 255, 255, 255],
                [0, 0, 0, 255],
            ],
        );
        let mut ctx = GivenContext::default();
        let p = Vec3::new(0.25, 0.75, 0.0);
        let mut ins = inputs(t.clone(), p, Vec3::Z, 1.0, 1.0, "periodic");
        ins[7] = e("trilinear").into();
        // no footprint: the Z image at (0.25, 0.75), the black top-left texel centre
        assert_eq!(run("triplanar", ins, &ctx)[0], Vec4::ZERO);
        // footprint 0.5 world units, scale 2 -> 1.0 in uv = two texels -> level 1
        ctx.geom.footprint = 0.5;
        let p = Vec3::new(0.125, 0.375, 0.0);
        let mut ins = inputs(t, p, Vec3::Z, 2.0, 1.0, "periodic");
        ins[7] = e("trilinear").into();
        close4(
            run("triplanar", ins, &ctx)[0],
            Vec4::new(0.5, 0.5, 0.5, 0.0),
            1e-6,
        );
    }

    #[test]
    fn opposite_faces_read_the_same_way_round() {
        // upaxis z: the Y image is (P.x, P.z); on +Y its u runs against the view from outside.
        let p = Vec3::new(0.25, 0.0, 0.5);
        let z = Vec3::ZERO;
        assert_eq!(
            face_coords(p, Vec3::NEG_Y, UpAxis::Z, z)[1],
            Vec2::new(0.25, 0.5)
        );
        assert_eq!(
            face_coords(p, Vec3::Y, UpAxis::Z, z)[1],
            Vec2::new(-0.25, 0.5)
        );
        // upaxis y: X image (P.z, P.y) is unmirrored on -X, Z image (P.x, P.y) on +Z.
        let p = Vec3::new(0.1, 0.2, 0.3);
        let on = |n| face_coords(p, n, UpAxis::Y, z);
        assert_eq!(on(Vec3::NEG_X)[0], Vec2::new(0.3, 0.2));
        assert_eq!(on(Vec3::X)[0], Vec2::new(-0.3, 0.2));
        assert_eq!(on(Vec3::Z)[2], Vec2::new(0.1, 0.2));
        assert_eq!(on(Vec3::NEG_Z)[2], Vec2::new(-0.1, 0.2));
    }

    #[test]
    fn rotate_turns_each_plane_counter_clockwise() {
        let p = Vec3::new(1.0, 2.0, 3.0);
        // upaxis z, +Z face: Z image (P.x, P.y) = (1, 2); 90 degrees -> (-2, 1).
        let c = face_coords(p, Vec3::Z, UpAxis::Z, Vec3::new(0.0, 0.0, 90.0));
        assert!((c[2] - Vec2::new(-2.0, 1.0)).length() < 1e-6, "{}", c[2]);
        // The other planes are untouched: X image (P.y, P.z) = (2, 3).
        assert_eq!(c[0], Vec2::new(2.0, 3.0));
        // 45 degrees on the X image: (2, 3) -> ((2 - 3) / sqrt 2, (2 + 3) / sqrt 2).
        let c = face_coords(p, Vec3::X, UpAxis::Z, Vec3::new(45.0, 0.0, 0.0));
        let r = std::f32::consts::FRAC_1_SQRT_2;
        assert!((c[0] - Vec2::new(-r, 5.0 * r)).length() < 1e-5, "{}", c[0]);
    }

    #[test]
    fn patch_shows_one_plane_and_keeps_a_dominant_one() {
        let coords = [
            Vec2::new(0.3, 0.7),
            Vec2::new(1.3, 2.1),
            Vec2::new(5.5, 0.2),
        ];
        // A dominant plane (0.8 against 0.2) survives any jitter of +-0.15.
        assert_eq!(patch(Vec3::new(0.8, 0.2, 0.0), &coords), Vec3::X);
        assert_eq!(patch(Vec3::new(0.0, 0.1, 0.9), &coords), Vec3::Z);
        // Where two planes weigh alike each point shows exactly one, and both appear.
        let mut seen = [0; 3];
        for i in 0..400 {
            let c = [
                Vec2::new(i as f32 * 0.37, 1.0),
                Vec2::new(2.0, i as f32 * 0.23),
                coords[2],
            ];
            let w = patch(Vec3::new(0.5, 0.5, 0.0), &c);
            assert_eq!(w.x + w.y + w.z, 1.0);
            assert_eq!(w.z, 0.0);
            seen[w.y as usize] += 1;
        }
        assert!(seen[0] > 100 && seen[1] > 100, "{seen:?}");
    }

    #[test]
    fn screen_space_octaves_keep_a_tile_at_its_pixel_size() {
        // 64 px per tile at 1/256 world units per pixel: exactly 4 tiles per unit.
        assert_eq!(octaves(64.0, 1.0 / 256.0, 9.0), [(4.0, 1.0), (8.0, 0.0)]);
        // Twice as far (footprint doubled): exactly 2 per unit, the octave below.
        assert_eq!(octaves(64.0, 1.0 / 128.0, 9.0), [(2.0, 1.0), (4.0, 0.0)]);
        // In between, 3 tiles per unit: log2 3 = 1.585 -> 2 and 4 weighted 0.415, 0.585.
        let [(a, wa), (b, wb)] = octaves(64.0, 1.0 / 192.0, 9.0);
        assert_eq!((a, b), (2.0, 4.0));
        assert!((wa - (2.0 - 3f32.log2())).abs() < 1e-5 && (wa + wb - 1.0).abs() < 1e-6);
        // No footprint, or pixels 0: the world scale.
        assert_eq!(octaves(64.0, 0.0, 9.0)[0], (9.0, 1.0));
        assert_eq!(octaves(0.0, 0.01, 9.0)[0], (9.0, 1.0));
    }

    #[test]
    fn stochastic_tiling_keeps_a_flat_image_and_needs_periodic_wrap() {
        let dir = tempfile::tempdir().unwrap();
        let t = png(dir.path(), "flat.png", 2, 2, &[[51, 102, 153, 255]; 4]);
        let ctx = GivenContext::default();
        let mut ins = inputs(
            t.clone(),
            Vec3::new(2.3, -0.4, 7.1),
            Vec3::new(1.0, 2.0, 0.5),
            3.0,
            1.0,
            "periodic",
        );
        ins[13] = e("stochastic").into();
        ins[14] = Value::Int(4).into();
        let out = run("triplanar", ins, &ctx);
        close4(out[0], Vec4::new(0.2, 0.4, 0.6, 0.0), 1e-6);
        let mut ins = inputs(t, Vec3::ZERO, Vec3::Z, 1.0, 1.0, "mirror");
        ins[13] = e("stochastic").into();
        let err = crate::nodes::testing::try_run("triplanar", ins, &ctx).unwrap_err();
        assert_eq!(err.input, Some(Triplanar::WRAP));
    }

    #[test]
    fn a_field_turns_each_plane_so_u_runs_along_it() {
        let close = |a: f32, b: f32| assert!((a - b).abs() < 1e-3, "{a} != {b}");
        // +Z face (upaxis z, Z image (P.x, P.y)): a field along +Y is 90 degrees from u, so the
        // image turns by -90; with rotate 90 (across the field) it is not turned at all.
        let t = field_turns(Vec3::Y, Vec3::Z, UpAxis::Z, Vec3::ZERO);
        close(t[2], -90.0 + FLAT_FIELD.atan2(1.0).to_degrees());
        let t = field_turns(Vec3::new(1.0, 1.0, 0.0), Vec3::Z, UpAxis::Z, Vec3::splat(45.0));
        close(t[2], 45.0 - (1.0f32).atan2(1.0 + FLAT_FIELD * 2f32.sqrt()).to_degrees());
        // Only the field's part along the surface counts: the unit field (0.36, 0.48, 0.8)
        // lies (0.36, 0.48) along the +Z face, eased by FLAT_FIELD along u.
        let t = field_turns(Vec3::new(0.36, 0.48, 0.8), Vec3::Z, UpAxis::Z, Vec3::ZERO);
        close(t[2], -(0.48f32).atan2(0.36 + FLAT_FIELD).to_degrees());
        // A field along the normal (or none) leaves the plane's own turn.
        close(field_turns(Vec3::Z, Vec3::Z, UpAxis::Z, Vec3::splat(30.0))[2], 30.0);
        close(field_turns(Vec3::ZERO, Vec3::Z, UpAxis::Z, Vec3::ZERO)[2], 0.0);
    }

    #[test]
    fn a_turn_is_drawn_by_the_two_steps_beside_it() {
        // 15 degree steps: 30 alone, 37.5 half and half, 41.25 and beyond the next alone.
        assert_eq!(step_turns(30.0, 15.0), [(30.0, 1.0), (45.0, 0.0)]);
        assert_eq!(step_turns(33.0, 15.0), [(30.0, 1.0), (45.0, 0.0)]);
        assert_eq!(step_turns(37.5, 15.0), [(30.0, 0.5), (45.0, 0.5)]);
        assert_eq!(step_turns(42.0, 15.0), [(30.0, 0.0), (45.0, 1.0)]);
        // Strokes have no head or tail: -10 is 170, and past 165 the next step is 0 again.
        let [(a, wa), (b, wb)] = step_turns(-10.0, 15.0);
        assert_eq!((a, b), (165.0, 0.0));
        assert!((wa - 5.0 / 6.0).abs() < 1e-5 && (wa + wb - 1.0).abs() < 1e-6);
        assert_eq!(step_turns(179.0, 15.0)[1].0, 0.0);
    }

    #[test]
    fn a_field_picks_the_turned_copies_of_the_image() {
        // A 2x1 image, left texel black (alpha 1), right white (alpha 0); nearest lookups.
        let dir = tempfile::tempdir().unwrap();
        let t = halves(dir.path());
        let ctx = GivenContext::default();
        // +Z face at P = (0.25, 0.25): unturned, u = 0.25 reads black.
        let p = Vec3::new(0.25, 0.25, 0.0);
        let run_with = |d: Vec3, step: f32| {
            let mut ins = inputs(t.clone(), p, Vec3::Z, 1.0, 1.0, "periodic");
            ins[15] = Input::Reg(d.extend(0.0));
            ins[16] = f(step).into();
            run("triplanar", ins, &ctx)[1].x
        };
        assert_eq!(run_with(Vec3::X, 15.0), 1.0);
        // Along -Y the image turns by +90 (modulo 180): (0.25, 0.25) -> (-0.25, 0.25),
        // u = 0.75 in the periodic image, white.
        assert_eq!(run_with(Vec3::NEG_Y, 15.0), 0.0);
        // A field 45 degrees off u with 90 degree steps sits between the unturned copy (black)
        // and the quarter turn (white): the turn is atan(0.7071 / 0.7271) = 44.20 degrees
        // (the field eased by FLAT_FIELD), 0.4911 of the step, so the quarter turn weighs
        // (0.4911 - 0.25) * 2 = 0.4822 and the alpha is 0.5178.
        let a = run_with(Vec3::new(1.0, -1.0, 0.0), 90.0);
        assert!((a - 0.5178).abs() < 5e-4, "{a}");
        // A bad step is refused at its port.
        let mut ins = inputs(t.clone(), p, Vec3::Z, 1.0, 1.0, "periodic");
        ins[15] = Input::Reg(Vec4::X);
        ins[16] = f(0.0).into();
        let err = crate::nodes::testing::try_run("triplanar", ins, &ctx).unwrap_err();
        assert_eq!(err.input, Some(Triplanar::ANGLE_STEP));
    }
}
