//! `strokes(...)` end to end: the SVG a render writes, lines seen in a flat mirror, and a
//! turntable whose lines hold still.

use std::path::Path;
use std::process::Command;

use glam::{Mat4, Vec2, Vec3, Vec4};
use shadetree::job::Job;
use shadetree::lines::svg;
use shadetree::nodes::BuildEnv;
use shadetree::render::{load_graph, Image, RenderSettings, Shading};
use shadetree::scene::{procedural, CameraChoice, Material, Scene};
use shadetree::texture::TextureCache;

fn graph(dir: &Path, name: &str, body: &str) -> shadetree::eval::Program {
    let path = dir.join(format!("{name}.shade"));
    std::fs::write(&path, format!("shader {name}() {{\n    {body}\n}}\n")).unwrap();
    load_graph(Some(&path), &[], dir, BuildEnv::unrestricted()).unwrap()
}

/// White paper, black ink where `strokes(ARGS)` draws.
fn ink(dir: &Path, args: &str) -> shadetree::eval::Program {
    let body = format!("out color Ci = lerp(rgb(1, 1, 1), rgb(0, 0, 0), strokes({args}))");
    graph(dir, "ink", &body)
}

fn settings(width: u32, height: u32) -> RenderSettings {
    RenderSettings {
        width,
        height,
        spp: 1,
        background: Some(Vec3::ONE),
        ..RenderSettings::default()
    }
}

fn look_at(position: Vec3, look_at: Vec3) -> CameraChoice {
    CameraChoice::LookAt {
        position,
        look_at,
        up: Vec3::Y,
        fov: 40.0,
    }
}

/// Ink of each pixel: 1 - red of the beauty.
fn ink_of(image: &Image) -> Vec<f32> {
    image.beauty.iter().map(|p| 1.0 - p[0]).collect()
}

#[test]
fn a_cube_from_a_corner_is_one_closed_silhouette_stroke_in_the_svg() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(
        d.join("ink.shade"),
        "shader ink() {\n    out color Ci = lerp(rgb(1, 1, 1), rgb(0, 0, 0), \
         strokes(crease: false, width: 2))\n}\n",
    )
    .unwrap();
    std::fs::write(
        d.join("cube.toml"),
        "width = 160\nheight = 120\nspp = 1\nbackground = [1, 1, 1]\n\
         [shading]\ngraph = \"ink.shade\"\n\
         [[object]]\nname = \"cube\"\nshape = \"box\"\nsize = [1, 1, 1]\n\
         [camera]\nposition = [3, 2.4, 4]\nlook_at = [0, 0, 0]\nfov = 30\n",
    )
    .unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_shadetree"))
        .args([
            "render",
            "cube.toml",
            "-o",
            "cube.png",
            "--svg",
            "lines/cube.svg",
            "--quiet",
        ])
        .current_dir(d)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(d.join("lines/cube.svg")).unwrap();
    assert!(text.contains("width=\"160\" height=\"120\""), "{text:.300}");
    let groups = svg::read(&text).unwrap();
    assert_eq!(groups.len(), 1);
    assert_eq!(groups[0].0, "lines-1-silhouette-border");
    let strokes = &groups[0].1;
    // The six silhouette edges of a cube seen from a corner chain into one closed stroke.
    assert_eq!(strokes.len(), 1, "{} strokes", strokes.len());
    let s = &strokes[0];
    let (first, last) = (s[0].p, s[s.len() - 1].p);
    assert!(first.distance(last) < 1e-3, "{first} .. {last}");
    assert!(s.iter().all(|p| p.width == 2.0));
    assert!(s
        .iter()
        .all(|p| p.p.x > 0.0 && p.p.x < 160.0 && p.p.y > 0.0 && p.p.y < 120.0));
    // The PNG's ink lies on the SVG's stroke: every dark pixel is within a width of it.
    let png = image::open(d.join("cube.png")).unwrap().to_luma8();
    let near = |x: f32, y: f32| {
        s.windows(2).any(|w| {
            let (a, b) = (w[0].p, w[1].p);
            let t = ((Vec2::new(x, y) - a).dot(b - a) / (b - a).length_squared().max(1e-9))
                .clamp(0.0, 1.0);
            (a + (b - a) * t).distance(Vec2::new(x, y)) <= 2.0
        })
    };
    let mut dark = 0;
    for (x, y, p) in png.enumerate_pixels() {
        if p.0[0] < 128 {
            dark += 1;
            assert!(
                near(x as f32 + 0.5, y as f32 + 0.5),
                "ink at ({x}, {y}) off the stroke"
            );
        }
    }
    assert!(dark > 200, "{dark} dark pixels");
}

/// A mirror floor and a box standing above it, seen from above the floor: the box's graph
/// inks its silhouette; the floor only reflects.
fn mirror_job(dir: &Path, floor: &str) -> Job {
    let mut scene = Scene::new();
    scene.add_material(Material::new("m", Vec4::ONE));
    let floor_mesh = procedural::plane(8.0, 1);
    scene
        .add_object("floor", floor_mesh, Mat4::IDENTITY, Some("m"))
        .unwrap();
    let at = Mat4::from_translation(Vec3::new(0.0, 1.2, 0.0));
    scene
        .add_object("box", procedural::cuboid(Vec3::ONE), at, Some("m"))
        .unwrap();
    let mut shading = Shading::single(ink(dir, "crease: false"));
    let f = shading.add(graph(dir, "mirrorfloor", floor));
    shading.assign_object("floor", f);
    let mut job = Job::new(scene, shading, settings(120, 120));
    job.camera = look_at(Vec3::new(0.0, 2.0, 6.0), Vec3::new(0.0, 0.6, 0.0));
    job
}

