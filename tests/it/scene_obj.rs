//! Wavefront OBJ scenes through the real CLI: the teapot against a golden image, an OBJ's MTL
//! colours and textures in the pixels (on its own and named by a recipe), and bad files (a
//! missing library or texture, indices out of range, numbers that are not finite, a file
//! past the triangle budget, one outside the allowed folders), each a clear error at its line.

use std::path::Path;
use std::process::{Command, Output};

use crate::support::golden;

const BIN: &str = env!("CARGO_BIN_EXE_shadetree");
const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// A graph showing the material's base colour as it is (no light), so pixels are the MTL's.
const FLAT: &str = "shader flat() {\n    out color Ci = baseColor()\n}\n";

/// A unit quad in z = 0 split at x = 0: the left half red (Kd), the right half a blue
/// texture (map_Kd), both facing +Z.
const QUAD_OBJ: &str = "mtllib quad.mtl
v -1 -1 0
v 0 -1 0
v 0 1 0
v -1 1 0
v 1 -1 0
v 1 1 0
vt 0 0
vt 1 0
vt 1 1
vt 0 1
vn 0 0 1
o left
usemtl red
f 1/1/1 2/2/1 3/3/1 4/4/1
o right
usemtl blue
f 2/1/1 5/2/1 6/3/1 3/4/1
";

const QUAD_MTL: &str = "newmtl red
Kd 1 0 0
newmtl blue
Kd 1 1 1
map_Kd blue.png
";

fn render(dir: &Path, args: &[&str]) -> Output {
    Command::new(BIN)
        .current_dir(dir)
        .arg("render")
        .args(args)
        .arg("--quiet")
        .output()
        .unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A folder with the quad, its library and texture, the flat graph and a recipe naming the
/// OBJ with a camera square on.
fn quad_dir() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("quad.obj"), QUAD_OBJ).unwrap();
    std::fs::write(d.join("quad.mtl"), QUAD_MTL).unwrap();
    std::fs::write(d.join("flat.shade"), FLAT).unwrap();
    image::RgbImage::from_pixel(2, 2, image::Rgb([0, 0, 255]))
        .save(d.join("blue.png"))
        .unwrap();
    std::fs::write(
        d.join("scene.toml"),
        "gltf = \"quad.obj\"\nwidth = 64\nheight = 64\nspp = 1\n\
         [shading]\ngraph = \"flat.shade\"\n\
         [camera]\nposition = [0, 0, 3]\nlook_at = [0, 0, 0]\nfov = 40\n",
    )
    .unwrap();
    dir
}

fn pixel(path: &Path, x: u32, y: u32) -> [u8; 3] {
    image::open(path).unwrap().to_rgb8().get_pixel(x, y).0
}

#[test]
fn the_teapot_obj_matches_its_render_golden() {
    let Some(teapot) = crate::support::skip::shared_asset("obj/teapot.obj") else {
        return;
    };
    let teapot = teapot.to_string_lossy().into_owned();
    let args = [&teapot, "--width", "160", "--height", "120", "--spp", "4"];
    golden::render_matches("render", "obj_teapot", Path::new(ROOT), &args);
}

