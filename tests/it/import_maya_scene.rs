//! `shadetree import maya --scene`: a Maya ASCII scene's meshes, camera and lights as a
//! recipe beside its shaders, through the real binary: creation nodes as recipe shapes at
//! their transforms, a mesh's own vertices and faces as `scene.obj` in world space, the
//! camera and a light placed as Maya places them, the recipe rendering; mesh data whose counts
//! do not add up refused at its line with nothing written; appleseed-maya's `batch_render.ma`.

use std::path::Path;
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_shadetree");
const HEAD: &str = "//Maya ASCII 2024 scene\nrequires maya \"2024\";\n";

/// A red lambert on a cube of width 2 moved up 1 and turned 90 degrees about Y, a triangle
/// of mesh data under a transform moved +3 in X, a camera at z = 10 looking down -Z with a
/// 50 mm lens, and a sun pointing down and away from it.
const SCENE: &str = r#"createNode transform -n "box";
	setAttr ".t" -type "double3" 0 1 0 ;
	setAttr ".r" -type "double3" 0 90 0 ;
createNode mesh -n "boxShape" -p "box";
createNode transform -n "tri";
	setAttr ".t" -type "double3" 3 0 0 ;
createNode mesh -n "triShape" -p "tri";
	setAttr -s 3 ".vt[0:2]"  0 0 0 1 0 0 0 1 0;
	setAttr -s 3 ".ed[0:2]"  0 1 1 1 2 1 2 0 1;
	setAttr -s 1 -ch 3 ".fc[0]" -type "polyFaces"
		f 3 0 1 2 ;
createNode transform -n "shot";
	setAttr ".t" -type "double3" 0 0 10 ;
createNode camera -n "shotShape" -p "shot";
	setAttr ".fl" 50;
	setAttr ".coi" 10;
createNode transform -n "sun";
	setAttr ".r" -type "double3" -45 0 0 ;
createNode directionalLight -n "sunShape" -p "sun";
	setAttr ".in" 2;
createNode polyCube -n "polyCube1";
	setAttr ".w" 2;
createNode lambert -n "red";
	setAttr ".c" -type "float3" 1 0 0 ;
createNode shadingEngine -n "redSG";
connectAttr "polyCube1.out" "boxShape.i";
connectAttr "red.oc" "redSG.ss";
connectAttr "boxShape.iog" "redSG.dsm" -na;
"#;

fn run(dir: &Path, args: &[&str]) -> Output {
    Command::new(BIN)
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn folder(body: &str) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("scene.ma"), format!("{HEAD}{body}")).unwrap();
    dir
}