#[test]
fn lines_show_in_a_flat_mirror() {
    let dir = tempfile::tempdir().unwrap();
    let cache = TextureCache::default();
    let render = |floor: &str| {
        let job = mirror_job(dir.path(), floor);
        ink_of(&job.render(0.0, 0.0, &cache, &|_, _| {}).unwrap().0)
    };
    let mirror = render("out color Ci = reflect()");
    let plain = render("out color Ci = rgb(1, 1, 1)");
    // Rows of the box itself are the same in both; below it the mirror shows the reflected
    // box with its silhouette inked, the plain floor nothing.
    let rows = |img: &[f32], r: std::ops::Range<usize>| -> f32 {
        r.flat_map(|y| (0..120).map(move |x| (y, x)))
            .map(|(y, x)| img[y * 120 + x])
            .sum()
    };
    let lowest_ink = |img: &[f32]| (0..120).rev().find(|&y| rows(img, y..y + 1) > 0.5).unwrap();
    let box_bottom = lowest_ink(&plain);
    let below = box_bottom + 3..120;
    assert_eq!(rows(&plain, below.clone()), 0.0);
    let mirrored = rows(&mirror, below);
    let direct = rows(&plain, 0..box_bottom + 1);
    assert!(
        mirrored > 0.3 * direct && mirrored < 1.2 * direct,
        "ink in the mirror {mirrored}, on the box {direct}"
    );
    assert!(lowest_ink(&mirror) > box_bottom + 10);
}

/// Ink of the leftmost line at row `y`: its coverage-weighted centre, in pixels.
fn left_edge(ink: &[f32], width: usize, y: usize) -> f32 {
    let row = &ink[y * width..(y + 1) * width];
    let start = row
        .iter()
        .position(|&v| v > 0.05)
        .expect("a line on the row");
    let (mut sum, mut weight) = (0.0, 0.0);
    for (x, &v) in row.iter().enumerate().skip(start.saturating_sub(1)).take(8) {
        if v > 0.05 || weight == 0.0 {
            sum += (x as f32 + 0.5) * v;
            weight += v;
        } else {
            break;
        }
    }
    sum / weight
}

/// The vase turned by `steps` of 0.13 rad under a camera circling it, drawn with `style`:
/// each frame's total ink and its silhouette's centre at the median row.
fn turntable(style: &str) -> (Vec<f32>, Vec<f32>) {
    let dir = tempfile::tempdir().unwrap();
    let mut scene = Scene::new();
    scene.add_material(Material::new("m", Vec4::ONE));
    let profile: Vec<Vec2> = [
        (0.0, 0.0),
        (0.5, 0.05),
        (0.7, 0.6),
        (0.35, 1.3),
        (0.45, 1.8),
    ]
    .map(|(r, h)| Vec2::new(r, h))
    .to_vec();
    let vase = procedural::lathe(&procedural::smooth_profile(&profile, 12), 96);
    scene
        .add_object("vase", vase, Mat4::IDENTITY, Some("m"))
        .unwrap();
    let shading = Shading::single(ink(dir.path(), style));
    let mut job = Job::new(scene, shading, settings(160, 160));
    let cache = TextureCache::default();
    let (w, h) = (160usize, 160usize);
    let (mut totals, mut edges) = (Vec::new(), Vec::new());
    for k in 0..8 {
        let a = k as f32 * 0.13;
        let eye = Vec3::new(4.5 * a.sin(), 1.6, 4.5 * a.cos());
        job.camera = look_at(eye, Vec3::new(0.0, 0.9, 0.0));
        let ink = ink_of(&job.render(0.0, 0.0, &cache, &|_, _| {}).unwrap().0);
        totals.push(ink.iter().sum::<f32>());
        edges.push(left_edge(&ink, w, h / 2));
    }
    (totals, edges)
}

fn spread(v: &[f32]) -> f32 {
    let (lo, hi) = v
        .iter()
        .fold((f32::MAX, f32::MIN), |(lo, hi), &e| (lo.min(e), hi.max(e)));
    hi - lo
}

#[test]
fn a_turntable_of_a_lathed_vase_keeps_its_lines_still() {
    let (totals, edges) = turntable("crease: false, taper: 6");
    let mean = totals.iter().sum::<f32>() / totals.len() as f32;
    for t in &totals {
        assert!((t - mean).abs() <= 0.03 * mean, "ink per frame {totals:?}");
    }
    assert!(
        spread(&edges) <= 0.5,
        "silhouette at the median row {edges:?}"
    );
}

#[test]
fn a_wobbling_line_drifts_with_the_surface_and_never_flickers() {
    // The wobble is a function of the surface point, and a turntable's silhouette slides
    // over the surface: the line may drift as the silhouette reaches other points, but
    // only smoothly, never jumping from frame to frame.
    let (totals, edges) = turntable("crease: false, taper: 6, jitter: 0.7");
    let mean = totals.iter().sum::<f32>() / totals.len() as f32;
    assert!(spread(&totals) <= 0.06 * mean, "ink per frame {totals:?}");
    for w in edges.windows(2) {
        assert!(
            (w[1] - w[0]).abs() <= 0.2,
            "silhouette at the median row {edges:?}"
        );
    }
}
