//! `[[animate]]` targets, parsed once into a typed [`Target`], and the [`Track`]s that key them.

use glam::Vec3;

use glam::{Quat, Vec4};

use super::error::{RecipeError, Source};
use super::schema::{AnimateSpec, Interp};
use super::{Binding, GraphSpec};
use crate::io::listing;
use crate::scene::animation::{Interpolation, Sampler};
use crate::scene::{CameraChoice, FrameEdits, LightKind, Material, Scene, SceneLight, Transform};

/// A light property a track drives.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LightProperty {
    Direction,
    Position,
    Color,
    Intensity,
}

/// A property of the recipe's look-at camera.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CameraProperty {
    Position,
    LookAt,
    Fov,
}

/// A part of a node's placement.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrsProperty {
    Translate,
    /// XYZ Euler angles in degrees.
    Rotate,
    Scale,
}

/// What one `[[animate]]` drives.
#[derive(Debug, Clone, PartialEq)]
pub enum Target {
    /// A property of the recipe light at this index.
    Light {
        light: usize,
        property: LightProperty,
    },
    /// A property of the look-at camera.
    Camera(CameraProperty),
    /// The placement of a node (a recipe object or a glTF TRS node).
    Object { node: u32, property: TrsProperty },
    /// The base colour factor of a material (3 or 4 values).
    BaseColor { material: u32 },
    /// A parameter of the graph at this index of the recipe's graphs.
    Param { graph: usize, name: String },
    /// The morph weights of these nodes.
    Weights { nodes: Vec<u32> },
}

/// The keyed values of one frame, for the job runner to render with.
#[derive(Debug, Clone)]
pub struct FrameState {
    pub lights: Vec<SceneLight>,
    pub camera: CameraChoice,
    /// The scene's materials with keyed colours (`None`: unchanged).
    pub materials: Option<Vec<Material>>,
    pub edits: FrameEdits,
    /// Graph parameter overrides: graph index, name, value as `--set` spells it.
    pub params: Vec<(usize, String, String)>,
}

impl FrameState {
    /// The state before any track applies.
    pub fn new(lights: &[SceneLight], camera: &CameraChoice) -> FrameState {
        FrameState {
            lights: lights.to_vec(),
            camera: camera.clone(),
            materials: None,
            edits: FrameEdits::default(),
            params: Vec::new(),
        }
    }

    /// Applies every track at `frame`.
    pub fn apply(&mut self, tracks: &[Track], frame: f32, scene: &Scene) {
        for t in tracks {
            let v = t.at(frame);
            match &t.target {
                Target::Light { .. } | Target::Camera(_) => {
                    apply_light_or_camera(&t.target, &v, &mut self.lights, &mut self.camera)
                }
                Target::Object { node, property } => {
                    let e = self.edits.trs_mut(*node);
                    let v3 = Vec3::new(v[0], v[1], v[2]);
                    match property {
                        TrsProperty::Translate => e.translation = Some(v3),
                        TrsProperty::Rotate => e.rotation = Some(euler_degrees(v3)),
                        TrsProperty::Scale => e.scale = Some(v3),
                    }
                }
                Target::BaseColor { material } => {
                    let m = self
                        .materials
                        .get_or_insert_with(|| scene.materials.clone());
                    let c = &mut m[*material as usize].base_color;
                    *c = Vec4::new(v[0], v[1], v[2], v.get(3).copied().unwrap_or(c.w));
                }
                Target::Param { graph, name } => {
                    self.params.push((*graph, name.clone(), param_text(&v)))
                }
                Target::Weights { nodes } => {
                    for &n in nodes {
                        self.edits.weights.push((n, v.clone()));
                    }
                }
            }
        }
    }
}

/// XYZ Euler angles in degrees as the recipe's `rotate` reads them.
pub fn euler_degrees(r: Vec3) -> Quat {
    let r = r.to_array().map(f32::to_radians);
    Quat::from_euler(glam::EulerRot::XYZ, r[0], r[1], r[2])
}

/// A keyed parameter value spelled as `--set` takes it.
fn param_text(v: &[f32]) -> String {
    match v {
        [x] => format!("{x}"),
        [x, y] => format!("vec2({x}, {y})"),
        _ => format!("rgb({}, {}, {})", v[0], v[1], v[2]),
    }
}

/// A keyed target: values by frame number, from the one keyframe implementation.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    pub target: Target,
    pub sampler: Sampler,
}

