//! Projector cameras through the real CLI: an image thrown from a `[[projector]]` lands on the
//! wall where the projector sees it, stays there when the render camera moves a little, and
//! leaves what the projector cannot see with the fallback colour; depth meshes; bad names.

use crate::support::exr::channel_of as exr_channel;
use std::path::Path;
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_shadetree");

const RED: [u8; 3] = [255, 0, 0];
const GREEN: [u8; 3] = [0, 255, 0];
const BLUE: [u8; 3] = [0, 0, 255];
const WHITE: [u8; 3] = [255, 255, 255];
const MAGENTA: [u8; 3] = [255, 0, 255];

fn shadetree(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// NODES.md §10's 2x2 image: rows top to bottom [red, green], [blue, white].
fn checker(dir: &Path) {
    let px = [RED, GREEN, BLUE, WHITE].concat();
    image::RgbImage::from_raw(2, 2, px)
        .unwrap()
        .save(dir.join("img.png"))
        .unwrap();
}

/// Graphs: `proj` throws `img.png` from projector `camera` (magenta where it cannot reach),
/// `screen` projects it from the render camera (the old perspective mapping).
fn graphs(dir: &Path) {
    let common = "filter: nearest, wrap: constant, colorspace: linear, defaultColor: rgb(1, 0, 1)";
    std::fs::write(
        dir.join("proj.shade"),
        format!(
            "shader proj(texture img = \"img.png\", string camera = \"wall\", bool occlude = true) {{\n    \
             out color Ci = projection(img, camera: camera, occlusion: occlude, {common}).outColor\n}}\n"
        ),
    )
    .unwrap();
    std::fs::write(
        dir.join("screen.shade"),
        format!(
            "shader screen(texture img = \"img.png\") {{\n    \
             out color Ci = projection(img, type: perspective, fov: 40, {common}).outColor\n}}\n"
        ),
    )
    .unwrap();
}

/// A 4 x 4 wall in the z = 0 plane facing +Z, a projector at (0, 0, 5) looking at its centre
/// (vertical fov 40, square), the render camera as given, `extra` appended.
fn recipe(dir: &Path, graph: &str, camera: ([f32; 3], [f32; 3]), extra: &str) -> String {
    let (eye, at) = camera;
    let text = format!(
        "width = 64\nheight = 64\nspp = 1\nbackground = [0, 0, 0]\n\
         [shading]\ngraph = \"{graph}\"\n\
         [[projector]]\nname = \"wall\"\nposition = [0, 0, 5]\nlook_at = [0, 0, 0]\nfov = 40\n\
         [[object]]\nname = \"wall\"\nshape = \"plane\"\nsize = 4\nrotate = [90, 0, 0]\n\
         [camera]\nposition = {eye:?}\nlook_at = {at:?}\nfov = 40\n{extra}"
    );
    let p = dir.join(format!("r{}.toml", text.len()));
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

fn render(recipe: &str, out: &Path) -> image::RgbImage {
    let o = shadetree(&["render", recipe, "-o", out.to_str().unwrap(), "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    image::open(out).unwrap().to_rgb8()
}

fn at(img: &image::RgbImage, x: u32, y: u32) -> [u8; 3] {
    img.get_pixel(x, y).0
}

#[test]
fn a_point_the_projector_sees_gets_the_texel_it_sees() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    checker(d);
    graphs(d);
    // The render camera is the projector: each quadrant of the frame is one texel.
    let r = recipe(d, "proj.shade", ([0.0, 0.0, 5.0], [0.0; 3]), "");
    let img = render(&r, &d.join("a.png"));
    assert_eq!(at(&img, 16, 16), RED);
    assert_eq!(at(&img, 48, 16), GREEN);
    assert_eq!(at(&img, 16, 48), BLUE);
    assert_eq!(at(&img, 48, 48), WHITE);
}

/// The feature point is the checker's centre, world (0, 0, 0). Cameras have tan(20 deg) =
/// 0.36397 and 64 pixels: from (0, 0, 5) it is at pixel x 32; from (0.3, 0, 5) looking
/// straight ahead at x = 32 (1 - 0.3 / 5 / 0.36397) = 26.73. Samples jitter by up to a
/// pixel, so the columns compared are more than a pixel from either edge: column 28 is left
/// of the edge from the first camera (red) and right of it from the second (green).
#[test]
fn minor_camera_motion_leaves_the_texels_on_the_geometry() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    checker(d);
    graphs(d);
    let still = ([0.0, 0.0, 5.0], [0.0; 3]);
    let moved = ([0.3, 0.0, 5.0], [0.3, 0.0, 0.0]);
    let from_still = render(&recipe(d, "proj.shade", still, ""), &d.join("s.png"));
    let from_moved = render(&recipe(d, "proj.shade", moved, ""), &d.join("m.png"));
    for y in [8, 20, 28] {
        assert_eq!(at(&from_still, 25, y), RED);
        assert_eq!(at(&from_still, 28, y), RED);
        assert_eq!(at(&from_still, 30, y), RED);
        assert_eq!(at(&from_still, 34, y), GREEN);
        // moved: the edge follows the wall to 26.73
        assert_eq!(at(&from_moved, 25, y), RED);
        assert_eq!(at(&from_moved, 28, y), GREEN);
        assert_eq!(at(&from_moved, 30, y), GREEN);
    }
    // Projected from the render camera instead, the edge stays on the screen at 32: it swims.
    let swims = render(&recipe(d, "screen.shade", moved, ""), &d.join("w.png"));
    for y in [8, 20, 28] {
        assert_eq!(at(&swims, 28, y), RED);
        assert_eq!(at(&swims, 30, y), RED);
        assert_eq!(at(&swims, 34, y), GREEN);
    }
}

/// A box on the line from the projector to wall point (0.5, 0.5, 0) (the middle of the green
/// texel) hides that point from the projector; a camera at (3, 0.5, 5) sees it past the box.
#[test]
fn occluded_points_get_the_fallback() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    checker(d);
    graphs(d);
    let blocker =
        "[[object]]\nname = \"box\"\nshape = \"box\"\nsize = [0.3, 0.3, 0.3]\ntranslate = [0.25, 0.25, 2.5]\n";
    let camera = ([3.0, 0.5, 5.0], [0.5, 0.5, 0.0]);
    let hidden = render(&recipe(d, "proj.shade", camera, blocker), &d.join("h.png"));
    for (x, y) in [(31, 31), (32, 32), (31, 32), (32, 31)] {
        assert_eq!(at(&hidden, x, y), MAGENTA, "pixel {x},{y}");
    }
    // Without occlusion the projector throws through the box onto the wall.
    let through = format!("{blocker}[[shading.assign]]\nobject = \"wall\"\ngraph = \"proj.shade\"\nset = {{ occlude = false }}\n");
    let lit = render(&recipe(d, "proj.shade", camera, &through), &d.join("t.png"));
    for (x, y) in [(31, 31), (32, 32), (31, 32), (32, 31)] {
        assert_eq!(at(&lit, x, y), GREEN, "pixel {x},{y}");
    }
}

/// A flat grey depth image through the projector: grey 0.5 between near 2 and far 6 is depth
/// 4 along the projector's axis, so the mesh is the plane z = 5 - 4 = 1, facing the projector;
/// the camera at the projector sees it 4 away at the centre.
#[test]
fn a_depth_image_becomes_proxy_geometry_through_its_projector() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    checker(d);
    graphs(d);
    image::GrayImage::from_pixel(8, 8, image::Luma([128]))
        .save(d.join("depth.png"))
        .unwrap();
    let mesh = "[[object]]\nname = \"proxy\"\nshape = \"depthmesh\"\nimage = \"depth.png\"\n\
                projector = \"wall\"\nnear = 2\nfar = 6\n";
    let r = recipe(d, "proj.shade", ([0.0, 0.0, 5.0], [0.0; 3]), mesh);
    let exr = d.join("d.exr");
    let o = shadetree(&[
        "render",
        &r,
        "--exr",
        exr.to_str().unwrap(),
        "--aov",
        "depth,objectid",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let depth = exr_channel(&exr, "depth.Z");
    let id = exr_channel(&exr, "objectid.id");
    let centre = 32 * 64 + 32;
    // The image's grey 128 is 128/255 = 0.50196: depth 6 - 4 * 0.50196 = 3.99216.
    assert!((depth[centre] - 3.99216).abs() < 2e-3, "{}", depth[centre]);
    assert_eq!(
        id[centre], 1.0,
        "the proxy (object 1) is in front of the wall"
    );
}

fn refused(recipe: &str, out: &Path, says: &[&str]) {
    let o = shadetree(&["render", recipe, "-o", out.to_str().unwrap(), "--quiet"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let e = stderr(&o);
    for s in says {
        assert!(e.contains(s), "{s:?} missing from:\n{e}");
    }
    assert!(!out.exists(), "nothing is written");
}

#[test]
fn bad_projector_names_and_missing_images_exit_1_naming_them() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    checker(d);
    graphs(d);
    let cam = ([0.0, 0.0, 5.0], [0.0; 3]);
    let out = d.join("never.png");
    // A graph naming a projector the recipe does not have.
    let bad_graph = "[[shading.assign]]\nobject = \"wall\"\ngraph = \"proj.shade\"\nset = { camera = \"walll\" }\n";
    let r = recipe(d, "proj.shade", cam, bad_graph);
    let file = Path::new(&r)
        .file_name()
        .unwrap()
        .to_str()
        .unwrap()
        .to_string();
    refused(&r, &out, &["no projector 'walll'", &file, "'wall'"]);
    // A depth mesh through a projector that does not exist.
    let mesh = |image: &str, projector: &str| {
        format!(
            "[[object]]\nname = \"proxy\"\nshape = \"depthmesh\"\nimage = \"{image}\"\nprojector = \"{projector}\"\n"
        )
    };
    image::GrayImage::from_pixel(4, 4, image::Luma([128]))
        .save(d.join("depth.png"))
        .unwrap();
    let r = recipe(d, "proj.shade", cam, &mesh("depth.png", "nope"));
    let file = Path::new(&r)
        .file_name()
        .unwrap()
        .to_str()
        .unwrap()
        .to_string();
    refused(&r, &out, &["object 'proxy'", "no projector 'nope'", &file]);
    // A depth mesh whose image is missing.
    let r = recipe(d, "proj.shade", cam, &mesh("missing.png", "wall"));
    let file = Path::new(&r)
        .file_name()
        .unwrap()
        .to_str()
        .unwrap()
        .to_string();
    refused(&r, &out, &["object 'proxy'", "missing.png", &file]);
}

/// `presets/timelapse/constants.toml` is the time-lapse shader with no projector: a scene
/// without `[[projector]]` renders with it, where the bare graph (projector "painting") is
/// refused. A wall facing a light along -Z at intensity 1 has luminance 1, so S = 1; at time
/// 0, F = 1: the pixel is T11 = sunNoon, linear (0.9, 0.8, 0.5), sRGB bytes
/// (243.4, 231.1, 187.5) rounded.
#[test]
fn a_scene_without_projectors_renders_with_the_constant_colour_preset() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let root = env!("CARGO_MANIFEST_DIR");
    let scene = |graph: &str| {
        let r = d.join("plain.toml");
        std::fs::write(
            &r,
            format!(
                "width = 8\nheight = 8\nspp = 1\n[shading]\ngraph = \"{root}/{graph}\"\n\
                 [[object]]\nname = \"wall\"\nshape = \"plane\"\nsize = 4\nrotate = [90, 0, 0]\n\
                 [[light]]\nname = \"sun\"\ntype = \"directional\"\ndirection = [0, 0, -1]\n\
                 [camera]\nposition = [0, 0, 5]\nlook_at = [0, 0, 0]\nfov = 20\n"
            ),
        )
        .unwrap();
        r.to_str().unwrap().to_string()
    };
    let out = d.join("plain.png");
    let r = scene("presets/timelapse/constants.toml");
    let o = shadetree(&[
        "render",
        &r,
        "-o",
        out.to_str().unwrap(),
        "--allow-path",
        root,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let img = image::open(&out).unwrap().to_rgb8();
    assert!(
        img.pixels().all(|p| p.0 == [243, 231, 188]),
        "{:?}",
        img.get_pixel(4, 4)
    );

    let r = scene("graphs/timelapse.shade");
    let o = shadetree(&[
        "render",
        &r,
        "-o",
        out.to_str().unwrap(),
        "--allow-path",
        root,
        "--quiet",
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("no projector 'painting'"),
        "{}",
        stderr(&o)
    );
}
