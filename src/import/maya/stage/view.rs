//! The recipe's shapes from Maya's creation nodes, its camera and its lights, at their
//! transforms' world placement. Maya's defaults where the file sets nothing: a polyCube 1 on
//! a side, a polySphere and polyCylinder of radius 1 (the cylinder 2 high), a polyPlane 1 by
//! 1; a camera of 35 mm focal length behind a 0.945 inch vertical aperture, its centre of
//! interest 5 ahead; lights of intensity 1 and white.

use std::fmt::Write;

use glam::Vec3;

use super::super::scene::{Node, Scene};
use super::super::Warning;
use super::{dag, list, quote};

/// Names of the cameras every Maya scene starts with.
const STARTUP: [&str; 4] = ["persp", "top", "front", "side"];

/// The shape keys of a creation node, the triangles the recipe's shape will have (at its
/// default resolution), and a scale the shape takes before its placement (a polyPlane's
/// width and height on a unit square).
pub fn shape(n: &Node) -> Option<(String, u64, Vec3)> {
    let f = |short: &str, long: &str, d: f32| dag::num(n, short, long, d);
    Some(match n.ty.as_str() {
        "polyCube" => {
            let size = [
                f("w", "width", 1.0),
                f("h", "height", 1.0),
                f("d", "depth", 1.0),
            ];
            (
                format!("shape = \"box\"\nsize = {}", list(size)),
                12,
                Vec3::ONE,
            )
        }
        "polySphere" => (
            format!("shape = \"sphere\"\nradius = {}", f("r", "radius", 1.0)),
            2 * 48 * 24,
            Vec3::ONE,
        ),
        "polyPlane" => {
            let (w, h) = (f("w", "width", 1.0), f("h", "height", 1.0));
            (
                "shape = \"plane\"\nsize = 1".into(),
                2,
                Vec3::new(w, 1.0, h),
            )
        }
        "polyCylinder" => {
            let (r, h) = (f("r", "radius", 1.0), f("h", "height", 2.0));
            let (lo, hi) = (-h / 2.0, h / 2.0);
            let profile = format!("[[0, {lo}], [{r}, {lo}], [{r}, {hi}], [0, {hi}]]");
            (
                format!("shape = \"lathe\"\nprofile = {profile}\nsmooth = false"),
                2 * 64 * 3,
                Vec3::ONE,
            )
        }
        _ => return None,
    })
}

/// The `[camera]` table, or nothing when the scene has no camera it can use.
pub fn camera(scene: &Scene, warnings: &mut Vec<Warning>) -> String {
    let cams: Vec<usize> = (0..scene.nodes.len())
        .filter(|&i| scene.nodes[i].ty == "camera")
        .collect();
    let holder = |i: usize| &scene.nodes[dag::holder(scene, i)];
    let chosen = cams
        .iter()
        .copied()
        .find(|&i| !STARTUP.contains(&holder(i).name.as_str()))
        .or_else(|| cams.iter().copied().find(|&i| holder(i).name == "persp"));
    let Some(cam) = chosen else {
        return String::new();
    };
    let n = &scene.nodes[cam];
    if dag::num(n, "o", "orthographic", 0.0) != 0.0 {
        warnings.push(Warning {
            at: n.at,
            message: format!(
                "camera `{}` is orthographic; the recipe frames the scene itself",
                n.name
            ),
        });
        return String::new();
    }
    let world = dag::world(scene, dag::holder(scene, cam));
    let eye = world.transform_point3(Vec3::ZERO);
    let ahead = world
        .transform_vector3(Vec3::NEG_Z)
        .normalize_or(Vec3::NEG_Z);
    let up = world.transform_vector3(Vec3::Y).normalize_or(Vec3::Y);
    let coi = dag::num(n, "coi", "centerOfInterest", 5.0);
    let focal = dag::num(n, "fl", "focalLength", 35.0);
    let aperture = dag::nums(n, "cap", "cameraAperture")
        .and_then(|v| v.get(1).copied())
        .unwrap_or(0.945);
    let fov = 2.0 * (aperture * 25.4 / 2.0 / focal).atan().to_degrees();
    let mut s = String::new();
    let _ = writeln!(s, "\n[camera]  # {}", quote(&holder(cam).name));
    let _ = writeln!(s, "position = {}", list(eye.to_array()));
    let _ = writeln!(s, "look_at = {}", list((eye + ahead * coi).to_array()));
    let _ = writeln!(s, "up = {}", list(up.to_array()));
    let _ = writeln!(s, "fov = {}", super::round(fov));
    s
}

/// A `[[light]]` per light the recipe has a type for.
pub fn lights(scene: &Scene, warnings: &mut Vec<Warning>) -> String {
    let mut s = String::new();
    for (i, n) in scene.nodes.iter().enumerate() {
        let kind = match n.ty.as_str() {
            "directionalLight" => "directional",
            "pointLight" => "point",
            "spotLight" => "spot",
            "areaLight" => "rect",
            t if t.ends_with("Light") && t != "lightLinker" => {
                warnings.push(Warning {
                    at: n.at,
                    message: format!("light `{}` ({t}) has no recipe light; left out", n.name),
                });
                continue;
            }
            _ => continue,
        };
        let holder = dag::holder(scene, i);
        let world = dag::world(scene, holder);
        let at = world.transform_point3(Vec3::ZERO);
        let dir = world
            .transform_vector3(Vec3::NEG_Z)
            .normalize_or(Vec3::NEG_Z);
        let color = match dag::nums(n, "cl", "color").as_deref() {
            Some([r, g, b, ..]) => [*r, *g, *b],
            _ => [1.0; 3],
        };
        let _ = writeln!(
            s,
            "\n[[light]]\nname = {}\ntype = \"{kind}\"",
            quote(&scene.nodes[holder].name)
        );
        let _ = writeln!(
            s,
            "color = {}\nintensity = {}",
            list(color),
            dag::num(n, "in", "intensity", 1.0)
        );
        if kind != "directional" {
            let _ = writeln!(s, "position = {}", list(at.to_array()));
        }
        if kind != "point" {
            let _ = writeln!(s, "direction = {}", list(dir.to_array()));
        }
        if kind == "spot" {
            let cone = dag::num(n, "ca", "coneAngle", 40.0);
            let _ = writeln!(s, "outer = {}", super::round(cone / 2.0));
        }
        if kind == "rect" {
            // Maya's area light is the square -1..1 of its transform.
            let (scale, _, _) = world.to_scale_rotation_translation();
            let _ = writeln!(s, "size = {}", list([2.0 * scale.x, 2.0 * scale.y]));
        }
    }
    s
}
