//! The record of a frame sequence, `OUT.frames.json` beside its outputs: for each finished
//! frame its files (name, size, SHA-256), seconds and samples, and the digest of its inputs —
//! the settings and every file the job read (scene, graphs, imports, presets, textures,
//! buffers) — so a farm can tell a finished frame from a missing or a stale one.
//!
//! A frame is recorded after its files are in place (each written atomically), so a killed
//! process leaves at worst a finished frame without its entry, which counts as missing.
//! Several processes of one sequence (the chunks of a farm job) update the one file: each
//! update holds an exclusive lock on `.OUT.frames.json.lock` while it reads the file, adds its
//! entry and replaces the file atomically, so no entry is ever lost.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::io::digest::{sha256, sha256_file};
use crate::io::policy::{self, PathError, Policy};
use crate::io::{self, IoError};

use super::split::FrameRange;

/// The format of the file; a file of another version is refused, never guessed at.
pub const VERSION: u32 = 1;

/// Manifests are small, but 100,000 frames of entries pass the text cap of 16 MiB.
const CAP: u64 = 1 << 28;

#[derive(Debug, thiserror::Error)]
pub enum ManifestError {
    #[error(transparent)]
    Io(#[from] IoError),
    #[error(transparent)]
    Path(#[from] PathError),
    #[error("{}:{line}:{column}: {message}; it is not a frame manifest shadetree can read (delete it to start the record afresh)", path.display())]
    Syntax {
        path: PathBuf,
        line: usize,
        column: usize,
        message: String,
    },
    #[error("{}: a version {found} frame manifest; this shadetree reads version {VERSION}", path.display())]
    Version { path: PathBuf, found: u32 },
}

/// `OUT.frames.json`.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    pub version: u32,
    /// The frames of the latest render of the sequence.
    pub sequence: Option<FrameRange>,
    /// Inputs by their digest ([`Inputs::key`]), each as its frames were rendered from.
    pub inputs: BTreeMap<String, Inputs>,
    pub frames: BTreeMap<i64, Entry>,
}

/// What decides a frame's pixels.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Inputs {
    /// Digest of the program's version and the flags that change pixels.
    pub settings: String,
    /// Digest of every file read, by canonical path.
    pub files: BTreeMap<PathBuf, String>,
}

/// One finished frame.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Entry {
    /// The [`Inputs::key`] it was rendered from.
    pub inputs: String,
    pub seconds: f64,
    /// Camera samples per pixel taken.
    pub samples: u32,
    /// How the frame got its BVH: `reused`, `refitted` or `rebuilt` (see `shared_bvh`).
    #[serde(default)]
    pub bvh: String,
    pub png: Option<Output>,
    pub exr: Option<Output>,
}

/// One output file: relative to the manifest's folder when it lies there, else absolute.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Output {
    pub file: PathBuf,
    pub bytes: u64,
    pub sha256: String,
}

