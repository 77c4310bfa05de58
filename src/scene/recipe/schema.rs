//! The recipe file format: a TOML file describing a whole render.
//!
//! ```toml
//! gltf = "model.glb"                  # optional; paths are relative to the recipe
//! width = 640                         # also height, spp, seed, depth (reflections)
//! background = [1.0, 1.0, 1.0]        # linear RGB; absent = transparent
//! output = "out.png"                  # and/or exr = "out.exr", aov = ["depth", "ao"]
//!
//! [flower]                            # instead of gltf: the flower `gen flower` makes
//! style = "canna"                     # also petals, whorls, seconds (2), resolution (24)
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
//! shape = "lathe"                     # plane | box | sphere | lathe | heightfield | water | depthmesh
//! profile = [[0.0, 0.0], [0.4, 0.1], [0.2, 0.8], [0.3, 1.0]]
//! translate = [0, 0, 0]               # rotate = [x, y, z] degrees, scale = [x, y, z]
//! material = "clay"
//!
//! [[object]]
//! name = "sea"
//! shape = "water"                     # a sum of travelling waves, analytic normals
//! size = [8, 8]                       # x and z extent; resolution = quads per side
//! resolution = 64
//! waves = [{ amplitude = 0.05, wavelength = 1.5, direction = [1, 0.3], speed = 0.8 }]
//! speed = 0.5                         # every wave's speed, amplitude, wavelength times these
//! amplitude = 0.5                     # (default 1); wavelength = 2 broadens the swell
//! smear = 0.8                         # reflections smeared up and down like painted ones
//!
//! [[object]]
//! name = "boat"
//! shape = "box"
//! size = [1.5, 0.3, 0.55]
//! float_on = "sea"                    # rides the water's height and slope (float_tilt = 1)
//!
//! [[projector]]                       # a camera fixed in the scene that projects images
//! name = "painting"                   # projection(img, camera: "painting") in a graph
//! position = [0, 1.5, 6]
//! look_at = [0, 0.5, 0]
//! fov = 40                            # vertical, degrees (as [camera]); up = [0, 1, 0]
//! aspect = 1.6                        # width / height; absent: the projected image's
//! depth = "depth.png"                 # optional: what it saw when the paintings were made
//! near = 2                            # (grey as a depthmesh reads it); far = 10, and
//! tolerance = 0.05                    # the slack of a hit's distance, a fraction of it
//!
//! [[object]]
//! name = "proxy"
//! shape = "depthmesh"                 # a mesh from a depth image seen through a projector
//! image = "depth.png"                 # grey: white = near, black = far
//! projector = "painting"
//! near = 2                            # distances along the projector's axis; far = 10
//! discontinuity = 0.1                 # grey step that splits the mesh (an object's edge)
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
//! frame = "closeup"                   # optional: the last pose overflows the frame, the eye
//! fill = 1.3                          # moved along its direction (keys too); fill: its span
//!                                     # across the frame's narrower side, in frames
//!
//! [animation]
//! frames = [1, 24]
//! fps = 24
//! [[animate]]
//! target = "light.sun.direction"
//! keys = [[1, [-1, -0.2, 0]], [24, [1, -0.2, 0]]]
//! interpolation = "linear"            # step | linear (default) | smooth
//! ```
//!
//! Each shape takes its own fields (a wrong one is an error at its line and column):
//! `plane` size (one number), subdivisions; `box` size = [x, y, z]; `sphere` radius, segments,
//! rings; `lathe` profile, segments, smooth (default true: a centripetal Catmull-Rom spline
//! through the profile points), profile_segments (points per span when smooth, default 16);
//! `heightfield` image, size = [x, z], depth; `water` size, resolution, waves, speed,
//! amplitude, wavelength, smear; `depthmesh`
//! image, projector, near (1), far (10), discontinuity (0.1).
//!
//! # Projectors
//!
//! A `[[projector]]` is a named camera fixed in the scene, independent of the render camera:
//! `projection(img, camera: "NAME")` in a graph throws `img` from it onto whatever it hits
//! (`occlusion: true` leaves what it cannot see with `defaultColor`), so the render camera
//! may move a little while the paintings stay on the proxy geometry (seed 001). A
//! `depthmesh` is the proxy geometry a depth image makes through a projector: one vertex per
//! pixel, unprojected to its depth along the projector's ray, with the projector's uv as its
//! uv, and no triangle across a grey step larger than `discontinuity`. Its triangles,
//! `2 (w - 1)(h - 1)`, count against the procedural-shape budget. A name no projector has is an
//! error naming the recipe and the name.
//!
//! A projector with a `depth` image does not smear a painting across boundaries the geometry
//! no longer keeps (a boat that bobbed, a proxy edge that misses the painted one): a hit
//! whose distance along the projector's axis is outside the depths of the 2 x 2 texels
//! around its uv (give or take `tolerance` of the distance and half an 8-bit grey step) takes
//! the nearest texel within 8 that agrees with it, and where none does, the graph's
//! `defaultColor`, as a point the projector cannot see does (`occlusion` is tested first).
//!
//! # Animation
//!
//! Each `[[animate]]` keys one target at frame numbers (`keys = [[frame, value], ...]`, a value
//! is a number or a list); before the first key the first value holds, after the last the last.
//! `interpolation` is `step` (hold the previous key), `linear`, or `smooth` (a cubic through
//! every key: tangents (next - previous) / their frame gap inside, flat at both ends). Targets:
//!
//! | target | value |
//! |---|---|
//! | `light.NAME.direction` / `.position` / `.color` | 3 numbers |
//! | `light.NAME.intensity` | 1 number |
//! | `camera.position` / `camera.look_at` | 3 numbers (needs a look-at `[camera]`) |
//! | `camera.fov` | 1 number (degrees) |
//! | `object.NAME.translate` / `.rotate` (degrees) / `.scale` | 3 numbers |
//! | `material.NAME.base_color` | 3 or 4 numbers |
//! | `param.NAME` | the graph parameter of `[shading]`: 1 number, or 2-4 for vectors/colours |
//! | `param.WHO.NAME` | the parameter of the graph assigned to material or object `WHO` |
//! | `mesh.NAME.weights` | one number per morph target of the glTF node or mesh `NAME` |
//!
//! `object.NAME` names a recipe object or a glTF node with a translation/rotation/scale
//! transform; it replaces the node's own (or glTF-animated) value. A target naming nothing is
//! an error at its line and column, with the names there are.
//!
//! Unknown keys are errors naming the key, the file, the line and the column.

