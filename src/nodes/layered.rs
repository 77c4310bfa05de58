//! `layeredTexture` — Maya's layered texture: a stack of colour/alpha layers with per-layer
//! blend modes (NODES.md §4), the compositor of transparent cross-hatching. Reference: [`DOC`].

use super::ports::ports;
use super::{
    BuildArgs, BuildError, Default, NodeDef, Output, Port, PortType, Variadic, VariadicSyntax,
};
use crate::eval::{Frame, Kernel};
use crate::math::lum_maya;
use crate::types::Type;
use glam::Vec3;

const DOC: &str = "\
Maya `layeredTexture`: composites a stack of straight (un-premultiplied) colour/alpha layers.
Layer 0 is the TOP; evaluation goes bottom to top starting from the background
`((0,0,0), 0)`, each visible layer blending its foreground `(f, fa)` over the result so far
`(b, ba)`. Cross-hatching stacks one transparent stroke image through rotated place2d copies
with `multiply` over paper (`none`): `C = P · Π_k (1 - a_k (1 - s_k))`.

    layeredTexture(
        layer(ink.outColor, ink.outAlpha, mode: multiply, visible: lum < 0.5),
        layer(paper, mode: none),
    )

**Ports.** `alphaIsLuminance` (constant, default false): after the stack, `outAlpha =
sat(lumMaya(outColor))`. Then any number of `layer(color, alpha, mode, visible)`: `color`
(colour, default black; computed only when the layer shows and its blend needs it), `alpha`
(float, default 1, not clamped; computed only when the layer shows), `mode` (constant, default
`over`), `visible` (bool, default true; may be driven at run time, e.g. `lum < 0.3`: a hidden
layer is skipped entirely, as if it did not exist, and neither its colour nor its alpha is
computed). Outputs `outColor`, `outAlpha`, `outTransparency = (1 - outAlpha)·(1,1,1)`.

| mode | colour | alpha |
|---|---|---|
| `none` | f | fa |
| `over` | b + (f - b)·fa | ba + fa - ba·fa |
| `in` | b·fa | ba·fa |
| `out` | b·(1 - fa) | ba·(1 - fa) |
| `add` | b + f·fa | ba |
| `subtract` | b - f·fa | ba |
| `multiply` | b·(f·fa + 1 - fa) | ba |
| `difference` | abs(f - b)·fa + b·(1 - fa) | ba |
| `lighten` | max(f, b)·fa + b·(1 - fa) | ba |
| `darken` | min(f, b)·fa + b·(1 - fa) | ba |
| `saturate` | b·(1 + f·fa) | ba |
| `desaturate` | b·(1 - f·fa) | ba |
| `illuminate` | b·(2·f·fa + 1 - fa) | ba |

No clamping (add/saturate may exceed 1, subtract may go negative); an empty or all-hidden
stack gives `((0,0,0), 0)`.

Work skipped: hidden layers compute nothing; a visible `none` layer replaces everything
below it, so the layers under the top-most visible `none` are not computed; `in` and `out`
never need the colour; every mode but `none` leaves the background unchanged when `fa = 0`,
so the colour is not computed then (shadetree choice: an infinite colour at alpha 0 is
therefore ignored rather than turned into NaN).";

/// The blend modes, in Maya's enum order (0 None … 12 Illuminate).
const MODES: &[&str] = &[
    "none",
    "over",
    "in",
    "out",
    "add",
    "subtract",
    "multiply",
    "difference",
    "lighten",
    "darken",
    "saturate",
    "desaturate",
    "illuminate",
];

ports! {
    /// The fields of one `layer(color, alpha, mode, visible)`.
    struct Layer {
        COLOR = Port::new(
            "color",
            PortType::Fixed(Type::Color),
            Default::Color(0.0, 0.0, 0.0),
            "the layer's colour (straight, not premultiplied); computed only when it shows",
        )
        .lazy(),
        ALPHA = Port::new(
            "alpha",
            PortType::Fixed(Type::Float),
            Default::Float(1.0),
            "the layer's alpha, not clamped; computed only when the layer is visible",
        )
        .lazy(),
        MODE = Port::new(
            "mode",
            PortType::Enum(MODES),
            Default::Enum("over"),
            "blend mode: none, over, in, out, add, subtract, multiply, difference, lighten, \
             darken, saturate, desaturate, illuminate",
        )
        .constant(),
        VISIBLE = Port::new(
            "visible",
            PortType::Fixed(Type::Bool),
            Default::Bool(true),
            "false skips the layer entirely (may be driven at run time, e.g. `lum < 0.4`)",
        ),
    }
}

ports! {
    /// The inputs of `layeredTexture`.
    struct LayeredTexture {
        ALPHA_IS_LUMINANCE = Port::new(
            "alphaIsLuminance",
            PortType::Fixed(Type::Bool),
            Default::Bool(false),
            "outAlpha = sat(lumMaya(outColor)) after the stack",
        )
        .constant(),
    }
}

