//! `[[animate]]` targets, parsed once into a typed [`Target`], and the [`Track`]s that key them.

use glam::Vec3;

use super::error::{listing, RecipeError, Source};
use super::schema::{AnimateSpec, Interp};
use crate::scene::animation::{Interpolation, Sampler};
use crate::scene::{CameraChoice, LightKind, SceneLight};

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
    let width = target_width(&target);
    if let Some((f, v)) = keys.iter().find(|(_, v)| v.len() != width) {
        return Err(src.error(
            keys_span,
            format!(
                "animate '{name}': keys need {width} value{}; the key at frame {f} has {}",
                if width == 1 { "" } else { "s" },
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

fn target_width(t: &Target) -> usize {
    match t {
        Target::Light {
            property: LightProperty::Intensity,
            ..
        }
        | Target::Camera(CameraProperty::Fov) => 1,
        Target::Light { .. } | Target::Camera(_) => 3,
    }
}

const FORMS: &str = "light.NAME.PROPERTY or camera.PROPERTY";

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
        _ => Err(format!("animate target '{target}' is not {FORMS}")),
    }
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
        Target::Light { light, property } => set_light(&mut lights[light], property, v, v3()),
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
    }
}

fn set_light(l: &mut SceneLight, p: LightProperty, v: &[f32], v3: Vec3) {
    let dir = v3.normalize_or(-Vec3::Y);
    match (l, p) {
        (SceneLight::Punctual(l), LightProperty::Color) => l.color = v3,
        (SceneLight::Punctual(l), LightProperty::Intensity) => l.intensity = v[0],
        (SceneLight::Area(a), LightProperty::Color) => a.color = v3,
        (SceneLight::Area(a), LightProperty::Intensity) => a.intensity = v[0],
        (SceneLight::Area(a), LightProperty::Position) => a.center = v3,
        (SceneLight::Area(a), LightProperty::Direction) => a.normal = dir,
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
