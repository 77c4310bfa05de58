//! Recipe animation: every target kind and interpolation mode with hand-computed values, the
//! water surface in time, object animation through the real CLI, and bad targets.

use std::path::{Path, PathBuf};
use std::process::Command;

use glam::{Quat, Vec2, Vec3, Vec4};
use shadetree::job::height_image;
use shadetree::scene::procedural::{Water, Wave};
use shadetree::scene::recipe::schema::Interp;
use shadetree::scene::recipe::{sampler, FrameState, Recipe, Target};
use shadetree::scene::CameraChoice;

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn close(a: f32, b: f32) {
    assert!((a - b).abs() < 1e-5, "{a} != {b}");
}

fn at(interp: Interp, keys: &[(f32, Vec<f32>)], t: f32) -> f32 {
    let s = sampler(interp, keys, 1);
    let mut out = [f32::NAN];
    s.sample(t, false, &mut out);
    out[0]
}

#[test]
fn step_holds_the_previous_key() {
    let keys = [(0.0, vec![1.0]), (10.0, vec![5.0])];
    close(at(Interp::Step, &keys, -1.0), 1.0);
    close(at(Interp::Step, &keys, 9.9), 1.0);
    close(at(Interp::Step, &keys, 10.0), 5.0);
    close(at(Interp::Step, &keys, 20.0), 5.0);
}

#[test]
fn linear_is_a_straight_line_between_keys() {
    let keys = [(0.0, vec![1.0]), (10.0, vec![5.0])];
    // 1 + (5 - 1) * 0.25 = 2.
    close(at(Interp::Linear, &keys, 2.5), 2.0);
    close(at(Interp::Linear, &keys, 10.0), 5.0);
}

#[test]
fn smooth_is_a_hermite_cubic_with_catmull_rom_tangents() {
    // Two keys: flat ends, so s = 0.25 gives h01 = 3 s^2 - 2 s^3 = 0.15625 -> 1.5625.
    let two = [(0.0, vec![0.0]), (10.0, vec![10.0])];
    close(at(Interp::Smooth, &two, 2.5), 1.5625);
    close(at(Interp::Smooth, &two, 5.0), 5.0);
    // Three keys: the middle tangent is (30 - 0) / 20 = 1.5 per frame. At frame 5 (s = 0.5,
    // dt = 10): h01 * 10 + h11 * dt * 1.5 = 0.5 * 10 - 0.125 * 10 * 1.5 = 3.125.
    let three = [(0.0, vec![0.0]), (10.0, vec![10.0]), (20.0, vec![30.0])];
    close(at(Interp::Smooth, &three, 5.0), 3.125);
    // Past the middle: s = 0.5 of (10, 20): h00 * 10 + h10 * 10 * 1.5 + h01 * 30
    // = 5 + 0.125 * 15 + 15 = 21.875.
    close(at(Interp::Smooth, &three, 15.0), 21.875);
}

const SCENE: &str = r#"
[[material]]
name = "clay"
base_color = [0.8, 0.8, 0.8]

[[material]]
name = "ink"
base_color = [0.0, 0.0, 0.0]
graph = "g.shade"

[[object]]
name = "block"
shape = "box"
material = "clay"

[[light]]
name = "sun"
type = "directional"
direction = [0, -1, 0]

[camera]
position = [0, 0, 5]
look_at = [0, 0, 0]

[[shading.assign]]
object = "block"
graph = "g.shade"
"#;

const GRAPH: &str =
    "shader g(float F = 0.0, color tint = #ffffff) {\n    out color Ci = tint * F;\n}\n";

fn recipe(extra: &str) -> (tempfile::TempDir, Recipe) {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "g.shade", GRAPH);
    let p = write(dir.path(), "r.toml", &format!("{SCENE}{extra}"));
    let r = Recipe::load(&p, &height_image).unwrap_or_else(|e| panic!("{e}"));
    (dir, r)
}

fn state_at(r: &Recipe, frame: f32) -> FrameState {
    let mut s = FrameState::new(&r.lights, &r.camera);
    s.apply(&r.tracks, frame, &r.scene);
    s
}