#[test]
fn meshes_camera_and_light_become_a_recipe_beside_the_shaders_that_renders() {
    let dir = folder(SCENE);
    let d = dir.path();
    let o = run(d, &["import", "maya", "scene.ma", "--scene", "-o", "out/"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let recipe = std::fs::read_to_string(d.join("out/scene.toml")).unwrap();
    for want in [
        "gltf = \"scene.obj\"\n",
        // 50 mm behind the 0.945 inch aperture: 2 atan(12.0015 / 50) = 26.99 degrees.
        "[camera]  # \"shot\"\nposition = [0, 0, 10]\nlook_at = [0, 0, 0]\nup = [0, 1, 0]\nfov = 26.9947\n",
        "[[object]]\nname = \"box\"\nshape = \"box\"\nsize = [2, 1, 1]\ntranslate = [0, 1, 0]\nrotate = [0, 90, 0]\nscale = [1, 1, 1]\n",
        "[[shading.assign]]\nobject = \"box\"\ngraph = \"red.shade\"\n",
        "[[light]]\nname = \"sun\"\ntype = \"directional\"\ncolor = [1, 1, 1]\nintensity = 2\ndirection = [0, -0.7071, -0.7071]\n",
    ] {
        assert!(recipe.contains(want), "`{want}` missing from\n{recipe}");
    }
    let obj = std::fs::read_to_string(d.join("out/scene.obj")).unwrap();
    assert_eq!(obj, "o tri\nv 3 0 0\nv 4 0 0\nv 3 1 0\nf 1 2 3\n");
    assert!(d.join("out/red.shade").is_file());
    let o = run(
        d,
        &[
            "render",
            "out/scene.toml",
            "-o",
            "out.png",
            "--width",
            "64",
            "--height",
            "48",
            "--spp",
            "1",
            "--quiet",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    // The red cube, its front face lit by the sun, above the middle of the frame: its centre
    // (0, 1, 1) is 1 / (9 tan 13.5 degrees) = 0.46 of the half height up, row 13.
    let img = image::open(d.join("out.png")).unwrap().to_rgb8();
    let [r, g, b] = img.get_pixel(32, 13).0;
    assert!(r > 60 && g < 20 && b < 20, "{:?}", [r, g, b]);
}

#[test]
fn mesh_counts_that_do_not_add_up_are_errors_at_their_line_and_nothing_is_written() {
    let cases = [
        (
            "createNode mesh -n \"m\";\n\tsetAttr -s 3 \".vt[0:2]\"  0 0 0 1 0 0 0 1;\n\tsetAttr \".fc[0]\" -type \"polyFaces\" f 3 0 1 2 ;\n",
            "scene.ma:4:",
            "8 values for the 3 vertices of `.vt[0:2]`, which take 3 numbers each",
        ),
        (
            "createNode mesh -n \"m\";\n\tsetAttr -s 3 \".vt[0:2]\"  0 0 0 1 0 0 0 1 0;\n\tsetAttr -s 3 \".ed[0:2]\"  0 1 1 1 2 1 2 0 1;\n\tsetAttr \".fc[0]\" -type \"polyFaces\" f 3 0 1 7 ;\n",
            "scene.ma:6:",
            "`polyFaces`: edge 7 is out of range (the mesh has 3 edges)",
        ),
        (
            "createNode mesh -n \"m\";\n\tsetAttr -s 2 \".vt[0:1]\"  0 0 0 1 0 0;\n\tsetAttr -s 2 \".ed[0:1]\"  0 1 1 1 5 1;\n\tsetAttr \".fc[0]\" -type \"polyFaces\" f 3 0 1 0 ;\n",
            "scene.ma:5:",
            "an edge joins vertices 1 and 5, but the mesh has 2 vertices",
        ),
        (
            "createNode mesh -n \"m\";\n\tsetAttr -s 3 \".vt[0:2]\"  0 0 0 1 0 0 0 1 0;\n\tsetAttr -s 3 \".ed[0:2]\"  0 1 1 1 2 1 2 0 1;\n\tsetAttr -s 2 \".fc[0:1]\" -type \"polyFaces\" f 3 0 1 2 ;\n",
            "scene.ma:6:",
            "`.fc[0:1]` declares 2 faces and holds 1",
        ),
    ];
    for (body, at, want) in cases {
        let dir = folder(body);
        let o = run(
            dir.path(),
            &["import", "maya", "scene.ma", "--scene", "-o", "out/"],
        );
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{err}");
        assert!(
            err.contains(want) && err.contains(at),
            "want {at} {want} in\n{err}"
        );
        assert!(!dir.path().join("out/scene.toml").exists());
    }
}

#[test]
fn scene_needs_a_folder_to_write_into() {
    let dir = folder(SCENE);
    let o = run(
        dir.path(),
        &["import", "maya", "scene.ma", "--scene", "-o", "one.shade"],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("--scene writes a folder"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn appleseed_batch_render_stages_its_room_sphere_and_area_light() {
    let Some(ma) =
        crate::support::skip::shared_asset("maya/appleseedhq__appleseed-maya/batch_render.ma")
    else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::copy(&ma, d.join("batch_render.ma")).unwrap();
    let o = run(
        d,
        &["import", "maya", "batch_render.ma", "--scene", "-o", "out/"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    // The torus has no recipe shape: a warning at its creation node.
    assert!(
        stderr(&o)
            .contains("`polyTorus1` (polyTorus) is not converted; mesh `pTorusShape1` is left out"),
        "{}",
        stderr(&o)
    );
    let recipe = std::fs::read_to_string(d.join("out/scene.toml")).unwrap();
    for want in [
        "[[object]]\nname = \"pSphere1\"\nshape = \"sphere\"\nradius = 2\ntranslate = [-4.3891, 2, -2]\n",
        "[[shading.assign]]\nobject = \"pPlane1\"\ngraph = \"lambert2.shade\"\n",
        "[[light]]\nname = \"areaLight1\"\ntype = \"rect\"\ncolor = [1, 1, 1]\nintensity = 41\nposition = [0, 19, 0]\ndirection = [0, -1, 0]\nsize = [3, 3]\n",
    ] {
        assert!(recipe.contains(want), "`{want}` missing from\n{recipe}");
    }
    let obj = std::fs::read_to_string(d.join("out/scene.obj")).unwrap();
    let groups: Vec<&str> = obj.lines().filter(|l| l.starts_with("o ")).collect();
    assert_eq!(groups, ["o pCube1", "o pPlane1"]);
    let o = run(
        d,
        &[
            "render",
            "out/scene.toml",
            "-o",
            "out.png",
            "--width",
            "80",
            "--height",
            "60",
            "--spp",
            "1",
            "--quiet",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
}
