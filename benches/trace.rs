//! Ray-query throughput of `shadetree::trace` (and plain obvhs traversal for comparison).
//!
//! `cargo bench --bench trace --features compare` (the obvhs presets are comparison-only
//! code, see `Cargo.toml`) prints, per mesh: build time and bytes per triangle for each
//! variant, then Mrays/s (median of several repetitions) for primary (closest), shadow
//! (occluded, to a point light) and AO (occluded, 8 cosine rays per hit, length 10% of the
//! diagonal) rays. All variants trace the same pre-generated rays.

use std::path::Path;
use std::time::{Duration, Instant};

use glam::{Mat4, Vec2, Vec3, Vec3A};
use obvhs::bvh2::builder::build_bvh2_from_tris;
use obvhs::cwbvh::builder::build_cwbvh_from_tris;
use obvhs::ray::RayHit;
use obvhs::rt_triangle::RtTriangle;
use obvhs::triangle::Triangle;
use obvhs::BvhBuildParams;
use rayon::prelude::*;
use shadetree::trace::{cosine_hemisphere, hash_rand};
use shadetree::trace::{offset_origin, Accel, BuildPreset, Isa, Ray};

const RES: u32 = 1024;
const TILE: u32 = 8;
const CHUNK: usize = 4096;
const REPS: usize = 5;
const AO_RAYS: u32 = 8;

struct Mesh {
    name: String,
    positions: Vec<Vec3>,
    triangles: Vec<[u32; 3]>,
}

/// A cube-sphere with `g x g` quads per face, radially displaced by a few octaves of waves.
fn bumpy_sphere(g: u32) -> Mesh {
    let mut positions = Vec::new();
    let mut triangles = Vec::new();
    let axes = [
        (Vec3::X, Vec3::Y, Vec3::Z),
        (-Vec3::X, Vec3::Z, Vec3::Y),
        (Vec3::Y, Vec3::Z, Vec3::X),
        (-Vec3::Y, Vec3::X, Vec3::Z),
        (Vec3::Z, Vec3::X, Vec3::Y),
        (-Vec3::Z, Vec3::Y, Vec3::X),
    ];
    for (n, a, b) in axes {
        let base = positions.len() as u32;
        for j in 0..=g {
            for i in 0..=g {
                let (s, t) = (
                    2.0 * i as f32 / g as f32 - 1.0,
                    2.0 * j as f32 / g as f32 - 1.0,
                );
                let d = (n + a * s + b * t).normalize();
                let bump = 0.06 * (13.0 * d.x).sin() * (11.0 * d.y).sin()
                    + 0.03 * (29.0 * d.z + 3.0 * d.x).sin()
                    + 0.01 * (71.0 * d.y).sin() * (67.0 * d.z).cos();
                positions.push(d * (1.0 + bump));
            }
        }
        for j in 0..g {
            for i in 0..g {
                let v = base + j * (g + 1) + i;
                triangles.push([v, v + 1, v + g + 2]);
                triangles.push([v, v + g + 2, v + g + 1]);
            }
        }
    }
    Mesh {
        name: format!("bumpy sphere ({} tris)", triangles.len()),
        positions,
        triangles,
    }
}

