//! What the texture-sampling nodes (`image`, `triplanar`, `projection`) share: their constant
//! sampling options (colour space, filter, wrap), the file colour balance of NODES.md §2.6
//! with Maya's `exposure`, and reading constant vectors.

use super::ramp::{lum_maya, ALPHA_GAIN, ALPHA_OFFSET, COLOR_GAIN, COLOR_OFFSET, INVERT};
use super::{BuildArgs, BuildError, Default, Port, PortType};
use crate::eval::Frame;
use crate::texture::{ColorSpace, Filter, Wrap};
use crate::types::{Type, Value};
use glam::{Vec3, Vec4};

pub(crate) const COLORSPACES: &[&str] = &["auto", "srgb", "linear"];
pub(crate) const FILTERS: &[&str] = &["nearest", "bilinear", "trilinear"];
pub(crate) const WRAPS: &[&str] = &["periodic", "clamp", "mirror", "constant"];

pub(crate) const COLORSPACE: Port = Port::new(
    "colorspace",
    PortType::Enum(COLORSPACES),
    Default::Enum("auto"),
    "how the file's colour is encoded: auto (sRGB for 8/16-bit PNG/JPEG, linear for EXR), \
     srgb, linear (data images)",
)
.constant();

pub(crate) const FILTER: Port = Port::new(
    "filter",
    PortType::Enum(FILTERS),
    Default::Enum("trilinear"),
    "nearest, bilinear (level 0) or trilinear (mip-mapped by the pixel footprint, so fine \
     hatching does not moire)",
)
.constant();

/// The `file` port every sampling node starts with: a texture, constant, required.
pub(crate) const fn file_port(doc: &'static str) -> Port {
    Port::new(
        "file",
        PortType::Fixed(Type::Texture),
        Default::Required,
        doc,
    )
    .constant()
}

pub(crate) const fn wrap_port(name: &'static str, doc: &'static str) -> Port {
    Port::new(name, PortType::Enum(WRAPS), Default::Enum("periodic"), doc).constant()
}

pub(crate) const DEFAULT_COLOR: Port = Port::new(
    "defaultColor",
    PortType::Fixed(Type::Color),
    Default::Color(0.5, 0.5, 0.5),
    "the colour where there is no image: non-finite uv (place2d's outside-the-frame marker), \
     constant wrap outside [0, 1]; its alpha is lumMaya(defaultColor)",
);

pub(crate) const ALPHA_IS_LUMINANCE: Port = Port::new(
    "alphaIsLuminance",
    PortType::Fixed(Type::Bool),
    Default::Bool(false),
    "alpha = lumMaya(colour) instead of the file's alpha",
)
.constant();

pub(crate) const EXPOSURE: Port = Port::new(
    "exposure",
    PortType::Fixed(Type::Float),
    Default::Float(0.0),
    "stops: the texel colour is multiplied by 2^exposure before the colour balance",
);

/// The seven colour-balance ports, in the order [`Balance::build`] expects them. Node files
/// list these after their own ports.
pub(crate) const BALANCE_PORTS: [Port; 7] = [
    COLOR_GAIN,
    COLOR_OFFSET,
    ALPHA_GAIN,
    ALPHA_OFFSET,
    INVERT,
    ALPHA_IS_LUMINANCE,
    EXPOSURE,
];

/// The enum name at constant port `i`, or `default` when the port was left out.
fn enum_name<'a>(args: &'a BuildArgs, i: usize, default: &'a str) -> &'a str {
    args.name(i).unwrap_or(default)
}

fn bad_enum(i: usize, what: &str, got: &str, names: &[&str]) -> BuildError {
    BuildError::at(i, format!("`{got}` is not a valid `{what}`"))
        .hint(format!("choose one of {}", names.join(", ")))
}

