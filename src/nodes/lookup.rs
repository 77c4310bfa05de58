//! The sorted-stops lookup both ramps share (`ramp`, `uvRamp`; NODES.md §2.2 and Appendix A):
//! the stop ports, the interpolation names and [`Lookup`], the one implementation of every
//! interpolation mode.

use super::ports::ports;
use super::{BuildArgs, BuildError, Default, Output, Port, PortType, Variadic, VariadicSyntax};
use crate::math::lum_maya;
use crate::types::Type;
use glam::Vec4;
use std::f32::consts::{FRAC_PI_2, PI};

const F: PortType = PortType::Fixed(Type::Float);
const C: PortType = PortType::Fixed(Type::Color);

/// The interpolation names, in the order of Maya's enum followed by Blender's extra modes.
pub(crate) const INTERPOLATIONS: &[&str] = &[
    "none",
    "linear",
    "exponentialUp",
    "exponentialDown",
    "smooth",
    "bump",
    "spike",
    "ease",
    "bspline",
    "cardinal",
];

pub(crate) const INTERPOLATION: Port = Port::new(
    "interpolation",
    PortType::Enum(INTERPOLATIONS),
    Default::Enum("linear"),
    "how colours blend between stops: none, linear, exponentialUp, exponentialDown, smooth, \
     bump, spike (Maya); ease, bspline, cardinal (Blender)",
)
.constant();

ports! {
    /// The fields of one stop.
    pub(crate) struct Stop {
        POSITION = Port::new(
            "position",
            F,
            Default::Required,
            "where the stop sits (a constant; any finite number, any order)",
        )
        .constant(),
        COLOR = Port::new(
            "color",
            C,
            Default::Required,
            "the stop's colour or control image, computed only when the lookup needs it",
        )
        .lazy(),
    }
}

/// The stops of both ramps.
pub(crate) const ENTRIES: Variadic = Variadic {
    name: "entries",
    syntax: VariadicSyntax::Stops,
    fields: &Stop::PORTS,
    min: 0,
};

pub(crate) const OUTPUTS: &[Output] = &[
    Output {
        name: "outColor",
        ty: C,
        doc: "the looked-up colour after colour balance",
    },
    Output {
        name: "outAlpha",
        ty: F,
        doc: "alpha after colour balance (lumMaya of the colour by default)",
    },
];

/// A ramp parameter made safe: NaN reads as 0, everything else is clamped to [0, 1].
pub(crate) fn unit(t: f32) -> f32 {
    if t.is_nan() {
        0.0
    } else {
        t.clamp(0.0, 1.0)
    }
}

/// Weight function of a two-stop blend.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Weight {
    Linear,
    ExponentialUp,
    ExponentialDown,
    Smooth,
    Bump,
    Spike,
    Ease,
}

impl Weight {
    fn at(self, d: f32, a: Vec4, b: Vec4) -> f32 {
        let ease_out = || (d * FRAC_PI_2).sin();
        let ease_in = || 1.0 - (d * FRAC_PI_2).cos();
        match self {
            Weight::Linear => d,
            Weight::ExponentialUp => d * d,
            Weight::ExponentialDown => 1.0 - (1.0 - d) * (1.0 - d),
            Weight::Smooth => (1.0 - (PI * d).cos()) / 2.0,
            Weight::Bump if lum_maya(a.truncate()) < lum_maya(b.truncate()) => ease_out(),
            Weight::Spike if lum_maya(a.truncate()) > lum_maya(b.truncate()) => ease_out(),
            Weight::Bump | Weight::Spike => ease_in(),
            Weight::Ease => d * d * (3.0 - 2.0 * d),
        }
    }
}

/// Blender's four-stop curves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Spline {
    BSpline,
    Cardinal,
}

