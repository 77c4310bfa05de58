//! Renderer throughput. `CARGO_TARGET_DIR=/work/main/target cargo bench --bench render`
//! prints one table: BVH build time and bytes per triangle, Mrays/s for primary (closest),
//! shadow (occluded, one directional light) and AO (occluded, 8 cosine rays of 10% of the
//! scene radius per hit) rays on a 100k+ triangle procedural mesh and on
//! `../shared/assets/gltf/TransmissionTest`, then the frame time of a 1920x1080 charcoal-like
//! render (luminance with shadows from one light, `ao(samples: 8)` per pixel, `outline()`,
//! 4 spp) and the same frame with `strokes()` in place of `outline()`, then the time to
//! extract, ray cast, chain and draw the lines of a 400k-triangle mesh at 1920x1080. Raw
//! query variants (obvhs BVH2/CWBVH) are compared in `benches/trace.rs`.

use std::time::Instant;

use glam::{Mat4, Vec2, Vec3, Vec4};
use rayon::prelude::*;
use shadetree::job::Job;
use shadetree::lines::Lines;
use shadetree::lines::{clear, Lens};
use shadetree::lines::{Mesh, Viewer};
use shadetree::lines::{Scales, Style};
use shadetree::nodes::BuildEnv;
use shadetree::render::{load_graph, RasterCamera, RenderSettings, Shading};
use shadetree::scene::{procedural, Camera, Frame, Material, Scene};
use shadetree::scene::{CameraChoice, Light, LightKind, SceneLight};
use shadetree::texture::TextureCache;
use shadetree::trace::{cosine_hemisphere, hash_rand};
use shadetree::trace::{offset_origin, Accel, Ray};

const CHARCOAL: &str = "\
shader charcoal(float lineWidth = 1.5) {
    let l = saturate(luminance(shadows: true))
    let tone = ramp(l, interpolation: linear) { 0.0: rgb(0.08, 0.08, 0.09), 0.5: rgb(0.45, 0.44, 0.42), 1.0: rgb(0.95, 0.93, 0.9) }
    let occluded = lerp(tone, tone * 0.4, ao(samples: 8))
    out color Ci = lerp(occluded, rgb(0.02, 0.02, 0.02), outline(width: lineWidth))
}
";

fn bumpy_sphere(segments: u32, rings: u32) -> shadetree::scene::Primitive {
    let mut sphere = procedural::uv_sphere(1.0, segments, rings);
    for p in sphere.positions.iter_mut() {
        let d = p.normalize_or_zero();
        *p = d * (1.0 + 0.05 * (13.0 * d.x).sin() * (11.0 * d.y).sin());
    }
    sphere.normals = None;
    sphere
}

/// The bench camera as the lines see it.
struct BenchLens(RasterCamera);

impl Lens for BenchLens {
    fn viewer(&self) -> Viewer {
        Viewer::Eye(self.0.eye)
    }
    fn project(&self, p: Vec3) -> Option<(Vec2, f32)> {
        self.0.project(p)
    }
    fn pixel(&self, depth: f32) -> f32 {
        self.0.pixel(depth)
    }
    fn sees(&self, accel: &Accel, p: Vec3, own: [u32; 2]) -> bool {
        clear(accel, self.0.eye, p, own)
    }
}

