//! MTL material libraries: read through the path policy (beside the OBJ or in an allowed
//! folder, regular files only), parsed by `tobj`, and turned into [`Material`]s: `Kd` the base
//! colour (linear, as glTF's factor; 0.8 grey when absent), `d` its alpha, `Ke` the emission,
//! `Ns` a roughness, `map_Kd` the base colour texture (checked to be there now, decoded when
//! rendered). Every refusal names the MTL file and its line.

use std::path::{Path, PathBuf};

use glam::{Vec3, Vec4};

use super::lines::Lines;
use super::At;
use crate::scene::material::{ImageSource, Material, TextureRef, Wrap};

/// The base colour of a material without `Kd` (what modellers show for an unset diffuse).
const DEFAULT_KD: f32 = 0.8;

/// One library: where it is, its text, and the materials `tobj` read from it.
pub struct Library {
    pub path: PathBuf,
    text: String,
    pub materials: Vec<tobj::Material>,
}

/// Reads the library `name` that `obj` names at `line`.
pub fn read(obj: &Path, line: usize, name: &str) -> Result<Library, At> {
    let path = crate::io::resolve(obj, Path::new(name));
    let text = crate::io::current()
        .read_text(&path, "a material library")
        .map_err(|e| {
            At::new(obj, line, format!("mtllib `{name}`: {e}")).hint(
                "the material library is read from beside the OBJ (or an --allow-path folder)",
            )
        })?;
    let mut reader = Lines::new(text.as_bytes());
    let (materials, _) = tobj::load_mtl_buf(&mut reader)
        .map_err(|e| At::new(&path, reader.line(), format!("not a valid MTL line: {e}")))?;
    Ok(Library {
        path,
        text,
        materials,
    })
}

impl Library {
    /// The 1-based line of the first statement `keyword ... word` (for messages).
    fn line_of(&self, keyword: &str, word: &str) -> usize {
        self.text
            .lines()
            .position(|l| {
                let mut w = l.split_whitespace();
                w.next() == Some(keyword) && l.contains(word)
            })
            .map_or(1, |i| i + 1)
    }

    /// The scene material of `m`.
    pub fn material(&self, m: &tobj::Material) -> Result<Material, At> {
        let at = |keyword: &str, problem: String| {
            At::new(&self.path, self.line_of(keyword, &m.name), problem)
        };
        let kd = m.diffuse.unwrap_or([DEFAULT_KD; 3]);
        let alpha = m.dissolve.unwrap_or(1.0);
        let mut out = Material::new(m.name.clone(), Vec4::new(kd[0], kd[1], kd[2], alpha));
        out.emissive = Vec3::from_array(m.emissive.unwrap_or([0.0; 3]));
        out.metallic = 0.0;
        // Blinn-Phong's exponent as the roughness of the same highlight width.
        out.roughness = m
            .shininess
            .map_or(1.0, |ns| (2.0 / (ns.max(0.0) + 2.0)).sqrt());
        let finite = out.base_color.is_finite() && out.emissive.is_finite();
        if !finite || !out.roughness.is_finite() {
            return Err(at(
                "newmtl",
                format!(
                    "material `{}`: Kd, d, Ke or Ns is not a finite number",
                    m.name
                ),
            ));
        }
        if let Some(t) = &m.diffuse_texture {
            out.base_color_texture = Some(self.texture("map_Kd", t)?);
        }
        Ok(out)
    }

    /// A texture the library names, relative to the library's folder.
    fn texture(&self, keyword: &str, spec: &str) -> Result<TextureRef, At> {
        // Options (`-s 1 1 1 file.png`) come first; the file is the last word.
        let name = spec.split_whitespace().last().unwrap_or(spec);
        let line = self.line_of(keyword, name);
        let path = crate::io::resolve(&self.path, Path::new(name));
        crate::io::current().check(&path).map_err(|e| {
            At::new(&self.path, line, format!("{keyword} `{name}`: {e}"))
                .hint("textures are read from beside the MTL file (or an --allow-path folder)")
        })?;
        Ok(TextureRef {
            image: ImageSource::File(path),
            wrap_s: Wrap::Repeat,
            wrap_t: Wrap::Repeat,
            tex_coord: 0,
            transform: None,
        })
    }
}
