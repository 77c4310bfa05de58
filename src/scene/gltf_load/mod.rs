//! glTF 2.0 import (`.gltf` + `.bin`, `.glb`, embedded data URIs) into a [`Scene`].
//!
//! Repairs versus refusals (the renderer relies on every item below):
//!
//! | problem | decision |
//! |---|---|
//! | unreadable file / buffer / bad data URI / bad GLB container / JSON syntax | error |
//! | `gltf` crate validation failure (unresolved reference, bad enum value, ...) | error |
//! | unknown extension in `extensionsRequired` | error naming it |
//! | unknown extension only in `extensionsUsed` | ignored, warning |
//! | accessor or buffer view outside its buffer, bad stride, bad sparse indices | error |
//! | primitive without POSITION, attribute count differing from POSITION's | error |
//! | vertex index >= vertex count, NaN/inf position, UV or colour | error |
//! | zero-length or NaN normal | replaced by the smooth normal there, warning |
//! | index count not a multiple of 3 (strips/fans: < 3) | trailing indices dropped, warning |
//! | triangles repeating a vertex (strip restarts) | dropped silently (zero area) |
//! | POINTS, LINES, LINE_LOOP, LINE_STRIP | primitive skipped, warning |
//! | TRIANGLE_STRIP, TRIANGLE_FAN | converted to triangles |
//! | morph target count differing between primitives, or weights count wrong | error |
//! | skin: joint index >= its joint count, fewer inverse bind matrices than joints | error |
//! | skin: negative or non-finite weight, non-finite inverse bind matrix | error |
//! | skin: vertices whose weights are all zero | kept at their bind position, warning |
//! | skinned node whose mesh has no JOINTS_0/WEIGHTS_0 | rendered unskinned, warning |
//! | texture reading TEXCOORD_2 or above | set 0 used, warning |
//! | KHR_texture_transform malformed or not finite, material factor not finite | error |
//! | normal texture on a primitive without the uv set it reads | normal map ignored, warning |
//! | perspective camera: yfov not in (0, pi), znear <= 0 or inf, zfar <= znear, aspect <= 0 | error |
//! | orthographic camera: xmag or ymag 0 or inf, znear < 0, zfar <= znear | error |
//! | spot light not `0 <= inner < outer <= pi/2`, negative/inf intensity, range <= 0 | error |
//! | node with two parents, scene root that is a child | error |
//! | animation channel on a matrix node, or with a bad key/value count | channel dropped, warning |
//! | no scenes in the file | all parentless nodes are rendered, warning |
//! | missing TEXCOORD_0 | uv0 = (0, 0), one warning per scene |
//! | POSITION `min`/`max` differing from the positions | positions used, warning |
//! | node matrix with shear (not translation, rotation, scale) | rendered as given, warning |
//! | node matrix projective (last row not 0 0 0 1) or singular | error |
//! | buffer or image URI outside the allowed folders, or not a regular file | error |
//! | `gltf` crate panic (last line of defence) | error naming the file |

mod container;
mod faults;
mod materials;
mod skins;
mod tangents;
mod validate;

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;

use glam::{Mat4, Quat, Vec2, Vec3, Vec4};
use gltf::mesh::Mode;

use super::animation::{Animation, Channel, Interpolation, Property, Sampler};
use super::camera::{CameraDef, Projection};
use super::error::SceneError;
use super::light::{LightDef, LightShape};
use super::material::Material;
use super::mesh::{Mesh, MorphTarget, Primitive};
use super::node::{Node, Transform};
use super::Scene;
use container::Resource;

/// Extensions whose meaning shadetree implements (so files may require them).
const SUPPORTED: &[&str] = &[
    "KHR_lights_punctual",
    "KHR_materials_unlit",
    "KHR_texture_transform",
    "EXT_mesh_gpu_instancing",
];

/// A problem at a location inside the document; the file name is added at the top.
type Problem = (String, String);

