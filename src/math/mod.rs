//! The bottom layer: pure numerics every other module may use and that import nothing of
//! the crate — sRGB transfer and Maya luminance ([`color`]), seeded lattice noise ([`noise`]),
//! and the lighting terms behind the ray-traced shading services ([`shading`]).

pub mod color;
pub mod noise;
pub mod shading;
