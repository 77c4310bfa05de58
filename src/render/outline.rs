//! Ray-traced feature lines after Choudhury & Parker, "Ray Tracing NPR-Style Feature Lines"
//! (NPAR 2009): a small stencil of probe rays around each ray, offset by the ray's pixel
//! differentials, so lines keep their width in pixels at any resolution and also appear in
//! reflections. A sample is on a line when a probe sees something else: nothing (silhouette),
//! another object (boundary), a surface off the sample's tangent plane (self-silhouette) or a
//! normal turned by more than the crease angle (crease).

use glam::Vec3;

use super::camera::RayDiff;
use crate::trace::sin_cos_quarter;

/// Probe rays per sample; the stencil is rotated per sample, so a pixel's samples together
/// cover more directions.
pub const PROBES: u32 = 4;
const _: () = assert!(PROBES == 4, "`probes` builds four quarter turns");

/// The line width background samples use (the `outline` node's default, in pixels).
pub const DEFAULT_WIDTH: f32 = 1.5;

/// Probe distance in pixels for a line `width` pixels wide. Four probes a quarter turn apart
/// reach at least `radius / sqrt(2)` across any edge, so `radius = width / sqrt(2)` finds
/// every edge within `width / 2` on both sides: a line `width` pixels wide.
pub fn stencil_radius(width: f32) -> f32 {
    width * std::f32::consts::FRAC_1_SQRT_2
}

/// Probe distance of a pixel-centre stencil that sees what any sample's stencil of `radius`
/// would: samples lie within half a pixel diagonal of the centre.
pub fn gate_radius(radius: f32) -> f32 {
    radius + std::f32::consts::FRAC_1_SQRT_2
}

/// Random-number dimension of the stencil rotation (shared with the shading context's).
pub const SPIN_DIMENSION: u32 = 4 << 16;

/// Normals closer than this cosine (about 45 degrees) are on the same side of a crease.
pub const CREASE_COS: f32 = 0.7;

/// Relative depth jump (against the tangent-plane prediction) that marks a self-silhouette.
pub const DEPTH_JUMP: f32 = 0.05;

/// The sample the probes are compared against.
pub struct Centre {
    pub object: u32,
    pub p: Vec3,
    /// Face-forwarded unit shading normal.
    pub n: Vec3,
    /// Face-forwarded unit geometric normal.
    pub ng: Vec3,
}

/// What a probe ray found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProbeHit {
    pub t: f32,
    pub object: u32,
    /// Unit shading normal, face-forwarded against the probe.
    pub n: Vec3,
}

/// The probe rays around `ray`: [`PROBES`] directions at `radius` pixels, a quarter turn
/// apart, the first at `spin` (in `[0, 1)`) of a quarter turn. Only the first direction
/// needs a sine and cosine (a polynomial about the eighth turn: the same bits on every CPU,
/// where a libm's `sinf` may differ); the others are exact quarter turns of it.
pub fn probes(ray: &RayDiff, radius: f32, spin: f32) -> impl Iterator<Item = (Vec3, Vec3)> + '_ {
    use std::f32::consts::{FRAC_1_SQRT_2, FRAC_PI_2, FRAC_PI_4};
    let (s, c) = sin_cos_quarter(FRAC_PI_2 * spin - FRAC_PI_4);
    // cos and sin of x + pi/4.
    let (c, s) = ((c - s) * FRAC_1_SQRT_2, (c + s) * FRAC_1_SQRT_2);
    [(c, s), (-s, c), (-c, -s), (s, -c)]
        .into_iter()
        .map(move |(x, y)| ray.shifted(radius * x, radius * y))
}

/// Whether the probe from `o` along unit `d` sees a feature line against `centre`.
pub fn differs(centre: &Centre, o: Vec3, d: Vec3, hit: Option<&ProbeHit>) -> bool {
    let Some(h) = hit else { return true };
    if h.object != centre.object {
        return true;
    }
    if h.n.dot(centre.n) < CREASE_COS {
        return true;
    }
    // Where the probe would meet the centre's tangent plane if the surface were flat there.
    let denom = d.dot(centre.ng);
    if denom.abs() < 1e-8 {
        return true;
    }
    let t_plane = (centre.p - o).dot(centre.ng) / denom;
    t_plane.is_nan() || t_plane <= 0.0 || (h.t - t_plane).abs() > DEPTH_JUMP * t_plane
}

#[cfg(test)]
mod tests {
    use super::*;

    fn centre() -> Centre {
        Centre {
            object: 1,
            p: Vec3::ZERO,
            n: Vec3::Z,
            ng: Vec3::Z,
        }
    }

    const O: Vec3 = Vec3::new(0.1, 0.0, 5.0);
    const D: Vec3 = Vec3::NEG_Z;

    #[test]
    fn same_flat_surface_is_no_line() {
        let h = ProbeHit {
            t: 5.0,
            object: 1,
            n: Vec3::Z,
        };
        assert!(!differs(&centre(), O, D, Some(&h)));
    }

    #[test]
    fn miss_other_object_crease_and_depth_jump_are_lines() {
        assert!(differs(&centre(), O, D, None));
        let other = ProbeHit {
            t: 5.0,
            object: 2,
            n: Vec3::Z,
        };
        assert!(differs(&centre(), O, D, Some(&other)));
        let crease = ProbeHit {
            t: 5.0,
            object: 1,
            n: Vec3::X,
        };
        assert!(differs(&centre(), O, D, Some(&crease)));
        let behind = ProbeHit {
            t: 6.0,
            object: 1,
            n: Vec3::Z,
        };
        assert!(differs(&centre(), O, D, Some(&behind)));
    }

    #[test]
    fn stencil_has_the_radius_in_pixels() {
        let ray = RayDiff {
            origin: Vec3::ZERO,
            dir: D,
            dodx: Vec3::X,
            dody: -Vec3::Y,
            dddx: Vec3::ZERO,
            dddy: Vec3::ZERO,
        };
        let offsets: Vec<Vec3> = probes(&ray, 0.75, 0.3).map(|(o, _)| o).collect();
        assert_eq!(offsets.len(), PROBES as usize);
        for (o, d) in probes(&ray, 0.75, 0.3) {
            assert!((o.length() - 0.75).abs() < 1e-5);
            assert_eq!(d, D);
        }
        // The first probe at 0.3 quarter turns (raster y is down: dody = -Y), each next one
        // an exact quarter turn on.
        let a = std::f32::consts::FRAC_PI_2 * 0.3;
        assert!((offsets[0] - 0.75 * Vec3::new(a.cos(), -a.sin(), 0.0)).length() < 1e-6);
        for k in 1..offsets.len() {
            let (p, q) = (offsets[k - 1], offsets[k]);
            assert_eq!(q, Vec3::new(p.y, -p.x, 0.0), "probe {k}");
        }
    }
}