/// Loads the default scene (or scene 0) of a glTF 2.0 file. Warnings about ignored or
/// repaired content go to [`Scene::warnings`]; anything unusable is one [`SceneError`]
/// naming the file. Never panics, whatever the file holds.
pub(super) fn load(path: &Path) -> Result<Scene, SceneError> {
    {
        let bytes = Scene::read_file(path, "a glTF file")?;
        // The crate has panicked on malformed input before (GLTF.md); keep a panic inside
        // this file's load from taking the whole program down.
        match catch_unwind(AssertUnwindSafe(|| load_bytes(path, &bytes))) {
            Ok(result) => result,
            Err(payload) => {
                let message = payload
                    .downcast_ref::<&str>()
                    .map(|s| s.to_string())
                    .or_else(|| payload.downcast_ref::<String>().cloned())
                    .unwrap_or_else(|| "unknown panic".into());
                Err(SceneError::ParserPanic {
                    file: path.to_path_buf(),
                    message,
                })
            }
        }
    }
}

fn parse_error(path: &Path, reason: impl Into<String>) -> SceneError {
    SceneError::Parse {
        file: path.to_path_buf(),
        reason: reason.into(),
    }
}

fn invalid(path: &Path, (location, problem): Problem) -> SceneError {
    SceneError::Invalid {
        file: path.to_path_buf(),
        location,
        problem,
    }
}

pub(super) fn load_bytes(path: &Path, bytes: &[u8]) -> Result<Scene, SceneError> {
    if bytes.is_empty() {
        return Err(parse_error(path, "the file is empty"));
    }
    if bytes.starts_with(b"glTF") {
        container::check_glb(bytes).map_err(|r| parse_error(path, r))?;
    }
    let gltf = gltf::Gltf::from_slice_without_validation(bytes)
        .map_err(|e| parse_error(path, e.to_string()))?;
    let root = gltf.document.as_json();
    for ext in &root.extensions_required {
        if !SUPPORTED.contains(&ext.as_str()) {
            return Err(SceneError::UnsupportedExtension {
                file: path.to_path_buf(),
                extension: ext.clone(),
            });
        }
    }
    validate::check_json_references(root).map_err(|p| invalid(path, p))?;
    let blob = gltf.blob;
    let doc = gltf::Document::from_json(gltf.document.into_json())
        .map_err(|e| parse_error(path, e.to_string()))?;
    let base = path.parent().unwrap_or(Path::new("."));
    let buffers = load_buffers(path, base, &doc, blob)?;
    validate::check_accessors(&doc, &buffers).map_err(|p| invalid(path, p))?;
    let mut loader = Loader {
        base,
        doc: &doc,
        buffers: &buffers,
        warnings: Vec::new(),
        missing_uv0: 0,
    };
    let scene = loader.scene(path).map_err(|p| invalid(path, p))?;
    Ok(scene)
}

fn load_buffers(
    path: &Path,
    base: &Path,
    doc: &gltf::Document,
    mut blob: Option<Vec<u8>>,
) -> Result<Vec<Vec<u8>>, SceneError> {
    let mut out = Vec::new();
    for buffer in doc.buffers() {
        let here = format!("buffer {}", buffer.index());
        let data = match buffer.source() {
            gltf::buffer::Source::Bin => blob.take().ok_or_else(|| {
                invalid(
                    path,
                    (
                        here.clone(),
                        "has no uri and the file has no GLB BIN chunk".into(),
                    ),
                )
            })?,
            gltf::buffer::Source::Uri(uri) => {
                match container::resolve_uri(uri, base)
                    .map_err(|r| invalid(path, (here.clone(), r)))?
                {
                    Resource::Data(bytes, _) => bytes,
                    Resource::File(file) => crate::io::current()
                        .read_first(&file, buffer.length() as u64)
                        .map_err(|e| SceneError::Refused {
                            file: path.to_path_buf(),
                            what: here.clone(),
                            problem: e,
                        })?,
                }
            }
        };
        // A GLB BIN chunk may carry up to 3 bytes of padding; anything else is a mismatch.
        let bin = matches!(buffer.source(), gltf::buffer::Source::Bin);
        let ok = if bin {
            data.len() >= buffer.length() && data.len() <= buffer.length() + 3
        } else {
            data.len() >= buffer.length()
        };
        if !ok {
            return Err(invalid(
                path,
                (
                    here,
                    format!(
                        "byteLength is {} but the data has {} bytes",
                        buffer.length(),
                        data.len()
                    ),
                ),
            ));
        }
        out.push(data);
    }
    Ok(out)
}

