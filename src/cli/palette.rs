//! `shadetree palette IMAGE --colors N`: the main colours of a painting (or a region of it),
//! dark to light, and optionally a preset that puts them into a graph's colour parameters:
//! the `--map`'s, or without one every colour role the graph declares (`synth::roles`).

use super::exit::usage;
use super::input::{self, fail};
use super::GraphArgs;
use crate::io::escape_line;
use crate::io::write_atomic;
use crate::synth::palette::{extract, PaletteOptions, Region, Swatch};
use crate::types::Type;
use std::path::{Component, Path, PathBuf};

mod roles;

/// The command's flags.
#[derive(clap::Args, Debug)]
pub struct PaletteArgs {
    /// The painting (PNG or JPEG)
    image: PathBuf,
    /// How many colours (not with --preset and no --map: the graph's roles say)
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=32))]
    colors: Option<u32>,
    /// Only the pixels of this rectangle: left,top,width,height in pixels
    #[arg(long, value_name = "X,Y,W,H")]
    region: Option<String>,
    /// Seed of the k-means seeding; the same seed gives the same palette
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Write a preset for this graph (or preset): the colours (dark to light) go to --map's
    /// parameters, or without --map every colour role the graph's doc declares is filled
    #[arg(long, value_name = "GRAPH.shade", requires = "out")]
    preset: Option<PathBuf>,
    /// Colour parameters of the graph, one per colour, dark to light
    #[arg(long, value_delimiter = ',', value_name = "A,B,C", requires = "preset")]
    map: Vec<String>,
    /// With roles: which pixels are the background, left out: `auto` (the colour the image
    /// border holds most of, over its share of the picture), `none`, or a colour #rrggbb
    #[arg(long, value_name = "auto|none|#rrggbb")]
    background: Option<String>,
    /// Where the preset goes
    #[arg(
        short = 'o',
        long = "out",
        value_name = "OUT.toml",
        requires = "preset"
    )]
    pub out: Option<PathBuf>,
}

fn parse_region(text: &str) -> Option<Region> {
    let v: Vec<u32> = text
        .split(',')
        .map(|s| s.trim().parse().ok())
        .collect::<Option<_>>()?;
    match v.as_slice() {
        &[x, y, w, h] => Some(Region { x, y, w, h }),
        _ => None,
    }
}

impl PaletteArgs {
    /// The files named on the command line: the painting and the preset's graph.
    pub fn files(&self) -> Vec<&PathBuf> {
        std::iter::once(&self.image).chain(&self.preset).collect()
    }
}

pub fn run(a: &PaletteArgs) -> u8 {
    let region = match a.region.as_deref().map(parse_region) {
        Some(None) => {
            return usage(format!(
                "--region `{}`: write four whole numbers X,Y,W,H",
                a.region.as_deref().unwrap_or_default()
            ))
        }
        Some(r) => r,
        None => None,
    };
    let by_roles = a.preset.is_some() && a.map.is_empty();
    let colors = match (a.colors, by_roles) {
        (Some(_), true) => {
            return usage(
                "--colors with --preset and no --map: the graph's roles say how many colours; \
                 drop --colors, or name the parameters with --map"
                    .to_string(),
            )
        }
        (None, true) => 0,
        (Some(c), false) => c,
        (None, false) => return usage("--colors N: say how many colours".to_string()),
    };
    if a.background.is_some() && !by_roles {
        return usage(
            "--background works with the roles of --preset (no --map); --region picks the \
             subject of a plain palette"
                .to_string(),
        );
    }
    if a.preset.is_some() && !by_roles && a.map.len() != colors as usize {
        return usage(format!(
            "--map names {} parameter(s) for {} colour(s); give one per colour",
            a.map.len(),
            colors
        ));
    }
    if let Some(out) = &a.out {
        let inputs = a.files().into_iter().map(PathBuf::as_path);
        if let Err(e) = crate::io::check_output_apart(out, inputs) {
            return usage(format!("-o: {e}"));
        }
    }
    if let Some(graph) = &a.preset {
        let ext = graph
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or_default();
        if !["shade", "toml", "json"].contains(&ext.to_ascii_lowercase().as_str()) {
            return fail(format!(
                "--preset `{}` is not a graph\n  hint: name a .shade file, a preset .toml or a \
                 graph .json",
                graph.display()
            ));
        }
    }
    let background = match roles::background(a.background.as_deref()) {
        Ok(b) => b,
        Err(e) => return usage(e),
    };
    let img = match crate::io::read_image(&a.image) {
        Ok(i) => i.to_rgba8(),
        Err(e) => return fail(e),
    };
    if by_roles {
        let (Some(graph), Some(out)) = (&a.preset, &a.out) else {
            unreachable!("clap requires -o with --preset");
        };
        return roles::run(&img, region, background, graph, out, a);
    }
    let opts = PaletteOptions {
        colors: colors as usize,
        region,
        seed: a.seed,
    };
    let swatches = match extract(&img, &opts) {
        Ok(s) => s,
        Err(e) => return fail(format!("`{}`: {e}", a.image.display())),
    };
    for s in &swatches {
        println!("{}  {:5.1}%", s.hex(), 100.0 * s.share);
    }
    match (&a.preset, &a.out) {
        (Some(graph), Some(out)) => write_preset(graph, &a.map, &swatches, out, a),
        _ => 0,
    }
}

