//! `rgbToHsv`, `hsvToRgb` (Maya's utility nodes of those names) and `hsvAdjust` (a hue /
//! saturation / value colour remap, like Maya's file colour remap and Blender's
//! Hue/Saturation node). References: [`RGB_TO_HSV_DOC`], [`HSV_TO_RGB_DOC`],
//! [`HSV_ADJUST_DOC`]; the shared conversion is [`rgb_to_hsv`] / [`hsv_to_rgb`].

use super::ports::ports;
use super::{BuildArgs, BuildError, Default, NodeDef, Output, Port, PortType};
use crate::eval::{Frame, Kernel};
use crate::math::{hsv_to_rgb, rgb_to_hsv};
use crate::types::Type;
use glam::Vec3;

/// The hexcone paragraph every HSV node's reference ends with (a macro so `concat!` can use it).
macro_rules! hexcone {
    () => {
        "\n\n**HSV** is the hexcone model with the hue in DEGREES, as Maya's nodes use it \
(shadetree choice over [0, 1)): `v = max(r, g, b)`, `d = v - min(r, g, b)`, `s = d / v` (0 \
when v <= 0), hue 0 for greys (d = 0), else `60 · ((g - b)/d mod 6)` when r is the maximum, \
`60 · ((b - r)/d + 2)` for g, `60 · ((r - g)/d + 4)` for b (ties go to r, then g), in \
[0, 360). Back: `c = v s`, `h' = fmodp(h, 360) / 60`, `x = c (1 - |h' mod 2 - 1|)`, \
`m = v - c`, and the sector of h' picks `(c,x,0) (x,c,0) (0,c,x) (0,x,c) (x,0,c) (c,0,x)`, \
plus m. Not clamped: colours with a negative channel (and positive maximum) give s > 1 and \
round-trip exactly."
    };
}

const RGB_TO_HSV_DOC: &str = concat!(
    "Maya `rgbToHsv`: converts a colour to (hue in degrees, saturation, value).

    let hsv = rgbToHsv(base)      // hsv.x: hue in degrees

**Ports.** `inRgb` colour (required). Output `outHsv` vec3 (hue, saturation, value).

Vectors: red (1,0,0) -> (0, 1, 1); green -> (120, 1, 1); blue -> (240, 1, 1);
(0.2, 0.4, 0.6) -> (210, 0.666667, 0.6); any grey (x, x, x) -> (0, 0, x).",
    hexcone!()
);

const HSV_TO_RGB_DOC: &str = concat!(
    "Maya `hsvToRgb`: converts (hue in degrees, saturation, value) to a colour. Hues outside
[0, 360) wrap.

    hsvToRgb(vec3(30, 0.5, 0.8))

**Ports.** `inHsv` vec3 (required). Output `outRgb` colour.",
    hexcone!()
);

const HSV_ADJUST_DOC: &str = concat!(
    "Hue / saturation / value adjustment of a colour: `(h, s, v) = rgbToHsv(color)`, then
`h + hue`, `sat(s · saturation)`, `v · value`, and back with `hsvToRgb`. The defaults leave
the colour unchanged (up to rounding).

    hsvAdjust(paper, hue: 10, saturation: 0.6, value: 1.1)

**Ports.** `color` colour (required), `hue` degrees added (0), `saturation` multiplier (1),
`value` multiplier (1). Output `outColor`. The adjusted saturation is clamped to [0, 1]
(shadetree choice, as Blender's Hue/Saturation node: a saturation above 1 would push channels
negative); value is not clamped.",
    hexcone!()
);

const C: PortType = PortType::Fixed(Type::Color);
const V3: PortType = PortType::Fixed(Type::Vec3);
const F: PortType = PortType::Fixed(Type::Float);

pub static RGB_TO_HSV: NodeDef = NodeDef {
    name: "rgbToHsv",
    aliases: &[],
    category: "color",
    summary: "Maya rgbToHsv: colour to (hue in degrees, saturation, value)",
    doc: RGB_TO_HSV_DOC,
    inputs: &[Port::new(
        "inRgb",
        C,
        Default::Required,
        "the colour to convert",
    )],
    variadic: None,
    outputs: &[Output {
        name: "outHsv",
        ty: V3,
        doc: "(hue in degrees [0, 360), saturation, value)",
    }],
    services: &[],
    context: false,
    build: build_to_hsv,
};

