//! Setting a frame up for rendering: BVH, camera, lights, textures and the graph of every
//! object. Surface reconstruction is `surface.rs`, ray shading `hit.rs`, the tile loop
//! `tiles.rs`; none of it needs the shading context but those two.

use std::sync::Arc;

use glam::Vec3;

use crate::eval::{Service, ServiceSet};
use crate::scene::{Camera, Frame, Material};
use crate::texture::TextureCache;
use crate::trace::Accel;
use crate::types::Type;

use super::camera::RasterCamera;
use super::lights::SceneLight;
use super::reshade::{RayCounts, RayTotals};
use super::settings::RenderSettings;
use super::shading::{beauty_output, Shading};
use super::strokes::{FrameStrokes, Setup};
use super::textures::MaterialTextures;
use super::RenderError;

/// How a frame is seen: the camera, the lights and the settings.
pub struct View<'c> {
    pub camera: &'c Camera,
    pub lights: Vec<SceneLight>,
    pub settings: RenderSettings,
}

/// A frame ready to render. Plain data shared by `&` across the worker threads.
pub struct Renderer<'a> {
    pub(crate) frame: Frame,
    pub(crate) accel: Arc<Accel>,
    pub(crate) camera: RasterCamera,
    pub(crate) lights: Vec<SceneLight>,
    pub(crate) shading: &'a Shading,
    pub(crate) settings: RenderSettings,
    pub(crate) spp: u32,
    pub(super) object_program: Vec<usize>,
    pub(super) textures: MaterialTextures,
    /// Per program: its beauty output, and for each output its layer index.
    pub(super) beauty: Vec<Option<usize>>,
    pub(super) layer_of: Vec<Vec<usize>>,
    pub(super) layers: Vec<(String, Type)>,
    pub(super) outline_anywhere: bool,
    /// Per object: its graph asks for the normal map, its material has one and the frame
    /// has tangents (only then does a hit pay for the lookup).
    pub(super) normal_mapped: Vec<bool>,
    pub(super) ao_radius: f32,
    /// The rays traced so far, by kind.
    pub(super) rays: RayTotals,
    /// The frame's strokes, when a graph draws any.
    pub strokes: Option<FrameStrokes>,
    /// Things that were ignored (unreadable textures), one line each.
    pub warnings: Vec<String>,
}

impl<'a> Renderer<'a> {
    /// Builds the BVH over `frame` and binds every object to its graph.
    pub fn new(
        frame: Frame,
        materials: &[Material],
        camera: &Camera,
        lights: Vec<SceneLight>,
        shading: &'a Shading,
        settings: RenderSettings,
        cache: &TextureCache,
    ) -> Result<Renderer<'a>, RenderError> {
        let accel = Arc::new(Accel::build(&frame.positions, &frame.triangles));
        let view = View {
            camera,
            lights,
            settings,
        };
        Renderer::with_accel(frame, accel, materials, view, shading, cache)
    }

    /// Like [`Renderer::new`], with a BVH already built (or refitted) over `frame`'s
    /// triangles.
    pub fn with_accel(
        frame: Frame,
        accel: Arc<Accel>,
        materials: &[Material],
        view: View<'_>,
        shading: &'a Shading,
        cache: &TextureCache,
    ) -> Result<Renderer<'a>, RenderError> {
        let View {
            camera,
            lights,
            settings,
        } = view;
        if settings.width == 0 || settings.height == 0 {
            return Err(RenderError::Settings(format!(
                "image size {}x{} is empty",
                settings.width, settings.height
            )));
        }
        if let Some(w) = settings.window {
            if w.area() == 0 || !w.inside(settings.width, settings.height) {
                return Err(RenderError::Settings(format!(
                    "window {w} is empty or outside the {}x{} frame",
                    settings.width, settings.height
                )));
            }
        }
        if settings.threads == Some(0) {
            return Err(RenderError::Settings("--threads must be at least 1".into()));
        }
        let mut warnings = Vec::new();
        let services = shading
            .programs()
            .iter()
            .fold(ServiceSet::default(), |s, p| s.union(p.services));
        let textures = MaterialTextures::load(materials, services, cache, &mut warnings);
        let object_program: Vec<usize> = frame
            .objects
            .iter()
            .map(|o| shading.program_for(o, materials))
            .collect();
        let layers = shading.layers();
        let layer_of = shading
            .programs()
            .iter()
            .map(|p| {
                p.outputs
                    .iter()
                    .map(|o| layers.iter().position(|(n, _)| *n == o.name).unwrap_or(0))
                    .collect()
            })
            .collect();
        let beauty = shading.programs().iter().map(beauty_output).collect();
        let outline_anywhere = shading
            .programs()
            .iter()
            .any(|p| p.services.contains(Service::Outline));
        let ao_radius = 0.1 * frame.bounds.sphere().1;
        let normal_mapped = frame
            .objects
            .iter()
            .zip(&object_program)
            .map(|(o, &p)| {
                !frame.tangents.is_empty()
                    && textures.has_normal_map(o.material)
                    && shading.program(p).services.contains(Service::NormalMap)
            })
            .collect();
        let camera = RasterCamera::new(camera, settings.width, settings.height);
        let strokes = FrameStrokes::draw(&Setup {
            frame: &frame,
            accel: &accel,
            camera: &camera,
            lights: &lights,
            programs: object_program.iter().map(|&p| shading.program(p)).collect(),
        });
        Ok(Renderer {
            camera,
            strokes,
            spp: settings.effective_spp(),
            frame,
            accel,
            lights,
            shading,
            settings,
            object_program,
            textures,
            beauty,
            layer_of,
            layers,
            outline_anywhere,
            normal_mapped,
            ao_radius,
            rays: RayTotals::default(),
            warnings,
        })
    }

    /// The rays its renders traced so far, by kind.
    pub fn rays(&self) -> RayCounts {
        self.rays.counts()
    }

    pub(crate) fn background(&self) -> Vec3 {
        self.settings.background.unwrap_or(Vec3::ZERO)
    }
}
