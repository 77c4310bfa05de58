//! The node library and its registry: the one source of truth for node names, ports, types,
//! defaults and docs. The checker, `shadetree nodes`, "did you mean" hints and preset
//! validation all read [`registry`].
//!
//! One file per node: doc comment (what Maya node it mirrors, ports, math), its named ports
//! ([`ports::ports!`]), the [`NodeDef`], the kernel, the tests (through [`testing`]). To add a
//! node, add its file and one line to [`ALL`]; `docs/adding-a-node.md` walks through it.

use crate::eval::{Kernel, Service};
use crate::types::{Type, Value};
pub use env::BuildEnv;
use glam::{Vec2, Vec3};

// The registry's nodes are found through [`ALL`]; their modules are declared here by
// `mod_nodes!` (one registry line each, see below). The rest are shared by several nodes.
pub mod balance;
pub mod env;
pub mod lookup;
pub mod ports;
pub mod util_ports;
pub mod util_texture;

/// The type of a port.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PortType {
    Fixed(Type),
    /// Any of float, vec2, vec3, color; every `Generic` port and output of one node share the
    /// widest type among the connected inputs (float broadcasts to colour).
    Generic,
    /// One of these names (compile-time).
    Enum(&'static [&'static str]),
}

/// How a port's value arrives.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// Computed before the node runs.
    Eager,
    /// Computed only if the kernel asks for it (ramp entries, chain terms).
    Lazy,
    /// Must be a constant once parameters are substituted (positions, counts, file names).
    Const,
}

/// A port's default value when the caller leaves it out.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Default {
    /// The caller must connect it.
    Required,
    Float(f32),
    Int(i64),
    Bool(bool),
    /// Linear RGB.
    Color(f32, f32, f32),
    Vec2(f32, f32),
    Vec3(f32, f32, f32),
    Str(&'static str),
    /// An enum value (one of the port's names).
    Enum(&'static str),
    /// Read from the shading context through the named context node, e.g. `uv` (the surface
    /// uv with its footprint), `pobject`, `nobject`.
    Context(&'static str),
}

impl Default {
    /// The constant this default stands for (`None` for `Required` and `Context`).
    pub fn value(self) -> Option<Value> {
        Some(match self {
            Default::Required | Default::Context(_) => return None,
            Default::Float(x) => Value::Float(x),
            Default::Int(i) => Value::Int(i),
            Default::Bool(b) => Value::Bool(b),
            Default::Color(r, g, b) => Value::Color(Vec3::new(r, g, b)),
            Default::Vec2(x, y) => Value::Vec2(Vec2::new(x, y)),
            Default::Vec3(x, y, z) => Value::Vec3(Vec3::new(x, y, z)),
            Default::Str(s) => Value::String(s.to_string()),
            Default::Enum(s) => Value::Enum(s.to_string()),
        })
    }
}

#[derive(Clone, Copy, Debug)]
pub struct Port {
    pub name: &'static str,
    pub ty: PortType,
    pub default: Default,
    pub mode: Mode,
    pub doc: &'static str,
}

impl Port {
    /// An eager port; chain `.lazy()` / `.constant()` to change its mode.
    pub const fn new(
        name: &'static str,
        ty: PortType,
        default: Default,
        doc: &'static str,
    ) -> Port {
        Port {
            name,
            ty,
            default,
            mode: Mode::Eager,
            doc,
        }
    }

    pub const fn lazy(mut self) -> Port {
        self.mode = Mode::Lazy;
        self
    }

    pub const fn constant(mut self) -> Port {
        self.mode = Mode::Const;
        self
    }
}

#[derive(Clone, Copy, Debug)]
pub struct Output {
    pub name: &'static str,
    pub ty: PortType,
    pub doc: &'static str,
}

/// Where the entries of a variable-length input list come from in the source.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VariadicSyntax {
    /// Extra positional arguments after the fixed ports: `bezier(t, c0, c1, c2, c3)`.
    /// The variadic has exactly one field.
    Positional,
    /// The trailing stops block `{ position: value, ... }`; exactly two fields, the first the
    /// position.
    Stops,
    /// Positional arguments that are each a call of this record name, whose arguments fill the
    /// fields: `layeredTexture(layer(a, mode: multiply), layer(b))`.
    Record(&'static str),
}

#[derive(Clone, Copy, Debug)]
pub struct Variadic {
    /// Name used in docs and errors ("entries", "controls", "layers").
    pub name: &'static str,
    pub syntax: VariadicSyntax,
    pub fields: &'static [Port],
    /// Fewest entries the node accepts.
    pub min: usize,
}

/// The constant inputs a kernel is built from. Indices follow the flattened port order:
/// fixed ports, then each variadic entry's fields in turn.
pub struct BuildArgs<'a> {
    /// `Some` where the input is a constant after folding (always for `Mode::Const` ports).
    pub consts: &'a [Option<Value>],
    /// Number of variadic entries.
    pub entries: usize,
    /// The resolved type of each input and of the node's generic type.
    pub types: &'a [Type],
    pub generic: Type,
    /// Where kernels load their textures from.
    pub env: &'a BuildEnv,
}

impl BuildArgs<'_> {
    /// The texture file at input `i` (a `texture` port), loaded through the environment.
    pub fn texture(
        &self,
        i: usize,
        colorspace: crate::texture::ColorSpace,
    ) -> Result<std::sync::Arc<crate::texture::Texture>, BuildError> {
        match self.consts[i].as_ref() {
            Some(Value::Texture(path)) => self
                .env
                .texture(std::path::Path::new(path), colorspace)
                .map_err(|(message, hint)| BuildError::at(i, message).hint(hint)),
            _ => Err(BuildError::at(i, "expected a texture file")),
        }
    }

    /// `texture` ready for stochastic tiling, built once per texture in the environment's
    /// cache.
    pub fn stochastic(
        &self,
        texture: &std::sync::Arc<crate::texture::Texture>,
    ) -> std::sync::Arc<crate::texture::Stochastic> {
        self.env.cache.stochastic(texture)
    }

    pub fn float(&self, i: usize) -> Option<f32> {
        match self.consts[i].as_ref()?.coerce(Type::Float)? {
            Value::Float(x) => Some(x),
            _ => None,
        }
    }

    pub fn int(&self, i: usize) -> Option<i64> {
        match self.consts[i].as_ref()? {
            Value::Int(i) => Some(*i),
            Value::Float(x) if x.fract() == 0.0 => Some(*x as i64),
            _ => None,
        }
    }

    pub fn bool(&self, i: usize) -> Option<bool> {
        match self.consts[i].as_ref()?.coerce(Type::Bool)? {
            Value::Bool(b) => Some(b),
            _ => None,
        }
    }

    /// The enum name or string at input `i`.
    pub fn name(&self, i: usize) -> Option<&str> {
        match self.consts[i].as_ref()? {
            Value::Enum(s) | Value::String(s) => Some(s),
            _ => None,
        }
    }
}

