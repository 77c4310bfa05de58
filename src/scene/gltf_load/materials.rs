//! Materials and their texture references (every slot, with `KHR_texture_transform`).

use std::sync::Arc;

use glam::{Vec2, Vec3, Vec4};
use gltf::json::extensions::texture::TextureTransform as JsonTransform;

use super::container::{self, Resource};
use super::{name_or, Loader, Problem};
use crate::scene::material::{ImageSource, Material, TextureRef, UvTransform, Wrap};

impl Loader<'_> {
    pub(super) fn materials(&mut self) -> Result<Vec<Material>, Problem> {
        let mut out: Vec<Material> = Vec::new();
        for m in self.doc.materials() {
            let index = m.index().unwrap_or(out.len());
            let mut name = name_or(m.name(), "material", index);
            if out.iter().any(|o| o.name == name) {
                name = format!("{name}_{index}");
            }
            let here = format!("material {index} '{name}'");
            let pbr = m.pbr_metallic_roughness();
            let mut material = Material::new(name, Vec4::from_array(pbr.base_color_factor()));
            material.unlit = m.unlit();
            material.emissive = Vec3::from_array(m.emissive_factor());
            material.metallic = pbr.metallic_factor();
            material.roughness = pbr.roughness_factor();
            let finite = material.base_color.is_finite()
                && material.emissive.is_finite()
                && material.metallic.is_finite()
                && material.roughness.is_finite();
            if !finite {
                return Err((
                    here,
                    "baseColorFactor, emissiveFactor, metallicFactor or roughnessFactor is not finite"
                        .into(),
                ));
            }
            let info = |s: &mut Self, i: Option<gltf::texture::Info<'_>>, slot: &str| match i {
                Some(i) => {
                    let t = i.texture_transform().map(|t| JsonTransform {
                        offset: gltf::json::extensions::texture::TextureTransformOffset(t.offset()),
                        rotation: gltf::json::extensions::texture::TextureTransformRotation(
                            t.rotation(),
                        ),
                        scale: gltf::json::extensions::texture::TextureTransformScale(t.scale()),
                        tex_coord: t.tex_coord(),
                        extras: Default::default(),
                    });
                    s.texture_ref(i.texture(), i.tex_coord(), t, &format!("{here} {slot}"))
                        .map(Some)
                }
                None => Ok(None),
            };
            material.base_color_texture = info(self, pbr.base_color_texture(), "base colour")?;
            material.emissive_texture = info(self, m.emissive_texture(), "emissive")?;
            material.metallic_roughness_texture =
                info(self, pbr.metallic_roughness_texture(), "metallic-roughness")?;
            if let Some(n) = m.normal_texture() {
                let t = raw_transform(n.extension_value("KHR_texture_transform"));
                let t = t.map_err(|e| (format!("{here} normal texture"), e))?;
                let slot = format!("{here} normal texture");
                material.normal_texture =
                    Some(self.texture_ref(n.texture(), n.tex_coord(), t, &slot)?);
                material.normal_scale = finite_or(n.scale(), &slot, "scale")?;
            }
            if let Some(o) = m.occlusion_texture() {
                let t = raw_transform(o.extension_value("KHR_texture_transform"));
                let t = t.map_err(|e| (format!("{here} occlusion texture"), e))?;
                let slot = format!("{here} occlusion texture");
                material.occlusion_texture =
                    Some(self.texture_ref(o.texture(), o.tex_coord(), t, &slot)?);
                material.occlusion_strength = finite_or(o.strength(), &slot, "strength")?;
            }
            out.push(material);
        }
        Ok(out)
    }

    fn texture_ref(
        &mut self,
        texture: gltf::Texture<'_>,
        tex_coord: u32,
        transform: Option<JsonTransform>,
        here: &str,
    ) -> Result<TextureRef, Problem> {
        let at = || format!("{here} (texture {})", texture.index());
        let image = match texture.source().source() {
            gltf::image::Source::Uri { uri, mime_type } => {
                match container::resolve_uri(uri, self.base).map_err(|r| (at(), r))? {
                    Resource::Data(bytes, mime) => ImageSource::Embedded {
                        bytes: Arc::from(bytes),
                        mime_type: mime.or(mime_type.map(str::to_string)),
                    },
                    Resource::File(file) => {
                        crate::io::current()
                            .check(&file)
                            .map_err(|e| (at(), e.to_string()))?;
                        ImageSource::File(file)
                    }
                }
            }
            gltf::image::Source::View { view, mime_type } => {
                let data = &self.buffers[view.buffer().index()];
                // check_accessors verified every view lies inside its buffer.
                let bytes = &data[view.offset()..view.offset() + view.length()];
                ImageSource::Embedded {
                    bytes: Arc::from(bytes),
                    mime_type: Some(mime_type.to_string()),
                }
            }
        };
        let wrap = |w: gltf::texture::WrappingMode| match w {
            gltf::texture::WrappingMode::Repeat => Wrap::Repeat,
            gltf::texture::WrappingMode::ClampToEdge => Wrap::ClampToEdge,
            gltf::texture::WrappingMode::MirroredRepeat => Wrap::MirroredRepeat,
        };
        let sampler = texture.sampler();
        let (transform, tex_coord) = match transform {
            Some(t) => {
                let u = UvTransform {
                    offset: Vec2::from_array(t.offset.0),
                    rotation: t.rotation.0,
                    scale: Vec2::from_array(t.scale.0),
                };
                if !(u.offset.is_finite() && u.rotation.is_finite() && u.scale.is_finite()) {
                    return Err((at(), "KHR_texture_transform has non-finite values".into()));
                }
                (Some(u), t.tex_coord.unwrap_or(tex_coord))
            }
            None => (None, tex_coord),
        };
        if tex_coord > 1 {
            self.warnings.push(format!(
                "{}: reads TEXCOORD_{tex_coord}; only sets 0 and 1 are read, set 0 is used",
                at()
            ));
        }
        Ok(TextureRef {
            image,
            wrap_s: wrap(sampler.wrap_s()),
            wrap_t: wrap(sampler.wrap_t()),
            tex_coord: if tex_coord <= 1 { tex_coord } else { 0 },
            transform,
        })
    }
}

/// A `KHR_texture_transform` object from raw extension JSON (normal and occlusion textures,
/// which the crate leaves untyped).
fn raw_transform(v: Option<&serde_json::Value>) -> Result<Option<JsonTransform>, String> {
    match v {
        None => Ok(None),
        Some(v) => serde_json::from_value(v.clone())
            .map(Some)
            .map_err(|e| format!("KHR_texture_transform is malformed: {e}")),
    }
}

fn finite_or(x: f32, here: &str, what: &str) -> Result<f32, Problem> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err((here.to_string(), format!("{what} {x} is not finite")))
    }
}
