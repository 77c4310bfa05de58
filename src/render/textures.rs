//! Material textures (base colour, normal, occlusion, emissive, metallic-roughness), loaded
//! once per render (files through the shared [`TextureCache`], embedded images decoded from
//! their bytes), each with its uv set and `KHR_texture_transform`.

use std::path::Path;
use std::sync::Arc;

use glam::{Mat3, Vec2, Vec3, Vec4};

use crate::eval::{Service, ServiceSet};
use crate::scene::{ImageSource, Material, TextureRef, Wrap as SceneWrap};
use crate::texture::{srgb_to_linear, ColorSpace, Filter, Texture, TextureCache, Wrap};

/// Decodes an encoded PNG/JPEG image (sRGB colour, linear alpha) into a mip-mapped texture.
pub fn texture_from_encoded(bytes: &[u8]) -> Result<Texture, String> {
    decode(bytes, ColorSpace::Srgb)
}

/// Decodes an encoded image; `Linear` keeps the 8-bit values as they are (data textures).
fn decode(bytes: &[u8], cs: ColorSpace) -> Result<Texture, String> {
    crate::texture::check_encoded(bytes, Path::new("embedded image")).map_err(|e| e.to_string())?;
    let img = image::load_from_memory(bytes).map_err(|e| e.to_string())?;
    let rgba = img.to_rgba8();
    let (w, h) = rgba.dimensions();
    let colour = |x: u8| match cs {
        ColorSpace::Linear => x as f32 / 255.0,
        _ => srgb_to_linear(x as f32 / 255.0),
    };
    let texels = rgba
        .pixels()
        .map(|p| {
            let [r, g, b, a] = p.0;
            [colour(r), colour(g), colour(b), a as f32 / 255.0]
        })
        .collect();
    Texture::from_rgba_f32(w, h, texels).map_err(|e| e.to_string())
}

/// The material slots a texture can fill.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Slot {
    BaseColor,
    Normal,
    Occlusion,
    Emissive,
    MetallicRoughness,
}

impl Slot {
    const ALL: [Slot; 5] = [
        Slot::BaseColor,
        Slot::Normal,
        Slot::Occlusion,
        Slot::Emissive,
        Slot::MetallicRoughness,
    ];

    fn of(self, m: &Material) -> Option<&TextureRef> {
        match self {
            Slot::BaseColor => m.base_color_texture.as_ref(),
            Slot::Normal => m.normal_texture.as_ref(),
            Slot::Occlusion => m.occlusion_texture.as_ref(),
            Slot::Emissive => m.emissive_texture.as_ref(),
            Slot::MetallicRoughness => m.metallic_roughness_texture.as_ref(),
        }
    }

    /// Whether a render whose graphs use `services` reads this slot: base colour always (it
    /// is the hit's `baseColor`), the others only for the nodes that read them, so a look
    /// that ignores them never decodes their images.
    fn wanted(self, services: ServiceSet) -> bool {
        match self {
            Slot::BaseColor => true,
            Slot::Normal => services.contains(Service::NormalMap),
            Slot::Occlusion => services.contains(Service::Occlusion),
            Slot::Emissive => services.contains(Service::Emissive),
            Slot::MetallicRoughness => {
                services.contains(Service::Metallic) || services.contains(Service::Roughness)
            }
        }
    }

    /// Colour textures are sRGB (glTF: base colour and emissive); the rest hold data.
    fn color_space(self) -> ColorSpace {
        match self {
            Slot::BaseColor | Slot::Emissive => ColorSpace::Srgb,
            _ => ColorSpace::Linear,
        }
    }

    fn name(self) -> &'static str {
        match self {
            Slot::BaseColor => "base colour",
            Slot::Normal => "normal",
            Slot::Occlusion => "occlusion",
            Slot::Emissive => "emissive",
            Slot::MetallicRoughness => "metallic-roughness",
        }
    }
}

struct Bound {
    texture: Arc<Texture>,
    wrap: [Wrap; 2],
    tex_coord: u32,
    /// `KHR_texture_transform` in bottom-left uv (`None`: identity, nothing to compute).
    transform: Option<Mat3>,
}