/// The colour space at constant port `i`.
pub(crate) fn colorspace(args: &BuildArgs, i: usize) -> Result<ColorSpace, BuildError> {
    match enum_name(args, i, "auto") {
        "auto" => Ok(ColorSpace::Auto),
        "srgb" => Ok(ColorSpace::Srgb),
        "linear" => Ok(ColorSpace::Linear),
        other => Err(bad_enum(i, "colorspace", other, COLORSPACES)),
    }
}

/// The filter at constant port `i`.
pub(crate) fn filter(args: &BuildArgs, i: usize) -> Result<Filter, BuildError> {
    match enum_name(args, i, "trilinear") {
        "nearest" => Ok(Filter::Nearest),
        "bilinear" => Ok(Filter::Bilinear),
        "trilinear" => Ok(Filter::Trilinear),
        other => Err(bad_enum(i, "filter", other, FILTERS)),
    }
}

/// The address mode at constant port `i`.
pub(crate) fn wrap(args: &BuildArgs, i: usize) -> Result<Wrap, BuildError> {
    match enum_name(args, i, "periodic") {
        "periodic" => Ok(Wrap::Periodic),
        "clamp" => Ok(Wrap::Clamp),
        "mirror" => Ok(Wrap::Mirror),
        "constant" => Ok(Wrap::Constant),
        other => Err(bad_enum(i, "wrap", other, WRAPS)),
    }
}

/// A constant vector at port `i` (a vec3, colour or broadcast number), or `default` when the
/// port was left out.
pub(crate) fn const_vec3(
    args: &BuildArgs,
    i: usize,
    what: &str,
    default: Vec3,
) -> Result<Vec3, BuildError> {
    let Some(v) = args.consts[i].as_ref() else {
        return Ok(default);
    };
    match v.coerce(Type::Vec3) {
        Some(Value::Vec3(v)) if v.is_finite() => Ok(v),
        Some(Value::Vec3(v)) => Err(BuildError::at(
            i,
            format!("`{what}` is {v}, but must be finite"),
        )),
        _ => Err(
            BuildError::at(i, format!("`{what}` must be a constant vec3"))
                .hint(format!("write e.g. `{what}: vec3(1, 1, 1)`")),
        ),
    }
}

/// Texture2d colour balance of a file texel: Maya's `exposure` (`C * 2^exposure`, port
/// `first + 6`), then the ramp's balance (NODES.md §2.6) over the seven [`BALANCE_PORTS`]
/// starting at input `first`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Balance(super::ramp::Balance);

impl Balance {
    pub(crate) fn build(args: &BuildArgs, first: usize) -> Result<Balance, BuildError> {
        super::ramp::Balance::build(args, first, false).map(Balance)
    }

    /// The balanced colour and alpha of a texel.
    #[inline]
    pub(crate) fn apply(&self, f: &mut Frame<'_>, texel: Vec4) -> (Vec3, f32) {
        let exposure = f.float(self.0.first + 6);
        let c = if exposure != 0.0 {
            texel.truncate() * exposure.exp2()
        } else {
            texel.truncate()
        };
        self.0.apply(f, c, texel.w)
    }
}

/// Writes the default colour of a lookup that found no image: `defaultColor` with alpha
/// lumMaya(defaultColor), without colour balance (as `uvRamp` does).
#[inline]
pub(crate) fn write_default(f: &mut Frame<'_>, default_port: usize) {
    let c = f.color(default_port);
    f.set_color(0, c);
    f.set_float(1, lum_maya(c));
}

/// Writes a colour and alpha to outputs 0 and 1.
#[inline]
pub(crate) fn write(f: &mut Frame<'_>, (c, a): (Vec3, f32)) {
    f.set_color(0, c);
    f.set_float(1, a);
}

#[cfg(test)]
pub(crate) mod test {
    //! Texture files and a runner for the texture nodes' unit tests.