/// Lines of the 400k-triangle bumpy sphere on its ground at 1920x1080: silhouettes, creases,
/// borders, every edge ray cast, chained, weighted and drawn (median of 3 after a warm-up).
fn lines_bench() {
    let mut scene = Scene::new();
    scene.add_material(Material::new("m", Vec4::ONE));
    scene
        .add_object("bumpy", bumpy_sphere(640, 320), Mat4::IDENTITY, Some("m"))
        .unwrap();
    let frame = scene.frame(0.0);
    let accel = Accel::build(&frame.positions, &frame.triangles);
    let camera = Camera::look_at(
        Vec3::new(2.2, 1.2, 2.8),
        Vec3::new(0.0, -0.2, 0.0),
        Vec3::Y,
        40.0,
    );
    let lens = BenchLens(RasterCamera::new(&camera, 1920, 1080));
    let object = vec![0; frame.triangles.len()];
    let material = object.clone();
    let style = Style {
        taper: 6.0,
        ..Style::default()
    };
    let depth = lens.0.depth(Vec3::ZERO);
    let scales = Scales {
        depth,
        pixel: lens.0.pixel(depth),
    };
    let mut strokes = 0;
    let times: Vec<f64> = (0..4)
        .map(|_| {
            let t = Instant::now();
            let mesh = Mesh {
                positions: &frame.positions,
                triangles: &frame.triangles,
                object: &object,
                material: &material,
            };
            let lines = Lines::new(mesh, std::slice::from_ref(&style));
            let drawn = lines.draw(&lens, &accel, (1920, 1080), scales, &|_, _| 0.5);
            strokes = drawn.strokes[0].len();
            std::hint::black_box(drawn);
            t.elapsed().as_secs_f64()
        })
        .skip(1)
        .collect();
    println!();
    println!(
        "| lines | triangles | strokes | wall s (median of 3), {} threads |",
        rayon::current_num_threads()
    );
    println!("| --- | --- | --- | --- |");
    println!(
        "| bumpy sphere, 1920x1080, silhouette+crease+border | {} | {strokes} | {:.3} |",
        frame.triangles.len(),
        median(times)
    );
}

fn bumpy_scene() -> Scene {
    let mut s = Scene::new();
    s.add_material(Material::new("m", Vec4::ONE));
    s.add_object("bumpy", bumpy_sphere(320, 160), Mat4::IDENTITY, Some("m"))
        .unwrap();
    s.add_object(
        "ground",
        procedural::plane(8.0, 1),
        Mat4::from_translation(Vec3::new(0.0, -1.1, 0.0)),
        Some("m"),
    )
    .unwrap();
    s
}

