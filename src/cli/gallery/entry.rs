//! One swatch of the gallery: the graph loaded through the front door, what the page says
//! about it (doc comment, parameters and defaults, the command that renders it), and its
//! cache key: a hash of everything the swatch depends on.

use std::path::{Path, PathBuf};

use sha2::{Digest, Sha256};

use crate::eval::Program;
use crate::graph::{self, Loaded, Sets};
use crate::nodes::BuildEnv;
use crate::types::Value;

use super::super::preview::params::text_of;

use super::find::Kind;

/// Changes whenever the swatch scene or its settings change, so old swatches are not reused.
const SWATCH_VERSION: &str = "swatch scene 2";

pub struct Entry {
    pub path: PathBuf,
    pub kind: Kind,
    /// The shader's name (for a preset, the preset's file name).
    pub title: String,
    pub doc: Vec<String>,
    /// Name, type, default, and the preset's value where it sets one.
    pub params: Vec<(String, String, String, Option<String>)>,
    pub command: String,
    pub body: Result<Swatch, String>,
}

pub struct Swatch {
    /// Hex content hash: the swatch's file name.
    pub key: String,
}

/// The entry, and its compiled graph when it compiled.
pub fn load(path: &Path, kind: Kind, size: u32, env: &BuildEnv) -> (Entry, Option<Program>) {
    let stem = path
        .file_stem()
        .map_or("swatch".into(), |s| s.to_string_lossy());
    let command = format!("shadetree swatch {} -o {stem}.png", path.display());
    let mut e = Entry {
        path: path.to_path_buf(),
        kind,
        title: stem.to_string(),
        doc: Vec::new(),
        params: Vec::new(),
        command,
        body: Err(String::new()),
    };
    let loaded = match graph::load(path, None, Sets::default(), env) {
        Ok(l) => l,
        Err(err) => {
            e.body = Err(err.to_string());
            return (e, None);
        }
    };
    describe(&mut e, &loaded);
    match loaded.program() {
        Ok(program) => {
            e.body = Ok(Swatch {
                key: key(path, size, &loaded),
            });
            (e, Some(program))
        }
        Err(err) => {
            e.body = Err(err.to_string());
            (e, None)
        }
    }
}

/// Title, doc comment and parameters from the loaded graph and its source.
fn describe(e: &mut Entry, l: &Loaded) {
    let g = &l.graph;
    if e.kind == Kind::Shader {
        e.title = g.name.clone();
    }
    e.doc = super::super::swatch::graph_doc(l);
    e.params = g
        .params
        .iter()
        .map(|p| {
            let set = l.options.params.iter().rev().find(|(n, _)| *n == p.name);
            (
                p.name.clone(),
                p.ty.to_string(),
                shown(&p.default, &e.path),
                set.map(|(_, v)| shown(v, &e.path)),
            )
        })
        .collect();
}

/// A value as `--set` takes it, a texture relative to the entry's folder (so the page does
/// not carry the machine's absolute paths).
fn shown(v: &Value, entry: &Path) -> String {
    let Value::Texture(t) = v else {
        return text_of(v);
    };
    let folder = std::fs::canonicalize(graph::folder_of(entry)).ok();
    let t = Path::new(t);
    let rel = folder.and_then(|f| t.strip_prefix(f).ok().map(Path::to_path_buf));
    rel.unwrap_or_else(|| t.file_name().map(PathBuf::from).unwrap_or_default())
        .display()
        .to_string()
}

/// The hash of the entry's path, the swatch size and version, and the bytes of every file
/// the graph depends on (sources, imports, presets, textures).
fn key(path: &Path, size: u32, l: &Loaded) -> String {
    let mut h = Sha256::new();
    let mut field = |b: &[u8]| {
        h.update((b.len() as u64).to_le_bytes());
        h.update(b);
    };
    field(SWATCH_VERSION.as_bytes());
    field(env!("CARGO_PKG_VERSION").as_bytes());
    field(&size.to_le_bytes());
    field(path.to_string_lossy().as_bytes());
    for f in l.dependencies() {
        field(f.to_string_lossy().as_bytes());
        match std::fs::read(&f) {
            Ok(bytes) => field(&bytes),
            Err(_) => field(b"<unreadable>"),
        }
    }
    let digest = h.finalize();
    digest[..16].iter().map(|b| format!("{b:02x}")).collect()
}