#[test]
fn object_translate_rotate_and_scale_are_keyed() {
    let (_d, r) = recipe(
        r#"
[[animate]]
target = "object.block.translate"
keys = [[0, [0, 0, 0]], [10, [2, 0, 0]]]
[[animate]]
target = "object.block.rotate"
keys = [[0, [0, 0, 0]], [10, [0, 90, 0]]]
[[animate]]
target = "object.block.scale"
keys = [[0, [1, 1, 1]], [10, [3, 1, 1]]]
interpolation = "step"
"#,
    );
    let s = state_at(&r, 5.0);
    let node = r
        .scene
        .nodes
        .iter()
        .position(|n| n.name == "block")
        .unwrap() as u32;
    let e = s.edits.trs.iter().find(|(n, _)| *n == node).unwrap().1;
    assert_eq!(e.translation, Some(Vec3::new(1.0, 0.0, 0.0)));
    // Halfway to 90 degrees about Y is 45 degrees.
    let q = e.rotation.unwrap();
    assert!(q.angle_between(Quat::from_rotation_y(45f32.to_radians())) < 1e-5);
    assert_eq!(
        e.scale,
        Some(Vec3::ONE),
        "step holds the first key until frame 10"
    );
    assert_eq!(
        state_at(&r, 10.0).edits.trs[0].1.scale,
        Some(Vec3::new(3.0, 1.0, 1.0))
    );
}

#[test]
fn object_animation_moves_the_geometry() {
    let (_d, r) = recipe(
        r#"
[[animate]]
target = "object.block.translate"
keys = [[0, [0, 0, 0]], [10, [2, 0, 0]]]
"#,
    );
    let bounds_at = |frame: f32| {
        let s = state_at(&r, frame);
        r.scene.frame_edited(0.0, &s.edits).bounds
    };
    // The unit box spans x in [-0.5, 0.5]; at frame 5 it is 1 to the right.
    let (b0, b5) = (bounds_at(0.0), bounds_at(5.0));
    close(b0.min.x, -0.5);
    close(b5.min.x, 0.5);
    close(b5.max.x, 1.5);
    close(b5.min.y, b0.min.y);
}

#[test]
fn material_base_color_is_keyed_with_and_without_alpha() {
    let (_d, r) = recipe(
        r#"
[[animate]]
target = "material.clay.base_color"
keys = [[0, [0, 0, 0]], [4, [1, 0.5, 0.25]]]
[[animate]]
target = "material.ink.base_color"
keys = [[0, [1, 1, 1, 0]], [4, [1, 1, 1, 1]]]
"#,
    );
    let s = state_at(&r, 1.0);
    let m = s.materials.unwrap();
    let clay = r.scene.material_index("clay").unwrap() as usize;
    let ink = r.scene.material_index("ink").unwrap() as usize;
    assert_eq!(m[clay].base_color, Vec4::new(0.25, 0.125, 0.0625, 1.0));
    assert_eq!(m[ink].base_color, Vec4::new(1.0, 1.0, 1.0, 0.25));
}

#[test]
fn graph_parameters_are_keyed_per_graph() {
    let (_d, r) = recipe(
        r#"
[[animate]]
target = "param.F"
keys = [[0, 1], [10, 0]]
[[animate]]
target = "param.block.tint"
keys = [[0, [1, 0, 0]], [10, [0, 0, 1]]]
[[animate]]
target = "param.ink.F"
keys = [[0, 2]]
"#,
    );
    let s = state_at(&r, 5.0);
    // Graph 0 is [shading]; the material graph of `ink` comes next, then the assign.
    assert_eq!(
        s.params,
        vec![
            (0, "F".to_string(), "0.5".to_string()),
            (2, "tint".to_string(), "rgb(0.5, 0, 0.5)".to_string()),
            (1, "F".to_string(), "2".to_string()),
        ]
    );
}

#[test]
fn lights_and_camera_are_keyed() {
    let (_d, r) = recipe(
        r#"
[[animate]]
target = "light.sun.intensity"
keys = [[0, 1], [10, 3]]
[[animate]]
target = "camera.fov"
keys = [[0, 20], [10, 40]]
interpolation = "smooth"
"#,
    );
    let s = state_at(&r, 5.0);
    match &s.lights[0] {
        shadetree::scene::SceneLight::Punctual(l) => close(l.intensity, 2.0),
        other => panic!("{other:?}"),
    }
    match s.camera {
        CameraChoice::LookAt { fov, .. } => close(fov, 30.0),
        other => panic!("{other:?}"),
    }
}

#[test]
fn targets_are_parsed_once_into_typed_targets() {
    let (_d, r) = recipe("[[animate]]\ntarget = \"object.block.scale\"\nkeys = [[0, [1, 1, 1]]]\n");
    assert!(matches!(r.tracks[0].target, Target::Object { .. }));
}