impl Track {
    /// The value at `frame`.
    pub fn at(&self, frame: f32) -> Vec<f32> {
        let mut out = vec![0.0; self.sampler.width];
        self.sampler.sample(frame, false, &mut out);
        out
    }
}

/// What targets may name.
pub struct Names<'a> {
    pub lights: &'a [SceneLight],
    pub camera: &'a CameraChoice,
    pub scene: &'a Scene,
    pub graphs: &'a [GraphSpec],
}

/// Parses one `[[animate]]` into a track, checking the target names something and the keys
/// have the target's width.
pub fn track(spec: &AnimateSpec, names: &Names, src: &Source) -> Result<Track, RecipeError> {
    let span = spec.target.span();
    let name = spec.target.get_ref();
    let target = parse(name, names).map_err(|m| src.error(span.clone(), m))?;
    let keys_span = spec.keys.span();
    let keys = spec.keys.get_ref();
    if keys.is_empty() {
        return Err(src.error(keys_span, format!("animate '{name}': no keys")));
    }
    let mut keys: Vec<(f32, Vec<f32>)> = keys.iter().map(|(f, v)| (*f, v.values())).collect();
    keys.sort_by(|a, b| a.0.total_cmp(&b.0));
    if let Some(w) = keys.windows(2).find(|w| w[0].0 == w[1].0) {
        return Err(src.error(
            keys_span,
            format!("animate '{name}': two keys at frame {}", w[0].0),
        ));
    }
    let widths = target_widths(&target, names.scene);
    let width = if widths.contains(&keys[0].1.len()) {
        keys[0].1.len()
    } else {
        widths[0]
    };
    if let Some((f, v)) = keys.iter().find(|(_, v)| v.len() != width) {
        let want: Vec<String> = widths.iter().map(usize::to_string).collect();
        return Err(src.error(
            keys_span,
            format!(
                "animate '{name}': keys need {} value{}; the key at frame {f} has {}",
                want.join(" or "),
                if widths == [1] { "" } else { "s" },
                v.len()
            ),
        ));
    }
    Ok(Track {
        target,
        sampler: sampler(spec.interpolation, &keys, width),
    })
}

/// The keys as a sampler of the scene's animation module; `smooth` becomes a cubic Hermite
/// spline with Catmull-Rom tangents inside and flat tangents at the ends.
pub fn sampler(interp: Interp, keys: &[(f32, Vec<f32>)], width: usize) -> Sampler {
    let times: Vec<f32> = keys.iter().map(|k| k.0).collect();
    let (interpolation, values) = match interp {
        Interp::Step => (Interpolation::Step, keys.concat_values()),
        Interp::Linear => (Interpolation::Linear, keys.concat_values()),
        Interp::Smooth => {
            let n = keys.len();
            let mut values = Vec::with_capacity(3 * n * width);
            for k in 0..n {
                let tangent: Vec<f32> = if k == 0 || k + 1 == n {
                    vec![0.0; width]
                } else {
                    let dt = times[k + 1] - times[k - 1];
                    (0..width)
                        .map(|i| (keys[k + 1].1[i] - keys[k - 1].1[i]) / dt)
                        .collect()
                };
                values.extend_from_slice(&tangent);
                values.extend_from_slice(&keys[k].1);
                values.extend_from_slice(&tangent);
            }
            (Interpolation::CubicSpline, values)
        }
    };
    Sampler {
        interpolation,
        times,
        values,
        width,
    }
}

trait Concat {
    fn concat_values(&self) -> Vec<f32>;
}

impl Concat for [(f32, Vec<f32>)] {
    fn concat_values(&self) -> Vec<f32> {
        self.iter().flat_map(|k| k.1.iter().copied()).collect()
    }
}

/// The value widths a target takes (the first is the one to ask for).
fn target_widths(t: &Target, scene: &Scene) -> Vec<usize> {
    match t {
        Target::Light {
            property: LightProperty::Intensity,
            ..
        }
        | Target::Camera(CameraProperty::Fov) => vec![1],
        Target::Light { .. } | Target::Camera(_) | Target::Object { .. } => vec![3],
        Target::BaseColor { .. } => vec![3, 4],
        Target::Param { .. } => vec![1, 2, 3],
        Target::Weights { nodes } => vec![morph_count(scene, nodes[0])],
    }
}

