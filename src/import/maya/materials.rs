//! Materials, as the project's equivalents: a lambert-family material is its colour times
//! its diffuse coefficient times the light luminance (plus its ambient colour), plus its
//! incandescence; blinn, phong and phongE add the specular colour times the project's
//! specular term; `surfaceShader.outColor` is the colour as it is. standardSurface and
//! usdPreviewSurface are their base colour lit the same way, plus their emission. A plug-in
//! material (a renderer's own surface) is reduced to its colour input (plus its emission,
//! when it has one the importer knows), with a warning.

use super::attrs::Ty;
use super::convert::Cx;
use super::expr::{bin, constant, Expr};

fn lit(colour: &Expr, weight: Option<&Expr>, ambient: Option<&Expr>) -> Expr {
    let light = Expr::new("luminance()", Ty::Float);
    let diffuse = match weight {
        Some(w) if constant(w) != Some(1.0) => bin(w, "*", &light),
        _ => light,
    };
    let irradiance = match ambient {
        Some(a) => bin(&diffuse, "+", a),
        None => diffuse,
    };
    bin(colour, "*", &irradiance)
}

/// `+ term` when the attribute is set or connected.
fn plus(cx: &mut Cx, e: Expr, key: &str) -> Expr {
    if !cx.given(key) {
        cx.get(key);
        return e;
    }
    let t = cx.get(key);
    bin(&e, "+", &t)
}

fn transparency(cx: &mut Cx, key: &str) {
    if cx.given(key) {
        let name = cx.scene().nodes[cx.node].name.clone();
        cx.warn(format!(
            "`{name}` ({}): transparency is not converted (the shader is opaque)",
            cx.ty()
        ));
    }
    cx.get(key);
}

pub fn lambert(cx: &mut Cx) {
    let colour = cx.get("color");
    let diffuse = cx.get("diffuse");
    let ambient = if cx.given("ambientColor") {
        Some(cx.get("ambientColor"))
    } else {
        None
    };
    let mut e = lit(&colour, Some(&diffuse), ambient.as_ref());
    e = plus(cx, e, "incandescence");
    transparency(cx, "transparency");
    let spec = match cx.ty() {
        "blinn" => {
            let ecc = cx.get("eccentricity");
            cx.constant("specularRollOff");
            Some(format!(
                "specular(model: blinn, eccentricity: {})",
                ecc.text
            ))
        }
        "phong" => {
            let n = cx.get("cosinePower");
            Some(format!("specular(model: phong, exponent: {})", n.text))
        }
        // phongE's roughness/highlight-size lobe has no published formula: the Blinn term
        // with eccentricity = highlightSize stands in.
        "phongE" => {
            cx.constant("roughness");
            let hs = cx.get("highlightSize");
            Some(format!("specular(model: blinn, eccentricity: {})", hs.text))
        }
        _ => None,
    };
    if let Some(term) = spec {
        let sc = cx.get("specularColor");
        e = bin(&e, "+", &bin(&sc, "*", &Expr::new(term, Ty::Float)));
    }
    let name = cx.bind("", e.text);
    cx.output("outColor", name, Ty::Color);
}

pub fn surface_shader(cx: &mut Cx) {
    let c = cx.get("outColor");
    cx.output("outColor", c.text, Ty::Color);
}

pub fn standard_surface(cx: &mut Cx) {
    let (w, c) = (cx.get("base"), cx.get("baseColor"));
    let mut e = lit(&c, Some(&w), None);
    if cx.given("emission") || cx.given("emissionColor") {
        let (k, ec) = (cx.get("emission"), cx.get("emissionColor"));
        e = bin(&e, "+", &bin(&k, "*", &ec));
    }
    let name = cx.bind("", e.text);
    cx.output("outColor", name, Ty::Color);
}

pub fn usd_preview_surface(cx: &mut Cx) {
    let c = cx.get("diffuseColor");
    let e = plus(cx, lit(&c, None, None), "emissiveColor");
    let name = cx.bind("", e.text);
    cx.output("outColor", name, Ty::Color);
}

const LAYERS_PER_BINDING: usize = 16;

/// layeredShader: layer 0 on top; each layer shows through by its transparency,
/// `c_i + (below - c_i) * t_i`.
pub fn layered_shader(cx: &mut Cx) {
    let idx = cx.scene().indices(cx.node, "inputs");
    let mut acc: Option<Expr> = None;
    for (k, i) in idx.iter().rev().enumerate() {
        let c = cx.get(&format!("inputs[{i}].color"));
        let t = cx.get(&format!("inputs[{i}].transparency"));
        let below = match acc {
            // Every few layers the stack so far gets a binding, so the expression's nesting
            // stays shallow however many layers the file has.
            Some(b) if k % LAYERS_PER_BINDING == 0 => {
                Some(Expr::new(cx.bind(&format!("below{i}"), b.text), Ty::Color))
            }
            b => b,
        };
        acc = Some(match below {
            None => c,
            Some(below) => bin(&c, "+", &bin(&bin(&below, "-", &c), "*", &t)),
        });
    }
    let e = acc.unwrap_or_else(|| Expr::new("rgb(0, 0, 0)", Ty::Color));
    let name = cx.bind("", e.text);
    cx.output("outColor", name, Ty::Color);
}

