//! The page's hand on the scene: a light moved or turned, the camera orbited, panned or
//! zoomed. Each edit is read from the page's JSON and checked (a light the scene has, finite
//! numbers in a sane range), kept in the session's choices, and applied to the loaded job in
//! memory over the scene's own values, so a reload from disk keeps them and Reset view
//! drops them. An edited light or camera no longer follows the recipe's keys: the hand wins.
//!
//! A camera inside an object is allowed: its rays start at the eye whatever surrounds it, so
//! the first hits are the object's inner faces, shaded as any surface seen from its back;
//! nothing diverges and the frame costs what any frame does. An orbit or a zoom passes through
//! geometry on its way, and refusing it mid-drag would freeze the view.

use glam::Vec3;
use serde_json::{json, Value as Json};

use crate::job::Job;
use crate::scene::recipe::{FrameState, Target, Track};
use crate::scene::{Camera, CameraChoice, CameraSelect, LightKind, Projection, SceneLight};

/// No coordinate may be farther than this from the origin: past it a 32-bit float's steps
/// are coarser than any scene's detail and the tracer's epsilons stop meaning anything.
pub const MAX_COORD: f32 = 1.0e6;
/// The field of view's range in degrees: a pinhole past these is a line or a point.
const FOV_RANGE: (f32, f32) = (1.0, 170.0);

/// A light the page moved: its new position and/or travel direction (unit).
#[derive(Clone, Debug, PartialEq)]
pub struct LightEdit {
    pub name: String,
    pub position: Option<Vec3>,
    pub direction: Option<Vec3>,
}

/// The camera the page set: a look-at camera (`fov` in degrees; `None`: the scene's).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraEdit {
    pub position: Vec3,
    pub look_at: Vec3,
    pub fov: Option<f32>,
}

/// A three-number field of `v`, if present: finite and within [`MAX_COORD`].
fn vec3_field(v: &Json, key: &str) -> Result<Option<Vec3>, String> {
    let Some(field) = v.get(key) else {
        return Ok(None);
    };
    let bad = || format!("`{key}` must be three numbers, [x, y, z]");
    let items = field.as_array().filter(|a| a.len() == 3).ok_or_else(bad)?;
    let mut out = [0.0f32; 3];
    for (o, item) in out.iter_mut().zip(items) {
        let x = item.as_f64().ok_or_else(bad)?;
        if !x.is_finite() || x.abs() > f64::from(MAX_COORD) {
            return Err(format!(
                "`{key}`: {x:e} is past {MAX_COORD:e}: coordinates must be finite and within \
                 {MAX_COORD:e} of the origin"
            ));
        }
        *o = x as f32;
    }
    Ok(Some(Vec3::from(out)))
}

/// The light edit a `POST /light` body asks for, checked against the scene's `lights`.
pub fn light_edit(v: &Json, lights: &[SceneLight]) -> Result<LightEdit, String> {
    let name = v
        .get("name")
        .and_then(Json::as_str)
        .ok_or("`name` must name a light, as a string")?;
    let Some(light) = lights.iter().find(|l| l.name() == name) else {
        return Err(unknown_light(name, lights));
    };
    let position = vec3_field(v, "position")?;
    let direction = match vec3_field(v, "direction")? {
        Some(d) if d.length() < 1e-6 => {
            return Err("`direction` has no length: give the way the light travels".into())
        }
        d => d.map(Vec3::normalize),
    };
    if position.is_none() && direction.is_none() {
        return Err(format!(
            "give `light {name}` a `position` or a `direction` ([x, y, z])"
        ));
    }
    if position.is_some() && is_directional(light) {
        return Err(format!(
            "`{name}` is a directional light: it has no position; give its `direction` \
             (the way its light travels)"
        ));
    }
    if direction.is_some()
        && matches!(light, SceneLight::Punctual(l) if matches!(l.kind, LightKind::Point { .. }))
    {
        return Err(format!(
            "`{name}` is a point light: it shines every way; give its `position`"
        ));
    }
    Ok(LightEdit {
        name: name.to_string(),
        position,
        direction,
    })
}

fn is_directional(l: &SceneLight) -> bool {
    matches!(l, SceneLight::Punctual(p) if matches!(p.kind, LightKind::Directional { .. }))
}

fn unknown_light(name: &str, lights: &[SceneLight]) -> String {
    let names: Vec<String> = lights.iter().map(|l| format!("`{}`", l.name())).collect();
    let shown = crate::io::escape_line(name);
    if names.is_empty() {
        format!("no light `{shown}`: this scene has no lights of its own to move (the preview moves the lights a recipe names)")
    } else {
        format!(
            "no light `{shown}` in the scene; its lights: {}",
            names.join(", ")
        )
    }
}

