//! Scenes: glTF 2.0 files and procedural objects, sampled at a time into world-space frames.
//!
//! [`Scene`] is the loaded, time-independent description (meshes, node hierarchy, materials,
//! cameras, lights, animations). [`Scene::frame`] samples it at a time `t` and flattens it into a
//! [`Frame`]: world-space triangle soup with per-vertex attributes, plus cameras and lights, which
//! is what the tracer builds its BVH over. Procedural generators ([`procedural`]) produce the same
//! [`Primitive`] type glTF primitives become, so recipes can assemble scenes with
//! [`Scene::add_object`].
//!
//! Conventions: right-handed, +Y up, cameras look down -Z; UVs have a bottom-left origin
//! (NODES.md §10: glTF v is flipped once at import); triangles are counter-clockwise seen from
//! outside; colours are linear.

mod animation;
mod bounds;
mod camera;
mod error;
mod frame;
mod gltf_load;
mod light;
mod material;
mod mesh;
mod node;
mod obj_load;
pub mod procedural;
pub mod projector;
pub mod recipe;
mod skin;
mod tangent;

pub use animation::{slerp, Animation, Channel, Interpolation, Property, Sampler};
pub use bounds::Bounds;
pub use camera::{Camera, CameraChoice, CameraDef, CameraSelect, Projection};
pub use error::SceneError;
pub use frame::{Frame, FrameEdits, Object, TrsEdit};
pub use light::{
    default_lights, AreaLight, AreaShape, Light, LightDef, LightKind, LightShape, SceneLight,
};
pub use light::{DEFAULT_FILL_LUX, DEFAULT_KEY_LUX};
pub use material::{ImageSource, Material, TextureRef, UvTransform, Wrap};
pub use mesh::{Mesh, MorphTarget, Primitive};
pub use node::{Node, Transform};
pub use projector::{DepthMap, Projector, Projectors};
pub use skin::{Skin, SkinWeights};

use std::path::{Path, PathBuf};

use glam::Mat4;

/// Whether `path` names a Wavefront OBJ (by its extension, in any case).
pub fn is_obj(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("obj"))
}

/// A loaded (or assembled) scene, independent of time.
///
/// Invariants the loader and the `add_*` methods keep, and [`Scene::frame`] relies on: every
/// index (node, mesh, material, camera, light) is in range, the nodes form a forest whose roots
/// are `roots`, primitives satisfy the [`Primitive`] invariants, and animation channels target
/// TRS nodes with matching value widths, every skinned node's mesh uses joint indices below its
/// skin's joint count.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Scene {
    /// The file the scene came from (`None` for assembled scenes).
    pub source: Option<PathBuf>,
    /// Meshes, instanced by nodes.
    pub meshes: Vec<Mesh>,
    /// All nodes of the file (also those outside the rendered scene).
    pub nodes: Vec<Node>,
    /// Root nodes of the rendered scene (glTF default scene, or scene 0).
    pub roots: Vec<u32>,
    /// Materials, referenced by primitives.
    pub materials: Vec<Material>,
    /// Camera definitions, placed by nodes.
    pub cameras: Vec<CameraDef>,
    /// Light definitions, placed by nodes.
    pub lights: Vec<LightDef>,
    /// Skeletons, used by nodes that carry a skinned mesh.
    pub skins: Vec<Skin>,
    /// Animations; they all play together on one clock.
    pub animations: Vec<Animation>,
    /// Things the loader ignored or repaired, one line each, for the CLI to print.
    pub warnings: Vec<String>,
}

impl Scene {
    /// Loads a scene file: a Wavefront OBJ (`.obj`, with its `.mtl` libraries) by its
    /// extension, else glTF 2.0 (`.gltf`, `.glb`). Warnings about ignored or repaired content
    /// go to [`Scene::warnings`]; anything unusable is one [`SceneError`] naming the file (and
    /// the line, for an OBJ). Never panics, whatever the file holds.
    pub fn load(path: impl AsRef<Path>) -> Result<Scene, SceneError> {
        let path = path.as_ref();
        if is_obj(path) {
            obj_load::load(path)
        } else {
            gltf_load::load(path)
        }
    }

    /// A scene from glTF binary `bytes` made in memory (a generator's), named `name` in messages.
    pub fn from_glb(name: &Path, bytes: &[u8]) -> Result<Scene, SceneError> {
        gltf_load::load_bytes(name, bytes)
    }

    /// The bytes of scene file `path` (`what` it is, for the message), read through the path
    /// policy with the scene-file cap.
    fn read_file(path: &Path, what: &'static str) -> Result<Vec<u8>, SceneError> {
        std::fs::metadata(path).map_err(|source| SceneError::Io {
            file: path.to_path_buf(),
            what: "the file".into(),
            source,
        })?;
        crate::io::current()
            .read(path, crate::io::cap::GLTF, what)
            .map_err(|e| SceneError::Refused {
                file: path.to_path_buf(),
                what: "the file".into(),
                problem: e,
            })
    }

    /// An empty scene to assemble procedural objects into.
    pub fn new() -> Scene {
        Scene::default()
    }

    /// The time of the last animation key (0 for a static scene).
    pub fn duration(&self) -> f32 {
        self.animations
            .iter()
            .map(Animation::end_time)
            .fold(0.0, f32::max)
    }

    /// Index of the material called `name`.
    pub fn material_index(&self, name: &str) -> Option<u32> {
        self.materials
            .iter()
            .position(|m| m.name == name)
            .map(|i| i as u32)
    }

    /// Adds a material, replacing one with the same name; returns its index.
    pub fn add_material(&mut self, material: Material) -> u32 {
        match self.material_index(&material.name) {
            Some(i) => {
                self.materials[i as usize] = material;
                i
            }
            None => {
                self.materials.push(material);
                (self.materials.len() - 1) as u32
            }
        }
    }

    /// Adds `primitive` as a new root object called `name` under `transform`, using the
    /// material called `material` (`None`: the renderer's default material). Returns the new
    /// node's index. Fails when the material name is unknown.
    pub fn add_object(
        &mut self,
        name: &str,
        mut primitive: Primitive,
        transform: Mat4,
        material: Option<&str>,
    ) -> Result<u32, SceneError> {
        primitive.material = match material {
            Some(m) => Some(
                self.material_index(m)
                    .ok_or_else(|| SceneError::NoSuchMaterial {
                        name: m.to_string(),
                        available: crate::io::listing(
                            self.materials.iter().map(|m| m.name.as_str()),
                        ),
                    })?,
            ),
            None => None,
        };
        self.meshes.push(Mesh {
            name: name.to_string(),
            primitives: vec![primitive],
            weights: Vec::new(),
        });
        let mut node = Node::new(name, Transform::Matrix(transform));
        node.mesh = Some((self.meshes.len() - 1) as u32);
        Ok(self.push_root(node))
    }

    fn push_root(&mut self, node: Node) -> u32 {
        self.nodes.push(node);
        let i = (self.nodes.len() - 1) as u32;
        self.roots.push(i);
        i
    }
}