/// All triangle primitives of the default scene (or all scenes), flattened with node transforms.
fn load_gltf(path: &Path) -> Result<Mesh, gltf::Error> {
    let (doc, buffers, _) = gltf::import(path)?;
    let mut mesh = Mesh {
        name: String::new(),
        positions: Vec::new(),
        triangles: Vec::new(),
    };
    fn visit(node: gltf::Node, parent: Mat4, buffers: &[gltf::buffer::Data], mesh: &mut Mesh) {
        let world = parent * Mat4::from_cols_array_2d(&node.transform().matrix());
        if let Some(m) = node.mesh() {
            for prim in m.primitives() {
                if prim.mode() != gltf::mesh::Mode::Triangles {
                    continue;
                }
                let reader = prim.reader(|b| buffers.get(b.index()).map(|d| &d.0[..]));
                let Some(pos) = reader.read_positions() else {
                    continue;
                };
                let base = mesh.positions.len() as u32;
                mesh.positions
                    .extend(pos.map(|p| world.transform_point3(Vec3::from(p))));
                let count = mesh.positions.len() as u32 - base;
                let idx: Vec<u32> = match reader.read_indices() {
                    Some(i) => i.into_u32().collect(),
                    None => (0..count).collect(),
                };
                mesh.triangles.extend(
                    idx.chunks_exact(3)
                        .map(|c| [base + c[0], base + c[1], base + c[2]]),
                );
            }
        }
        for child in node.children() {
            visit(child, world, buffers, mesh);
        }
    }
    let scene = doc.default_scene().or_else(|| doc.scenes().next());
    if let Some(scene) = scene {
        for node in scene.nodes() {
            visit(node, Mat4::IDENTITY, &buffers, &mut mesh);
        }
    }
    mesh.name = format!(
        "{} ({} tris)",
        path.file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default(),
        mesh.triangles.len()
    );
    Ok(mesh)
}

/// A tracer under test: closest hit (t, original triangle) and occlusion.
trait Tracer: Sync {
    fn closest(&self, ray: &Ray) -> Option<(f32, u32)>;
    fn occluded(&self, ray: &Ray) -> bool;
}

impl Tracer for Accel {
    fn closest(&self, ray: &Ray) -> Option<(f32, u32)> {
        Accel::closest(self, ray).map(|h| (h.t, h.triangle))
    }
    fn occluded(&self, ray: &Ray) -> bool {
        Accel::occluded(self, ray)
    }
}

fn obvhs_ray(r: &Ray) -> obvhs::ray::Ray {
    obvhs::ray::Ray::new(r.origin.into(), r.dir.into(), r.tmin, r.tmax)
}

/// Plain obvhs: its own traversal, `RtTriangle`s reordered into primitive_indices order.
struct ObvhsBvh2 {
    bvh: obvhs::bvh2::Bvh2,
    tris: Vec<RtTriangle>,
}

impl Tracer for ObvhsBvh2 {
    fn closest(&self, ray: &Ray) -> Option<(f32, u32)> {
        let mut hit = RayHit::none();
        self.bvh
            .ray_traverse(obvhs_ray(ray), &mut hit, |r, id| self.tris[id].intersect(r))
            .then(|| (hit.t, self.bvh.primitive_indices[hit.primitive_id as usize]))
    }
    fn occluded(&self, ray: &Ray) -> bool {
        !self
            .bvh
            .ray_traverse_miss(obvhs_ray(ray), |r, id| self.tris[id].intersect(r))
    }
}

struct ObvhsCwbvh {
    bvh: obvhs::cwbvh::CwBvh,
    tris: Vec<RtTriangle>,
}

impl Tracer for ObvhsCwbvh {
    fn closest(&self, ray: &Ray) -> Option<(f32, u32)> {
        let mut hit = RayHit::none();
        self.bvh
            .ray_traverse(obvhs_ray(ray), &mut hit, |r, id| self.tris[id].intersect(r))
            .then(|| (hit.t, self.bvh.primitive_indices[hit.primitive_id as usize]))
    }
    fn occluded(&self, ray: &Ray) -> bool {
        !self
            .bvh
            .ray_traverse_miss(obvhs_ray(ray), |r, id| self.tris[id].intersect(r))
    }
}

/// Rays per second as the median of wall-clock repetitions, plus the same count divided by
/// the CPU time our threads actually got (per thread): on a shared 2-core machine other
/// processes steal wall time but not CPU time, so the second figure is the stable one.
#[derive(Clone, Copy)]
struct Rate {
    wall: f64,
    cpu: Option<f64>,
}

impl std::fmt::Display for Rate {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.cpu {
            Some(cpu) => write!(f, "{:.1} ({:.1})", self.wall, cpu),
            None => write!(f, "{:.1} (-)", self.wall),
        }
    }
}