pub static LAYERED_TEXTURE: NodeDef = NodeDef {
    name: "layeredTexture",
    aliases: &[],
    category: "texture",
    summary: "Maya layeredTexture: a stack of colour/alpha layers with blend modes, top first",
    doc: DOC,
    inputs: &LayeredTexture::PORTS,
    variadic: Some(Variadic {
        name: "layers",
        syntax: VariadicSyntax::Record("layer"),
        fields: &Layer::PORTS,
        min: 0,
    }),
    outputs: &[
        Output {
            name: "outColor",
            ty: PortType::Fixed(Type::Color),
            doc: "the composited colour",
        },
        Output {
            name: "outAlpha",
            ty: PortType::Fixed(Type::Float),
            doc: "the composited alpha",
        },
        Output {
            name: "outTransparency",
            ty: PortType::Fixed(Type::Color),
            doc: "(1 - outAlpha) as a grey colour",
        },
    ],
    services: &[],
    context: false,
    build,
};

/// A blend mode (NODES.md §4 table).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Mode {
    None,
    Over,
    In,
    Out,
    Add,
    Subtract,
    Multiply,
    Difference,
    Lighten,
    Darken,
    Saturate,
    Desaturate,
    Illuminate,
}

impl Mode {
    fn from_name(name: &str) -> Option<Mode> {
        use Mode::*;
        const ALL: [Mode; 13] = [
            None, Over, In, Out, Add, Subtract, Multiply, Difference, Lighten, Darken, Saturate,
            Desaturate, Illuminate,
        ];
        MODES.iter().position(|m| *m == name).map(|i| ALL[i])
    }

    /// Whether the colour of the foreground enters the result at alpha `fa`.
    fn needs_color(self, fa: f32) -> bool {
        match self {
            Mode::None => true,
            Mode::In | Mode::Out => false,
            _ => fa != 0.0,
        }
    }

    /// `(colour, alpha)` of foreground `(f, fa)` blended over background `(b, ba)`.
    fn blend(self, f: Vec3, fa: f32, b: Vec3, ba: f32) -> (Vec3, f32) {
        let keep = 1.0 - fa;
        match self {
            Mode::None => (f, fa),
            Mode::Over => (b + (f - b) * fa, ba + fa - ba * fa),
            Mode::In => (b * fa, ba * fa),
            Mode::Out => (b * keep, ba * keep),
            Mode::Add => (b + f * fa, ba),
            Mode::Subtract => (b - f * fa, ba),
            Mode::Multiply => (b * (f * fa + keep), ba),
            Mode::Difference => ((f - b).abs() * fa + b * keep, ba),
            Mode::Lighten => (f.max(b) * fa + b * keep, ba),
            Mode::Darken => (f.min(b) * fa + b * keep, ba),
            Mode::Saturate => (b * (f * fa + 1.0), ba),
            Mode::Desaturate => (b * (1.0 - f * fa), ba),
            Mode::Illuminate => (b * (f * (2.0 * fa) + keep), ba),
        }
    }
}

/// Flattened input indices of layer k's fields.
fn layer(k: usize) -> usize {
    LayeredTexture::COUNT + Layer::COUNT * k
}
fn color(k: usize) -> usize {
    layer(k) + Layer::COLOR
}
fn alpha(k: usize) -> usize {
    layer(k) + Layer::ALPHA
}
fn mode(k: usize) -> usize {
    layer(k) + Layer::MODE
}
fn visible(k: usize) -> usize {
    layer(k) + Layer::VISIBLE
}

fn build(args: &BuildArgs) -> Result<Box<dyn Kernel>, BuildError> {
    let alpha_is_luminance = match args.consts[LayeredTexture::ALPHA_IS_LUMINANCE] {
        None => false,
        Some(_) => args
            .bool(LayeredTexture::ALPHA_IS_LUMINANCE)
            .ok_or_else(|| {
                BuildError::at(
                    LayeredTexture::ALPHA_IS_LUMINANCE,
                    "expected a constant true or false",
                )
            })?,
    };
    let modes = (0..args.entries)
        .map(|k| {
            let i = mode(k);
            let name = args.name(i).unwrap_or("over");
            Mode::from_name(name).ok_or_else(|| {
                BuildError::at(i, format!("unknown blend mode `{name}`"))
                    .hint(format!("use one of: {}", MODES.join(", ")))
            })
        })
        .collect::<Result<Box<[Mode]>, _>>()?;
    Ok(Box::new(Layered {
        modes,
        alpha_is_luminance,
    }))
}

struct Layered {
    /// Blend mode of each layer, top (0) first.
    modes: Box<[Mode]>,
    alpha_is_luminance: bool,
}

