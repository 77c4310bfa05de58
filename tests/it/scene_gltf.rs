//! glTF import behaviour: animation, winding, primitive modes, sparse data, UVs, cameras, lights.

use std::path::{Path, PathBuf};

use glam::{Mat4, Vec2, Vec3};
use shadetree::scene::{CameraSelect, LightKind, LightShape, Projection, Scene, SceneError};

fn assets() -> Option<PathBuf> {
    crate::support::skip::shared_asset("gltf")
}

fn close(a: Vec3, b: Vec3) -> bool {
    (a - b).length() < 1e-5
}

/// Writes a one-triangle glTF with positions, TEXCOORD_0 and optional NORMAL into `dir`;
/// `node` is the JSON of node 0 (must reference mesh 0), `extra` goes into the root object.
fn triangle_file(
    dir: &Path,
    positions: [[f32; 3]; 3],
    normals: Option<[[f32; 3]; 3]>,
    indices: [u16; 3],
    node: &str,
    extra: &str,
) -> PathBuf {
    let mut bin = Vec::new();
    for p in positions.iter().flatten() {
        bin.extend_from_slice(&p.to_le_bytes());
    }
    for uv in [[0.25f32, 0.25], [1.0, 0.0], [0.0, 1.0]].iter().flatten() {
        bin.extend_from_slice(&uv.to_le_bytes());
    }
    for n in normals.iter().flatten().flatten() {
        bin.extend_from_slice(&n.to_le_bytes());
    }
    let normal_off = bin.len() - if normals.is_some() { 36 } else { 0 };
    for i in indices {
        bin.extend_from_slice(&i.to_le_bytes());
    }
    bin.extend_from_slice(&[0, 0]);
    std::fs::write(dir.join("tri.bin"), &bin).unwrap();
    let (nattr, naccessor, nview) = if normals.is_some() {
        (
            r#","NORMAL":3"#,
            r#",{"bufferView":3,"componentType":5126,"count":3,"type":"VEC3"}"#.to_string(),
            format!(r#",{{"buffer":0,"byteOffset":{normal_off},"byteLength":36}}"#),
        )
    } else {
        ("", String::new(), String::new())
    };
    let index_off = normal_off + if normals.is_some() { 36 } else { 0 };
    let json = format!(
        r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0]}}],"nodes":[{node}],
        "meshes":[{{"primitives":[{{"attributes":{{"POSITION":0,"TEXCOORD_0":1{nattr}}},"indices":2}}]}}],
        "buffers":[{{"uri":"tri.bin","byteLength":{len}}}],
        "bufferViews":[{{"buffer":0,"byteOffset":0,"byteLength":36}},{{"buffer":0,"byteOffset":36,"byteLength":24}},
          {{"buffer":0,"byteOffset":{index_off},"byteLength":6}}{nview}],
        "accessors":[{{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[-9,-9,-9],"max":[9,9,9]}},
          {{"bufferView":1,"componentType":5126,"count":3,"type":"VEC2"}},
          {{"bufferView":2,"componentType":5123,"count":3,"type":"SCALAR"}}{naccessor}]{extra}}}"#,
        len = bin.len()
    );
    let path = dir.join("tri.gltf");
    std::fs::write(&path, json).unwrap();
    path
}

const TRI: [[f32; 3]; 3] = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];

#[test]
fn gltf_v_is_flipped_to_a_bottom_left_origin() {
    let dir = tempfile::tempdir().unwrap();
    let scene = Scene::load(triangle_file(
        dir.path(),
        TRI,
        None,
        [0, 1, 2],
        r#"{"mesh":0}"#,
        "",
    ))
    .unwrap();
    let f = scene.frame(0.0);
    assert_eq!(f.uv0[0], Vec2::new(0.25, 0.75));
    assert_eq!(f.uv0[1], Vec2::new(1.0, 1.0));
    assert_eq!(f.uv0[2], Vec2::new(0.0, 0.0));
    // Generated smooth normal of a CCW triangle in the XY plane is +Z.
    assert!(f.normals.iter().all(|&n| close(n, Vec3::Z)));
    // uv1 and colours are filled in.
    assert_eq!(f.uv1, vec![Vec2::ZERO; 3]);
    assert!(f.colors.iter().all(|c| *c == glam::Vec4::ONE));
}

