//! The `shadetree` command line. `main.rs` only calls [`main`]; each command lives in its own
//! file and returns an exit code: 0 success, 1 input error (bad file, bad graph, failed test),
//! 2 usage error (clap) or a request over the resource budget, 3 render failure.

mod check;
mod colour;
mod composite;
mod eval;
mod exit;
mod farm;
mod flags;
mod fmt;
mod frames;
mod gallery;
mod gif;
mod graph;
mod import;
mod info;
mod input;
mod lsp;
mod merge;
mod meta;
mod nodes;
mod outputs;
mod palette;
mod pipes;
/// Public for the fuzz targets (its HTTP request reader).
pub mod preview;
mod progress;
mod render;
mod rig;
mod shell;
mod swatch;
mod test;
mod textures;
mod video;

use clap::{Parser, Subcommand, ValueEnum};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "shadetree",
    version,
    about = "Art-directed non-photorealistic rendering: shade-tree graphs, node library, CPU ray tracer"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Lift the resource budget (frame size, samples, frames, threads, triangles, image and
    /// file sizes); see "Running untrusted files" in the README
    #[arg(long, global = true)]
    no_limits: bool,
}

/// Options shared by commands that build one graph.
#[derive(clap::Args, Clone, Debug, Default)]
pub struct GraphArgs {
    #[command(flatten)]
    pub sets: flags::SetArgs,
    /// Which shader of the file (default: the first)
    #[arg(long)]
    pub shader: Option<String>,
    #[command(flatten)]
    pub paths: flags::PathArgs,
}

