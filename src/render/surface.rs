//! Surface reconstruction: the shading data of a ray hit (interpolated attributes, ray
//! differentials transferred to the hit, uv footprints, the material's base colour).

use glam::{Mat3, Vec2, Vec3, Vec4};

use crate::eval::Geom;
use crate::trace::{curved_origin, offset_origin, Hit};

use super::camera::RayDiff;
use super::renderer::Renderer;
use super::textures::Uvs;

/// Where a hit's shadow rays start.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ShadowOrigin {
    /// The hit moved onto the smooth surface of its vertex normals, then off it by the
    /// rounding error.
    pub origin: Vec3,
    /// The smooth surface lies above the flat triangle here: a light below the triangle's
    /// plane may still be seen from it.
    pub lifted: bool,
}

impl Renderer<'_> {
    /// The hit's shading data, its surface derivatives per pixel, and the origin of its
    /// shadow rays (on the curved surface the vertex normals describe, see [`curved_origin`]).
    // Inlined into its one caller so the `Geom` is built where the shading context keeps it,
    // not copied there (a memmove of the whole record per hit, 2-3 % of the bench frame).
    #[inline(always)]
    pub(super) fn surface(
        &self,
        ray: &RayDiff,
        hit: &Hit,
        raster: (u32, u32),
    ) -> (Geom, (Vec3, Vec3), ShadowOrigin) {
        let f = &self.frame;
        let tri = hit.triangle as usize;
        let [i0, i1, i2] = f.triangles[tri].map(|i| i as usize);
        let (u, v) = (hit.u, hit.v);
        let w = 1.0 - u - v;
        let lerp3 = |a: &[Vec3]| a[i0] * w + a[i1] * u + a[i2] * v;
        let lerp2 = |a: &[Vec2]| a[i0] * w + a[i1] * u + a[i2] * v;
        let (p0, p1, p2) = (f.positions[i0], f.positions[i1], f.positions[i2]);
        let (e1, e2) = (p1 - p0, p2 - p0);
        let mut ng = e1.cross(e2).normalize_or(Vec3::Z);
        let mut n = lerp3(&f.normals).normalize_or(ng);
        let mut n_object = lerp3(&f.normals_object).normalize_or(Vec3::Z);
        let flipped = ng.dot(ray.dir) > 0.0;
        if flipped {
            ng = -ng;
            n = -n;
            n_object = -n_object;
        }
        let p = p0 * w + p1 * u + p2 * v;
        let normals = [f.normals[i0], f.normals[i1], f.normals[i2]];
        let curved = curved_origin(p, [p0, p1, p2], normals, [w, u, v], ng);
        let shadow = ShadowOrigin {
            origin: offset_origin(curved, ng),
            lifted: curved != p,
        };
        let view = -ray.dir;
        // Ray differentials transferred to the hit plane (Igehy 1999).
        let transfer = |dod: Vec3, ddd: Vec3| {
            let dp = dod + ddd * hit.t;
            let denom = ray.dir.dot(ng);
            let dt = if denom.abs() > 1e-12 {
                -dp.dot(ng) / denom
            } else {
                0.0
            };
            dp + ray.dir * dt
        };
        let dpdx = transfer(ray.dodx, ray.dddx);
        let dpdy = transfer(ray.dody, ray.dddy);
        // Barycentric derivatives.
        let bary = edge_weights(e1, e2);
        let (bx, by) = (bary(dpdx), bary(dpdy));
        let footprint_of = |uv: &[Vec2]| {
            let (d1, d2) = (uv[i1] - uv[i0], uv[i2] - uv[i0]);
            let dx = d1 * bx.0 + d2 * bx.1;
            let dy = d1 * by.0 + d2 * by.1;
            dx.abs().max(dy.abs())
        };
        let uv = lerp2(&f.uv0);
        let uv1 = lerp2(&f.uv1);
        let uv_footprint = footprint_of(&f.uv0);
        let object = f.triangle_object[tri];
        let material = f.objects[object as usize].material;
        let uvs = Uvs {
            uv0: uv,
            footprint0: uv_footprint,
            uv1,
            footprint1: if self.textures.reads_uv1(material) {
                footprint_of(&f.uv1)
            } else {
                Vec2::ZERO
            },
        };
        let base_color = self.textures.base_color(material, &uvs);
        // Only objects whose graph asks for the normal map pay for it.
        if self.normal_mapped[object as usize] {
            let tangent = f.tangents[i0] * w + f.tangents[i1] * u + f.tangents[i2] * v;
            let side = if flipped { -1.0 } else { 1.0 };
            let mapped = self
                .textures
                .normal(material, &uvs)
                .map(|t| perturb(side * n, tangent, t));
            n = mapped.map_or(n, |m| side * m);
        }
        let c = &f.colors;
        let vertex_color = c[i0] * w + c[i1] * u + c[i2] * v;
        let (x, y) = raster;
        let geom = Geom {
            p,
            p_object: lerp3(&f.positions_object),
            n,
            ng,
            n_object,
            view,
            facing: n.dot(view).abs(),
            flipped,
            uv,
            uv_footprint,
            uv1,
            uv1_footprint: uvs.footprint1,
            footprint: dpdx.length().max(dpdy.length()),
            depth: hit.t,
            world_to_camera: self.camera.world_to_camera,
            pixel: Vec2::new(x as f32 + 0.5, self.settings.height as f32 - y as f32 - 0.5),
            time: f.time,
            frame: self.settings.frame_number,
            object_id: object,
            triangle: hit.triangle,
            vertex_color,
            base_color: if base_color.is_finite() {
                base_color
            } else {
                Vec4::ONE
            },
        };
        (geom, (dpdx, dpdy), shadow)
    }
}

