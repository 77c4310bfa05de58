//! A scene sampled at one time and flattened into world space: what the tracer builds its BVH on.

use glam::{Mat3, Mat4, Quat, Vec2, Vec3, Vec4};

use super::animation::Property;
use super::bounds::Bounds;
use super::camera::{rigid, Camera, CameraSelect};
use super::error::SceneError;
use super::light::{default_lights, Light, LightKind, LightShape};
use super::mesh::Primitive;
use super::node::Transform;
use super::skin;
use super::Scene;

/// One placed primitive of a frame: a mesh primitive under one node (and one GPU instance).
#[derive(Debug, Clone, PartialEq)]
pub struct Object {
    /// Display name: the node name, with `[instance]` for GPU instances and `.primitive` for
    /// multi-primitive meshes.
    pub name: String,
    /// Index into `Scene::materials`.
    pub material: Option<u32>,
    /// Object-to-world transform at the frame's time.
    pub object_to_world: Mat4,
    /// Source node index.
    pub node: u32,
    /// Source mesh index and primitive index within it.
    pub mesh: u32,
    /// Primitive index within the mesh.
    pub primitive: u32,
}

/// World-space triangles, attributes, cameras and lights at one time (structure of arrays:
/// every vertex array has the same length; `triangles` index them).
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// The time this frame was sampled at (seconds).
    pub time: f32,
    /// World-space positions.
    pub positions: Vec<Vec3>,
    /// World-space unit shading normals (inverse-transpose transformed).
    pub normals: Vec<Vec3>,
    /// Object-space positions after morphing (for triplanar/solid textures that stick to
    /// moving objects).
    pub positions_object: Vec<Vec3>,
    /// Object-space unit normals after morphing.
    pub normals_object: Vec<Vec3>,
    /// TEXCOORD_0, bottom-left origin (zeros when absent).
    pub uv0: Vec<Vec2>,
    /// TEXCOORD_1, bottom-left origin (zeros when absent).
    pub uv1: Vec<Vec2>,
    /// Vertex colours (ones when absent).
    pub colors: Vec<Vec4>,
    /// World-space tangents (xyz unit, w the bitangent sign, see [`Primitive::tangents`]):
    /// empty when no primitive of the frame has tangents, else one per vertex (zero where a
    /// primitive has none), so static scenes without normal maps carry nothing.
    pub tangents: Vec<Vec4>,
    /// Counter-clockwise (outward-facing) triangles; mirrored objects already re-wound.
    pub triangles: Vec<[u32; 3]>,
    /// For each triangle, the index of its object in `objects`.
    pub triangle_object: Vec<u32>,
    /// The placed primitives.
    pub objects: Vec<Object>,
    /// Cameras in scene order.
    pub cameras: Vec<Camera>,
    /// Lights from the file (may be empty: see [`Frame::lights_or_default`]).
    pub lights: Vec<Light>,
    /// World bounds of all positions.
    pub bounds: Bounds,
}

impl Frame {
    /// The selected camera. [`CameraSelect::Default`] gives the first camera, or
    /// [`Camera::framing`] of the bounds with `aspect` (width / height) when there is none.
    pub fn camera(&self, select: &CameraSelect, aspect: f32) -> Result<Camera, SceneError> {
        let found = match select {
            CameraSelect::Default => {
                return Ok(self
                    .cameras
                    .first()
                    .cloned()
                    .unwrap_or_else(|| Camera::framing(&self.bounds, aspect)))
            }
            CameraSelect::Index(i) => self.cameras.get(*i),
            CameraSelect::Name(n) => self
                .cameras
                .iter()
                .find(|c| &c.name == n)
                .or_else(|| self.cameras.iter().find(|c| &c.node == n)),
        };
        found.cloned().ok_or_else(|| SceneError::NoSuchCamera {
            wanted: match select {
                CameraSelect::Index(i) => format!("#{i}"),
                CameraSelect::Name(n) => format!("'{n}'"),
                CameraSelect::Default => String::new(),
            },
            available: if self.cameras.is_empty() {
                "none".into()
            } else {
                self.cameras
                    .iter()
                    .enumerate()
                    .map(|(i, c)| format!("#{i} '{}' (node '{}')", c.name, c.node))
                    .collect::<Vec<_>>()
                    .join(", ")
            },
        })
    }

    /// The file's lights, or [`default_lights`] of the bounds when it has none.
    pub fn lights_or_default(&self) -> Vec<Light> {
        if self.lights.is_empty() {
            default_lights(&self.bounds)
        } else {
            self.lights.clone()
        }
    }

