//! The job runner: a [`Job`] is everything one render (or animation) needs, made from a recipe
//! (`scene::recipe` reads and assembles the file) or from a glTF plus flags, and rendered a
//! frame at a time.

use std::path::{Path, PathBuf};

use crate::nodes::BuildEnv;
use crate::scene::recipe::{apply_light_or_camera, Binding, Recipe, Track};
use crate::scene::{Camera, CameraChoice, CameraSelect, Frame, Scene, SceneLight};
use crate::texture::TextureCache;

use super::film::Image;
use super::renderer::{Aov, Renderer};
use super::settings::RenderSettings;
use super::shading::{load_graph, Shading};
use super::tiles::Progress;
use super::RenderError;

/// Everything one render (or animation) needs, from a recipe or from a glTF plus flags.
pub struct Job {
    pub scene: Scene,
    pub shading: Shading,
    pub settings: RenderSettings,
    pub camera: CameraChoice,
    /// Lights added on top of the scene's own.
    pub lights: Vec<SceneLight>,
    pub tracks: Vec<Track>,
    /// Inclusive frame range and frames per second (frame `f` is at time `f / fps`).
    pub frames: Option<(i64, i64)>,
    pub fps: f32,
    pub output: Option<PathBuf>,
    pub exr: Option<PathBuf>,
}

impl Job {
    /// A job rendering `scene` with `shading` and `settings` through the scene's camera.
    pub fn new(scene: Scene, shading: Shading, settings: RenderSettings) -> Job {
        Job {
            scene,
            shading,
            settings,
            camera: CameraChoice::Scene(CameraSelect::Default),
            lights: Vec::new(),
            tracks: Vec::new(),
            frames: None,
            fps: 24.0,
            output: None,
            exr: None,
        }
    }

    /// Loads a recipe file and everything it names.
    pub fn from_recipe(path: &Path, env: &BuildEnv) -> Result<Job, RenderError> {
        let recipe = Recipe::load(path)?;
        let dir = recipe.source.dir().to_path_buf();
        let mut shading: Option<Shading> = None;
        for g in &recipe.graphs {
            let program = load_graph(g.path.as_deref(), &g.sets, &dir, env)?;
            let Some(s) = shading.as_mut() else {
                shading = Some(Shading::single(program));
                continue;
            };
            let i = s.add(program);
            match &g.binding {
                Binding::Default => s.set_default(i),
                Binding::Material(m) => s.assign_material(m, i),
                Binding::Object(o) => s.assign_object(o, i),
            }
        }
        let shading = match shading {
            Some(s) => s,
            None => Shading::single(load_graph(None, &[], &dir, env)?),
        };
        let settings = settings(&recipe)?;
        Ok(Job {
            scene: recipe.scene,
            shading,
            settings,
            camera: recipe.camera,
            lights: recipe.lights,
            tracks: recipe.tracks,
            frames: recipe.frames,
            fps: recipe.fps.unwrap_or(24.0),
            output: recipe.output,
            exr: recipe.exr,
        })
    }

    /// Renders frame number `frame` at `time` seconds (scene animations at `time`, recipe
    /// tracks at `frame`), reporting tiles to `progress`. Returns the image and the
    /// renderer's warnings.
    pub fn render(
        &self,
        frame: f32,
        time: f32,
        cache: &TextureCache,
        progress: Progress<'_>,
    ) -> Result<(Image, Vec<String>), RenderError> {
        let f: Frame = self.scene.frame(time);
        let mut lights = self.lights.clone();
        let mut camera = self.camera.clone();
        for t in &self.tracks {
            apply_light_or_camera(&t.target, &t.at(frame), &mut lights, &mut camera);
        }
        let aspect = self.settings.width as f32 / self.settings.height.max(1) as f32;
        let cam = match &camera {
            CameraChoice::Scene(sel) => f.camera(sel, aspect)?,
            CameraChoice::LookAt {
                position,
                look_at,
                up,
                fov,
            } => Camera::look_at(*position, *look_at, *up, *fov),
        };
        let mut all: Vec<SceneLight> = if f.lights.is_empty() && !lights.is_empty() {
            Vec::new()
        } else {
            f.lights_or_default()
                .into_iter()
                .map(SceneLight::Punctual)
                .collect()
        };
        all.extend(lights);
        let mut settings = self.settings.clone();
        settings.frame_number = frame;
        let r = Renderer::new(
            f,
            &self.scene.materials,
            &cam,
            all,
            &self.shading,
            settings,
            cache,
        )?;
        let image = r.render_with(progress)?;
        Ok((image, r.warnings))
    }
}

/// The recipe's settings over the renderer's defaults.
fn settings(recipe: &Recipe) -> Result<RenderSettings, RenderError> {
    let given = &recipe.settings;
    let mut s = RenderSettings::default();
    s.width = given.width.unwrap_or(s.width);
    s.height = given.height.unwrap_or(s.height);
    s.spp = given.spp.unwrap_or(s.spp);
    s.seed = given.seed.unwrap_or(s.seed);
    s.max_depth = given.depth.unwrap_or(s.max_depth);
    s.background = given.background.map(glam::Vec3::from);
    for (a, span) in &given.aovs {
        let aov = Aov::from_name(a).ok_or_else(|| {
            recipe.source.error(
                span.clone(),
                format!("unknown aov `{a}`; known: depth, normal, objectid, luminance, shadow, ao"),
            )
        })?;
        s.aovs.push(aov);
    }
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn recipe_error(text: &str) -> String {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("r.toml");
        std::fs::write(&p, text).unwrap();
        Job::from_recipe(&p, BuildEnv::unrestricted())
            .err()
            .unwrap()
            .to_string()
    }

    #[test]
    fn unknown_keys_are_refused_with_their_name_and_position() {
        let e = recipe_error("width = 3\nwidht = 3\n");
        assert!(e.contains("widht") && e.contains("r.toml:2:1:"), "{e}");
    }

    #[test]
    fn a_field_of_another_shape_is_refused() {
        let e = recipe_error("[[object]]\nshape = \"box\"\nradius = 2\n");
        assert!(
            e.contains("r.toml:") && e.contains("unknown field `radius`"),
            "{e}"
        );
    }

    #[test]
    fn an_unknown_aov_is_refused_where_it_is_written() {
        let e = recipe_error("aov = [\"depth\", \"dpeth\"]\n");
        assert!(
            e.contains("r.toml:1:17:") && e.contains("unknown aov `dpeth`"),
            "{e}"
        );
    }
}
