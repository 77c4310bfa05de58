//! A pixel's outline gate (the probe stencil that decides whether its samples probe for
//! lines) is traced together with its camera rays, at the radius the pixel before asked
//! for. The guess is wrong where objects with different line widths meet and missing at a
//! thread's first pixel; neither may change a pixel. Each pixel rendered alone (a 1x1
//! window: no pixel before it, so no guess) must equal the same pixel of the whole frame.

use glam::{Mat4, Vec3, Vec4};
use shadetree::job::Job;
use shadetree::nodes::BuildEnv;
use shadetree::render::Window;
use shadetree::render::{load_graph, RenderSettings, Shading};
use shadetree::scene::{procedural, CameraChoice, Material, Scene};
use shadetree::texture::TextureCache;

const W: u32 = 40;
const H: u32 = 24;

fn graph(dir: &std::path::Path, name: &str, width: f32) -> shadetree::eval::Program {
    let path = dir.join(format!("{name}.shade"));
    let src = format!(
        "shader {name}() {{\n    out color Ci = lerp(rgb(0.9, 0.8, 0.7), rgb(0, 0, 0), outline(width: {width}))\n}}\n"
    );
    std::fs::write(&path, src).unwrap();
    load_graph(Some(&path), &[], dir, BuildEnv::unrestricted()).unwrap()
}

fn job(dir: &std::path::Path) -> Job {
    let mut scene = Scene::new();
    scene.add_material(Material::new("m", Vec4::ONE));
    for (name, x) in [("thin", -0.9), ("wide", 0.9)] {
        let sphere = procedural::uv_sphere(1.0, 24, 12);
        let at = Mat4::from_translation(Vec3::new(x, 0.0, 0.0));
        scene.add_object(name, sphere, at, Some("m")).unwrap();
    }
    let mut shading = Shading::single(graph(dir, "thin", 1.5));
    let wide = shading.add(graph(dir, "wide", 4.0));
    shading.assign_object("wide", wide);
    let settings = RenderSettings {
        width: W,
        height: H,
        spp: 4,
        threads: Some(1),
        ..RenderSettings::default()
    };
    let mut job = Job::new(scene, shading, settings);
    job.camera = CameraChoice::LookAt {
        position: Vec3::new(0.0, 0.5, 5.0),
        look_at: Vec3::ZERO,
        up: Vec3::Y,
        fov: 45.0,
    };
    job
}

#[test]
fn a_pixel_rendered_alone_equals_the_same_pixel_of_the_whole_frame() {
    let dir = tempfile::tempdir().unwrap();
    let mut job = job(dir.path());
    let cache = TextureCache::default();
    let (whole, _) = job.render(0.0, 0.0, &cache, &|_, _| {}).unwrap();
    // Both line widths and plain surface are in the frame, so guesses are right, wrong
    // (where the spheres meet) and missing.
    let ink = whole
        .beauty
        .iter()
        .filter(|p| p[3] > 0.0 && p[0] < 0.05)
        .count();
    let plain = whole.beauty.iter().filter(|p| p[0] > 0.85).count();
    assert!(
        ink > 60 && plain > 60,
        "{ink} line and {plain} plain pixels"
    );
    for y in 0..H {
        for x in 0..W {
            job.settings.window = Some(Window {
                x,
                y,
                width: 1,
                height: 1,
            });
            let (alone, _) = job.render(0.0, 0.0, &cache, &|_, _| {}).unwrap();
            let (a, b) = (alone.beauty[0], whole.beauty[(y * W + x) as usize]);
            assert_eq!(a.map(f32::to_bits), b.map(f32::to_bits), "pixel ({x}, {y})");
        }
    }
}
