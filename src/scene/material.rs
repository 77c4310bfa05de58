//! Materials as data: the renderer's shade trees look them up by name; no texture decoding here.

use std::path::PathBuf;
use std::sync::Arc;

use glam::{Mat3, Vec2, Vec3, Vec4};

/// Texture coordinate address mode (glTF sampler `wrapS` / `wrapT`, NODES.md §10).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Wrap {
    /// 10497 REPEAT (glTF default) -> `periodic`.
    #[default]
    Repeat,
    /// 33071 CLAMP_TO_EDGE -> `clamp`.
    ClampToEdge,
    /// 33648 MIRRORED_REPEAT -> `mirror`.
    MirroredRepeat,
}

/// Where a texture's image lives.
#[derive(Debug, Clone, PartialEq)]
pub enum ImageSource {
    /// An external file, already resolved relative to the glTF file's folder.
    File(PathBuf),
    /// Image bytes stored inside the glTF (data URI or GLB buffer view), still encoded
    /// (PNG/JPEG): the texture module decodes them.
    Embedded {
        /// The encoded image bytes.
        bytes: Arc<[u8]>,
        /// The declared MIME type (`image/png`, `image/jpeg`), if any.
        mime_type: Option<String>,
    },
}

/// `KHR_texture_transform`: an affine map of the texture coordinates in glTF's top-left uv,
/// `uv' = T(offset) * R(rotation) * S(scale) * uv`, where `R` turns the uvs counter-clockwise
/// as the image is seen (v down): `R(1, 0) = (cos, -sin)`, `R = [cos sin; -sin cos]`. That is
/// the extension's prose and what implementations and its sample model (TextureTransformTest)
/// agree on; the GLSL listing in the extension's README has the opposite sign (KhronosGroup/glTF
/// issue 1563).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UvTransform {
    /// Translation, in texture widths/heights.
    pub offset: Vec2,
    /// Rotation in radians.
    pub rotation: f32,
    /// Per-axis scale.
    pub scale: Vec2,
}

impl UvTransform {
    /// The affine matrix in glTF's top-left uv (`T * R * S`).
    pub fn matrix_top_left(&self) -> Mat3 {
        let (s, c) = self.rotation.sin_cos();
        let t = Mat3::from_translation(self.offset);
        let r = Mat3::from_cols(Vec3::new(c, -s, 0.0), Vec3::new(s, c, 0.0), Vec3::Z);
        t * r * Mat3::from_scale(self.scale)
    }

    /// The same map in shadetree's bottom-left uv (glTF v flipped at import): `F * M * F`
    /// with `F(u, v) = (u, 1 - v)`.
    pub fn matrix(&self) -> Mat3 {
        let flip = Mat3::from_cols(Vec3::X, Vec3::NEG_Y, Vec3::new(0.0, 1.0, 1.0));
        flip * self.matrix_top_left() * flip
    }
}

/// A texture reference of a material slot.
#[derive(Debug, Clone, PartialEq)]
pub struct TextureRef {
    /// The image.
    pub image: ImageSource,
    /// Address mode along u.
    pub wrap_s: Wrap,
    /// Address mode along v.
    pub wrap_t: Wrap,
    /// Which UV set the slot reads (0 = `uv0`, 1 = `uv1`), after a transform's `texCoord`
    /// override.
    pub tex_coord: u32,
    /// `KHR_texture_transform`, when the reference has one.
    pub transform: Option<UvTransform>,
}

