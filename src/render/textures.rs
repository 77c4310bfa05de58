//! Material base-colour textures, loaded once per render (files through the shared
//! [`TextureCache`], embedded images decoded from their bytes).

use std::path::Path;
use std::sync::Arc;

use glam::{Vec2, Vec4};

use crate::scene::{ImageSource, Material, Wrap as SceneWrap};
use crate::texture::{srgb_to_linear, ColorSpace, Filter, Texture, TextureCache, Wrap};

/// Decodes an encoded PNG/JPEG image (sRGB colour, linear alpha) into a mip-mapped texture.
pub fn texture_from_encoded(bytes: &[u8]) -> Result<Texture, String> {
    crate::texture::check_encoded(bytes, Path::new("embedded image")).map_err(|e| e.to_string())?;
    let img = image::load_from_memory(bytes).map_err(|e| e.to_string())?;
    let rgba = img.to_rgba8();
    let (w, h) = rgba.dimensions();
    let texels = rgba
        .pixels()
        .map(|p| {
            let [r, g, b, a] = p.0;
            [
                srgb_to_linear(r as f32 / 255.0),
                srgb_to_linear(g as f32 / 255.0),
                srgb_to_linear(b as f32 / 255.0),
                a as f32 / 255.0,
            ]
        })
        .collect();
    Texture::from_rgba_f32(w, h, texels).map_err(|e| e.to_string())
}

struct Bound {
    texture: Arc<Texture>,
    wrap: [Wrap; 2],
    tex_coord: u32,
}

/// The base colour of every material of a scene: factor times texture.
pub struct MaterialTextures {
    factors: Vec<Vec4>,
    textures: Vec<Option<Bound>>,
}

fn wrap(w: SceneWrap) -> Wrap {
    match w {
        SceneWrap::Repeat => Wrap::Periodic,
        SceneWrap::ClampToEdge => Wrap::Clamp,
        SceneWrap::MirroredRepeat => Wrap::Mirror,
    }
}

impl MaterialTextures {
    /// Loads the base-colour textures of `materials`. A texture that cannot be read leaves its
    /// material untextured and adds a line to `warnings` (the model still renders).
    pub fn load(
        materials: &[Material],
        cache: &TextureCache,
        warnings: &mut Vec<String>,
    ) -> MaterialTextures {
        let textures = materials
            .iter()
            .map(|m| {
                let t = m.base_color_texture.as_ref()?;
                let loaded = match &t.image {
                    ImageSource::File(path) => {
                        cache.get(path, ColorSpace::Srgb).map_err(|e| e.to_string())
                    }
                    ImageSource::Embedded { bytes, .. } => {
                        texture_from_encoded(bytes).map(Arc::new)
                    }
                };
                match loaded {
                    Ok(texture) => Some(Bound {
                        texture,
                        wrap: [wrap(t.wrap_s), wrap(t.wrap_t)],
                        tex_coord: t.tex_coord,
                    }),
                    Err(e) => {
                        warnings.push(format!(
                            "material '{}': base colour texture ignored: {e}",
                            m.name
                        ));
                        None
                    }
                }
            })
            .collect();
        MaterialTextures {
            factors: materials.iter().map(|m| m.base_color).collect(),
            textures,
        }
    }

    /// Which UV set the material's texture reads (0 when it has none).
    pub fn tex_coord(&self, material: Option<u32>) -> u32 {
        material
            .and_then(|m| self.textures.get(m as usize)?.as_ref())
            .map_or(0, |b| b.tex_coord)
    }

    /// Factor x texture at `uv` with its per-pixel `footprint` (trilinear, mip-mapped);
    /// white for no material.
    pub fn base_color(&self, material: Option<u32>, uv: Vec2, footprint: Vec2) -> Vec4 {
        let Some(m) = material.map(|m| m as usize) else {
            return Vec4::ONE;
        };
        let factor = self.factors.get(m).copied().unwrap_or(Vec4::ONE);
        match self.textures.get(m).and_then(Option::as_ref) {
            Some(b) => {
                let t = b
                    .texture
                    .sample(uv, footprint, Filter::Trilinear, b.wrap)
                    .unwrap_or(Vec4::ONE);
                factor * t
            }
            None => factor,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embedded_png_decodes_to_linear() {
        let mut png = Vec::new();
        let img = image::RgbaImage::from_pixel(2, 2, image::Rgba([128, 255, 0, 255]));
        img.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
            .unwrap();
        let t = texture_from_encoded(&png).unwrap();
        let v = t.texel(0, 0, 0).unwrap();
        assert!((v.x - srgb_to_linear(128.0 / 255.0)).abs() < 1e-6);
        assert!((v.y - 1.0).abs() < 1e-6 && v.z == 0.0 && v.w == 1.0);
        assert!(texture_from_encoded(b"not an image").is_err());
    }
}