impl Kernel for Layered {
    fn eval(&self, f: &mut Frame<'_>) {
        let n = self.modes.len();
        // The top-most visible `none` layer replaces everything under it: start there.
        let mut bottom = n;
        for k in 0..n {
            if self.modes[k] == Mode::None && f.bool(visible(k)) {
                bottom = k + 1;
                break;
            }
        }
        let (mut c, mut a) = (Vec3::ZERO, 0.0);
        for k in (0..bottom).rev() {
            if !f.bool(visible(k)) {
                continue;
            }
            let m = self.modes[k];
            let fa = f.float(alpha(k));
            if m.needs_color(fa) {
                let fc = f.color(color(k));
                (c, a) = m.blend(fc, fa, c, a);
            } else if matches!(m, Mode::In | Mode::Out) {
                (c, a) = m.blend(Vec3::ZERO, fa, c, a);
            }
        }
        if self.alpha_is_luminance {
            a = lum_maya(c).clamp(0.0, 1.0);
        }
        f.set_color(0, c);
        f.set_float(1, a);
        f.set_color(2, Vec3::splat(1.0 - a));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nodes::testing::{c, close, close3, e, eval, f};
    use crate::nodes::testing::{counted, Input};
    use crate::types::Value;
    use glam::Vec4;

    fn b(x: bool) -> Value {
        Value::Bool(x)
    }

    /// One layer: (colour, alpha, mode, visible).
    type Layer = (Value, f32, &'static str, bool);

    fn stack(alpha_is_luminance: bool, layers: &[Layer]) -> Vec<Vec4> {
        let mut inputs = vec![b(alpha_is_luminance)];
        for (col, a, m, v) in layers {
            inputs.extend([col.clone(), f(*a), e(m), b(*v)]);
        }
        eval("layeredTexture", &inputs)
    }

    #[test]
    fn every_mode_matches_the_vector_table() {
        let bg = c(0.2, 0.4, 0.6);
        let fg = c(1.0, 0.0, 0.5);
        let table: [(&str, [f32; 3], f32); 13] = [
            ("none", [1.0, 0.0, 0.5], 0.5),
            ("over", [0.6, 0.2, 0.55], 1.0),
            ("in", [0.1, 0.2, 0.3], 0.5),
            ("out", [0.1, 0.2, 0.3], 0.5),
            ("add", [0.7, 0.4, 0.85], 1.0),
            ("subtract", [-0.3, 0.4, 0.35], 1.0),
            ("multiply", [0.2, 0.2, 0.45], 1.0),
            ("difference", [0.5, 0.4, 0.35], 1.0),
            ("lighten", [0.6, 0.4, 0.6], 1.0),
            ("darken", [0.2, 0.2, 0.55], 1.0),
            ("saturate", [0.3, 0.4, 0.75], 1.0),
            ("desaturate", [0.1, 0.4, 0.45], 1.0),
            ("illuminate", [0.3, 0.2, 0.6], 1.0),
        ];
        for (m, col, alpha) in table {
            // The background layer (b, 1) is written with `none` so it sits at exactly (b, 1).
            let out = stack(
                false,
                &[(fg.clone(), 0.5, m, true), (bg.clone(), 1.0, "none", true)],
            );
            let got = out[0].truncate();
            assert!(
                (got - Vec3::from(col)).abs().max_element() <= 1e-5,
                "{m}: {got} != {col:?}"
            );
            close(out[1].x, alpha, 1e-6);
            close3(out[2], Vec3::splat(1.0 - alpha));
        }
    }

    #[test]
    fn layer_zero_is_on_top() {
        let white = c(1.0, 1.0, 1.0);
        let red = c(1.0, 0.0, 0.0);
        let out = stack(
            false,
            &[
                (white.clone(), 1.0, "over", true),
                (red.clone(), 1.0, "none", true),
            ],
        );
        close3(out[0], Vec3::ONE);
        close(out[1].x, 1.0, 0.0);
        let out = stack(
            false,
            &[(white, 1.0, "over", false), (red, 1.0, "none", true)],
        );
        close3(out[0], Vec3::new(1.0, 0.0, 0.0));
        close(out[1].x, 1.0, 0.0);
    }

    #[test]
    fn two_black_strokes_multiply_over_paper() {
        let black = c(0.0, 0.0, 0.0);
        let out = stack(
            false,
            &[
                (black.clone(), 0.5, "multiply", true),
                (black, 0.5, "multiply", true),
                (c(1.0, 1.0, 1.0), 1.0, "none", true),
            ],
        );
        close3(out[0], Vec3::splat(0.25));
        close(out[1].x, 1.0, 0.0);
    }

    #[test]
    fn crosshatch_product_formula() {
        // C = P · Π (1 - a_k (1 - s_k)), strokes s = 0.2, 0.5 at alphas 0.5, 0.25 over P = 0.8.
        let out = stack(
            false,
            &[
                (c(0.2, 0.2, 0.2), 0.5, "multiply", true),
                (c(0.5, 0.5, 0.5), 0.25, "multiply", true),
                (c(0.8, 0.8, 0.8), 1.0, "none", true),
            ],
        );
        close3(
            out[0],
            Vec3::splat(0.8 * (1.0 - 0.5 * 0.8) * (1.0 - 0.25 * 0.5)),
        );
    }

    #[test]
    fn empty_and_hidden_stacks_are_clear_black() {
        let out = stack(false, &[]);
        close3(out[0], Vec3::ZERO);
        close(out[1].x, 0.0, 0.0);
        close3(out[2], Vec3::ONE);
        let out = stack(false, &[(c(1.0, 1.0, 1.0), 1.0, "none", false)]);
        close3(out[0], Vec3::ZERO);
        close(out[1].x, 0.0, 0.0);
    }

    #[test]
    fn the_first_layer_blends_over_clear_black() {
        // Over a ((0,0,0), 0) background: colour f·fa, alpha fa.
        let out = stack(false, &[(c(1.0, 0.5, 0.0), 0.5, "over", true)]);
        close3(out[0], Vec3::new(0.5, 0.25, 0.0));
        close(out[1].x, 0.5, 1e-6);
    }

    #[test]
    fn no_clamping_and_alpha_is_luminance() {
        let out = stack(
            true,
            &[
                (c(1.0, 1.0, 1.0), 1.0, "add", true),
                (c(0.5, 0.5, 0.5), 1.0, "none", true),
            ],
        );
        close3(out[0], Vec3::splat(1.5));
        // sat(lumMaya(1.5, 1.5, 1.5)) = 1.
        close(out[1].x, 1.0, 1e-6);
        close3(out[2], Vec3::ZERO);
        let out = stack(true, &[(c(1.0, 0.5, 0.25), 0.3, "none", true)]);
        close(out[1].x, 0.6225, 1e-6);
        // Alpha outside [0, 1] is kept as given.
        let out = stack(false, &[(c(1.0, 1.0, 1.0), 2.0, "none", true)]);
        close(out[1].x, 2.0, 0.0);
    }

    #[test]
    fn unknown_mode_is_a_build_error() {
        let consts = [Some(b(false)), None, None, Some(e("screen")), None];
        let types = [Type::Bool, Type::Color, Type::Float, Type::Enum, Type::Bool];
        let err = (LAYERED_TEXTURE.build)(&BuildArgs {
            consts: &consts,
            entries: 1,
            types: &types,
            generic: Type::Float,
            env: crate::nodes::BuildEnv::unrestricted(),
        })
        .err()
        .expect("unknown mode");
        assert_eq!(err.input, Some(3));
    }

    /// Runs a stack whose colours and alphas are counting blocks; returns the colour and the
    /// run counts in order colour0, alpha0, colour1, alpha1, ...
    fn runs(layers: &[(f32, f32, &'static str, bool)]) -> (Vec4, Vec<usize>) {
        let mut inputs = vec![Input::Value(b(false))];
        for &(x, a, m, v) in layers {
            inputs.extend([
                Input::Counted(c(x, x, x)),
                Input::Counted(f(a)),
                Input::Value(e(m)),
                Input::Value(b(v)),
            ]);
        }
        let (out, runs) = counted(&LAYERED_TEXTURE, &inputs, layers.len(), Type::Color);
        (out[0], runs)
    }

    #[test]
    fn hidden_layers_are_not_computed() {
        let (out, r) = runs(&[
            (0.0, 0.5, "multiply", false),
            (0.0, 0.5, "multiply", true),
            (1.0, 1.0, "none", true),
        ]);
        close3(out, Vec3::splat(0.5));
        assert_eq!(r, vec![0, 0, 1, 1, 1, 1]);
    }

    #[test]
    fn layers_under_a_visible_none_are_not_computed() {
        let (out, r) = runs(&[
            (0.5, 1.0, "multiply", true),
            (0.8, 1.0, "none", true),
            (0.3, 1.0, "over", true),
            (0.1, 1.0, "none", true),
        ]);
        close3(out, Vec3::splat(0.4));
        assert_eq!(r, vec![1, 1, 1, 1, 0, 0, 0, 0]);
    }

    #[test]
    fn colour_is_skipped_where_it_cannot_show() {
        // alpha 0 multiply: identity, no colour; `in` never needs the colour.
        let (out, r) = runs(&[
            (0.0, 0.0, "multiply", true),
            (0.0, 0.5, "in", true),
            (0.6, 1.0, "none", true),
        ]);
        close3(out, Vec3::splat(0.3));
        assert_eq!(r, vec![0, 1, 0, 1, 1, 1]);
    }
}
