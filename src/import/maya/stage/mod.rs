//! `import maya --scene`: the `.ma`'s meshes, camera and lights as a recipe beside the
//! shaders, where they are plain enough to read.
//!
//! | Maya | recipe |
//! |---|---|
//! | `polyCube` / `polySphere` / `polyPlane` / `polyCylinder` feeding a mesh | `[[object]]` `box` / `sphere` / `plane` / `lathe`, placed by its transforms |
//! | a `mesh` with its own vertices and faces | a group of `scene.obj` (world space), `gltf = "scene.obj"` |
//! | the mesh's shading group's material | `[[shading.assign]] object = ...` with that material's shader |
//! | the first camera that is not `persp`/`top`/`front`/`side` (else `persp`) | `[camera]` position, look_at (centre of interest), up, vertical fov from focal length and aperture |
//! | `directionalLight`, `pointLight`, `spotLight`, `areaLight` | `[[light]]` directional, point, spot, rect |
//!
//! Anything else (another creation node, an orthographic camera, an ambient light, a mesh fed
//! by a node it cannot follow) is a warning at its statement. Mesh counts that do not add up
//! are errors there ([`mesh`]); the triangles are counted against the budget before any text
//! is written.

pub mod dag;
pub mod mesh;
mod view;

use std::fmt::Write;

use super::scene::Scene;
use super::{Error, Shader, Warning};

/// What `--scene` writes beside the shaders.
pub struct Staged {
    pub recipe: String,
    /// `scene.obj`, when a mesh has geometry of its own.
    pub obj: Option<String>,
    pub warnings: Vec<Warning>,
}

/// The OBJ file the recipe names (beside it).
pub const OBJ_NAME: &str = "scene.obj";

/// A TOML string (names are data: quoted and escaped by the TOML writer).
fn quote(s: &str) -> String {
    toml::Value::String(s.to_string()).to_string()
}

fn list(v: impl IntoIterator<Item = f32>) -> String {
    let items: Vec<String> = v.into_iter().map(|x| format!("{}", round(x))).collect();
    format!("[{}]", items.join(", "))
}

/// Four decimals (a micron of Maya's centimetres, a ten-thousandth of a degree): the text
/// stays readable, and float noise such as 89.99999 degrees reads as what was meant.
fn round(x: f32) -> f32 {
    let r = (x * 1e4).round() / 1e4;
    if r == 0.0 {
        0.0
    } else {
        r
    }
}

/// The recipe (and OBJ) of `scene`, whose materials became `shaders`; `source` names the
/// `.ma` in the header comment.
pub fn stage(scene: &Scene, shaders: &[Shader], source: &str) -> Result<Staged, Error> {
    let mut st = Stage {
        scene,
        shaders,
        recipe: String::new(),
        objects: String::new(),
        obj: String::new(),
        base: mesh::Base::default(),
        triangles: 0,
        warnings: Vec::new(),
    };
    let _ = writeln!(
        st.recipe,
        "# The scene of {} (shadetree import maya --scene): its meshes, camera and lights.",
        crate::io::escape_line(source)
    );
    for (i, n) in scene.nodes.iter().enumerate() {
        if n.ty == "mesh" {
            st.mesh(i)?;
        }
    }
    crate::budget::check(
        crate::budget::Limit::Triangles,
        st.triangles,
        "the scene's meshes",
    )
    .map_err(|e| Error::new(0, 0, e.to_string()))?;
    let obj = (!st.obj.is_empty()).then(|| std::mem::take(&mut st.obj));
    if obj.is_some() {
        let _ = writeln!(st.recipe, "gltf = {}", quote(OBJ_NAME));
    }
    let _ = writeln!(st.recipe, "width = 640\nheight = 480\nspp = 16");
    let camera = view::camera(scene, &mut st.warnings);
    let lights = view::lights(scene, &mut st.warnings);
    st.recipe.push_str(&camera);
    st.recipe.push_str(&st.objects.clone());
    st.recipe.push_str(&lights);
    Ok(Staged {
        recipe: st.recipe,
        obj,
        warnings: st.warnings,
    })
}

