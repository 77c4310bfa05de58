//! Reading and validating the constant ports of context nodes (light indices, sample counts,
//! radii, widths), with errors that point at the argument.

use super::{BuildArgs, BuildError, Default, Port, PortType};
use crate::types::Type;

/// Most samples a node may ask for per hit: beyond this a render would crawl, and a typo
/// (`samples: 80000`) is more likely than intent.
pub const MAX_SAMPLES: i64 = 4096;

/// A whole number at constant port `i` called `what`.
fn whole(args: &BuildArgs, i: usize, what: &str) -> Result<i64, BuildError> {
    args.int(i).ok_or_else(|| {
        BuildError::at(i, format!("`{what}` must be a whole number"))
            .hint(format!("write e.g. `{what}: 8`"))
    })
}

/// The constant `light` port of the context nodes that read lights, read by [`light_index`].
pub const LIGHT_PORT: Port = Port::new(
    "light",
    PortType::Fixed(Type::Int),
    Default::Int(-1),
    "-1 for every light, else the index of one light",
)
.constant();

/// A light index: `-1` means every light (`None`), `0..` one light.
pub fn light_index(args: &BuildArgs, i: usize) -> Result<Option<u32>, BuildError> {
    let n = whole(args, i, "light")?;
    match n {
        -1 => Ok(None),
        0..=0xFFFF_FFFE => Ok(Some(n as u32)),
        _ => Err(BuildError::at(
            i,
            format!("`light` is {n}, but must be -1 (every light) or a light index >= 0"),
        )
        .hint("lights are numbered from 0 in scene order; -1 sums them all")),
    }
}

/// A sample count in `0..=MAX_SAMPLES`.
pub fn sample_count(args: &BuildArgs, i: usize) -> Result<u32, BuildError> {
    let n = whole(args, i, "samples")?;
    if (0..=MAX_SAMPLES).contains(&n) {
        Ok(n as u32)
    } else {
        Err(BuildError::at(
            i,
            format!("`samples` is {n}, but must be between 0 and {MAX_SAMPLES}"),
        )
        .hint("8 to 64 samples are typical; noise falls with the square root of the count"))
    }
}

/// A finite float at constant port `i`.
fn finite(args: &BuildArgs, i: usize, what: &str) -> Result<f32, BuildError> {
    match args.float(i) {
        Some(x) if x.is_finite() => Ok(x),
        Some(x) => Err(BuildError::at(
            i,
            format!("`{what}` is {x}, but must be finite"),
        )),
        None => Err(
            BuildError::at(i, format!("`{what}` must be a constant number"))
                .hint("it sets up the rays traced for this node, so it cannot vary per hit"),
        ),
    }
}

/// A finite float `> 0`.
pub fn positive(args: &BuildArgs, i: usize, what: &str) -> Result<f32, BuildError> {
    let x = finite(args, i, what)?;
    if x > 0.0 {
        Ok(x)
    } else {
        Err(BuildError::at(
            i,
            format!("`{what}` is {x}, but must be greater than 0"),
        ))
    }
}

/// A finite float `>= 0`.
pub fn non_negative(args: &BuildArgs, i: usize, what: &str) -> Result<f32, BuildError> {
    let x = finite(args, i, what)?;
    if x >= 0.0 {
        Ok(x)
    } else {
        Err(BuildError::at(
            i,
            format!("`{what}` is {x}, but must not be negative"),
        ))
    }
}
