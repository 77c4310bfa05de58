//! `shadetree palette IMAGE --colors N`: the main colours of a painting (or a region of it),
//! dark to light, and optionally a preset that puts them into a graph's colour parameters.

use super::exit::usage;
use super::input::{self, fail};
use super::GraphArgs;
use crate::io::text::escape_line;
use crate::io::write_atomic;
use crate::synth::palette::{extract, PaletteOptions, Region, Swatch};
use crate::types::Type;
use std::path::{Component, Path, PathBuf};

/// The command's flags.
#[derive(clap::Args, Debug)]
pub struct PaletteArgs {
    /// The painting (PNG or JPEG)
    image: PathBuf,
    /// How many colours
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=32))]
    colors: u32,
    /// Only the pixels of this rectangle: left,top,width,height in pixels
    #[arg(long, value_name = "X,Y,W,H")]
    region: Option<String>,
    /// Seed of the k-means seeding; the same seed gives the same palette
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Write a preset for this graph, the colours (dark to light) going to --map's parameters
    #[arg(long, value_name = "GRAPH.shade", requires_all = ["map", "out"])]
    preset: Option<PathBuf>,
    /// Colour parameters of the graph, one per colour, dark to light
    #[arg(long, value_delimiter = ',', value_name = "A,B,C", requires = "preset")]
    map: Vec<String>,
    /// Where the preset goes
    #[arg(
        short = 'o',
        long = "out",
        value_name = "OUT.toml",
        requires = "preset"
    )]
    out: Option<PathBuf>,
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
    if a.preset.is_some() && a.map.len() != a.colors as usize {
        return usage(format!(
            "--map names {} parameter(s) for {} colour(s); give one per colour",
            a.map.len(),
            a.colors
        ));
    }
    if let Some(out) = &a.out {
        let inputs = a.files().into_iter().map(PathBuf::as_path);
        if let Err(e) = crate::io::policy::check_output_apart(out, inputs) {
            return usage(format!("-o: {e}"));
        }
    }
    let img = match crate::io::read_image(&a.image) {
        Ok(i) => i.to_rgba8(),
        Err(e) => return fail(e),
    };
    let opts = PaletteOptions {
        colors: a.colors as usize,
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
        Err(code) => return code,
    };
    let g = &loaded.graph;
    let colours: Vec<&str> = g
        .params
        .iter()
        .filter(|p| p.ty == Type::Color)
        .map(|p| p.name.as_str())
        .collect();
    let bad: Vec<&str> = map
        .iter()
        .map(String::as_str)
        .filter(|m| !colours.contains(m))
        .collect();
    if !bad.is_empty() {
        return fail(format!(
            "`{}` has no colour parameter {}; its colour parameters are {}",
            graph.display(),
            bad.iter()
                .map(|b| format!("`{b}`"))
                .collect::<Vec<_>>()
                .join(", "),
            colours.join(", ")
        ));
    }
    let text = preset_text(graph, map, swatches, out, a);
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
    // The command line and the paths are data: the comment stays one line, and the graph's
    // path and the parameter names are a TOML string and keys whatever they hold.
    let command = format!(
        "shadetree palette {} --colors {}{region} --seed {}",
        a.image.display(),
        a.colors,
        a.seed
    );
    let graph = relative(graph, out).to_string_lossy().into_owned();
    let mut text = format!(
        "# Proposed by `{}`:\n\
         # the colours dark to light, each with its share of the pixels.\n\
         graph = {}\n\n[params]\n",
        escape_line(&command),
        toml::Value::String(graph)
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

/// `name` as a TOML key: bare when it can be, else quoted.
fn toml_key(name: &str) -> String {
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