#[test]
fn mirrored_node_keeps_geometric_and_shading_normals_outward() {
    let dir = tempfile::tempdir().unwrap();
    let normals = Some([[0.0, 0.0, 1.0]; 3]);
    let path = triangle_file(
        dir.path(),
        TRI,
        normals,
        [0, 1, 2],
        r#"{"mesh":0,"scale":[-1,1,1]}"#,
        "",
    );
    let f = Scene::load(path).unwrap().frame(0.0);
    let [a, b, c] = f.triangles[0].map(|i| f.positions[i as usize]);
    let geometric = (b - a).cross(c - a).normalize();
    // Mirroring in X keeps a +Z facing triangle facing +Z.
    assert!(close(geometric, Vec3::Z), "{geometric}");
    assert!(f.normals.iter().all(|&n| close(n, Vec3::Z)));
    assert_eq!(f.positions[1], Vec3::new(-1.0, 0.0, 0.0));
    // Object-space data stays untouched.
    assert_eq!(f.positions_object[1], Vec3::X);
}

#[test]
fn bad_files_give_one_error_naming_the_problem() {
    let dir = tempfile::tempdir().unwrap();
    let p = triangle_file(dir.path(), TRI, None, [0, 1, 7], r#"{"mesh":0}"#, "");
    let e = Scene::load(&p).unwrap_err();
    assert!(matches!(e, SceneError::Invalid { .. }), "{e}");
    assert!(
        e.to_string().contains("vertex index 7 is out of range"),
        "{e}"
    );
    assert!(e.to_string().contains("tri.gltf"), "{e}");

    let nan = [[f32::NAN, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
    let e = Scene::load(triangle_file(
        dir.path(),
        nan,
        None,
        [0, 1, 2],
        r#"{"mesh":0}"#,
        "",
    ))
    .unwrap_err();
    assert!(e.to_string().contains("position 0 is not finite"), "{e}");

    let req = r#","extensionsUsed":["KHR_draco_mesh_compression"],"extensionsRequired":["KHR_draco_mesh_compression"]"#;
    let e = Scene::load(triangle_file(
        dir.path(),
        TRI,
        None,
        [0, 1, 2],
        r#"{"mesh":0}"#,
        req,
    ))
    .unwrap_err();
    match e {
        SceneError::UnsupportedExtension { extension, .. } => {
            assert_eq!(extension, "KHR_draco_mesh_compression")
        }
        other => panic!("{other}"),
    }

    let used = r#","extensionsUsed":["KHR_materials_sheen"]"#;
    let s = Scene::load(triangle_file(
        dir.path(),
        TRI,
        None,
        [0, 1, 2],
        r#"{"mesh":0}"#,
        used,
    ))
    .unwrap();
    assert!(
        s.warnings.iter().any(|w| w.contains("KHR_materials_sheen")),
        "{:?}",
        s.warnings
    );

    let e = Scene::load(dir.path().join("missing.gltf")).unwrap_err();
    assert!(matches!(e, SceneError::Io { .. }) && e.to_string().contains("missing.gltf"));
}

#[test]
fn zero_length_normals_are_repaired_with_a_warning() {
    let dir = tempfile::tempdir().unwrap();
    let normals = Some([[0.0, 0.0, 1.0], [0.0, 0.0, 0.0], [0.0, 0.0, 2.0]]);
    let s = Scene::load(triangle_file(
        dir.path(),
        TRI,
        normals,
        [0, 1, 2],
        r#"{"mesh":0}"#,
        "",
    ))
    .unwrap();
    assert!(
        s.warnings.iter().any(|w| w.contains("1 zero-length")),
        "{:?}",
        s.warnings
    );
    let f = s.frame(0.0);
    assert!(f.normals.iter().all(|&n| close(n, Vec3::Z)));
}

fn positions_differ(scene: &Scene, t0: f32, t1: f32) -> bool {
    let (a, b) = (scene.frame(t0), scene.frame(t1));
    assert_eq!(a.positions.len(), b.positions.len());
    a.positions
        .iter()
        .zip(&b.positions)
        .any(|(p, q)| (*p - *q).length() > 1e-3)
}

#[test]
fn animations_move_geometry() {
    let Some(a) = assets() else { return };
    for (file, t1) in [
        ("AnimatedMorphCube/glTF-Binary/AnimatedMorphCube.glb", 1.0),
        ("AnimatedMorphCube/glTF/AnimatedMorphCube.gltf", 1.0),
        ("BoxAnimated/glTF-Binary/BoxAnimated.glb", 1.5),
        ("AnimatedTriangle/glTF/AnimatedTriangle.gltf", 0.5),
        ("SimpleMorph/glTF/SimpleMorph.gltf", 1.5),
    ] {
        let s = Scene::load(a.join(file)).unwrap();
        assert!(s.duration() > 0.0, "{file}");
        assert!(positions_differ(&s, 0.0, t1), "{file} does not move");
    }
    // AnimatedTriangle rotates about Z: a quarter turn at t = 0.25 (keys every 0.25 s).
    let s = Scene::load(a.join("AnimatedTriangle/glTF/AnimatedTriangle.gltf")).unwrap();
    let (f0, f1) = (s.frame(0.0), s.frame(0.25));
    let expect =
        Mat4::from_rotation_z(std::f32::consts::FRAC_PI_2).transform_point3(f0.positions[1]);
    assert!(
        (f1.positions[1] - expect).length() < 1e-4,
        "{} vs {expect}",
        f1.positions[1]
    );
}

#[test]
fn strips_and_fans_become_triangles_and_lines_are_skipped() {
    let Some(a) = assets() else { return };
    let s = Scene::load(a.join("MeshPrimitiveModes/glTF/MeshPrimitiveModes.gltf")).unwrap();
    let f = s.frame(0.0);
    // 18 TRIANGLES indices -> 6, a strip of 6 -> 4, a fan of 8 -> 6 (SOURCES.md: 16).
    assert_eq!(f.triangles.len(), 16);
    let skipped = s
        .warnings
        .iter()
        .filter(|w| w.contains("primitive skipped"))
        .count();
    assert_eq!(skipped, 4, "{:?}", s.warnings);
    // Every converted triangle faces the viewer (+Z): the strip's alternate triangles were
    // re-wound.
    for t in &f.triangles {
        let [a, b, c] = t.map(|i| f.positions[i as usize]);
        assert!((b - a).cross(c - a).z > 0.0, "{t:?}");
    }
}

#[test]
fn sparse_accessor_values_replace_base_values() {
    let Some(a) = assets() else { return };
    for file in [
        "SimpleSparseAccessor/glTF/SimpleSparseAccessor.gltf",
        "SimpleSparseAccessor/glTF-Embedded/SimpleSparseAccessor.gltf",
    ] {
        let s = Scene::load(a.join(file)).unwrap();
        let p = &s.meshes[0].primitives[0].positions;
        assert_eq!(p.len(), 14);
        assert_eq!(p[7], Vec3::new(0.0, 1.0, 0.0));
        assert_eq!(p[8], Vec3::new(1.0, 2.0, 0.0));
        assert_eq!(p[9], Vec3::new(2.0, 1.0, 0.0));
        assert_eq!(p[10], Vec3::new(3.0, 3.0, 0.0));
        assert_eq!(p[12], Vec3::new(5.0, 4.0, 0.0));
        assert_eq!(p[13], Vec3::new(6.0, 1.0, 0.0));
    }
}

#[test]
fn cameras_are_read_and_selectable() {
    let Some(a) = assets() else { return };
    let s = Scene::load(a.join("Cameras/glTF/Cameras.gltf")).unwrap();
    let f = s.frame(0.0);
    assert_eq!(f.cameras.len(), 2);
    assert_eq!(
        f.cameras[0].projection,
        Projection::Perspective {
            yfov: 0.7,
            aspect: Some(1.0),
            znear: 0.01,
            zfar: Some(100.0)
        }
    );
    assert_eq!(
        f.cameras[1].projection,
        Projection::Orthographic {
            xmag: 1.0,
            ymag: 1.0,
            znear: 0.01,
            zfar: 100.0
        }
    );
    assert!(close(f.cameras[0].position(), Vec3::new(0.5, 0.5, 3.0)));
    assert!(close(f.cameras[0].forward(), Vec3::NEG_Z));
    assert_eq!(
        f.camera(&CameraSelect::Default, 1.0).unwrap().name,
        "camera_0"
    );
    assert_eq!(
        f.camera(&CameraSelect::Index(1), 1.0).unwrap().name,
        "camera_1"
    );
    assert_eq!(
        f.camera(&CameraSelect::Name("camera_1".into()), 1.0)
            .unwrap(),
        f.cameras[1]
    );
    let e = f
        .camera(&CameraSelect::Name("hero".into()), 1.0)
        .unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("'hero'") && msg.contains("camera_0") && msg.contains("camera_1"),
        "{msg}"
    );
}

#[test]
fn punctual_lights_are_read_with_kinds_and_values() {
    let Some(a) = assets() else { return };
    let s = Scene::load(a.join("LightsPunctualLamp/glTF/LightsPunctualLamp.gltf")).unwrap();
    let f = s.frame(0.0);
    assert_eq!(f.lights.len(), 5);
    let l = &f.lights[0];
    assert_eq!(l.name, "Point");
    assert_eq!(l.intensity, 15.0);
    assert!(close(l.color, Vec3::new(1.0, 0.631_875, 0.239_1)));
    match l.kind {
        LightKind::Point { pos } => assert!(close(
            pos,
            Vec3::new(0.046_223_554, 0.907_797_3, 0.006_696_629)
        )),
        other => panic!("{other:?}"),
    }
    assert!(f
        .lights
        .iter()
        .all(|l| matches!(l.kind, LightKind::Point { .. })));
    // Default colour is white.
    assert_eq!(f.lights[1].color, Vec3::ONE);

    let spot = Scene::load(a.join("ValidatorValid/KHR_lights_punctual_light_valid.gltf")).unwrap();
    assert_eq!(
        spot.lights[0].shape,
        LightShape::Spot {
            inner: 0.2,
            outer: 1.0
        }
    );
    assert_eq!(spot.lights[0].range, Some(10.0));
    assert_eq!(spot.lights[0].intensity, 2.45);
    let dir = Scene::load(a.join("ValidatorValid/KHR_lights_punctual_directional_with_range.gltf"))
        .unwrap();
    assert_eq!(dir.lights[0].shape, LightShape::Directional);
    assert_eq!(dir.lights[0].range, None);
}

#[test]
fn materials_carry_textures_wraps_and_unlit() {
    let Some(a) = assets() else { return };
    let s = Scene::load(a.join("BoxTextured/glTF/BoxTextured.gltf")).unwrap();
    let t = s.materials[0].base_color_texture.as_ref().unwrap();
    assert_eq!(
        t.image,
        shadetree::scene::ImageSource::File(a.join("BoxTextured/glTF/CesiumLogoFlat.png"))
    );
    let glb = Scene::load(a.join("BoxTextured/glTF-Binary/BoxTextured.glb")).unwrap();
    match &glb.materials[0].base_color_texture.as_ref().unwrap().image {
        shadetree::scene::ImageSource::Embedded { bytes, .. } => {
            assert!(bytes.starts_with(b"\x89PNG"))
        }
        other => panic!("{other:?}"),
    }
    let unlit = Scene::load(a.join("UnlitTest/glTF-Binary/UnlitTest.glb")).unwrap();
    assert!(unlit.materials.iter().all(|m| m.unlit));
}
