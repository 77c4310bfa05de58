//! Wavefront OBJ import (`.obj` with its `.mtl` libraries and their textures) into a
//! [`Scene`], through `tobj`.
//!
//! Every `o`/`g` group and `usemtl` run becomes a mesh of one primitive under a root node of
//! its own (identity transform: OBJ has no hierarchy); faces are fanned into triangles and
//! corners sharing a position, uv and normal share a vertex. OBJ's conventions are the
//! scene's: +Y up, counter-clockwise fronts, uvs with a bottom-left origin (no flip). An OBJ
//! has no camera or light, so the renderer frames it and lights it as it does a glTF without
//! them.
//!
//! | problem | decision |
//! |---|---|
//! | the OBJ, an MTL or a texture outside the allowed folders, missing, or not a regular file | error at the line that names it |
//! | more triangles than the budget allows | refused before it is parsed (exit 2) |
//! | face index 0 or past the vertices, uvs or normals defined above it | error at its line |
//! | position, uv or normal not a finite number (`nan`, `inf`, past f32) | error at its line |
//! | a face of fewer than 3 corners, a line `tobj` cannot read | error at its line |
//! | MTL colour not finite | error at the material's line |
//! | `l` / `p` (lines, points) | skipped, warning |
//! | `usemtl` naming no material of the libraries | default material, warning |
//! | normal of zero length | the primitive's normals generated smooth instead, warning |
//! | no face at all | error |

mod lines;
mod mtl;
mod scan;

use std::cell::RefCell;
use std::path::{Path, PathBuf};

use glam::{Vec2, Vec3, Vec4};

use super::error::SceneError;
use super::material::Material;
use super::mesh::{Mesh, Primitive};
use super::node::{Node, Transform};
use super::Scene;
use lines::Lines;

/// A refusal at a line of the OBJ or one of its MTL files.
pub struct At {
    file: PathBuf,
    line: usize,
    problem: String,
    hint: Option<String>,
}

impl At {
    fn new(file: &Path, line: usize, problem: impl Into<String>) -> At {
        At {
            file: file.to_path_buf(),
            line,
            problem: problem.into(),
            hint: None,
        }
    }

    fn hint(mut self, hint: &str) -> At {
        self.hint = Some(hint.to_string());
        self
    }
}

impl From<At> for SceneError {
    fn from(a: At) -> SceneError {
        SceneError::Line {
            file: a.file,
            line: a.line,
            problem: crate::io::escape_line(&a.problem).into_owned(),
            hint: a.hint,
        }
    }
}

/// Loads an OBJ file. Never panics, whatever the files hold.
pub fn load(path: &Path) -> Result<Scene, SceneError> {
    let bytes = Scene::read_file(path, "an OBJ file")?;
    let text = String::from_utf8(bytes).map_err(|e| {
        At::new(
            path,
            line_at(e.as_bytes(), e.utf8_error().valid_up_to()),
            "not UTF-8 text",
        )
    })?;
    let found = scan::scan(&text).map_err(|b| At::new(path, b.line, b.problem))?;
    crate::budget::check(
        crate::budget::Limit::Triangles,
        found.triangles,
        "its faces",
    )
    .map_err(|source| SceneError::Budget {
        file: path.to_path_buf(),
        source,
    })?;
    if found.triangles == 0 {
        return Err(At::new(path, 1, "the OBJ has no face (`f` line)")
            .hint("an OBJ of only points or lines has no surface to render")
            .into());
    }
    let mut warnings: Vec<String> = found
        .curves
        .iter()
        .map(|l| {
            format!(
                "{}:{l}: a line or point (`l`, `p`) is not a surface: skipped",
                path.display()
            )
        })
        .collect();
    let text = without_lines(text, &found.curves);
    let (models, libraries) = parse(path, &text, &found)?;
    let mut scene = Scene {
        source: Some(path.to_path_buf()),
        ..Scene::default()
    };
    for lib in &libraries {
        for m in &lib.materials {
            scene.add_material(lib.material(m)?);
        }
    }
    unknown_materials(path, &found, &scene.materials, &mut warnings);
    let names: Vec<String> = libraries
        .iter()
        .flat_map(|l| l.materials.iter().map(|m| m.name.clone()))
        .collect();
    for model in models {
        let material = model
            .mesh
            .material_id
            .and_then(|i| names.get(i))
            .and_then(|n| scene.material_index(n));
        let name = model.name.clone();
        let prim = primitive(model.mesh, material, &name, &mut warnings);
        scene.meshes.push(Mesh {
            name: name.clone(),
            primitives: vec![prim],
            weights: Vec::new(),
        });
        let mut node = Node::new(&name, Transform::Matrix(glam::Mat4::IDENTITY));
        node.mesh = Some((scene.meshes.len() - 1) as u32);
        scene.push_root(node);
    }
    scene.warnings = warnings;
    Ok(scene)
}