impl Renderer<'_> {
    /// World direction `d` at a hit on triangle `tri` in the object's own space: its part
    /// along the triangle, written in the triangle's edges (which the object's transform,
    /// skinning included, carries exactly), and its part along the shading normal `n`, which
    /// becomes the object normal `n_object`.
    pub(super) fn to_object(&self, tri: u32, d: Vec3, n: Vec3, n_object: Vec3) -> Vec3 {
        let f = &self.frame;
        let [i0, i1, i2] = f.triangles[tri as usize].map(|i| i as usize);
        let p = &f.positions;
        let o = &f.positions_object;
        let (e1, e2) = (p[i1] - p[i0], p[i2] - p[i0]);
        let along = d - n * n.dot(d);
        let (a, b) = edge_weights(e1, e2)(along);
        (o[i1] - o[i0]) * a + (o[i2] - o[i0]) * b + n_object * n.dot(d)
    }
}

/// For a triangle of edges `e1`, `e2`: the `(a, b)` of `a e1 + b e2` nearest to a vector
/// (least squares); zeros for a degenerate triangle.
fn edge_weights(e1: Vec3, e2: Vec3) -> impl Fn(Vec3) -> (f32, f32) {
    let gram = Mat3::from_cols(
        Vec3::new(e1.dot(e1), e1.dot(e2), 0.0),
        Vec3::new(e1.dot(e2), e2.dot(e2), 0.0),
        Vec3::Z,
    );
    let inv = if gram.determinant().abs() > 1e-30 {
        gram.inverse()
    } else {
        Mat3::ZERO
    };
    move |v: Vec3| {
        let ab = inv * Vec3::new(e1.dot(v), e2.dot(v), 0.0);
        (ab.x, ab.y)
    }
}

/// The shading normal bent by a tangent-space normal `t` (glTF: `(2 texel - 1) * (scale,
/// scale, 1)`) in the frame of the unit normal `n` and the interpolated `tangent` (xyz along
/// +u, w the bitangent sign): `normalize(t.x T + t.y B + t.z N)` with `T` the tangent made
/// orthogonal to `n` and `B = w (N x T)`. A tangent parallel to `n` leaves `n` unchanged.
pub(super) fn perturb(n: Vec3, tangent: Vec4, t: Vec3) -> Vec3 {
    let along = tangent.truncate();
    let tt = (along - n * n.dot(along)).normalize_or_zero();
    if tt == Vec3::ZERO {
        return n;
    }
    let sign = if tangent.w < 0.0 { -1.0 } else { 1.0 };
    let b = n.cross(tt) * sign;
    (tt * t.x + b * t.y + n * t.z).normalize_or(n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edge_weights_recover_a_vector_in_the_plane() {
        let (e1, e2) = (Vec3::new(2.0, 0.0, 0.0), Vec3::new(1.0, 1.0, 0.0));
        // v = 0.5 e1 + 2 e2 = (3, 2, 0); the z part is out of the plane and ignored
        assert_eq!(edge_weights(e1, e2)(Vec3::new(3.0, 2.0, 5.0)), (0.5, 2.0));
        assert_eq!(edge_weights(e1, e1)(Vec3::X), (0.0, 0.0));
    }

    #[test]
    fn perturb_tilts_towards_the_tangent_and_bitangent() {
        // N = +Z, T = +X, w = 1 -> B = +Y. Map (1, 0, 1) -> (1, 0, 1)/sqrt 2; (0, -1, 1) with
        // w = -1 -> B = -Y -> (0, 1, 1)/sqrt 2; the flat map (0, 0, 1) keeps N.
        let h = std::f32::consts::FRAC_1_SQRT_2;
        let n = perturb(
            Vec3::Z,
            Vec4::new(1.0, 0.0, 0.0, 1.0),
            Vec3::new(1.0, 0.0, 1.0),
        );
        assert!((n - Vec3::new(h, 0.0, h)).length() < 1e-6);
        let n = perturb(
            Vec3::Z,
            Vec4::new(1.0, 0.0, 0.0, -1.0),
            Vec3::new(0.0, -1.0, 1.0),
        );
        assert!((n - Vec3::new(0.0, h, h)).length() < 1e-6);
        assert_eq!(
            perturb(Vec3::Z, Vec4::new(2.0, 0.0, 0.0, 1.0), Vec3::Z),
            Vec3::Z
        );
        // A tangent not orthogonal to N is made so first.
        let n = perturb(
            Vec3::Z,
            Vec4::new(1.0, 0.0, 5.0, 1.0),
            Vec3::new(1.0, 0.0, 1.0),
        );
        assert!((n - Vec3::new(h, 0.0, h)).length() < 1e-6);
    }
}