struct Loader<'a> {
    base: &'a Path,
    doc: &'a gltf::Document,
    buffers: &'a [Vec<u8>],
    warnings: Vec<String>,
    missing_uv0: usize,
}

fn name_or(name: Option<&str>, kind: &str, index: usize) -> String {
    match name {
        Some(n) if !n.is_empty() => n.to_string(),
        _ => format!("{kind}_{index}"),
    }
}

fn all_finite(v: &[f32]) -> bool {
    v.iter().all(|x| x.is_finite())
}

impl<'a> Loader<'a> {
    fn buffer(&self, b: gltf::Buffer<'_>) -> Option<&'a [u8]> {
        self.buffers.get(b.index()).map(|v| v.as_slice())
    }

    fn scene(&mut self, path: &Path) -> Result<Scene, Problem> {
        for ext in self.doc.extensions_used() {
            if !SUPPORTED.contains(&ext) {
                self.warnings
                    .push(format!("extension {ext} is not supported and was ignored"));
            }
        }
        let materials = self.materials()?;
        let meshes = self
            .doc
            .meshes()
            .map(|m| self.mesh(m, &materials))
            .collect::<Result<Vec<_>, _>>()?;
        let cameras = self
            .doc
            .cameras()
            .map(camera)
            .collect::<Result<Vec<_>, _>>()?;
        let lights = match self.doc.lights() {
            Some(ls) => ls.map(light).collect::<Result<Vec<_>, _>>()?,
            None => Vec::new(),
        };
        let nodes = self
            .doc
            .nodes()
            .map(|n| self.node(n, &meshes))
            .collect::<Result<Vec<_>, _>>()?;
        let skins = self
            .doc
            .skins()
            .map(|s| self.skin(s))
            .collect::<Result<Vec<_>, _>>()?;
        self.check_skinned(&nodes, &meshes, &skins)?;
        let roots = self.roots(&nodes)?;
        let animations = self
            .doc
            .animations()
            .map(|a| self.animation(a, &nodes, &meshes))
            .collect::<Result<Vec<_>, _>>()?;
        if self.missing_uv0 > 0 {
            self.warnings.push(format!(
                "{} primitive(s) have no TEXCOORD_0: uv0 is (0, 0) there",
                self.missing_uv0
            ));
        }
        if !faults::places_a_mesh(&nodes, &roots) {
            self.warnings.push(format!(
                "the scene places no mesh ({} mesh(es) in the file, {} node(s) in its scene): \
                 the frame shows only the background",
                meshes.len(),
                roots.len()
            ));
        }
        Ok(Scene {
            source: Some(path.to_path_buf()),
            meshes,
            nodes,
            roots,
            materials,
            cameras,
            lights,
            skins,
            animations,
            warnings: std::mem::take(&mut self.warnings),
        })
    }

    fn mesh(&mut self, mesh: gltf::Mesh<'_>, materials: &[Material]) -> Result<Mesh, Problem> {
        let name = name_or(mesh.name(), "mesh", mesh.index());
        let mut primitives = Vec::new();
        let mut target_count: Option<usize> = None;
        for prim in mesh.primitives() {
            let here = format!("mesh {} '{name}' primitive {}", mesh.index(), prim.index());
            let targets = prim.morph_targets().len();
            if target_count.is_some_and(|c| c != targets) {
                return Err((
                    here,
                    "primitives of one mesh have different morph target counts".into(),
                ));
            }
            target_count = Some(targets);
            if let Some(p) = self.primitive(&prim, &here, materials)? {
                primitives.push(p);
            }
        }
        let targets = target_count.unwrap_or(0);
        let weights = match mesh.weights() {
            Some(w) if w.len() != targets => {
                return Err((
                    format!("mesh {} '{name}'", mesh.index()),
                    format!("has {} weights for {targets} morph targets", w.len()),
                ))
            }
            Some(w) => w.to_vec(),
            None => vec![0.0; targets],
        };
        Ok(Mesh {
            name,
            primitives,
            weights,
        })
    }

    fn primitive(
        &mut self,
        prim: &gltf::Primitive<'_>,
        here: &str,
        materials: &[Material],
    ) -> Result<Option<Primitive>, Problem> {
        let err = |p: String| (here.to_string(), p);
        let mode = prim.mode();
        if matches!(
            mode,
            Mode::Points | Mode::Lines | Mode::LineLoop | Mode::LineStrip
        ) {
            self.warnings.push(format!(
                "{here}: {mode:?} primitive skipped (only triangles render)"
            ));
            return Ok(None);
        }
        let buffers = self.buffers;
        let reader = prim.reader(|b| buffers.get(b.index()).map(|v| v.as_slice()));
        let positions: Vec<Vec3> = reader
            .read_positions()
            .ok_or_else(|| err("has no POSITION attribute".into()))?
            .map(Vec3::from_array)
            .collect();
        let n = positions.len();
        if let Some(i) = positions.iter().position(|p| !p.is_finite()) {
            return Err(err(format!("position {i} is not finite: {}", positions[i])));
        }
        self.warnings
            .extend(faults::declared_bounds(prim, &positions, here));
        let count_check = |what: &str, len: usize| {
            if len == n {
                Ok(())
            } else {
                Err(err(format!(
                    "{what} has {len} entries but POSITION has {n}"
                )))
            }
        };
        let indices: Vec<u32> = match reader.read_indices() {
            Some(i) => i.into_u32().collect(),
            None => (0..n as u32).collect(),
        };
        if let Some(&bad) = indices.iter().find(|&&i| i as usize >= n) {
            return Err(err(format!(
                "vertex index {bad} is out of range ({n} vertices)"
            )));
        }
        let mut triangles = Vec::with_capacity(indices.len() / 3);
        let leftover = match mode {
            Mode::TriangleStrip => {
                for i in 0..indices.len().saturating_sub(2) {
                    // Every other strip triangle is reversed to keep a consistent winding.
                    let (b, c) = if i % 2 == 0 {
                        (i + 1, i + 2)
                    } else {
                        (i + 2, i + 1)
                    };
                    triangles.push([indices[i], indices[b], indices[c]]);
                }
                indices.len() < 3 && !indices.is_empty()
            }
            Mode::TriangleFan => {
                for i in 1..indices.len().saturating_sub(1) {
                    triangles.push([indices[0], indices[i], indices[i + 1]]);
                }
                indices.len() < 3 && !indices.is_empty()
            }
            _ => {
                triangles.extend(indices.chunks_exact(3).map(|c| [c[0], c[1], c[2]]));
                !indices.len().is_multiple_of(3)
            }
        };
        if leftover {
            self.warnings.push(format!(
                "{here}: index count {} leaves trailing indices, dropped",
                indices.len()
            ));
        }
        triangles.retain(|[a, b, c]| a != b && b != c && a != c);

        let normals = match reader.read_normals() {
            Some(ns) => {
                let mut ns: Vec<Vec3> = ns.map(Vec3::from_array).collect();
                count_check("NORMAL", ns.len())?;
                let bad: Vec<usize> = (0..n)
                    .filter(|&i| !(ns[i].is_finite() && ns[i].length_squared() > 1e-12))
                    .collect();
                if !bad.is_empty() {
                    let smooth = Primitive::smooth_normals(&positions, &triangles);
                    for &i in &bad {
                        ns[i] = smooth[i];
                    }
                    self.warnings.push(format!(
                        "{here}: {} zero-length or non-finite normal(s) replaced by smooth normals",
                        bad.len()
                    ));
                }
                for v in ns.iter_mut() {
                    *v = v.normalize();
                }
                Some(ns)
            }
            None => None,
        };
        // glTF's UV origin is the top-left corner; shadetree's is the bottom-left (NODES.md §10).
        let uv = |set: u32| -> Result<Option<Vec<Vec2>>, Problem> {
            match reader.read_tex_coords(set) {
                Some(t) => {
                    let uv: Vec<Vec2> = t.into_f32().map(|[u, v]| Vec2::new(u, 1.0 - v)).collect();
                    count_check(&format!("TEXCOORD_{set}"), uv.len())?;
                    if !uv.iter().all(|v| v.is_finite()) {
                        return Err(err(format!("TEXCOORD_{set} has non-finite values")));
                    }
                    Ok(Some(uv))
                }
                None => Ok(None),
            }
        };
        let uv0 = uv(0)?;
        let uv1 = uv(1)?;
        let colors = match reader.read_colors(0) {
            Some(c) => {
                let c: Vec<Vec4> = c.into_rgba_f32().map(Vec4::from_array).collect();
                count_check("COLOR_0", c.len())?;
                if !c.iter().all(|v| v.is_finite()) {
                    return Err(err("COLOR_0 has non-finite values".into()));
                }
                Some(c)
            }
            None => None,
        };
        let mut morph_targets = Vec::new();
        for (t, (p, nm, _)) in reader.read_morph_targets().enumerate() {
            let positions: Vec<Vec3> = match p {
                Some(p) => p.map(Vec3::from_array).collect(),
                None => vec![Vec3::ZERO; n],
            };
            count_check(&format!("morph target {t} POSITION"), positions.len())?;
            let normals: Option<Vec<Vec3>> = nm.map(|x| x.map(Vec3::from_array).collect());
            if let Some(ns) = &normals {
                count_check(&format!("morph target {t} NORMAL"), ns.len())?;
            }
            let finite = positions.iter().all(|v| v.is_finite())
                && normals.iter().flatten().all(|v| v.is_finite());
            if !finite {
                return Err(err(format!("morph target {t} has non-finite values")));
            }
            morph_targets.push(MorphTarget { positions, normals });
        }
        let material = prim.material().index().map(|i| i as u32);
        if uv0.is_none() {
            self.missing_uv0 += 1;
        }
        let uses_uv1 =
            material.is_some_and(|m| materials[m as usize].textures().any(|t| t.tex_coord == 1));
        if uses_uv1 && uv1.is_none() {
            self.warnings.push(format!(
                "{here}: material reads TEXCOORD_1 but the primitive has none; uv1 is (0, 0)"
            ));
        }
        let skin = self.skin_weights(prim, n, here)?;
        let mut out = Primitive {
            positions,
            normals,
            uv0,
            uv1,
            colors,
            triangles,
            morph_targets,
            material,
            tangents: None,
            skin,
        };
        let normal_map = material.and_then(|m| materials[m as usize].normal_texture.as_ref());
        if let Some(t) = normal_map {
            out.tangents = self.tangents(prim, &out, t.tex_coord, here)?;
        }
        Ok(Some(out))
    }

    fn node(&mut self, node: gltf::Node<'_>, meshes: &[Mesh]) -> Result<Node, Problem> {
        let name = name_or(node.name(), "node", node.index());
        let here = || format!("node {} '{name}'", node.index());
        let transform = match node.transform() {
            gltf::scene::Transform::Matrix { matrix } => {
                let m = Mat4::from_cols_array_2d(&matrix);
                if !m.is_finite() {
                    return Err((here(), "matrix is not finite".into()));
                }
                if let Some(w) = faults::matrix(&m, &here()).map_err(|p| (here(), p))? {
                    self.warnings.push(w);
                }
                Transform::Matrix(m)
            }
            gltf::scene::Transform::Decomposed {
                translation,
                rotation,
                scale,
            } => {
                let (t, r, s) = (
                    Vec3::from_array(translation),
                    Quat::from_array(rotation),
                    Vec3::from_array(scale),
                );
                if !(t.is_finite() && r.is_finite() && s.is_finite()) || r.length() < 1e-6 {
                    return Err((
                        here(),
                        "translation/rotation/scale is not finite or the rotation is zero".into(),
                    ));
                }
                Transform::Trs {
                    translation: t,
                    rotation: r.normalize(),
                    scale: s,
                }
            }
        };
        let mesh = node.mesh().map(|m| m.index() as u32);
        let weights = node.weights().map(<[f32]>::to_vec);
        if let (Some(w), Some(m)) = (&weights, mesh) {
            let targets = meshes[m as usize].weights.len();
            if w.len() != targets {
                return Err((
                    here(),
                    format!("has {} weights for {targets} morph targets", w.len()),
                ));
            }
        }
        let instances = match node.extension_value("EXT_mesh_gpu_instancing") {
            Some(ext) => self.instances(ext).map_err(|p| (here(), p))?,
            None => Vec::new(),
        };
        Ok(Node {
            name,
            transform,
            children: node.children().map(|c| c.index() as u32).collect(),
            mesh,
            instances,
            camera: node.camera().map(|c| c.index() as u32),
            light: node.light().map(|l| l.index() as u32),
            weights,
            skin: node.skin().map(|s| s.index() as u32),
        })
    }

    /// EXT_mesh_gpu_instancing: per-instance TRS from float accessors.
    fn instances(&self, ext: &serde_json::Value) -> Result<Vec<Mat4>, String> {
        let attrs = ext
            .get("attributes")
            .and_then(|a| a.as_object())
            .ok_or("EXT_mesh_gpu_instancing without attributes")?;
        let accessor = |key: &str| -> Result<Option<gltf::Accessor<'a>>, String> {
            match attrs.get(key) {
                None => Ok(None),
                Some(v) => {
                    let i = v
                        .as_u64()
                        .ok_or_else(|| format!("EXT_mesh_gpu_instancing {key} is not an index"))?;
                    let acc = self.doc.accessors().nth(i as usize).ok_or_else(|| {
                        format!("EXT_mesh_gpu_instancing {key} accessor {i} does not exist")
                    })?;
                    if acc.data_type() != gltf::accessor::DataType::F32 {
                        return Err(format!(
                            "EXT_mesh_gpu_instancing {key}: only float accessors are supported"
                        ));
                    }
                    Ok(Some(acc))
                }
            }
        };
        let read3 = |key: &str, dims| -> Result<Option<Vec<Vec3>>, String> {
            match accessor(key)? {
                Some(a) if a.dimensions() == dims => Ok(Some(
                    gltf::accessor::Iter::<[f32; 3]>::new(a, |b| self.buffer(b))
                        .ok_or_else(|| format!("EXT_mesh_gpu_instancing {key} unreadable"))?
                        .map(Vec3::from_array)
                        .collect(),
                )),
                Some(_) => Err(format!("EXT_mesh_gpu_instancing {key} must be VEC3")),
                None => Ok(None),
            }
        };
        let t = read3("TRANSLATION", gltf::accessor::Dimensions::Vec3)?;
        let s = read3("SCALE", gltf::accessor::Dimensions::Vec3)?;
        let r: Option<Vec<Quat>> = match accessor("ROTATION")? {
            Some(a) if a.dimensions() == gltf::accessor::Dimensions::Vec4 => Some(
                gltf::accessor::Iter::<[f32; 4]>::new(a, |b| self.buffer(b))
                    .ok_or("EXT_mesh_gpu_instancing ROTATION unreadable")?
                    .map(|q| Quat::from_array(q).normalize())
                    .collect(),
            ),
            Some(_) => return Err("EXT_mesh_gpu_instancing ROTATION must be VEC4".into()),
            None => None,
        };
        let counts: Vec<usize> = [
            t.as_ref().map(Vec::len),
            s.as_ref().map(Vec::len),
            r.as_ref().map(Vec::len),
        ]
        .into_iter()
        .flatten()
        .collect();
        let count = counts.first().copied().unwrap_or(0);
        if counts.iter().any(|&c| c != count) {
            return Err("EXT_mesh_gpu_instancing attributes have different counts".into());
        }
        let out: Vec<Mat4> = (0..count)
            .map(|i| {
                Mat4::from_scale_rotation_translation(
                    s.as_ref().map_or(Vec3::ONE, |v| v[i]),
                    r.as_ref().map_or(Quat::IDENTITY, |v| v[i]),
                    t.as_ref().map_or(Vec3::ZERO, |v| v[i]),
                )
            })
            .collect();
        if !out.iter().all(|m| m.is_finite()) {
            return Err("EXT_mesh_gpu_instancing has non-finite values".into());
        }
        Ok(out)
    }

