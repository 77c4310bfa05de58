//! Tangent generation for normal maps: MikkTSpace (Mikkelsen 2008), the algorithm glTF 2.0
//! names for meshes without TANGENT, through `bevy_mikktspace` (a safe port that matches the
//! reference C implementation).
//!
//! Input uvs are shadetree's bottom-left ones (as Blender and Maya store them, and as glTF
//! exporters feed MikkTSpace), so the result follows glTF's TANGENT convention: `xyz` along
//! +u, `w = ±1` with the bitangent `B = w * (N x T)` along +v.
//!
//! MikkTSpace works per face corner; a vertex shared by corners that get different tangents
//! (a uv mirror seam welded into one vertex) keeps the last corner's. Exporters split such
//! vertices, so welded files are rare.

use bevy_mikktspace::{Geometry, TangentSpace};
use glam::{Vec2, Vec3, Vec4};

struct Corners<'a> {
    positions: &'a [Vec3],
    normals: &'a [Vec3],
    uvs: &'a [Vec2],
    triangles: &'a [[u32; 3]],
    out: Vec<Vec4>,
}

impl Corners<'_> {
    fn vertex(&self, face: usize, vert: usize) -> usize {
        self.triangles[face][vert] as usize
    }
}

impl Geometry for Corners<'_> {
    fn num_faces(&self) -> usize {
        self.triangles.len()
    }

    fn num_vertices_of_face(&self, _face: usize) -> usize {
        3
    }

    fn position(&self, face: usize, vert: usize) -> [f32; 3] {
        self.positions[self.vertex(face, vert)].to_array()
    }

    fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
        self.normals[self.vertex(face, vert)].to_array()
    }

    fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
        self.uvs[self.vertex(face, vert)].to_array()
    }

    fn set_tangent(&mut self, space: Option<TangentSpace>, face: usize, vert: usize) {
        if let Some(s) = space {
            let v = self.vertex(face, vert);
            self.out[v] = Vec4::from_array(s.tangent_encoded());
        }
    }
}

/// MikkTSpace tangents per vertex. Vertices MikkTSpace leaves without a tangent (only on
/// degenerate faces) get one perpendicular to their normal, with `w = 1`.
pub fn mikktspace(
    positions: &[Vec3],
    normals: &[Vec3],
    uvs: &[Vec2],
    triangles: &[[u32; 3]],
) -> Vec<Vec4> {
    let mut g = Corners {
        positions,
        normals,
        uvs,
        triangles,
        out: vec![Vec4::ZERO; positions.len()],
    };
    // The crate's error type has no variants: generation cannot fail.
    let _ = bevy_mikktspace::generate_tangents(&mut g);
    for (t, n) in g.out.iter_mut().zip(normals) {
        if t.truncate().length_squared() < 1e-12 || !t.is_finite() {
            *t = n.any_orthonormal_vector().extend(1.0);
        }
    }
    g.out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_plane_facing_z_has_tangent_x_and_bitangent_along_v() {
        // uv (0,0) at the origin, u along +X, v along +Y (bottom-left origin): T = +X, and
        // B = w (Z x X) = w Y must point along +v, so w = 1.
        let p = [Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y];
        let n = [Vec3::Z; 4];
        let uv = [Vec2::ZERO, Vec2::X, Vec2::ONE, Vec2::Y];
        let t = mikktspace(&p, &n, &uv, &[[0, 1, 2], [0, 2, 3]]);
        for v in t {
            assert!((v - Vec4::new(1.0, 0.0, 0.0, 1.0)).length() < 1e-6, "{v}");
        }
    }

    #[test]
    fn mirrored_uvs_flip_the_sign() {
        // u runs along -X: T = -X, and B = w (Z x -X) = -w Y must still be +v = +Y: w = -1.
        let p = [Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y];
        let n = [Vec3::Z; 4];
        let uv = [Vec2::X, Vec2::ZERO, Vec2::Y, Vec2::ONE];
        let t = mikktspace(&p, &n, &uv, &[[0, 1, 2], [0, 2, 3]]);
        for v in t {
            assert!((v - Vec4::new(-1.0, 0.0, 0.0, -1.0)).length() < 1e-6, "{v}");
        }
    }
}