use std::collections::BTreeMap;
use std::path::PathBuf;

use serde::Deserialize;
use toml::Spanned;

/// A parameter override value: a string as `--set` takes it, or a TOML number/bool.
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
pub enum SetValue {
    Text(String),
    Number(f64),
    Bool(bool),
}

impl SetValue {
    /// The value as `--set` would spell it.
    pub fn text(&self) -> String {
        match self {
            SetValue::Text(s) => s.clone(),
            SetValue::Number(x) => x.to_string(),
            SetValue::Bool(b) => b.to_string(),
        }
    }
}

/// Parameter overrides of one graph.
pub type Sets = BTreeMap<String, SetValue>;

#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct ShadingSpec {
    pub graph: Option<PathBuf>,
    #[serde(default)]
    pub set: Sets,
    #[serde(default)]
    pub assign: Vec<Spanned<AssignSpec>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AssignSpec {
    pub material: Option<String>,
    pub object: Option<String>,
    pub graph: Option<PathBuf>,
    #[serde(default)]
    pub set: Sets,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    pub name: String,
    #[serde(default = "white")]
    pub base_color: Spanned<Vec<f32>>,
    pub graph: Option<PathBuf>,
    #[serde(default)]
    pub set: Sets,
}

fn white() -> Spanned<Vec<f32>> {
    Spanned::new(0..0, vec![0.8, 0.8, 0.8])
}

/// One `[[object]]`: placement and material, and the shape with its own fields.
#[derive(Debug, Deserialize)]
pub struct ObjectSpec {
    pub name: Option<String>,
    pub material: Option<Spanned<String>>,
    /// The `water` object this one rides (raised by its height, tilted by its slope).
    pub float_on: Option<Spanned<String>>,
    /// How much of the water's slope tilts a floating object (default 1).
    pub float_tilt: Option<f32>,
    pub translate: Option<[f32; 3]>,
    pub rotate: Option<[f32; 3]>,
    pub scale: Option<[f32; 3]>,
    #[serde(flatten)]
    pub shape: ShapeSpec,
}

/// A plane's edge length: `size = 2` or `size = [2]`.
#[derive(Debug, Deserialize, Clone, Copy)]
#[serde(untagged)]
pub enum Side {
    One(f32),
    List([f32; 1]),
}

