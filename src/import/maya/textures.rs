//! Texture and placement nodes: ramp, file, checker, layeredTexture, place2dTexture,
//! place3dTexture, projection, uvChooser. Each maps to the project's node of the same Maya
//! name where there is one, with only the arguments the file sets.

use super::attrs::Ty;
use super::convert::{Cx, Param};
use super::expr::{bin, constant, literal, num, quote, Expr};
use crate::nodes::choices;
use std::path::{Path, PathBuf};

/// Maya's ramp interpolations are the first of the registry's (the rest are Blender's).
const MAYA_INTERPOLATIONS: usize = 7;

/// `port: value` for each key the file sets or connects.
pub fn args(cx: &mut Cx, pairs: &[(&str, &str)]) -> Vec<String> {
    let mut out = Vec::new();
    for &(key, port) in pairs {
        if cx.given(key) {
            let v = cx.get(key);
            out.push(format!("{port}: {}", v.text));
        }
    }
    out
}

/// A bool argument from a switch attribute, when set to other than the default.
fn switch(cx: &mut Cx, key: &str, port: &str, default: bool, out: &mut Vec<String>) {
    if cx.scene().input(cx.node, key).is_some() {
        let v = cx.get(key);
        out.push(format!("{port}: {} > 0.5", v.p()));
        return;
    }
    let on = cx.constant(key) > 0.5;
    if on != default {
        out.push(format!("{port}: {on}"));
    }
}

fn call(f: &str, args: &[String]) -> String {
    format!("{f}({})", args.join(", "))
}

/// The colour balance of a texture built from expressions: invert, gain, offset.
pub fn balance(cx: &mut Cx, c: Expr) -> Expr {
    let mut c = c;
    if cx.constant("invert") > 0.5 {
        c = bin(&literal(Ty::Color, &[1.0; 3]), "-", &c);
    }
    let gain = cx.get("colorGain");
    if constant(&gain) != Some(1.0) {
        c = bin(&c, "*", &gain);
    }
    let offset = cx.get("colorOffset");
    if constant(&offset) != Some(0.0) {
        c = bin(&c, "+", &offset);
    }
    Expr::new(c.text, Ty::Color)
}

const BALANCE: &[(&str, &str)] = &[
    ("colorGain", "colorGain"),
    ("colorOffset", "colorOffset"),
    ("alphaGain", "alphaGain"),
    ("alphaOffset", "alphaOffset"),
];

fn balance_args(cx: &mut Cx, out: &mut Vec<String>, ail_default: bool) {
    out.extend(args(cx, BALANCE));
    switch(cx, "invert", "invert", false, out);
    if cx.given("alphaIsLuminance") {
        switch(cx, "alphaIsLuminance", "alphaIsLuminance", ail_default, out);
    }
}

fn texture_outputs(cx: &mut Cx, name: &str) {
    cx.output("outColor", format!("{name}.outColor"), Ty::Color);
    cx.output("outAlpha", format!("{name}.outAlpha"), Ty::Float);
    cx.output("outTransparency", format!("1 - {name}.outAlpha"), Ty::Color);
}

pub fn place2d(cx: &mut Cx) {
    let mut a = args(
        cx,
        &[
            ("uvCoord", "uv"),
            ("coverage", "coverage"),
            ("translateFrame", "translateFrame"),
            ("rotateFrame", "rotateFrame"),
        ],
    );
    switch(cx, "mirrorU", "mirrorU", false, &mut a);
    switch(cx, "mirrorV", "mirrorV", false, &mut a);
    switch(cx, "wrapU", "wrapU", true, &mut a);
    switch(cx, "wrapV", "wrapV", true, &mut a);
    switch(cx, "stagger", "stagger", false, &mut a);
    a.extend(args(
        cx,
        &[
            ("repeatUV", "repeatUV"),
            ("offset", "offset"),
            ("rotateUV", "rotateUV"),
            ("noiseUV", "noiseUV"),
        ],
    ));
    // One output: the binding is the value.
    let name = cx.bind("", call("place2d", &a));
    cx.output("outUV", name, Ty::Vec2);
}

pub fn uv_chooser(cx: &mut Cx) {
    let n = &cx.scene().nodes[cx.node];
    let msg = format!(
        "`{}` (uvChooser): uv set choice is not converted; the first uv set `uv()` is used",
        n.name
    );
    cx.warn(msg);
    cx.output("outUv", "uv()".into(), Ty::Vec2);
}

pub fn place3d(cx: &mut Cx) {
    let a = args(
        cx,
        &[
            ("translate", "translate"),
            ("rotate", "rotate"),
            ("scale", "scale"),
        ],
    );
    let name = cx.bind("", call("place3d", &a));
    cx.output("worldInverseMatrix", name, Ty::Vec3);
}