/// The 1-based line of byte `at`.
fn line_at(bytes: &[u8], at: usize) -> usize {
    bytes[..at].iter().filter(|&&b| b == b'\n').count() + 1
}

/// The text with its `l`/`p` lines made comments (their line numbers kept), which `tobj`
/// would otherwise mix into the triangles.
fn without_lines(text: String, curves: &[usize]) -> String {
    if curves.is_empty() {
        return text;
    }
    text.split('\n')
        .enumerate()
        .map(|(i, l)| {
            if curves.binary_search(&(i + 1)).is_ok() {
                "#"
            } else {
                l
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// `tobj`'s models, and the libraries the `mtllib` lines name, read through the policy.
fn parse(
    path: &Path,
    text: &str,
    found: &scan::Scan,
) -> Result<(Vec<tobj::Model>, Vec<mtl::Library>), SceneError> {
    let libraries = RefCell::new(Vec::new());
    let failed: RefCell<Option<At>> = RefCell::new(None);
    let next = RefCell::new(found.mtllibs.iter());
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ..Default::default()
    };
    let mut reader = Lines::new(text.as_bytes());
    let result = tobj::load_obj_buf(&mut reader, &options, |_| {
        // tobj asks for the libraries in file order, the order the scan noted them.
        let (line, name) = next
            .borrow_mut()
            .next()
            .map(|(l, n)| (*l, n.as_str()))
            .unwrap_or((1, ""));
        match mtl::read(path, line, name) {
            Ok(lib) => {
                let mut map = std::collections::HashMap::new();
                for (i, m) in lib.materials.iter().enumerate() {
                    map.insert(m.name.clone(), i);
                }
                let mats = lib.materials.clone();
                libraries.borrow_mut().push(lib);
                Ok((mats, map))
            }
            Err(at) => {
                failed.borrow_mut().get_or_insert(at);
                Err(tobj::LoadError::OpenFileFailed)
            }
        }
    });
    if let Some(at) = failed.into_inner() {
        return Err(at.into());
    }
    let (models, _) =
        result.map_err(|e| At::new(path, reader.line(), format!("not a valid OBJ line: {e}")))?;
    Ok((models, libraries.into_inner()))
}

/// A warning per `usemtl` that names no material of the libraries.
fn unknown_materials(
    path: &Path,
    found: &scan::Scan,
    materials: &[Material],
    warnings: &mut Vec<String>,
) {
    for (line, name) in &found.usemtls {
        if !materials.iter().any(|m| &m.name == name) {
            warnings.push(format!(
                "{}:{line}: usemtl `{}`: no material library defines it; the default material is used",
                path.display(),
                crate::io::escape_line(name)
            ));
        }
    }
}

/// The scene primitive of a `tobj` mesh (single-indexed, triangulated).
fn primitive(
    m: tobj::Mesh,
    material: Option<u32>,
    name: &str,
    warnings: &mut Vec<String>,
) -> Primitive {
    let n = m.positions.len() / 3;
    let positions: Vec<Vec3> = m.positions.chunks_exact(3).map(Vec3::from_slice).collect();
    let uv0 = (m.texcoords.len() == 2 * n)
        .then(|| m.texcoords.chunks_exact(2).map(Vec2::from_slice).collect());
    let colors = (m.vertex_color.len() == 3 * n).then(|| {
        m.vertex_color
            .chunks_exact(3)
            .map(|c| Vec4::new(c[0], c[1], c[2], 1.0))
            .collect()
    });
    let mut normals: Option<Vec<Vec3>> = (m.normals.len() == 3 * n).then(|| {
        m.normals
            .chunks_exact(3)
            .map(|c| Vec3::from_slice(c).normalize_or_zero())
            .collect()
    });
    if normals.as_ref().is_some_and(|ns| ns.contains(&Vec3::ZERO)) {
        warnings.push(format!(
            "object `{}`: a normal of zero length; smooth normals are generated instead",
            crate::io::escape_line(name)
        ));
        normals = None;
    }
    let triangles = m
        .indices
        .chunks_exact(3)
        .map(|t| [t[0], t[1], t[2]])
        .collect();
    Primitive {
        positions,
        normals,
        uv0,
        colors,
        triangles,
        material,
        ..Primitive::default()
    }
}