/// A build failure: a message about the node's constant inputs, and which input it is about
/// (so the diagnostic can point at the argument).
#[derive(Clone, Debug, PartialEq)]
pub struct BuildError {
    pub input: Option<usize>,
    pub message: String,
    pub hint: Option<String>,
}

impl BuildError {
    pub fn at(input: usize, message: impl Into<String>) -> BuildError {
        BuildError {
            input: Some(input),
            message: message.into(),
            hint: None,
        }
    }

    pub fn hint(mut self, hint: impl Into<String>) -> BuildError {
        self.hint = Some(hint.into());
        self
    }
}

pub type BuildFn = fn(&BuildArgs) -> Result<Box<dyn Kernel>, BuildError>;

/// One node type.
pub struct NodeDef {
    pub name: &'static str,
    /// Other names accepted in source (Maya's, e.g. `surfaceLuminance`, `file`).
    pub aliases: &'static [&'static str],
    /// Grouping in the reference: "math", "color", "barycentric", "texture", "context", ...
    pub category: &'static str,
    /// One line for listings.
    pub summary: &'static str,
    /// The full reference: what it mirrors, the math, edge cases (Markdown).
    pub doc: &'static str,
    pub inputs: &'static [Port],
    pub variadic: Option<Variadic>,
    pub outputs: &'static [Output],
    /// Ray-traced services the node asks the context for.
    pub services: &'static [Service],
    /// Reads the shading context (so it is never constant-folded).
    pub context: bool,
    pub build: BuildFn,
}

impl std::fmt::Debug for NodeDef {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "NodeDef({})", self.name)
    }
}

/// Node definitions are unique statics: two are the same node when their names agree.
impl PartialEq for NodeDef {
    fn eq(&self, other: &NodeDef) -> bool {
        self.name == other.name
    }
}

impl NodeDef {
    pub fn output(&self, name: &str) -> Option<usize> {
        self.outputs.iter().position(|o| o.name == name)
    }

