//! Utility nodes. Those with a project node of their own (samplerInfo, surfaceLuminance,
//! luminance, rgbToHsv, hsvToRgb, clamp) map to it; the rest are written out as the formula of
//! Maya's node reference in expressions.

use super::attrs::Ty;
use super::convert::Cx;
use super::expr::{bin, compose, constant, Expr};

pub fn sampler_info(cx: &mut Cx) {
    let name = cx.bind("", "samplerInfo()".into());
    for (attr, ty) in [
        ("facingRatio", Ty::Float),
        ("flippedNormal", Ty::Float),
        ("uvCoord", Ty::Vec2),
        ("pointWorld", Ty::Vec3),
        ("pointObj", Ty::Vec3),
        ("pointCamera", Ty::Vec3),
        ("normalCamera", Ty::Vec3),
        ("rayDirection", Ty::Vec3),
        ("pixelCenter", Ty::Vec2),
    ] {
        cx.output(attr, format!("{name}.{attr}"), ty);
    }
}

pub fn surface_luminance(cx: &mut Cx) {
    let name = cx.bind("", "luminance()".into());
    cx.output("outValue", name, Ty::Float);
}

/// blendColors: `color1 * blender + color2 * (1 - blender)`.
pub fn blend_colors(cx: &mut Cx) {
    let (c1, c2, b) = (cx.get("color1"), cx.get("color2"), cx.get("blender"));
    let name = cx.bind("", format!("lerp({}, {}, {})", c2.text, c1.text, b.text));
    cx.output("output", name, Ty::Color);
}

const CONDITIONS: [&str; 6] = ["==", "!=", ">", ">=", "<", "<="];

/// condition: colorIfTrue where `firstTerm OP secondTerm`, else colorIfFalse.
pub fn condition(cx: &mut Cx) {
    let (a, b) = (cx.get("firstTerm"), cx.get("secondTerm"));
    let op = CONDITIONS
        .get(cx.constant("operation") as usize)
        .unwrap_or(&"==");
    let (t, f) = (cx.get("colorIfTrue"), cx.get("colorIfFalse"));
    let name = cx.bind(
        "",
        format!("lerp({}, {}, {} {op} {})", f.text, t.text, a.p(), b.p()),
    );
    cx.output("outColor", name, Ty::Color);
}

/// reverse: `1 - input`.
pub fn reverse(cx: &mut Cx) {
    let i = cx.get("input");
    let name = cx.bind("", format!("vec3(1, 1, 1) - {}", i.p()));
    cx.output("output", name, Ty::Vec3);
}

pub fn clamp(cx: &mut Cx) {
    let (i, lo, hi) = (cx.get("input"), cx.get("min"), cx.get("max"));
    let name = cx.bind("", format!("clamp({}, {}, {})", i.text, lo.text, hi.text));
    cx.output("output", name, Ty::Color);
}

/// setRange: `min + (value - oldMin) / (oldMax - oldMin) * (max - min)`, the value held inside
/// the old range first (the reference: "values outside the old range are clamped").
pub fn set_range(cx: &mut Cx) {
    let (v, lo, hi) = (cx.get("value"), cx.get("min"), cx.get("max"));
    let (olo, ohi) = (cx.get("oldMin"), cx.get("oldMax"));
    let text = format!(
        "remap(clamp({}, min({}, {}), max({}, {})), {}, {}, {}, {})",
        v.text, olo.text, ohi.text, olo.text, ohi.text, olo.text, ohi.text, lo.text, hi.text
    );
    let name = cx.bind("", text);
    cx.output("outValue", name, Ty::Vec3);
}

/// multiplyDivide: no operation, multiply, divide (0 where input2 is 0), power.
pub fn multiply_divide(cx: &mut Cx) {
    let (a, b) = (cx.get("input1"), cx.get("input2"));
    let text = match cx.constant("operation") as i32 {
        0 => a.text,
        2 => bin(&a, "/", &b).text,
        3 => format!("pow({}, {})", a.text, b.text),
        _ => bin(&a, "*", &b).text,
    };
    let name = cx.bind("", text);
    cx.output("output", name, Ty::Vec3);
}

/// plusMinusAverage: no operation (the first input), sum, subtract (the first minus the
/// rest), average; over whichever of input1D, input2D, input3D the file uses.
pub fn plus_minus_average(cx: &mut Cx) {
    let op = cx.constant("operation") as i32;
    for (multi, out, ty, suffix) in [
        ("input1D", "output1D", Ty::Float, "1D"),
        ("input2D", "output2D", Ty::Vec2, "2D"),
        ("input3D", "output3D", Ty::Vec3, "3D"),
    ] {
        let idx = cx.scene().indices(cx.node, multi);
        if idx.is_empty() {
            continue;
        }
        let terms: Vec<Expr> = idx
            .iter()
            .map(|i| cx.get(&format!("{multi}[{i}]")).to(ty))
            .collect();
        let text = match op {
            0 => terms[0].text.clone(),
            2 if terms.len() > 1 => {
                let rest = sum(cx, &terms[1..], &format!("{suffix}_rest"), ty);
                format!("{} - {}", terms[0].p(), rest.p())
            }
            3 => format!("{} / {}", sum(cx, &terms, suffix, ty).p(), terms.len()),
            _ => sum(cx, &terms, suffix, ty).text,
        };
        let name = cx.bind(suffix, text);
        cx.output(out, name, ty);
    }
}