/// CPU nanoseconds consumed so far by all threads of this process (Linux schedstat).
fn process_cpu_ns() -> Option<u64> {
    let mut total = 0;
    for task in std::fs::read_dir("/proc/self/task").ok()? {
        let stat = std::fs::read_to_string(task.ok()?.path().join("schedstat")).ok()?;
        total += stat.split_whitespace().next()?.parse::<u64>().ok()?;
    }
    Some(total)
}

/// Runs `f` REPS times over `rays` rays.
fn measure(rays: usize, mut f: impl FnMut()) -> Rate {
    let mut wall = Vec::new();
    let mut cpu = Vec::new();
    for _ in 0..REPS {
        let before = process_cpu_ns();
        let (_, d) = time(&mut f);
        wall.push(rays as f64 / d.as_secs_f64() / 1e6);
        if let (Some(a), Some(b)) = (before, process_cpu_ns()) {
            let per_thread_s = (b - a) as f64 * 1e-9 / rayon::current_num_threads() as f64;
            cpu.push(rays as f64 / per_thread_s / 1e6);
        }
    }
    Rate {
        wall: median(wall),
        cpu: (cpu.len() == REPS).then(|| median(cpu)),
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

fn time<R>(f: impl FnOnce() -> R) -> (R, Duration) {
    let start = Instant::now();
    let r = f();
    (r, start.elapsed())
}

/// Camera rays in 8x8 tiles (tile-major order), so every 4096-ray chunk is a coherent patch.
fn primary_rays(lo: Vec3, hi: Vec3, tiled: bool) -> Vec<Ray> {
    let center = (lo + hi) * 0.5;
    let radius = (hi - lo).length() * 0.5;
    let eye = center + Vec3::new(0.35, 0.45, 1.0).normalize() * radius * 2.6;
    let forward = (center - eye).normalize();
    let right = forward.cross(Vec3::Y).normalize();
    let up = right.cross(forward);
    let half = (40f32.to_radians() * 0.5).tan();
    let ray = |x: u32, y: u32| {
        let sx = ((x as f32 + 0.5) / RES as f32 * 2.0 - 1.0) * half;
        let sy = (1.0 - (y as f32 + 0.5) / RES as f32 * 2.0) * half;
        Ray::new(eye, (forward + right * sx + up * sy).normalize())
    };
    let mut rays = Vec::with_capacity((RES * RES) as usize);
    if tiled {
        for ty in (0..RES).step_by(TILE as usize) {
            for tx in (0..RES).step_by(TILE as usize) {
                for y in ty..ty + TILE {
                    for x in tx..tx + TILE {
                        rays.push(ray(x, y));
                    }
                }
            }
        }
    } else {
        for y in 0..RES {
            for x in 0..RES {
                rays.push(ray(x, y));
            }
        }
    }
    rays
}

fn geometric_normal(mesh: &Mesh, tri: u32) -> Vec3 {
    let [a, b, c] = mesh.triangles[tri as usize].map(|i| mesh.positions[i as usize]);
    (b - a).cross(c - a).normalize_or_zero()
}

/// Shadow and AO rays from the hits of `primary`.
fn secondary_rays(
    mesh: &Mesh,
    primary: &[Ray],
    hits: &[Option<(f32, u32)>],
    light: Vec3,
    ao_len: f32,
) -> (Vec<Ray>, Vec<Ray>) {
    let mut shadow = Vec::new();
    let mut ao = Vec::new();
    for (i, (ray, hit)) in primary.iter().zip(hits).enumerate() {
        let Some((t, tri)) = *hit else { continue };
        let mut n = geometric_normal(mesh, tri);
        if n.dot(ray.dir) > 0.0 {
            n = -n;
        }
        let p = offset_origin(ray.at(t), n);
        shadow.push(Ray {
            origin: p,
            dir: light - p,
            tmin: 0.0,
            tmax: 1.0,
        });
        for s in 0..AO_RAYS {
            let u = Vec2::new(hash_rand(i as u32, s, 0, 1), hash_rand(i as u32, s, 1, 1));
            ao.push(Ray {
                origin: p,
                dir: cosine_hemisphere(n, u),
                tmin: 0.0,
                tmax: ao_len,
            });
        }
    }
    (shadow, ao)
}

/// Tracing `rays` with rayon over 4096-ray chunks.
fn mrays_closest(t: &dyn Tracer, rays: &[Ray]) -> Rate {
    let mut out = vec![None; rays.len()];
    measure(rays.len(), || {
        out.par_chunks_mut(CHUNK)
            .zip(rays.par_chunks(CHUNK))
            .for_each(|(o, r)| r.iter().zip(o).for_each(|(r, o)| *o = t.closest(r)))
    })
}

fn mrays_occluded(t: &dyn Tracer, rays: &[Ray]) -> (Rate, usize) {
    let mut blocked = 0;
    let rate = measure(rays.len(), || {
        blocked = rays
            .par_chunks(CHUNK)
            .map(|c| c.iter().filter(|r| t.occluded(r)).count())
            .sum::<usize>();
    });
    (rate, blocked)
}

fn build_median<R>(mut f: impl FnMut() -> R) -> (R, f64) {
    let mut times = Vec::new();
    let mut last = None;
    for _ in 0..3 {
        let (r, d) = time(&mut f);
        times.push(d.as_secs_f64() * 1e3);
        last = Some(r);
    }
    (last.expect("three builds"), median(times))
}

fn bench_mesh(mesh: &Mesh) {
    println!("\n## {}\n", mesh.name);
    let n = mesh.triangles.len() as f64;
    let obvhs_tris: Vec<Triangle> = mesh
        .triangles
        .iter()
        .map(|t| {
            let [v0, v1, v2] = t.map(|i| Vec3A::from(mesh.positions[i as usize]));
            Triangle { v0, v1, v2 }
        })
        .collect();

    let mut variants: Vec<(String, Box<dyn Tracer>, f64, f64)> = Vec::new();
    for preset in BuildPreset::ALL {
        let (accel, ms) =
            build_median(|| Accel::build_with(&mesh.positions, &mesh.triangles, preset));
        let bytes = accel.memory_bytes() as f64 / n;
        if preset == BuildPreset::default() {
            // The default tree once more per instruction set the CPU has (its own row uses
            // the best one).
            for isa in Isa::available() {
                let mut on = accel.clone();
                on.set_isa(isa);
                variants.push((format!("shadetree {}", isa.name()), Box::new(on), ms, bytes));
            }
        }
        variants.push((format!("shadetree {preset:?}"), Box::new(accel), ms, bytes));
    }
    for (name, params) in [
        ("medium", BvhBuildParams::medium_build()),
        ("slow", BvhBuildParams::slow_build()),
    ] {
        let (bvh, ms) =
            build_median(|| build_bvh2_from_tris(&obvhs_tris, params, &mut Duration::default()));
        let tris: Vec<RtTriangle> = bvh
            .primitive_indices
            .iter()
            .map(|&i| RtTriangle::from(&obvhs_tris[i as usize]))
            .collect();
        let bytes = (bvh.nodes.len() * size_of::<obvhs::bvh2::node::Bvh2Node>()
            + tris.len() * (64 + 4)) as f64
            / n;
        variants.push((
            format!("obvhs BVH2 {name}"),
            Box::new(ObvhsBvh2 { bvh, tris }),
            ms,
            bytes,
        ));
        let (bvh, ms) =
            build_median(|| build_cwbvh_from_tris(&obvhs_tris, params, &mut Duration::default()));
        let tris: Vec<RtTriangle> = bvh
            .primitive_indices
            .iter()
            .map(|&i| RtTriangle::from(&obvhs_tris[i as usize]))
            .collect();
        let bytes = (bvh.nodes.len() * size_of::<obvhs::cwbvh::node::CwBvhNode>()
            + tris.len() * (64 + 4)) as f64
            / n;
        variants.push((
            format!("obvhs CWBVH {name}"),
            Box::new(ObvhsCwbvh { bvh, tris }),
            ms,
            bytes,
        ));
    }

    // Same rays for everyone, derived from the reference tracer's primary hits.
    let Some((lo, hi)) = accel_bounds(mesh) else {
        println!("(no valid triangles)");
        return;
    };
    let diag = (hi - lo).length();
    let light = (lo + hi) * 0.5 + Vec3::new(-0.6, 1.0, 0.7).normalize() * diag;
    let tiled = primary_rays(lo, hi, true);
    let scan = primary_rays(lo, hi, false);
    let reference = &variants
        .iter()
        .find(|v| v.0 == "shadetree Medium")
        .expect("the default preset is benchmarked")
        .1;
    let mut hits = vec![None; tiled.len()];
    hits.par_chunks_mut(CHUNK)
        .zip(tiled.par_chunks(CHUNK))
        .for_each(|(o, r)| r.iter().zip(o).for_each(|(r, o)| *o = reference.closest(r)));
    let (shadow, ao) = secondary_rays(mesh, &tiled, &hits, light, 0.1 * diag);
    println!(
        "{} primary rays ({:.0}% hit), {} shadow, {} AO rays; rayon threads: {}\n",
        tiled.len(),
        100.0 * shadow.len() as f64 / tiled.len() as f64,
        shadow.len(),
        ao.len(),
        rayon::current_num_threads()
    );
    println!("| variant | build ms | bytes/tri | primary tiled | primary scanline | shadow | AO | shadowed % | AO blocked % |");
    println!("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |");
    // TRACE_BENCH_FILTER=substring limits the rows (handy while iterating on one variant).
    let filter = std::env::var("TRACE_BENCH_FILTER").unwrap_or_default();
    for (name, tracer, ms, bytes) in variants.iter().filter(|v| v.0.contains(&filter)) {
        let p_tiled = mrays_closest(tracer.as_ref(), &tiled);
        let p_scan = mrays_closest(tracer.as_ref(), &scan);
        let (s, sb) = mrays_occluded(tracer.as_ref(), &shadow);
        let (a, ab) = mrays_occluded(tracer.as_ref(), &ao);
        println!(
            "| {name} | {ms:.1} | {bytes:.0} | {p_tiled} | {p_scan} | {s} | {a} | {:.1} | {:.1} |",
            100.0 * sb as f64 / shadow.len().max(1) as f64,
            100.0 * ab as f64 / ao.len().max(1) as f64
        );
    }
}

fn accel_bounds(mesh: &Mesh) -> Option<(Vec3, Vec3)> {
    Accel::build_with(&mesh.positions, &mesh.triangles, BuildPreset::Fastest).bounds()
}

fn main() {
    println!("# shadetree::trace benchmark: {RES}x{RES} camera, Mrays/s: median of {REPS} wall-clock runs (rate per CPU-second per thread)");
    bench_mesh(&bumpy_sphere(129));
    // The repo sits beside `shared/` (CI, /work/main); helper worktrees sit one level deeper.
    let file = "gltf/TransmissionTest/glTF-Binary/TransmissionTest.glb";
    let found = ["/../shared/assets/", "/../../shared/assets/"]
        .iter()
        .map(|dir| Path::new(env!("CARGO_MANIFEST_DIR")).join(format!(".{dir}{file}")))
        .find(|p| p.exists());
    match found {
        None => println!("\nskipping TransmissionTest: ../shared/assets absent"),
        Some(path) => match load_gltf(&path) {
            Ok(mesh) => bench_mesh(&mesh),
            Err(e) => println!("\nskipping TransmissionTest: {}: {e}", path.display()),
        },
    }
}