    pub fn input(&self, name: &str) -> Option<usize> {
        self.inputs.iter().position(|p| p.name == name)
    }

    /// Whether the node's value depends only on its inputs.
    pub fn is_pure(&self) -> bool {
        !self.context && self.services.is_empty()
    }
}

/// The names enum port `port` of node `node` takes, in order (a fixed port or a field of its
/// entries); empty when there is no such enum port.
pub fn choices(node: &str, port: &str) -> &'static [&'static str] {
    let Some(def) = find(node) else {
        return &[];
    };
    let fields = def.variadic.map_or(&[][..], |v| v.fields);
    match def.inputs.iter().chain(fields).find(|p| p.name == port) {
        Some(Port {
            ty: PortType::Enum(names),
            ..
        }) => names,
        _ => &[],
    }
}

/// Declares each node file as a module and lists its node definitions in [`ALL`], in
/// reference order: one line per file, `file: [STATICS],`.
macro_rules! nodes {
    ($($(#[$meta:meta])* $file:ident: [$($def:ident),* $(,)?],)*) => {
        $($(#[$meta])* pub mod $file;)*

        /// Every node, in reference order. The single list the rest of the program reads.
        pub static ALL: &[&NodeDef] = &[$($(&$file::$def,)*)*];
    };
}

nodes! {
    /// Operators and math.
    math: [
        ADD, SUB, MUL, DIV, NEG, LT, LE, GT, GE, EQ, NE, AND, OR, NOT, MIN, MAX, ABS, FLOOR,
        FRACT, SQRT, POW, MOD, SIN, COS,
    ],
    /// Values and interpolation.
    lerp: [LERP],
    clamp: [CLAMP, SATURATE],
    smoothstep: [SMOOTHSTEP],
    remap: [REMAP],
    constructors: [RGB, VEC2, VEC3, CONSTANT],
    split: [SPLIT, SPLIT_VEC3, SPLIT_VEC2],
    luma: [LUMA],
    srgb: [SRGB_TO_LINEAR, LINEAR_TO_SRGB],
    gamma: [GAMMA],
    /// The shading context and its ray-traced services.
    luminance: [LUMINANCE],
    shadow: [SHADOW],
    ao: [AO],
    reflect: [REFLECT],
    outline: [OUTLINE],
    strokes: [STROKES],
    border: [BORDER],
    specular: [SPECULAR],
    light_direction: [LIGHT_DIRECTION],
    material_normal: [MATERIAL_NORMAL],
    material_occlusion: [MATERIAL_OCCLUSION],
    emissive: [EMISSIVE],
    metallic_roughness: [METALLIC_ROUGHNESS],
    geom: [
        FACING_RATIO, UV, UV1, NORMAL, POSITION, POBJECT, NOBJECT, VIEW, DEPTH, PIXEL, TIME,
        FRAME, OBJECT_ID, VERTEX_COLOR, BASE_COLOR,
    ],
    /// Ramps and Barycentric bases.
    ramp: [RAMP],
    uv_ramp: [UV_RAMP],
    bezier: [BEZIER],
    bspline: [BSPLINE],
    nlinear: [BILINEAR, NLINEAR],
    chain: [CHAIN],
    /// The texture library.
    image: [IMAGE],
    triplanar: [TRIPLANAR],
    place3d: [PLACE3D],
    projection: [PROJECTION],
    sampler_info: [SAMPLER_INFO],
    layered: [LAYERED_TEXTURE],
    place2d: [PLACE2D],
    place2d_mx: [PLACE2D_MX],
    noise: [NOISE],
    hsv: [RGB_TO_HSV, HSV_TO_RGB, HSV_ADJUST],
}

/// The registry: lookup by name or alias.
pub fn registry() -> &'static [&'static NodeDef] {
    ALL
}

pub fn find(name: &str) -> Option<&'static NodeDef> {
    ALL.iter()
        .copied()
        .find(|d| d.name == name || d.aliases.contains(&name))
}

/// The registered names closest to `name` (for "did you mean" hints).
pub fn suggest(name: &str) -> Option<&'static str> {
    closest(
        name,
        ALL.iter()
            .flat_map(|d| std::iter::once(d.name).chain(d.aliases.iter().copied())),
    )
}

/// The candidate closest to `name` by edit distance, if close enough to be a likely typo.
pub fn closest<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let lower = name.to_ascii_lowercase();
    let chars = name.chars().count();
    candidates
        .into_iter()
        // The distance is at least the length difference: skip hopeless candidates unmeasured
        // (a million-character name would otherwise cost seconds per candidate).
        .filter(|c| chars.abs_diff(c.chars().count()) <= (c.len().max(name.len()) / 3).max(1))
        .map(|c| (edit_distance(&lower, &c.to_ascii_lowercase()), c))
        .filter(|&(d, c)| d <= (c.len().max(name.len()) / 3).max(1))
        .min_by_key(|&(d, _)| d)
        .map(|(_, c)| c)
}

