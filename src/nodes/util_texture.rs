//! What the texture-sampling nodes (`image`, `triplanar`, `projection`) share: their constant
//! sampling options (colour space, filter, wrap, tiling), writing their results, and reading constant
//! vectors. Their colour balance is [`super::balance::FileBalance`].

use super::{BuildArgs, BuildError, Default, Port, PortType};
use crate::eval::Frame;
use crate::math::lum_maya;
use crate::texture::{ColorSpace, Filter, Tiling, Wrap};
use crate::types::{Type, Value};
use glam::Vec3;

pub(crate) const COLORSPACES: &[&str] = &["auto", "srgb", "linear"];
pub(crate) const FILTERS: &[&str] = &["nearest", "bilinear", "trilinear"];
pub(crate) const WRAPS: &[&str] = &["periodic", "clamp", "mirror", "constant"];
pub(crate) const TILINGS: &[&str] = &["repeat", "stochastic"];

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

pub(crate) const TILING: Port = Port::new(
    "tiling",
    PortType::Enum(TILINGS),
    Default::Enum("repeat"),
    "repeat (the image tiles as wrap says) or stochastic (randomly translated patches blended \
     so the histogram is kept: no visible repeat; needs periodic wrap)",
)
.constant();

pub(crate) const SEED: Port = Port::new(
    "seed",
    PortType::Fixed(Type::Int),
    Default::Int(0),
    "which stochastic layout (a constant whole number; only with tiling: stochastic)",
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

/// The tiling at constant port `tiling` with its seed at port `seed`; stochastic tiling needs
/// every `wrap` periodic (the patches are translated copies of a tiling image).
pub(crate) fn tiling(
    args: &BuildArgs,
    tiling: usize,
    seed: usize,
    wrap: &[(usize, Wrap)],
) -> Result<Tiling, BuildError> {
    match enum_name(args, tiling, "repeat") {
        "repeat" => Ok(Tiling::Repeat),
        "stochastic" => {
            if let Some(&(i, _)) = wrap.iter().find(|(_, w)| *w != Wrap::Periodic) {
                return Err(BuildError::at(
                    i,
                    "`tiling: stochastic` lays translated copies of a tiling image, so it needs \
                     periodic wrap",
                )
                .hint("leave the wrap out (periodic) or use tiling: repeat"));
            }
            let seed = match args.consts[seed] {
                None => 0,
                Some(_) => args
                    .int(seed)
                    .and_then(|s| u32::try_from(s).ok())
                    .ok_or_else(|| {
                        BuildError::at(seed, "`seed` must be a whole number from 0 to 4294967295")
                    })?,
            };
            Ok(Tiling::Stochastic { seed })
        }
        other => Err(bad_enum(tiling, "tiling", other, TILINGS)),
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
