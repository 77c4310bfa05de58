//! Skeletal skinning (glTF 2.0 §3.7.3): joints, inverse bind matrices, per-vertex influences.
//!
//! A skinned vertex is placed by its joints alone (the skinned mesh node's own transform is
//! ignored, as the spec requires):
//!
//! ```text
//! jointMatrix_j = world(joint_j) * inverseBind_j
//! skin(v)       = Σ_k w_k * jointMatrix_{j_k}          (weights normalised to sum 1)
//! p_world       = skin(v) * p_morphed                  (morph targets first, then skinning)
//! n_world       = normalize(inverse(transpose(skin(v))) * n_morphed)
//! ```
//!
//! With every joint at its bind pose `world(joint_j) = inverse(inverseBind_j)`, so each joint
//! matrix is the identity and the skinned mesh equals the unskinned one.

use glam::{Mat3, Mat4, Vec3, Vec4};

/// A skeleton (glTF `skin`): the joint nodes and their inverse bind matrices.
#[derive(Debug, Clone, PartialEq)]
pub struct Skin {
    /// The skin name (`skin_<index>` when the file gives none).
    pub name: String,
    /// Joint node indices; a vertex's joint `k` means `joints[k]`.
    pub joints: Vec<u32>,
    /// One per joint (identity when the file gives none).
    pub inverse_bind: Vec<Mat4>,
}

/// The joint influences of a primitive's vertices (`JOINTS_n` / `WEIGHTS_n`, every set).
///
/// Invariants (kept by [`SkinWeights::new`]): `joints.len() == weights.len() ==
/// vertices * per_vertex`; every vertex's weights are finite, non-negative and sum to 1, or are
/// all zero (a vertex no joint moves: it keeps its bind position).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SkinWeights {
    /// Influences per vertex (4 per attribute set).
    pub per_vertex: usize,
    /// Joint indices into [`Skin::joints`], `per_vertex` per vertex.
    pub joints: Vec<u16>,
    /// Normalised weights, `per_vertex` per vertex.
    pub weights: Vec<f32>,
    /// The largest joint index with a non-zero weight (checked against the skin's joints).
    pub max_joint: u16,
}

/// One glTF `JOINTS_n`/`WEIGHTS_n` pair: four joints and four weights per vertex.
pub type InfluenceSet = (Vec<[u16; 4]>, Vec<[f32; 4]>);

impl SkinWeights {
    /// Influences from `sets` of (joints, weights) per vertex, 4 each. Weights are normalised
    /// per vertex; negative or non-finite weights are an error (returned as the vertex index).
    /// Returns the weights and how many vertices had no influence at all.
    pub fn new(sets: &[InfluenceSet]) -> Result<(SkinWeights, usize), usize> {
        let vertices = sets.first().map_or(0, |s| s.0.len());
        let per_vertex = 4 * sets.len();
        let mut out = SkinWeights {
            per_vertex,
            joints: Vec::with_capacity(vertices * per_vertex),
            weights: Vec::with_capacity(vertices * per_vertex),
            max_joint: 0,
        };
        let mut unweighted = 0;
        for v in 0..vertices {
            let start = out.weights.len();
            for (joints, weights) in sets {
                out.joints.extend_from_slice(&joints[v]);
                out.weights.extend_from_slice(&weights[v]);
            }
            let w = &mut out.weights[start..];
            if w.iter().any(|x| !(x.is_finite() && *x >= 0.0)) {
                return Err(v);
            }
            let sum: f32 = w.iter().sum();
            if sum > 0.0 {
                w.iter_mut().for_each(|x| *x /= sum);
            } else {
                unweighted += 1;
            }
            for (k, &x) in w.iter().enumerate() {
                if x > 0.0 {
                    out.max_joint = out.max_joint.max(out.joints[start + k]);
                }
            }
        }
        Ok((out, unweighted))
    }

    /// The blended skinning matrix of vertex `v` under `joint_matrices` (identity for a vertex
    /// without influence).
    pub fn matrix(&self, v: usize, joint_matrices: &[Mat4]) -> Mat4 {
        let range = v * self.per_vertex..(v + 1) * self.per_vertex;
        let mut m = Mat4::ZERO;
        let mut any = false;
        for (&j, &w) in self.joints[range.clone()].iter().zip(&self.weights[range]) {
            if w > 0.0 {
                // max_joint was checked against the skin when the scene was loaded.
                m += joint_matrices
                    .get(j as usize)
                    .copied()
                    .unwrap_or(Mat4::IDENTITY)
                    * w;
                any = true;
            }
        }
        if any {
            m
        } else {
            Mat4::IDENTITY
        }
    }
}

