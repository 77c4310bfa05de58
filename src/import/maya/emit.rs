//! The `.shade` text of each material: a doc comment naming the scene and the material, the
//! parameters that stand in for what could not be converted, one `let` per Maya node, `Ci`,
//! and `test` blocks pinning `Ci` at a few contexts, computed by compiling and running the
//! shader just written with the project's own evaluator.

use super::convert::{sanitize, Library, Net};
use super::nodes::{self, is_material};
use super::scene::Scene;
use super::{Error, Request, Shader, Warning};
use crate::eval::GivenContext;
use crate::eval::GIVEN_KEYS;
use crate::io::escape_line;
use crate::types::{parse_literal, Type, Value};
use std::collections::HashSet;
use std::path::Path;

/// The contexts the tests pin `Ci` at.
const CONTEXTS: [&[(&str, &str)]; 3] = [
    &[
        ("uv", "vec2(0.25, 0.25)"),
        ("luminance", "0.5"),
        ("facing", "0.5"),
        ("specular", "0.25"),
    ],
    &[
        ("uv", "vec2(0.7, 0.6)"),
        ("luminance", "0.9"),
        ("facing", "0.9"),
        ("specular", "0.6"),
    ],
    &[
        ("uv", "vec2(0.1, 0.85)"),
        ("luminance", "0.1"),
        ("facing", "0.2"),
        ("specular", "0"),
    ],
];

/// The materials of the scene, in file order: every surface shader of a shading group, and
/// every material node the file creates (or feeds, for Maya's default `lambert1`).
pub fn materials(scene: &Scene) -> Vec<usize> {
    let mut found: Vec<usize> = scene
        .conns
        .iter()
        .filter(|c| scene.nodes[c.dst].ty == "shadingEngine" && c.dst_attr == "surfaceShader")
        .map(|c| c.src)
        .collect();
    for (i, n) in scene.nodes.iter().enumerate() {
        if is_material(&n.ty) && (!n.implicit || scene.inputs(i).next().is_some()) {
            found.push(i);
        }
    }
    found.sort_unstable();
    found.dedup();
    found
}

/// The most `let` bindings one import writes over all its shaders (each shader repeats the
/// network it reads, so many materials over one big network multiply): checked before a
/// shader is compiled for its tests.
pub const MAX_BINDINGS: usize = 100_000;

/// Converts the requested materials into `out`; returns the warnings.
pub fn shaders(scene: &Scene, req: &Request, out: &mut Vec<Shader>) -> Result<Vec<Warning>, Error> {
    let all = materials(scene);
    let mut chosen = all.clone();
    if !req.materials.is_empty() {
        chosen.clear();
        for m in req.materials {
            match all.iter().find(|&&i| scene.nodes[i].name == *m) {
                Some(&i) => chosen.push(i),
                None => {
                    let names: Vec<&str> =
                        all.iter().map(|&i| scene.nodes[i].name.as_str()).collect();
                    return Err(Error::new(0, 0, format!("the scene has no material `{m}`"))
                        .hint(format!("its materials are: {}", names.join(", "))));
                }
            }
        }
    }
    let mut warnings = scene.warnings.clone();
    let mut names = HashSet::new();
    let mut bindings = 0;
    for m in chosen {
        let library = Library {
            known: nodes::known,
            convert: nodes::convert,
        };
        let mut net = Net::new(scene, req.scene, req.out_dir, library);
        let outputs = net.convert(m)?;
        warnings.append(&mut net.warnings);
        let node = &scene.nodes[m];
        let Some(ci) = outputs.get("outColor") else {
            continue;
        };
        let mut name = sanitize(&node.name);
        while !names.insert(name.clone()) {
            name.push('_');
        }
        let scene_name = req
            .scene
            .file_name()
            .map_or_else(String::new, |f| f.to_string_lossy().into_owned());
        prune(&mut net, &ci.text);
        bindings += net.lets.len();
        if bindings > MAX_BINDINGS {
            return Err(Error::new(
                node.at.0,
                node.at.1,
                format!(
                    "the shaders up to `{}` need more than {MAX_BINDINGS} `let` bindings",
                    node.name
                ),
            )
            .hint("import fewer materials at a time with `--material NAME`"));
        }
        let body = shader_text(
            &net,
            &name,
            &ci.text,
            &scene_name,
            &node.name,
            &node.ty,
            false,
        );
        let evaluated = shader_text(
            &net,
            &name,
            &ci.text,
            &scene_name,
            &node.name,
            &node.ty,
            true,
        );
        let path = req.out_dir.join(format!("{name}.shade"));
        let tests = pinned(&evaluated, &path, &name).map_err(|e| {
            Error::new(
                node.at.0,
                node.at.1,
                format!("cannot convert `{}` ({}): {e}", node.name, node.ty),
            )
        })?;
        out.push(Shader {
            material: node.name.clone(),
            name,
            text: format!("{body}{tests}"),
        });
    }
    Ok(warnings)
}

