//! `shadetree composite GRAPH --layer NAME=FILE.exr:LAYER ... -o OUT.png [--exr OUT.exr]
//! [--frames A..B]`: evaluates a graph per pixel with parameters bound to image layers (see
//! [`crate::job::composite`]). With `--frames`, `####` in layer files and outputs is the
//! frame number, as for `render`.

use super::exit::{bad_usage, input, CliError};
use std::path::{Path, PathBuf};
use std::time::Instant;

use super::GraphArgs;
use crate::budget::{check, Limit};
use crate::job::composite::{self, Binding, CompositeError, Moment, Source};
use crate::job::{frame_path, write_exr, write_png};

/// Flags of `composite`.
#[derive(clap::Args, Clone, Debug)]
#[command(
    after_help = "Example: render the terms once, then composite them with another F:\n  \
    shadetree render scene.toml --exr layers.exr -o direct.png\n  \
    shadetree composite graphs/timelapse_composite.shade \\\n    \
    --layer T00=layers.exr:T00 --layer T01=layers.exr:T01 --layer T10=layers.exr:T10 \\\n    \
    --layer T11=layers.exr:T11 --layer S=layers.exr:sunlight --set F=0.3 -o dusk.png"
)]
pub struct CompositeArgs {
    /// The graph (.shade, preset .toml or graph .json) evaluated at every pixel
    pub graph_file: PathBuf,
    /// Bind a float or colour parameter per pixel: NAME=FILE.exr:LAYER (a layer such as `T00`
    /// or `Ci`, or one channel such as `Ci.A`) or NAME=FILE.png. A colour takes R, G, B (a
    /// one-channel layer as grey); a float takes one channel (of a PNG: the first, 0..1 as
    /// stored). `####` in FILE is the frame number
    #[arg(long = "layer", value_name = "NAME=FILE[:LAYER]")]
    pub layers: Vec<String>,
    #[command(flatten)]
    pub graph: GraphArgs,
    /// Output PNG (8-bit sRGB, opaque) of the beauty output (`Ci`); `####` is the frame number
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Also write a linear EXR with every graph output as a layer, as `render --exr` does
    #[arg(long)]
    pub exr: Option<PathBuf>,
    /// The graph's time() in seconds (frame() = time x fps)
    #[arg(long)]
    pub time: Option<f32>,
    /// Frame range A..B (inclusive): time() = frame / fps
    #[arg(long)]
    pub frames: Option<String>,
    /// Frames per second of --frames and of frame() under --time
    #[arg(long, default_value_t = 24.0)]
    pub fps: f32,
    /// Worker threads (default: every core); the image is identical for any count
    #[arg(long)]
    pub threads: Option<usize>,
    /// No notes
    #[arg(short, long)]
    pub quiet: bool,
}

impl CompositeArgs {
    /// The graph and every layer file named on the command line (for the path policy).
    pub fn files(&self) -> Vec<PathBuf> {
        let layers = self.layers.iter().filter_map(|l| parse_layer(l).ok());
        std::iter::once(self.graph_file.clone())
            .chain(layers.map(|b| b.source.file().to_path_buf()))
            .collect()
    }
}

/// `NAME=FILE.exr:LAYER` or `NAME=FILE` (any other image).
pub(crate) fn parse_layer(s: &str) -> Result<Binding, String> {
    let bad =
        |why: &str| format!("--layer `{s}`: {why}; write NAME=FILE.exr:LAYER or NAME=FILE.png");
    let (name, spec) = s.split_once('=').ok_or_else(|| bad("no `=`"))?;
    let (name, spec) = (name.trim(), spec.trim());
    if name.is_empty() {
        return Err(bad("no parameter name before `=`"));
    }
    let is_exr = |f: &str| f.to_ascii_lowercase().ends_with(".exr");
    let source = match spec.rsplit_once(':') {
        Some((file, layer)) if is_exr(file) => {
            if layer.is_empty() {
                return Err(bad("no layer after `:`"));
            }
            Source::Exr {
                file: PathBuf::from(file),
                layer: layer.to_string(),
            }
        }
        _ if is_exr(spec) => return Err(bad("an EXR needs its layer, FILE.exr:LAYER")),
        _ if spec.is_empty() => return Err(bad("no file after `=`")),
        _ => Source::Image {
            file: PathBuf::from(spec),
        },
    };
    Ok(Binding {
        param: name.to_string(),
        source,
    })
}