/// The camera a `POST /camera` body asks for.
pub fn camera_edit(v: &Json) -> Result<CameraEdit, String> {
    let need = |key| format!("`{key}` is needed: three numbers, [x, y, z]");
    let position = vec3_field(v, "position")?.ok_or_else(|| need("position"))?;
    let look_at = vec3_field(v, "look_at")?.ok_or_else(|| need("look_at"))?;
    let fov = match v.get("fov") {
        None | Some(Json::Null) => None,
        Some(f) => {
            let x = f.as_f64().ok_or("`fov` must be a number of degrees")?;
            if !(f64::from(FOV_RANGE.0)..=f64::from(FOV_RANGE.1)).contains(&x) {
                return Err(format!(
                    "`fov` {x} is outside {}..{} degrees",
                    FOV_RANGE.0, FOV_RANGE.1
                ));
            }
            Some(x as f32)
        }
    };
    let gap = (position - look_at).length();
    if gap <= position.abs().max(look_at.abs()).max_element() * 1e-5 || gap < 1e-6 {
        return Err(
            "`position` and `look_at` are the same point: the camera would look nowhere".into(),
        );
    }
    Ok(CameraEdit {
        position,
        look_at,
        fov,
    })
}

/// The scene's own lights, camera and keys, which the page's edits are applied over, and the
/// scene's middle (a moved spot or area light keeps aiming near it).
pub struct Own {
    pub lights: Vec<SceneLight>,
    pub camera: CameraChoice,
    pub tracks: Vec<Track>,
    pub centre: Vec3,
}

impl Own {
    /// What `job` has of its own, before any edit.
    pub fn of(job: &Job) -> Own {
        Own {
            lights: job.lights.clone(),
            camera: job.camera.clone(),
            tracks: job.tracks.clone(),
            centre: job.scene.frame(0.0).bounds.sphere().0,
        }
    }
}

/// `job` with the page's edits over its own lights, camera and keys.
pub fn apply(job: &mut Job, own: &Own, edits: &Edits) {
    job.lights = own.lights.clone();
    for e in &edits.lights {
        if let Some(l) = job.lights.iter_mut().find(|l| l.name() == e.name) {
            move_light(l, e, own.centre);
        }
    }
    job.camera = match edits.camera {
        None => own.camera.clone(),
        Some(c) => {
            let (up, fov) = match &own.camera {
                CameraChoice::LookAt { up, fov, .. } => (*up, *fov),
                CameraChoice::Scene(_) => (Vec3::Y, 40.0),
            };
            CameraChoice::LookAt {
                position: c.position,
                look_at: c.look_at,
                up,
                fov: c.fov.unwrap_or(fov),
            }
        }
    };
    job.tracks = own
        .tracks
        .iter()
        .filter(|t| match &t.target {
            Target::Camera(_) => edits.camera.is_none(),
            Target::Light { light, .. } => !own
                .lights
                .get(*light)
                .is_some_and(|l| edits.lights.iter().any(|e| e.name == l.name())),
            _ => true,
        })
        .cloned()
        .collect();
}

/// The page's edits of lights (one per light, the newest) and of the camera.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Edits {
    pub lights: Vec<LightEdit>,
    pub camera: Option<CameraEdit>,
}

impl Edits {
    /// Keeps `e` in place of an earlier edit of its light (merging what each gave).
    pub fn light(&mut self, e: LightEdit) {
        match self.lights.iter_mut().find(|l| l.name == e.name) {
            Some(old) => {
                old.position = e.position.or(old.position);
                old.direction = e.direction.or(old.direction);
                // A new position alone re-aims the light at the scene.
                if e.position.is_some() && e.direction.is_none() {
                    old.direction = None;
                }
            }
            None => self.lights.push(e),
        }
    }
}

/// Moves `l` as `e` says. A spot or area light given only a position keeps aiming where it
/// aimed: at the point of its axis nearest `centre` (the scene's middle).
fn move_light(l: &mut SceneLight, e: &LightEdit, centre: Vec3) {
    let aim = |pos: Vec3, dir: Vec3| {
        let along = (centre - pos).dot(dir);
        pos + dir * if along > 1e-3 { along } else { 1.0 }
    };
    let turned = |old_pos: Vec3, old_dir: Vec3, new_pos: Vec3| match e.direction {
        Some(d) => d,
        None => (aim(old_pos, old_dir) - new_pos).normalize_or(old_dir),
    };
    match l {
        SceneLight::Punctual(p) => match &mut p.kind {
            LightKind::Directional { dir } => *dir = e.direction.unwrap_or(*dir),
            LightKind::Point { pos } => *pos = e.position.unwrap_or(*pos),
            LightKind::Spot { pos, dir, .. } => {
                let new_pos = e.position.unwrap_or(*pos);
                *dir = turned(*pos, *dir, new_pos);
                *pos = new_pos;
            }
        },
        SceneLight::Area(a) => {
            let new_pos = e.position.unwrap_or(a.center);
            a.normal = turned(a.center, a.normal, new_pos);
            a.center = new_pos;
        }
    }
}

/// The lights and camera as they are at `frame` (keys applied), for the page's handles:
/// each light's name, kind, position and direction; the camera's eye, target and fov.
pub fn posed(job: &Job, frame: f32, time: f32) -> Json {
    let mut state = FrameState::new(&job.lights, &job.camera);
    state.apply(&job.tracks, frame, &job.scene);
    let lights: Vec<Json> = state.lights.iter().map(light_json).collect();
    let camera = match &state.camera {
        CameraChoice::LookAt {
            position,
            look_at,
            fov,
            ..
        } => json!({"position": position.to_array(), "look_at": look_at.to_array(), "fov": fov}),
        CameraChoice::Scene(sel) => scene_camera(job, sel, time),
    };
    json!({"lights": lights, "camera": camera})
}

