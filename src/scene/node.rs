//! The node hierarchy: local transforms that animations override and frames compose.

use glam::{Mat4, Quat, Vec3};

/// A node's local transform as the file states it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Transform {
    /// Translation, rotation, scale (`M = T * R * S`); animations may override each part.
    Trs {
        /// Translation.
        translation: Vec3,
        /// Unit rotation quaternion.
        rotation: Quat,
        /// Scale (may be negative: mirrored nodes).
        scale: Vec3,
    },
    /// A full matrix (not animatable in glTF).
    Matrix(Mat4),
}

impl Transform {
    /// The identity transform.
    pub const IDENTITY: Transform = Transform::Trs {
        translation: Vec3::ZERO,
        rotation: Quat::IDENTITY,
        scale: Vec3::ONE,
    };

    /// The matrix form.
    pub fn matrix(&self) -> Mat4 {
        match *self {
            Transform::Trs {
                translation,
                rotation,
                scale,
            } => Mat4::from_scale_rotation_translation(scale, rotation, translation),
            Transform::Matrix(m) => m,
        }
    }
}

/// One node of the hierarchy.
#[derive(Debug, Clone, PartialEq)]
pub struct Node {
    /// Node name (`node_<index>` when the file gives none).
    pub name: String,
    /// Local transform relative to the parent.
    pub transform: Transform,
    /// Child node indices.
    pub children: Vec<u32>,
    /// Instanced mesh (index into `Scene::meshes`).
    pub mesh: Option<u32>,
    /// `EXT_mesh_gpu_instancing`: per-instance transforms applied before the node's world
    /// transform. Empty means one plain instance.
    pub instances: Vec<Mat4>,
    /// Attached camera (index into `Scene::cameras`).
    pub camera: Option<u32>,
    /// Attached light (index into `Scene::lights`).
    pub light: Option<u32>,
    /// Morph weights overriding the mesh's defaults.
    pub weights: Option<Vec<f32>>,
    /// The skin (index into `Scene::skins`) that places the mesh's skinned primitives.
    pub skin: Option<u32>,
}

impl Node {
    /// A node with a transform and nothing attached.
    pub fn new(name: impl Into<String>, transform: Transform) -> Self {
        Node {
            name: name.into(),
            transform,
            children: Vec::new(),
            mesh: None,
            instances: Vec::new(),
            camera: None,
            light: None,
            weights: None,
            skin: None,
        }
    }
}