impl Spline {
    /// Weights of `P_-1, L, R, P_2` at local parameter `s` in [0, 1].
    fn weights(self, s: f32) -> [f32; 4] {
        let (s2, s3) = (s * s, s * s * s);
        match self {
            Spline::BSpline => [
                (1.0 - s) * (1.0 - s) * (1.0 - s) / 6.0,
                (3.0 * s3 - 6.0 * s2 + 4.0) / 6.0,
                (-3.0 * s3 + 3.0 * s2 + 3.0 * s + 1.0) / 6.0,
                s3 / 6.0,
            ],
            Spline::Cardinal => {
                // Blender's KEY_CARDINAL tension (Catmull-Rom would be 0.5).
                const T: f32 = 0.71;
                [
                    -T * s * (1.0 - s) * (1.0 - s),
                    1.0 + (T - 3.0) * s2 + (2.0 - T) * s3,
                    T * s + (3.0 - 2.0 * T) * s2 + (T - 2.0) * s3,
                    -T * s2 * (1.0 - s),
                ]
            }
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Interp {
    /// Maya None / Blender Constant: the left stop of the span.
    Step,
    /// The Maya modes and Blender Linear/Ease: two stops and a weight.
    Blend(Weight),
    /// Blender B-Spline/Cardinal: four stops.
    Curve(Spline),
}

impl Interp {
    fn from_name(name: &str) -> Option<Interp> {
        Some(match name {
            "none" => Interp::Step,
            "linear" => Interp::Blend(Weight::Linear),
            "exponentialUp" => Interp::Blend(Weight::ExponentialUp),
            "exponentialDown" => Interp::Blend(Weight::ExponentialDown),
            "smooth" => Interp::Blend(Weight::Smooth),
            "bump" => Interp::Blend(Weight::Bump),
            "spike" => Interp::Blend(Weight::Spike),
            "ease" => Interp::Blend(Weight::Ease),
            "bspline" => Interp::Curve(Spline::BSpline),
            "cardinal" => Interp::Curve(Spline::Cardinal),
            _ => return None,
        })
    }
}

/// The sorted stops of a ramp and its interpolation: the one 1D lookup `R(t)` of NODES.md §2.2
/// and Appendix A.
pub(crate) struct Lookup {
    /// Positions, ascending.
    pos: Box<[f32]>,
    /// For each sorted stop, the flattened input index of its colour.
    color: Box<[usize]>,
    interp: Interp,
}

impl Lookup {
    /// Reads the constant [`Stop`]s that follow the `fixed` ports and the interpolation at
    /// input `interp`, and sorts the stops (stable, so ties keep the written order).
    pub(crate) fn build(
        args: &BuildArgs,
        fixed: usize,
        interp: usize,
    ) -> Result<Lookup, BuildError> {
        let name = args.name(interp).unwrap_or("linear");
        let interp_mode = Interp::from_name(name).ok_or_else(|| {
            BuildError::at(interp, format!("unknown interpolation `{name}`"))
                .hint(format!("use one of: {}", INTERPOLATIONS.join(", ")))
        })?;
        let mut stops = Vec::with_capacity(args.entries);
        for k in 0..args.entries {
            let stop = fixed + Stop::COUNT * k;
            let at = stop + Stop::POSITION;
            let p = args.float(at).ok_or_else(|| {
                BuildError::at(at, "a ramp stop position must be a constant number")
                    .hint("positions are fixed when the graph is built; drive `t` instead")
            })?;
            if !p.is_finite() {
                return Err(BuildError::at(
                    at,
                    format!("ramp stop position {p} is not finite"),
                ));
            }
            stops.push((p, stop + Stop::COLOR));
        }
        stops.sort_by(|a, b| a.0.total_cmp(&b.0));
        Ok(Lookup {
            pos: stops.iter().map(|s| s.0).collect(),
            color: stops.iter().map(|s| s.1).collect(),
            interp: interp_mode,
        })
    }

    /// Number of stops.
    pub(crate) fn len(&self) -> usize {
        self.pos.len()
    }

    /// The colour input of sorted stop `k`, clamped to the last stop.
    pub(crate) fn color_input(&self, k: usize) -> usize {
        self.color[k.min(self.color.len() - 1)]
    }

    /// `R(t)`. `fetch` evaluates a colour input (by flattened index) and is called only for
    /// the stops the result depends on, at most once each.
    pub(crate) fn eval(&self, t: f32, fetch: &mut impl FnMut(usize) -> Vec4) -> Vec4 {
        let n = self.pos.len();
        if n == 0 {
            return Vec4::ZERO;
        }
        if n == 1 {
            return fetch(self.color[0]);
        }
        let t = unit(t);
        let pos = &self.pos;
        match self.interp {
            Interp::Step | Interp::Blend(_) => {
                if t <= pos[0] {
                    return fetch(self.color[0]);
                }
                if t >= pos[n - 1] {
                    return fetch(self.color[n - 1]);
                }
                // First stop strictly after t; p_0 < t < p_last puts it in 1..n-1, so the
                // span [k, r] has positive length even with coincident stops.
                let r = pos.partition_point(|&p| p <= t);
                let k = r - 1;
                let d = (t - pos[k]) / (pos[r] - pos[k]);
                match self.interp {
                    // Every weight is 0 at d = 0: the right stop is not needed there.
                    Interp::Blend(w) if d > 0.0 => {
                        let a = fetch(self.color[k]);
                        let b = fetch(self.color[r]);
                        a + (b - a) * w.at(d, a, b)
                    }
                    _ => fetch(self.color[k]),
                }
            }
            Interp::Curve(spline) => {
                let r = pos.partition_point(|&p| p <= t);
                let left = if r == 0 { 0.0 } else { pos[r - 1] };
                let right = if r == n { 1.0 } else { pos[r] };
                let l = r.saturating_sub(1);
                let rr = r.min(n - 1);
                let prev = if r >= 2 { r - 2 } else { l };
                let next = if r + 1 < n { r + 1 } else { rr };
                let s = if right != left {
                    ((t - left) / (right - left)).clamp(0.0, 1.0)
                } else if r == n {
                    0.0
                } else {
                    1.0
                };
                let idx = [prev, l, rr, next].map(|k| self.color[k]);
                let c = weighted_sum(&idx, &spline.weights(s), fetch);
                c.clamp(Vec4::ZERO, Vec4::ONE)
            }
        }
    }
}

/// `Σ w_j · value(idx_j)`, fetching each distinct input once and skipping zero total weights.
pub(crate) fn weighted_sum(
    idx: &[usize; 4],
    w: &[f32; 4],
    fetch: &mut impl FnMut(usize) -> Vec4,
) -> Vec4 {
    let mut acc = Vec4::ZERO;
    for j in 0..4 {
        if idx[..j].contains(&idx[j]) {
            continue;
        }
        let total: f32 = (j..4).filter(|&m| idx[m] == idx[j]).map(|m| w[m]).sum();
        if total != 0.0 {
            acc += fetch(idx[j]) * total;
        }
    }
    acc
}
