//! `shadetree import maya`: Maya ASCII shading networks as `.shade` files.
//!
//! The pipeline, one module per step: [`lex`] (MEL tokens) -> [`parse`] (`createNode`,
//! `setAttr`, `connectAttr`, `select -ne` into a [`scene::Scene`], attribute names made
//! canonical by the [`attrs`] tables) -> [`convert`] (each material's upstream network, node by
//! node through [`nodes`]: [`textures`], [`utility`], [`materials`]) -> [`emit`] (the shader
//! text, and a `test` block pinned by evaluating it). Every error and warning points at the
//! `.ma` statement it is about.

pub mod attrs;
pub mod convert;
pub mod emit;
pub mod expr;
pub mod lex;
pub mod materials;
pub mod nodes;
pub mod parse;
pub mod scene;
pub mod stage;
pub mod textures;
pub mod utility;

use crate::io::escape_line;
use crate::lang::{Diagnostic, Diagnostics, FileId, Sources, Span};
use std::path::Path;

/// A problem at a byte range of the scene text.
#[derive(Clone, Debug, PartialEq)]
pub struct Error {
    pub start: usize,
    pub end: usize,
    pub message: String,
    pub hint: Option<String>,
}

impl Error {
    pub fn new(start: usize, end: usize, message: impl Into<String>) -> Error {
        Error {
            start,
            end,
            message: message.into(),
            hint: None,
        }
    }

    pub fn hint(mut self, hint: impl Into<String>) -> Error {
        self.hint = Some(hint.into());
        self
    }

    /// The diagnostic, names in it shown with their control characters escaped.
    fn diagnostic(&self, file: FileId) -> Diagnostic {
        let d = Diagnostic::error("M0001", escape_line(&self.message))
            .at(Span::new(file, self.start, self.end), "here");
        match &self.hint {
            Some(h) => d.hint(escape_line(h)),
            None => d,
        }
    }
}

/// Something converted other than as written, at the statement it is about.
#[derive(Clone, Debug, PartialEq)]
pub struct Warning {
    pub at: (usize, usize),
    pub message: String,
}

/// One shader written.
#[derive(Clone, Debug)]
pub struct Shader {
    pub material: String,
    pub name: String,
    pub text: String,
}

/// The result of an import: the shaders, and every diagnostic against the scene text.
pub struct Import {
    pub shaders: Vec<Shader>,
    /// The recipe (and OBJ) of the scene, when [`Request::stage`] asked for it.
    pub staged: Option<stage::Staged>,
    pub diagnostics: Diagnostics,
    pub sources: Sources,
}

/// What to import: the scene, which materials (all when empty), and the folder of the
/// `.shade` file that will be written (texture paths are written relative to it).
pub struct Request<'a> {
    pub scene: &'a Path,
    pub materials: &'a [String],
    pub out_dir: &'a Path,
    /// Also the meshes, camera and lights, as a recipe (`--scene`).
    pub stage: bool,
}

/// Reads the scene and converts its materials. A scene that cannot be read at all is an
/// `Err` with the message; a scene with errors comes back with them in `diagnostics` and no
/// shaders.
pub fn import(req: &Request) -> Result<Import, String> {
    let policy = crate::io::current();
    let bytes = policy
        .read(req.scene, crate::io::cap::GLTF, "Maya scenes")
        .map_err(|e| e.to_string())?;
    let shown = req.scene.display().to_string();
    let shown = escape_line(&shown);
    if bytes.starts_with(b"FOR4") || bytes.starts_with(b"FOR8") {
        return Err(format!(
            "`{shown}` is a binary Maya scene (.mb); save it as Maya ASCII (.ma) to import it"
        ));
    }
    if !bytes.starts_with(b"//Maya ASCII") {
        return Err(format!(
            "`{shown}` is not a Maya ASCII scene (it does not start with `//Maya ASCII`)"
        ));
    }
    // The text is held once (by `sources`, which diagnostics quote), read where it lies.
    let text = String::from_utf8(bytes)
        .unwrap_or_else(|e| String::from_utf8_lossy(e.as_bytes()).into_owned());
    let mut sources = Sources::default();
    let file = sources.add(req.scene.to_path_buf(), text);
    let text = &sources.get(file).text;
    let mut diagnostics = Diagnostics::default();
    let mut shaders = Vec::new();
    let mut staged = None;
    let converted = parse::scene_of(text, req.stage).and_then(|scene| {
        let mut warnings = emit::shaders(&scene, req, &mut shaders)?;
        if req.stage {
            let s = stage::stage(&scene, &shaders, &shown)?;
            warnings.extend(s.warnings.iter().cloned());
            staged = Some(s);
        }
        Ok(warnings)
    });
    match converted {
        Ok(warnings) => {
            for w in warnings {
                diagnostics.push(
                    Diagnostic::warning("M0100", escape_line(&w.message))
                        .at(Span::new(file, w.at.0, w.at.1), "here"),
                );
            }
        }
        Err(e) => {
            shaders.clear();
            staged = None;
            diagnostics.push(e.diagnostic(file));
        }
    }
    Ok(Import {
        shaders,
        staged,
        diagnostics,
        sources,
    })
}

/// The scene of a Maya ASCII text.
pub fn read(text: &str) -> Result<scene::Scene, Error> {
    parse::scene(text)
}
