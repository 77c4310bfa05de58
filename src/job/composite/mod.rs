//! Barycentric compositing: a graph evaluated once per pixel with parameters bound to image
//! layers, on the same compiled [`Program`] a render runs. A render writes the terms of a
//! shading equation as layers (`render --exr`: `T00`..`T11`, `sunlight`, ...); compositing
//! evaluates the equation again over them, with other parameters or another time, without
//! tracing a ray (the time-lapse paintings' post-process).
//!
//! A bound parameter is an input of the program ([`crate::graph::CompileOptions::inputs`]):
//! never folded, its register written before every pixel. The graph sees no scene: a graph
//! that asks for a ray-traced quantity (`luminance`, `shadow`, ...) is refused; `time()` and
//! `frame()` are the caller's, `pixel()` is the pixel centre (bottom-left origin) and `uv()`
//! the position in the frame (0..1, bottom-left origin); every other geometric quantity is
//! its `given` default.

mod layers;

use layers::Read;

use std::path::{Path, PathBuf};

use glam::{Vec2, Vec3, Vec4};
use rayon::prelude::*;

use crate::eval::{GivenContext, Program};
use crate::graph::{LoadError, Loaded};
use crate::texture::TextureError;
use crate::types::Type;

use crate::render::beauty_output;
use crate::render::{Image, Layer};

/// Where a bound parameter's values come from.
#[derive(Clone, Debug, PartialEq)]
pub enum Source {
    /// A layer of an OpenEXR file (`file.exr:T00`), or one channel of one (`file.exr:Ci.A`).
    Exr { file: PathBuf, layer: String },
    /// A PNG or JPEG (colour for a colour parameter, the first channel for a float).
    Image { file: PathBuf },
}

impl Source {
    pub fn file(&self) -> &Path {
        match self {
            Source::Exr { file, .. } | Source::Image { file } => file,
        }
    }
}

/// A parameter bound to image values.
#[derive(Clone, Debug, PartialEq)]
pub struct Binding {
    pub param: String,
    pub source: Source,
}

/// Why a composite cannot run; each names the file and the thing.
#[derive(Debug, thiserror::Error)]
pub enum CompositeError {
    /// The graph could not be compiled (its diagnostics, rendered).
    #[error("{0}")]
    Graph(LoadError),
    #[error("`{}` has no parameter `{param}`{hint}", graph.display())]
    NoParam {
        graph: PathBuf,
        param: String,
        hint: String,
    },
    #[error(
        "parameter `{param}` of `{}` is a {ty}; layers bind float and colour parameters",
        graph.display()
    )]
    NotBindable {
        graph: PathBuf,
        param: String,
        ty: Type,
    },
    #[error(
        "`{}` reads {services}, which needs a scene to trace; composite has none: render it as a layer (an `out` or --aov) and bind it to a parameter",
        graph.display()
    )]
    Traced { graph: PathBuf, services: String },
    #[error("layer file `{}`: {error}", file.display())]
    File { file: PathBuf, error: TextureError },
    #[error(
        "`{}` has no layer `{layer}`; its layers are {} (one channel is LAYER.C, e.g. `{}.{}`)",
        file.display(),
        layers.join(", "),
        layers.first().map_or("Ci", String::as_str),
        "R"
    )]
    NoLayer {
        file: PathBuf,
        layer: String,
        layers: Vec<String>,
    },
    #[error(
        "parameter `{param}` is a {ty}, but layer `{layer}` of `{}` has channels {}; {}",
        file.display(),
        channels.join(", "),
        shape_hint(*ty)
    )]
    Shape {
        param: String,
        ty: Type,
        file: PathBuf,
        layer: String,
        channels: Vec<String>,
    },
    #[error(
        "layer sizes disagree: `{}` is {} x {}, `{}` is {} x {}",
        first.display(), first_size.0, first_size.1, file.display(), size.0, size.1
    )]
    Sizes {
        first: PathBuf,
        first_size: (u32, u32),
        file: PathBuf,
        size: (u32, u32),
    },
    #[error("no layers to composite: bind at least one parameter with --layer")]
    NoLayers,
    #[error("cannot start {0} threads: {1}")]
    Threads(usize, String),
}

fn shape_hint(ty: Type) -> &'static str {
    match ty {
        Type::Float => "a float takes a one-channel layer or one channel, LAYER.C",
        _ => "a colour takes a layer with R, G and B, or a one-channel layer as grey",
    }
}

