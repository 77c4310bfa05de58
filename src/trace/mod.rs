//! Ray queries over world-space triangles: our own eight-boxes-per-node layout with triangles
//! stored in leaf order as 4-wide packs, built by a parallel binned SAH (or from an obvhs
//! binary tree), traversed with the widest SIMD the CPU has (chosen at run time, see
//! [`Isa`]).
//!
//! Entry points: [`Accel::build`], [`Accel::refit`] (same triangles, moved vertices),
//! [`Accel::closest`], [`Accel::occluded`] (early exit, for shadow and AO rays), their
//! packet forms for a few rays traced together, [`offset_origin`] for every secondary ray,
//! and the [`sampling`] functions for deterministic random numbers and sample warps.

mod aabb;
mod accel;
mod build;
mod bvh;
#[cfg(feature = "compare")]
mod collapse;
mod isa;
mod offset;
#[cfg(feature = "compare")]
mod packet;
mod refit;
mod sampling;
mod traverse;
mod triangle;

pub use accel::{Accel, BuildPreset};
pub use isa::Isa;
pub use offset::{curved_origin, offset_origin};
pub use sampling::{
    concentric_disk, cosine_hemisphere, disk_point, hash_rand, hash_rand_lanes, hash_rand_pixels,
    lift, lift_lanes, orthonormal_basis, sin_cos_quarter, vectorised, CosineHemisphere, LaneDraws,
    Strata, LANES,
};

use glam::Vec3;

/// A ray segment: points `origin + t * dir` for `t` in `[tmin, tmax)`. `dir` need not be
/// normalised; `t` is measured in units of `dir`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    pub origin: Vec3,
    pub dir: Vec3,
    pub tmin: f32,
    pub tmax: f32,
}

impl Ray {
    /// A ray from `origin` along `dir` over `[0, inf)`.
    pub fn new(origin: Vec3, dir: Vec3) -> Self {
        Self {
            origin,
            dir,
            tmin: 0.0,
            tmax: f32::INFINITY,
        }
    }

    /// The point at parameter `t`.
    pub fn at(&self, t: f32) -> Vec3 {
        self.origin + self.dir * t
    }
}

/// The closest intersection found along a ray.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Ray parameter of the hit point.
    pub t: f32,
    /// Index into the ORIGINAL `triangles` slice given to [`Accel::build`].
    pub triangle: u32,
    /// Barycentric weight of the triangle's vertex 1.
    pub u: f32,
    /// Barycentric weight of the triangle's vertex 2 (vertex 0 has `1 - u - v`).
    pub v: f32,
}

#[cfg(test)]
mod agreement;
#[cfg(test)]
mod tests;