/// The most colour entries a ramp may have (Maya's ramps have a handful; the ramp's
/// compiled form grows faster than its entries).
pub const MAX_RAMP_ENTRIES: usize = 1024;

/// The indices of the entries of the ramp attribute `multi`, or `None` (and the import
/// stopped) when there are more than [`MAX_RAMP_ENTRIES`].
pub fn entries(cx: &mut Cx, multi: &str) -> Option<Vec<u32>> {
    let idx = cx.scene().indices(cx.node, multi);
    if idx.len() > MAX_RAMP_ENTRIES {
        let n = &cx.scene().nodes[cx.node];
        let message = format!(
            "`{}` ({}) has {} colour entries, over the limit of {MAX_RAMP_ENTRIES}",
            n.name,
            n.ty,
            idx.len()
        );
        cx.fail(
            message,
            "a ramp with this many entries is not a shading network",
        );
        return None;
    }
    Some(idx)
}

/// `{ position: colour, ... }` over the entries of a multi attribute.
fn stops(cx: &mut Cx, multi: &str, position: &str, color: &str) -> String {
    let mut lines = Vec::new();
    let Some(idx) = entries(cx, multi) else {
        return String::new();
    };
    for i in idx {
        let p = cx.constant(&format!("{multi}[{i}].{position}"));
        let c = cx.get(&format!("{multi}[{i}].{color}"));
        lines.push(format!("        {}: {},", num(p), c.text));
    }
    format!("{{\n{}\n    }}", lines.join("\n"))
}

pub fn ramp(cx: &mut Cx) {
    let node_name = cx.scene().nodes[cx.node].name.clone();
    for k in [
        "uWave", "vWave", "noise", "hueNoise", "satNoise", "valNoise",
    ] {
        if cx.constant(k) != 0.0 {
            cx.warn(format!(
                "`{node_name}` (ramp): `{k}` is left out (wave and noise are not converted)"
            ));
        }
    }
    cx.constant("noiseFreq");
    let ty = cx.constant("type") as usize;
    let interp = cx.constant("interpolation") as usize;
    let mut a = Vec::new();
    // A V (or U) ramp whose coordinate is driven by a scalar is the Barycentric idiom:
    // `ramp(t)` on that scalar.
    let scene = cx.scene();
    let scalar = match ty {
        0 => scene.input(cx.node, "vCoord"),
        1 => scene.input(cx.node, "uCoord"),
        _ => None,
    };
    let f = if let Some(c) = scalar {
        let t = cx.source(c, Ty::Float);
        cx.get("uvCoord");
        a.push(t.text);
        "ramp"
    } else {
        if cx.given("uvCoord") {
            let uv = cx.get("uvCoord");
            a.push(format!("uv: {}", uv.text));
        }
        if ty != 0 {
            a.push(format!(
                "type: {}",
                choices("uvRamp", "type").get(ty).unwrap_or(&"v")
            ));
        }
        a.extend(args(cx, &[("defaultColor", "defaultColor")]));
        "uvRamp"
    };
    if interp != 1 {
        a.push(format!(
            "interpolation: {}",
            choices("ramp", "interpolation")
                .iter()
                .take(MAYA_INTERPOLATIONS)
                .nth(interp)
                .unwrap_or(&"linear")
        ));
    }
    balance_args(cx, &mut a, true);
    let body = stops(cx, "colorEntryList", "position", "color");
    let name = cx.bind("", format!("{} {body}", call(f, &a)));
    texture_outputs(cx, &name);
}

/// A path named in the scene, resolved against it: the path as found, or why not.
fn resolve(scene_path: &Path, name: &str) -> Result<PathBuf, String> {
    let p = crate::io::resolve(scene_path, Path::new(name));
    crate::io::current().check(&p).map_err(|e| e.to_string())
}

/// `path` (canonical) as written in a `.shade` file in `dir`: relative to `dir` (`../` where
/// needed), or absolute when the two share no root.
fn relative(path: &Path, dir: &Path) -> String {
    let dir = std::fs::canonicalize(dir)
        .or_else(|_| std::path::absolute(dir))
        .unwrap_or_else(|_| dir.to_path_buf());
    let (p, d): (Vec<_>, Vec<_>) = (path.components().collect(), dir.components().collect());
    let common = p.iter().zip(&d).take_while(|(a, b)| a == b).count();
    if common == 0 {
        return path.to_string_lossy().replace('\\', "/");
    }
    let mut parts: Vec<String> = vec!["..".to_string(); d.len() - common];
    parts.extend(
        p[common..]
            .iter()
            .map(|c| c.as_os_str().to_string_lossy().into_owned()),
    );
    parts.join("/")
}

