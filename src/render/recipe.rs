//! Render recipes: a TOML file describing a whole render, and the [`Job`] it becomes.
//!
//! ```toml
//! gltf = "model.glb"                  # optional; paths are relative to the recipe
//! width = 640                         # also height, spp, seed, depth (reflections)
//! background = [1.0, 1.0, 1.0]        # linear RGB; absent = transparent
//! output = "out.png"                  # and/or exr = "out.exr", aov = ["depth", "ao"]
//!
//! [shading]                           # the default graph (else the built-in one)
//! graph = "toon.shade"
//! set = { lineWidth = "2" }           # parameter overrides, values as in --set
//! [[shading.assign]]                  # per material or object
//! material = "clay"                   # or object = "vase"
//! graph = "charcoal.shade"
//!
//! [[material]]                        # materials for procedural objects
//! name = "clay"
//! base_color = [0.8, 0.5, 0.3]
//!
//! [[object]]
//! name = "vase"
//! shape = "lathe"                     # plane | box | sphere | lathe | heightfield
//! profile = [[0.0, 0.0], [0.4, 0.1], [0.2, 0.8], [0.3, 1.0]]
//! translate = [0, 0, 0]               # rotate = [x, y, z] degrees, scale = [x, y, z]
//! material = "clay"
//!
//! [[light]]
//! name = "sun"
//! type = "directional"                # point | spot | rect | disk
//! direction = [-1, -2, -1]            # or position + look_at
//! intensity = 3.0
//!
//! [camera]                            # or name = "a glTF camera"
//! position = [3, 2, 4]
//! look_at = [0, 0.5, 0]
//! fov = 40
//!
//! [animation]
//! frames = [1, 24]
//! fps = 24
//! [[animate]]
//! target = "light.sun.direction"      # light.NAME.(direction|position|intensity|color),
//! keys = [[1, [-1, -0.2, 0]], [24, [1, -0.2, 0]]]   # camera.(position|look_at|fov)
//! ```
//!
//! Unknown keys are errors naming the key and the file.

use std::path::{Path, PathBuf};

use glam::{Mat4, Quat, Vec2, Vec3, Vec4};
use serde::Deserialize;

use crate::nodes::BuildEnv;
use crate::scene::procedural;
use crate::scene::{
    Camera, CameraSelect, Frame, Light, LightKind, Material, Primitive, Projection, Scene,
};
use crate::texture::{ColorSpace, Texture, TextureCache};

use super::film::Image;
use super::lights::{AreaLight, AreaShape, SceneLight};
use super::renderer::{Aov, RenderSettings, Renderer};
use super::shading::{load_graph, Shading};
use super::RenderError;

/// A parameter override value: a string as `--set` takes it, or a TOML number/bool.
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
enum SetValue {
    Text(String),
    Number(f64),
    Bool(bool),
}

impl SetValue {
    fn text(&self) -> String {
        match self {
            SetValue::Text(s) => s.clone(),
            SetValue::Number(x) => x.to_string(),
            SetValue::Bool(b) => b.to_string(),
        }
    }
}

type Sets = std::collections::BTreeMap<String, SetValue>;