fn morph_gltf() -> Option<PathBuf> {
    crate::support::skip::shared_asset("gltf/AnimatedMorphCube/glTF/AnimatedMorphCube.gltf")
}

#[test]
fn morph_weights_of_a_gltf_mesh_are_keyed() {
    let Some(gltf) = morph_gltf() else { return };
    let dir = tempfile::tempdir().unwrap();
    let scene = shadetree::scene::Scene::load(&gltf).unwrap();
    let node = scene.nodes.iter().find(|n| n.mesh.is_some()).unwrap();
    let name = node.name.clone();
    let text = format!(
        "gltf = {:?}\n[[animate]]\ntarget = \"mesh.{name}.weights\"\nkeys = [[0, [0, 0]], [2, [1, 0.5]]]\n",
        gltf.display().to_string()
    );
    let r = Recipe::load(&write(dir.path(), "m.toml", &text), &height_image)
        .unwrap_or_else(|e| panic!("{e}"));
    let s = state_at(&r, 1.0);
    assert_eq!(s.edits.weights.len(), 1);
    assert_eq!(s.edits.weights[0].1, vec![0.5, 0.25]);
    // The keyed weights move the geometry away from the unmorphed frame.
    let still = r.scene.frame(0.0);
    let moved = r.scene.frame_edited(0.0, &s.edits);
    assert_ne!(still.positions, moved.positions);
}

fn one_wave() -> Water {
    Water::new(
        Vec2::new(4.0, 4.0),
        8,
        vec![Wave {
            amplitude: 0.1,
            wavelength: 2.0,
            direction: Vec2::new(1.0, 0.0),
            speed: 0.5,
            phase: 0.0,
        }],
    )
}

#[test]
fn water_height_is_a_travelling_sine() {
    let w = one_wave();
    // k = 2 pi / 2 = pi; h = 0.1 sin(pi (x - 0.5 t)).
    close(w.height(0.5, 0.0, 0.0), 0.1);
    close(w.height(0.5, 3.0, 1.0), 0.0);
    close(w.height(1.0, 0.0, 1.0), 0.1);
    // The gradient at the origin is 0.1 pi cos(0) along x.
    let g = w.gradient(0.0, 0.0, 0.0);
    close(g.x, 0.1 * std::f32::consts::PI);
    close(g.y, 0.0);
}

#[test]
fn water_normals_are_the_analytic_gradient_normals() {
    let w = Water {
        waves: vec![
            one_wave().waves[0],
            Wave {
                amplitude: 0.03,
                wavelength: 0.7,
                direction: Vec2::new(0.6, 0.8),
                speed: 1.3,
                phase: 0.4,
            },
        ],
        ..one_wave()
    };
    let t = 0.75;
    let p = w.primitive(t);
    let normals = p.normals.as_ref().unwrap();
    for (pos, n) in p.positions.iter().zip(normals) {
        close(pos.y, w.height(pos.x, pos.z, t));
        // Central differences of the height agree with the analytic gradient.
        let e = 1e-3;
        let gx = (w.height(pos.x + e, pos.z, t) - w.height(pos.x - e, pos.z, t)) / (2.0 * e);
        let gz = (w.height(pos.x, pos.z + e, t) - w.height(pos.x, pos.z - e, t)) / (2.0 * e);
        let want = Vec3::new(-gx, 1.0, -gz).normalize();
        assert!((*n - want).length() < 2e-3, "{n} vs {want}");
        assert!((n.length() - 1.0).abs() < 1e-5);
    }
}

#[test]
fn water_is_continuous_and_deterministic_in_time() {
    let w = one_wave();
    let (a, b) = (w.primitive(1.0), w.primitive(1.0 + 1e-3));
    // |dh/dt| <= amplitude * k * speed = 0.1 * pi * 0.5 per second.
    let bound = 0.1 * std::f32::consts::PI * 0.5 * 1e-3 + 1e-6;
    for (p, q) in a.positions.iter().zip(&b.positions) {
        assert!((p.y - q.y).abs() <= bound, "{} -> {}", p.y, q.y);
    }
    let (na, nb) = (a.normals.unwrap(), b.normals.unwrap());
    for (m, n) in na.iter().zip(&nb) {
        assert!((*m - *n).length() < 1e-3);
    }
    assert_eq!(w.primitive(2.5), w.primitive(2.5));
    assert_ne!(w.primitive(0.0).positions, w.primitive(0.5).positions);
}