impl Side {
    pub fn get(self) -> f32 {
        match self {
            Side::One(x) | Side::List([x]) => x,
        }
    }
}

#[derive(Debug, Deserialize)]
#[serde(tag = "shape", rename_all = "lowercase")]
pub enum ShapeSpec {
    Plane(PlaneSpec),
    Box(BoxSpec),
    Sphere(SphereSpec),
    Lathe(LatheSpec),
    Heightfield(HeightfieldSpec),
    Water(WaterSpec),
    Depthmesh(DepthmeshSpec),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlaneSpec {
    pub size: Option<Side>,
    pub subdivisions: Option<u32>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoxSpec {
    pub size: Option<[f32; 3]>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SphereSpec {
    pub radius: Option<f32>,
    pub segments: Option<u32>,
    pub rings: Option<u32>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LatheSpec {
    pub profile: Vec<[f32; 2]>,
    pub segments: Option<u32>,
    /// Interpolate the profile with a spline (default) or keep the polyline.
    pub smooth: Option<bool>,
    /// Points per profile span when smooth (default 16).
    pub profile_segments: Option<u32>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HeightfieldSpec {
    pub image: PathBuf,
    pub size: Option<[f32; 2]>,
    pub depth: Option<f32>,
}

/// A proxy mesh from a depth image seen through a projector (white near, black far).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DepthmeshSpec {
    pub image: PathBuf,
    pub projector: String,
    pub near: Option<f32>,
    pub far: Option<f32>,
    pub discontinuity: Option<f32>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WaterSpec {
    pub size: Option<[f32; 2]>,
    pub resolution: Option<u32>,
    #[serde(default)]
    pub waves: Vec<WaveSpec>,
    /// Every wave's speed times this (default 1).
    pub speed: Option<f32>,
    /// Every wave's amplitude times this (default 1).
    pub amplitude: Option<f32>,
    /// Every wave's wavelength times this (default 1): larger is broader swell.
    pub wavelength: Option<f32>,
    /// Fraction (0 to 1) of the sideways slope left out of the shading normals, so
    /// reflections smear up and down as painted ones do (default 0).
    pub smear: Option<f32>,
}

#[derive(Debug, Deserialize, Clone, Copy)]
#[serde(deny_unknown_fields)]
pub struct WaveSpec {
    pub amplitude: f32,
    pub wavelength: f32,
    /// Travel direction in the XZ plane.
    pub direction: [f32; 2],
    /// Phase speed in scene units per second.
    #[serde(default)]
    pub speed: f32,
    /// Phase offset in radians.
    #[serde(default)]
    pub phase: f32,
}

/// One `[[light]]`: name, colour and intensity, and the type with its own fields.
#[derive(Debug, Deserialize)]
pub struct LightSpec {
    pub name: String,
    #[serde(default = "one3")]
    pub color: [f32; 3],
    #[serde(default = "one")]
    pub intensity: f32,
    #[serde(flatten)]
    pub kind: LightKindSpec,
}

#[derive(Debug, Deserialize)]
#[serde(tag = "type", rename_all = "lowercase")]
pub enum LightKindSpec {
    Directional(Aim),
    Point(PointSpec),
    Spot(SpotSpec),
    Rect(RectSpec),
    Disk(DiskSpec),
}

/// Where a directional light comes from: `direction`, or `position` and `look_at`.
#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Aim {
    pub position: Option<[f32; 3]>,
    pub direction: Option<[f32; 3]>,
    pub look_at: Option<[f32; 3]>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointSpec {
    pub position: [f32; 3],
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpotSpec {
    pub position: [f32; 3],
    pub direction: Option<[f32; 3]>,
    pub look_at: Option<[f32; 3]>,
    pub inner: Option<f32>,
    pub outer: Option<f32>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RectSpec {
    pub position: [f32; 3],
    pub direction: Option<[f32; 3]>,
    pub look_at: Option<[f32; 3]>,
    pub size: Option<[f32; 2]>,
    #[serde(default = "sixteen")]
    pub samples: u32,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DiskSpec {
    pub position: [f32; 3],
    pub direction: Option<[f32; 3]>,
    pub look_at: Option<[f32; 3]>,
    pub radius: Option<f32>,
    #[serde(default = "sixteen")]
    pub samples: u32,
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

/// `[flower]`: the scene is a blooming flower made as `gen flower` makes it (instead of a
/// `gltf` file), so a recipe can ask for any resolution without a file to ship.
#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
pub struct FlowerRecipe {
    #[serde(default = "FlowerRecipe::default_style")]
    pub style: String,
    pub petals: Option<u32>,
    pub whorls: Option<u32>,
    #[serde(default = "FlowerRecipe::default_seconds")]
    pub seconds: f32,
    #[serde(default = "FlowerRecipe::default_resolution")]
    pub resolution: u32,
}

impl FlowerRecipe {
    fn default_style() -> String {
        "canna".into()
    }
    fn default_seconds() -> f32 {
        2.0
    }
    fn default_resolution() -> u32 {
        24
    }
}

#[derive(Debug, Deserialize, Clone, Default)]
#[serde(deny_unknown_fields)]
pub struct CameraSpec {
    pub name: Option<String>,
    pub position: Option<[f32; 3]>,
    pub look_at: Option<[f32; 3]>,
    pub up: Option<[f32; 3]>,
    pub fov: Option<f32>,
    /// `"closeup"`: the scene's last pose fills and overflows the frame (`super::closeup`).
    pub frame: Option<Framing>,
    /// How far a close-up overflows: the span across the frame's narrower side, in frames.
    pub fill: Option<f32>,
}

/// How a look-at camera frames the scene.
#[derive(Debug, Deserialize, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Framing {
    /// As the recipe places it.
    Free,
    /// Moved along its direction until the last pose overflows the frame.
    Closeup,
}

/// One `[[projector]]`: a camera fixed in the scene that projects images (vertical `fov` in
/// degrees, as `[camera]`; `aspect` width / height, absent: the projected image's).
#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
pub struct ProjectorSpec {
    pub name: String,
    pub position: [f32; 3],
    pub look_at: [f32; 3],
    pub up: Option<[f32; 3]>,
    pub fov: Option<f32>,
    pub aspect: Option<f32>,
    /// What the projector saw when the paintings were made: a grey depth image read as a
    /// `depthmesh` reads it (white `near`, black `far`).
    pub depth: Option<PathBuf>,
    pub near: Option<f32>,
    pub far: Option<f32>,
    /// How far a hit may be from the depth image's distance, a fraction of its own (0.05).
    pub tolerance: Option<f32>,
}

#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct AnimationSpec {
    pub frames: Option<[i64; 2]>,
    pub fps: Option<f32>,
}

#[derive(Debug, Deserialize, Clone)]
#[serde(untagged)]
pub enum KeyValue {
    Scalar(f32),
    Vector(Vec<f32>),
}

impl KeyValue {
    pub fn values(&self) -> Vec<f32> {
        match self {
            KeyValue::Scalar(x) => vec![*x],
            KeyValue::Vector(v) => v.clone(),
        }
    }
}

/// How an `[[animate]]` track goes from key to key.
#[derive(Debug, Deserialize, Clone, Copy, Default, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Interp {
    Step,
    #[default]
    Linear,
    Smooth,
}

#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
pub struct AnimateSpec {
    pub target: Spanned<String>,
    pub keys: Spanned<Vec<(f32, KeyValue)>>,
    #[serde(default)]
    pub interpolation: Interp,
}

/// The whole file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecipeFile {
    pub gltf: Option<Spanned<PathBuf>>,
    pub flower: Option<Spanned<FlowerRecipe>>,
    pub width: Option<u32>,
    pub height: Option<u32>,
    pub spp: Option<u32>,
    pub seed: Option<u32>,
    pub depth: Option<u32>,
    pub background: Option<[f32; 3]>,
    pub output: Option<PathBuf>,
    pub exr: Option<PathBuf>,
    #[serde(default)]
    pub aov: Vec<Spanned<String>>,
    #[serde(default)]
    pub shading: ShadingSpec,
    #[serde(default)]
    pub material: Vec<Spanned<MaterialSpec>>,
    #[serde(default)]
    pub object: Vec<Spanned<ObjectSpec>>,
    #[serde(default)]
    pub light: Vec<Spanned<LightSpec>>,
    pub camera: Option<Spanned<CameraSpec>>,
    #[serde(default)]
    pub projector: Vec<Spanned<ProjectorSpec>>,
    #[serde(default)]
    pub animation: AnimationSpec,
    #[serde(default)]
    pub animate: Vec<AnimateSpec>,
}
