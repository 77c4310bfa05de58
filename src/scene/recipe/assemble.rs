//! From a parsed recipe file to a [`Recipe`]: procedural objects into the scene, lights,
//! camera, graphs and tracks, every name checked with its position in the file.

use std::path::{Path, PathBuf};

use glam::{Mat4, Vec2, Vec3, Vec4};

use super::closeup;
use super::error::{RecipeError, Source};
use super::schema::{
    Aim, CameraSpec, DepthmeshSpec, FlowerRecipe, Framing, LatheSpec, LightKindSpec, LightSpec,
    ObjectSpec, ProjectorSpec, RecipeFile, Sets, ShapeSpec, WaterSpec,
};
use super::target::{euler_degrees, track, Names};
use super::{Binding, GraphSpec, HeightImage, Recipe, Settings};
use crate::scene::procedural::flower::{self, FlowerSpec, Style};
use crate::scene::procedural::{Floater, Water, Wave};
use crate::scene::projector::{depth_mesh, DepthRange};
use crate::scene::{
    procedural, AreaLight, AreaShape, CameraChoice, CameraSelect, Light, LightKind, Material,
    Primitive, Scene, SceneLight, Transform,
};
use crate::scene::{DepthMap, Projector, Projectors};

/// The `[flower]` table's scene, made as `gen flower` makes it (the same bytes).
fn flower(f: &FlowerRecipe) -> Result<Scene, String> {
    let style = Style::parse(&f.style)?;
    let form = style.form();
    let petals = f.petals.unwrap_or(form.petals);
    let whorls = f.whorls.unwrap_or(form.whorls);
    let spec = FlowerSpec::new(petals, whorls, f.resolution, f.seconds)
        .map_err(|e| e.to_string())?
        .with_style(style);
    let name = format!("the generated {} flower", style.name());
    Scene::from_glb(Path::new(&name), &flower::glb::write(&spec)).map_err(|e| e.to_string())
}

