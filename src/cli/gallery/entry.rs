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
    /// The shader's name (for a preset, the preset's file name); made unique over the page.
    pub title: String,
    /// The shader's doc comment, one line each, its indentation kept.
    pub doc: Vec<String>,
    /// Name, type, default, and the preset's value where it sets one.
    pub params: Vec<(String, String, String, Option<String>)>,
    /// The nodes the graph uses, sorted, each once.
    pub nodes: Vec<String>,
    /// Words to filter by: the kind, the folder, and a doc line's `tags: a, b`.
    pub tags: Vec<String>,
    /// The command that renders the entry, and the one that opens it in the live preview.
    pub command: String,
    pub preview: String,
    pub body: Result<Swatch, String>,
}

pub struct Swatch {
    /// Hex content hash: the swatch's file name.
    pub key: String,
}

/// Every entry of a file: one per shader it defines (the first under its file's command), or
/// the preset; each with its compiled graph when it compiled.
pub fn load_all(
    path: &Path,
    kind: Kind,
    size: u32,
    env: &BuildEnv,
) -> Vec<(Entry, Option<Program>)> {
    let first = load(path, None, kind, size, env);
    let others: Vec<String> = match (&first.0.body, kind) {
        (Ok(_), Kind::Shader) => shader_names(path, env)
            .into_iter()
            .filter(|n| *n != first.0.title)
            .collect(),
        _ => Vec::new(),
    };
    let mut out = vec![first];
    out.extend(others.iter().map(|n| load(path, Some(n), kind, size, env)));
    out
}

/// The names of the shaders `path` defines, in file order.
fn shader_names(path: &Path, env: &BuildEnv) -> Vec<String> {
    let Ok(l) = graph::load(path, None, Sets::default(), env) else {
        return Vec::new();
    };
    let file = l.files.first().and_then(|f| l.lib.sources.find(f));
    file.map(|f| l.lib.shaders(f).map(|s| s.name.name.clone()).collect())
        .unwrap_or_default()
}

/// The entry of `shader` (the file's first when `None`), and its compiled graph.
fn load(
    path: &Path,
    shader: Option<&str>,
    kind: Kind,
    size: u32,
    env: &BuildEnv,
) -> (Entry, Option<Program>) {
    let stem = path
        .file_stem()
        .map_or("swatch".into(), |s| s.to_string_lossy());
    let shown = path.display();
    let command = match shader {
        None => format!("shadetree swatch {shown} -o {stem}.png"),
        Some(name) => format!("shadetree eval {shown} --shader {name}"),
    };
    let mut e = Entry {
        path: path.to_path_buf(),
        kind,
        title: stem.to_string(),
        doc: Vec::new(),
        params: Vec::new(),
        nodes: Vec::new(),
        tags: tags_of(path, kind),
        command,
        preview: format!("shadetree preview {shown}"),
        body: Err(String::new()),
    };
    let loaded = match graph::load(path, shader, Sets::default(), env) {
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
                key: key(path, shader, size, &loaded),
            });
            (e, Some(program))
        }
        Err(err) => {
            e.body = Err(err.to_string());
            (e, None)
        }
    }
}

/// The kind and the folder the entry is in.
fn tags_of(path: &Path, kind: Kind) -> Vec<String> {
    let mut tags = vec![match kind {
        Kind::Shader => "shader".to_string(),
        Kind::Preset => "preset".to_string(),
    }];
    if let Some(dir) = path.parent().and_then(Path::file_name) {
        tags.push(dir.to_string_lossy().into_owned());
    }
    tags
}

/// Title, doc comment, parameters and nodes from the loaded graph and its source.
fn describe(e: &mut Entry, l: &Loaded) {
    let g = &l.graph;
    if e.kind == Kind::Shader {
        e.title = g.name.clone();
    }
    e.doc = doc_lines(l);
    for line in &e.doc {
        if let Some(t) = line.trim().strip_prefix("tags:") {
            e.tags.extend(
                t.split([',', ' '])
                    .filter(|w| !w.is_empty())
                    .map(String::from),
            );
        }
    }
    e.nodes = g
        .dag
        .node_weights()
        .filter_map(|n| match n.kind {
            graph::NodeKind::Op(def) => Some(def.name.to_string()),
            graph::NodeKind::Param(_) => None,
        })
        .collect();
    e.nodes.sort();
    e.nodes.dedup();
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

/// The doc comment of the loaded graph's shader as written (indentation kept, so tables and
/// formulas can be laid out); a preset's is its graph's.
fn doc_lines(l: &Loaded) -> Vec<String> {
    let file = l.files.first().and_then(|f| l.lib.sources.find(f));
    file.and_then(|f| l.lib.shaders(f).find(|s| s.name.name == l.graph.name))
        .map(|s| s.doc.iter().map(|d| d.trim_end().to_string()).collect())
        .unwrap_or_default()
}

/// Titles made unique: an entry whose title another shares is named with its file too.
pub fn unique_titles(entries: &mut [Entry]) {
    let count = |t: &str, es: &[Entry]| es.iter().filter(|e| e.title == t).count();
    let repeated: Vec<bool> = entries
        .iter()
        .map(|e| count(&e.title, entries) > 1)
        .collect();
    for (e, rep) in entries.iter_mut().zip(repeated) {
        if rep {
            let file = e
                .path
                .file_name()
                .map(|f| f.to_string_lossy().into_owned())
                .unwrap_or_default();
            e.title = format!("{} ({file})", e.title);
        }
    }
    // Two files of one name in different folders: the folder too.
    let repeated: Vec<bool> = entries
        .iter()
        .map(|e| count(&e.title, entries) > 1)
        .collect();
    for (e, rep) in entries.iter_mut().zip(repeated) {
        if rep {
            e.title = format!("{} in {}", e.title, crate::io::folder(&e.path).display());
        }
    }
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
fn key(path: &Path, shader: Option<&str>, size: u32, l: &Loaded) -> String {
    let mut h = Sha256::new();
    let mut field = |b: &[u8]| {
        h.update((b.len() as u64).to_le_bytes());
        h.update(b);
    };
    field(SWATCH_VERSION.as_bytes());
    field(env!("CARGO_PKG_VERSION").as_bytes());
    field(&size.to_le_bytes());
    field(path.to_string_lossy().as_bytes());
    field(shader.unwrap_or("").as_bytes());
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