/// The layer files of `bindings` at frame `n` (`####` replaced), or as given.
fn at_frame(bindings: &[Binding], n: Option<i64>) -> Vec<Binding> {
    let name = |p: &Path| n.map_or_else(|| p.to_path_buf(), |n| frame_path(p, n));
    bindings
        .iter()
        .map(|b| Binding {
            param: b.param.clone(),
            source: match &b.source {
                Source::Exr { file, layer } => Source::Exr {
                    file: name(file),
                    layer: layer.clone(),
                },
                Source::Image { file } => Source::Image { file: name(file) },
            },
        })
        .collect()
}

/// The frames to composite: `(frame number for ####, moment)`.
type Frames = Vec<(Option<i64>, Moment)>;

fn frames(args: &CompositeArgs) -> Result<Frames, CliError> {
    if !(args.fps.is_finite() && args.fps > 0.0) {
        return Err(bad_usage("--fps must be a positive number"));
    }
    match (&args.frames, args.time) {
        (Some(_), Some(_)) => Err(bad_usage(
            "--time and --frames both set the time; give one (frame N is at N / fps seconds)",
        )),
        (Some(f), None) => {
            let (a, b) = parse_frames(f)
                .ok_or_else(|| bad_usage(format!("--frames `{f}`: write A..B with A <= B")))?;
            let n = (b as i128 - a as i128 + 1).clamp(0, u64::MAX as i128) as u64;
            check(Limit::Frames, n, format!("frames {a}..{b}")).map_err(bad_usage)?;
            Ok((a..=b)
                .map(|f| {
                    let at = Moment {
                        time: f as f32 / args.fps,
                        frame: f as f32,
                    };
                    (Some(f), at)
                })
                .collect())
        }
        (None, t) => {
            let time = t.unwrap_or(0.0);
            if !time.is_finite() {
                return Err(bad_usage(format!(
                    "--time must be a finite number of seconds, not {time}"
                )));
            }
            let at = Moment {
                time,
                frame: time * args.fps,
            };
            Ok(vec![(None, at)])
        }
    }
}

/// Checks of the command line before any file is read: exit 2 on a bad one.
fn preflight(args: &CompositeArgs) -> Result<(Vec<Binding>, Frames), CliError> {
    let bindings: Vec<Binding> = args
        .layers
        .iter()
        .map(|l| parse_layer(l))
        .collect::<Result<_, _>>()
        .map_err(bad_usage)?;
    // A malformed --set is reported where the graph loads, after the graph's own errors.
    let sets = args.graph.sets.pairs().unwrap_or_default();
    if bindings.is_empty() {
        return Err(bad_usage(CompositeError::NoLayers));
    }
    for (i, b) in bindings.iter().enumerate() {
        if bindings[..i].iter().any(|a| a.param == b.param) {
            return Err(bad_usage(format!("--layer binds `{}` twice", b.param)));
        }
        if sets.iter().any(|(n, _)| *n == b.param) {
            return Err(bad_usage(format!(
                "`{}` is given by --set and bound by --layer; give it one way",
                b.param
            )));
        }
    }
    if args.output.is_none() && args.exr.is_none() {
        return Err(bad_usage("no output: give -o OUT.png and/or --exr OUT.exr"));
    }
    match args.threads {
        Some(0) => return Err(bad_usage("--threads must be at least 1")),
        Some(t) => check(Limit::Threads, t as u64, "--threads").map_err(bad_usage)?,
        None => {}
    }
    let frames = frames(args)?;
    crate::job::outputs(args.output.as_deref(), args.exr.as_deref()).map_err(bad_usage)?;
    let outputs = [
        (args.output.as_deref(), "-o"),
        (args.exr.as_deref(), "--exr"),
    ];
    crate::job::frame_names(args.frames.as_deref(), outputs)?;
    Ok((bindings, frames))
}

/// The graph's float and colour parameters no `--layer` binds and no `--set` gives: each is
/// its default at every pixel, which is worth a word (a layer left off the command line).
fn unbound(
    graph: &crate::graph::Graph,
    bindings: &[Binding],
    sets: &super::flags::SetArgs,
) -> Vec<String> {
    let set = sets.pairs().unwrap_or_default();
    graph
        .params
        .iter()
        .filter(|p| matches!(p.ty, crate::types::Type::Float | crate::types::Type::Color))
        .filter(|p| !bindings.iter().any(|b| b.param == p.name))
        .filter(|p| !set.iter().any(|(n, _)| *n == p.name))
        .map(|p| {
            format!(
                "`{}` is bound to no layer: its default {} is used at every pixel (bind it with --layer {}=FILE.exr:LAYER, or fix it with --set)",
                p.name, p.default, p.name
            )
        })
        .collect()
}