    fn roots(&mut self, nodes: &[Node]) -> Result<Vec<u32>, Problem> {
        let mut parent: Vec<Option<u32>> = vec![None; nodes.len()];
        for (i, n) in nodes.iter().enumerate() {
            for &c in &n.children {
                if let Some(p) = parent[c as usize] {
                    return Err((
                        format!("node {c} '{}'", nodes[c as usize].name),
                        format!(
                            "has two parents (nodes {p} and {i}); the hierarchy must be a tree"
                        ),
                    ));
                }
                parent[c as usize] = Some(i as u32);
            }
        }
        // A node that is its own ancestor never reaches a parentless root: it would make the
        // frame traversal loop, so refuse it here.
        for start in 0..nodes.len() {
            let mut at = start;
            let mut steps = 0;
            while let Some(p) = parent[at] {
                at = p as usize;
                steps += 1;
                if steps > nodes.len() {
                    return Err((
                        format!("node {start}"),
                        "is part of a cycle in the hierarchy".into(),
                    ));
                }
            }
        }
        let scene = self
            .doc
            .default_scene()
            .or_else(|| self.doc.scenes().next());
        match scene {
            Some(s) => {
                let roots: Vec<u32> = s.nodes().map(|n| n.index() as u32).collect();
                for &r in &roots {
                    if let Some(p) = parent[r as usize] {
                        return Err((
                            format!("scene {}", s.index()),
                            format!("root node {r} is also a child of node {p}"),
                        ));
                    }
                }
                Ok(roots)
            }
            None => {
                if !nodes.is_empty() {
                    self.warnings
                        .push("the file has no scene: rendering all parentless nodes".into());
                }
                Ok((0..nodes.len() as u32)
                    .filter(|&i| parent[i as usize].is_none())
                    .collect())
            }
        }
    }

