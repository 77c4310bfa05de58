//! Triangle geometry as glTF primitives and procedural generators produce it (object space).

use std::borrow::Cow;

use glam::{Vec2, Vec3, Vec4};

use super::skin::SkinWeights;

/// Per-vertex displacements of one morph target (glTF `targets[i]`).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MorphTarget {
    /// Position deltas, one per vertex (zeros when the target does not move positions).
    pub positions: Vec<Vec3>,
    /// Normal deltas, one per vertex, when the target has them.
    pub normals: Option<Vec<Vec3>>,
}

/// One triangle mesh with a single material, in object space.
///
/// Invariants (checked by the loader and kept by the procedural generators): every optional
/// attribute has exactly `positions.len()` entries, every triangle index is below
/// `positions.len()`, positions are finite and normals are unit length.
/// UVs use shadetree's bottom-left origin (glTF v is flipped at import).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Primitive {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Unit vertex normals; `None` means "generate smooth normals" (done per frame, so morphs
    /// are respected).
    pub normals: Option<Vec<Vec3>>,
    /// TEXCOORD_0, bottom-left origin.
    pub uv0: Option<Vec<Vec2>>,
    /// TEXCOORD_1, bottom-left origin.
    pub uv1: Option<Vec<Vec2>>,
    /// COLOR_0 as linear RGBA (RGB sources get alpha 1).
    pub colors: Option<Vec<Vec4>>,
    /// Unit tangents (xyz, along +u) with the bitangent sign in w (`B = w * N x T`, pointing
    /// along +v of the bottom-left uv): the file's TANGENT, or generated (MikkTSpace) for
    /// primitives whose material has a normal texture. `None` otherwise.
    pub tangents: Option<Vec<Vec4>>,
    /// Joint influences (JOINTS_n / WEIGHTS_n) when the primitive is skinned.
    pub skin: Option<SkinWeights>,
    /// Counter-clockwise triangles (front face), indices into the vertex arrays.
    pub triangles: Vec<[u32; 3]>,
    /// Morph targets; weights come from the node, the mesh, or an animation.
    pub morph_targets: Vec<MorphTarget>,
    /// Index into [`crate::scene::Scene::materials`].
    pub material: Option<u32>,
}

/// A named group of primitives (glTF `mesh`), instanced by nodes.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Mesh {
    /// The mesh name (`mesh_<index>` when the file gives none).
    pub name: String,
    /// The primitives, each with its own material.
    pub primitives: Vec<Primitive>,
    /// Default morph weights (glTF `mesh.weights`), zeros when absent.
    pub weights: Vec<f32>,
}

impl Primitive {
    /// Positions and normals with morph `weights` applied (missing weights count as 0).
    /// Normals are `None` when the primitive has none; they are re-normalised after morphing.
    /// Borrows the stored arrays when no weight is active, so static meshes are not copied.
    pub fn morphed(&self, weights: &[f32]) -> (Cow<'_, [Vec3]>, Option<Cow<'_, [Vec3]>>) {
        let active = self
            .morph_targets
            .iter()
            .zip(weights)
            .any(|(_, &w)| w != 0.0);
        if !active {
            return (
                Cow::Borrowed(&self.positions),
                self.normals.as_deref().map(Cow::Borrowed),
            );
        }
        let mut positions = self.positions.clone();
        let mut normals = self.normals.clone();
        for (target, &w) in self.morph_targets.iter().zip(weights) {
            if w == 0.0 {
                continue;
            }
            for (p, d) in positions.iter_mut().zip(&target.positions) {
                *p += w * *d;
            }
            if let (Some(ns), Some(ds)) = (normals.as_mut(), target.normals.as_ref()) {
                for (n, d) in ns.iter_mut().zip(ds) {
                    *n += w * *d;
                }
            }
        }
        if let Some(ns) = normals.as_mut() {
            for n in ns.iter_mut() {
                *n = n.normalize_or(Vec3::Z);
            }
        }
        (Cow::Owned(positions), normals.map(Cow::Owned))
    }

    /// Smooth vertex normals: the area-weighted sum of the adjacent face normals.
    /// Vertices touching only degenerate triangles get +Z so every normal is unit length.
    pub fn smooth_normals(positions: &[Vec3], triangles: &[[u32; 3]]) -> Vec<Vec3> {
        let mut sums = vec![Vec3::ZERO; positions.len()];
        for t in triangles {
            let [a, b, c] = t.map(|i| i as usize);
            // The unnormalised cross product is twice the area times the unit normal.
            let face = (positions[b] - positions[a]).cross(positions[c] - positions[a]);
            sums[a] += face;
            sums[b] += face;
            sums[c] += face;
        }
        sums.into_iter().map(|n| n.normalize_or(Vec3::Z)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn smooth_normals_of_a_flat_quad_point_up() {
        let p = [Vec3::ZERO, Vec3::X, Vec3::new(1.0, 0.0, -1.0), Vec3::NEG_Z];
        let n = Primitive::smooth_normals(&p, &[[0, 1, 2], [0, 2, 3]]);
        for v in n {
            assert!((v - Vec3::Y).length() < 1e-6);
        }
    }

    #[test]
    fn morph_applies_weighted_deltas() {
        let prim = Primitive {
            positions: vec![Vec3::ZERO],
            normals: Some(vec![Vec3::Y]),
            morph_targets: vec![MorphTarget {
                positions: vec![Vec3::X],
                normals: Some(vec![Vec3::new(1.0, -1.0, 0.0)]),
            }],
            ..Default::default()
        };
        let (p, n) = prim.morphed(&[0.5]);
        assert_eq!(p[0], Vec3::new(0.5, 0.0, 0.0));
        let n = n.unwrap()[0];
        assert!((n - Vec3::new(1.0, 1.0, 0.0).normalize()).length() < 1e-6);
    }
}
