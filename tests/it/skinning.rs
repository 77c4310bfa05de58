//! Skinned meshes: a hand-made two-bone glTF with positions worked out by hand, and the
//! shared rigged models (CesiumMan, RiggedFigure) moving between two times.

use crate::support::gltf_builder as builder;

use std::path::{Path, PathBuf};

use glam::Vec3;
use shadetree::scene::Scene;

use builder::Builder;

/// A strip of six vertices along +Y, in rows y = 0, 1, 2 (x = 0 and 1), skinned to a root
/// joint at the origin and a tip joint at (0, 1, 0). Rows: y = 0 all root; y = 1 half and half
/// (split over two JOINTS/WEIGHTS sets, 0.25 + 0.25, to test several sets and normalisation);
/// y = 2 all tip. The tip turns 90° about +Z from t = 0 (rest) to t = 1. The mesh node has a
/// translation (5, 0, 0) that skinning must ignore. With `morph`, one morph target (weight 1)
/// moves vertex 5 by (1, 0, 0) before skinning.
fn two_bone(dir: &Path, morph: bool) -> PathBuf {
    let mut b = Builder::default();
    let positions = [
        0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0, 0.0, 2.0, 0.0, 1.0, 2.0, 0.0,
    ];
    let pos = b.floats(&positions, "VEC3");
    let normals = b.floats(&[1.0, 0.0, 0.0].repeat(6), "VEC3");
    let indices = b.u16s(&[0, 1, 3, 0, 3, 2, 2, 3, 5, 2, 5, 4], "SCALAR");
    let joints0 = b.u16s(
        &[
            0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0,
        ],
        "VEC4",
    );
    let weights0 = b.floats(
        &[
            1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.25, 0.0, 0.0, 0.0, 0.25, 0.0, 0.0, 0.0, 1.0,
            0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0,
        ],
        "VEC4",
    );
    let joints1 = b.u16s(
        &[
            0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
        ],
        "VEC4",
    );
    let weights1 = b.floats(
        &[
            0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.25, 0.0, 0.0, 0.0, 0.25, 0.0, 0.0, 0.0, 0.0,
            0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
        ],
        "VEC4",
    );
    let mut delta = [0.0f32; 18];
    delta[15] = 1.0;
    let target = b.floats(&delta, "VEC3");
    // Inverse bind matrices (column-major): root identity, tip translate(0, -1, 0).
    let mut ibm = Vec::new();
    ibm.extend_from_slice(&[
        1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
    ]);
    ibm.extend_from_slice(&[
        1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, -1.0, 0.0, 1.0,
    ]);
    let ibm = b.floats(&ibm, "MAT4");
    let times = b.floats(&[0.0, 1.0], "SCALAR");
    let h = std::f32::consts::FRAC_1_SQRT_2;
    let rotations = b.floats(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, h, h], "VEC4");
    let targets = if morph {
        format!(r#","targets":[{{"POSITION":{target}}}]"#)
    } else {
        String::new()
    };
    let weights = if morph { r#","weights":[1.0]"# } else { "" };
    let body = format!(
        r#""scene":0,"scenes":[{{"nodes":[0,1]}}],
        "nodes":[
            {{"name":"body","mesh":0,"skin":0,"translation":[5,0,0]}},
            {{"name":"root","children":[2]}},
            {{"name":"tip","translation":[0,1,0]}}],
        "skins":[{{"joints":[1,2],"inverseBindMatrices":{ibm}}}],
        "meshes":[{{"primitives":[{{"attributes":{{"POSITION":{pos},"NORMAL":{normals},
            "JOINTS_0":{joints0},"WEIGHTS_0":{weights0},"JOINTS_1":{joints1},"WEIGHTS_1":{weights1}}},
            "indices":{indices}{targets}}}]{weights}}}],
        "animations":[{{"channels":[{{"sampler":0,"target":{{"node":2,"path":"rotation"}}}}],
            "samplers":[{{"input":{times},"output":{rotations},"interpolation":"LINEAR"}}]}}]"#
    );
    b.write(dir, if morph { "morph_bone" } else { "two_bone" }, &body)
}

fn close(actual: &[Vec3], expected: &[[f32; 3]]) {
    assert_eq!(actual.len(), expected.len());
    for (a, e) in actual.iter().zip(expected) {
        assert!(
            (*a - Vec3::from_array(*e)).length() < 1e-5,
            "{actual:?} != {expected:?}"
        );
    }
}

const REST: [[f32; 3]; 6] = [
    [0.0, 0.0, 0.0],
    [1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
    [1.0, 1.0, 0.0],
    [0.0, 2.0, 0.0],
    [1.0, 2.0, 0.0],
];

#[test]
fn bind_pose_equals_the_unskinned_mesh() {
    let dir = tempfile::tempdir().unwrap();
    let scene = Scene::load(two_bone(dir.path(), false)).unwrap();
    assert!(
        !scene.warnings.iter().any(|w| w.contains("skin")),
        "{:?}",
        scene.warnings
    );
    // At t = 0 the joints are at rest: every joint matrix is the identity, and the node's own
    // translation (5, 0, 0) is ignored as glTF requires for skinned meshes.
    let frame = scene.frame(0.0);
    close(&frame.positions, &REST);
    close(&frame.normals, &[[1.0, 0.0, 0.0]; 6]);
}

#[test]
fn two_bones_place_vertices_where_the_hand_computation_says() {
    // Tip joint matrix at t = 1: T(0,1,0) Rz(90°) T(0,-1,0). Row y = 2 (tip only):
    // (0,2,0) -> (0,1,0) -> (-1,0,0) -> (-1,1,0); (1,2,0) -> (1,1,0) -> (-1,1,0) -> (-1,2,0).
    // Row y = 1 (half root, half tip): (0,1,0) -> tip (0,1,0), average (0,1,0);
    // (1,1,0) -> tip (1,0,0) -> (0,1,0) -> (0,2,0), average with (1,1,0) = (0.5,1.5,0).
    let dir = tempfile::tempdir().unwrap();
    let scene = Scene::load(two_bone(dir.path(), false)).unwrap();
    let frame = scene.frame(1.0);
    close(
        &frame.positions,
        &[
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.5, 1.5, 0.0],
            [-1.0, 1.0, 0.0],
            [-1.0, 2.0, 0.0],
        ],
    );
    // Normals (1,0,0): root rows keep them, tip rows turn 90° to (0,1,0); the half-and-half
    // matrix 0.5 (I + Rz90) is a rotation by 45° scaled by 0.7071, so its inverse transpose
    // turns the normal by 45°.
    let h = std::f32::consts::FRAC_1_SQRT_2;
    close(
        &frame.normals,
        &[
            [1.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [h, h, 0.0],
            [h, h, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
        ],
    );
    // Halfway (t = 0.5) the tip is at 45°: (1,2,0) -> (1,1,0) rotated 45° -> (0, 1.4142, 0)
    // -> (0, 2.4142, 0).
    let half = scene.frame(0.5);
    close(
        &half.positions[5..],
        &[[0.0, 1.0 + std::f32::consts::SQRT_2, 0.0]],
    );
}

#[test]
fn morph_targets_apply_before_skinning() {
    // Vertex 5 morphs to (2,2,0) first, then the tip matrix takes it to (1,1,0) -> (-1,1,0)
    // -> (-1,3,0). (Skinning first would give (-1,2,0) + (1,0,0) = (0,2,0).)
    let dir = tempfile::tempdir().unwrap();
    let scene = Scene::load(two_bone(dir.path(), true)).unwrap();
    close(&scene.frame(1.0).positions[5..], &[[-1.0, 3.0, 0.0]]);
    // At rest the morphed mesh is unskinned: (2, 2, 0).
    close(&scene.frame(0.0).positions[5..], &[[2.0, 2.0, 0.0]]);
}

#[test]
fn a_skeleton_outside_the_scene_is_placed_through_its_own_parents() {
    // The same file with only the body in the scene: the joints are placed from their own
    // hierarchy (root at the origin, tip at (0, 1, 0)), so the pose is the same as before.
    let dir = tempfile::tempdir().unwrap();
    let path = two_bone(dir.path(), false);
    let text = std::fs::read_to_string(&path).unwrap();
    let text = text.replace(r#""nodes":[0,1]}]"#, r#""nodes":[0]}]"#);
    assert!(text.contains(r#""nodes":[0]}]"#));
    std::fs::write(&path, text).unwrap();
    let scene = Scene::load(&path).unwrap();
    close(&scene.frame(0.0).positions, &REST);
    close(
        &scene.frame(1.0).positions[4..],
        &[[-1.0, 1.0, 0.0], [-1.0, 2.0, 0.0]],
    );
}

#[test]
fn a_joint_scaled_to_zero_collapses_only_its_own_vertices() {
    // The root joint scaled to 0 (and the tip made a root of its own, so it keeps its size):
    // at t = 1 the root-only row collapses to the origin, the half-and-half row is half the
    // tip's placement, (0,1,0) -> (0,0.5,0) and (1,1,0) -> (0,1,0), and the tip row is placed
    // as before. The primitive keeps all its triangles.
    let dir = tempfile::tempdir().unwrap();
    let path = two_bone(dir.path(), false);
    let text = std::fs::read_to_string(&path).unwrap();
    let text = text
        .replace(r#""nodes":[0,1]}]"#, r#""nodes":[0,1,2]}]"#)
        .replace(
            r#"{"name":"root","children":[2]}"#,
            r#"{"name":"root","scale":[0,0,0]}"#,
        );
    assert!(text.contains(r#""scale":[0,0,0]"#) && text.contains(r#""nodes":[0,1,2]}]"#));
    std::fs::write(&path, text).unwrap();
    let frame = Scene::load(&path).unwrap().frame(1.0);
    assert_eq!(frame.triangles.len(), 4);
    close(
        &frame.positions,
        &[
            [0.0, 0.0, 0.0],
            [0.0, 0.0, 0.0],
            [0.0, 0.5, 0.0],
            [0.0, 1.0, 0.0],
            [-1.0, 1.0, 0.0],
            [-1.0, 2.0, 0.0],
        ],
    );
}

#[test]
fn a_joint_index_beyond_the_skin_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let path = two_bone(dir.path(), false);
    let text = std::fs::read_to_string(&path).unwrap();
    std::fs::write(&path, text.replace(r#""joints":[1,2]"#, r#""joints":[1]"#)).unwrap();
    let e = Scene::load(&path).unwrap_err().to_string();
    assert!(
        e.contains("uses joint 1 but skin") && e.contains("has 1 joints"),
        "{e}"
    );
}

fn assets() -> Option<PathBuf> {
    crate::support::skip::shared_asset("gltf")
}

fn model(name: &str) -> Option<PathBuf> {
    let dir = assets()?.join(name).join("glTF-Binary");
    let p = dir.join(format!("{name}.glb"));
    if p.is_file() {
        Some(p)
    } else {
        let p = assets()?
            .join(name)
            .join("glTF")
            .join(format!("{name}.gltf"));
        Some(p)
    }
}

/// Renders `model` at two times with the default graph and camera (as `shadetree render
/// CesiumMan.glb --time 0` and `--time 0.6`, which wrote identical bytes before skins), and checks
/// that the pictures differ, and only where the body is (a pixel covered in either frame).
fn frames_differ_on_the_body(name: &str) {
    let Some(path) = model(name) else { return };
    let dir = tempfile::tempdir().unwrap();
    let render = |t: &str| -> image::RgbaImage {
        let out = dir.path().join(format!("{name}-{t}.png"));
        let status = std::process::Command::new(env!("CARGO_BIN_EXE_shadetree"))
            .args(["render"])
            .arg(&path)
            .args([
                "--width", "64", "--height", "64", "--spp", "1", "--quiet", "--time", t,
            ])
            .arg("-o")
            .arg(&out)
            .status()
            .unwrap();
        assert!(status.success(), "{name} at {t}");
        image::open(&out).unwrap().to_rgba8()
    };
    let (a, b) = (render("0"), render("0.6"));
    let mut differ = 0;
    for (pa, pb) in a.pixels().zip(b.pixels()) {
        if pa != pb {
            differ += 1;
            assert!(pa[3] > 0 || pb[3] > 0, "{name}: a background pixel changed");
        }
    }
    assert!(
        differ > 20,
        "{name}: only {differ} pixels differ between t = 0 and t = 0.6"
    );
}

#[test]
fn cesium_man_moves_between_two_times() {
    frames_differ_on_the_body("CesiumMan");
}

#[test]
fn rigged_figure_moves_between_two_times() {
    frames_differ_on_the_body("RiggedFigure");
}

#[test]
fn rigged_models_deform_in_the_frame() {
    for name in ["CesiumMan", "RiggedFigure"] {
        let Some(path) = model(name) else { return };
        let scene = Scene::load(&path).unwrap();
        assert!(!scene.skins.is_empty(), "{name} has a skin");
        assert!(
            !scene.warnings.iter().any(|w| w.contains("skin")),
            "{name}: {:?}",
            scene.warnings
        );
        let (a, b) = (scene.frame(0.0), scene.frame(0.6));
        let moved = a
            .positions
            .iter()
            .zip(&b.positions)
            .filter(|(p, q)| (**p - **q).length() > 1e-4)
            .count();
        assert!(
            moved > a.positions.len() / 10,
            "{name}: {moved} vertices moved"
        );
    }
}
