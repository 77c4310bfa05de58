//! How a [`SceneLight`] arrives at a point, as the shading services see it: KHR_lights_punctual
//! units for punctual lights, and rectangular / disk area lights that cast soft shadows.

use glam::{Vec2, Vec3};

use crate::scene::LightKind;
pub use crate::scene::{AreaLight, AreaShape, SceneLight};
use crate::trace::{concentric_disk, orthonormal_basis};

/// A light as seen from one point: pre-shadow intensity, unit direction to it, distance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Incident {
    pub intensity: Vec3,
    pub to_light: Vec3,
    /// Distance to the light (infinite for directional lights).
    pub distance: f32,
}

/// glTF's recommended range window: `clamp(1 - (d / range)^4, 0, 1)^2`.
fn range_window(d: f32, range: Option<f32>) -> f32 {
    match range {
        Some(r) if r > 0.0 => {
            let x = (d / r).powi(4);
            (1.0 - x).clamp(0.0, 1.0).powi(2)
        }
        _ => 1.0,
    }
}

fn smoothstep(lo: f32, hi: f32, x: f32) -> f32 {
    if hi <= lo {
        return if x >= hi { 1.0 } else { 0.0 };
    }
    let t = ((x - lo) / (hi - lo)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

impl SceneLight {
    /// How the light arrives at `p`: colour x intensity x falloff (inverse square for point,
    /// spot and area lights; a smoothstep between the spot's cone angles; none for
    /// directional lights).
    pub fn incident(&self, p: Vec3) -> Incident {
        match self {
            SceneLight::Punctual(l) => match l.kind {
                LightKind::Directional { dir } => Incident {
                    intensity: l.color * l.intensity,
                    to_light: -dir,
                    distance: f32::INFINITY,
                },
                LightKind::Point { pos } => point(p, pos, l.color * l.intensity, l.range, 1.0),
                LightKind::Spot {
                    pos,
                    dir,
                    inner,
                    outer,
                } => {
                    let to = (pos - p).normalize_or_zero();
                    let cone = smoothstep(outer.cos(), inner.cos(), (-to).dot(dir));
                    point(p, pos, l.color * l.intensity, l.range, cone)
                }
            },
            SceneLight::Area(a) => {
                let to = (a.center - p).normalize_or_zero();
                let emit = a.normal.dot(-to).max(0.0);
                point(p, a.center, a.color * a.intensity, None, emit)
            }
        }
    }

    /// Shadow-ray samples per evaluation (1 for punctual lights).
    pub fn samples(&self) -> u32 {
        match self {
            SceneLight::Punctual(_) => 1,
            SceneLight::Area(a) => a.samples.max(1),
        }
    }

    /// A point on the light for the uniform `u` in `[0,1)^2` (the position itself for point
    /// and spot lights, `None` for directional lights, which are at infinity).
    pub fn sample_point(&self, u: Vec2) -> Option<Vec3> {
        match self {
            SceneLight::Punctual(l) => match l.kind {
                LightKind::Directional { .. } => None,
                LightKind::Point { pos } | LightKind::Spot { pos, .. } => Some(pos),
            },
            SceneLight::Area(a) => {
                let (t, b) = orthonormal_basis(a.normal);
                Some(match a.shape {
                    AreaShape::Rect { size } => {
                        a.center + t * ((u.x - 0.5) * size.x) + b * ((u.y - 0.5) * size.y)
                    }
                    AreaShape::Disk { radius } => {
                        let d = concentric_disk(u) * radius;
                        a.center + t * d.x + b * d.y
                    }
                })
            }
        }
    }
}

fn point(p: Vec3, pos: Vec3, power: Vec3, range: Option<f32>, factor: f32) -> Incident {
    let d = pos - p;
    let dist2 = d.length_squared().max(1e-12);
    let dist = dist2.sqrt();
    Incident {
        intensity: power * (factor * range_window(dist, range) / dist2),
        to_light: d / dist,
        distance: dist,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Light;

    fn punctual(kind: LightKind) -> SceneLight {
        SceneLight::Punctual(Light {
            name: "l".into(),
            kind,
            color: Vec3::ONE,
            intensity: 8.0,
            range: None,
        })
    }

    #[test]
    fn point_light_falls_off_with_the_square_of_distance() {
        let l = punctual(LightKind::Point {
            pos: Vec3::new(0.0, 2.0, 0.0),
        });
        let i = l.incident(Vec3::ZERO);
        assert!((i.intensity.x - 2.0).abs() < 1e-6);
        assert!((i.to_light - Vec3::Y).length() < 1e-6);
        assert!((i.distance - 2.0).abs() < 1e-6);
    }

    #[test]
    fn directional_light_has_no_falloff() {
        let l = punctual(LightKind::Directional { dir: -Vec3::Y });
        let i = l.incident(Vec3::new(100.0, -50.0, 3.0));
        assert_eq!(i.intensity, Vec3::splat(8.0));
        assert_eq!(i.to_light, Vec3::Y);
    }

    #[test]
    fn spot_cone_is_a_smoothstep_between_the_angles() {
        let l = punctual(LightKind::Spot {
            pos: Vec3::new(0.0, 1.0, 0.0),
            dir: -Vec3::Y,
            inner: 0.2,
            outer: 0.4,
        });
        assert!((l.incident(Vec3::ZERO).intensity.x - 8.0).abs() < 1e-5);
        // 0.3 rad off axis: halfway in cosine terms gives smoothstep of the cosine fraction.
        let p = Vec3::new(0.3f32.tan(), 0.0, 0.0);
        let c = 0.3f32.cos();
        let t = (c - 0.4f32.cos()) / (0.2f32.cos() - 0.4f32.cos());
        let want = 8.0 * t * t * (3.0 - 2.0 * t) / (1.0 + p.x * p.x);
        assert!((l.incident(p).intensity.x - want).abs() < 1e-4);
        assert_eq!(l.incident(Vec3::new(10.0, 0.0, 0.0)).intensity, Vec3::ZERO);
    }

    #[test]
    fn area_samples_lie_on_the_light() {
        let a = SceneLight::Area(AreaLight {
            name: "a".into(),
            center: Vec3::new(0.0, 3.0, 0.0),
            normal: -Vec3::Y,
            shape: AreaShape::Rect {
                size: Vec2::new(2.0, 1.0),
            },
            color: Vec3::ONE,
            intensity: 1.0,
            samples: 4,
        });
        for u in [Vec2::ZERO, Vec2::splat(0.999), Vec2::new(0.3, 0.7)] {
            let p = a.sample_point(u).unwrap();
            assert!((p.y - 3.0).abs() < 1e-5);
            assert!(p.x.abs() <= 1.0 + 1e-5 && p.z.abs() <= 1.0 + 1e-5);
        }
    }
}