/// Frame `n`'s outputs may be replaced and name none of its inputs (the graph and the layer
/// files): exit 2.
fn outputs_apart(args: &CompositeArgs, n: Option<i64>, layers: &[Binding]) -> Result<(), CliError> {
    let inputs: Vec<&Path> = std::iter::once(args.graph_file.as_path())
        .chain(layers.iter().map(|b| b.source.file()))
        .collect();
    let outputs = args.output.iter().chain(&args.exr);
    for out in outputs.map(|p| n.map_or_else(|| p.clone(), |n| frame_path(p, n))) {
        crate::io::check_output_apart(&out, inputs.iter().copied()).map_err(bad_usage)?;
    }
    Ok(())
}

pub fn run(args: &CompositeArgs) -> u8 {
    let (bindings, frames) = match preflight(args) {
        Ok(p) => p,
        Err(e) => return e.exit(),
    };
    let mut loaded = match super::input::load(&args.graph_file, &args.graph) {
        Ok(l) => l,
        Err(e) => return e.exit(),
    };
    let program = match composite::compile(&mut loaded, &args.graph_file, &bindings) {
        Ok(p) => p,
        Err(CompositeError::Graph(e)) => return super::input::fail_load(&e),
        Err(e) => return input(e),
    };
    for w in unbound(&loaded.graph, &bindings, &args.graph.sets) {
        crate::cli::colour::eprint_diagnostics(&format!("warning: {w}\n"));
    }
    // Every frame's layers are there and fit, and no output replaces one of them, before any
    // output is written.
    for (n, _) in &frames {
        let layers = at_frame(&bindings, *n);
        if let Err(e) = outputs_apart(args, *n, &layers) {
            return e.exit();
        }
        if let Err(e) = composite::check(&program, &layers) {
            return input(e);
        }
    }
    for (n, at) in frames {
        let start = Instant::now();
        let image = match composite::composite(&program, &at_frame(&bindings, n), at, args.threads)
        {
            Ok(i) => i,
            Err(e @ CompositeError::Threads(..)) => {
                crate::cli::colour::eprint_error(&e.to_string());
                return 3;
            }
            Err(e) => return input(e),
        };
        let name = |p: &Path| n.map_or_else(|| p.to_path_buf(), |n| frame_path(p, n));
        let written = args
            .output
            .as_deref()
            .map(|p| (name(p), write_png(&name(p), &image, false)))
            .into_iter()
            .chain(
                args.exr
                    .as_deref()
                    .map(|p| (name(p), write_exr(&name(p), &image))),
            );
        for (p, result) in written {
            if let Err(e) = result {
                crate::cli::colour::eprint_error(&e.to_string());
                return 3;
            }
            if !args.quiet {
                eprintln!(
                    "wrote {} ({:.3} s)",
                    p.display(),
                    start.elapsed().as_secs_f32()
                );
            }
        }
    }
    0
}

/// `A..B` with A <= B (the frames of `--frames`, without a step).
fn parse_frames(s: &str) -> Option<(i64, i64)> {
    let (a, b) = s.split_once("..")?;
    let (a, b) = (a.trim().parse().ok()?, b.trim().parse().ok()?);
    (a <= b).then_some((a, b))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layer_specs_parse_or_say_why_not() {
        assert_eq!(
            parse_layer("T00=a/b.exr:T00").unwrap(),
            Binding {
                param: "T00".into(),
                source: Source::Exr {
                    file: "a/b.exr".into(),
                    layer: "T00".into()
                }
            }
        );
        assert_eq!(
            parse_layer(" S = c:/x.EXR:Ci.A").unwrap().source,
            Source::Exr {
                file: "c:/x.EXR".into(),
                layer: "Ci.A".into()
            }
        );
        assert_eq!(
            parse_layer("T=p:aint.png").unwrap().source,
            Source::Image {
                file: "p:aint.png".into()
            }
        );
        for (bad, why) in [
            ("T00", "no `=`"),
            ("=a.exr:T", "no parameter name"),
            ("T=a.exr", "needs its layer"),
            ("T=a.exr:", "no layer after"),
            ("T=", "no file"),
        ] {
            let e = parse_layer(bad).unwrap_err();
            assert!(e.contains(why) && e.contains(bad), "{bad}: {e}");
        }
    }
}