pub static HSV_TO_RGB: NodeDef = NodeDef {
    name: "hsvToRgb",
    aliases: &[],
    category: "color",
    summary: "Maya hsvToRgb: (hue in degrees, saturation, value) to a colour",
    doc: HSV_TO_RGB_DOC,
    inputs: &[Port::new(
        "inHsv",
        V3,
        Default::Required,
        "(hue in degrees, saturation, value); hue wraps",
    )],
    variadic: None,
    outputs: &[Output {
        name: "outRgb",
        ty: C,
        doc: "the colour",
    }],
    services: &[],
    context: false,
    build: build_to_rgb,
};

ports! {
    /// The inputs of `hsvAdjust`.
    struct HsvAdjust {
        COLOR = Port::new("color", C, Default::Required, "the colour to adjust"),
        HUE = Port::new(
            "hue",
            F,
            Default::Float(0.0),
            "degrees added to the hue (wraps)",
        ),
        SATURATION = Port::new(
            "saturation",
            F,
            Default::Float(1.0),
            "multiplies the saturation (result clamped to [0, 1])",
        ),
        VALUE = Port::new("value", F, Default::Float(1.0), "multiplies the value"),
    }
}

pub static HSV_ADJUST: NodeDef = NodeDef {
    name: "hsvAdjust",
    aliases: &[],
    category: "color",
    summary: "shift hue (degrees), scale saturation and value of a colour",
    doc: HSV_ADJUST_DOC,
    inputs: &HsvAdjust::PORTS,
    variadic: None,
    outputs: &[Output {
        name: "outColor",
        ty: C,
        doc: "the adjusted colour",
    }],
    services: &[],
    context: false,
    build: build_adjust,
};

fn build_to_hsv(_: &BuildArgs) -> Result<Box<dyn Kernel>, BuildError> {
    Ok(Box::new(ToHsv))
}

fn build_to_rgb(_: &BuildArgs) -> Result<Box<dyn Kernel>, BuildError> {
    Ok(Box::new(ToRgb))
}

fn build_adjust(_: &BuildArgs) -> Result<Box<dyn Kernel>, BuildError> {
    Ok(Box::new(Adjust))
}

struct ToHsv;

impl Kernel for ToHsv {
    fn eval(&self, f: &mut Frame<'_>) {
        let c = f.color(0);
        f.set_color(0, rgb_to_hsv(c));
    }
}

struct ToRgb;

impl Kernel for ToRgb {
    fn eval(&self, f: &mut Frame<'_>) {
        let hsv = f.color(0);
        f.set_color(0, hsv_to_rgb(hsv));
    }
}

struct Adjust;