#[derive(Subcommand)]
enum Command {
    /// Check .shade files (syntax, names, types, cycles, imports, tests), presets and JSON
    /// graphs (their chain, graph and overrides compiled). Exit 1 on any error.
    Check {
        /// .shade, preset .toml or graph .json files, or folders (every .shade file below)
        #[arg(required = true)]
        files: Vec<PathBuf>,
        #[command(flatten)]
        allow: flags::PathArgs,
    },
    /// Evaluate a shader once with given context values and print every output
    Eval {
        /// A .shade file, a preset .toml or a graph .json
        file: PathBuf,
        /// Fix a context value: NAME=VALUE (luminance, shadow, ao, uv, normal, facing, time, ...)
        #[arg(long = "given", value_name = "NAME=VALUE")]
        given: Vec<String>,
        #[command(flatten)]
        graph: GraphArgs,
        /// Print one JSON object keyed by output name
        #[arg(long)]
        json: bool,
    },
    /// Run the `test` blocks of .shade files
    Test {
        /// Files or folders to search for .shade files
        #[arg(default_value = "graphs")]
        paths: Vec<PathBuf>,
        #[command(flatten)]
        allow: flags::PathArgs,
        /// List every test that passes too, as FILE:LINE:COL and its name
        #[arg(short, long)]
        verbose: bool,
    },
    /// Rewrite .shade files in the one canonical layout (comments kept, what they compile to
    /// unchanged); files with syntax errors are reported and left alone
    Fmt {
        /// .shade files or folders (every .shade file below); `-` formats stdin to stdout
        #[arg(required = true)]
        paths: Vec<PathBuf>,
        /// Write nothing: list the files not in the layout and exit 1 if there are any
        #[arg(long)]
        check: bool,
    },
    /// Print the graph of a shader as Graphviz dot or as a JSON preset
    Graph {
        /// A .shade file, a preset .toml or a graph .json
        file: PathBuf,
        /// dot (Graphviz) or json (reads back to the same graph)
        #[arg(long, value_enum, default_value_t = GraphFormat::Dot)]
        format: GraphFormat,
        #[command(flatten)]
        graph: GraphArgs,
    },
    /// The node reference: every node, or the full entry of one
    Nodes {
        /// A node name (e.g. ramp); without it, every node by category with its summary
        name: Option<String>,
    },
    /// Make tone textures: charcoal tones, a stroke texture, a tonal art map
    #[command(subcommand)]
    Gen(textures::Gen),
    /// Turn your own scans into a tone set: sort by brightness, equalise steps, make tileable
    Tones {
        /// The scans (PNG/JPEG), in any order: they are sorted by brightness
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Folder for tone_0.png ... (made if missing)
        #[arg(short = 'o', long = "out", value_name = "DIR")]
        dir: PathBuf,
        /// Equalise the mean-brightness steps between the darkest and lightest scan
        #[arg(long)]
        normalize: bool,
        /// Make each image tile seamlessly (its last quarter cross-faded into its first, so
        /// each side loses a quarter)
        #[arg(long)]
        tileable: bool,
    },
    /// The texture-synthesis filter of the thesis (ch. 5): move an image's grain towards a goal brightness
    Synth {
        /// The image to filter (PNG/JPEG, read as grey)
        input: PathBuf,
        /// Output PNG
        #[arg(short = 'o', long = "out")]
        output: PathBuf,
        /// Goal brightness, 0..1 or an 8-bit level (58, 127)
        #[arg(long)]
        goal: f32,
        /// Odd kernel width in pixels
        #[arg(long, default_value_t = 5)]
        kernel: usize,
        /// Passes of the filter; each moves the mean further towards the goal
        #[arg(long, default_value_t = 1)]
        iterations: u32,
        /// The kernel's footprint: box, disk or gauss
        #[arg(long = "kernel-shape", value_enum, default_value_t = textures::Shape::Box)]
        shape: textures::Shape,
    },
    /// Render a glTF (.gltf/.glb), an OBJ (.obj) or a recipe (.toml) with shade-tree graphs
    #[command(args_override_self = true)]
    Render {
        /// A .gltf/.glb or .obj scene, or a recipe .toml
        scene: PathBuf,
        #[command(flatten)]
        args: render::RenderArgs,
    },
    /// Join rendered frames (PNG, in the order given) into a looping animated GIF
    Gif {
        /// The frames (PNG, one size), in the order given
        #[arg(required = true)]
        frames: Vec<PathBuf>,
        /// Output GIF
        #[arg(short = 'o', long = "out", value_name = "OUT.gif")]
        output: PathBuf,
        /// Frames per second (1 to 100)
        #[arg(long, default_value_t = 12)]
        fps: u32,
    },
    /// Join rendered frames (PNG, in order) into an MP4 (H.264) or WebM (VP9) through ffmpeg
    Video(video::VideoArgs),
    /// The main colours of a painting, dark to light (k-means in Oklab); optionally a preset
    Palette(palette::PaletteArgs),
    /// From a painting and its depth to a moving painting: a folder with the recipe (a
    /// projector at the painting's viewpoint, a depthmesh proxy, water, a sun from noon to
    /// sunset), the four control paintings and a script that renders and composites it
    Rig(rig::RigArgs),
    /// Turn another tool's shading networks into .shade files
    #[command(subcommand)]
    Import(import::Import),
    /// Frame sequences on a scheduler: an sbatch array script, and where each frame stands
    #[command(subcommand)]
    Farm(farm::Farm),
    /// Assemble the tiles of one frame (render --tile I/N) into the whole frame
    Merge(merge::MergeArgs),
    /// Evaluate a graph per pixel with parameters bound to image layers (Barycentric
    /// compositing): the render's equation again, over its layers, without tracing
    Composite(composite::CompositeArgs),
    /// The language server for editors: diagnostics, hover, completion, definitions and
    /// symbols of .shade files over stdin/stdout
    Lsp(lsp::LspArgs),
    /// Render a swatch of every shader and preset under folders into a static HTML gallery
    Gallery(gallery::GalleryArgs),
    /// Serve a live preview page: re-renders on every save, controls for the graph's parameters
    Preview(preview::PreviewArgs),
    /// Render a graph on a sphere over a ground plane (a material swatch)
    #[command(args_override_self = true)]
    Swatch {
        /// The .shade file
        file: PathBuf,
        #[command(flatten)]
        args: render::RenderArgs,
    },
    /// Print a shell completion script: `source <(shadetree completions bash)`, or save it
    /// where the shell loads completions from
    Completions {
        /// The shell to complete for
        #[arg(value_enum)]
        shell: shell::Shell,
    },
    /// Print the man page (roff): `shadetree man > shadetree.1; man ./shadetree.1`
    Man,
    /// What a PNG says about itself: size, channels, bit depth, sRGB, and the version,
    /// command line and graph hash shadetree wrote into it
    Info {
        /// The PNG file
        image: PathBuf,
    },
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum GraphFormat {
    Dot,
    Json,
}

pub fn main() -> ExitCode {
    // Clap exits on a usage error itself, so the guard starts after it (clap's own printing
    // ignores a closed pipe).
    let cli = Cli::parse();
    let pipes = pipes::guard();
    if cli.no_limits {
        crate::budget::install(crate::budget::Limits::NONE);
    }
    crate::io::install(policy_of(&cli.command));
    // Started before anything is read, so the PNGs written name every graph the command read.
    let reads = crate::io::Reads::start();
    let argv: Vec<std::ffi::OsString> = std::env::args_os().collect();
    crate::io::install_text(meta::recorded(&argv), reads.clone());
    let mut code = match outputs::make_folders(&cli.command) {
        Ok(()) => run(cli.command),
        Err(code) => code,
    };
    if code == 1 && crate::budget::exceeded() {
        code = 2;
    }
    drop(reads);
    drop(pipes);
    ExitCode::from(code)
}

/// The path policy of a command: reads under the root of every file named on the command line
/// (its project's folder, else its own; see [`crate::io::root_of`]) and every
/// `--allow-path` folder. Every command is listed, so a new one must say what it reads.
fn policy_of(command: &Command) -> crate::io::Policy {
    let named;
    let (files, allowed): (Vec<&PathBuf>, &[PathBuf]) = match command {
        Command::Check { files, allow } => (files.iter().collect(), &allow.allow_path),
        Command::Test { paths, allow, .. } => (paths.iter().collect(), &allow.allow_path),
        Command::Fmt { paths, .. } => (paths.iter().collect(), &[]),
        Command::Eval { file, graph, .. } | Command::Graph { file, graph, .. } => {
            (vec![file], &graph.paths.allow_path)
        }
        Command::Render { scene: file, args }
        | Command::Swatch { file, args }
        | Command::Farm(farm::Farm::Slurm(farm::SlurmArgs {
            scene: file,
            render: args,
            ..
        })) => (
            std::iter::once(file).chain(&args.graph).collect(),
            &args.paths.allow_path,
        ),
        // The manifest's inputs are read under the same rule as the render that wrote them.
        Command::Farm(farm::Farm::Status { pattern, allow, .. }) => {
            (vec![pattern], &allow.allow_path)
        }
        Command::Import(i) => (vec![i.scene()], &[]),
        Command::Composite(args) => {
            named = args.files();
            (named.iter().collect(), &args.graph.paths.allow_path)
        }
        Command::Lsp(args) => (Vec::new(), &args.allow.allow_path),
        Command::Preview(args) => {
            named = args.files();
            (named.iter().collect(), &args.allow.allow_path)
        }
        Command::Gallery(args) => (args.dirs.iter().collect(), &args.allow.allow_path),
        Command::Gen(g) => {
            named = g.files();
            (named.iter().collect(), &[])
        }
        Command::Tones { files, .. } => (files.iter().collect(), &[]),
        Command::Synth { input, .. } => (vec![input], &[]),
        Command::Gif { frames, .. } => (frames.iter().collect(), &[]),
        Command::Video(args) => (args.frames.iter().collect(), &[]),
        Command::Palette(args) => (args.files(), &[]),
        Command::Rig(args) => {
            named = args.files();
            (named.iter().collect(), &[])
        }
        Command::Merge(args) => (args.tiles.iter().collect(), &[]),
        Command::Info { image } => (vec![image], &[]),
        Command::Nodes { .. } | Command::Completions { .. } | Command::Man => (Vec::new(), &[]),
    };
    let mut policy = crate::io::Policy::within(allowed.iter().cloned());
    for f in files {
        policy.add_root(&crate::io::root_of(f));
    }
    policy
}

fn run(command: Command) -> u8 {
    match command {
        Command::Check { files, allow } => check::run(&files, &allow.allow_path),
        Command::Eval {
            file,
            given,
            graph,
            json,
        } => eval::run(&file, &given, &graph, json),
        Command::Test { paths, verbose, .. } => test::run(&paths, verbose),
        Command::Fmt { paths, check } => fmt::run(&paths, check),
        Command::Graph {
            file,
            format,
            graph: g,
        } => graph::run(&file, matches!(format, GraphFormat::Json), &g),
        Command::Nodes { name } => nodes::run(name.as_deref()),
        Command::Gen(g) => textures::gen(&g),
        Command::Tones {
            files,
            dir,
            normalize,
            tileable,
        } => textures::tones(&files, &dir, normalize, tileable),
        Command::Synth {
            input,
            output,
            goal,
            kernel,
            iterations,
            shape,
        } => textures::synth(&textures::SynthArgs {
            input: &input,
            output: &output,
            goal,
            kernel,
            iterations,
            shape,
        }),
        Command::Render { scene, args } => frames::render(&scene, &args),
        Command::Swatch { file, args } => swatch::run(&file, &args),
        Command::Gif {
            frames,
            output,
            fps,
        } => gif::run(&frames, &output, fps),
        Command::Video(args) => video::run(&args),
        Command::Palette(args) => palette::run(&args),
        Command::Rig(args) => rig::run(&args),
        Command::Import(i) => exit::code(import::run(&i)),
        Command::Farm(f) => farm::run(&f),
        Command::Merge(m) => merge::run(&m),
        Command::Composite(args) => composite::run(&args),
        Command::Lsp(_) => lsp::run(),
        Command::Preview(args) => preview::run(&args),
        Command::Gallery(args) => gallery::run(&args),
        Command::Completions { shell } => shell::completions(shell),
        Command::Man => shell::man(),
        Command::Info { image } => info::run(&image),
    }
}