impl Bound {
    fn sample(&self, uvs: &Uvs) -> Vec4 {
        let (mut uv, mut footprint) = if self.tex_coord == 1 {
            (uvs.uv1, uvs.footprint1)
        } else {
            (uvs.uv0, uvs.footprint0)
        };
        if let Some(m) = self.transform {
            uv = m.transform_point2(uv);
            // Each transformed axis changes by at most |m| times the per-axis footprint.
            let (a, b) = (m.x_axis.truncate().abs(), m.y_axis.truncate().abs());
            footprint = a * footprint.x + b * footprint.y;
        }
        self.texture
            .sample(uv, footprint, Filter::Trilinear, self.wrap)
            .unwrap_or(Vec4::ONE)
    }
}

/// Both uv sets at a hit with their per-pixel footprints.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Uvs {
    pub uv0: Vec2,
    pub footprint0: Vec2,
    pub uv1: Vec2,
    pub footprint1: Vec2,
}

/// The material inputs of every material of a scene: factors and bound textures.
pub struct MaterialTextures {
    materials: Vec<Material>,
    /// Per material, per [`Slot`] (in `Slot::ALL` order).
    bound: Vec<[Option<Bound>; 5]>,
    /// Per material: some bound texture reads the second uv set.
    uv1: Vec<bool>,
}

fn wrap(w: SceneWrap) -> Wrap {
    match w {
        SceneWrap::Repeat => Wrap::Periodic,
        SceneWrap::ClampToEdge => Wrap::Clamp,
        SceneWrap::MirroredRepeat => Wrap::Mirror,
    }
}

fn bind(t: &TextureRef, slot: Slot, cache: &TextureCache) -> Result<Bound, String> {
    let texture = match &t.image {
        ImageSource::File(path) => cache
            .get(path, slot.color_space())
            .map_err(|e| e.to_string())?,
        ImageSource::Embedded { bytes, .. } => Arc::new(decode(bytes, slot.color_space())?),
    };
    Ok(Bound {
        texture,
        wrap: [wrap(t.wrap_s), wrap(t.wrap_t)],
        tex_coord: t.tex_coord,
        transform: t.transform.map(|u| u.matrix()),
    })
}

impl MaterialTextures {
    /// Loads the textures of `materials` that graphs using `services` read. A texture that
    /// cannot be read leaves its slot untextured and adds a line to `warnings` (the model
    /// still renders).
    pub fn load(
        materials: &[Material],
        services: ServiceSet,
        cache: &TextureCache,
        warnings: &mut Vec<String>,
    ) -> MaterialTextures {
        let bound: Vec<[Option<Bound>; 5]> = materials
            .iter()
            .map(|m| {
                Slot::ALL.map(|slot| {
                    let t = slot.of(m).filter(|_| slot.wanted(services))?;
                    bind(t, slot, cache)
                        .map_err(|e| {
                            warnings.push(format!(
                                "material '{}': {} texture ignored: {e}",
                                m.name,
                                slot.name()
                            ))
                        })
                        .ok()
                })
            })
            .collect();
        let uv1 = bound
            .iter()
            .map(|b| b.iter().flatten().any(|t| t.tex_coord == 1))
            .collect();
        MaterialTextures {
            materials: materials.to_vec(),
            bound,
            uv1,
        }
    }

    fn bound(&self, material: Option<u32>, slot: Slot) -> Option<&Bound> {
        let m = material? as usize;
        self.bound.get(m)?[slot as usize].as_ref()
    }

    /// Which UV set the material's base colour texture reads (0 when it has none).
    pub fn tex_coord(&self, material: Option<u32>) -> u32 {
        self.bound(material, Slot::BaseColor)
            .map_or(0, |b| b.tex_coord)
    }

    /// Whether any texture of the material reads the second uv set.
    pub fn reads_uv1(&self, material: Option<u32>) -> bool {
        material.is_some_and(|m| self.uv1.get(m as usize).copied().unwrap_or(false))
    }

