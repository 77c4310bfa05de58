//! Materials as data: the renderer's shade trees look them up by name; no texture decoding here.

use std::path::PathBuf;
use std::sync::Arc;

use glam::Vec4;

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

/// A texture reference of a material slot.
#[derive(Debug, Clone, PartialEq)]
pub struct TextureRef {
    /// The image.
    pub image: ImageSource,
    /// Address mode along u.
    pub wrap_s: Wrap,
    /// Address mode along v.
    pub wrap_t: Wrap,
    /// Which UV set the slot reads (0 = `uv0`, 1 = `uv1`).
    pub tex_coord: u32,
}

/// A surface material.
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
}

impl Material {
    /// A plain material with a base colour and no texture.
    pub fn new(name: impl Into<String>, base_color: Vec4) -> Self {
        Material {
            name: name.into(),
            base_color,
            base_color_texture: None,
            unlit: false,
        }
    }
}
