//! What a graph can ask about the point being shaded.
//!
//! Geometric quantities ([`Geom`]) are plain data filled per hit. Quantities that need rays
//! (luminance with shadows, ambient occlusion, reflections, outlines, the O'Keeffe border,
//! specular terms over the scene's lights) are *services*: the compiler records which ones a
//! graph uses ([`ServiceSet`]) so a render traces only those rays. A render backs the trait
//! with the tracer; tests and `shadetree eval` back it with given values ([`GivenContext`]).

use super::PixelMemo;
pub use crate::lines::Style;
pub use crate::math::SpecularModel;
use crate::types::{Type, Value};
use glam::{Mat4, Vec2, Vec3, Vec4};

/// A set of [`Service`]s, as a bit mask of one bit per entry of the `services!` table.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct ServiceSet([u32; SERVICE_WORDS]);

/// The words of a [`ServiceSet`]: as many as the table needs.
const SERVICE_WORDS: usize = Service::ALL.len().div_ceil(u32::BITS as usize);

// A service's bit is its discriminant: every variant must be its own index in `ALL`, and every
// index must fit the mask, or two services would share a bit.
const _: () = {
    let mut i = 0;
    while i < Service::ALL.len() {
        assert!(Service::ALL[i] as usize == i);
        i += 1;
    }
    assert!(Service::ALL.len() <= SERVICE_WORDS * u32::BITS as usize);
};

impl ServiceSet {
    fn bit(s: Service) -> (usize, u32) {
        let i = s as usize;
        (i / u32::BITS as usize, 1 << (i % u32::BITS as usize))
    }

    pub fn insert(&mut self, s: Service) {
        let (w, b) = Self::bit(s);
        self.0[w] |= b;
    }

    pub fn contains(self, s: Service) -> bool {
        let (w, b) = Self::bit(s);
        self.0[w] & b != 0
    }

    pub fn union(self, other: ServiceSet) -> ServiceSet {
        let mut u = self;
        for (a, b) in u.0.iter_mut().zip(other.0) {
            *a |= b;
        }
        u
    }

    pub fn iter(self) -> impl Iterator<Item = Service> {
        Service::ALL.into_iter().filter(move |s| self.contains(*s))
    }
}

/// Per-hit geometric quantities. World space unless named otherwise; camera space is Maya's
/// (camera at the origin looking down -Z, +Y up).
#[derive(Clone, Debug, PartialEq)]
pub struct Geom {
    /// Hit point.
    pub p: Vec3,
    /// Hit point in the object's own space (textures stick to moving objects).
    pub p_object: Vec3,
    /// Unit shading normal, face-forwarded towards the viewer.
    pub n: Vec3,
    /// Unit geometric normal, face-forwarded.
    pub ng: Vec3,
    /// Shading normal in object space.
    pub n_object: Vec3,
    /// Unit vector from the hit towards the eye.
    pub view: Vec3,
    /// `abs(dot(n, view))` (NODES.md §12).
    pub facing: f32,
    /// The ray hit the back face (the normals above were flipped).
    pub flipped: bool,
    /// Surface UV (Maya convention, bottom-left origin) and its per-pixel footprint.
    pub uv: Vec2,
    pub uv_footprint: Vec2,
    pub uv1: Vec2,
    /// Footprint of `uv1` (zero unless a material texture reads the second set).
    pub uv1_footprint: Vec2,
    /// World-space width of one pixel at the hit, for projected texture lookups.
    pub footprint: f32,
    /// Distance from the eye along the ray.
    pub depth: f32,
    pub world_to_camera: Mat4,
    /// Raster pixel centre, origin bottom-left (Maya `pixelCenter`).
    pub pixel: Vec2,
    pub time: f32,
    pub frame: f32,
    pub object_id: u32,
    /// Index of the hit triangle in the frame (for services that read the mesh around it).
    pub triangle: u32,
    /// Vertex colour (COLOR_0), white when the mesh has none.
    pub vertex_color: Vec4,
    /// The material's base colour factor times its texture, white when absent.
    pub base_color: Vec4,
}