fn light_json(l: &SceneLight) -> Json {
    let (kind, pos, dir) = match l {
        SceneLight::Punctual(p) => match p.kind {
            LightKind::Directional { dir } => ("directional", None, Some(dir)),
            LightKind::Point { pos } => ("point", Some(pos), None),
            LightKind::Spot { pos, dir, .. } => ("spot", Some(pos), Some(dir)),
        },
        SceneLight::Area(a) => ("area", Some(a.center), Some(a.normal)),
    };
    json!({
        "name": l.name(),
        "kind": kind,
        "position": pos.map(|p| p.to_array()),
        "direction": dir.map(|d| d.to_array()),
    })
}

/// A scene camera (or the framing one) as eye, target and fov: the target on its axis at
/// the scene's middle's depth.
fn scene_camera(job: &Job, sel: &CameraSelect, time: f32) -> Json {
    let f = job.scene.frame(time);
    let aspect = job.settings.width as f32 / job.settings.height.max(1) as f32;
    let cam = match sel {
        CameraSelect::Default if f.cameras.is_empty() => Camera::framing(&f.bounds, aspect),
        _ => f
            .camera(sel, aspect)
            .unwrap_or_else(|_| Camera::framing(&f.bounds, aspect)),
    };
    let eye = cam.position();
    let forward = -cam
        .world_from_camera
        .z_axis
        .truncate()
        .normalize_or(Vec3::Z);
    let depth = (f.bounds.sphere().0 - eye).dot(forward).max(1.0);
    let fov = match cam.projection {
        Projection::Perspective { yfov, .. } => yfov.to_degrees(),
        _ => 40.0,
    };
    json!({
        "position": eye.to_array(),
        "look_at": (eye + forward * depth).to_array(),
        "fov": fov,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_past_the_range_or_not_three_are_refused_with_the_field_named() {
        let bad = [
            (
                json!({"position": [0, 0, 1e300], "look_at": [0, 0, 0]}),
                "`position`: 1e300 is past 1e6",
            ),
            (
                json!({"position": [0, 0], "look_at": [0, 0, 0]}),
                "`position` must be three numbers",
            ),
            (
                json!({"position": [0, "a", 0], "look_at": [0, 0, 0]}),
                "`position` must be three numbers",
            ),
            (json!({"position": [1, 2, 3]}), "`look_at` is needed"),
            (
                json!({"position": [1, 2, 3], "look_at": [1, 2, 3]}),
                "the same point",
            ),
            (
                json!({"position": [1, 2, 3], "look_at": [0, 0, 0], "fov": 0}),
                "`fov` 0 is outside 1..170",
            ),
        ];
        for (v, want) in bad {
            let e = camera_edit(&v).unwrap_err();
            assert!(e.contains(want), "{v}: {e}");
        }
        assert_eq!(
            camera_edit(&json!({"position": [1, 2, 3], "look_at": [0, 0, 0], "fov": 30})),
            Ok(CameraEdit {
                position: Vec3::new(1.0, 2.0, 3.0),
                look_at: Vec3::ZERO,
                fov: Some(30.0)
            })
        );
    }

    #[test]
    fn an_area_light_moved_keeps_aiming_at_the_point_of_its_axis_nearest_the_middle() {
        let mut l = SceneLight::Area(crate::scene::AreaLight {
            name: "a".into(),
            center: Vec3::new(0.0, 4.0, 0.0),
            normal: -Vec3::Y,
            shape: crate::scene::AreaShape::Disk { radius: 1.0 },
            color: Vec3::ONE,
            intensity: 1.0,
            samples: 1,
        });
        let e = LightEdit {
            name: "a".into(),
            position: Some(Vec3::new(4.0, 0.0, 0.0)),
            direction: None,
        };
        move_light(&mut l, &e, Vec3::ZERO);
        let SceneLight::Area(a) = l else {
            unreachable!()
        };
        assert_eq!((a.center, a.normal), (Vec3::new(4.0, 0.0, 0.0), -Vec3::X));
    }

    #[test]
    fn a_newer_position_re_aims_and_a_direction_is_kept_with_a_position() {
        let mut e = Edits::default();
        let edit = |p: Option<[f32; 3]>, d: Option<[f32; 3]>| LightEdit {
            name: "s".into(),
            position: p.map(Vec3::from),
            direction: d.map(Vec3::from),
        };
        e.light(edit(None, Some([0.0, -1.0, 0.0])));
        e.light(edit(Some([1.0, 2.0, 3.0]), None));
        assert_eq!(e.lights, [edit(Some([1.0, 2.0, 3.0]), None)]);
        e.light(edit(None, Some([0.0, 0.0, -1.0])));
        assert_eq!(
            e.lights,
            [edit(Some([1.0, 2.0, 3.0]), Some([0.0, 0.0, -1.0]))]
        );
    }
}
