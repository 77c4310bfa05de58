//! Every sample model loads into a sane frame; every invalid file fails cleanly.
//!
//! Decisions for `gltf-invalid/` (all are refused; none is merely unusual enough to accept):
//!
//! | file | result | why |
//! |---|---|---|
//! | `KHR_lights_punctual/light/spot_invalid_angles.gltf` | Err | inner cone >= outer: no meaningful spot |
//! | `KHR_lights_punctual/light/unknown_type.gltf` | Err | light type not directional/point/spot |
//! | `KHR_lights_punctual/node/unresolved_light_no_root_ext.gltf` | Err | node light without a light list (the crate would panic) |
//! | `accessor/invalid_sparse_count_and_stride.gltf` | Err | sparse count > count, bad stride |
//! | `accessor/unresolved_bufferviews.gltf` | Err | accessor references missing views |
//! | `buffer/invalid_uri_data.gltf` | Err | malformed data URI header (`;;base64`) |
//! | `buffer/not_found.gltf` | Err | buffer file missing (I/O error naming it) |
//! | `buffer/wrong_bytelength.glb` | Err | BIN chunk shorter than byteLength |
//! | `camera/infinite_znear.gltf` | Err | znear not finite |
//! | `camera/perspective_z.gltf` | Err | zfar <= znear |
//! | `glb/*.glb` (11 files) | Err | broken GLB container (length, chunks, version, magic, JSON) |
//! | `json/bom.gltf`, `json/empty_file.gltf`, `json/invalid_syntax.gltf` | Err | not JSON (a BOM is forbidden by glTF) |
//! | `mesh/morph_unequal_targets_count.gltf` | Err | primitives of one mesh disagree on targets |
//! | `mesh/morph_weights_wrong_count.gltf` | Err | weights count != target count |
//! | `mesh/primitive_no_position.gltf` | Err | a primitive without positions cannot render (validator: warning only) |
//! | `mesh/unresolved_indices.gltf`, `unresolved_material.gltf` | Err | dangling reference |
//! | `mesh/unresolved_positions.gltf` | Err | dangling POSITION (the crate would panic) |

use std::path::{Path, PathBuf};

use shadetree::scene::Scene;

fn assets() -> Option<PathBuf> {
    crate::support::skip::shared_assets()
}

fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .expect("asset folder readable")
        .map(|e| e.expect("dir entry").path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            walk(&p, out);
        } else if matches!(p.extension().and_then(|e| e.to_str()), Some("gltf" | "glb")) {
            out.push(p);
        }
    }
}

/// Files with hundreds of thousands of triangles: checked by `large_models_load` (debug builds
/// flatten them in well under a second each, but they dominate the walk).
const LARGE: &[&str] = &["MetalRoughSpheresNoTextures", "TransmissionTest"];

fn check_model(path: &Path) {
    let scene = Scene::load(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let frame = scene.frame(0.0);
    let n = frame.positions.len();
    for arr in [
        frame.normals.len(),
        frame.uv0.len(),
        frame.uv1.len(),
        frame.colors.len(),
    ] {
        assert_eq!(arr, n, "{}", path.display());
    }
    assert_eq!(frame.positions_object.len(), n);
    assert_eq!(frame.normals_object.len(), n);
    assert_eq!(frame.triangle_object.len(), frame.triangles.len());
    // ValidatorValid holds camera/light-only files without geometry.
    let geometry_free = path.components().any(|c| c.as_os_str() == "ValidatorValid");
    if !geometry_free {
        assert!(
            !frame.triangles.is_empty(),
            "{}: empty frame",
            path.display()
        );
    }
    assert!(
        frame.positions.iter().all(|p| p.is_finite()),
        "{}",
        path.display()
    );
    for nrm in &frame.normals {
        assert!(
            (nrm.length() - 1.0).abs() < 1e-4,
            "{}: normal {nrm}",
            path.display()
        );
    }
    for (t, &o) in frame.triangles.iter().zip(&frame.triangle_object) {
        assert!(t.iter().all(|&i| (i as usize) < n), "{}", path.display());
        assert!((o as usize) < frame.objects.len());
    }
}

#[test]
fn every_sample_model_loads_into_a_sane_frame() {
    let Some(a) = assets() else { return };
    let mut files = Vec::new();
    walk(&a.join("gltf"), &mut files);
    assert!(files.len() > 20);
    for f in files
        .iter()
        .filter(|f| !LARGE.iter().any(|l| f.to_string_lossy().contains(l)))
    {
        check_model(f);
    }
}

#[test]
fn large_models_load() {
    let Some(a) = assets() else { return };
    let mut files = Vec::new();
    walk(&a.join("gltf"), &mut files);
    let large: Vec<_> = files
        .iter()
        .filter(|f| LARGE.iter().any(|l| f.to_string_lossy().contains(l)))
        .collect();
    assert_eq!(large.len(), 2);
    for f in large {
        check_model(f);
    }
    let spheres = Scene::load(
        a.join("gltf/MetalRoughSpheresNoTextures/glTF-Binary/MetalRoughSpheresNoTextures.glb"),
    )
    .unwrap();
    let tris = spheres.frame(0.0).triangles.len();
    // SOURCES.md: 1,040,409 scene triangles (zero-area index triangles are dropped).
    assert!(tris > 1_000_000 && tris <= 1_040_409, "{tris}");
}

#[test]
fn every_invalid_file_is_refused_without_panicking() {
    let Some(a) = assets() else { return };
    let mut files = Vec::new();
    walk(&a.join("gltf-invalid"), &mut files);
    assert_eq!(files.len(), 31);
    for f in &files {
        match Scene::load(f) {
            Ok(_) => panic!("{} loaded but should be refused", f.display()),
            Err(e) => {
                let msg = e.to_string();
                let name = f.file_name().unwrap().to_string_lossy();
                assert!(msg.contains(&*name), "error does not name the file: {msg}");
                println!("{msg}");
            }
        }
    }
}
