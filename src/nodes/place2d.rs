//! `place2d` — Maya's place2dTexture (NODES.md §6): positions a texture frame on the surface
//! and tiles the texture inside it. Reference: [`DOC`]. The MaterialX variant is
//! `place2dMx` (place2d_mx.rs); both share [`box_footprint`].

use super::ports::ports;
use super::{BuildArgs, BuildError, Default, NodeDef, Output, Port, PortType};
use crate::eval::{Frame, Kernel};
use crate::math::perlin2;
use crate::types::Type;
use glam::{Mat2, Vec2};

const DOC: &str = "\
Maya `place2dTexture`: turns the surface uv into the coordinate a 2D texture samples. A
*texture frame* is placed on the surface (`coverage`, `translateFrame`, `rotateFrame`,
`wrapU/V`) and the texture is tiled inside it (`repeatUV`, `offset`, `stagger`,
`mirrorU/V`, `rotateUV`, `noiseUV`). Cross-hatching uses several copies with different
`rotateUV`/`offset` on one stroke image.

    image(\"strokes.png\", uv: place2d(rotateUV: 45, repeatUV: vec2(4, 4)))

**Ports.** `uv` vec2 (default: the surface uv, with its footprint), `coverage` (1,1),
`translateFrame` (0,0), `rotateFrame` degrees 0, `mirrorU`/`mirrorV` false, `wrapU`/`wrapV`
true, `stagger` false, `repeatUV` (1,1), `offset` (0,0), `rotateUV` degrees 0, `noiseUV`
(0,0), `seed` (constant whole number, 0: which noise pattern `noiseUV` uses). Output `outUV`.

**Order of operations** (rot = counter-clockwise rotation of the coordinates about
c = (0.5, 0.5), which makes the image turn clockwise):

1. noise: `p = uv + noiseUV ⊙ n(15 u, 15 v)`, n two seeded Perlin noises in [-1, 1]
   (skipped when noiseUV = 0);
2. `p = c + rot(p - c, rotateFrame)`;
3. `fr = (p - translateFrame) / max(coverage, 1e-6)`;
4. wrap: if wrapU and fr.u lies outside [0, 1 / coverage.u], `fr.u = fmodp(fr.u, 1 /
   coverage.u)`; same for v (shadetree choice: the closed frame is kept, so uv = 1 stays 1
   rather than wrapping to 0);
5. if fr.u or fr.v lies outside [0, 1] (0 and 1 are inside): the *outside* marker;
6. `s = fr ⊙ repeatUV + offset`;
7. stagger: if floor(s.v) is odd, `s.u += 0.5`;
8. mirror: if mirrorU and floor(s.u) is odd, `s.u = 2 floor(s.u) + 1 - s.u` (same for v);
9. `s = c + rot(s - c, rotateUV)`; `outUV = s` (not reduced to [0, 1): the texture wraps).

**Outside marker.** Outside the frame `outUV` is (NaN, NaN) with a zero footprint; `image`
and `uvRamp` give their `defaultColor` there. A non-finite input uv is also outside.

**Footprint** (shadetree choice). The uv's per-pixel footprint (zw) is carried through the
linear part M = rot(rotateUV) · diag(repeatUV / coverage) · rot(rotateFrame) as the
bounding box of the transformed footprint box: `fp'_i = Σ_j |M_ij| fp_j`. Exact for scales
and quarter turns, conservative (never too sharp) in between; mirroring keeps it; the
noise's own derivative is ignored.";

const V2: PortType = PortType::Fixed(Type::Vec2);
const F: PortType = PortType::Fixed(Type::Float);
const B: PortType = PortType::Fixed(Type::Bool);

ports! {
    /// The inputs of `place2d`.
    struct Place2d {
        UV = Port::new(
            "uv",
            V2,
            Default::Context("uv"),
            "the surface uv with its footprint",
        ),
        COVERAGE = Port::new(
            "coverage",
            V2,
            Default::Vec2(1.0, 1.0),
            "size of the texture frame in uv units (<= 0 reads as 1e-6)",
        ),
        TRANSLATE_FRAME = Port::new(
            "translateFrame",
            V2,
            Default::Vec2(0.0, 0.0),
            "where the frame's corner sits",
        ),
        ROTATE_FRAME = Port::new(
            "rotateFrame",
            F,
            Default::Float(0.0),
            "frame rotation about (0.5, 0.5), degrees, counter-clockwise on the coordinates",
        ),
        MIRROR_U = Port::new(
            "mirrorU",
            B,
            Default::Bool(false),
            "mirror every other tile in u",
        ),
        MIRROR_V = Port::new(
            "mirrorV",
            B,
            Default::Bool(false),
            "mirror every other tile in v",
        ),
        WRAP_U = Port::new(
            "wrapU",
            B,
            Default::Bool(true),
            "repeat the frame in u (else outside it gives the default colour)",
        ),
        WRAP_V = Port::new("wrapV", B, Default::Bool(true), "repeat the frame in v"),
        STAGGER = Port::new(
            "stagger",
            B,
            Default::Bool(false),
            "shift every other row of tiles by half a tile",
        ),
        REPEAT_UV = Port::new("repeatUV", V2, Default::Vec2(1.0, 1.0), "tiles per frame"),
        OFFSET = Port::new(
            "offset",
            V2,
            Default::Vec2(0.0, 0.0),
            "added after the repeat, in tiles",
        ),
        ROTATE_UV = Port::new(
            "rotateUV",
            F,
            Default::Float(0.0),
            "tile rotation about (0.5, 0.5), degrees, counter-clockwise on the coordinates",
        ),
        NOISE_UV = Port::new(
            "noiseUV",
            V2,
            Default::Vec2(0.0, 0.0),
            "amplitude of the uv jitter (noise at 15x the uv frequency)",
        ),
        SEED = Port::new(
            "seed",
            PortType::Fixed(Type::Int),
            Default::Int(0),
            "which noise pattern noiseUV uses (a constant whole number)",
        )
        .constant(),
    }
}

pub static PLACE2D: NodeDef = NodeDef {
    name: "place2d",
    aliases: &["place2dTexture"],
    category: "texture",
    summary: "Maya place2dTexture: texture frame, repeat, offset, mirror, stagger, rotate, noise",
    doc: DOC,
    inputs: &Place2d::PORTS,
    variadic: None,
    outputs: &[Output {
        name: "outUV",
        ty: V2,
        doc: "the placed uv with its footprint; (NaN, NaN) outside the frame",
    }],
    services: &[],
    context: false,
    build,
};

/// Smallest coverage component, standing in for zero or negative coverage.
const EPS: f32 = 1e-6;
const CENTRE: Vec2 = Vec2::splat(0.5);

fn build(args: &BuildArgs) -> Result<Box<dyn Kernel>, BuildError> {
    let seed = match args.consts[Place2d::SEED] {
        None => 0,
        Some(_) => args
            .int(13)
            .and_then(|s| u32::try_from(s).ok())
            .ok_or_else(|| {
                BuildError::at(
                    Place2d::SEED,
                    "`seed` must be a whole number from 0 to 4294967295",
                )
            })?,
    };
    Ok(Box::new(Place2dKernel { seed }))
}

struct Place2dKernel {
    seed: u32,
}

/// Counter-clockwise rotation by `deg` degrees.
fn rotation(deg: f32) -> Mat2 {
    Mat2::from_angle(deg.to_radians())
}

/// `x` modulo `p`, floored (result in [0, p)).
fn fmodp(x: f32, p: f32) -> f32 {
    x - p * (x / p).floor()
}

/// The frame wrap: `fmodp(x, p)` for `x` outside `[0, p]`; the closed period itself is kept,
/// so the frame's far edge (`x = p`) stays 1 rather than jumping back to 0.
fn wrap(x: f32, p: f32) -> f32 {
    if (0.0..=p).contains(&x) {
        x
    } else {
        fmodp(x, p)
    }
}

fn is_odd(x: f32) -> bool {
    x.floor().rem_euclid(2.0) == 1.0
}

/// The footprint box `fp` through the linear map `m`: the per-axis extent of the transformed
/// box, `Σ_j |m_ij| fp_j` (exact for scales and quarter turns, conservative otherwise).
pub(crate) fn box_footprint(m: Mat2, fp: Vec2) -> Vec2 {
    let a = m.abs();
    a * fp.abs()
}

impl Kernel for Place2dKernel {
    fn eval(&self, f: &mut Frame<'_>) {
        let r = f.get(Place2d::UV);
        let (uv, fp) = (Vec2::new(r.x, r.y), Vec2::new(r.z, r.w));
        let coverage = f.vec2(Place2d::COVERAGE).max(Vec2::splat(EPS));
        let translate = f.vec2(Place2d::TRANSLATE_FRAME);
        let frame_rot = rotation(f.float(Place2d::ROTATE_FRAME));
        let (mirror_u, mirror_v) = (f.bool(Place2d::MIRROR_U), f.bool(Place2d::MIRROR_V));
        let (wrap_u, wrap_v) = (f.bool(Place2d::WRAP_U), f.bool(Place2d::WRAP_V));
        let stagger = f.bool(Place2d::STAGGER);
        let repeat = f.vec2(Place2d::REPEAT_UV);
        let offset = f.vec2(Place2d::OFFSET);
        let uv_rot = rotation(f.float(Place2d::ROTATE_UV));
        let noise = f.vec2(Place2d::NOISE_UV);

        let mut p = uv;
        if noise != Vec2::ZERO {
            let q = uv * 15.0;
            let n = Vec2::new(perlin2(q, self.seed), perlin2(q, self.seed ^ 0x68e3_1da4));
            p += noise * n;
        }
        p = CENTRE + frame_rot * (p - CENTRE);
        let mut fr = (p - translate) / coverage;
        if wrap_u {
            fr.x = wrap(fr.x, 1.0 / coverage.x);
        }
        if wrap_v {
            fr.y = wrap(fr.y, 1.0 / coverage.y);
        }
        let inside = |x: f32| (0.0..=1.0).contains(&x);
        if !(inside(fr.x) && inside(fr.y)) {
            f.set_vec2(0, Vec2::NAN, Vec2::ZERO);
            return;
        }
        let mut s = fr * repeat + offset;
        if stagger && is_odd(s.y) {
            s.x += 0.5;
        }
        if mirror_u && is_odd(s.x) {
            s.x = 2.0 * s.x.floor() + 1.0 - s.x;
        }
        if mirror_v && is_odd(s.y) {
            s.y = 2.0 * s.y.floor() + 1.0 - s.y;
        }
        s = CENTRE + uv_rot * (s - CENTRE);
        let m = uv_rot * Mat2::from_diagonal(repeat / coverage) * frame_rot;
        f.set_vec2(0, s, box_footprint(m, fp));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nodes::testing::run_regs;
    use crate::nodes::testing::{close, eval};
    use crate::types::Value;
    use glam::Vec4;

    /// Named overrides of the defaults.
    #[derive(Clone, Copy)]
    struct P {
        coverage: Vec2,
        translate: Vec2,
        rotate_frame: f32,
        mirror: (bool, bool),
        wrap: (bool, bool),
        stagger: bool,
        repeat: Vec2,
        offset: Vec2,
        rotate_uv: f32,
        noise: Vec2,
    }

    const D: P = P {
        coverage: Vec2::ONE,
        translate: Vec2::ZERO,
        rotate_frame: 0.0,
        mirror: (false, false),
        wrap: (true, true),
        stagger: false,
        repeat: Vec2::ONE,
        offset: Vec2::ZERO,
        rotate_uv: 0.0,
        noise: Vec2::ZERO,
    };

    fn inputs(p: P, uv: Vec2) -> Vec<Value> {
        let v = Value::Vec2;
        vec![
            v(uv),
            v(p.coverage),
            v(p.translate),
            Value::Float(p.rotate_frame),
            Value::Bool(p.mirror.0),
            Value::Bool(p.mirror.1),
            Value::Bool(p.wrap.0),
            Value::Bool(p.wrap.1),
            Value::Bool(p.stagger),
            v(p.repeat),
            v(p.offset),
            Value::Float(p.rotate_uv),
            v(p.noise),
            Value::Int(0),
        ]
    }

    fn place(p: P, u: f32, v: f32) -> Vec2 {
        let out = eval("place2d", &inputs(p, Vec2::new(u, v)))[0];
        Vec2::new(out.x, out.y)
    }

    #[track_caller]
    fn at(p: P, uv: (f32, f32), want: (f32, f32)) {
        let got = place(p, uv.0, uv.1);
        assert!(
            (got - Vec2::new(want.0, want.1)).abs().max_element() <= 1e-5,
            "{uv:?} -> {got}, want {want:?}"
        );
    }

    #[track_caller]
    fn outside(p: P, uv: (f32, f32)) {
        let got = place(p, uv.0, uv.1);
        assert!(
            got.x.is_nan() && got.y.is_nan(),
            "{uv:?} -> {got}, want outside"
        );
    }

    #[test]
    fn defaults_and_wrap() {
        at(D, (0.3, 0.7), (0.3, 0.7));
        at(D, (1.3, -0.2), (0.3, 0.8));
        let no_wrap = P {
            wrap: (false, false),
            ..D
        };
        outside(no_wrap, (1.3, 0.5));
        // The frame edges are inside.
        at(no_wrap, (1.0, 0.0), (1.0, 0.0));
    }

    #[test]
    fn repeat() {
        let p = P {
            repeat: Vec2::new(2.0, 3.0),
            ..D
        };
        at(p, (0.3, 0.7), (0.6, 2.1));
    }

    #[test]
    fn coverage_and_translate_frame() {
        let p = P {
            coverage: Vec2::splat(0.5),
            translate: Vec2::splat(0.25),
            wrap: (false, false),
            ..D
        };
        at(p, (0.5, 0.5), (0.5, 0.5));
        outside(p, (0.1, 0.5));
        let p = P {
            wrap: (true, true),
            ..p
        };
        at(p, (1.3, 0.5), (0.1, 0.5));
        outside(p, (0.8, 0.5));
    }

    #[test]
    fn mirror_and_stagger() {
        let p = P {
            repeat: Vec2::new(2.0, 1.0),
            mirror: (true, false),
            ..D
        };
        at(p, (0.7, 0.5), (1.6, 0.5));
        // Even tiles are not mirrored.
        at(p, (0.2, 0.5), (0.4, 0.5));
        let p = P {
            repeat: Vec2::new(2.0, 2.0),
            stagger: true,
            ..D
        };
        at(p, (0.25, 0.6), (1.0, 1.2));
        at(p, (0.25, 0.2), (0.5, 0.4));
        let p = P {
            repeat: Vec2::new(1.0, 2.0),
            mirror: (false, true),
            ..D
        };
        at(p, (0.5, 0.7), (0.5, 1.6));
    }

    #[test]
    fn rotations_are_counter_clockwise_on_coordinates() {
        let p = P {
            rotate_uv: 90.0,
            ..D
        };
        at(p, (1.0, 0.5), (0.5, 1.0));
        at(p, (0.5, 0.5), (0.5, 0.5));
        // rotateFrame 90 about the centre, then the (wrapping) default frame.
        let p = P {
            rotate_frame: 90.0,
            ..D
        };
        at(p, (0.75, 0.5), (0.5, 0.75));
    }

    #[test]
    fn non_positive_coverage_reads_as_epsilon() {
        let p = P {
            coverage: Vec2::new(0.0, -1.0),
            wrap: (false, false),
            ..D
        };
        // (0.5 / 1e-6) is far outside the frame; only uv = 0 stays inside.
        outside(p, (0.5, 0.5));
        at(p, (0.0, 0.0), (0.0, 0.0));
    }

    #[test]
    fn zero_repeat_collapses_to_offset() {
        let p = P {
            repeat: Vec2::ZERO,
            offset: Vec2::new(0.25, 0.75),
            ..D
        };
        at(p, (0.3, 0.9), (0.25, 0.75));
    }

    #[test]
    fn non_finite_uv_is_outside() {
        outside(D, (f32::NAN, 0.5));
        outside(D, (f32::INFINITY, 0.5));
    }

    #[test]
    fn noise_is_seeded_bounded_and_off_by_default() {
        let p = P {
            noise: Vec2::splat(0.01),
            wrap: (false, false),
            ..D
        };
        let uv = Vec2::new(0.41, 0.53);
        let a = eval("place2d", &inputs(p, uv))[0];
        let b = eval("place2d", &inputs(p, uv))[0];
        assert_eq!(a, b);
        let moved = Vec2::new(a.x, a.y) - uv;
        assert!(moved != Vec2::ZERO && moved.abs().max_element() <= 0.01);
        let mut seeded = inputs(p, uv);
        seeded[13] = Value::Int(7);
        assert_ne!(eval("place2d", &seeded)[0], a);
        // Perlin noise is zero on its lattice: 15·uv on whole numbers does not move.
        at(p, (0.2, 0.4), (0.2, 0.4));
    }

    fn regs(p: P, uv: Vec2, fp: Vec2) -> Vec4 {
        let values = inputs(p, uv);
        let mut r: Vec<Vec4> = values
            .iter()
            .map(|v| v.to_register().unwrap_or(Vec4::ZERO))
            .collect();
        r[0] = Vec4::new(uv.x, uv.y, fp.x, fp.y);
        let consts: Vec<Option<Value>> = values.into_iter().map(Some).collect();
        run_regs("place2d", &r, &consts, Type::Vec2)[0]
    }

    #[test]
    fn footprint_follows_repeat_coverage_and_rotation() {
        let fp = Vec2::new(0.01, 0.02);
        let out = regs(D, Vec2::splat(0.3), fp);
        assert_eq!((out.z, out.w), (0.01, 0.02));
        let p = P {
            repeat: Vec2::new(4.0, 2.0),
            coverage: Vec2::new(0.5, 1.0),
            ..D
        };
        let out = regs(p, Vec2::splat(0.3), fp);
        close(out.z, 0.08, 1e-7);
        close(out.w, 0.04, 1e-7);
        // A quarter turn swaps the axes; 45 degrees gives the bounding box.
        let p = P {
            rotate_uv: 90.0,
            ..D
        };
        let out = regs(p, Vec2::splat(0.3), fp);
        close(out.z, 0.02, 1e-7);
        close(out.w, 0.01, 1e-7);
        let p = P {
            rotate_uv: 45.0,
            ..D
        };
        let out = regs(p, Vec2::splat(0.3), fp);
        let h = std::f32::consts::FRAC_1_SQRT_2 * 0.03;
        close(out.z, h, 1e-7);
        close(out.w, h, 1e-7);
        // Outside: the marker has no footprint.
        let p = P {
            wrap: (false, false),
            ..D
        };
        let out = regs(p, Vec2::splat(2.0), fp);
        assert!(out.x.is_nan() && out.z == 0.0 && out.w == 0.0);
    }

    #[test]
    fn negative_seed_is_a_build_error() {
        let mut values = inputs(D, Vec2::ZERO);
        values[13] = Value::Int(-1);
        let e = crate::nodes::testing::build_error("place2d", &values);
        assert_eq!(e.input, Some(13));
    }
}