/// The `image(...)` arguments after the texture: uv, colour space, default colour, exposure,
/// colour balance.
fn image_args(cx: &mut Cx, space: Option<&str>) -> Vec<String> {
    let mut a = args(cx, &[("uvCoord", "uv")]);
    match space {
        Some("sRGB") => a.push("colorspace: srgb".into()),
        Some("Raw" | "linear" | "scene-linear Rec 709/sRGB" | "scene-linear Rec.709-sRGB") => {
            a.push("colorspace: linear".into())
        }
        _ => {}
    }
    a.extend(args(
        cx,
        &[("defaultColor", "defaultColor"), ("exposure", "exposure")],
    ));
    balance_args(cx, &mut a, false);
    a
}

pub fn file(cx: &mut Cx) {
    let path = cx.text("fileTextureName").unwrap_or_default();
    let space = cx.text("colorSpace");
    cx.constant("exposure");
    let found = if path.is_empty() {
        Err("no file name is set".to_string())
    } else {
        resolve(cx.net.scene_path, &path)
    };
    match found {
        Ok(found) => {
            let param = format!("{}_file", cx.name);
            let value = quote(&relative(&found, cx.net.out_dir));
            let absolute = Some(quote(&found.to_string_lossy()));
            cx.params.push(Param {
                ty: "texture",
                name: param.clone(),
                value,
                absolute,
                origin: None,
            });
            let mut a = vec![param.clone()];
            a.extend(image_args(cx, space.as_deref()));
            let name = cx.bind("", call("image", &a));
            texture_outputs(cx, &name);
            cx.output("fileTextureName", param, Ty::Float);
        }
        Err(why) => missing_file(cx, &path, space.as_deref(), &why),
    }
}

/// A texture path of the scene as the written `.shade` file would name it: a relative path
/// from the written file's folder; an absolute or Windows path (`C:/`, `\\server`) as it is.
fn as_written(cx: &Cx, path: &str) -> String {
    let b = path.as_bytes();
    let windows = (b.len() > 1 && b[1] == b':') || path.starts_with("\\\\");
    if windows || Path::new(path).is_absolute() {
        return path.to_string();
    }
    let p = crate::io::resolve(cx.net.scene_path, Path::new(path));
    let p = std::path::absolute(&p).unwrap_or(p);
    relative(&p, cx.net.out_dir)
}

/// A file texture that is not there: a colour parameter stands in (the file's default
/// colour, through its colour balance), a string parameter keeps the path, and a comment
/// above the binding gives the `image` call, placement included, that reads the texture once
/// it is there.
fn missing_file(cx: &mut Cx, path: &str, space: Option<&str>, why: &str) {
    let node_name = cx.scene().nodes[cx.node].name.clone();
    let param = format!("{}_color", cx.name);
    cx.warn(format!(
        "`{node_name}` (file): texture `{path}` cannot be read ({why}); the parameter `{param}` stands in with its default colour, and `{}_path` keeps the path",
        cx.name
    ));
    cx.params.push(Param {
        ty: "string",
        name: format!("{}_path", cx.name),
        value: quote(path),
        absolute: None,
        origin: None,
    });
    let dc = cx.get("defaultColor");
    let dc = if dc.text.starts_with("rgb(") {
        dc
    } else {
        literal(Ty::Color, &[0.5; 3])
    };
    cx.params.push(Param {
        ty: "color",
        name: param.clone(),
        value: dc.text,
        absolute: None,
        origin: None,
    });
    let mut call_args = vec![quote(&as_written(cx, path))];
    for a in image_args(cx, space) {
        // The placement is written out in full: its binding is not kept for a comment.
        call_args.push(match a.strip_prefix("uv: ") {
            Some(uv) => format!("uv: {}", cx.expansion(uv)),
            None => a,
        });
    }
    let note = if path.is_empty() {
        Vec::new()
    } else {
        vec![
            format!("`{node_name}` stands in for the file texture it reads, which is not there; with it:"),
            format!("  {}", call("image", &call_args)),
        ]
    };
    let c = balance(cx, Expr::new(param, Ty::Color));
    let text = cx.bind_noted(c.text, note);
    cx.output("outColor", text, Ty::Color);
    cx.output("outAlpha", "1".into(), Ty::Float);
    cx.output("outTransparency", "0".into(), Ty::Color);
}

