//! The bottom layer: pure numerics every other module may use and that import nothing of
//! the crate — sRGB transfer and Maya luminance ([`color`]), seeded lattice noise ([`noise`]),
//! and the lighting terms behind the ray-traced shading services ([`shading`]).

mod color;
mod noise;
mod shading;

pub use color::{
    hsv_to_rgb, linear_to_srgb, lum_maya, rgb_to_hsv, srgb_byte_to_linear, srgb_to_linear,
};
pub use noise::{
    fbm2, fbm2_periodic, perlin2, perlin2_periodic, value2, value2_periodic, value3, NoiseBasis,
};
pub(crate) use noise::{hash2, rand01, unit};
pub use shading::{specular_term, surface_luminance, IncidentLight, SpecularModel};