    fn empty(time: f32) -> Frame {
        Frame {
            time,
            positions: Vec::new(),
            normals: Vec::new(),
            positions_object: Vec::new(),
            normals_object: Vec::new(),
            uv0: Vec::new(),
            uv1: Vec::new(),
            colors: Vec::new(),
            tangents: Vec::new(),
            triangles: Vec::new(),
            triangle_object: Vec::new(),
            objects: Vec::new(),
            cameras: Vec::new(),
            lights: Vec::new(),
            bounds: Bounds::EMPTY,
        }
    }

    /// Appends one primitive under `object_to_world`, or placed by `joints` (the skin's joint
    /// matrices) when the primitive is skinned; skips an unskinned one when the transform is
    /// singular (a zero scale makes the object invisible, and its normals undefined).
    fn push(&mut self, prim: &Primitive, weights: &[f32], object: Object, joints: Option<&[Mat4]>) {
        let m = object.object_to_world;
        let linear = Mat3::from_mat4(m);
        let skinning = prim.skin.as_ref().zip(joints);
        let det = match skinning {
            // Winding follows the first joint that is not collapsed (a skeleton mirrors as a
            // whole, if at all). A joint scaled to zero hides only the vertices it carries,
            // as rigs use it to, so it never hides the primitive.
            Some((_, mats)) => mats
                .iter()
                .map(|j| Mat3::from_mat4(*j).determinant())
                .find(|d| d.is_finite() && d.abs() >= 1e-20)
                .unwrap_or(1.0),
            None => linear.determinant(),
        };
        if !det.is_finite() || det.abs() < 1e-20 {
            return;
        }
        let (positions, normals) = prim.morphed(weights);
        let normals = match normals {
            Some(n) => n,
            None => Primitive::smooth_normals(&positions, &prim.triangles).into(),
        };
        let base = self.positions.len() as u32;
        let index = self.objects.len() as u32;
        let tangents = match skinning {
            Some((w, mats)) => {
                let (p, n, t) =
                    skin::apply(w, mats, &positions, &normals, prim.tangents.as_deref());
                self.positions.extend_from_slice(&p);
                self.normals.extend_from_slice(&n);
                t
            }
            None => {
                let normal_matrix = linear.inverse().transpose();
                self.positions
                    .extend(positions.iter().map(|&p| m.transform_point3(p)));
                self.normals.extend(
                    normals
                        .iter()
                        .map(|&n| (normal_matrix * n).normalize_or(Vec3::Z)),
                );
                prim.tangents.as_ref().map(|ts| {
                    ts.iter()
                        .map(|&t| skin::transform_tangent(linear, t))
                        .collect()
                })
            }
        };
        for &w in &self.positions[base as usize..] {
            self.bounds.grow(w);
        }
        self.push_tangents(base as usize, tangents);
        self.positions_object.extend_from_slice(&positions);
        self.normals_object.extend_from_slice(&normals);
        let n = positions.len();
        match &prim.uv0 {
            Some(uv) => self.uv0.extend_from_slice(uv),
            None => self.uv0.extend(std::iter::repeat_n(Vec2::ZERO, n)),
        }
        match &prim.uv1 {
            Some(uv) => self.uv1.extend_from_slice(uv),
            None => self.uv1.extend(std::iter::repeat_n(Vec2::ZERO, n)),
        }
        match &prim.colors {
            Some(c) => self.colors.extend_from_slice(c),
            None => self.colors.extend(std::iter::repeat_n(Vec4::ONE, n)),
        }
        // A mirroring transform turns counter-clockwise into clockwise: swap two corners so the
        // geometric normal agrees with the (inverse-transpose) shading normal again.
        let mirrored = det < 0.0;
        self.triangles
            .extend(prim.triangles.iter().map(|&[a, b, c]| {
                if mirrored {
                    [base + a, base + c, base + b]
                } else {
                    [base + a, base + b, base + c]
                }
            }));
        self.triangle_object
            .extend(std::iter::repeat_n(index, prim.triangles.len()));
        self.objects.push(object);
    }

    /// Appends a primitive's tangents (starting at vertex `base`), keeping `tangents` empty
    /// while no primitive has any and one per vertex after the first that does.
    fn push_tangents(&mut self, base: usize, tangents: Option<Vec<Vec4>>) {
        let end = self.positions.len();
        match tangents {
            Some(t) => {
                self.tangents.resize(base, Vec4::ZERO);
                self.tangents.extend(t);
            }
            None if !self.tangents.is_empty() => self.tangents.resize(end, Vec4::ZERO),
            None => {}
        }
    }
}