    fn animation(
        &mut self,
        anim: gltf::Animation<'_>,
        nodes: &[Node],
        meshes: &[Mesh],
    ) -> Result<Animation, Problem> {
        let name = name_or(anim.name(), "animation", anim.index());
        let mut channels = Vec::new();
        for ch in anim.channels() {
            let here = format!("animation {} '{name}' channel {}", anim.index(), ch.index());
            match self.channel(&ch, nodes, meshes) {
                Ok(c) => channels.push(c),
                Err(why) => self
                    .warnings
                    .push(format!("{here}: {why}; channel dropped")),
            }
        }
        Ok(Animation { name, channels })
    }

    fn channel(
        &self,
        ch: &gltf::animation::Channel<'_>,
        nodes: &[Node],
        meshes: &[Mesh],
    ) -> Result<Channel, String> {
        use gltf::animation::util::ReadOutputs;
        let node = ch.target().node().index();
        let reader = ch.reader(|b| self.buffer(b));
        let times: Vec<f32> = reader.read_inputs().ok_or("no key times")?.collect();
        if times.is_empty() || !all_finite(&times) || times.windows(2).any(|w| w[1] <= w[0]) {
            return Err("key times are empty, not finite or not strictly increasing".into());
        }
        let (property, values): (Property, Vec<f32>) =
            match reader.read_outputs().ok_or("no key values")? {
                ReadOutputs::Translations(v) => (Property::Translation, v.flatten().collect()),
                ReadOutputs::Scales(v) => (Property::Scale, v.flatten().collect()),
                ReadOutputs::Rotations(v) => (Property::Rotation, v.into_f32().flatten().collect()),
                ReadOutputs::MorphTargetWeights(v) => (Property::Weights, v.into_f32().collect()),
            };
        if !all_finite(&values) {
            return Err("key values are not finite".into());
        }
        let interpolation = match ch.sampler().interpolation() {
            gltf::animation::Interpolation::Step => Interpolation::Step,
            gltf::animation::Interpolation::Linear => Interpolation::Linear,
            gltf::animation::Interpolation::CubicSpline => Interpolation::CubicSpline,
        };
        let groups = if interpolation == Interpolation::CubicSpline {
            3
        } else {
            1
        };
        let width = match property {
            Property::Translation | Property::Scale => 3,
            Property::Rotation => 4,
            Property::Weights => {
                let targets = nodes[node]
                    .mesh
                    .map_or(0, |m| meshes[m as usize].weights.len());
                if targets == 0 {
                    return Err("animates morph weights of a node without morph targets".into());
                }
                targets
            }
        };
        if values.len() != times.len() * groups * width {
            return Err(format!(
                "{} values for {} keys of width {width}",
                values.len(),
                times.len()
            ));
        }
        if property != Property::Weights && matches!(nodes[node].transform, Transform::Matrix(_)) {
            return Err("targets a node whose transform is a matrix".into());
        }
        Ok(Channel {
            node: node as u32,
            property,
            sampler: Sampler {
                interpolation,
                times,
                values,
                width,
            },
        })
    }
}