impl Default for Geom {
    fn default() -> Geom {
        Geom {
            p: Vec3::ZERO,
            p_object: Vec3::ZERO,
            n: Vec3::Z,
            ng: Vec3::Z,
            n_object: Vec3::Z,
            view: Vec3::Z,
            facing: 1.0,
            flipped: false,
            uv: Vec2::ZERO,
            uv_footprint: Vec2::ZERO,
            uv1: Vec2::ZERO,
            uv1_footprint: Vec2::ZERO,
            footprint: 0.0,
            depth: 0.0,
            world_to_camera: Mat4::IDENTITY,
            pixel: Vec2::ZERO,
            time: 0.0,
            frame: 0.0,
            object_id: 0,
            triangle: 0,
            vertex_color: Vec4::ONE,
            base_color: Vec4::ONE,
        }
    }
}

/// Fetches a given value of a service from its register.
trait GivenValue: Copy {
    const TYPE: Type;
    fn from_register(r: Vec4) -> Self;
}

impl GivenValue for f32 {
    const TYPE: Type = Type::Float;
    fn from_register(r: Vec4) -> f32 {
        r.x
    }
}

impl GivenValue for Vec3 {
    const TYPE: Type = Type::Color;
    fn from_register(r: Vec4) -> Vec3 {
        r.truncate()
    }
}