impl Kernel for Adjust {
    fn eval(&self, f: &mut Frame<'_>) {
        let c = f.color(HsvAdjust::COLOR);
        let (hue, sat, val) = (
            f.float(HsvAdjust::HUE),
            f.float(HsvAdjust::SATURATION),
            f.float(HsvAdjust::VALUE),
        );
        let hsv = rgb_to_hsv(c);
        let s = (hsv.y * sat).clamp(0.0, 1.0);
        f.set_color(0, hsv_to_rgb(Vec3::new(hsv.x + hue, s, hsv.z * val)));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nodes::testing::{c, close3, eval, f};
    use crate::types::Value;

    #[track_caller]
    fn near(a: Vec3, b: Vec3, tol: f32) {
        assert!((a - b).abs().max_element() <= tol, "{a} != {b}");
    }

    #[test]
    fn primaries_secondaries_and_greys() {
        let table = [
            ((1.0, 0.0, 0.0), (0.0, 1.0, 1.0)),
            ((0.0, 1.0, 0.0), (120.0, 1.0, 1.0)),
            ((0.0, 0.0, 1.0), (240.0, 1.0, 1.0)),
            ((1.0, 1.0, 0.0), (60.0, 1.0, 1.0)),
            ((0.0, 1.0, 1.0), (180.0, 1.0, 1.0)),
            ((1.0, 0.0, 1.0), (300.0, 1.0, 1.0)),
            ((0.2, 0.4, 0.6), (210.0, 2.0 / 3.0, 0.6)),
            ((0.5, 0.5, 0.5), (0.0, 0.0, 0.5)),
            ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0)),
            ((1.0, 1.0, 1.0), (0.0, 0.0, 1.0)),
        ];
        for (rgb, hsv) in table {
            let out = eval("rgbToHsv", &[c(rgb.0, rgb.1, rgb.2)])[0];
            close3(out, Vec3::new(hsv.0, hsv.1, hsv.2));
            let back = eval("hsvToRgb", &[Value::Vec3(Vec3::new(hsv.0, hsv.1, hsv.2))])[0];
            close3(back, Vec3::new(rgb.0, rgb.1, rgb.2));
        }
    }

    #[test]
    fn hue_wraps_in_hsv_to_rgb() {
        let red = Vec3::new(1.0, 0.0, 0.0);
        near(hsv_to_rgb(Vec3::new(360.0, 1.0, 1.0)), red, 1e-6);
        near(hsv_to_rgb(Vec3::new(-360.0, 1.0, 1.0)), red, 1e-6);
        near(
            hsv_to_rgb(Vec3::new(-60.0, 1.0, 1.0)),
            Vec3::new(1.0, 0.0, 1.0),
            1e-5,
        );
        near(
            hsv_to_rgb(Vec3::new(30.0, 0.5, 0.8)),
            Vec3::new(0.8, 0.6, 0.4),
            1e-6,
        );
    }

    #[test]
    fn round_trips() {
        for i in 0..343 {
            let rgb = Vec3::new((i % 7) as f32, ((i / 7) % 7) as f32, (i / 49) as f32) / 6.0;
            near(hsv_to_rgb(rgb_to_hsv(rgb)), rgb, 1e-5);
        }
        // Out-of-gamut colours round-trip too (s > 1 for a negative channel).
        let odd = Vec3::new(1.2, -0.1, 0.3);
        assert!(rgb_to_hsv(odd).y > 1.0);
        near(hsv_to_rgb(rgb_to_hsv(odd)), odd, 1e-5);
    }

    #[test]
    fn non_finite_inputs_give_defined_values() {
        let h = rgb_to_hsv(Vec3::new(f32::NAN, 0.0, 0.0));
        assert_eq!(h.x, 0.0);
        let c = hsv_to_rgb(Vec3::new(f32::INFINITY, 1.0, 1.0));
        near(c, Vec3::new(1.0, 0.0, 0.0), 0.0);
    }

    fn adjust(col: Value, hue: f32, sat: f32, val: f32) -> glam::Vec4 {
        eval("hsvAdjust", &[col, f(hue), f(sat), f(val)])[0]
    }

    #[test]
    fn adjust_vectors() {
        let red = c(1.0, 0.0, 0.0);
        close3(
            adjust(red.clone(), 120.0, 1.0, 1.0),
            Vec3::new(0.0, 1.0, 0.0),
        );
        close3(
            adjust(red.clone(), -90.0, 1.0, 1.0),
            Vec3::new(0.5, 0.0, 1.0),
        );
        close3(adjust(red.clone(), 0.0, 0.5, 1.0), Vec3::new(1.0, 0.5, 0.5));
        close3(adjust(red.clone(), 0.0, 0.0, 1.0), Vec3::ONE);
        // Saturation is clamped to 1, value is not clamped.
        close3(adjust(red, 0.0, 3.0, 1.5), Vec3::new(1.5, 0.0, 0.0));
        close3(
            adjust(c(0.2, 0.4, 0.6), 0.0, 1.0, 0.5),
            Vec3::new(0.1, 0.2, 0.3),
        );
        // Defaults are the identity; a grey has no hue to shift.
        close3(
            adjust(c(0.2, 0.4, 0.6), 0.0, 1.0, 1.0),
            Vec3::new(0.2, 0.4, 0.6),
        );
        close3(adjust(c(0.5, 0.5, 0.5), 77.0, 2.0, 1.0), Vec3::splat(0.5));
    }
}