fn morph_count(scene: &Scene, node: u32) -> usize {
    let mesh = scene.nodes[node as usize]
        .mesh
        .map(|m| &scene.meshes[m as usize]);
    mesh.and_then(|m| m.primitives.first())
        .map_or(0, |p| p.morph_targets.len())
}

const FORMS: &str = "light.NAME.PROPERTY, camera.PROPERTY, object.NAME.(translate|rotate|scale), \
                     material.NAME.base_color, param.NAME, param.WHO.NAME or mesh.NAME.weights";

fn parse(target: &str, names: &Names) -> Result<Target, String> {
    let parts: Vec<&str> = target.split('.').collect();
    match parts.as_slice() {
        ["light", name, prop] => light_target(target, name, prop, names.lights),
        ["camera", prop] => {
            if !matches!(names.camera, CameraChoice::LookAt { .. }) {
                return Err(format!(
                    "animate '{target}': needs a [camera] with position and look_at"
                ));
            }
            let p = match *prop {
                "position" => CameraProperty::Position,
                "look_at" => CameraProperty::LookAt,
                "fov" => CameraProperty::Fov,
                _ => {
                    return Err(format!(
                        "animate '{target}': unknown camera property `{prop}`; \
                         use position, look_at or fov"
                    ))
                }
            };
            Ok(Target::Camera(p))
        }
        ["object", name, prop] => object_target(target, name, prop, names.scene),
        ["material", name, "base_color"] => {
            let material = names.scene.material_index(name).ok_or_else(|| {
                format!(
                    "animate '{target}': no material called '{name}'; materials: {}",
                    listing(names.scene.materials.iter().map(|m| m.name.as_str()))
                )
            })?;
            Ok(Target::BaseColor { material })
        }
        ["param", name] => Ok(Target::Param {
            graph: 0,
            name: name.to_string(),
        }),
        ["param", who, name] => {
            let graph = names
                .graphs
                .iter()
                .rposition(|g| match &g.binding {
                    Binding::Material(m) | Binding::Object(m) => m == who,
                    Binding::Default => false,
                })
                .ok_or_else(|| {
                    let bound = names.graphs.iter().filter_map(|g| match &g.binding {
                        Binding::Material(m) | Binding::Object(m) => Some(m.as_str()),
                        Binding::Default => None,
                    });
                    format!(
                        "animate '{target}': no graph is assigned to a material or object \
                         called '{who}'; assigned: {} (param.NAME keys the [shading] graph)",
                        listing(bound)
                    )
                })?;
            Ok(Target::Param {
                graph,
                name: name.to_string(),
            })
        }
        ["mesh", name, "weights"] => weights_target(target, name, names.scene),
        _ => Err(format!("animate target '{target}' is not {FORMS}")),
    }
}

fn object_target(target: &str, name: &str, prop: &str, scene: &Scene) -> Result<Target, String> {
    let property = match prop {
        "translate" => TrsProperty::Translate,
        "rotate" => TrsProperty::Rotate,
        "scale" => TrsProperty::Scale,
        _ => {
            return Err(format!(
                "animate '{target}': unknown object property `{prop}`; \
                 use translate, rotate or scale"
            ))
        }
    };
    let Some(node) = scene.nodes.iter().position(|n| n.name == name) else {
        return Err(format!(
            "animate '{target}': no object called '{name}'; objects: {}",
            listing(
                scene
                    .nodes
                    .iter()
                    .filter(|n| n.mesh.is_some())
                    .map(|n| n.name.as_str())
            )
        ));
    };
    if !matches!(scene.nodes[node].transform, Transform::Trs { .. }) {
        return Err(format!(
            "animate '{target}': node '{name}' is placed by a matrix, which has no {prop} to key"
        ));
    }
    Ok(Target::Object {
        node: node as u32,
        property,
    })
}