/// Terms summed in one expression at most.
const TERMS_PER_SUM: usize = 32;

/// `a + b + ...`; a long list is summed in bound groups first, so no expression nests deeper
/// than a few groups however many inputs the file has.
fn sum(cx: &mut Cx, terms: &[Expr], suffix: &str, ty: Ty) -> Expr {
    let mut terms = terms.to_vec();
    let mut level = 0;
    while terms.len() > TERMS_PER_SUM {
        level += 1;
        terms = terms
            .chunks(TERMS_PER_SUM)
            .enumerate()
            .map(|(k, group)| {
                let name = cx.bind(&format!("{suffix}_sum{level}_{k}"), joined(group));
                Expr::new(name, ty)
            })
            .collect();
    }
    let mut e = Expr::new(joined(&terms), ty);
    if terms.len() > 1 {
        e.prec = 2;
    }
    e
}

fn joined(terms: &[Expr]) -> String {
    terms.iter().map(Expr::p).collect::<Vec<_>>().join(" + ")
}

pub fn luminance(cx: &mut Cx) {
    let v = cx.get("value");
    let name = cx.bind("", format!("luma({})", v.text));
    cx.output("outValue", name, Ty::Float);
}

/// contrast, per channel about `bias`: below it `bias * (value / bias)^contrast`, above it
/// `1 - (1 - bias) * ((1 - value) / (1 - bias))^contrast` (the reference gives no formula;
/// this is the usual pivoted power curve, as appleseed's Maya shaders use).
pub fn contrast(cx: &mut Cx) {
    let (v, c, b) = (cx.get("value"), cx.get("contrast"), cx.get("bias"));
    let parts: Vec<Expr> = (0..3)
        .map(|i| {
            let (v, c, b) = (v.component(i), c.component(i), b.component(i));
            Expr::new(
                format!(
                    "lerp(1 - (1 - {b}) * pow((1 - {v}) / (1 - {b}), {c}), {b} * pow({v} / {b}, {c}), {v} < {b})",
                    v = v.p(),
                    b = b.p(),
                    c = c.p()
                ),
                Ty::Float,
            )
        })
        .collect();
    let name = cx.bind("", compose(Ty::Vec3, &parts).text);
    cx.output("outValue", name, Ty::Vec3);
}

pub fn rgb_to_hsv(cx: &mut Cx) {
    let c = cx.get("inRgb");
    let name = cx.bind("", format!("rgbToHsv({})", c.text));
    cx.output("outHsv", name, Ty::Vec3);
}

pub fn hsv_to_rgb(cx: &mut Cx) {
    let c = cx.get("inHsv");
    let name = cx.bind("", format!("hsvToRgb({})", c.text));
    cx.output("outRgb", name, Ty::Color);
}

/// colorCorrect: hue shift and saturation/value gains, then colour gain and offset, then a
/// gamma (a per-channel gamma other than a single value uses its first channel, with a
/// warning).
pub fn color_correct(cx: &mut Cx) {
    let node_name = cx.scene().nodes[cx.node].name.clone();
    let c = cx.get("inColor");
    let (h, s, v) = (cx.get("hueShift"), cx.get("satGain"), cx.get("valGain"));
    let mut e = Expr::new(
        format!(
            "hsvAdjust({}, hue: {}, saturation: {}, value: {})",
            c.text, h.text, s.text, v.text
        ),
        Ty::Color,
    );
    let gain = cx.get("colGain");
    if constant(&gain) != Some(1.0) {
        e = bin(&e, "*", &gain);
    }
    let offset = cx.get("colOffset");
    if constant(&offset) != Some(0.0) {
        e = bin(&e, "+", &offset);
    }
    let g = cx.get("colGamma");
    match constant(&g) {
        Some(1.0) => {}
        Some(x) => {
            e = Expr::new(
                format!("gamma({}, gamma: {})", e.text, super::expr::num(x)),
                Ty::Color,
            )
        }
        None => {
            cx.warn(format!("`{node_name}` (colorCorrect): a per-channel colGamma is reduced to its first channel"));
            e = Expr::new(
                format!("gamma({}, gamma: {})", e.text, g.component(0).text),
                Ty::Color,
            );
        }
    }
    let name = cx.bind("", e.text);
    cx.output("outColor", name, Ty::Color);
    let (a, ag, ao) = (
        cx.get("inAlpha"),
        cx.get("alphaGain"),
        cx.get("alphaOffset"),
    );
    let alpha = bin(&bin(&a, "*", &ag), "+", &ao);
    cx.output("outAlpha", alpha.text, Ty::Float);
}