    use crate::eval::{Arg, Frame, GivenContext, Program, ServiceSet, NO_BLOCK};
    use crate::io::{write_png8, PngLayout};
    use crate::nodes::{find, BuildArgs, BuildEnv, BuildError};
    use crate::types::{Type, Value};
    use glam::Vec4;
    use std::path::Path;

    /// Writes an RGBA PNG (row 0 at the top) and returns it as a texture value.
    pub fn png(dir: &Path, name: &str, w: u32, h: u32, rgba: &[[u8; 4]]) -> Value {
        let path = dir.join(name);
        let bytes: Vec<u8> = rgba.iter().flatten().copied().collect();
        write_png8(&path, w, h, PngLayout::Rgba, &bytes).expect("test png");
        Value::Texture(path.to_string_lossy().into_owned())
    }

    /// NODES.md §10's 2x2 image, rows top -> bottom `[A red, B green]`, `[C blue, D white]`;
    /// read it with `colorspace: linear` so the bytes 0/255 are exactly 0/1.
    pub fn abcd(dir: &Path) -> Value {
        png(
            dir,
            "abcd.png",
            2,
            2,
            &[
                [255, 0, 0, 255],
                [0, 255, 0, 255],
                [0, 0, 255, 255],
                [255, 255, 255, 255],
            ],
        )
    }

    /// One input of [`run`]: a constant (compile-time ports) or a raw register (so vec2
    /// footprints in zw can be set).
    pub enum In {
        V(Value),
        R(Vec4),
    }

    impl From<Value> for In {
        fn from(v: Value) -> In {
            In::V(v)
        }
    }

    /// Builds node `name` on `inputs` and runs it once in `ctx`.
    pub fn try_run(
        name: &str,
        inputs: Vec<In>,
        ctx: &GivenContext,
    ) -> Result<Vec<Vec4>, BuildError> {
        let def = find(name).unwrap_or_else(|| panic!("no node {name}"));
        let consts: Vec<Option<Value>> = inputs
            .iter()
            .map(|i| match i {
                In::V(v) => Some(v.clone()),
                In::R(_) => None,
            })
            .collect();
        let types: Vec<Type> = inputs
            .iter()
            .zip(def.inputs)
            .map(|(i, p)| match (i, p.ty) {
                (In::V(v), _) => v.ty(),
                (In::R(_), crate::nodes::PortType::Fixed(t)) => t,
                (In::R(_), _) => Type::Color,
            })
            .collect();
        let kernel = (def.build)(&BuildArgs {
            consts: &consts,
            entries: 0,
            types: &types,
            generic: Type::Float,
            env: BuildEnv::unrestricted(),
        })?;
        let mut regs: Vec<Vec4> = inputs
            .iter()
            .map(|i| match i {
                In::V(v) => v.to_register().unwrap_or(Vec4::ZERO),
                In::R(r) => *r,
            })
            .collect();
        let out = regs.len();
        regs.resize(out + def.outputs.len(), Vec4::ZERO);
        let args: Vec<Arg> = (0..inputs.len() as u32)
            .map(|reg| Arg {
                reg,
                block: NO_BLOCK,
            })
            .collect();
        let program = Program {
            instrs: Vec::new(),
            args: Vec::new(),
            blocks: Vec::new(),
            init: Vec::new(),
            outputs: Vec::new(),
            services: ServiceSet::default(),
        };
        kernel.eval(&mut Frame::new(&program, &mut regs, ctx, &args, out));
        Ok(regs[out..].to_vec())
    }

    #[track_caller]
    pub fn run(name: &str, inputs: Vec<In>, ctx: &GivenContext) -> Vec<Vec4> {
        try_run(name, inputs, ctx).unwrap_or_else(|e| panic!("{name}: {e:?}"))
    }

    /// Asserts two registers agree within `tol` in every lane.
    #[track_caller]
    pub fn close4(got: Vec4, want: Vec4, tol: f32) {
        assert!(
            (got - want).abs().max_element() <= tol,
            "expected {want}, got {got}"
        );
    }
}