/// Changes to a scene for one frame, applied over its own animations: what recipe tracks key.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FrameEdits {
    /// Per node: translation, rotation and scale replacing the posed ones (TRS nodes only).
    pub trs: Vec<(u32, TrsEdit)>,
    /// Per node: morph weights replacing the posed ones.
    pub weights: Vec<(u32, Vec<f32>)>,
    /// Per mesh: a primitive replacing its first one (animated procedural surfaces); the
    /// mesh's material is kept.
    pub primitives: Vec<(u32, Primitive)>,
}

/// Parts of a node's translation/rotation/scale to replace.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct TrsEdit {
    pub translation: Option<Vec3>,
    pub rotation: Option<Quat>,
    pub scale: Option<Vec3>,
}

impl FrameEdits {
    /// The edit of `node`'s transform (added when absent).
    pub fn trs_mut(&mut self, node: u32) -> &mut TrsEdit {
        let i = match self.trs.iter().position(|(n, _)| *n == node) {
            Some(i) => i,
            None => {
                self.trs.push((node, TrsEdit::default()));
                self.trs.len() - 1
            }
        };
        &mut self.trs[i].1
    }

    fn apply(&self, trs: &mut [Transform], weights: &mut [Vec<f32>]) {
        for (node, e) in &self.trs {
            if let Transform::Trs {
                translation,
                rotation,
                scale,
            } = &mut trs[*node as usize]
            {
                *translation = e.translation.unwrap_or(*translation);
                *rotation = e.rotation.unwrap_or(*rotation);
                *scale = e.scale.unwrap_or(*scale);
            }
        }
        for (node, w) in &self.weights {
            weights[*node as usize].clone_from(w);
        }
    }
}

/// Node transforms and morph weights at one time.
struct Pose {
    local: Vec<Mat4>,
    weights: Vec<Vec<f32>>,
}

impl Scene {
    fn pose(&self, t: f32, edits: &FrameEdits) -> Pose {
        let mut trs: Vec<Transform> = self.nodes.iter().map(|n| n.transform).collect();
        let mut weights: Vec<Vec<f32>> = self
            .nodes
            .iter()
            .map(|n| match (&n.weights, n.mesh) {
                (Some(w), _) => w.clone(),
                (None, Some(m)) => self.meshes[m as usize].weights.clone(),
                (None, None) => Vec::new(),
            })
            .collect();
        let mut buf = Vec::new();
        for channel in self.animations.iter().flat_map(|a| &a.channels) {
            let node = channel.node as usize;
            buf.clear();
            buf.resize(channel.sampler.width, 0.0);
            let rotation = channel.property == Property::Rotation;
            channel.sampler.sample(t, rotation, &mut buf);
            // The loader keeps only channels whose node uses TRS and whose widths match.
            match (&mut trs[node], channel.property) {
                (Transform::Trs { translation, .. }, Property::Translation) => {
                    *translation = Vec3::from_slice(&buf)
                }
                (Transform::Trs { rotation, .. }, Property::Rotation) => {
                    *rotation = Quat::from_slice(&buf).normalize()
                }
                (Transform::Trs { scale, .. }, Property::Scale) => *scale = Vec3::from_slice(&buf),
                (_, Property::Weights) => {
                    let w = &mut weights[node];
                    w.resize(w.len().max(buf.len()), 0.0);
                    w[..buf.len()].copy_from_slice(&buf);
                }
                (Transform::Matrix(_), _) => {}
            }
        }
        edits.apply(&mut trs, &mut weights);
        Pose {
            local: trs.iter().map(Transform::matrix).collect(),
            weights,
        }
    }

    /// World matrices of the nodes reachable from the roots at time `t` (depth-first order),
    /// as `(node index, world matrix)`.
    fn world(&self, pose: &Pose) -> Vec<(u32, Mat4)> {
        let mut out = Vec::with_capacity(self.nodes.len());
        let mut stack: Vec<(u32, Mat4)> = self
            .roots
            .iter()
            .rev()
            .map(|&r| (r, Mat4::IDENTITY))
            .collect();
        while let Some((i, parent)) = stack.pop() {
            let world = parent * pose.local[i as usize];
            out.push((i, world));
            // The loader guarantees a forest (no node has two parents), so this terminates.
            for &c in self.nodes[i as usize].children.iter().rev() {
                stack.push((c, world));
            }
        }
        out
    }

