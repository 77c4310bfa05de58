//! `strokes(...)`: the frame's feature lines as stylised strokes. Reference: [`DOC`].

use super::ports::ports;
use super::util_ports::{non_negative, positive};
use super::{BuildArgs, BuildError, Default, NodeDef, Output, Port, PortType};
use crate::eval::{Frame, Kernel, Service, Style};
use crate::lines::{MAX_PASSES, MAX_WIDTH};
use crate::lines::{Kind, KindSet};
use crate::types::Type;

/// The reference shown by `shadetree nodes strokes`.
pub const DOC: &str = "\
Ink coverage (0 paper .. 1 ink) of stylised strokes drawn along the frame's feature lines,
as Blender's Freestyle finds them: silhouettes (between faces turned towards and away from
the eye, against the background and other objects), creases (faces meeting at a dihedral
angle under `creaseAngle` degrees, 180 being flat: Freestyle's measure), borders (the rims of
open meshes), material borders (faces of one object with different materials) and
intersections (where two objects' faces cross). The defaults are Freestyle's default line
set: silhouette, crease and border.

Every edge is ray cast about once per pixel, so a line hidden behind another object stops
exactly where it goes behind; `hidden: true` draws the hidden parts instead (for dashed or
faint construction lines). The visible parts are chained into long strokes across adjacent
edges, then drawn anti-aliased, once per frame before shading. Inside a reflection
(`reflect()`), a graph's `strokes` are the lines as the mirror shows them: flat mirrors and
water reflect the lines too.

The stroke's width in pixels is `width`, times:
- the profile along the stroke, the quadratic through `profileStart`, `profileMid` and
  `profileEnd` at its start, middle and end (a pen's pressure);
- the taper: over `taper` pixels at each end the width falls to 0 as a quarter circle;
- `(d0 / depth)^byDistance`, with `d0` the depth of the scene's centre;
- `1 + byLight * (1 - 2 * light)`, light being the lit fraction 0..1 at the line: heavier in
  the dark, lighter in the light;
- `1 + byCurvature * bend`, the bend 0 on straight runs and 1 for a right angle turned within
  ten pixels.
A sketchy pen: `jitter` pixels of sideways wobble with a wave `wavelength` pixels long,
`overshoot` pixels run on past each end, `passes` strokes over each other (each wobbling its
own way). `grain` from 0 (solid ink) to 1 breaks the ink into dry-brush streaks. The wobble
and overshoot are functions of the world position along the line, so lines do not crawl as
the camera moves; `seed` picks another wobble.

Ports (all constant): silhouette, crease, border, material, intersection, hidden (bool);
creaseAngle (0..180, default 134.43); width (0..256 px, default 1.5); taper, jitter,
overshoot (px, >= 0, default 0); wavelength (px, > 0, default 40); profileStart, profileMid,
profileEnd (>= 0, default 1); byDistance (default 0); byLight (0..1, default 0); byCurvature
(>= 0, default 0); passes (1..8, default 1); grain (0..1, default 0); seed (int).
A graph may use several `strokes(...)` with different sets and styles: `lerp(paper, ink,
strokes(crease: false, width: 2.5))`. `render --svg OUT.svg` writes the strokes of every style but
the hidden-line ones as vectors. In tests: `given strokes = ...`.";

const B: PortType = PortType::Fixed(Type::Bool);
const F: PortType = PortType::Fixed(Type::Float);

ports! {
    /// The inputs of `strokes`.
    struct Strokes {
        SILHOUETTE = Port::new("silhouette", B, Default::Bool(true), "draw silhouettes").constant(),
        CREASE = Port::new("crease", B, Default::Bool(true), "draw creases").constant(),
        BORDER = Port::new("border", B, Default::Bool(true), "draw open-mesh borders").constant(),
        MATERIAL = Port::new("material", B, Default::Bool(false), "draw material borders")
            .constant(),
        INTERSECTION = Port::new(
            "intersection", B, Default::Bool(false), "draw intersections between objects",
        )
        .constant(),
        CREASE_ANGLE = Port::new(
            "creaseAngle", F, Default::Float(134.43),
            "dihedral angle in degrees under which an edge is a crease (0..180)",
        )
        .constant(),
        HIDDEN = Port::new("hidden", B, Default::Bool(false), "draw the hidden lines instead")
            .constant(),
        WIDTH = Port::new("width", F, Default::Float(1.5), "line width in pixels (0..256)")
            .constant(),
        TAPER = Port::new("taper", F, Default::Float(0.0), "pixels over which ends thin out")
            .constant(),
        PROFILE_START = Port::new("profileStart", F, Default::Float(1.0), "width at the start")
            .constant(),
        PROFILE_MID = Port::new("profileMid", F, Default::Float(1.0), "width at the middle")
            .constant(),
        PROFILE_END = Port::new("profileEnd", F, Default::Float(1.0), "width at the end")
            .constant(),
        BY_DISTANCE = Port::new(
            "byDistance", F, Default::Float(0.0), "exponent of (scene depth / depth)",
        )
        .constant(),
        BY_LIGHT = Port::new("byLight", F, Default::Float(0.0), "heavier in the dark (0..1)")
            .constant(),
        BY_CURVATURE = Port::new(
            "byCurvature", F, Default::Float(0.0), "heavier on bends (>= 0)",
        )
        .constant(),
        JITTER = Port::new("jitter", F, Default::Float(0.0), "sideways wobble in pixels")
            .constant(),
        WAVELENGTH = Port::new("wavelength", F, Default::Float(40.0), "wobble length in pixels")
            .constant(),
        OVERSHOOT = Port::new("overshoot", F, Default::Float(0.0), "pixels past each end")
            .constant(),
        PASSES = Port::new(
            "passes", PortType::Fixed(Type::Int), Default::Int(1), "strokes drawn over each other",
        )
        .constant(),
        GRAIN = Port::new("grain", F, Default::Float(0.0), "dry-brush breaks (0..1)").constant(),
        SEED = Port::new("seed", PortType::Fixed(Type::Int), Default::Int(0), "wobble seed")
            .constant(),
    }
}

pub static STROKES: NodeDef = NodeDef {
    name: "strokes",
    aliases: &[],
    category: "context",
    summary: "coverage of stylised strokes along silhouettes, creases, borders (Freestyle)",
    doc: DOC,
    inputs: &Strokes::PORTS,
    variadic: None,
    outputs: &[Output {
        name: "out",
        ty: PortType::Fixed(Type::Float),
        doc: "ink coverage, 0 paper .. 1 ink",
    }],
    services: &[Service::Strokes],
    context: true,
    build: |args: &BuildArgs| -> Result<Box<dyn Kernel>, BuildError> {
        Ok(Box::new(StrokesKernel(style(args)?)))
    },
};

/// The style the ports describe, each checked at its port.
fn style(args: &BuildArgs) -> Result<Style, BuildError> {
    let flag = |i: usize| args.bool(i).unwrap_or(false);
    let kinds: KindSet = [
        (Strokes::SILHOUETTE, Kind::Silhouette),
        (Strokes::CREASE, Kind::Crease),
        (Strokes::BORDER, Kind::Border),
        (Strokes::MATERIAL, Kind::Material),
        (Strokes::INTERSECTION, Kind::Intersection),
    ]
    .into_iter()
    .filter(|(i, _)| flag(*i))
    .map(|(_, k)| k)
    .collect();
    let at_most = |i: usize, what: &str, max: f32, hint: &str| -> Result<f32, BuildError> {
        let x = non_negative(args, i, what)?;
        if x <= max {
            Ok(x)
        } else {
            Err(BuildError::at(i, format!("`{what}` is {x}, but must be at most {max}")).hint(hint))
        }
    };
    let whole = |i: usize, what: &str, range: std::ops::RangeInclusive<i64>| {
        args.int(i)
            .filter(|n| range.contains(n))
            .ok_or_else(|| {
                BuildError::at(
                    i,
                    format!(
                        "`{what}` must be a whole number from {} to {}",
                        range.start(),
                        range.end()
                    ),
                )
            })
    };
    Ok(Style {
        kinds,
        crease_angle: at_most(
            Strokes::CREASE_ANGLE,
            "creaseAngle",
            180.0,
            "an angle in degrees: 180 is flat, a cube's edges are 90; Freestyle's default is 134.43",
        )?,
        hidden: flag(Strokes::HIDDEN),
        width: at_most(
            Strokes::WIDTH,
            "width",
            MAX_WIDTH,
            "a width in pixels: ink lines are 1 to 4, a bold brush 10 to 30",
        )?,
        taper: non_negative(args, Strokes::TAPER, "taper")?,
        profile: [
            non_negative(args, Strokes::PROFILE_START, "profileStart")?,
            non_negative(args, Strokes::PROFILE_MID, "profileMid")?,
            non_negative(args, Strokes::PROFILE_END, "profileEnd")?,
        ],
        by_distance: {
            let x = args.float(Strokes::BY_DISTANCE).filter(|x| x.abs() <= 8.0);
            x.ok_or_else(|| {
                BuildError::at(Strokes::BY_DISTANCE, "`byDistance` must be a number from -8 to 8")
                    .hint("1 thins lines in proportion to their distance; 0 turns it off")
            })?
        },
        by_light: at_most(Strokes::BY_LIGHT, "byLight", 1.0, "0 ignores the light, 1 is the most")?,
        by_curvature: non_negative(args, Strokes::BY_CURVATURE, "byCurvature")?,
        jitter: at_most(Strokes::JITTER, "jitter", MAX_WIDTH, "a wobble in pixels, 0.5 to 3")?,
        wavelength: positive(args, Strokes::WAVELENGTH, "wavelength")?,
        overshoot: at_most(
            Strokes::OVERSHOOT,
            "overshoot",
            MAX_WIDTH,
            "pixels past each end, 2 to 10",
        )?,
        passes: whole(Strokes::PASSES, "passes", 1..=MAX_PASSES as i64)? as u32,
        grain: at_most(Strokes::GRAIN, "grain", 1.0, "0 solid ink .. 1 a dry brush")?,
        seed: args.int(Strokes::SEED).unwrap_or(0) as u32,
    })
}

struct StrokesKernel(Style);

impl Kernel for StrokesKernel {
    fn eval(&self, f: &mut Frame<'_>) {
        let v = if self.0.kinds.is_empty() || self.0.width == 0.0 {
            0.0
        } else {
            f.ctx().strokes(&self.0)
        };
        f.set_float(0, v);
    }

    fn style(&self) -> Option<&Style> {
        Some(&self.0)
    }
}

#[cfg(test)]
mod tests {
    use super::Strokes;
    use crate::eval::GivenContext;
    use crate::nodes::testing::{build_error, close, eval_in, eval_probe};
    use crate::types::Value;

    /// The ports' defaults with `(port, value)` replaced.
    fn with(changes: &[(usize, Value)]) -> Vec<Value> {
        let mut v: Vec<Value> = Strokes::PORTS
            .iter()
            .map(|p| p.default.value().expect("constant defaults"))
            .collect();
        for (i, x) in changes {
            v[*i] = x.clone();
        }
        v
    }

    #[test]
    fn reads_the_context() {
        let ctx = GivenContext {
            strokes: 0.75,
            ..GivenContext::default()
        };
        close(eval_in("strokes", &with(&[]), &ctx)[0].x, 0.75, 0.0);
    }

    #[test]
    fn the_style_reaches_the_service() {
        close(eval_probe("strokes", &with(&[(Strokes::WIDTH, Value::Float(2.5))]))[0].x, 2.5, 0.0);
        // No line kind or no width: nothing is asked for.
        let none = with(&[
            (Strokes::SILHOUETTE, Value::Bool(false)),
            (Strokes::CREASE, Value::Bool(false)),
            (Strokes::BORDER, Value::Bool(false)),
        ]);
        close(eval_probe("strokes", &none)[0].x, 0.0, 0.0);
        close(eval_probe("strokes", &with(&[(Strokes::WIDTH, Value::Float(0.0))]))[0].x, 0.0, 0.0);
    }

    #[test]
    fn bad_ports_are_refused_at_the_port() {
        for (port, x, says) in [
            (Strokes::CREASE_ANGLE, Value::Float(181.0), "at most 180"),
            (Strokes::CREASE_ANGLE, Value::Float(f32::NAN), "finite"),
            (Strokes::CREASE_ANGLE, Value::Float(-1.0), "negative"),
            (Strokes::WIDTH, Value::Float(1e6), "at most 256"),
            (Strokes::PASSES, Value::Int(0), "from 1 to 8"),
            (Strokes::PASSES, Value::Int(100), "from 1 to 8"),
            (Strokes::GRAIN, Value::Float(2.0), "at most 1"),
            (Strokes::WAVELENGTH, Value::Float(0.0), "greater than 0"),
            (Strokes::BY_DISTANCE, Value::Float(f32::INFINITY), "from -8 to 8"),
        ] {
            let e = build_error("strokes", &with(&[(port, x.clone())]));
            assert_eq!(e.input, Some(port), "{x:?}: {}", e.message);
            assert!(e.message.contains(says), "{x:?}: {}", e.message);
        }
    }
}
