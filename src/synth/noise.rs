//! The generators' noise is the core's seeded lattice noise ([`crate::math::noise`]), one
//! implementation for textures made offline and the `noise` node.

pub use crate::math::noise::*;
