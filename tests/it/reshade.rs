//! Re-shading without re-tracing (issue 38, item 1): a render that keeps what it traced
//! (`TracedFrame`) and is asked again after a change of graph parameters or of the lights
//! gives the fresh render's image byte for byte (PNG and EXR, 1 and 2 threads), tracing no
//! ray for parameters and only shadow rays for lights; over its byte budget nothing is kept
//! and the image is the same.

use std::path::Path;
use std::sync::atomic::AtomicBool;

use glam::Vec3;
use shadetree::job::{write_exr, Job};
use shadetree::nodes::BuildEnv;
use shadetree::render::{load_graph, Image, RayCounts, SceneLight, Shading, Stale, TracedFrame};
use shadetree::texture::TextureCache;

/// Every service the cache records: soft shadows from an area light (and specular on them),
/// ambient occlusion, outlines with their background samples, strokes, a reflection.
const LOOK: &str = r#"
shader look(
    float threshold = 0.5,
    color base = rgb(0.8, 0.4, 0.2),
    float aoRadius = 0.5,
    float lineWidth = 1.5,
) {
    let light = saturate(luminance(shadows: true))
    let lit = smoothstep(threshold - 0.1, threshold + 0.1, light)
    let tone = lerp(base * 0.2, base, lit) * (1 - 0.5 * ao(samples: 4, radius: aoRadius))
    let shine = specular(model: blinnphong, exponent: 40) + 0.3 * reflect()
    let lines = max(outline(width: lineWidth), strokes(width: lineWidth, taper: 5))
    out color Ci = lerp(tone + shine, rgb(0, 0, 0), lines)
    out float lum = light
}
"#;

const SCENE: &str = r#"
width = 48
height = 32
spp = 4
background = [0.9, 0.9, 0.85]
depth = 1

[[object]]
name = "ground"
shape = "plane"
size = [6.0]

[[object]]
name = "box"
shape = "box"
size = [1.0, 1.0, 1.0]
translate = [-0.8, 0.5, 0.0]
rotate = [0, 30, 0]

[[object]]
name = "ball"
shape = "sphere"
radius = 0.5
translate = [0.7, 0.5, 0.3]

[[light]]
name = "window"
type = "rect"
position = [-3.0, 4.0, 2.5]
look_at = [0.0, 0.5, 0.0]
size = [2.0, 2.0]
intensity = 40.0
samples = 4

[camera]
position = [0.0, 2.0, 4.0]
look_at = [0.0, 0.4, 0.0]
fov = 40
"#;

struct Case {
    dir: tempfile::TempDir,
    graph: std::path::PathBuf,
}

impl Case {
    fn new() -> Case {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("scene.toml"), SCENE).unwrap();
        let graph = dir.path().join("look.shade");
        std::fs::write(&graph, LOOK).unwrap();
        Case { dir, graph }
    }

    fn job(&self, threads: usize, sets: &[(&str, &str)]) -> Job {
        let env = BuildEnv::unrestricted();
        let path = self.dir.path().join("scene.toml");
        let mut job = Job::from_recipe(&path, env).unwrap();
        job.shading = shading(&self.graph, sets);
        job.settings.threads = Some(threads);
        job
    }
}

fn shading(graph: &Path, sets: &[(&str, &str)]) -> Shading {
    let sets: Vec<(String, String)> = sets
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    let env = BuildEnv::unrestricted();
    Shading::single(load_graph(Some(graph), &sets, Path::new("."), env).unwrap())
}

/// A fresh render: a new renderer, no cache.
fn fresh(job: &Job) -> Image {
    let cache = TextureCache::default();
    job.render(0.0, 0.0, &cache, &|_, _| {}).unwrap().0
}

/// A render reading and filling `traced`, and the rays it traced.
fn traced(job: &Job, traced: &mut TracedFrame, stale: Stale) -> (Image, RayCounts) {
    let cache = TextureCache::default();
    let no = AtomicBool::new(false);
    let keep = Some((traced, stale));
    let r = job
        .render_frame_traced(0.0, 0.0, &cache, &|_, _| {}, &no, keep)
        .unwrap();
    (r.image, r.rays)
}

/// The image's PNG and EXR files, as bytes.
fn files(image: &Image) -> (Vec<u8>, Vec<u8>) {
    let png = shadetree::io::png_bytes(image.width, image.height, &image.beauty_straight(), true)
        .unwrap();
    let dir = tempfile::tempdir().unwrap();
    let exr = dir.path().join("frame.exr");
    write_exr(&exr, image).unwrap();
    (png, std::fs::read(exr).unwrap())
}

