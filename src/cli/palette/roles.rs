//! `palette IMAGE --preset GRAPH -o OUT.toml` with no `--map`: every colour role the graph's
//! doc declares (`/// palette: ...`, see `synth::roles`) filled from the painting, printed with
//! colour chips and written as a preset.

use super::{check_colours, fail, input, preset_head, toml_key, write_text, PaletteArgs};
use crate::cli::GraphArgs;
use crate::graph::Loaded;
use crate::synth::palette::{checked_region, Region, Swatch};
use crate::synth::roles::{analyse, parse_roles, Analysis, Background, RoleGroup};
use crate::types::{parse_literal, Type, Value};
use glam::Vec3;
use image::RgbaImage;
use std::io::IsTerminal;
use std::path::Path;

/// `--background`'s value (`auto` when not given).
pub fn background(text: Option<&str>) -> Result<Background, String> {
    match text.map(str::trim) {
        None | Some("auto") => Ok(Background::Auto),
        Some("none") => Ok(Background::None),
        Some(t) => match parse_literal(t, Some(Type::Color)) {
            Ok(Value::Color(c)) if t.starts_with('#') => Ok(Background::Colour(
                c.to_array().map(crate::math::linear_to_srgb).into(),
            )),
            _ => Err(format!(
                "--background `{t}`: write auto, none or a colour #rrggbb"
            )),
        },
    }
}

/// The `palette:` roles of the loaded graph's shader, from its doc comment.
fn declared(loaded: &Loaded) -> Result<Option<Vec<RoleGroup>>, String> {
    let name = &loaded.graph.name;
    let doc = loaded
        .files
        .iter()
        .chain(loaded.lib.sources.iter().map(|f| &f.path))
        .filter_map(|f| loaded.lib.sources.find(f))
        .find_map(|id| loaded.lib.shaders(id).find(|s| s.name.name == *name))
        .map(|s| s.doc.clone())
        .unwrap_or_default();
    parse_roles(&doc).map_err(|e| e.to_string())
}

/// Loads the graph, reads its roles, analyses the painting, prints and writes the preset.
pub fn run(
    img: &RgbaImage,
    region: Option<Region>,
    background: Background,
    graph: &Path,
    out: &Path,
    a: &PaletteArgs,
) -> u8 {
    let loaded = match input::load(graph, &GraphArgs::default()) {
        Ok(l) => l,
        Err(e) => return e.exit(),
    };
    let groups = match declared(&loaded) {
        Ok(Some(g)) => g,
        Ok(None) => {
            return fail(format!(
                "`{}` (shader `{}`) declares no colour roles\n  hint: add a doc line such as \
                 `/// palette: diffuse dark mid lit, highlight spec` to the shader, or name the \
                 parameters with --colors N --map A,B,..",
                graph.display(),
                loaded.graph.name
            ))
        }
        Err(e) => return fail(format!("`{}`: {e}", graph.display())),
    };
    let names = groups
        .iter()
        .flat_map(|g| g.params.iter().map(String::as_str));
    if let Err(code) = check_colours(graph, &loaded.graph, names) {
        return code;
    }
    let region = match checked_region(img, region) {
        Ok(r) => r,
        Err(e) => return fail(format!("`{}`: {e}", a.image.display())),
    };
    let found = match analyse(img, region, &groups, background, a.seed) {
        Ok(f) => f,
        Err(e) => return fail(format!("`{}`: {e}", a.image.display())),
    };
    print_roles(&found, std::io::stdout().is_terminal());
    write_text(out, &preset_text(&found, graph, out, a))
}

fn hex(srgb: Vec3) -> String {
    Swatch { srgb, share: 0.0 }.hex()
}

/// A truecolor block of `srgb` when on a terminal, else nothing.
fn chip(srgb: Vec3, terminal: bool) -> String {
    if !terminal {
        return String::new();
    }
    let [r, g, b] = srgb
        .to_array()
        .map(|c| (c.clamp(0.0, 1.0) * 255.0).round() as u8);
    format!("\x1b[48;2;{r};{g};{b}m    \x1b[0m ")
}

/// One line per filled parameter (and the background), with a chip on a terminal.
fn print_roles(found: &Analysis, terminal: bool) {
    match &found.background {
        Some(b) => println!(
            "{}{:<14} {:<12} {}  {:5.1}% of the image, left out",
            chip(b.srgb(), terminal),
            "(background)",
            "",
            hex(b.srgb()),
            100.0 * b.share
        ),
        None => println!("(no background left out)"),
    }
    for f in &found.filled {
        println!(
            "{}{:<14} {:<12} {}  {:5.1}%{}",
            chip(f.srgb, terminal),
            f.param,
            f.role.name(),
            hex(f.srgb),
            100.0 * f.share,
            f.note.map(|n| format!("  ({n})")).unwrap_or_default()
        );
    }
    for u in &found.unrelated {
        println!(
            "{}{:<14} {:<12} {}  {:5.1}%  (an unrelated hue, not used)",
            chip(u.srgb(), terminal),
            "",
            "",
            hex(u.srgb()),
            100.0 * u.share
        );
    }
}

fn preset_text(found: &Analysis, graph: &Path, out: &Path, a: &PaletteArgs) -> String {
    let mut flags = String::new();
    if let Some(r) = &a.region {
        flags += &format!(" --region {r}");
    }
    if let Some(b) = &a.background {
        flags += &format!(" --background {b}");
    }
    let command = format!(
        "shadetree palette {}{flags} --seed {}",
        a.image.display(),
        a.seed
    );
    let what = match &found.background {
        Some(b) => format!(
            "every colour role of the graph, the background {} left out",
            hex(b.srgb())
        ),
        None => "every colour role of the graph".to_string(),
    };
    let mut text = preset_head(&command, &what, graph, out);
    for f in &found.filled {
        let note = f.note.map(|n| format!(", {n}")).unwrap_or_default();
        text.push_str(&format!(
            "{} = \"{}\"  # {} {:.1}%{note}\n",
            toml_key(&f.param),
            hex(f.srgb),
            f.role.name(),
            100.0 * f.share
        ));
    }
    text
}
