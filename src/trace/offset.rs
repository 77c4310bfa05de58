//! Self-intersection-safe origins for secondary rays.

use glam::Vec3;

/// Moves a surface point `p` off its triangle along the geometric normal `ng`, so that a ray
/// started there towards the side `ng` points to does not hit the same surface again.
///
/// Wachter & Binder, "A Fast and Robust Method for Avoiding Self-Intersection", Ray Tracing
/// Gems ch. 6: the offset is a fixed number of ULPs of each coordinate (so it scales with the
/// magnitude of `p`, the size of the rounding error of the hit point) and a fixed small
/// distance near the origin where ULPs vanish. Flip `ng` to the side the new ray leaves
/// towards (e.g. `-ng` for transmission). `ng` need not be normalised; a zero `ng` returns `p`.
pub fn offset_origin(p: Vec3, ng: Vec3) -> Vec3 {
    const ORIGIN: f32 = 1.0 / 32.0;
    const FLOAT_SCALE: f32 = 1.0 / 65536.0;
    const INT_SCALE: f32 = 256.0;
    let n = ng.normalize_or_zero();
    let offset_axis = |p: f32, n: f32| -> f32 {
        if p.abs() < ORIGIN {
            return p + FLOAT_SCALE * n;
        }
        let ulps = (INT_SCALE * n) as i32;
        // Stepping the bit pattern moves away from zero for positive p; flip for negative p
        // so the step always follows the sign of n.
        let step = if p < 0.0 { -ulps } else { ulps };
        f32::from_bits((p.to_bits() as i32).wrapping_add(step) as u32)
    };
    Vec3::new(
        offset_axis(p.x, n.x),
        offset_axis(p.y, n.y),
        offset_axis(p.z, n.z),
    )
}

/// The shadow-ray origin of a hit on a triangle with smooth vertex normals: the hit point
/// moved off the flat triangle onto the curved surface the normals describe, so that the lit
/// side of a coarse mesh does not shadow itself along the facets ("the shadow terminator
/// problem").
///
/// Hanika, "Hacking the Shadow Terminator", Ray Tracing Gems II ch. 4: for each corner `i`,
/// project `p` onto the tangent plane of corner `i` (through `corners[i]`, normal
/// `normals[i]`) if `p` lies below that plane, and blend the three projections with the
/// barycentrics `bary` of `p`. Above every plane (a saddle or a flat triangle) `p` stays put.
/// The normals are turned to the side of `ng` (the face-forwarded geometric normal, the side
/// the ray leaves from), so the point moves out of the surface on the side that is shaded.
/// Pass the result to [`offset_origin`] for the rounding error of the hit point.
pub fn curved_origin(
    p: Vec3,
    corners: [Vec3; 3],
    normals: [Vec3; 3],
    bary: [f32; 3],
    ng: Vec3,
) -> Vec3 {
    let mut shift = Vec3::ZERO;
    for i in 0..3 {
        let n = normals[i].normalize_or_zero();
        let n = if n.dot(ng) < 0.0 { -n } else { n };
        let below = (p - corners[i]).dot(n).min(0.0);
        shift -= bary[i] * below * n;
    }
    p + shift
}
