//! The generators' noise is the core's seeded lattice noise ([`crate::math`]), one
//! implementation for textures made offline and the `noise` node.

pub use crate::math::{
    fbm2, fbm2_periodic, perlin2, perlin2_periodic, value2, value2_periodic, value3, NoiseBasis,
};
pub(crate) use crate::math::{hash2, rand01};