/// Compiles the graph `loaded` (read from `path`) with every bound parameter as an input, in
/// the order of `bindings`.
pub fn compile(
    loaded: &mut Loaded,
    path: &Path,
    bindings: &[Binding],
) -> Result<Program, CompositeError> {
    let g = &loaded.graph;
    for b in bindings {
        let Some(i) = g.param(&b.param) else {
            let names = g.params.iter().map(|p| p.name.as_str());
            let hint = match crate::nodes::closest(&b.param, names.clone()) {
                Some(s) => format!(" (did you mean `{s}`?)"),
                None => format!(
                    "; its parameters are {}",
                    names.collect::<Vec<_>>().join(", ")
                ),
            };
            return Err(CompositeError::NoParam {
                graph: path.to_path_buf(),
                param: b.param.clone(),
                hint,
            });
        };
        if !matches!(g.params[i].ty, Type::Float | Type::Color) {
            return Err(CompositeError::NotBindable {
                graph: path.to_path_buf(),
                param: b.param.clone(),
                ty: g.params[i].ty,
            });
        }
    }
    loaded.options.inputs = bindings.iter().map(|b| b.param.clone()).collect();
    let program = loaded.program().map_err(CompositeError::Graph)?;
    if program.services.iter().next().is_some() {
        let names: Vec<String> = program
            .services
            .iter()
            .map(|s| format!("{}()", s.name()))
            .collect();
        return Err(CompositeError::Traced {
            graph: path.to_path_buf(),
            services: names.join(", "),
        });
    }
    Ok(program)
}

/// Checks `bindings` for `program` from the files' headers: every file readable, every layer
/// there and of a shape its parameter takes, one size for all. What [`composite`] would
/// refuse, found without decoding a pixel (so a sequence can be checked before it starts).
pub fn check(program: &Program, bindings: &[Binding]) -> Result<(), CompositeError> {
    let types: Vec<Type> = program.inputs.iter().map(|i| i.ty).collect();
    layers::planes(bindings, &types, Read::Headers).map(|_| ())
}

/// When a composite is evaluated: `time()` and `frame()` of the graph.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Moment {
    pub time: f32,
    pub frame: f32,
}

/// Evaluates `program` at every pixel of the frame its bindings' files share, over rows in
/// parallel (`threads`, default every core; the bytes are the same at any count). The image
/// has the beauty (opaque) and a layer per graph output, as a render's.
pub fn composite(
    program: &Program,
    bindings: &[Binding],
    at: Moment,
    threads: Option<usize>,
) -> Result<Image, CompositeError> {
    let types: Vec<Type> = program.inputs.iter().map(|i| i.ty).collect();
    let (w, h, planes) = layers::planes(bindings, &types, Read::Pixels)?;
    let rows = || evaluate(program, &planes, (w, h), at);
    let values = match threads {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map_err(|e| CompositeError::Threads(n, e.to_string()))?
            .install(rows),
        None => rows(),
    };
    Ok(image(program, w, h, &values))
}

/// Every output at every pixel, pixel-major (`outputs` values per pixel).
fn evaluate(program: &Program, planes: &[Vec<Vec4>], (w, h): (u32, u32), at: Moment) -> Vec<Vec4> {
    let outputs = program.outputs.len();
    let mut values = vec![Vec4::ZERO; (w * h) as usize * outputs];
    let row_len = (w as usize * outputs).max(1);
    values.par_chunks_mut(row_len).enumerate().for_each_init(
        || {
            let mut ctx = GivenContext::default();
            ctx.geom.time = at.time;
            ctx.geom.frame = at.frame;
            (program.machine(), ctx)
        },
        |(m, ctx), (y, row)| {
            for x in 0..w as usize {
                let pixel = y * w as usize + x;
                for (i, plane) in planes.iter().enumerate() {
                    m.set_input(i, plane[pixel]);
                }
                let centre = Vec2::new(x as f32 + 0.5, h as f32 - y as f32 - 0.5);
                ctx.geom.pixel = centre;
                ctx.geom.uv = centre / Vec2::new(w as f32, h as f32);
                m.run(ctx);
                for o in 0..outputs {
                    row[x * outputs + o] = m.output(o);
                }
            }
        },
    );
    values
}

/// The outputs as a render's image: the beauty opaque, a layer per output.
fn image(program: &Program, w: u32, h: u32, values: &[Vec4]) -> Image {
    let n = program.outputs.len();
    let beauty = beauty_output(program);
    let pixels = (w * h) as usize;
    let colour = |v: Vec4, ty: Type| match ty {
        Type::Color => v.truncate(),
        _ => Vec3::splat(v.x),
    };
    Image {
        width: w,
        height: h,
        beauty_name: beauty.map_or_else(|| "beauty".into(), |b| program.outputs[b].name.clone()),
        beauty: (0..pixels)
            .map(|p| match beauty {
                Some(b) => colour(values[p * n + b], program.outputs[b].ty)
                    .extend(1.0)
                    .to_array(),
                None => [0.0, 0.0, 0.0, 1.0],
            })
            .collect(),
        layers: program
            .outputs
            .iter()
            .enumerate()
            .map(|(o, out)| Layer {
                name: out.name.clone(),
                ty: out.ty,
                pixels: (0..pixels).map(|p| values[p * n + o].to_array()).collect(),
            })
            .collect(),
    }
}