#[test]
fn mtl_colours_and_textures_show_in_a_recipe_and_with_a_graph_alone() {
    let dir = quad_dir();
    let d = dir.path();
    let o = render(d, &["scene.toml", "-o", "recipe.png"]);
    assert!(o.status.success(), "{}", stderr(&o));
    // The quad spans x in [-1, 1]; the columns at a quarter and three quarters see x = -0.55
    // (the red half) and 0.55 (the textured half).
    assert_eq!(pixel(&d.join("recipe.png"), 16, 32), [255, 0, 0]);
    assert_eq!(pixel(&d.join("recipe.png"), 48, 32), [0, 0, 255]);
    // The OBJ alone is framed by the default camera (from above and aside), and still red
    // and blue.
    let o = render(d, &["quad.obj", "--graph", "flat.shade", "-o", "alone.png"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let img = image::open(d.join("alone.png")).unwrap().to_rgb8();
    let count = |c: [u8; 3]| img.pixels().filter(|p| p.0 == c).count();
    let (red, blue) = (count([255, 0, 0]), count([0, 0, 255]));
    assert!(red > 10_000 && blue > 10_000, "red {red}, blue {blue}");
}

/// `render FILE` in a folder holding `files`, expecting exit `code` and `want` in stderr.
fn refused(files: &[(&str, &str)], file: &str, code: i32, want: &str) {
    let dir = tempfile::tempdir().unwrap();
    for (name, text) in files {
        std::fs::write(dir.path().join(name), text).unwrap();
    }
    let o = render(dir.path(), &[file, "-o", "out.png"]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(code), "{file}: {err}");
    assert!(err.contains(want), "{file}: want `{want}` in\n{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(!dir.path().join("out.png").exists());
}

const TRI: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

#[test]
fn bad_obj_files_are_errors_at_their_line() {
    refused(
        &[("a.obj", &format!("{TRI}f 1 2 4\n"))],
        "a.obj",
        1,
        "a.obj:4: face corner `4`: vertex index 4 is out of range (only 3 vertices are defined above it; indices start at 1)",
    );
    refused(
        &[("a.obj", &format!("{TRI}vn 0 0 1\nf 1//1 2//2 3//1\n"))],
        "a.obj",
        1,
        "a.obj:5: face corner `2//2`: normal index 2 is out of range (only 1 normal is defined above it",
    );
    refused(
        &[("a.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n")],
        "a.obj",
        1,
        "a.obj:2: a vertex position (`v`) is not a finite number: `nan`",
    );
    refused(
        &[("a.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n")],
        "a.obj",
        1,
        "a.obj:1: the OBJ has no face (`f` line)",
    );
    refused(
        &[("a.obj", &format!("{TRI}usemtl\nf 1 2 3\n"))],
        "a.obj",
        1,
        "a.obj:4: not a valid OBJ line: material parse error",
    );
}

#[test]
fn a_missing_library_or_texture_is_an_error_naming_the_line_that_names_it() {
    refused(
        &[(
            "a.obj",
            &format!("# made by hand\nmtllib gone.mtl\n{TRI}f 1 2 3\n"),
        )],
        "a.obj",
        1,
        "a.obj:2: mtllib `gone.mtl`: `./gone.mtl` does not exist",
    );
    refused(
        &[
            (
                "a.obj",
                &format!("mtllib a.mtl\n{TRI}usemtl paint\nf 1 2 3\n"),
            ),
            (
                "a.mtl",
                "newmtl paint\nKd 0.5 0.5 0.5\nmap_Kd textures/gone.png\n",
            ),
        ],
        "a.obj",
        1,
        "a.mtl:3: map_Kd `textures/gone.png`: `./textures/gone.png` does not exist",
    );
    refused(
        &[
            ("a.obj", &format!("mtllib a.mtl\n{TRI}f 1 2 3\n")),
            ("a.mtl", "newmtl paint\nKd 0.5 nan 0.5\n"),
        ],
        "a.obj",
        1,
        "a.mtl:1: material `paint`: Kd, d, Ke or Ns is not a finite number",
    );
}

#[test]
fn a_library_outside_the_allowed_folders_is_refused() {
    let outer = tempfile::tempdir().unwrap();
    let inner = outer.path().join("model");
    std::fs::create_dir_all(&inner).unwrap();
    std::fs::write(outer.path().join("secret.mtl"), "newmtl x\nKd 1 0 0\n").unwrap();
    std::fs::write(
        inner.join("a.obj"),
        format!("mtllib ../secret.mtl\n{TRI}f 1 2 3\n"),
    )
    .unwrap();
    let o = render(&inner, &["a.obj", "-o", "out.png"]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("a.obj:1: mtllib `../secret.mtl`:")
            && err.contains("is outside the folders this job may read"),
        "{err}"
    );
}

#[test]
fn a_face_past_the_triangle_budget_is_refused_before_it_is_read() {
    // One face of 50,000,003 corners fans into 50,000,001 triangles, one over the budget.
    let dir = tempfile::tempdir().unwrap();
    let mut text = String::with_capacity(100_000_100);
    text.push_str(TRI);
    text.push('f');
    for _ in 0..50_000_003u32 {
        text.push_str(" 1");
    }
    text.push('\n');
    std::fs::write(dir.path().join("huge.obj"), text).unwrap();
    let o = render(dir.path(), &["huge.obj", "-o", "out.png"]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("huge.obj: its faces: 50000001 is over the limit of 50000000 triangles"),
        "{err}"
    );
}