struct Stage<'a> {
    scene: &'a Scene,
    shaders: &'a [Shader],
    recipe: String,
    /// `[[object]]` and `[[shading.assign]]` tables, after the top-level keys.
    objects: String,
    obj: String,
    base: mesh::Base,
    triangles: u64,
    warnings: Vec<Warning>,
}

/// The creation nodes a mesh may come from, through at most this many modifiers.
const MAX_HISTORY: usize = 64;

impl Stage<'_> {
    fn warn(&mut self, node: usize, message: String) {
        self.warnings.push(Warning {
            at: self.scene.nodes[node].at,
            message,
        });
    }

    fn mesh(&mut self, node: usize) -> Result<(), Error> {
        let s = self.scene;
        let holder = dag::holder(s, node);
        let name = s.nodes[holder].name.clone();
        let world = dag::world(s, holder);
        if let Some(data) = mesh::gather(s, node)? {
            // Names are data: a control character (a newline) would end the `o` line early.
            let name: String = name
                .trim()
                .chars()
                .map(|c| if c.is_control() { '_' } else { c })
                .collect();
            let (text, tris, base) = mesh::obj(&data, &name, world, self.base);
            self.obj.push_str(&text);
            self.base = base;
            self.triangles += tris;
            self.assign(node, &name);
            return Ok(());
        }
        let Some(maker) = self.creator(node) else {
            let m = format!("mesh `{}` has no geometry of its own nor a creation node this importer reads; left out", s.nodes[node].name);
            self.warn(node, m);
            return Ok(());
        };
        let Some((shape, tris, local)) = view::shape(&s.nodes[maker]) else {
            let m = format!("`{}` ({}) is not converted; mesh `{}` is left out (polyCube, polySphere, polyPlane and polyCylinder are)", s.nodes[maker].name, s.nodes[maker].ty, s.nodes[node].name);
            self.warn(maker, m);
            return Ok(());
        };
        self.triangles += tris;
        let placed = world * glam::Mat4::from_scale(local);
        let (scale, rot, t) = placed.to_scale_rotation_translation();
        let (x, y, z) = rot.to_euler(glam::EulerRot::XYZ);
        let o = &mut self.objects;
        let _ = writeln!(o, "\n[[object]]\nname = {}\n{shape}", quote(&name));
        let _ = writeln!(o, "translate = {}", list(t.to_array()));
        let _ = writeln!(o, "rotate = {}", list([x, y, z].map(f32::to_degrees)));
        let _ = writeln!(o, "scale = {}", list(scale.to_array()));
        self.assign(node, &name);
        Ok(())
    }

    /// The creation node upstream of a mesh's input, through modifiers' first inputs.
    fn creator(&self, node: usize) -> Option<usize> {
        let s = self.scene;
        let mut at = node;
        for _ in 0..MAX_HISTORY {
            let input = ["i", "inMesh", "ip", "inputPolymesh", "ig", "inputGeometry"]
                .iter()
                .find_map(|k| s.input(at, k))?;
            at = input.src;
            if s.nodes[at].ty.starts_with("poly")
                && s.input(at, "ip").is_none()
                && s.input(at, "inputPolymesh").is_none()
            {
                return Some(at);
            }
        }
        None
    }

    /// `[[shading.assign]]` of the shader of the material `node`'s shading group holds.
    fn assign(&mut self, node: usize, object: &str) {
        let s = self.scene;
        let holder = dag::holder(s, node);
        let group = s.conns.iter().find(|c| {
            (c.src == node || c.src == holder)
                && (c.src_attr.starts_with("iog") || c.src_attr.starts_with("instObjGroups"))
                && s.nodes[c.dst].ty == "shadingEngine"
        });
        let Some(group) = group else {
            return;
        };
        let material = s.input(group.dst, "surfaceShader").map(|c| c.src);
        let shader = material.and_then(|m| {
            self.shaders
                .iter()
                .find(|sh| sh.material == s.nodes[m].name)
        });
        if let Some(sh) = shader {
            let _ = writeln!(
                self.objects,
                "\n[[shading.assign]]\nobject = {}\ngraph = {}",
                quote(object),
                quote(&format!("{}.shade", sh.name))
            );
        }
    }
}