/// A surface material (glTF metallic-roughness, the parts graphs can read).
#[derive(Debug, Clone, PartialEq)]
pub struct Material {
    /// Material name (`material_<index>` when the file gives none); unique within a scene.
    pub name: String,
    /// Linear RGBA base colour factor (glTF `baseColorFactor`).
    pub base_color: Vec4,
    /// Base colour texture, multiplied by `base_color`.
    pub base_color_texture: Option<TextureRef>,
    /// `KHR_materials_unlit`: shade with the base colour only.
    pub unlit: bool,
    /// Tangent-space normal texture (linear; `scale` multiplies its x and y).
    pub normal_texture: Option<TextureRef>,
    /// glTF `normalTexture.scale`.
    pub normal_scale: f32,
    /// Occlusion texture (red channel, linear).
    pub occlusion_texture: Option<TextureRef>,
    /// glTF `occlusionTexture.strength`: `1 + strength * (red - 1)`.
    pub occlusion_strength: f32,
    /// Linear emissive factor (glTF `emissiveFactor`).
    pub emissive: Vec3,
    /// Emissive texture (sRGB), multiplied by `emissive`.
    pub emissive_texture: Option<TextureRef>,
    /// glTF `metallicFactor`.
    pub metallic: f32,
    /// glTF `roughnessFactor`.
    pub roughness: f32,
    /// Metallic (blue) and roughness (green) texture, linear, multiplied by the factors.
    pub metallic_roughness_texture: Option<TextureRef>,
}

impl Material {
    /// A plain material with a base colour and no texture (glTF defaults elsewhere: metallic
    /// and roughness 1, no emission).
    pub fn new(name: impl Into<String>, base_color: Vec4) -> Self {
        Material {
            name: name.into(),
            base_color,
            base_color_texture: None,
            unlit: false,
            normal_texture: None,
            normal_scale: 1.0,
            occlusion_texture: None,
            occlusion_strength: 1.0,
            emissive: Vec3::ZERO,
            emissive_texture: None,
            metallic: 1.0,
            roughness: 1.0,
            metallic_roughness_texture: None,
        }
    }

    /// Every texture reference of the material.
    pub fn textures(&self) -> impl Iterator<Item = &TextureRef> {
        [
            &self.base_color_texture,
            &self.normal_texture,
            &self.occlusion_texture,
            &self.emissive_texture,
            &self.metallic_roughness_texture,
        ]
        .into_iter()
        .flatten()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn apply(m: Mat3, uv: Vec2) -> Vec2 {
        m.transform_point2(uv)
    }

    fn close(a: Vec2, b: Vec2) {
        assert!((a - b).length() < 1e-6, "{a} != {b}");
    }

    #[test]
    fn transform_is_translate_rotate_scale_in_that_order() {
        // uv (1, 0): scale (2, 3) -> (2, 0); rotate 90° counter-clockwise as the image is
        // seen (v down), so +u turns to -v: (0, -2); offset (0.5, 0.25) -> (0.5, -1.75).
        let t = UvTransform {
            offset: Vec2::new(0.5, 0.25),
            rotation: std::f32::consts::FRAC_PI_2,
            scale: Vec2::new(2.0, 3.0),
        };
        close(apply(t.matrix_top_left(), Vec2::X), Vec2::new(0.5, -1.75));
        // (0, 1): scale -> (0, 3); +v turns to +u: (3, 0); offset -> (3.5, 0.25).
        close(apply(t.matrix_top_left(), Vec2::Y), Vec2::new(3.5, 0.25));
    }

    #[test]
    fn rotation_matches_the_sample_models_direction() {
        // TextureTransformTest's rotation quad: 22.5° must turn the image clockwise on the
        // screen, i.e. the uv of a point right of the origin moves up the image (v falls).
        let t = UvTransform {
            offset: Vec2::ZERO,
            rotation: 22.5f32.to_radians(),
            scale: Vec2::ONE,
        };
        let (s, c) = 22.5f32.to_radians().sin_cos();
        close(apply(t.matrix_top_left(), Vec2::X), Vec2::new(c, -s));
    }

    #[test]
    fn bottom_left_form_flips_v_around_the_top_left_map() {
        // Offset (0, 0.5) in glTF uv moves v down the image by half: in bottom-left uv the
        // point (0.2, 0.9) (glTF (0.2, 0.1)) goes to glTF (0.2, 0.6) = bottom-left (0.2, 0.4).
        let t = UvTransform {
            offset: Vec2::new(0.0, 0.5),
            rotation: 0.0,
            scale: Vec2::ONE,
        };
        close(apply(t.matrix(), Vec2::new(0.2, 0.9)), Vec2::new(0.2, 0.4));
    }
}