    /// Whether the material has a normal texture that loaded.
    pub fn has_normal_map(&self, material: Option<u32>) -> bool {
        self.bound(material, Slot::Normal).is_some()
    }

    /// Factor x texture at the hit's uvs (trilinear, mip-mapped); white for no material.
    pub fn base_color(&self, material: Option<u32>, uvs: &Uvs) -> Vec4 {
        let Some(m) = material.and_then(|m| self.materials.get(m as usize)) else {
            return Vec4::ONE;
        };
        match self.bound(material, Slot::BaseColor) {
            Some(b) => m.base_color * b.sample(uvs),
            None => m.base_color,
        }
    }

    /// The normal texture's tangent-space normal, `(2 * texel - 1) * (scale, scale, 1)`
    /// (unnormalised, as glTF defines it); `None` without a normal texture.
    pub fn normal(&self, material: Option<u32>, uvs: &Uvs) -> Option<Vec3> {
        let b = self.bound(material, Slot::Normal)?;
        let scale = self.materials[material? as usize].normal_scale;
        let t = b.sample(uvs).truncate() * 2.0 - Vec3::ONE;
        Some(t * Vec3::new(scale, scale, 1.0))
    }

    /// `1 + strength * (red - 1)`: 1 without an occlusion texture or material.
    pub fn occlusion(&self, material: Option<u32>, uvs: &Uvs) -> f32 {
        match (self.bound(material, Slot::Occlusion), material) {
            (Some(b), Some(m)) => {
                let strength = self.materials[m as usize].occlusion_strength;
                1.0 + strength * (b.sample(uvs).x - 1.0)
            }
            _ => 1.0,
        }
    }

    /// Emissive factor x texture; black for no material.
    pub fn emissive(&self, material: Option<u32>, uvs: &Uvs) -> Vec3 {
        let Some(m) = material.and_then(|m| self.materials.get(m as usize)) else {
            return Vec3::ZERO;
        };
        match self.bound(material, Slot::Emissive) {
            Some(b) => m.emissive * b.sample(uvs).truncate(),
            None => m.emissive,
        }
    }