fn weights_target(target: &str, name: &str, scene: &Scene) -> Result<Target, String> {
    let with_mesh = |n: &&crate::scene::Node| n.mesh.is_some();
    let mut nodes: Vec<u32> = scene
        .nodes
        .iter()
        .enumerate()
        .filter(|(_, n)| n.name == name && n.mesh.is_some())
        .map(|(i, _)| i as u32)
        .collect();
    if nodes.is_empty() {
        if let Some(m) = scene.meshes.iter().position(|m| m.name == name) {
            nodes = (0..scene.nodes.len() as u32)
                .filter(|&i| scene.nodes[i as usize].mesh == Some(m as u32))
                .collect();
        }
    }
    if nodes.is_empty() {
        return Err(format!(
            "animate '{target}': no mesh or node with a mesh called '{name}'; meshes: {}",
            listing(
                scene
                    .nodes
                    .iter()
                    .filter(with_mesh)
                    .map(|n| n.name.as_str())
            )
        ));
    }
    if morph_count(scene, nodes[0]) == 0 {
        return Err(format!(
            "animate '{target}': mesh '{name}' has no morph targets"
        ));
    }
    Ok(Target::Weights { nodes })
}

fn light_target(
    target: &str,
    name: &str,
    prop: &str,
    lights: &[SceneLight],
) -> Result<Target, String> {
    let Some(light) = lights.iter().position(|l| l.name() == name) else {
        return Err(format!(
            "animate '{target}': no [[light]] called '{name}'; lights: {}",
            listing(lights.iter().map(SceneLight::name))
        ));
    };
    let property = match prop {
        "direction" => LightProperty::Direction,
        "position" => LightProperty::Position,
        "color" => LightProperty::Color,
        "intensity" => LightProperty::Intensity,
        _ => {
            return Err(format!(
                "animate '{target}': unknown light property `{prop}`; \
                 use direction, position, color or intensity"
            ))
        }
    };
    let l = &lights[light];
    let has = |p: LightProperty| match (l, p) {
        (SceneLight::Punctual(p), LightProperty::Direction) => {
            !matches!(p.kind, LightKind::Point { .. })
        }
        (SceneLight::Punctual(p), LightProperty::Position) => {
            !matches!(p.kind, LightKind::Directional { .. })
        }
        _ => true,
    };
    if !has(property) {
        return Err(format!(
            "animate '{target}': light '{name}' has no {prop} (it is a {} light)",
            kind_name(l)
        ));
    }
    Ok(Target::Light { light, property })
}

fn kind_name(l: &SceneLight) -> &'static str {
    match l {
        SceneLight::Punctual(p) => match p.kind {
            LightKind::Directional { .. } => "directional",
            LightKind::Point { .. } => "point",
            LightKind::Spot { .. } => "spot",
        },
        SceneLight::Area(_) => "area",
    }
}

/// Sets a light or camera property to `v` (the target's width of values).
pub fn apply_light_or_camera(
    target: &Target,
    v: &[f32],
    lights: &mut [SceneLight],
    camera: &mut CameraChoice,
) {
    let v3 = || Vec3::new(v[0], v[1], v[2]);
    match *target {
        Target::Light { light, property } => set_light(&mut lights[light], property, v),
        Target::Camera(p) => {
            if let CameraChoice::LookAt {
                position,
                look_at,
                fov,
                ..
            } = camera
            {
                match p {
                    CameraProperty::Position => *position = v3(),
                    CameraProperty::LookAt => *look_at = v3(),
                    CameraProperty::Fov => *fov = v[0],
                }
            }
        }
        _ => {}
    }
}

fn set_light(l: &mut SceneLight, p: LightProperty, v: &[f32]) {
    if p == LightProperty::Intensity {
        match l {
            SceneLight::Punctual(l) => l.intensity = v[0],
            SceneLight::Area(a) => a.intensity = v[0],
        }
        return;
    }
    let v3 = Vec3::new(v[0], v[1], v[2]);
    let dir = v3.normalize_or(-Vec3::Y);
    match (l, p) {
        (SceneLight::Punctual(l), LightProperty::Color) => l.color = v3,
        (SceneLight::Area(a), LightProperty::Color) => a.color = v3,
        (SceneLight::Area(a), LightProperty::Position) => a.center = v3,
        (SceneLight::Area(a), LightProperty::Direction) => a.normal = dir,
        (_, LightProperty::Intensity) => {}
        (SceneLight::Punctual(l), LightProperty::Position) => match &mut l.kind {
            LightKind::Point { pos } | LightKind::Spot { pos, .. } => *pos = v3,
            LightKind::Directional { .. } => {}
        },
        (SceneLight::Punctual(l), LightProperty::Direction) => match &mut l.kind {
            LightKind::Directional { dir: d } | LightKind::Spot { dir: d, .. } => *d = dir,
            LightKind::Point { .. } => {}
        },
    }
}