    /// Per skin, its joint matrices `world(joint) * inverseBind` at this pose. Joints outside
    /// the rendered hierarchy are placed through their own parents.
    fn joint_matrices(&self, pose: &Pose, placed: &[(u32, Mat4)]) -> Vec<Vec<Mat4>> {
        if self.skins.is_empty() {
            return Vec::new();
        }
        let mut world: Vec<Option<Mat4>> = vec![None; self.nodes.len()];
        for &(i, m) in placed {
            world[i as usize] = Some(m);
        }
        let mut parent: Vec<Option<u32>> = vec![None; self.nodes.len()];
        for (i, n) in self.nodes.iter().enumerate() {
            for &c in &n.children {
                parent[c as usize] = Some(i as u32);
            }
        }
        let mut world_of = |j: u32| -> Mat4 {
            // Walk up to the first placed (or parentless) ancestor, then place the chain
            // downwards, remembering every node on it: each node is composed once, however
            // many joints share its ancestors. The loader refuses cycles, so the walk ends.
            let mut chain = Vec::new();
            let mut at = Some(j);
            let mut m = Mat4::IDENTITY;
            while let Some(n) = at {
                if let Some(w) = world[n as usize] {
                    m = w;
                    break;
                }
                chain.push(n);
                at = parent[n as usize];
            }
            for &n in chain.iter().rev() {
                m *= pose.local[n as usize];
                world[n as usize] = Some(m);
            }
            m
        };
        self.skins
            .iter()
            .map(|s| {
                s.joints
                    .iter()
                    .zip(&s.inverse_bind)
                    .map(|(&j, ib)| world_of(j) * *ib)
                    .collect()
            })
            .collect()
    }

    /// The scene at time `t` (seconds), flattened into world space: animations and morph
    /// weights applied, node and GPU-instance transforms composed, mirrored objects re-wound,
    /// smooth normals generated where the file has none, cameras and lights placed.
    pub fn frame(&self, t: f32) -> Frame {
        self.frame_edited(t, &FrameEdits::default())
    }

    /// [`Scene::frame`] with `edits` applied over the scene's own animations.
    pub fn frame_edited(&self, t: f32, edits: &FrameEdits) -> Frame {
        let pose = self.pose(t, edits);
        let mut frame = Frame::empty(t);
        let placed = self.world(&pose);
        let joints = self.joint_matrices(&pose, &placed);
        for (i, world) in placed {
            let node = &self.nodes[i as usize];
            if let Some(m) = node.mesh {
                let mesh = &self.meshes[m as usize];
                let single = [Mat4::IDENTITY];
                let instances: &[Mat4] = if node.instances.is_empty() {
                    &single
                } else {
                    &node.instances
                };
                let replaced = edits.primitives.iter().find(|(i, _)| *i == m);
                for (k, inst) in instances.iter().enumerate() {
                    for (p, prim) in mesh.primitives.iter().enumerate() {
                        let prim = match replaced {
                            Some((_, r)) if p == 0 => r,
                            _ => prim,
                        };
                        let mut name = node.name.clone();
                        if instances.len() > 1 {
                            name.push_str(&format!("[{k}]"));
                        }
                        if mesh.primitives.len() > 1 {
                            name.push_str(&format!(".{p}"));
                        }
                        let object = Object {
                            name,
                            material: mesh.primitives[p].material,
                            object_to_world: world * *inst,
                            node: i,
                            mesh: m,
                            primitive: p as u32,
                        };
                        let skin = node.skin.map(|s| joints[s as usize].as_slice());
                        frame.push(prim, &pose.weights[i as usize], object, skin);
                    }
                }
            }
            if let Some(c) = node.camera {
                let def = &self.cameras[c as usize];
                frame.cameras.push(Camera {
                    name: def.name.clone(),
                    node: node.name.clone(),
                    world_from_camera: rigid(world),
                    projection: def.projection,
                });
            }
            if let Some(l) = node.light {
                let def = &self.lights[l as usize];
                let pos = world.transform_point3(Vec3::ZERO);
                let dir = world
                    .transform_vector3(Vec3::NEG_Z)
                    .normalize_or(Vec3::NEG_Z);
                let kind = match def.shape {
                    LightShape::Directional => LightKind::Directional { dir },
                    LightShape::Point => LightKind::Point { pos },
                    LightShape::Spot { inner, outer } => LightKind::Spot {
                        pos,
                        dir,
                        inner,
                        outer,
                    },
                };
                frame.lights.push(Light {
                    name: def.name.clone(),
                    kind,
                    color: def.color,
                    intensity: def.intensity,
                    range: def.range,
                });
            }
        }
        frame
    }
}