/// Checks every mapped name is a colour parameter of `graph`, then writes the preset.
fn write_preset(
    graph: &Path,
    map: &[String],
    swatches: &[Swatch],
    out: &Path,
    a: &PaletteArgs,
) -> u8 {
    let loaded = match input::load(graph, &GraphArgs::default()) {
        Ok(l) => l,
        Err(e) => return e.exit(),
    };
    if let Err(code) = check_colours(graph, &loaded.graph, map.iter().map(String::as_str)) {
        return code;
    }
    write_text(out, &preset_text(graph, map, swatches, out, a))
}

/// Every name in `names` is a colour parameter of `g` (the graph of the file `graph`), or
/// the error is printed and `Err` carries the exit code.
pub(super) fn check_colours<'a>(
    graph: &Path,
    g: &crate::graph::Graph,
    names: impl Iterator<Item = &'a str>,
) -> Result<(), u8> {
    let colours: Vec<&str> = g
        .params
        .iter()
        .filter(|p| p.ty == Type::Color)
        .map(|p| p.name.as_str())
        .collect();
    let bad: Vec<&str> = names.filter(|m| !colours.contains(m)).collect();
    if bad.is_empty() {
        return Ok(());
    }
    Err(fail(format!(
        "`{}` has no colour parameter {}; its colour parameters are {}",
        graph.display(),
        bad.iter()
            .map(|b| format!("`{b}`"))
            .collect::<Vec<_>>()
            .join(", "),
        colours.join(", ")
    )))
}

/// Writes the preset atomically and says so.
pub(super) fn write_text(out: &Path, text: &str) -> u8 {
    match write_atomic(out, |w| w.write_all(text.as_bytes())) {
        Ok(()) => {
            println!("wrote {}", out.display());
            0
        }
        Err(e) => fail(e),
    }
}

fn preset_text(
    graph: &Path,
    map: &[String],
    swatches: &[Swatch],
    out: &Path,
    a: &PaletteArgs,
) -> String {
    let mut region = String::new();
    if let Some(r) = &a.region {
        region = format!(" --region {r}");
    }
    let command = format!(
        "shadetree palette {} --colors {}{region} --seed {}",
        a.image.display(),
        a.colors.unwrap_or_default(),
        a.seed
    );
    let mut text = preset_head(
        &command,
        "the colours dark to light, each with its share of the pixels",
        graph,
        out,
    );
    for (name, s) in map.iter().zip(swatches) {
        text.push_str(&format!(
            "{} = \"{}\"  # {:.1}%\n",
            toml_key(name),
            s.hex(),
            100.0 * s.share
        ));
    }
    text
}

/// A preset's opening comment (the command that made it, one line) and its `graph` line.
pub(super) fn preset_head(command: &str, what: &str, graph: &Path, out: &Path) -> String {
    // The command line and the paths are data: the comment stays one line, and the graph's
    // path and the parameter names are a TOML string and keys whatever they hold.
    let graph = relative(graph, out).to_string_lossy().into_owned();
    format!(
        "# Proposed by `{}`:\n# {what}.\ngraph = {}\n\n[params]\n",
        escape_line(command),
        toml::Value::String(graph)
    )
}

/// `name` as a TOML key: bare when it can be, else quoted.
pub(super) fn toml_key(name: &str) -> String {
    let bare = !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
    if bare {
        name.to_string()
    } else {
        toml::Value::String(name.to_string()).to_string()
    }
}

/// `target` as a path relative to the folder of `from` (a preset names its graph so).
fn relative(target: &Path, from: &Path) -> PathBuf {
    let abs = |p: &Path| std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
    let t = abs(target);
    let base = abs(from.parent().unwrap_or(Path::new(".")));
    let (tc, bc) = (clean(&t), clean(&base));
    let common = tc.iter().zip(&bc).take_while(|(a, b)| a == b).count();
    let mut rel = PathBuf::new();
    for _ in common..bc.len() {
        rel.push("..");
    }
    for c in &tc[common..] {
        rel.push(c.as_os_str());
    }
    rel
}

/// The components of `p` with `.` dropped and `x/..` folded.
fn clean(p: &Path) -> Vec<Component<'_>> {
    let mut v = Vec::new();
    for c in p.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir if matches!(v.last(), Some(Component::Normal(_))) => {
                v.pop();
            }
            c => v.push(c),
        }
    }
    v
}