fn shadetree(args: &[&str], dir: &Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_shadetree"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

const MOVING: &str = r#"
width = 32
height = 16
spp = 1
output = "f####.png"

[[object]]
name = "block"
shape = "box"
size = [1, 1, 1]

[[object]]
name = "sea"
shape = "water"
size = [2, 2]
resolution = 4
waves = [{ amplitude = 0.02, wavelength = 1.0, direction = [1, 0], speed = 1.0 }]
translate = [0, -3, 0]

[camera]
position = [0, 0, 6]
look_at = [0, 0, 0]
fov = 30

[animation]
frames = [1, 2]
[[animate]]
target = "object.block.translate"
keys = [[1, [-1.5, 0, 0]], [2, [1.5, 0, 0]]]
"#;

#[test]
fn a_moving_object_renders_where_its_keys_put_it() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "r.toml", MOVING);
    let o = shadetree(&["render", "r.toml", "--quiet"], dir.path());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let alpha = |f: &str, x: u32, y: u32| {
        image::open(dir.path().join(f))
            .unwrap()
            .to_rgba8()
            .get_pixel(x, y)[3]
    };
    // Frame 1: the block is left of centre; frame 2: right of it.
    assert_eq!(alpha("f0001.png", 9, 8), 255);
    assert_eq!(alpha("f0001.png", 22, 8), 0);
    assert_eq!(alpha("f0002.png", 9, 8), 0);
    assert_eq!(alpha("f0002.png", 22, 8), 255);
}

#[test]
fn a_target_naming_nothing_is_an_error_at_its_position_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let bad = MOVING.replace("object.block.translate", "object.blok.translate");
    write(dir.path(), "r.toml", &bad);
    let o = shadetree(&["render", "r.toml"], dir.path());
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    let line = bad.lines().position(|l| l.contains("object.blok")).unwrap() + 1;
    assert!(err.contains(&format!("r.toml:{line}:10:")), "{err}");
    assert!(
        err.contains("'blok'") && err.contains("objects: 'block', 'sea'"),
        "{err}"
    );
    assert!(!dir.path().join("f0001.png").exists());
    for (target, says) in [
        ("material.stone.base_color", "no material called 'stone'"),
        (
            "param.nobody.F",
            "no graph is assigned to a material or object called 'nobody'",
        ),
        ("light.moon.intensity", "no [[light]] called 'moon'"),
        ("mesh.block.weights", "has no morph targets"),
        ("orbit.x", "is not light.NAME.PROPERTY"),
    ] {
        write(
            dir.path(),
            "r.toml",
            &MOVING.replace("object.block.translate", target),
        );
        let o = shadetree(&["render", "r.toml"], dir.path());
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{err}");
        assert!(
            err.contains(says) && err.contains("r.toml:"),
            "{target}: {err}"
        );
    }
}

#[test]
fn a_keyed_parameter_the_graph_lacks_is_an_error_at_the_target() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "g.shade", GRAPH);
    let text = MOVING.replace("[animation]", "[shading]\ngraph = \"g.shade\"\n[animation]")
        + "[[animate]]\ntarget = \"param.Q\"\nkeys = [[1, 0.5]]\n";
    write(dir.path(), "r.toml", &text);
    let o = shadetree(&["render", "r.toml"], dir.path());
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("no parameter `Q`") && err.contains("r.toml:"),
        "{err}"
    );
}

#[test]
fn keyed_parameters_change_the_picture() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "g.shade", GRAPH);
    let text = MOVING
        .replace("[animation]", "[shading]\ngraph = \"g.shade\"\n[animation]")
        .replace("object.block.translate", "param.F")
        .replace(
            "[[1, [-1.5, 0, 0]], [2, [1.5, 0, 0]]]",
            "[[1, 0.0], [2, 1.0]]",
        );
    write(dir.path(), "r.toml", &text);
    let o = shadetree(&["render", "r.toml", "--quiet"], dir.path());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let px = |f: &str| {
        image::open(dir.path().join(f))
            .unwrap()
            .to_rgba8()
            .get_pixel(16, 8)
            .0
    };
    // Ci = tint * F: black at F = 0, white at F = 1.
    assert_eq!(px("f0001.png"), [0, 0, 0, 255]);
    assert_eq!(px("f0002.png"), [255, 255, 255, 255]);
}