fn assert_same_files(a: &Image, b: &Image, what: &str) {
    let (pa, ea) = files(a);
    let (pb, eb) = files(b);
    assert!(pa == pb, "{what}: the PNGs differ");
    assert!(ea == eb, "{what}: the EXRs differ");
}

fn move_light(job: &mut Job, by: Vec3) {
    match &mut job.lights[0] {
        SceneLight::Area(a) => a.center += by,
        other => panic!("the scene's light is an area light, not {other:?}"),
    }
}

#[test]
fn a_reshade_after_a_parameter_change_is_the_fresh_render_and_traces_no_ray() {
    let case = Case::new();
    for threads in [1, 2] {
        let mut cache = TracedFrame::default();
        let job = case.job(threads, &[]);
        let (filled, rays) = traced(&job, &mut cache, Stale::All);
        assert!(cache.is_kept());
        assert_same_files(&filled, &fresh(&job), "the filling render");
        let (w, h, spp) = (48u64, 32u64, 4u64);
        assert_eq!(rays.camera, w * h * spp);
        assert!(rays.shadow > 0 && rays.ao > 0 && rays.outline > 0 && rays.mirror > 0);
        for sets in [
            &[("threshold", "0.3")][..],
            &[("base", "#3060c0"), ("threshold", "0.7")],
        ] {
            let job = case.job(threads, sets);
            let (again, rays) = traced(&job, &mut cache, Stale::Nothing);
            assert_eq!(rays, RayCounts::default(), "{sets:?} at {threads} threads");
            let want = fresh(&job);
            assert_same_files(&again, &want, &format!("{sets:?} at {threads} threads"));
            assert!(again.beauty != filled.beauty, "{sets:?} changed nothing");
        }
    }
}

#[test]
fn a_parameter_that_is_a_service_argument_traces_only_that_service() {
    let case = Case::new();
    let mut cache = TracedFrame::default();
    traced(&case.job(2, &[]), &mut cache, Stale::All);
    let job = case.job(2, &[("aoRadius", "0.25")]);
    let (again, rays) = traced(&job, &mut cache, Stale::Nothing);
    assert!(rays.ao > 0);
    assert_eq!(RayCounts { ao: 0, ..rays }, RayCounts::default());
    assert_same_files(&again, &fresh(&job), "a new AO radius");
    // Both radii are kept now: going back traces nothing.
    let (_, rays) = traced(&case.job(2, &[]), &mut cache, Stale::Nothing);
    assert_eq!(rays, RayCounts::default());
}

#[test]
fn a_light_change_traces_only_shadow_rays_and_is_the_fresh_render() {
    let case = Case::new();
    for threads in [1, 2] {
        let mut cache = TracedFrame::default();
        let mut job = case.job(threads, &[]);
        let (before, first) = traced(&job, &mut cache, Stale::All);
        move_light(&mut job, Vec3::new(2.5, -1.0, 0.0));
        let (after, rays) = traced(&job, &mut cache, Stale::Lights);
        assert!(rays.shadow > 0);
        assert!(rays.shadow <= first.shadow + first.shadow / 2);
        assert_eq!(
            RayCounts { shadow: 0, ..rays },
            RayCounts::default(),
            "{threads} threads"
        );
        assert_same_files(&after, &fresh(&job), &format!("{threads} threads"));
        assert!(
            after.beauty != before.beauty,
            "the light's move changed nothing"
        );
        // Lights the caller did not say moved are found moved all the same.
        move_light(&mut job, Vec3::new(-1.0, 0.5, 0.5));
        let (after, rays) = traced(&job, &mut cache, Stale::Nothing);
        assert_eq!(RayCounts { shadow: 0, ..rays }, RayCounts::default());
        assert_same_files(&after, &fresh(&job), "an unannounced light move");
    }
}

#[test]
fn a_camera_change_traces_everything_again_whatever_the_caller_says() {
    let case = Case::new();
    let mut cache = TracedFrame::default();
    let mut job = case.job(2, &[]);
    traced(&job, &mut cache, Stale::All);
    job.camera = shadetree::scene::CameraChoice::LookAt {
        position: Vec3::new(0.5, 1.5, 4.0),
        look_at: Vec3::new(0.0, 0.4, 0.0),
        up: Vec3::Y,
        fov: 40.0,
    };
    let (moved, rays) = traced(&job, &mut cache, Stale::Nothing);
    assert_eq!(rays.camera, 48 * 32 * 4);
    assert_same_files(&moved, &fresh(&job), "a moved camera");
}