fn camera(cam: gltf::Camera<'_>) -> Result<CameraDef, Problem> {
    let name = name_or(cam.name(), "camera", cam.index());
    let here = || format!("camera {} '{name}'", cam.index());
    let projection = match cam.projection() {
        gltf::camera::Projection::Perspective(p) => {
            let (yfov, znear, zfar, aspect) = (p.yfov(), p.znear(), p.zfar(), p.aspect_ratio());
            if !(yfov.is_finite() && yfov > 0.0 && yfov < std::f32::consts::PI) {
                return Err((here(), format!("yfov {yfov} is not in (0, pi)")));
            }
            if !(znear.is_finite() && znear > 0.0) {
                return Err((here(), format!("znear {znear} must be finite and > 0")));
            }
            if let Some(f) = zfar {
                if !(f.is_finite() && f > znear) {
                    return Err((
                        here(),
                        format!("zfar {f} must be finite and > znear {znear}"),
                    ));
                }
            }
            if let Some(a) = aspect {
                if !(a.is_finite() && a > 0.0) {
                    return Err((here(), format!("aspectRatio {a} must be finite and > 0")));
                }
            }
            Projection::Perspective {
                yfov,
                aspect,
                znear,
                zfar,
            }
        }
        gltf::camera::Projection::Orthographic(o) => {
            let (xmag, ymag, znear, zfar) = (o.xmag(), o.ymag(), o.znear(), o.zfar());
            if !(xmag.is_finite() && ymag.is_finite() && xmag != 0.0 && ymag != 0.0) {
                return Err((
                    here(),
                    format!("xmag {xmag} / ymag {ymag} must be finite and non-zero"),
                ));
            }
            if !(znear.is_finite() && znear >= 0.0 && zfar.is_finite() && zfar > znear) {
                return Err((
                    here(),
                    format!("znear {znear} / zfar {zfar} need 0 <= znear < zfar"),
                ));
            }
            Projection::Orthographic {
                xmag,
                ymag,
                znear,
                zfar,
            }
        }
    };
    Ok(CameraDef { name, projection })
}