/// Skinned world-space positions, unit normals and tangents (xyz skinned, w kept) of a
/// morphed primitive.
pub(crate) fn apply(
    weights: &SkinWeights,
    joint_matrices: &[Mat4],
    positions: &[Vec3],
    normals: &[Vec3],
    tangents: Option<&[Vec4]>,
) -> (Vec<Vec3>, Vec<Vec3>, Option<Vec<Vec4>>) {
    let mut p_out = Vec::with_capacity(positions.len());
    let mut n_out = Vec::with_capacity(positions.len());
    let mut t_out = tangents.map(|t| Vec::with_capacity(t.len()));
    for (v, (&p, &n)) in positions.iter().zip(normals).enumerate() {
        let m = weights.matrix(v, joint_matrices);
        p_out.push(m.transform_point3(p));
        let linear = Mat3::from_mat4(m);
        let normal_matrix = if linear.determinant().abs() > 1e-20 {
            linear.inverse().transpose()
        } else {
            linear
        };
        n_out.push((normal_matrix * n).normalize_or(n));
        if let (Some(out), Some(ts)) = (t_out.as_mut(), tangents) {
            out.push(transform_tangent(linear, ts[v]));
        }
    }
    (p_out, n_out, t_out)
}

/// A tangent (xyz along +u, w the bitangent sign) under the linear map `m`. A mirroring map
/// flips the sign: `B = w (N x T)` must still be `m` applied to the old bitangent, and the
/// cross product of the mapped normal and tangent turns the other way under a mirror.
pub(crate) fn transform_tangent(m: Mat3, t: Vec4) -> Vec4 {
    let d = (m * t.truncate()).normalize_or(t.truncate());
    let w = if m.determinant() < 0.0 { -t.w } else { t.w };
    d.extend(w)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_are_normalised_over_every_set() {
        // Two sets: weights 1, 1 in set 0 and 2 in set 1 -> 0.25, 0.25, 0.5.
        let sets = vec![
            (vec![[0, 1, 0, 0]], vec![[1.0, 1.0, 0.0, 0.0]]),
            (vec![[2, 0, 0, 0]], vec![[2.0, 0.0, 0.0, 0.0]]),
        ];
        let (w, unweighted) = SkinWeights::new(&sets).unwrap();
        assert_eq!(unweighted, 0);
        assert_eq!(w.per_vertex, 8);
        assert_eq!(&w.weights[..], &[0.25, 0.25, 0.0, 0.0, 0.5, 0.0, 0.0, 0.0]);
        assert_eq!(w.max_joint, 2);
    }

    #[test]
    fn a_negative_weight_is_refused_at_its_vertex() {
        let sets = vec![(
            vec![[0; 4], [0; 4]],
            vec![[1.0, 0.0, 0.0, 0.0], [-1.0, 0.0, 0.0, 0.0]],
        )];
        assert_eq!(SkinWeights::new(&sets).err(), Some(1));
    }

    #[test]
    fn blended_matrix_mixes_joint_matrices() {
        // Half identity, half a translation by (2, 0, 0): the vertex moves by (1, 0, 0).
        let sets = vec![(vec![[0, 1, 0, 0]], vec![[0.5, 0.5, 0.0, 0.0]])];
        let (w, _) = SkinWeights::new(&sets).unwrap();
        let mats = [
            Mat4::IDENTITY,
            Mat4::from_translation(Vec3::new(2.0, 0.0, 0.0)),
        ];
        let (p, n, _) = apply(&w, &mats, &[Vec3::new(0.0, 1.0, 0.0)], &[Vec3::Y], None);
        assert_eq!(p[0], Vec3::new(1.0, 1.0, 0.0));
        assert_eq!(n[0], Vec3::Y);
    }

    #[test]
    fn a_mirror_flips_the_bitangent_sign() {
        // N = Z, T = X, w = 1: B = Y. Mirrored in x: T' = -X, N' = Z, and B' must stay +Y =
        // w' (Z x -X) = -w' Y, so w' = -1.
        let mirror = Mat3::from_diagonal(Vec3::new(-1.0, 1.0, 1.0));
        let t = transform_tangent(mirror, Vec4::new(1.0, 0.0, 0.0, 1.0));
        assert_eq!(t, Vec4::new(-1.0, 0.0, 0.0, -1.0));
        let n = Vec3::Z;
        assert_eq!(n.cross(t.truncate()) * t.w, mirror * Vec3::Y);
        // A rotation keeps the sign.
        let r = Mat3::from_rotation_z(std::f32::consts::FRAC_PI_2);
        let t = transform_tangent(r, Vec4::new(1.0, 0.0, 0.0, -1.0));
        assert!((t - Vec4::new(0.0, 1.0, 0.0, -1.0)).length() < 1e-6);
    }

    #[test]
    fn an_unweighted_vertex_keeps_its_bind_position() {
        let sets = vec![(vec![[3, 0, 0, 0]], vec![[0.0; 4]])];
        let (w, unweighted) = SkinWeights::new(&sets).unwrap();
        assert_eq!(unweighted, 1);
        assert_eq!(w.max_joint, 0);
        let mats = [Mat4::from_translation(Vec3::X)];
        let (p, _, _) = apply(&w, &mats, &[Vec3::Z], &[Vec3::Z], None);
        assert_eq!(p[0], Vec3::Z);
    }
}
