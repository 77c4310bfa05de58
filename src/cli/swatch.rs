//! `shadetree swatch FILE.shade -o OUT.png`: the shader on a sphere over a ground plane with
//! a key light, like Maya's material swatch.
//!
//! A graph meant for another surface names it in its doc comment with a line
//! `swatch: NAME`: `sphere` (the default) or `flower` (the open `canna` flower of
//! `gen flower`, whose uv layout the O'Keeffe graph's petal edges, veins and throat read).

use std::path::Path;

use glam::{Mat4, Vec3, Vec4};

use super::flags::env_for;
use super::render::{apply_flags, RenderArgs};
use crate::graph::Loaded;
use crate::io::Reads;
use crate::job::Job;
use crate::nodes::BuildEnv;
use crate::render::{load_graph, RenderSettings, Shading};
use crate::scene::procedural::flower::{self, FlowerSpec, Style};
use crate::scene::{procedural, Material, Scene};
use crate::scene::{CameraChoice, Light, LightKind, SceneLight};

/// The surface a swatch shows its graph on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Surface {
    /// A unit sphere resting on the ground.
    #[default]
    Sphere,
    /// The open `canna` flower of `gen flower` above the ground.
    Flower,
}

impl Surface {
    /// The surface a graph's doc comment names in a `swatch: NAME` line, or why not.
    pub fn of_doc(doc: &[String]) -> Result<Surface, String> {
        let Some(name) = doc
            .iter()
            .find_map(|line| line.trim().strip_prefix("swatch:").map(str::trim))
        else {
            return Ok(Surface::Sphere);
        };
        match name {
            "sphere" => Ok(Surface::Sphere),
            "flower" => Ok(Surface::Flower),
            other => Err(format!(
                "the doc comment asks for the swatch surface `{other}`: give sphere or flower"
            )),
        }
    }
}

/// The doc comment of the loaded graph's shader (a preset's: its graph's), one line each.
pub fn graph_doc(l: &Loaded) -> Vec<String> {
    let file = l.files.first().and_then(|f| l.lib.sources.find(f));
    file.and_then(|f| l.lib.shaders(f).find(|s| s.name.name == l.graph.name))
        .map(|s| s.doc.iter().map(|d| d.trim().to_string()).collect())
        .unwrap_or_default()
}

/// The surface the graph at `path` names for its swatch (a graph that does not load: the
/// sphere; its errors are the render's to report).
fn surface_of(path: &Path, env: &BuildEnv) -> Result<Surface, String> {
    match crate::graph::load(path, None, crate::graph::Sets::default(), env) {
        Ok(l) => Surface::of_doc(&graph_doc(&l)),
        Err(_) => Ok(Surface::Sphere),
    }
}

/// The swatch scene: `surface` over a ground plane, grey materials.
pub fn swatch_scene_on(surface: Surface) -> Scene {
    let mut scene = Scene::new();
    scene.add_material(Material::new("swatch", Vec4::new(0.8, 0.8, 0.8, 1.0)));
    scene.add_material(Material::new("ground", Vec4::new(0.6, 0.6, 0.6, 1.0)));
    match surface {
        Surface::Sphere => {
            let _ = scene.add_object(
                "sphere",
                procedural::uv_sphere(1.0, 64, 32),
                Mat4::from_translation(Vec3::new(0.0, 1.0, 0.0)),
                Some("swatch"),
            );
        }
        Surface::Flower => {
            let spec = FlowerSpec::new(5, 2, 24, 1.0)
                .expect("the swatch flower's spec is in range")
                .with_style(Style::Canna);
            let lift = Mat4::from_translation(Vec3::new(0.0, 0.35, 0.0));
            for (name, s) in [
                ("petals", flower::petals(&spec, 1.0)),
                ("heart", flower::heart(&spec)),
            ] {
                let _ = scene.add_object(name, s.into_primitive(), lift, Some("swatch"));
            }
        }
    }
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
        crate::cli::colour::eprint_error(
            "swatch takes its graph as the FILE argument; --graph is not used here",
        );
        return 2;
    }
    if args.camera.is_some() {
        crate::cli::colour::eprint_error(
            "the swatch scene has no cameras of its own; --camera is not used here",
        );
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
            crate::cli::colour::eprint_error(&e.to_string());
            return 1;
        }
    };
    let surface = match surface_of(graph, &env) {
        Ok(s) => s,
        Err(e) => {
            crate::cli::colour::eprint_error(&format!("{}: {e}", graph.display()));
            return 1;
        }
    };
    let mut job = swatch_job_on(program, 256, surface);
    job.reads = reads;
    if let Err(e) = apply_flags(&mut job, args) {
        return e.exit();
    }
    super::frames::run(&job, args, "swatch")
}

/// The swatch render of `program` on the sphere (the preview's tests render it).
#[cfg(test)]
pub fn swatch_job(program: crate::eval::Program, size: u32) -> Job {
    swatch_job_on(program, size, Surface::Sphere)
}

/// The swatch render of `program` on `surface`: `size` pixels square, 4 samples, a key
/// light; the flower is seen from above, into its throat.
pub fn swatch_job_on(program: crate::eval::Program, size: u32, surface: Surface) -> Job {
    let settings = RenderSettings {
        width: size,
        height: size,
        spp: 4,
        background: Some(Vec3::splat(0.18)),
        ..RenderSettings::default()
    };
    let mut job = Job::new(swatch_scene_on(surface), Shading::single(program), settings);
    let (position, look_at) = match surface {
        Surface::Sphere => (Vec3::new(0.0, 1.6, 4.2), Vec3::new(0.0, 0.9, 0.0)),
        Surface::Flower => (Vec3::new(0.0, 3.4, 2.3), Vec3::new(0.0, 0.4, 0.0)),
    };
    job.camera = CameraChoice::LookAt {
        position,
        look_at,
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

#[cfg(test)]
mod tests {
    use super::Surface;

    fn doc(lines: &[&str]) -> Vec<String> {
        lines.iter().map(|l| l.to_string()).collect()
    }

    #[test]
    fn the_doc_comment_names_the_swatch_surface() {
        assert_eq!(
            Surface::of_doc(&doc(&["A toon shader."])),
            Ok(Surface::Sphere)
        );
        assert_eq!(
            Surface::of_doc(&doc(&["Petals.", "swatch: flower"])),
            Ok(Surface::Flower)
        );
        assert_eq!(
            Surface::of_doc(&doc(&[" swatch:  sphere "])),
            Ok(Surface::Sphere)
        );
        assert_eq!(
            Surface::of_doc(&doc(&["swatch: teapot"])),
            Err(
                "the doc comment asks for the swatch surface `teapot`: give sphere or flower"
                    .into()
            )
        );
    }
}