fn light(l: gltf::khr_lights_punctual::Light<'_>) -> Result<LightDef, Problem> {
    use gltf::khr_lights_punctual::Kind;
    let name = name_or(l.name(), "light", l.index());
    let here = || format!("light {} '{name}'", l.index());
    let shape = match l.kind() {
        Kind::Directional => LightShape::Directional,
        Kind::Point => LightShape::Point,
        Kind::Spot {
            inner_cone_angle: inner,
            outer_cone_angle: outer,
        } => {
            if !(inner >= 0.0 && inner < outer && outer <= std::f32::consts::FRAC_PI_2) {
                return Err((
                    here(),
                    format!("spot cone angles inner {inner} / outer {outer} need 0 <= inner < outer <= pi/2"),
                ));
            }
            LightShape::Spot { inner, outer }
        }
    };
    let color = Vec3::from_array(l.color());
    let intensity = l.intensity();
    if !(color.is_finite()
        && color.min_element() >= 0.0
        && intensity.is_finite()
        && intensity >= 0.0)
    {
        return Err((
            here(),
            "colour and intensity must be finite and >= 0".into(),
        ));
    }
    let range = match (shape, l.range()) {
        // glTF: range is ignored for directional lights (the validator only notes it).
        (LightShape::Directional, _) => None,
        (_, Some(r)) if !(r.is_finite() && r > 0.0) => {
            return Err((here(), format!("range {r} must be finite and > 0")))
        }
        (_, r) => r,
    };
    Ok(LightDef {
        name,
        shape,
        color,
        intensity,
        range,
    })
}