/// Where a frame stands.
#[derive(Clone, Debug, PartialEq)]
pub enum State<'m> {
    /// Its files are intact and its inputs unchanged.
    Done(&'m Entry),
    /// Its files are intact but these inputs changed since (or are gone).
    Stale(&'m Entry, Vec<PathBuf>),
    /// Never recorded, or a file of it is gone or changed: why.
    Missing(&'static str),
}

/// `out/f####.png` -> `out/f####.frames.json`: the pattern with its extension replaced.
pub fn manifest_path(pattern: &Path) -> PathBuf {
    pattern.with_extension("frames.json")
}

/// `.f####.frames.json.lock` beside the manifest (hidden, like the temporary files).
fn lock_path(manifest: &Path) -> PathBuf {
    let mut name = std::ffi::OsString::from(".");
    name.push(manifest.file_name().unwrap_or_default());
    name.push(".lock");
    manifest.with_file_name(name)
}

impl Inputs {
    /// Digests `files` now.
    pub fn collect(settings: &str, files: &[PathBuf]) -> Result<Inputs, PathError> {
        let mut digests = BTreeMap::new();
        for f in files {
            digests.insert(f.clone(), sha256_file(f)?.1);
        }
        Ok(Inputs {
            settings: settings.to_string(),
            files: digests,
        })
    }

    /// The digest of the settings and the files' contents (not their paths: a project moved
    /// as a whole keeps its frames).
    pub fn key(&self) -> String {
        let mut contents: Vec<&str> = self.files.values().map(String::as_str).collect();
        contents.sort_unstable();
        sha256(format!("{}\n{}", self.settings, contents.join("\n")).as_bytes())
    }

    /// The files whose contents differ now from their digest, or that cannot be read.
    pub fn changed(&self) -> Vec<PathBuf> {
        self.files
            .iter()
            .filter(|(f, d)| sha256_file(f).map_or(true, |(_, now)| &now != *d))
            .map(|(f, _)| f.clone())
            .collect()
    }
}

impl Output {
    /// Records `path` as it is now, named as seen from the manifest's folder `dir`.
    pub fn of(path: &Path, dir: &Path) -> Result<Output, PathError> {
        let (bytes, sha256) = sha256_file(path)?;
        let here = policy::same_file(&policy::folder(path).join("x"), &dir.join("x"));
        let file = match path.file_name() {
            Some(name) if here => PathBuf::from(name),
            _ => std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf()),
        };
        Ok(Output {
            file,
            bytes,
            sha256,
        })
    }

    /// Whether the file is still exactly as recorded.
    pub fn intact(&self, dir: &Path) -> bool {
        let path = dir.join(&self.file);
        let size_fits = std::fs::metadata(&path).is_ok_and(|m| m.len() == self.bytes);
        size_fits && sha256_file(&path).is_ok_and(|(_, d)| d == self.sha256)
    }

    /// Whether this records the file `path` (the same name from `dir`) intact.
    fn is(&self, path: &Path, dir: &Path) -> bool {
        policy::same_file(&dir.join(&self.file), path) && self.intact(dir)
    }
}

impl Manifest {
    /// Reads `path`; a missing file is an empty record.
    pub fn load(path: &Path) -> Result<Manifest, ManifestError> {
        let text = match Policy::anywhere().read(path, CAP, "a frame manifest") {
            Ok(bytes) => String::from_utf8_lossy(&bytes).into_owned(),
            Err(PathError::Missing { .. }) => return Ok(Manifest::default()),
            Err(e) => return Err(e.into()),
        };
        let m: Manifest = serde_json::from_str(&text).map_err(|e| ManifestError::Syntax {
            path: path.to_path_buf(),
            line: e.line(),
            column: e.column(),
            message: e.to_string(),
        })?;
        if m.version != VERSION {
            return Err(ManifestError::Version {
                path: path.to_path_buf(),
                found: m.version,
            });
        }
        Ok(m)
    }

    /// Whether `frame` is finished from `inputs` (a key) with every file of `want` (png, exr:
    /// the paths the render would write) intact.
    pub fn complete(&self, frame: i64, inputs: &str, want: [Option<&Path>; 2], dir: &Path) -> bool {
        let Some(e) = self.frames.get(&frame) else {
            return false;
        };
        let has = |o: &Option<Output>, p: Option<&Path>| {
            p.is_none_or(|p| o.as_ref().is_some_and(|o| o.is(p, dir)))
        };
        e.inputs == inputs && has(&e.png, want[0]) && has(&e.exr, want[1])
    }

    /// Where each of `frames` stands, the inputs of each recorded key digested once.
    pub fn states(&self, frames: impl Iterator<Item = i64>, dir: &Path) -> Vec<(i64, State<'_>)> {
        let mut changed: BTreeMap<&str, Vec<PathBuf>> = BTreeMap::new();
        let mut out = Vec::new();
        for f in frames {
            let Some(e) = self.frames.get(&f) else {
                out.push((f, State::Missing("not rendered")));
                continue;
            };
            let outputs = [&e.png, &e.exr];
            if outputs
                .iter()
                .any(|o| o.as_ref().is_some_and(|o| !o.intact(dir)))
            {
                out.push((f, State::Missing("a file of it is gone or changed")));
                continue;
            }
            let now =
                changed
                    .entry(&e.inputs)
                    .or_insert_with(|| match self.inputs.get(&e.inputs) {
                        Some(i) => i.changed(),
                        None => vec![PathBuf::from("(inputs not recorded)")],
                    });
            out.push((
                f,
                if now.is_empty() {
                    State::Done(e)
                } else {
                    State::Stale(e, now.clone())
                },
            ));
        }
        out
    }
}

/// Adds `frame` to the manifest at `path` under its lock, with the sequence and inputs it
/// was rendered from; inputs no frame refers to any more are dropped.
pub fn record(
    path: &Path,
    sequence: FrameRange,
    inputs: &Inputs,
    frame: i64,
    entry: Entry,
) -> Result<(), ManifestError> {
    let _lock = io::lock::lock(&lock_path(path))?;
    let mut m = Manifest::load(path)?;
    m.version = VERSION;
    m.sequence = Some(sequence);
    m.inputs.insert(entry.inputs.clone(), inputs.clone());
    m.frames.insert(frame, entry);
    let used: std::collections::BTreeSet<&String> = m.frames.values().map(|e| &e.inputs).collect();
    m.inputs.retain(|k, _| used.contains(k));
    let text = serde_json::to_string_pretty(&m).unwrap_or_default();
    Ok(io::write_atomic(path, |w| {
        w.write_all(text.as_bytes())?;
        w.write_all(b"\n")
    })?)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entry(dir: &Path, file: &str, inputs: &str) -> Entry {
        std::fs::write(dir.join(file), file).unwrap();
        Entry {
            inputs: inputs.into(),
            seconds: 0.5,
            samples: 4,
            bvh: "reused".into(),
            png: Some(Output::of(&dir.join(file), dir).unwrap()),
            exr: None,
        }
    }

    #[test]
    fn frames_are_done_stale_or_missing() {
        let d = tempfile::tempdir().unwrap();
        let dir = d.path();
        let graph = dir.join("g.shade");
        std::fs::write(&graph, "one").unwrap();
        let inputs = Inputs::collect("s", std::slice::from_ref(&graph)).unwrap();
        let key = inputs.key();
        let path = manifest_path(&dir.join("f####.png"));
        assert_eq!(path.file_name().unwrap(), "f####.frames.json");
        let seq = FrameRange::new(0, 2);
        record(&path, seq, &inputs, 0, entry(dir, "f0000.png", &key)).unwrap();
        record(&path, seq, &inputs, 1, entry(dir, "f0001.png", &key)).unwrap();
        let m = Manifest::load(&path).unwrap();
        assert_eq!(
            m.frames[&0].png.as_ref().unwrap().file,
            Path::new("f0000.png")
        );
        let want = |f: &str| [Some(dir.join(f)), None];
        let w0 = want("f0000.png");
        assert!(m.complete(0, &key, [w0[0].as_deref(), None], dir));
        assert!(!m.complete(0, "other", [w0[0].as_deref(), None], dir));
        assert!(!m.complete(2, &key, [None, None], dir));
        let kinds = |m: &Manifest| {
            m.states(0..3, dir)
                .into_iter()
                .map(|(_, s)| match s {
                    State::Done(_) => "done",
                    State::Stale(..) => "stale",
                    State::Missing(_) => "missing",
                })
                .collect::<Vec<_>>()
        };
        assert_eq!(kinds(&m), ["done", "done", "missing"]);
        std::fs::write(dir.join("f0001.png"), "changed").unwrap();
        assert_eq!(kinds(&m), ["done", "missing", "missing"]);
        std::fs::write(&graph, "two").unwrap();
        assert_eq!(kinds(&m), ["stale", "missing", "missing"]);
        match &m.states(0..1, dir)[0].1 {
            State::Stale(_, files) => assert_eq!(files, std::slice::from_ref(&graph)),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn a_damaged_manifest_is_refused_at_its_line() {
        let d = tempfile::tempdir().unwrap();
        let path = d.path().join("f.frames.json");
        std::fs::write(&path, "{\n  \"version\": 1,\n  \"frames\": 3\n}\n").unwrap();
        let e = Manifest::load(&path).unwrap_err().to_string();
        assert!(e.contains("f.frames.json:3:"), "{e}");
        std::fs::write(&path, "{\"version\": 9, \"inputs\": {}, \"frames\": {}}").unwrap();
        let e = Manifest::load(&path).unwrap_err().to_string();
        assert!(e.contains("a version 9 frame manifest"), "{e}");
    }
}
