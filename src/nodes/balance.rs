//! The texture2d colour balance (NODES.md §2.6, appleseed `maya_colorBalance` order) every
//! colour texture ends with: its ports, as composable groups ([`BalancePorts`] for the ramps,
//! [`FileBalancePorts`] for file textures, which add Maya's `exposure`), and the math
//! ([`Balance`], [`FileBalance`]).

use super::ports::ports;
use super::{BuildArgs, BuildError, Default, Port, PortType};
use crate::eval::Frame;
use crate::math::lum_maya;
use crate::types::Type;
use glam::{Vec3, Vec4};

const F: PortType = PortType::Fixed(Type::Float);
const C: PortType = PortType::Fixed(Type::Color);
const B: PortType = PortType::Fixed(Type::Bool);

const COLOR_GAIN: Port = Port::new(
    "colorGain",
    C,
    Default::Color(1.0, 1.0, 1.0),
    "multiplies the colour (after invert)",
);
const COLOR_OFFSET: Port = Port::new(
    "colorOffset",
    C,
    Default::Color(0.0, 0.0, 0.0),
    "added to the colour after the gain",
);
const ALPHA_GAIN: Port = Port::new("alphaGain", F, Default::Float(1.0), "multiplies the alpha");
const ALPHA_OFFSET: Port = Port::new(
    "alphaOffset",
    F,
    Default::Float(0.0),
    "added to the alpha after the gain",
);
const INVERT: Port = Port::new(
    "invert",
    B,
    Default::Bool(false),
    "use 1 - colour and 1 - alpha",
)
.constant();
const RAMP_ALPHA_IS_LUMINANCE: Port = Port::new(
    "alphaIsLuminance",
    B,
    Default::Bool(true),
    "alpha = lumMaya(colour) (else 1: a ramp has no alpha of its own)",
)
.constant();

const FILE_ALPHA_IS_LUMINANCE: Port = Port::new(
    "alphaIsLuminance",
    B,
    Default::Bool(false),
    "alpha = lumMaya(colour) instead of the file's alpha",
)
.constant();

ports! {
    /// The colour balance of a ramp (no alpha of its own, so `alphaIsLuminance` defaults on).
    pub(crate) struct BalancePorts {
        COLOR_GAIN = COLOR_GAIN,
        COLOR_OFFSET = COLOR_OFFSET,
        ALPHA_GAIN = ALPHA_GAIN,
        ALPHA_OFFSET = ALPHA_OFFSET,
        INVERT = INVERT,
        ALPHA_IS_LUMINANCE = RAMP_ALPHA_IS_LUMINANCE,
    }
}

ports! {
    /// The colour balance of a file texture: the ramp's ports (`alphaIsLuminance` off), then
    /// Maya's `exposure`.
    pub(crate) struct FileBalancePorts {
        COLOR_GAIN = COLOR_GAIN,
        COLOR_OFFSET = COLOR_OFFSET,
        ALPHA_GAIN = ALPHA_GAIN,
        ALPHA_OFFSET = ALPHA_OFFSET,
        INVERT = INVERT,
        ALPHA_IS_LUMINANCE = FILE_ALPHA_IS_LUMINANCE,
        EXPOSURE = Port::new(
            "exposure",
            F,
            Default::Float(0.0),
            "stops: the texel colour is multiplied by 2^exposure before the colour balance",
        ),
    }
}

// [`Balance`] reads both groups through the ramp's indices.
const _: () = assert!(
    FileBalancePorts::COLOR_GAIN == BalancePorts::COLOR_GAIN
        && FileBalancePorts::COLOR_OFFSET == BalancePorts::COLOR_OFFSET
        && FileBalancePorts::ALPHA_GAIN == BalancePorts::ALPHA_GAIN
        && FileBalancePorts::ALPHA_OFFSET == BalancePorts::ALPHA_OFFSET
        && FileBalancePorts::INVERT == BalancePorts::INVERT
        && FileBalancePorts::ALPHA_IS_LUMINANCE == BalancePorts::ALPHA_IS_LUMINANCE
);

/// Texture2d colour balance (NODES.md §2.6) over the [`BalancePorts`] (or the first six
/// [`FileBalancePorts`]) starting at input `first`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Balance {
    pub(crate) first: usize,
    invert: bool,
    alpha_is_luminance: bool,
}

impl Balance {
    /// `alpha_is_luminance` is the switch's default (on for ramps, which have no alpha of
    /// their own; off for file textures).
    pub(crate) fn build(
        args: &BuildArgs,
        first: usize,
        alpha_is_luminance: bool,
    ) -> Result<Balance, BuildError> {
        let switch = |i: usize, default: bool| match args.consts[i] {
            None => Ok(default),
            Some(_) => args
                .bool(i)
                .ok_or_else(|| BuildError::at(i, "expected a constant true or false")),
        };
        Ok(Balance {
            first,
            invert: switch(first + BalancePorts::INVERT, false)?,
            alpha_is_luminance: switch(
                first + BalancePorts::ALPHA_IS_LUMINANCE,
                alpha_is_luminance,
            )?,
        })
    }

    /// The balanced colour and alpha of a looked-up colour and alpha.
    #[inline]
    pub(crate) fn apply(&self, f: &mut Frame<'_>, c: Vec3, a: f32) -> (Vec3, f32) {
        let (mut c, mut a) = (c, a);
        if self.invert {
            c = Vec3::ONE - c;
            a = 1.0 - a;
        }
        if self.alpha_is_luminance {
            a = lum_maya(c);
        }
        let gain = f.color(self.first + BalancePorts::COLOR_GAIN);
        let offset = f.color(self.first + BalancePorts::COLOR_OFFSET);
        let alpha_gain = f.float(self.first + BalancePorts::ALPHA_GAIN);
        let alpha_offset = f.float(self.first + BalancePorts::ALPHA_OFFSET);
        (c * gain + offset, a * alpha_gain + alpha_offset)
    }
}

/// Texture2d colour balance of a file texel: Maya's `exposure` (`C * 2^exposure`), then the
/// ramp's balance, over the [`FileBalancePorts`] starting at input `first`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct FileBalance(Balance);

impl FileBalance {
    pub(crate) fn build(args: &BuildArgs, first: usize) -> Result<FileBalance, BuildError> {
        Balance::build(args, first, false).map(FileBalance)
    }

    /// The balanced colour and alpha of a texel.
    #[inline]
    pub(crate) fn apply(&self, f: &mut Frame<'_>, texel: Vec4) -> (Vec3, f32) {
        let exposure = f.float(self.0.first + FileBalancePorts::EXPOSURE);
        let c = if exposure != 0.0 {
            texel.truncate() * exposure.exp2()
        } else {
            texel.truncate()
        };
        self.0.apply(f, c, texel.w)
    }
}