/// Declares the ray-traced services from one table (see its one use below): the [`Service`]
/// enum and names, the [`ShadingContext`] methods, the [`Tracer`] methods the renderer
/// implements and the [`ServiceCache`] of a hit, the [`GivenContext`] field, default and `given`
/// key of each, and the test context [`Probe`].
///
/// Each entry says how its value is kept for a hit: `cached` asks the tracer once per hit and
/// argument list (the arguments are the key, so they must be `Copy + PartialEq`); `fresh` asks
/// it every time (a lookup as cheap as a cache, arguments that are references, or a cache of
/// another shape kept by the tracer itself).
macro_rules! services {
    (@slot cached ($($argty:ty),*) $ty:ty) => {
        std::cell::Cell<Option<(($($argty,)*), $ty)>>
    };
    (@slot fresh ($($argty:ty),*) $ty:ty) => {
        ()
    };
    (@ask cached $slot:expr, $trace:expr, ($($arg:ident),*)) => {{
        let key = ($($arg,)*);
        let slot = &$slot;
        match slot.get() {
            Some((k, v)) if k == key => v,
            _ => {
                let v = $trace;
                slot.set(Some((key, v)));
                v
            }
        }
    }};
    (@ask fresh $slot:expr, $trace:expr, ($($arg:ident),*)) => {
        $trace
    };
    (
        services {$(
            $(#[$doc:meta])*
            $variant:ident: fn $name:ident($($arg:ident: $argty:ty),*) -> $ty:ty,
                traced by $trace:ident, $keep:ident,
                given $default:expr, $given_doc:literal,
                probe $probe:expr;
        )*}
        geometry [$($geom_key:tt)*]
    ) => {
        /// A ray-traced shading quantity.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum Service {
            $($variant,)*
        }

        impl Service {
            pub const ALL: [Service; [$(Service::$variant),*].len()] = [$(Service::$variant),*];

            /// The service's name: its context method, its `given` key and its AOV name.
            pub fn name(self) -> &'static str {
                match self {
                    $(Service::$variant => stringify!($name),)*
                }
            }
        }

        /// The interface between a compiled graph and whoever shades: the tracer or given
        /// values.
        ///
        /// Conventions: every "layer" parameter is 1 where its effect applies (`shadow` =
        /// fraction in shadow, `ao` = fraction occluded, `outline` = on a line), except
        /// `border`, which is the visibility of the eye light (1 = fully visible, NODES.md
        /// §15).
        pub trait ShadingContext {
            fn geom(&self) -> &Geom;
            /// Where a lookup node shares its value among the camera samples of a pixel, with
            /// the pixel's key; `None` outside a render's camera samples (each call computes).
            fn pixel_memo(&self) -> Option<(&PixelMemo, u32)> {
                None
            }
            $($(#[$doc])* fn $name(&self, $($arg: $argty),*) -> $ty;)*
        }

        /// What the renderer computes for each service, uncached. Every `Tracer` is a
        /// [`ShadingContext`]: a `cached` service asks its `trace_` method once per argument
        /// list and keeps the value in the tracer's [`ServiceCache`] (one per hit); a `fresh`
        /// one asks every time.
        pub trait Tracer {
            fn geom(&self) -> &Geom;
            /// The values this hit's `cached` services have traced.
            fn cache(&self) -> &ServiceCache;
            /// As [`ShadingContext::pixel_memo`].
            fn pixel_memo(&self) -> Option<(&PixelMemo, u32)> {
                None
            }
            $($(#[$doc])* fn $trace(&self, $($arg: $argty),*) -> $ty;)*
        }

        /// The values of a hit's `cached` services, keyed by their arguments (a graph that asks
        /// `ao(8, 1.0)` twice traces once). A `fresh` service's slot is `()`.
        #[derive(Default)]
        #[allow(dead_code)]
        pub struct ServiceCache {
            $($name: services!(@slot $keep ($($argty),*) $ty),)*
        }

        impl<T: Tracer> ShadingContext for T {
            fn geom(&self) -> &Geom {
                Tracer::geom(self)
            }
            fn pixel_memo(&self) -> Option<(&PixelMemo, u32)> {
                Tracer::pixel_memo(self)
            }
            $(fn $name(&self, $($arg: $argty),*) -> $ty {
                services!(@ask $keep Tracer::cache(self).$name,
                    Tracer::$trace(self, $($arg),*), ($($arg),*))
            })*
        }

        /// A context of fixed values: `given luminance = 0.3` in a test, `--given` on the CLI.
        #[derive(Clone, Debug)]
        pub struct GivenContext {
            pub geom: Geom,
            $(pub $name: $ty,)*
        }

        impl Default for GivenContext {
            fn default() -> GivenContext {
                GivenContext {
                    geom: Geom::default(),
                    $($name: $default,)*
                }
            }
        }

        /// The names a `given` may set, their types and what they mean; the one list the
        /// checker, the CLI's `--given` and its help read.
        pub const GIVEN_KEYS: &[(&str, Type, &str)] = &[
            $((stringify!($name), <$ty as GivenValue>::TYPE, $given_doc),)*
            $($geom_key)*
        ];

        impl GivenContext {
            /// Sets the given value of the service called `name`; false if there is none.
            fn set_service(&mut self, name: &str, r: Vec4) -> bool {
                match name {
                    $(stringify!($name) => self.$name = GivenValue::from_register(r),)*
                    _ => return false,
                }
                true
            }
        }

        impl ShadingContext for GivenContext {
            fn geom(&self) -> &Geom {
                &self.geom
            }
            $(fn $name(&self, $(_: $argty),*) -> $ty {
                self.$name
            })*
        }

        /// A context whose services echo their parameters (each entry's `probe`), so node tests
        /// see what a node asked for.
        #[cfg(test)]
        pub struct Probe(pub Geom);

        #[cfg(test)]
        impl ShadingContext for Probe {
            fn geom(&self) -> &Geom {
                &self.0
            }
            $(fn $name(&self, $($arg: $argty),*) -> $ty {
                $probe
            })*
        }
    };
}

// The one table of ray-traced services. A new service is one entry here, the `trace_` method
// the compiler then asks the renderer's `Tracer` for (`render/context.rs`), and its node file.
services! {
    services {
        /// Maya surfaceLuminance: `lumMaya` of the incident light, unclamped (NODES.md §11).
        /// `light = None` sums every light.
        Luminance: fn luminance(shadows: bool, light: Option<u32>) -> f32,
            traced by trace_luminance, fresh,
            given 0.0, "surface luminance of the lights (0 dark .. 1 lit, may exceed 1)",
            probe 10.0 * light.map_or(-1.0, |l| l as f32) + f32::from(u8::from(shadows));
        /// Fraction of the light(s) blocked at the hit (0 lit, 1 in full shadow).
        Shadow: fn shadow(light: Option<u32>) -> f32,
            traced by trace_shadow, fresh,
            given 0.0, "fraction in shadow (0 lit, 1 fully shadowed)",
            probe light.map_or(-1.0, |l| l as f32);
        /// Fraction of the hemisphere occluded within `radius` (cosine-weighted).
        Ao: fn ao(samples: u32, radius: f32) -> f32,
            traced by trace_ao, cached,
            given 0.0, "ambient occlusion (0 open, 1 occluded)",
            probe samples as f32 + radius;
        /// Colour of the mirror-reflected hit, shaded by its own graph: its output called
        /// `output` (`None`: its beauty, the first colour output).
        Reflect: fn reflect(output: Option<&str>) -> Vec3,
            traced by trace_reflect, fresh,
            given Vec3::ZERO, "colour seen in the mirror direction",
            probe output.map_or(Vec3::new(1.0, 2.0, 3.0), |o| Vec3::new(o.len() as f32, 0.0, 0.0));
        /// 1 on a silhouette, crease or object-boundary line of `width` pixels, else 0.
        Outline: fn outline(width: f32) -> f32,
            traced by trace_outline, cached,
            given 0.0, "1 on an outline, 0 elsewhere",
            probe width;
        /// Ink coverage (0..1) of the strokes `style` draws at the pixel: the frame's lines as
        /// the camera sees them, or, inside a reflection, as the mirror shows them.
        Strokes: fn strokes(style: &Style) -> f32,
            traced by trace_strokes, fresh,
            given 0.0, "stroke coverage (0 paper, 1 ink)",
            probe style.width;
        /// Visibility of a disk light of `radius` at the eye (NODES.md §15).
        Border: fn border(radius: f32, samples: u32) -> f32,
            traced by trace_border, cached,
            given 1.0, "visibility of the eye light (1 visible)",
            probe samples as f32 + radius;
        /// Strongest specular term over the lights (NODES.md §13), in [0, 1].
        Specular: fn specular(model: SpecularModel, exponent: f32) -> f32,
            traced by trace_specular, fresh,
            given 0.0, "specular term (0..1)",
            // phong 0, blinnphong 100, blinn 200, plus the exponent
            probe exponent + match model {
                SpecularModel::Phong => 0.0,
                SpecularModel::BlinnPhong => 100.0,
                SpecularModel::Blinn => 200.0,
            };
        /// The material's normal-mapped shading normal (world, face-forwarded). A graph that
        /// uses it is shaded with that normal everywhere (`luminance`, `normal`, ...).
        NormalMap: fn normalmap() -> Vec3,
            traced by trace_normalmap, fresh,
            given Vec3::Z, "normal-mapped shading normal (world)",
            probe Vec3::new(0.0, 0.6, 0.8);
        /// The material's occlusion texture: `1 + strength * (red - 1)`, 1 without one.
        Occlusion: fn occlusion() -> f32,
            traced by trace_occlusion, fresh,
            given 1.0, "material occlusion (1 open, 0 occluded)",
            probe 0.25;
        /// The material's emissive factor times its emissive texture.
        Emissive: fn emissive() -> Vec3,
            traced by trace_emissive, fresh,
            given Vec3::ZERO, "material emissive colour",
            probe Vec3::new(4.0, 5.0, 6.0);
        /// The material's metallic factor times its metallic-roughness texture's blue.
        Metallic: fn metallic() -> f32,
            traced by trace_metallic, fresh,
            given 1.0, "material metalness (0 dielectric, 1 metal)",
            probe 0.5;
        /// The material's roughness factor times its metallic-roughness texture's green.
        Roughness: fn roughness() -> f32,
            traced by trace_roughness, fresh,
            given 1.0, "material roughness (0 smooth, 1 rough)",
            probe 0.75;
        /// Unit direction towards the lights, each weighted by its brightness at the hit
        /// (unshadowed): world space, or (`object`) its part along the surface carried into
        /// the object's own space, so a direction field sticks to a moving object.
        LightDir: fn lightdir(object: bool) -> Vec3,
            traced by trace_lightdir, cached,
            given Vec3::Y, "unit direction towards the lights",
            probe if object { Vec3::X } else { Vec3::Y };
        /// 1 where nothing blocks the segment from the hit to world point `from` (a
        /// projector's eye) and the hit faces it, else 0.
        Seen: fn seen(from: Vec3) -> f32,
            traced by trace_seen, cached,
            given 1.0, "1 where a projector sees the hit, 0 where it is hidden",
            probe from.x + 10.0 * from.y + 100.0 * from.z;
    }
    geometry [
    ("facing", Type::Float, "facing ratio abs(N.V)"),
    ("uv", Type::Vec2, "surface uv (bottom-left origin)"),
    ("uv1", Type::Vec2, "second uv set"),
    ("normal", Type::Vec3, "world shading normal"),
    ("position", Type::Vec3, "world hit point"),
    ("pobject", Type::Vec3, "object-space hit point"),
    ("nobject", Type::Vec3, "object-space normal"),
    ("view", Type::Vec3, "unit vector towards the eye"),
    ("depth", Type::Float, "distance from the eye"),
    ("time", Type::Float, "time in seconds"),
    ("frame", Type::Float, "frame number"),
    ("pixel", Type::Vec2, "pixel centre, bottom-left origin"),
    ("objectid", Type::Int, "object index"),
    ("vertexcolor", Type::Color, "vertex colour"),
    ("basecolor", Type::Color, "material base colour"),
    ]
}

impl GivenContext {
    /// Sets a named value; the error says what went wrong in the user's words.
    pub fn set(&mut self, name: &str, value: &Value) -> Result<(), String> {
        let Some(&(_, ty, _)) = GIVEN_KEYS.iter().find(|k| k.0 == name) else {
            return Err(format!("`{name}` is not a context value"));
        };
        let v = value
            .coerce(ty)
            .ok_or_else(|| format!("`{name}` takes a {ty}, not a {}", value.ty()))?;
        let r = v.to_register().expect("given keys are runtime types");
        if self.set_service(name, r) {
            return Ok(());
        }
        let g = &mut self.geom;
        match name {
            "facing" => g.facing = r.x,
            "uv" => g.uv = Vec2::new(r.x, r.y),
            "uv1" => g.uv1 = Vec2::new(r.x, r.y),
            "normal" => g.n = r.truncate(),
            "position" => g.p = r.truncate(),
            "pobject" => g.p_object = r.truncate(),
            "nobject" => g.n_object = r.truncate(),
            "view" => g.view = r.truncate(),
            "depth" => g.depth = r.x,
            "time" => g.time = r.x,
            "frame" => g.frame = r.x,
            "pixel" => g.pixel = Vec2::new(r.x, r.y),
            "objectid" => g.object_id = r.x.max(0.0) as u32,
            "vertexcolor" => g.vertex_color = r.truncate().extend(1.0),
            "basecolor" => g.base_color = r.truncate().extend(1.0),
            _ => unreachable!("every GIVEN_KEYS entry is matched"),
        }
        Ok(())
    }
}