/// A recipe without a camera is framed from the bounds of every pose of the job, not of the
/// frame: a ground pixel the jumping block never covers keeps its exact depth from frame to
/// frame (a camera refitted per frame would move as the block rises).
#[test]
fn a_framing_camera_holds_still_while_an_object_jumps() {
    let dir = tempfile::tempdir().unwrap();
    write(
        dir.path(),
        "jump.toml",
        r#"
[[material]]
name = "clay"
base_color = [0.8, 0.8, 0.8]

[[object]]
name = "ground"
shape = "plane"
size = 6.0
material = "clay"

[[object]]
name = "block"
shape = "box"
material = "clay"

[animation]
frames = [0, 10]

[[animate]]
target = "object.block.translate"
keys = [[0, [0, 0.5, 0]], [10, [0, 4, 0]]]
"#,
    );
    let render = |frames: &str, out: &str| {
        let o = Command::new(env!("CARGO_BIN_EXE_shadetree"))
            .current_dir(dir.path())
            .args(["render", "jump.toml", "--frames", frames, "-o"])
            .arg(format!("{out}####.png"))
            .arg("--exr")
            .arg(format!("{out}####.exr"))
            .args([
                "--aov", "depth", "--width", "48", "--height", "32", "--spp", "1",
            ])
            .arg("--quiet")
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    render("0..10:5", "f");
    // The camera comes from the keys, not from the frames asked for: frame 5 rendered alone
    // is the same file.
    render("5..5", "g");
    let bytes = |name: &str| std::fs::read(dir.path().join(name)).unwrap();
    assert_eq!(bytes("f0005.png"), bytes("g0005.png"));
    let depth = |frame: u32| -> Vec<f32> {
        let part = shadetree::io::read_exr(&dir.path().join(format!("f{frame:04}.exr"))).unwrap();
        let (_, values) = part
            .channels
            .into_iter()
            .find(|(name, _)| name.starts_with("depth"))
            .expect("a depth channel");
        values
    };
    let (d0, d5, d10) = (depth(0), depth(5), depth(10));
    // The ground fills most of the frame's geometry; the block covers a few of its pixels
    // in some frame. Every other ground pixel keeps its depth exactly.
    let ground = (0..d0.len()).filter(|&i| d0[i].is_finite()).count();
    let still = (0..d0.len())
        .filter(|&i| d0[i].is_finite() && d0[i] == d5[i] && d0[i] == d10[i])
        .count();
    assert!(ground > 100, "{ground} pixels of geometry");
    assert!(
        still * 10 >= ground * 8,
        "{still} of {ground} pixels kept their depth"
    );
    // And the block did move: its pixels differ.
    assert_ne!(d0, d10);
}

/// A boat on a travelling sea (`float_on`), posed as a render poses a frame: its height follows
/// the water under it exactly (well inside 1 % of its size), it tilts with the slope, a mast at
/// the same place rides with it rigidly, and a keyed drift floats from where its track puts it.
#[test]
fn a_floating_boat_rides_the_water_height_and_slope() {
    let (_d, r) = recipe(
        r#"
[[object]]
name = "sea"
shape = "water"
size = [8, 8]
resolution = 8
translate = [0, 0.5, 1]
waves = [{ amplitude = 0.1, wavelength = 3.0, direction = [1, 0.2], speed = 0.7 }]
speed = 0.5
amplitude = 0.5

[[object]]
name = "boat"
shape = "box"
size = [1.5, 0.3, 0.5]
translate = [0.4, 0.6, 1.5]
float_on = "sea"

[[object]]
name = "mast"
shape = "box"
size = [0.06, 1.5, 0.06]
translate = [0.4, 1.4, 1.5]
float_on = "sea"

[[animate]]
target = "object.boat.translate"
keys = [[0, [0.4, 0.6, 1.5]], [10, [1.4, 0.6, 1.5]]]
"#,
    );
    let (mesh, water) = &r.water[0];
    // The factors scale every wave: amplitude 0.1 * 0.5, speed 0.7 * 0.5.
    assert_eq!(water.waves[0].amplitude, 0.05);
    assert_eq!(water.waves[0].speed, 0.35);
    let node = |name: &str| r.scene.nodes.iter().position(|n| n.name == name).unwrap() as u32;
    let (boat, mast) = (node("boat"), node("mast"));
    let mut heights = Vec::new();
    for frame in [0.0f32, 3.0, 7.0, 10.0] {
        let t = frame / 24.0 * 10.0;
        let mut s = state_at(&r, frame);
        water.pose(*mesh, t, &mut s.edits);
        let trs = |n: u32| s.edits.trs.iter().find(|e| e.0 == n).unwrap().1;
        let (b, m) = (trs(boat), trs(mast));
        let (bp, mp) = (b.translation.unwrap(), m.translation.unwrap());
        // Where the track puts the boat in x this frame, in the water's object space.
        let x = 0.4 + frame / 10.0;
        let h = water.height(x, 0.5, t);
        let q = b.rotation.unwrap();
        // The surface point under the boat is the pivot: the boat's centre sits 0.1 above it
        // along the tilted up axis.
        let pivot = Vec3::new(x, 0.5 + h, 1.5);
        let want = pivot + q * Vec3::new(0.0, 0.1, 0.0);
        assert!((bp - want).length() < 1e-5, "{bp} vs {want}");
        assert!(
            (bp.y - 0.1 - (0.5 + h)).abs() < 0.01 * 1.5,
            "{} vs {}",
            bp.y,
            h
        );
        // Tilted by the slope: the boat's up is the water's normal there.
        let n = water.normal(x, 0.5, t);
        assert!((q * Vec3::Y - n).length() < 1e-5, "{} vs {n}", q * Vec3::Y);
        heights.push(bp.y);
        if frame == 0.0 {
            // The mast (same x, z at rest) rides rigidly with the boat: same rotation, and its
            // offset from the boat is the rest offset turned by it.
            assert!((m.rotation.unwrap() - q).length() < 1e-6);
            let off = mp - bp;
            assert!(
                (off - q * Vec3::new(0.0, 0.8, 0.0)).length() < 1e-5,
                "{off}"
            );
        }
    }
    assert!(heights.windows(2).any(|w| w[0] != w[1]), "{heights:?}");
}

#[test]
fn float_on_must_name_a_water_object() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "g.shade", GRAPH);
    let text =
        format!("{SCENE}\n[[object]]\nname = \"boat\"\nshape = \"box\"\nfloat_on = \"see\"\n");
    let p = write(dir.path(), "r.toml", &text);
    let e = Recipe::load(&p, &height_image)
        .err()
        .expect("an error")
        .to_string();
    assert!(
        e.contains("`float_on = \"see\"`") && e.contains("no `shape = \"water\"`"),
        "{e}"
    );
    let line = text.lines().position(|l| l.contains("float_on")).unwrap() + 1;
    assert!(e.contains(&format!("r.toml:{line}:")), "{e}");
}

