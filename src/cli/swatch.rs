//! `shadetree swatch FILE.shade -o OUT.png`: the shader on a sphere over a ground plane with
//! a key light, like Maya's material swatch.

use std::path::Path;

use glam::{Mat4, Vec3, Vec4};

use super::flags::env_for;
use super::render::{apply_flags, RenderArgs};
use crate::io::Reads;
use crate::job::Job;
use crate::render::{load_graph, RenderSettings, Shading};
use crate::scene::{procedural, Material, Scene};
use crate::scene::{CameraChoice, Light, LightKind, SceneLight};

/// The swatch scene: a unit sphere resting on a plane, grey materials.
pub fn swatch_scene() -> Scene {
    let mut scene = Scene::new();
    scene.add_material(Material::new("swatch", Vec4::new(0.8, 0.8, 0.8, 1.0)));
    scene.add_material(Material::new("ground", Vec4::new(0.6, 0.6, 0.6, 1.0)));
    let _ = scene.add_object(
        "sphere",
        procedural::uv_sphere(1.0, 64, 32),
        Mat4::from_translation(Vec3::new(0.0, 1.0, 0.0)),
        Some("swatch"),
    );
    let _ = scene.add_object(
        "ground",
        procedural::plane(40.0, 1),
        Mat4::IDENTITY,
        Some("ground"),
    );
    scene
}

pub fn run(graph: &Path, args: &RenderArgs) -> u8 {
    if args.graph.is_some() {
        eprintln!("error: swatch takes its graph as the FILE argument; --graph is not used here");
        return 2;
    }
    if args.camera.is_some() {
        eprintln!("error: the swatch scene has no cameras of its own; --camera is not used here");
        return 2;
    }
    let sets = match args.sets.pairs() {
        Ok(s) => s,
        Err(e) => return e.exit(),
    };
    // Started before the graph loads, so a swatch sequence's manifest digests it.
    let reads = Reads::start();
    let env = env_for(Some(graph), &args.paths.allow_path, graph);
    let program = match load_graph(Some(graph), &sets, Path::new("."), &env) {
        Ok(p) => p,
        Err(e) => {
            eprintln!("error: {e}");
            return 1;
        }
    };
    let mut job = swatch_job(program, 256);
    job.reads = reads;
    if let Err(e) = apply_flags(&mut job, args) {
        return e.exit();
    }
    super::frames::run(&job, args, "swatch")
}

/// The swatch render of `program`: `size` pixels square, 4 samples, a key light.
pub fn swatch_job(program: crate::eval::Program, size: u32) -> Job {
    let settings = RenderSettings {
        width: size,
        height: size,
        spp: 4,
        background: Some(Vec3::splat(0.18)),
        ..RenderSettings::default()
    };
    let mut job = Job::new(swatch_scene(), Shading::single(program), settings);
    job.camera = CameraChoice::LookAt {
        position: Vec3::new(0.0, 1.6, 4.2),
        look_at: Vec3::new(0.0, 0.9, 0.0),
        up: Vec3::Y,
        fov: 40.0,
    };
    job.lights = vec![SceneLight::Punctual(Light {
        name: "key".into(),
        kind: LightKind::Directional {
            dir: Vec3::new(-0.6, -1.0, -0.5).normalize_or(-Vec3::Y),
        },
        range: None,
        color: Vec3::ONE,
        intensity: 1.2,
    })];
    job
}