pub(super) fn assemble(src: Source, images: HeightImage) -> Result<Recipe, RecipeError> {
    let spec: RecipeFile = toml::from_str(&src.text).map_err(|e| {
        let message = e.message().trim_end().to_string();
        let span = key_span(&src.text, e.span().unwrap_or(0..0), &message);
        src.error(span, message)
    })?;
    let dir = src.dir().to_path_buf();
    let rel = |p: &Path| dir.join(p);
    let mut scene = match (&spec.gltf, &spec.flower) {
        (Some(_), Some(f)) => {
            let message = "give `gltf` or `[flower]`, not both: the flower is the scene";
            return Err(src.error(f.span(), message));
        }
        (Some(g), None) => Scene::load(rel(g.get_ref()))?,
        (None, Some(f)) => flower(f.get_ref()).map_err(|e| src.error(f.span(), e))?,
        (None, None) => Scene::new(),
    };
    materials(&spec, &mut scene, &src)?;
    let projectors = projectors(&spec, &src, images)?;
    let shapes = Shapes {
        rel: &rel,
        images,
        projectors: &projectors,
    };
    let water = objects(&spec, &mut scene, &shapes, &src)?;
    let graphs = graphs(&spec, &rel, &src)?;
    let lights = spec
        .light
        .iter()
        .map(|l| {
            let (span, l) = (l.span(), l.get_ref());
            light(l).map_err(|p| src.error(span, format!("light '{}': {p}", l.name)))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let mut camera = camera(spec.camera.as_ref(), &src)?;
    let names = Names {
        lights: &lights,
        camera: &camera,
        scene: &scene,
        graphs: &graphs,
    };
    let mut tracks = spec
        .animate
        .iter()
        .map(|a| track(a, &names, &src))
        .collect::<Result<Vec<_>, _>>()?;
    let track_spans = spec.animate.iter().map(|a| a.target.span()).collect();
    if let Some(fill) = closeup_fill(spec.camera.as_ref(), &camera, &src)? {
        // The recipe's own frame; a square one when it does not give both sides.
        let aspect = match (spec.width, spec.height) {
            (Some(w), Some(h)) if h > 0 => w as f32 / h as f32,
            _ => 1.0,
        };
        closeup::apply(&scene, &mut camera, &mut tracks, fill, aspect);
    }
    Ok(Recipe {
        settings: Settings {
            width: spec.width,
            height: spec.height,
            spp: spec.spp,
            seed: spec.seed,
            depth: spec.depth,
            background: spec.background,
            aovs: spec
                .aov
                .iter()
                .map(|a| (a.get_ref().clone(), a.span()))
                .collect(),
        },
        frames: spec.animation.frames.map(|[a, b]| (a, b)),
        fps: spec.animation.fps,
        output: spec.output.map(|p| rel(&p)),
        exr: spec.exr.map(|p| rel(&p)),
        scene,
        graphs,
        lights,
        camera,
        tracks,
        track_spans,
        water,
        projectors,
        source: src,
    })
}

/// The recipe's `[[projector]]`s, each checked where it is written.
fn projectors(
    spec: &RecipeFile,
    src: &Source,
    images: HeightImage,
) -> Result<Projectors, RecipeError> {
    let mut list: Vec<Projector> = Vec::new();
    for p in &spec.projector {
        let (span, p) = (p.span(), p.get_ref());
        if list.iter().any(|q| q.name == p.name) {
            return Err(src.error(span, format!("projector '{}' is defined twice", p.name)));
        }
        let mut made = Projector::look_at(
            &p.name,
            Vec3::from(p.position),
            Vec3::from(p.look_at),
            Vec3::from(p.up.unwrap_or([0.0, 1.0, 0.0])),
            p.fov.unwrap_or(40.0),
            p.aspect,
        )
        .map_err(|e| src.error(span.clone(), format!("projector '{}': {e}", p.name)))?;
        if let Some(image) = &p.depth {
            let map = depth_map(p, &src.dir().join(image), images)
                .map_err(|e| src.error(span, format!("projector '{}': {e}", p.name)))?;
            made.depth = Some(std::sync::Arc::new(map));
        }
        list.push(made);
    }
    Ok(Projectors {
        recipe: src.file.clone(),
        list,
    })
}

/// The depth image a projector saw its paintings' scene as.
fn depth_map(p: &ProjectorSpec, path: &Path, images: HeightImage) -> Result<DepthMap, String> {
    let range = DepthRange {
        near: p.near.unwrap_or(1.0),
        far: p.far.unwrap_or(10.0),
        discontinuity: 0.0,
    };
    if !(range.near > 0.0 && range.far > 0.0 && range.near.is_finite() && range.far.is_finite()) {
        return Err("`near` and `far` must be positive distances".into());
    }
    let tolerance = p.tolerance.unwrap_or(0.05);
    if !(tolerance >= 0.0 && tolerance.is_finite()) {
        return Err(format!(
            "`tolerance` is {tolerance}; give a fraction of the distance, e.g. 0.05"
        ));
    }
    let (greys, w, h) = images(path)?;
    DepthMap::from_greys(&greys, w, h, range, tolerance).ok_or_else(|| {
        format!(
            "`{}` has no pixels or a grey that is not a number",
            path.display()
        )
    })
}

/// What building a shape may need besides its own fields.
struct Shapes<'a> {
    rel: &'a dyn Fn(&Path) -> PathBuf,
    images: HeightImage<'a>,
    projectors: &'a Projectors,
}

fn materials(spec: &RecipeFile, scene: &mut Scene, src: &Source) -> Result<(), RecipeError> {
    for m in &spec.material {
        let (span, m) = (m.span(), m.get_ref());
        let c = m.base_color.get_ref();
        if c.len() != 3 && c.len() != 4 {
            let at = if m.base_color.span().is_empty() {
                span
            } else {
                m.base_color.span()
            };
            return Err(src.error(
                at,
                format!("material '{}': base_color takes 3 or 4 numbers", m.name),
            ));
        }
        let a = c.get(3).copied().unwrap_or(1.0);
        scene.add_material(Material::new(&m.name, Vec4::new(c[0], c[1], c[2], a)));
    }
    Ok(())
}

/// Adds the recipe's objects; returns the water surfaces among them (mesh index, waves, the
/// objects floating on each).
fn objects(
    spec: &RecipeFile,
    scene: &mut Scene,
    shapes: &Shapes,
    src: &Source,
) -> Result<Vec<(u32, Water)>, RecipeError> {
    let mut water = Vec::new();
    // Per water: its object name, for `float_on`.
    let mut water_names = Vec::new();
    let eye = spec
        .camera
        .as_ref()
        .and_then(|c| c.get_ref().position)
        .map(Vec3::from);
    let mut nodes = Vec::with_capacity(spec.object.len());
    for (i, o) in spec.object.iter().enumerate() {
        let (span, o) = (o.span(), o.get_ref());
        let name = o.name.clone().unwrap_or_else(|| format!("object_{i}"));
        let bad = |p: String| src.error(span.clone(), format!("object '{name}': {p}"));
        let waves = match &o.shape {
            ShapeSpec::Water(w) => Some(water_of(w).map_err(bad)?),
            _ => None,
        };
        let prim = match &waves {
            Some(w) => w.primitive(0.0),
            None => primitive(&o.shape, shapes).map_err(bad)?,
        };
        let material = o.material.as_ref();
        let node = scene
            .add_object(
                &name,
                prim,
                Mat4::IDENTITY,
                material.map(|m| m.get_ref().as_str()),
            )
            .map_err(|e| {
                let at = material.map_or(span.clone(), |m| m.span());
                src.error(at, format!("object '{name}': {e}"))
            })?;
        nodes.push(node);
        // Kept as translation/rotation/scale so tracks can key each part.
        let node = &mut scene.nodes[node as usize];
        node.transform = object_transform(o);
        if let Some(mut w) = waves {
            w.placement = object_matrix(o);
            w.eye = eye.map(|e| w.placement.inverse().transform_point3(e));
            water.push((node.mesh.unwrap_or(0), w));
            water_names.push(name);
        }
    }
    for (o, &node) in spec.object.iter().zip(&nodes) {
        let (span, o) = (o.span(), o.get_ref());
        let Some(on) = &o.float_on else { continue };
        let Some(k) = water_names.iter().position(|n| n == on.get_ref()) else {
            let waters = if water_names.is_empty() {
                "the recipe has no `shape = \"water\"` object".to_string()
            } else {
                format!("its water objects are {}", water_names.join(", "))
            };
            return Err(src.error(
                on.span(),
                format!(
                    "`float_on = \"{}\"`: no water object of that name; {waters}",
                    on.get_ref()
                ),
            ));
        };
        let tilt = o.float_tilt.unwrap_or(1.0);
        if !tilt.is_finite() {
            return Err(src.error(span, "`float_tilt` must be a finite number".to_string()));
        }
        water[k].1.floaters.push(Floater {
            node,
            translation: Vec3::from(o.translate.unwrap_or([0.0; 3])),
            rotation: euler_degrees(Vec3::from(o.rotate.unwrap_or([0.0; 3]))),
            tilt,
        });
    }
    Ok(water)
}

/// The object's placement as a matrix (what [`object_transform`] composes to).
fn object_matrix(o: &ObjectSpec) -> Mat4 {
    Mat4::from_scale_rotation_translation(
        Vec3::from(o.scale.unwrap_or([1.0; 3])),
        euler_degrees(Vec3::from(o.rotate.unwrap_or([0.0; 3]))),
        Vec3::from(o.translate.unwrap_or([0.0; 3])),
    )
}

/// Errors of a field checked with its table (shapes, light types) come with the table's span;
/// an unknown field is pointed at where its key is written inside the table.
fn key_span(text: &str, span: std::ops::Range<usize>, message: &str) -> std::ops::Range<usize> {
    let Some(key) = message
        .strip_prefix("unknown field `")
        .and_then(|m| m.split('`').next())
    else {
        return span;
    };
    let end = text[span.end.min(text.len())..]
        .find("\n[")
        .map_or(text.len(), |i| span.end + i);
    let mut at = span.start.min(text.len());
    for line in text[at..end].split_inclusive('\n') {
        let trimmed = line.trim_start();
        if trimmed
            .strip_prefix(key)
            .is_some_and(|r| r.trim_start().starts_with('='))
        {
            let start = at + line.len() - trimmed.len();
            return start..start + key.len();
        }
        at += line.len();
    }
    span
}

/// The object's placement: scale, then XYZ Euler rotation (degrees), then translation.
fn object_transform(o: &ObjectSpec) -> Transform {
    Transform::Trs {
        translation: Vec3::from(o.translate.unwrap_or([0.0; 3])),
        rotation: euler_degrees(Vec3::from(o.rotate.unwrap_or([0.0; 3]))),
        scale: Vec3::from(o.scale.unwrap_or([1.0; 3])),
    }
}

fn water_of(w: &WaterSpec) -> Result<Water, String> {
    let factor = |v: Option<f32>, name: &str| match v {
        Some(x) if !x.is_finite() || x < 0.0 => {
            Err(format!("`{name}` must be a number of at least 0"))
        }
        v => Ok(v.unwrap_or(1.0)),
    };
    let (speed, amplitude) = (factor(w.speed, "speed")?, factor(w.amplitude, "amplitude")?);
    let scale = factor(w.wavelength, "wavelength")?;
    if scale == 0.0 {
        return Err("`wavelength` must be positive".into());
    }
    let smear = w.smear.unwrap_or(0.0);
    if !(0.0..=1.0).contains(&smear) {
        return Err("`smear` must be between 0 and 1".into());
    }
    let mut waves = Vec::with_capacity(w.waves.len());
    for (i, v) in w.waves.iter().enumerate() {
        let d = Vec2::from(v.direction);
        if v.wavelength.is_nan() || v.wavelength <= 0.0 || v.wavelength.is_infinite() {
            return Err(format!("wave {}: `wavelength` must be positive", i + 1));
        }
        if d.length_squared() == 0.0 || !d.is_finite() {
            return Err(format!("wave {}: `direction` is zero", i + 1));
        }
        waves.push(Wave {
            amplitude: v.amplitude * amplitude,
            wavelength: v.wavelength * scale,
            direction: d.normalize(),
            speed: v.speed * speed,
            phase: v.phase,
        });
    }
    let resolution = w.resolution.unwrap_or(64);
    if resolution == 0 {
        return Err("`resolution` must be at least 1".into());
    }
    procedural::check_budget("water", Some(resolution), None, None, 0)
        .map_err(|e| e.to_string())?;
    Ok(Water {
        smear,
        ..Water::new(Vec2::from(w.size.unwrap_or([4.0, 4.0])), resolution, waves)
    })
}

fn sets(sets: &Sets) -> Vec<(String, String)> {
    sets.iter().map(|(k, v)| (k.clone(), v.text())).collect()
}

fn graphs(
    spec: &RecipeFile,
    rel: &dyn Fn(&Path) -> PathBuf,
    src: &Source,
) -> Result<Vec<GraphSpec>, RecipeError> {
    let path = |g: &Option<PathBuf>| g.as_ref().map(|p| rel(p));
    let mut out = vec![GraphSpec {
        path: path(&spec.shading.graph),
        sets: sets(&spec.shading.set),
        binding: Binding::Default,
    }];
    for m in spec.material.iter().map(|m| m.get_ref()) {
        if m.graph.is_some() {
            out.push(GraphSpec {
                path: path(&m.graph),
                sets: sets(&m.set),
                binding: Binding::Material(m.name.clone()),
            });
        }
    }
    for a in &spec.shading.assign {
        let (span, a) = (a.span(), a.get_ref());
        let binding = match (&a.material, &a.object) {
            (Some(m), None) => Binding::Material(m.clone()),
            (None, Some(o)) => Binding::Object(o.clone()),
            _ => {
                return Err(src.error(
                    span,
                    "[[shading.assign]] needs exactly one of `material` or `object`",
                ))
            }
        };
        out.push(GraphSpec {
            path: path(&a.graph),
            sets: sets(&a.set),
            binding,
        });
    }
    Ok(out)
}

fn camera(
    spec: Option<&toml::Spanned<CameraSpec>>,
    src: &Source,
) -> Result<CameraChoice, RecipeError> {
    let Some(spec) = spec else {
        return Ok(CameraChoice::Scene(CameraSelect::Default));
    };
    Ok(match spec.get_ref().clone() {
        CameraSpec {
            name: Some(n),
            position: None,
            look_at: None,
            up: None,
            fov: None,
            frame: None,
            fill: None,
        } => CameraChoice::Scene(CameraSelect::Name(n)),
        CameraSpec { name: Some(_), .. } => {
            return Err(src.error(
                spec.span(),
                "[camera]: give either `name` or position/look_at/up/fov",
            ))
        }
        CameraSpec {
            position: None,
            look_at: None,
            ..
        } => CameraChoice::Scene(CameraSelect::Default),
        c => CameraChoice::LookAt {
            position: Vec3::from(c.position.unwrap_or([0.0, 0.0, 5.0])),
            look_at: Vec3::from(c.look_at.unwrap_or([0.0; 3])),
            up: Vec3::from(c.up.unwrap_or([0.0, 1.0, 0.0])),
            fov: c.fov.unwrap_or(40.0),
        },
    })
}

/// The `fill` of a `frame = "closeup"` camera (checked), `None` for any other framing.
fn closeup_fill(
    spec: Option<&toml::Spanned<CameraSpec>>,
    camera: &CameraChoice,
    src: &Source,
) -> Result<Option<f32>, RecipeError> {
    let Some(spec) = spec else {
        return Ok(None);
    };
    let c = spec.get_ref();
    if c.frame != Some(Framing::Closeup) {
        if c.fill.is_some() {
            return Err(src.error(
                spec.span(),
                "[camera]: `fill` is the overflow of a close-up: add frame = \"closeup\"",
            ));
        }
        return Ok(None);
    }
    if !matches!(camera, CameraChoice::LookAt { .. }) {
        return Err(src.error(
            spec.span(),
            "[camera]: frame = \"closeup\" moves a look-at camera: give position and look_at",
        ));
    }
    let fill = c.fill.unwrap_or(closeup::DEFAULT_FILL);
    if !closeup::FILL_RANGE.contains(&fill) {
        return Err(src.error(
            spec.span(),
            format!(
                "[camera]: fill = {fill}: give {} to {} frames",
                closeup::FILL_RANGE.start(),
                closeup::FILL_RANGE.end()
            ),
        ));
    }
    Ok(Some(fill))
}

/// A light's unit direction: `direction`, else from `position` towards `look_at`, else down.
fn aim(
    position: Vec3,
    direction: Option<[f32; 3]>,
    look_at: Option<[f32; 3]>,
) -> Result<Vec3, String> {
    let d = match (direction, look_at) {
        (Some(d), _) => Vec3::from(d),
        (None, Some(t)) => Vec3::from(t) - position,
        (None, None) => -Vec3::Y,
    };
    if d.length_squared() == 0.0 || !d.is_finite() {
        return Err("direction is zero".into());
    }
    Ok(d.normalize_or(-Vec3::Y))
}

fn light(l: &LightSpec) -> Result<SceneLight, String> {
    let punctual = |kind| {
        SceneLight::Punctual(Light {
            name: l.name.clone(),
            kind,
            color: Vec3::from(l.color),
            intensity: l.intensity,
            range: None,
        })
    };
    let area = |center: [f32; 3], normal, shape, samples| {
        SceneLight::Area(AreaLight {
            name: l.name.clone(),
            center: Vec3::from(center),
            normal,
            shape,
            color: Vec3::from(l.color),
            intensity: l.intensity,
            samples,
        })
    };
    Ok(match &l.kind {
        LightKindSpec::Directional(Aim {
            position,
            direction,
            look_at,
        }) => {
            let p = Vec3::from(position.unwrap_or([0.0; 3]));
            punctual(LightKind::Directional {
                dir: aim(p, *direction, *look_at)?,
            })
        }
        LightKindSpec::Point(p) => punctual(LightKind::Point {
            pos: Vec3::from(p.position),
        }),
        LightKindSpec::Spot(s) => {
            let pos = Vec3::from(s.position);
            let dir = aim(pos, s.direction, s.look_at)?;
            let outer = s.outer.unwrap_or(45.0).to_radians();
            let inner = s.inner.unwrap_or(0.0).to_radians();
            if inner >= outer || inner.is_nan() || outer.is_nan() {
                return Err("spot `inner` must be below `outer` (degrees)".into());
            }
            punctual(LightKind::Spot {
                pos,
                dir,
                inner,
                outer,
            })
        }
        LightKindSpec::Rect(r) => {
            let normal = aim(Vec3::from(r.position), r.direction, r.look_at)?;
            let size = Vec2::from(r.size.unwrap_or([1.0, 1.0]));
            area(r.position, normal, AreaShape::Rect { size }, r.samples)
        }
        LightKindSpec::Disk(d) => {
            let normal = aim(Vec3::from(d.position), d.direction, d.look_at)?;
            let radius = d.radius.unwrap_or(0.5);
            area(d.position, normal, AreaShape::Disk { radius }, d.samples)
        }
    })
}

/// Profile points per span: 1 for a polyline, `profile_segments` (default 16) when smooth.
fn lathe_spans(l: &LatheSpec) -> Result<u32, String> {
    match (l.smooth.unwrap_or(true), l.profile_segments) {
        (_, Some(0)) => Err("`profile_segments` must be at least 1".into()),
        (false, _) => Ok(1),
        (true, k) => Ok(k.unwrap_or(16)),
    }
}

/// How many profile points the lathe is built from, for the budget (before any is made).
fn lathe_points(l: &LatheSpec) -> Result<usize, String> {
    let n = l.profile.len();
    if n < 3 {
        return Ok(n);
    }
    let points = (n as u64 - 1) * u64::from(lathe_spans(l)?) + 1;
    Ok(usize::try_from(points).unwrap_or(usize::MAX))
}

fn primitive(shape: &ShapeSpec, shapes: &Shapes) -> Result<Primitive, String> {
    let (rel, images) = (shapes.rel, shapes.images);
    let budget = |kind, sub, seg, rings, points| {
        procedural::check_budget(kind, sub, seg, rings, points).map_err(|e| e.to_string())
    };
    match shape {
        ShapeSpec::Plane(p) => budget("plane", p.subdivisions, None, None, 0)?,
        ShapeSpec::Sphere(s) => budget("sphere", None, s.segments, s.rings, 0)?,
        ShapeSpec::Lathe(l) => budget("lathe", None, l.segments, None, lathe_points(l)?)?,
        _ => {}
    }
    Ok(match shape {
        ShapeSpec::Plane(p) => {
            procedural::plane(p.size.map_or(2.0, |s| s.get()), p.subdivisions.unwrap_or(1))
        }
        ShapeSpec::Box(b) => procedural::cuboid(Vec3::from(b.size.unwrap_or([1.0; 3]))),
        ShapeSpec::Sphere(s) => procedural::uv_sphere(
            s.radius.unwrap_or(0.5),
            s.segments.unwrap_or(48),
            s.rings.unwrap_or(24),
        ),
        ShapeSpec::Lathe(l) => {
            if l.profile.len() < 2 {
                return Err("a lathe profile needs at least 2 points".into());
            }
            let pts: Vec<Vec2> = l.profile.iter().map(|&[r, y]| Vec2::new(r, y)).collect();
            let pts = procedural::smooth_profile(&pts, lathe_spans(l)?);
            procedural::lathe(&pts, l.segments.unwrap_or(64))
        }
        ShapeSpec::Heightfield(h) => {
            let path = rel(&h.image);
            let (heights, w, hh) = images(&path)?;
            let triangles = crate::budget::grid_triangles(w as u64 - 1, hh as u64 - 1);
            let what = format!(
                "a heightfield of {triangles} triangles from `{}`",
                path.display()
            );
            crate::budget::check(crate::budget::Limit::Triangles, triangles, what)
                .map_err(|e| e.to_string())?;
            let s = h.size.unwrap_or([2.0, 2.0]);
            procedural::height_field(&heights, w, hh, Vec2::from(s), h.depth.unwrap_or(0.2))
                .ok_or_else(|| format!("`{}` is too small for a height field", path.display()))?
        }
        ShapeSpec::Water(w) => water_of(w)?.primitive(0.0),
        ShapeSpec::Depthmesh(d) => depthmesh(d, shapes)?,
    })
}

/// A depth image through a named projector; the projector is looked up before the image is
/// read, and the triangle budget checked before any vertex is made.
fn depthmesh(d: &DepthmeshSpec, shapes: &Shapes) -> Result<Primitive, String> {
    let p = shapes.projectors.find(&d.projector).ok_or_else(|| {
        format!(
            "no projector '{}' in {}; projectors there: {}",
            d.projector,
            shapes.projectors.recipe.display(),
            crate::io::listing(shapes.projectors.list.iter().map(|p| p.name.as_str()))
        )
    })?;
    let range = DepthRange {
        near: d.near.unwrap_or(1.0),
        far: d.far.unwrap_or(10.0),
        discontinuity: d.discontinuity.unwrap_or(0.1),
    };
    if !(range.near > 0.0 && range.far > 0.0 && range.near.is_finite() && range.far.is_finite()) {
        return Err("`near` and `far` must be positive distances".into());
    }
    if range.discontinuity.is_nan() {
        return Err("`discontinuity` must be a number".into());
    }
    let path = (shapes.rel)(&d.image);
    let (greys, w, h) = (shapes.images)(&path)?;
    let triangles =
        crate::budget::grid_triangles(w.saturating_sub(1) as u64, h.saturating_sub(1) as u64);
    crate::budget::check(
        crate::budget::Limit::Triangles,
        triangles,
        format!("a depthmesh of {triangles} triangles"),
    )
    .map_err(|e| e.to_string())?;
    depth_mesh(&greys, w, h, p, range)
        .ok_or_else(|| format!("`{}` is too small for a depth mesh", path.display()))
}
