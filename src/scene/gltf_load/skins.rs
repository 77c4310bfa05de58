//! Skins (joints and inverse bind matrices) and the joint influences of primitives.

use glam::Mat4;

use super::{name_or, Loader, Problem};
use crate::scene::mesh::Mesh;
use crate::scene::node::Node;
use crate::scene::skin::{Skin, SkinWeights};

impl Loader<'_> {
    pub(super) fn skin(&mut self, skin: gltf::Skin<'_>) -> Result<Skin, Problem> {
        let name = name_or(skin.name(), "skin", skin.index());
        let here = || format!("skin {} '{name}'", skin.index());
        let joints: Vec<u32> = skin.joints().map(|j| j.index() as u32).collect();
        let reader = skin.reader(|b| self.buffers.get(b.index()).map(|v| v.as_slice()));
        let inverse_bind: Vec<Mat4> = match reader.read_inverse_bind_matrices() {
            Some(m) => m.map(|m| Mat4::from_cols_array_2d(&m)).collect(),
            None => vec![Mat4::IDENTITY; joints.len()],
        };
        if inverse_bind.len() < joints.len() {
            return Err((
                here(),
                format!(
                    "has {} inverse bind matrices for {} joints",
                    inverse_bind.len(),
                    joints.len()
                ),
            ));
        }
        if !inverse_bind.iter().all(Mat4::is_finite) {
            return Err((here(), "an inverse bind matrix is not finite".into()));
        }
        if joints.len() > u16::MAX as usize + 1 {
            return Err((
                here(),
                format!("has {} joints (at most 65536)", joints.len()),
            ));
        }
        Ok(Skin {
            name,
            joints,
            inverse_bind,
        })
    }

    /// Every skinned node's primitives use joints their skin has; a skinned node whose mesh
    /// has no influences renders unskinned (warning).
    pub(super) fn check_skinned(
        &mut self,
        nodes: &[Node],
        meshes: &[Mesh],
        skins: &[Skin],
    ) -> Result<(), Problem> {
        for (i, node) in nodes.iter().enumerate() {
            let (Some(s), Some(m)) = (node.skin, node.mesh) else {
                continue;
            };
            let (skin, mesh) = (&skins[s as usize], &meshes[m as usize]);
            let mut any = false;
            for (p, prim) in mesh.primitives.iter().enumerate() {
                let Some(w) = &prim.skin else { continue };
                any = true;
                if w.max_joint as usize >= skin.joints.len() {
                    return Err((
                        format!(
                            "node {i} '{}' mesh '{}' primitive {p}",
                            node.name, mesh.name
                        ),
                        format!(
                            "uses joint {} but skin '{}' has {} joints",
                            w.max_joint,
                            skin.name,
                            skin.joints.len()
                        ),
                    ));
                }
            }
            if !any {
                self.warnings.push(format!(
                    "node {i} '{}': skinned, but mesh '{}' has no JOINTS_0/WEIGHTS_0; rendered unskinned",
                    node.name, mesh.name
                ));
            }
        }
        Ok(())
    }

    /// Every `JOINTS_n` / `WEIGHTS_n` pair of a primitive with `n` vertices, normalised.
    pub(super) fn skin_weights(
        &mut self,
        prim: &gltf::Primitive<'_>,
        n: usize,
        here: &str,
    ) -> Result<Option<SkinWeights>, Problem> {
        let buffers = self.buffers;
        let reader = prim.reader(|b| buffers.get(b.index()).map(|v| v.as_slice()));
        let mut sets = Vec::new();
        for set in 0.. {
            let (Some(j), Some(w)) = (reader.read_joints(set), reader.read_weights(set)) else {
                break;
            };
            let joints: Vec<[u16; 4]> = j.into_u16().collect();
            let weights: Vec<[f32; 4]> = w.into_f32().collect();
            if joints.len() != n || weights.len() != n {
                return Err((
                    here.to_string(),
                    format!(
                        "JOINTS_{set} / WEIGHTS_{set} have {} / {} entries but POSITION has {n}",
                        joints.len(),
                        weights.len()
                    ),
                ));
            }
            sets.push((joints, weights));
        }
        if sets.is_empty() {
            return Ok(None);
        }
        match SkinWeights::new(&sets) {
            Ok((w, 0)) => Ok(Some(w)),
            Ok((w, unweighted)) => {
                self.warnings.push(format!(
                    "{here}: {unweighted} vertex(es) have all skin weights zero; they keep their bind position"
                ));
                Ok(Some(w))
            }
            Err(v) => Err((
                here.to_string(),
                format!("vertex {v} has a negative or non-finite skin weight"),
            )),
        }
    }
}