/// Maya checker: color1 and color2 in a 2 x 2 board over the uv square (color1 where
/// floor(2u) + floor(2v) is even, a shadetree choice: Maya's cell parity is not published),
/// `contrast` pulling both colours towards their mean.
pub fn checker(cx: &mut Cx) {
    let uv = cx.get("uvCoord");
    let uv = if cx.given("uvCoord") {
        uv.text
    } else {
        "uv()".into()
    };
    let split = cx.bind("uv", format!("splitVec2({uv})"));
    let (mut c1, mut c2) = (cx.get("color1"), cx.get("color2"));
    let contrast = cx.get("contrast");
    if constant(&contrast) != Some(1.0) {
        let mid = cx.bind("mid", format!("({} + {}) * 0.5", c1.p(), c2.p()));
        c1 = Expr::new(
            format!("lerp({mid}, {}, {})", c1.text, contrast.text),
            Ty::Color,
        );
        c2 = Expr::new(
            format!("lerp({mid}, {}, {})", c2.text, contrast.text),
            Ty::Color,
        );
    }
    let board = format!(
        "lerp({}, {}, 1 - mod(floor({split}.x * 2) + floor({split}.y * 2), 2))",
        c2.text, c1.text
    );
    let name = cx.bind("", board);
    let c = balance(cx, Expr::new(name, Ty::Color));
    let c = if c.text.contains(' ') {
        cx.bind("balanced", c.text)
    } else {
        c.text
    };
    cx.get("alphaGain");
    cx.get("alphaOffset");
    cx.output("outColor", c.clone(), Ty::Color);
    cx.output("outAlpha", "1".into(), Ty::Float);
    cx.output("outTransparency", "0".into(), Ty::Color);
}

pub fn layered_texture(cx: &mut Cx) {
    let mut layers = Vec::new();
    for i in cx.scene().indices(cx.node, "inputs") {
        let k = |a: &str| format!("inputs[{i}].{a}");
        let mut a = vec![cx.get(&k("color")).text];
        if cx.given(&k("alpha")) {
            let alpha = cx.get(&k("alpha"));
            a.push(format!("alpha: {}", alpha.text));
        }
        let mode = cx.constant(&k("blendMode")) as usize;
        match choices("layeredTexture", "mode")
            .get(mode)
            .copied()
            .unwrap_or("over")
        {
            "over" => {}
            // `out` is a keyword of the language: the enum value is written as a string.
            "out" => a.push("mode: \"out\"".into()),
            m => a.push(format!("mode: {m}")),
        }
        switch(cx, &k("isVisible"), "visible", true, &mut a);
        layers.push(format!("        {},", call("layer", &a)));
    }
    let mut a = layers;
    let mut top = Vec::new();
    switch(cx, "alphaIsLuminance", "alphaIsLuminance", false, &mut top);
    a.extend(top.into_iter().map(|t| format!("        {t},")));
    let text = if a.is_empty() {
        "layeredTexture()".to_string()
    } else {
        format!("layeredTexture(\n{}\n    )", a.join("\n"))
    };
    let name = cx.bind("", text);
    texture_outputs(cx, &name);
}

pub fn projection(cx: &mut Cx) {
    let node_name = cx.scene().nodes[cx.node].name.clone();
    let scene = cx.scene();
    let file = scene
        .input(cx.node, "image")
        .and_then(|c| cx.output_of(c, "fileTextureName"));
    let Some(file) = file else {
        let image = cx.get("image");
        let from_file = scene
            .input(cx.node, "image")
            .is_some_and(|c| scene.nodes[c.src].ty == "file");
        cx.warn(if from_file {
            format!("`{node_name}` (projection): its file texture is not there; the stand-in colour is used as it is")
        } else {
            format!("`{node_name}` (projection): only a file texture can be projected; its image is used as it is")
        });
        cx.output("outColor", image.text, Ty::Color);
        cx.output("outAlpha", "1".into(), Ty::Float);
        return;
    };
    cx.get("image");
    let mut a = vec![file.text];
    if let Some(c) = scene.input(cx.node, "placementMatrix") {
        let p = cx.source(c, Ty::Vec3);
        a.push(format!("point: {}", p.text));
    }
    let t = cx.constant("projType") as usize;
    a.push(format!(
        "type: {}",
        choices("projection", "type").get(t).unwrap_or(&"planar")
    ));
    a.extend(args(
        cx,
        &[
            ("uAngle", "uAngle"),
            ("vAngle", "vAngle"),
            ("defaultColor", "defaultColor"),
        ],
    ));
    balance_args(cx, &mut a, false);
    let name = cx.bind("", call("projection", &a));
    texture_outputs(cx, &name);
}