/// Edit distance over characters where swapping two neighbours counts as one edit
/// (optimal string alignment), so `rmap` is one typo away from `ramp`.
pub fn edit_distance(a: &str, b: &str) -> usize {
    strsim::osa_distance(a, b)
}

#[cfg(test)]
pub(crate) mod testing;

/// Evaluates one node on constant inputs: constant folding, and unit tests of single nodes.
/// `inputs` follows the flattened port order.
pub fn evaluate(
    def: &NodeDef,
    inputs: &[Value],
    entries: usize,
    generic: Type,
    ctx: &dyn crate::eval::ShadingContext,
) -> Result<Vec<glam::Vec4>, BuildError> {
    evaluate_in(def, inputs, entries, generic, ctx, BuildEnv::unrestricted())
}

/// [`evaluate`] with textures loaded through `env`.
pub fn evaluate_in(
    def: &NodeDef,
    inputs: &[Value],
    entries: usize,
    generic: Type,
    ctx: &dyn crate::eval::ShadingContext,
    env: &BuildEnv,
) -> Result<Vec<glam::Vec4>, BuildError> {
    let consts: Vec<Option<Value>> = inputs.iter().cloned().map(Some).collect();
    let types: Vec<Type> = inputs.iter().map(Value::ty).collect();
    let regs: Vec<glam::Vec4> = inputs
        .iter()
        .map(|v| v.to_register().unwrap_or(glam::Vec4::ZERO))
        .collect();
    let args = BuildArgs {
        consts: &consts,
        entries,
        types: &types,
        generic,
        env,
    };
    run_once(def, &args, &regs, ctx)
}

/// Builds `def`'s kernel from `args` and runs it once on input registers `regs` (one per
/// input, flattened order); returns the output registers.
pub fn run_once(
    def: &NodeDef,
    args: &BuildArgs,
    regs: &[glam::Vec4],
    ctx: &dyn crate::eval::ShadingContext,
) -> Result<Vec<glam::Vec4>, BuildError> {
    use crate::eval::{Arg, Code, Frame, NO_BLOCK};
    let kernel = (def.build)(args)?;
    let mut file = regs.to_vec();
    let out = file.len();
    file.resize(out + def.outputs.len(), glam::Vec4::ZERO);
    let inputs: Vec<Arg> = (0..regs.len() as u32)
        .map(|reg| Arg {
            reg,
            block: NO_BLOCK,
        })
        .collect();
    kernel.eval(&mut Frame::new(Code::EMPTY, &mut file, ctx, &inputs, out));
    Ok(file[out..].to_vec())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn choices_read_enum_ports_and_entry_fields_from_the_registry() {
        assert_eq!(choices("uvRamp", "type")[7], "fourCorner");
        assert_eq!(choices("layeredTexture", "mode")[6], "multiply");
        assert_eq!(choices("ramp", "interpolation")[..2], ["none", "linear"]);
        assert!(choices("ramp", "position").is_empty());
        assert!(choices("noSuchNode", "type").is_empty());
    }

    #[test]
    fn names_are_unique() {
        let mut seen = std::collections::HashSet::new();
        for d in ALL {
            for n in std::iter::once(d.name).chain(d.aliases.iter().copied()) {
                assert!(seen.insert(n), "duplicate node name {n}");
            }
        }
    }

    #[test]
    fn every_node_is_documented() {
        for d in ALL {
            assert!(
                !d.summary.is_empty() && !d.doc.is_empty(),
                "{} lacks docs",
                d.name
            );
            for p in d.inputs {
                assert!(!p.doc.is_empty(), "{}.{} lacks a doc", d.name, p.name);
            }
        }
    }

    #[test]
    fn typo_hints() {
        assert_eq!(closest("rmap", ["ramp", "lerp", "bezier"]), Some("ramp"));
        assert_eq!(closest("zzzzzz", ["ramp", "lerp"]), None);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("rmap", "ramp"), 1);
        assert_eq!(edit_distance("ca", "abc"), 3);
        assert_eq!(edit_distance("", "lerp"), 4);
    }
}