/// rampShader: its colour ramp read at the `colorInput` (light angle, brightness and
/// normalized brightness read the light luminance, facing angle the facing ratio). Read by a
/// light quantity the ramp is the shaded colour (the toon use); read by the facing ratio it is
/// the surface colour, lit like a lambert. The curve's interpolation is the first entry's
/// (none, linear, smooth; spline is read as smooth).
pub fn ramp_shader(cx: &mut Cx) {
    let name = cx.scene().nodes[cx.node].name.clone();
    let input = cx.constant("colorInput") as i32;
    let driver = if input == 1 {
        "facingRatio()"
    } else {
        "clamp(luminance())"
    };
    let Some(idx) = super::textures::entries(cx, "color") else {
        return;
    };
    let interp = idx
        .first()
        .map_or(1.0, |i| cx.constant(&format!("color[{i}].color_Interp"))) as i32;
    let interp = match interp {
        0 => "none",
        2 => "smooth",
        3 => {
            cx.warn(format!(
                "`{name}` (rampShader): spline interpolation is read as smooth"
            ));
            "smooth"
        }
        _ => "linear",
    };
    let mut stops = Vec::new();
    for i in &idx {
        let p = cx.constant(&format!("color[{i}].color_Position"));
        let c = cx.get(&format!("color[{i}].color_Color"));
        cx.constant(&format!("color[{i}].color_Interp"));
        stops.push(format!("        {}: {},", super::expr::num(p), c.text));
    }
    let ramp = cx.bind(
        "ramp",
        format!(
            "ramp({driver}, interpolation: {interp}) {{\n{}\n    }}",
            stops.join("\n")
        ),
    );
    let colour = Expr::new(format!("{ramp}.outColor"), Ty::Color);
    let mut e = if input == 1 {
        let d = cx.get("diffuse");
        lit(&colour, Some(&d), None)
    } else {
        cx.get("diffuse");
        colour
    };
    e = plus(cx, e, "incandescence");
    let out = cx.bind("", e.text);
    cx.output("outColor", out, Ty::Color);
}

/// The attribute names renderers use for a surface's colour, most common first.
const COLOUR_NAMES: &[&str] = &[
    "color",
    "diffuse",
    "diffuseColor",
    "baseColor",
    "base_color",
    "Kd",
    "c",
    "bc",
    "dc",
];

/// The names renderers use for a surface's emitted colour.
const EMISSION_NAMES: &[&str] = &[
    "emissionColor",
    "emission_color",
    "emissiveColor",
    "emissive",
    "incandescence",
];

/// The first of `names` that `cx`'s plug-in node connects, or sets to a colour (other than
/// black when `skip_black`): the name and the colour.
fn plugin_input(
    cx: &mut Cx,
    names: &[&'static str],
    skip_black: bool,
) -> Option<(&'static str, Expr)> {
    let scene = cx.scene();
    let node = &scene.nodes[cx.node];
    for &k in names {
        let colour = match (scene.input(cx.node, k), node.attrs.get(k).map(|s| s.nums())) {
            (Some(c), _) => cx.source(c, Ty::Color),
            (None, Some(v)) if v.len() >= 3 && !(skip_black && v.iter().all(|&x| x == 0.0)) => {
                super::expr::literal(Ty::Color, &v)
            }
            _ => continue,
        };
        cx.mark(k);
        return Some((k, colour));
    }
    None
}

pub fn plugin(cx: &mut Cx) {
    let scene = cx.scene();
    let node = &scene.nodes[cx.node];
    if let Some((k, colour)) = plugin_input(cx, COLOUR_NAMES, false) {
        let mut e = lit(&colour, None, None);
        let mut what = format!("its colour input `{k}`, lit by the light luminance");
        if let Some((k, emitted)) = plugin_input(cx, EMISSION_NAMES, true) {
            e = bin(&e, "+", &emitted);
            what.push_str(&format!(", plus its emission `{k}`"));
        }
        cx.warn(format!(
            "`{}` ({}) is a plug-in material; reduced to {what}",
            node.name, node.ty
        ));
        let name = cx.bind("", e.text);
        cx.output("outColor", name, Ty::Color);
        return;
    }
    cx.warn(format!(
        "`{}` ({}) is a plug-in material with no colour input the importer knows; skipped",
        node.name, node.ty
    ));
}