#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct ShadingSpec {
    graph: Option<PathBuf>,
    #[serde(default)]
    set: Sets,
    #[serde(default)]
    assign: Vec<AssignSpec>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct AssignSpec {
    material: Option<String>,
    object: Option<String>,
    graph: Option<PathBuf>,
    #[serde(default)]
    set: Sets,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MaterialSpec {
    name: String,
    #[serde(default = "white")]
    base_color: Vec<f32>,
    graph: Option<PathBuf>,
    #[serde(default)]
    set: Sets,
}

fn white() -> Vec<f32> {
    vec![0.8, 0.8, 0.8]
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ObjectSpec {
    name: Option<String>,
    shape: String,
    material: Option<String>,
    translate: Option<[f32; 3]>,
    rotate: Option<[f32; 3]>,
    scale: Option<[f32; 3]>,
    // shape parameters
    size: Option<Vec<f32>>,
    subdivisions: Option<u32>,
    radius: Option<f32>,
    segments: Option<u32>,
    rings: Option<u32>,
    profile: Option<Vec<[f32; 2]>>,
    image: Option<PathBuf>,
    depth: Option<f32>,
}

#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
struct LightSpec {
    name: String,
    #[serde(rename = "type")]
    kind: String,
    position: Option<[f32; 3]>,
    direction: Option<[f32; 3]>,
    look_at: Option<[f32; 3]>,
    #[serde(default = "one3")]
    color: [f32; 3],
    #[serde(default = "one")]
    intensity: f32,
    inner: Option<f32>,
    outer: Option<f32>,
    size: Option<[f32; 2]>,
    radius: Option<f32>,
    #[serde(default = "sixteen")]
    samples: u32,
}

fn one3() -> [f32; 3] {
    [1.0; 3]
}
fn one() -> f32 {
    1.0
}
fn sixteen() -> u32 {
    16
}

#[derive(Debug, Deserialize, Clone, Default)]
#[serde(deny_unknown_fields)]
struct CameraSpec {
    name: Option<String>,
    position: Option<[f32; 3]>,
    look_at: Option<[f32; 3]>,
    up: Option<[f32; 3]>,
    fov: Option<f32>,
}

#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct AnimationSpec {
    frames: Option<[i64; 2]>,
    fps: Option<f32>,
}

#[derive(Debug, Deserialize, Clone)]
#[serde(untagged)]
enum KeyValue {
    Scalar(f32),
    Vector(Vec<f32>),
}

#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
struct AnimateSpec {
    target: String,
    keys: Vec<(f32, KeyValue)>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RecipeFile {
    gltf: Option<PathBuf>,
    width: Option<u32>,
    height: Option<u32>,
    spp: Option<u32>,
    seed: Option<u32>,
    depth: Option<u32>,
    background: Option<[f32; 3]>,
    output: Option<PathBuf>,
    exr: Option<PathBuf>,
    #[serde(default)]
    aov: Vec<String>,
    #[serde(default)]
    shading: ShadingSpec,
    #[serde(default)]
    material: Vec<MaterialSpec>,
    #[serde(default)]
    object: Vec<ObjectSpec>,
    #[serde(default)]
    light: Vec<LightSpec>,
    camera: Option<CameraSpec>,
    #[serde(default)]
    animation: AnimationSpec,
    #[serde(default)]
    animate: Vec<AnimateSpec>,
}

/// Which camera a job renders through.
#[derive(Clone, Debug, PartialEq)]
pub enum CameraChoice {
    /// A camera of the scene (or the framing camera).
    Scene(CameraSelect),
    /// A look-at camera; `fov` is vertical, in degrees.
    LookAt {
        position: Vec3,
        look_at: Vec3,
        up: Vec3,
        fov: f32,
    },
}

/// A keyframed value: `(frame, value)` pairs, linearly interpolated, held beyond the ends.
#[derive(Clone, Debug, PartialEq)]
pub struct Track {
    pub target: String,
    pub keys: Vec<(f32, Vec<f32>)>,
}

impl Track {
    /// The value at `frame`.
    pub fn at(&self, frame: f32) -> Vec<f32> {
        let k = &self.keys;
        if frame <= k[0].0 {
            return k[0].1.clone();
        }
        for w in k.windows(2) {
            let ((f0, a), (f1, b)) = (&w[0], &w[1]);
            if frame <= *f1 {
                let t = if f1 > f0 {
                    (frame - f0) / (f1 - f0)
                } else {
                    1.0
                };
                return a.iter().zip(b).map(|(x, y)| x + (y - x) * t).collect();
            }
        }
        k[k.len() - 1].1.clone()
    }
}

/// A light added by the recipe (animatable), on top of the scene's own lights.
#[derive(Clone, Debug, PartialEq)]
pub struct ExtraLight {
    pub name: String,
    pub kind: ExtraKind,
    pub position: Vec3,
    pub direction: Vec3,
    pub color: Vec3,
    pub intensity: f32,
}

/// The shape of an [`ExtraLight`].
#[derive(Clone, Debug, PartialEq)]
pub enum ExtraKind {
    Directional,
    Point,
    /// Cone angles in radians.
    Spot {
        inner: f32,
        outer: f32,
    },
    Area {
        shape: AreaShape,
        samples: u32,
    },
}

impl ExtraLight {
    fn to_light(&self) -> SceneLight {
        let dir = self.direction.normalize_or(-Vec3::Y);
        let punctual = |kind| {
            SceneLight::Punctual(Light {
                name: self.name.clone(),
                kind,
                color: self.color,
                intensity: self.intensity,
                range: None,
            })
        };
        match &self.kind {
            ExtraKind::Directional => punctual(LightKind::Directional { dir }),
            ExtraKind::Point => punctual(LightKind::Point { pos: self.position }),
            ExtraKind::Spot { inner, outer } => punctual(LightKind::Spot {
                pos: self.position,
                dir,
                inner: *inner,
                outer: *outer,
            }),
            ExtraKind::Area { shape, samples } => SceneLight::Area(AreaLight {
                name: self.name.clone(),
                center: self.position,
                normal: dir,
                shape: *shape,
                color: self.color,
                intensity: self.intensity,
                samples: *samples,
            }),
        }
    }
}

/// Everything one render (or animation) needs, from a recipe or from a glTF plus flags.
pub struct Job {
    pub scene: Scene,
    pub shading: Shading,
    pub settings: RenderSettings,
    pub camera: CameraChoice,
    pub lights: Vec<ExtraLight>,
    pub tracks: Vec<Track>,
    /// Inclusive frame range and frames per second (frame `f` is at time `f / fps`).
    pub frames: Option<(i64, i64)>,
    pub fps: f32,
    pub output: Option<PathBuf>,
    pub exr: Option<PathBuf>,
}

impl Job {
    /// A job rendering `scene` with `shading` and `settings` through the scene's camera.
    pub fn new(scene: Scene, shading: Shading, settings: RenderSettings) -> Job {
        Job {
            scene,
            shading,
            settings,
            camera: CameraChoice::Scene(CameraSelect::Default),
            lights: Vec::new(),
            tracks: Vec::new(),
            frames: None,
            fps: 24.0,
            output: None,
            exr: None,
        }
    }

    /// Loads a recipe file and everything it names.
    pub fn from_recipe(path: &Path, env: &BuildEnv) -> Result<Job, RenderError> {
        let err = |problem: String| RenderError::Recipe {
            file: path.to_path_buf(),
            problem,
        };
        let text = crate::io::policy::current()
            .read_text(path, "a recipe")
            .map_err(|e| err(format!("cannot read: {e}")))?;
        let spec: RecipeFile = toml::from_str(&text).map_err(|e| err(e.to_string()))?;
        let dir = path.parent().unwrap_or(Path::new("")).to_path_buf();
        let rel = |p: &Path| dir.join(p);
        let mut scene = match &spec.gltf {
            Some(g) => Scene::load(rel(g))?,
            None => Scene::new(),
        };
        for m in &spec.material {
            let c = &m.base_color;
            if c.len() != 3 && c.len() != 4 {
                return Err(err(format!(
                    "material '{}': base_color takes 3 or 4 numbers",
                    m.name
                )));
            }
            let a = c.get(3).copied().unwrap_or(1.0);
            scene.add_material(Material::new(&m.name, Vec4::new(c[0], c[1], c[2], a)));
        }
        for (i, o) in spec.object.iter().enumerate() {
            let name = o.name.clone().unwrap_or_else(|| format!("object_{i}"));
            let points = o.profile.as_ref().map_or(0, Vec::len);
            procedural::check_budget(&o.shape, o.subdivisions, o.segments, o.rings, points)?;
            let prim = primitive(o, &rel).map_err(|p| err(format!("object '{name}': {p}")))?;
            let t = Vec3::from(o.translate.unwrap_or([0.0; 3]));
            let r = o.rotate.unwrap_or([0.0; 3]).map(f32::to_radians);
            let s = Vec3::from(o.scale.unwrap_or([1.0; 3]));
            let m = Mat4::from_scale_rotation_translation(
                s,
                Quat::from_euler(glam::EulerRot::XYZ, r[0], r[1], r[2]),
                t,
            );
            scene
                .add_object(&name, prim, m, o.material.as_deref())
                .map_err(|e| err(format!("object '{name}': {e}")))?;
        }
        let graph = |g: &Option<PathBuf>, sets: &Sets| -> Result<_, RenderError> {
            let sets: Vec<(String, String)> =
                sets.iter().map(|(k, v)| (k.clone(), v.text())).collect();
            load_graph(g.as_ref().map(|p| rel(p)).as_deref(), &sets, &dir, env)
        };
        let mut shading = Shading::single(graph(&spec.shading.graph, &spec.shading.set)?);
        for m in spec.material.iter().filter(|m| m.graph.is_some()) {
            let i = shading.add(graph(&m.graph, &m.set)?);
            shading.assign_material(&m.name, i);
        }
        for a in &spec.shading.assign {
            let i = shading.add(graph(&a.graph, &a.set)?);
            match (&a.material, &a.object) {
                (Some(m), None) => shading.assign_material(m, i),
                (None, Some(o)) => shading.assign_object(o, i),
                _ => {
                    return Err(err(
                        "[[shading.assign]] needs exactly one of `material` or `object`".into(),
                    ))
                }
            }
        }
        let mut settings = RenderSettings::default();
        macro_rules! take {
            ($f:ident) => {
                if let Some(v) = spec.$f {
                    settings.$f = v;
                }
            };
        }
        take!(width);
        take!(height);
        take!(spp);
        take!(seed);
        if let Some(d) = spec.depth {
            settings.max_depth = d;
        }
        settings.background = spec.background.map(Vec3::from);
        for a in &spec.aov {
            settings.aovs.push(Aov::from_name(a).ok_or_else(|| {
                err(format!(
                    "unknown aov `{a}`; known: depth, normal, objectid, luminance, shadow, ao"
                ))
            })?);
        }
        let lights = spec
            .light
            .iter()
            .map(|l| extra_light(l).map_err(|p| err(format!("light '{}': {p}", l.name))))
            .collect::<Result<Vec<_>, _>>()?;
        let camera = match spec.camera.clone().unwrap_or_default() {
            CameraSpec {
                name: Some(n),
                position: None,
                look_at: None,
                up: None,
                fov: None,
            } => CameraChoice::Scene(CameraSelect::Name(n)),
            CameraSpec { name: Some(_), .. } => {
                return Err(err(
                    "[camera]: give either `name` or position/look_at/up/fov".into(),
                ))
            }
            CameraSpec {
                position: None,
                look_at: None,
                ..
            } => CameraChoice::Scene(CameraSelect::Default),
            c => CameraChoice::LookAt {
                position: Vec3::from(c.position.unwrap_or([0.0, 0.0, 5.0])),
                look_at: Vec3::from(c.look_at.unwrap_or([0.0; 3])),
                up: Vec3::from(c.up.unwrap_or([0.0, 1.0, 0.0])),
                fov: c.fov.unwrap_or(40.0),
            },
        };
        let mut tracks = Vec::new();
        for a in &spec.animate {
            if a.keys.is_empty() {
                return Err(err(format!("animate '{}': no keys", a.target)));
            }
            let mut keys: Vec<(f32, Vec<f32>)> = a
                .keys
                .iter()
                .map(|(f, v)| {
                    (
                        *f,
                        match v {
                            KeyValue::Scalar(x) => vec![*x],
                            KeyValue::Vector(v) => v.clone(),
                        },
                    )
                })
                .collect();
            keys.sort_by(|a, b| a.0.total_cmp(&b.0));
            let width = keys[0].1.len();
            if keys.iter().any(|k| k.1.len() != width) {
                return Err(err(format!(
                    "animate '{}': every key needs {width} values",
                    a.target
                )));
            }
            let track = Track {
                target: a.target.clone(),
                keys,
            };
            check_target(&track, &lights, &camera).map_err(err)?;
            tracks.push(track);
        }
        Ok(Job {
            scene,
            shading,
            settings,
            camera,
            lights,
            tracks,
            frames: spec.animation.frames.map(|[a, b]| (a, b)),
            fps: spec.animation.fps.unwrap_or(24.0),
            output: spec.output.map(|p| rel(&p)),
            exr: spec.exr.map(|p| rel(&p)),
        })
    }

    /// Renders frame number `frame` at `time` seconds (scene animations at `time`, recipe
    /// tracks at `frame`). Returns the image and the renderer's warnings.
    pub fn render(
        &self,
        frame: f32,
        time: f32,
        cache: &TextureCache,
    ) -> Result<(Image, Vec<String>), RenderError> {
        let f: Frame = self.scene.frame(time);
        let mut lights = self.lights.clone();
        let mut camera = self.camera.clone();
        for t in &self.tracks {
            apply(t, frame, &mut lights, &mut camera);
        }
        let aspect = self.settings.width as f32 / self.settings.height.max(1) as f32;
        let cam = match &camera {
            CameraChoice::Scene(sel) => f.camera(sel, aspect)?,
            CameraChoice::LookAt {
                position,
                look_at,
                up,
                fov,
            } => look_at_camera(*position, *look_at, *up, *fov),
        };
        let mut all: Vec<SceneLight> = if f.lights.is_empty() && !lights.is_empty() {
            Vec::new()
        } else {
            f.lights_or_default()
                .into_iter()
                .map(SceneLight::Punctual)
                .collect()
        };
        all.extend(lights.iter().map(ExtraLight::to_light));
        let mut settings = self.settings.clone();
        settings.frame_number = frame;
        let r = Renderer::new(
            f,
            &self.scene.materials,
            &cam,
            all,
            &self.shading,
            settings,
            cache,
        )?;
        let image = r.render()?;
        Ok((image, r.warnings))
    }
}

/// A perspective camera at `position` looking at `target`, vertical field of view in degrees.
pub fn look_at_camera(position: Vec3, target: Vec3, up: Vec3, fov: f32) -> Camera {
    let z = (position - target).normalize_or(Vec3::Z);
    let x = up.cross(z).normalize_or(Vec3::X);
    let y = z.cross(x);
    Camera {
        name: "recipe".into(),
        node: String::new(),
        world_from_camera: Mat4::from_cols(
            x.extend(0.0),
            y.extend(0.0),
            z.extend(0.0),
            position.extend(1.0),
        ),
        projection: Projection::Perspective {
            yfov: fov.to_radians(),
            aspect: None,
            znear: 0.01,
            zfar: None,
        },
    }
}

fn check_target(t: &Track, lights: &[ExtraLight], camera: &CameraChoice) -> Result<(), String> {
    let parts: Vec<&str> = t.target.split('.').collect();
    let width = t.keys[0].1.len();
    let need = match parts.as_slice() {
        ["light", name, prop] => {
            if !lights.iter().any(|l| l.name == *name) {
                return Err(format!(
                    "animate '{}': no [[light]] called '{name}'",
                    t.target
                ));
            }
            match *prop {
                "direction" | "position" | "color" => 3,
                "intensity" => 1,
                _ => return Err(format!("animate '{}': unknown light property", t.target)),
            }
        }
        ["camera", prop] => {
            if !matches!(camera, CameraChoice::LookAt { .. }) {
                return Err(format!(
                    "animate '{}': needs a [camera] with position and look_at",
                    t.target
                ));
            }
            match *prop {
                "position" | "look_at" => 3,
                "fov" => 1,
                _ => return Err(format!("animate '{}': unknown camera property", t.target)),
            }
        }
        _ => {
            return Err(format!(
                "animate target '{}' is not light.NAME.PROPERTY or camera.PROPERTY",
                t.target
            ))
        }
    };
    if need != width {
        return Err(format!("animate '{}': keys need {need} values", t.target));
    }
    Ok(())
}

fn apply(t: &Track, frame: f32, lights: &mut [ExtraLight], camera: &mut CameraChoice) {
    let v = t.at(frame);
    let v3 = || Vec3::new(v[0], v[1], v[2]);
    let parts: Vec<&str> = t.target.split('.').collect();
    match parts.as_slice() {
        ["light", name, prop] => {
            if let Some(l) = lights.iter_mut().find(|l| l.name == *name) {
                match *prop {
                    "direction" => l.direction = v3(),
                    "position" => l.position = v3(),
                    "color" => l.color = v3(),
                    _ => l.intensity = v[0],
                }
            }
        }
        ["camera", prop] => {
            if let CameraChoice::LookAt {
                position,
                look_at,
                fov,
                ..
            } = camera
            {
                match *prop {
                    "position" => *position = v3(),
                    "look_at" => *look_at = v3(),
                    _ => *fov = v[0],
                }
            }
        }
        _ => {}
    }
}

fn extra_light(l: &LightSpec) -> Result<ExtraLight, String> {
    let position = Vec3::from(l.position.unwrap_or([0.0; 3]));
    let direction = match (l.direction, l.look_at) {
        (Some(d), _) => Vec3::from(d),
        (None, Some(t)) => Vec3::from(t) - position,
        (None, None) => -Vec3::Y,
    };
    if direction.length_squared() == 0.0 || !direction.is_finite() {
        return Err("direction is zero".into());
    }
    let needs_position = || {
        l.position
            .map(|_| ())
            .ok_or_else(|| format!("a {} light needs `position`", l.kind))
    };
    let kind = match l.kind.as_str() {
        "directional" => ExtraKind::Directional,
        "point" => {
            needs_position()?;
            ExtraKind::Point
        }
        "spot" => {
            needs_position()?;
            let outer = l.outer.unwrap_or(45.0).to_radians();
            let inner = l.inner.unwrap_or(0.0).to_radians();
            if inner >= outer || inner.is_nan() || outer.is_nan() {
                return Err("spot `inner` must be below `outer` (degrees)".into());
            }
            ExtraKind::Spot { inner, outer }
        }
        "rect" => {
            needs_position()?;
            let s = l.size.unwrap_or([1.0, 1.0]);
            ExtraKind::Area {
                shape: AreaShape::Rect {
                    size: Vec2::from(s),
                },
                samples: l.samples,
            }
        }
        "disk" => {
            needs_position()?;
            ExtraKind::Area {
                shape: AreaShape::Disk {
                    radius: l.radius.unwrap_or(0.5),
                },
                samples: l.samples,
            }
        }
        other => {
            return Err(format!(
                "unknown light type `{other}`; use directional, point, spot, rect or disk"
            ))
        }
    };
    Ok(ExtraLight {
        name: l.name.clone(),
        kind,
        position,
        direction,
        color: Vec3::from(l.color),
        intensity: l.intensity,
    })
}

fn primitive(o: &ObjectSpec, rel: &dyn Fn(&Path) -> PathBuf) -> Result<Primitive, String> {
    let size = |n: usize, default: &[f32]| -> Result<Vec<f32>, String> {
        let s = o.size.clone().unwrap_or_else(|| default.to_vec());
        if s.len() != n {
            return Err(format!("`size` takes {n} numbers for a {}", o.shape));
        }
        Ok(s)
    };
    Ok(match o.shape.as_str() {
        "plane" => procedural::plane(size(1, &[2.0])?[0], o.subdivisions.unwrap_or(1)),
        "box" => {
            let s = size(3, &[1.0, 1.0, 1.0])?;
            procedural::cuboid(Vec3::new(s[0], s[1], s[2]))
        }
        "sphere" => procedural::uv_sphere(
            o.radius.unwrap_or(0.5),
            o.segments.unwrap_or(48),
            o.rings.unwrap_or(24),
        ),
        "lathe" => {
            let p = o
                .profile
                .as_ref()
                .ok_or("a lathe needs `profile = [[r, y], ...]`")?;
            if p.len() < 2 {
                return Err("a lathe profile needs at least 2 points".into());
            }
            let pts: Vec<Vec2> = p.iter().map(|&[r, y]| Vec2::new(r, y)).collect();
            procedural::lathe(&pts, o.segments.unwrap_or(64))
        }
        "heightfield" => {
            let img = o
                .image
                .as_ref()
                .ok_or("a heightfield needs `image = \"depth.png\"`")?;
            let path = rel(img);
            crate::io::policy::current()
                .check(&path)
                .map_err(|e| e.to_string())?;
            let t = Texture::load(&path, ColorSpace::Linear).map_err(|e| e.to_string())?;
            let (w, h) = (t.width(), t.height());
            let mut heights = Vec::with_capacity((w * h) as usize);
            for y in 0..h {
                for x in 0..w {
                    let v = t.texel(0, x, y).unwrap_or(Vec4::ZERO);
                    heights.push((v.x + v.y + v.z) / 3.0);
                }
            }
            let s = size(2, &[2.0, 2.0])?;
            procedural::height_field(
                &heights,
                w as usize,
                h as usize,
                Vec2::new(s[0], s[1]),
                o.depth.unwrap_or(0.2),
            )
            .ok_or_else(|| format!("`{}` is too small for a height field", path.display()))?
        }
        other => {
            return Err(format!(
                "unknown shape `{other}`; use plane, box, sphere, lathe or heightfield"
            ))
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tracks_interpolate_linearly_and_hold_at_the_ends() {
        let t = Track {
            target: "camera.fov".into(),
            keys: vec![(0.0, vec![10.0]), (10.0, vec![30.0])],
        };
        assert_eq!(t.at(-5.0), vec![10.0]);
        assert_eq!(t.at(2.5), vec![15.0]);
        assert_eq!(t.at(99.0), vec![30.0]);
    }

    #[test]
    fn unknown_keys_are_refused_with_their_name() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("r.toml");
        std::fs::write(&p, "widht = 3\n").unwrap();
        let e = Job::from_recipe(&p, BuildEnv::unrestricted())
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains("widht") && e.contains("r.toml"), "{e}");
    }
}