#[test]
fn over_its_budget_nothing_is_kept_and_the_image_is_the_same() {
    let case = Case::new();
    let job = case.job(2, &[]);
    let want = fresh(&job);
    let mut cache = TracedFrame::default();
    traced(&job, &mut cache, Stale::All);
    let kept = cache.bytes();
    let floor = 48 * 32 * 4 * 28;
    assert!(
        cache.is_kept() && kept > floor && kept < 4 << 20,
        "{kept} bytes"
    );
    // Nothing, and one byte less than the record needs (known only once it is made).
    for budget in [0, kept - 1] {
        let mut cache = TracedFrame::new(budget);
        let (image, _) = traced(&job, &mut cache, Stale::All);
        assert!(!cache.is_kept(), "budget {budget}");
        assert_eq!(cache.bytes(), 0, "budget {budget}");
        assert_same_files(&image, &want, &format!("budget {budget}"));
        let (image, rays) = traced(&job, &mut cache, Stale::Nothing);
        assert_eq!(rays.camera, 48 * 32 * 4, "budget {budget}: traced again");
        assert_same_files(&image, &want, &format!("budget {budget}, again"));
    }
}

#[test]
fn the_toon_vase_reshades_byte_for_byte_through_its_strokes() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let env = BuildEnv::unrestricted();
    let mut job = Job::from_recipe(&root.join("examples/vase/scene.toml"), env).unwrap();
    job.settings.width = 120;
    job.settings.height = 80;
    job.settings.spp = 4;
    let toon = root.join("graphs/toon.shade");
    job.shading = shading(&toon, &[]);
    let mut cache = TracedFrame::default();
    traced(&job, &mut cache, Stale::All);
    for threads in [1, 2] {
        job.settings.threads = Some(threads);
        job.shading = shading(&toon, &[("threshold", "0.3"), ("ink", "#402010")]);
        let (again, rays) = traced(&job, &mut cache, Stale::Nothing);
        assert_eq!(rays, RayCounts::default(), "{threads} threads");
        assert_same_files(&again, &fresh(&job), &format!("{threads} threads"));
    }
}

/// What the preview's last pass costs on the vase with `graphs/toon.shade` at 480x320 and the
/// scene's 9 spp on every core, each the median of 5 renders (frame set-up, BVH, strokes'
/// drawing and the tiles; no PNG): fresh, re-shaded after a parameter change, and after a
/// light change. `cargo test --release --test it -- --ignored --nocapture reshade::time`
#[test]
#[ignore]
fn time_a_reshade_against_a_fresh_render() {
    use std::time::Instant;
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let env = BuildEnv::unrestricted();
    let mut job = Job::from_recipe(&root.join("examples/vase/scene.toml"), env).unwrap();
    let toon = root.join("graphs/toon.shade");
    job.shading = shading(&toon, &[]);
    let median = |mut ms: Vec<f64>| {
        ms.sort_by(f64::total_cmp);
        ms[ms.len() / 2]
    };
    let time = |f: &mut dyn FnMut()| {
        let t = Instant::now();
        f();
        t.elapsed().as_secs_f64() * 1000.0
    };
    let fresh_ms = median((0..5).map(|_| time(&mut || drop(fresh(&job)))).collect());
    let mut cache = TracedFrame::default();
    let fill_ms = time(&mut || drop(traced(&job, &mut cache, Stale::All)));
    let thresholds = ["0.3", "0.5"];
    let params_ms = median(
        (0..5)
            .map(|i| {
                job.shading = shading(&toon, &[("threshold", thresholds[i % 2])]);
                time(&mut || drop(traced(&job, &mut cache, Stale::Nothing)))
            })
            .collect(),
    );
    let light_ms = median(
        (0..5)
            .map(|i| {
                let by = if i % 2 == 0 { 0.5 } else { -0.5 };
                move_light(&mut job, Vec3::new(by, 0.0, 0.0));
                time(&mut || drop(traced(&job, &mut cache, Stale::Lights)))
            })
            .collect(),
    );
    println!(
        "vase toon 480x320 9 spp: fresh {fresh_ms:.1} ms, filling {fill_ms:.1} ms, \
         re-shade after a parameter {params_ms:.1} ms, after a light {light_ms:.1} ms, \
         cache {:.1} MiB",
        cache.bytes() as f64 / (1 << 20) as f64
    );
}