/// The harbour example's boats ride its sea: over the 48 frames each boat's centre stays its
/// rest height above the water under it (along the tilted up axis), well within 1 % of the
/// boat's size (1.5), and the boats do move.
#[test]
fn the_harbour_boats_follow_the_water_height() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/harbour/harbour.toml");
    let r = Recipe::load(&path, &height_image).unwrap_or_else(|e| panic!("{e}"));
    let (mesh, water) = r.water.iter().find(|w| !w.1.floaters.is_empty()).unwrap();
    assert_eq!(water.floaters.len(), 6, "three boats and three masts");
    let fps = r.fps.unwrap();
    for f in water.floaters.iter().filter(|f| f.translation.y < 0.5) {
        let mut ys = Vec::new();
        for frame in 0..48 {
            let t = frame as f32 / fps;
            let mut s = state_at(&r, frame as f32);
            water.pose(*mesh, t, &mut s.edits);
            let e = s.edits.trs.iter().find(|e| e.0 == f.node).unwrap().1;
            let (p, q) = (e.translation.unwrap(), e.rotation.unwrap());
            // The water point under the boat's rest position, in world space.
            let local = water.placement.inverse().transform_point3(f.translation);
            let h = water.height(local.x, local.z, t);
            let surface = water
                .placement
                .transform_point3(Vec3::new(local.x, h, local.z));
            let rest = f.translation.y - water.placement.transform_point3(Vec3::ZERO).y;
            let want = surface + q * Vec3::new(0.0, rest, 0.0);
            assert!(
                (p - want).length() <= 0.01 * 1.5,
                "frame {frame}: {p} vs {want}"
            );
            ys.push(p.y);
        }
        let (lo, hi) = ys
            .iter()
            .fold((f32::MAX, f32::MIN), |a, &y| (a.0.min(y), a.1.max(y)));
        assert!(hi - lo > 1e-3, "a boat bobs: {lo}..{hi}");
    }
}