    /// `(metallic, roughness)`: the factors times the texture's blue and green; (1, 1) (the
    /// glTF defaults) for no material.
    pub fn metallic_roughness(&self, material: Option<u32>, uvs: &Uvs) -> (f32, f32) {
        let Some(m) = material.and_then(|m| self.materials.get(m as usize)) else {
            return (1.0, 1.0);
        };
        match self.bound(material, Slot::MetallicRoughness) {
            Some(b) => {
                let t = b.sample(uvs);
                (m.metallic * t.z, m.roughness * t.y)
            }
            None => (m.metallic, m.roughness),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::UvTransform;

    fn png(w: u32, h: u32, f: impl Fn(u32, u32) -> [u8; 4]) -> Vec<u8> {
        let img = image::RgbaImage::from_fn(w, h, |x, y| image::Rgba(f(x, y)));
        let mut out = Vec::new();
        img.write_to(&mut std::io::Cursor::new(&mut out), image::ImageFormat::Png)
            .unwrap();
        out
    }

    #[test]
    fn embedded_png_decodes_to_linear() {
        let bytes = png(2, 2, |_, _| [128, 255, 0, 255]);
        let t = texture_from_encoded(&bytes).unwrap();
        let v = t.texel(0, 0, 0).unwrap();
        assert!((v.x - srgb_to_linear(128.0 / 255.0)).abs() < 1e-6);
        assert!((v.y - 1.0).abs() < 1e-6 && v.z == 0.0 && v.w == 1.0);
        assert!(texture_from_encoded(b"not an image").is_err());
    }

    fn embedded(bytes: Vec<u8>, transform: Option<UvTransform>) -> TextureRef {
        TextureRef {
            image: ImageSource::Embedded {
                bytes: bytes.into(),
                mime_type: None,
            },
            wrap_s: SceneWrap::ClampToEdge,
            wrap_t: SceneWrap::ClampToEdge,
            tex_coord: 0,
            transform,
        }
    }

    #[test]
    fn texture_transform_moves_the_lookup_to_a_known_texel() {
        // A 2x2 image, glTF rows top to bottom: red green / blue white. Without a transform,
        // bottom-left uv (0.25, 0.75) is the top-left texel: red. Offset (0.5, 0.5) in glTF
        // uv moves the lookup half an image right and down: the bottom-right texel, white.
        let colours = [
            [255, 0, 0, 255],
            [0, 255, 0, 255],
            [0, 0, 255, 255],
            [255; 4],
        ];
        let bytes = png(2, 2, |x, y| colours[(y * 2 + x) as usize]);
        let offset = UvTransform {
            offset: Vec2::new(0.5, 0.5),
            rotation: 0.0,
            scale: Vec2::ONE,
        };
        let mut plain = Material::new("plain", Vec4::ONE);
        plain.base_color_texture = Some(embedded(bytes.clone(), None));
        let mut moved = Material::new("moved", Vec4::ONE);
        moved.base_color_texture = Some(embedded(bytes, Some(offset)));
        let mut warnings = Vec::new();
        let t = MaterialTextures::load(&[plain, moved], all(), &TextureCache::new(), &mut warnings);
        assert!(warnings.is_empty(), "{warnings:?}");
        let uvs = Uvs {
            uv0: Vec2::new(0.25, 0.75),
            ..Uvs::default()
        };
        assert_eq!(t.base_color(Some(0), &uvs), Vec4::new(1.0, 0.0, 0.0, 1.0));
        assert_eq!(t.base_color(Some(1), &uvs), Vec4::ONE);
    }

    fn all() -> ServiceSet {
        let mut s = ServiceSet::default();
        Service::ALL.into_iter().for_each(|x| s.insert(x));
        s
    }

    #[test]
    fn data_textures_are_linear_and_scaled_as_gltf_says() {
        // Normal texel (255, 128, 255): x = 1, y = 2*128/255 - 1 = 1/255, z = 1; scale 0.5
        // halves x and y. Occlusion red 51 (0.2) at strength 0.5: 1 + 0.5 * (0.2 - 1) = 0.6.
        // Metallic-roughness texel (_, 102, 204): roughness 0.4 * 0.5, metallic 0.8 * 1.
        let mut m = Material::new("m", Vec4::ONE);
        m.normal_texture = Some(embedded(png(1, 1, |_, _| [255, 128, 255, 255]), None));
        m.normal_scale = 0.5;
        m.occlusion_texture = Some(embedded(png(1, 1, |_, _| [51, 0, 0, 255]), None));
        m.occlusion_strength = 0.5;
        m.metallic_roughness_texture = Some(embedded(png(1, 1, |_, _| [0, 102, 204, 255]), None));
        m.roughness = 0.5;
        let t = MaterialTextures::load(&[m.clone()], all(), &TextureCache::new(), &mut Vec::new());
        let uvs = Uvs::default();
        let n = t.normal(Some(0), &uvs).unwrap();
        assert!(
            (n - Vec3::new(0.5, 0.5 / 255.0, 1.0)).length() < 1e-6,
            "{n}"
        );
        assert!((t.occlusion(Some(0), &uvs) - 0.6).abs() < 1e-6);
        let (metal, rough) = t.metallic_roughness(Some(0), &uvs);
        assert!((metal - 0.8).abs() < 1e-6 && (rough - 0.2).abs() < 1e-6);
        assert_eq!(t.occlusion(None, &uvs), 1.0);
        assert_eq!(t.emissive(Some(0), &uvs), Vec3::ZERO);
        // Graphs that read none of these slots leave their images undecoded: the factors
        // alone answer.
        let t = MaterialTextures::load(
            &[m],
            ServiceSet::default(),
            &TextureCache::new(),
            &mut Vec::new(),
        );
        assert!(t.normal(Some(0), &uvs).is_none() && !t.has_normal_map(Some(0)));
        assert_eq!(t.occlusion(Some(0), &uvs), 1.0);
        assert_eq!(t.metallic_roughness(Some(0), &uvs), (1.0, 0.5));
    }
}