/// This process's user + system CPU seconds so far (Linux `/proc/self/stat`, 100 ticks/s);
/// `None` elsewhere. CPU time over the core count projects the wall time of an unloaded
/// machine when other jobs share the cores.
fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the parenthesised command name; utime and stime are fields 14 and 15.
    let rest = &stat[stat.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split(' ').collect();
    let ticks = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

fn rays_bench(name: &str, frame: &Frame, camera: &Camera) {
    let t = Instant::now();
    let accel = Accel::build(&frame.positions, &frame.triangles);
    let build = t.elapsed().as_secs_f64() * 1e3;
    let bytes = accel.memory_bytes() as f64 / frame.triangles.len().max(1) as f64;
    let res = 1024u32;
    let cam = RasterCamera::new(camera, res, res);
    let rays: Vec<Ray> = (0..res * res)
        .map(|i| {
            let r = cam.ray((i % res) as f32 + 0.5, (i / res) as f32 + 0.5);
            Ray::new(r.origin, r.dir)
        })
        .collect();
    let reps = 3;
    let mut hits = Vec::new();
    let primary = median(
        (0..reps)
            .map(|_| {
                let t = Instant::now();
                hits = rays
                    .par_iter()
                    .map(|r| accel.closest(r).map(|h| (r.at(h.t), h.triangle)))
                    .collect();
                rays.len() as f64 / t.elapsed().as_secs_f64() / 1e6
            })
            .collect(),
    );
    let surf: Vec<(Vec3, Vec3)> = hits
        .iter()
        .flatten()
        .map(|&(p, tri)| {
            let [a, b, c] = frame.triangles[tri as usize].map(|i| frame.positions[i as usize]);
            let mut n = (b - a).cross(c - a).normalize_or(Vec3::Y);
            if n.dot(cam.eye - p) < 0.0 {
                n = -n;
            }
            (offset_origin(p, n), n)
        })
        .collect();
    let light = Vec3::new(0.5, 1.0, 0.3).normalize();
    let shadow = median(
        (0..reps)
            .map(|_| {
                let t = Instant::now();
                let n: usize = surf
                    .par_iter()
                    .filter(|(o, _)| accel.occluded(&Ray::new(*o, light)))
                    .count();
                std::hint::black_box(n);
                surf.len() as f64 / t.elapsed().as_secs_f64() / 1e6
            })
            .collect(),
    );
    let radius = 0.1 * frame.bounds.sphere().1;
    let ao = median(
        (0..reps)
            .map(|_| {
                let t = Instant::now();
                let n: usize = surf
                    .par_iter()
                    .enumerate()
                    .map(|(i, (o, n))| {
                        (0..8)
                            .filter(|&k| {
                                let u = Vec2::new(
                                    hash_rand(i as u32, k, 0, 1),
                                    hash_rand(i as u32, k, 1, 1),
                                );
                                let d = cosine_hemisphere(*n, u);
                                accel.occluded(&Ray {
                                    origin: *o,
                                    dir: d,
                                    tmin: 0.0,
                                    tmax: radius,
                                })
                            })
                            .count()
                    })
                    .sum();
                std::hint::black_box(n);
                (surf.len() * 8) as f64 / t.elapsed().as_secs_f64() / 1e6
            })
            .collect(),
    );
    println!(
        "| {name} | {} | {build:.1} | {bytes:.0} | {primary:.1} | {shadow:.1} | {ao:.1} |",
        frame.triangles.len()
    );
}

fn main() {
    println!("| mesh | triangles | BVH build ms | bytes/tri | primary Mrays/s | shadow Mrays/s | AO Mrays/s |");
    println!("| --- | --- | --- | --- | --- | --- | --- |");
    let scene = bumpy_scene();
    let frame = scene.frame(0.0);
    let cam = Camera::framing(&frame.bounds, 1.0);
    rays_bench("bumpy sphere + ground (procedural)", &frame, &cam);
    let tt = std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../shared/assets/gltf/TransmissionTest/glTF-Binary/TransmissionTest.glb"
    ));
    match Scene::load(tt) {
        Ok(s) => {
            let f = s.frame(0.0);
            let c = f.camera(&Default::default(), 1.0).unwrap();
            rays_bench("TransmissionTest", &f, &c);
        }
        Err(_) => println!("| TransmissionTest | skipped: ../shared/assets absent | | | | | |"),
    }

    let dir = std::env::temp_dir().join(format!("shadetree-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let threads = rayon::current_num_threads();
    println!();
    println!("| frame | wall s (median of 3) | CPU s / {threads} threads (median of 3) |");
    println!("| --- | --- | --- |");
    let strokes = CHARCOAL.replace("outline(width: lineWidth)", "strokes(width: lineWidth)");
    for (lines, source) in [("outline", CHARCOAL), ("strokes", strokes.as_str())] {
        let (wall, cpu) = frame_bench(&dir, source);
        println!(
            "| 1920x1080 charcoal (luminance+shadows, ao 8/px, {lines}, 4 spp), {threads} threads | {wall:.2} | {:.2} |",
            cpu / threads as f64
        );
    }
    lines_bench();
    let _ = std::fs::remove_dir_all(&dir);
}

/// Wall and CPU seconds (medians of 3) of the 1920x1080 bench frame shaded by `source`.
fn frame_bench(dir: &std::path::Path, source: &str) -> (f64, f64) {
    let graph = dir.join("charcoal.shade");
    std::fs::write(&graph, source).unwrap();
    let program = load_graph(Some(&graph), &[], dir, BuildEnv::unrestricted()).unwrap();
    let settings = RenderSettings {
        width: 1920,
        height: 1080,
        spp: 4,
        background: Some(Vec3::ONE),
        ..RenderSettings::default()
    };
    let mut job = Job::new(bumpy_scene(), Shading::single(program), settings);
    job.camera = CameraChoice::LookAt {
        position: Vec3::new(2.2, 1.2, 2.8),
        look_at: Vec3::new(0.0, -0.2, 0.0),
        up: Vec3::Y,
        fov: 40.0,
    };
    job.lights = vec![SceneLight::Punctual(Light {
        name: "sun".into(),
        kind: LightKind::Directional {
            dir: Vec3::new(-0.5, -1.0, -0.3).normalize_or(-Vec3::Y),
        },
        color: Vec3::ONE,
        intensity: 1.0,
        range: None,
    })];
    let cache = TextureCache::new();
    let (times, cpu): (Vec<f64>, Vec<f64>) = (0..3)
        .map(|_| {
            let (t, c) = (Instant::now(), cpu_seconds());
            let (img, _) = job.render(0.0, 0.0, &cache, &|_, _| {}).unwrap();
            std::hint::black_box(img);
            let cpu = c.zip(cpu_seconds()).map_or(f64::NAN, |(a, b)| b - a);
            (t.elapsed().as_secs_f64(), cpu)
        })
        .unzip();
    (median(times), median(cpu))
}