/// The identifiers of an expression's text (names, members, keywords alike).
fn identifiers(text: &str) -> impl Iterator<Item = &str> {
    text.split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .filter(|w| !w.is_empty())
}

/// Drops the bindings nothing reads (a placement whose texture could not be read). A binding
/// only reads earlier ones, so one pass from the last binding back to the first finds every
/// live one: linear in the text, whatever the network's size.
fn prune(net: &mut Net, ci: &str) {
    let mut live: HashSet<&str> = identifiers(ci).collect();
    let mut keep = vec![false; net.lets.len()];
    for (k, l) in net.lets.iter().enumerate().rev() {
        if live.contains(l.name.as_str()) {
            keep[k] = true;
            live.extend(identifiers(&l.expr));
        }
    }
    let mut k = 0;
    net.lets.retain(|_| {
        k += 1;
        keep[k - 1]
    });
}

/// The shader; with `absolute`, textures named by their absolute paths.
fn shader_text(
    net: &Net,
    name: &str,
    ci: &str,
    scene: &str,
    material: &str,
    ty: &str,
    absolute: bool,
) -> String {
    // Names are data: escaped so that none can end the comment.
    let mut t = format!(
        "/// `{}` ({}) from the Maya scene `{}`, by `shadetree import maya`.\n",
        escape_line(material),
        escape_line(ty),
        escape_line(scene)
    );
    if net.params.is_empty() {
        t.push_str(&format!("shader {name}() {{\n"));
    } else {
        t.push_str(&format!("shader {name}(\n"));
        for p in &net.params {
            let value = match &p.absolute {
                Some(a) if absolute => a,
                _ => &p.value,
            };
            t.push_str(&format!("    {} {} = {},\n", p.ty, p.name, value));
        }
        t.push_str(") {\n");
    }
    for l in &net.lets {
        for line in &l.note {
            t.push_str(&format!("    // {}\n", escape_line(line)));
        }
        t.push_str(&format!("    let {} = {}\n", l.name, l.expr));
    }
    t.push_str(&format!("    out color Ci = {ci}\n}}\n"));
    t
}

/// `test` blocks with `Ci` of the shader in `text` at each context.
fn pinned(text: &str, path: &Path, name: &str) -> Result<String, String> {
    let env = crate::nodes::BuildEnv::unrestricted();
    let loaded = crate::graph::load_text(path, text, crate::graph::Sets::default(), env)
        .map_err(|e| e.to_string())?;
    let program = loaded.program().map_err(|e| e.to_string())?;
    let ci = program.output_index("Ci").ok_or("the shader has no `Ci`")?;
    let mut out = String::new();
    for ctx in CONTEXTS {
        let mut given = GivenContext::default();
        for &(k, v) in ctx {
            let ty = GIVEN_KEYS.iter().find(|g| g.0 == k).map(|g| g.1);
            let value = parse_literal(v, ty)?;
            given.set(k, &value)?;
        }
        let mut m = program.machine();
        m.run(&given);
        let list: Vec<String> = ctx.iter().map(|(k, v)| format!("{k} = {v}")).collect();
        let title: Vec<String> = ctx
            .iter()
            .map(|(k, v)| format!("{k} {}", v.trim_start_matches("vec2")))
            .collect();
        let r = m.output(ci);
        // Outside a texture frame a placement gives no number; a test cannot pin that.
        if [r.x, r.y, r.z].iter().any(|c| !c.is_finite()) {
            out.push_str(&format!(
                "\n// At {}, `Ci` is not a number (outside a texture frame): not pinned.\n",
                title.join(", ")
            ));
            continue;
        }
        let v = Value::from_register(Type::Color, r).ok_or("`Ci` is not a colour")?;
        out.push_str(&format!(
            "\ntest \"{name} at {}\" {{\n    given {}\n    expect {name}.Ci == {v}\n}}\n",
            title.join(", "),
            list.join(", ")
        ));
    }
    Ok(out)
}
