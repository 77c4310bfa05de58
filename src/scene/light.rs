//! The one light model: KHR_lights_punctual lights (from glTF files and recipes), area lights
//! (from recipes), and the default key/fill rig for scenes without lights. How light arrives at
//! a point is the renderer's business (`render::lights`).

use glam::{Vec2, Vec3};

use super::bounds::Bounds;

/// The shape of a light as the file defines it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LightShape {
    /// Parallel light along the node's -Z; intensity in lux.
    Directional,
    /// Omnidirectional light at the node's origin; intensity in candela.
    Point,
    /// Cone along the node's -Z; intensity in candela.
    Spot {
        /// Angle from the axis where the falloff starts (radians, `0 <= inner < outer`).
        inner: f32,
        /// Angle from the axis where the light ends (radians, `<= pi/2`).
        outer: f32,
    },
}

/// A light as the file defines it (placed in the world by the nodes that reference it).
#[derive(Debug, Clone, PartialEq)]
pub struct LightDef {
    /// Light name (`light_<index>` when the file gives none).
    pub name: String,
    /// Its shape.
    pub shape: LightShape,
    /// Linear RGB colour.
    pub color: Vec3,
    /// Intensity: lux for directional lights, candela for point and spot lights.
    pub intensity: f32,
    /// Distance where the light's influence ends (`None`: infinite). Ignored for directional.
    pub range: Option<f32>,
}

/// Where a world-space light is and where it points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LightKind {
    /// `dir`: unit direction the light travels (from the light into the scene).
    Directional {
        /// Unit travel direction.
        dir: Vec3,
    },
    /// A point light at `pos`.
    Point {
        /// World position.
        pos: Vec3,
    },
    /// A spot light at `pos` shining along unit `dir`.
    Spot {
        /// World position.
        pos: Vec3,
        /// Unit cone axis (travel direction).
        dir: Vec3,
        /// Inner cone angle (radians).
        inner: f32,
        /// Outer cone angle (radians).
        outer: f32,
    },
}

/// A light placed in the world at one time.
#[derive(Debug, Clone, PartialEq)]
pub struct Light {
    /// The light's name.
    pub name: String,
    /// Position/direction.
    pub kind: LightKind,
    /// Linear RGB colour.
    pub color: Vec3,
    /// Intensity: lux for directional lights, candela for point and spot lights.
    pub intensity: f32,
    /// Range (`None`: infinite).
    pub range: Option<f32>,
}

/// The shape of an area light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AreaShape {
    /// A `size.x` by `size.y` rectangle.
    Rect {
        /// Side lengths.
        size: Vec2,
    },
    /// A disk of `radius`.
    Disk {
        /// Radius.
        radius: f32,
    },
}

/// A one-sided Lambertian area light at `center` shining along unit `normal`. For shading it
/// acts as a point light of `intensity` candela at its centre (times the emitter's cosine);
/// its shadow is the fraction of `samples` points on its surface that are blocked.
#[derive(Clone, Debug, PartialEq)]
pub struct AreaLight {
    /// The light's name.
    pub name: String,
    /// World centre.
    pub center: Vec3,
    /// Unit direction the light shines along.
    pub normal: Vec3,
    /// Its shape.
    pub shape: AreaShape,
    /// Linear RGB colour.
    pub color: Vec3,
    /// Intensity in candela (at the centre, along the normal).
    pub intensity: f32,
    /// Shadow-ray samples per evaluation.
    pub samples: u32,
}

/// Any light of a render, placed in the world at one time.
#[derive(Clone, Debug, PartialEq)]
pub enum SceneLight {
    /// A directional, point or spot light.
    Punctual(Light),
    /// A rectangle or disk.
    Area(AreaLight),
}

impl SceneLight {
    /// The light's name.
    pub fn name(&self) -> &str {
        match self {
            SceneLight::Punctual(l) => &l.name,
            SceneLight::Area(a) => &a.name,
        }
    }
}

/// Illuminance (lux) the default key light gives at the centre of the bounds.
pub const DEFAULT_KEY_LUX: f32 = 3.0;
/// Illuminance (lux) the default fill light gives at the centre of the bounds.
pub const DEFAULT_FILL_LUX: f32 = 1.0;

/// A key light (upper front-left, warm) and a fill light (right, low, cool) for scenes without
/// lights. Both are point lights at four bounding radii from the centre, with candela chosen so
/// that the illuminance at the centre is [`DEFAULT_KEY_LUX`] / [`DEFAULT_FILL_LUX`] whatever the
/// scene's scale.
pub fn default_lights(bounds: &Bounds) -> Vec<Light> {
    let (center, radius) = bounds.sphere();
    let distance = 4.0 * radius;
    let place = |name: &str, from: Vec3, color: Vec3, lux: f32| Light {
        name: name.into(),
        kind: LightKind::Point {
            pos: center + distance * from.normalize(),
        },
        color,
        // E = I / d^2 at the centre.
        intensity: lux * distance * distance,
        range: None,
    };
    vec![
        place(
            "default_key",
            Vec3::new(-0.6, 0.9, 0.8),
            Vec3::new(1.0, 0.96, 0.9),
            DEFAULT_KEY_LUX,
        ),
        place(
            "default_fill",
            Vec3::new(1.0, 0.2, 0.4),
            Vec3::new(0.85, 0.9, 1.0),
            DEFAULT_FILL_LUX,
        ),
    ]
}
