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
//!
//! A manifest is untrusted input (anyone who can write the folder can edit it): it is read
//! only as a regular file, never through a symlink; every frame file it names is a plain name
//! in its own folder, and a frame file counts only as a regular file, never a symlink; its
//! sequence is checked before it drives a loop; and an input file it names is read only when
//! the path policy allows it, judged from the path as written, so a guessed digest of a file
//! elsewhere cannot be confirmed.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::budget::{self, Limit, OverBudget};
use crate::io::{self, sha256, sha256_file, IoError, PathError, Policy};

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
    /// A field holding what no render writes: a damaged or tampered record.
    #[error("{}: `{field}` {message}: not a frame manifest shadetree wrote (delete it to start the record afresh)", path.display())]
    Field {
        path: PathBuf,
        field: String,
        message: String,
    },
    /// A file the manifest names that this call may not read (it was not read).
    #[error("{}: `{field}`: {source}", path.display())]
    Refused {
        path: PathBuf,
        field: String,
        source: PathError,
    },
    #[error(transparent)]
    Budget(#[from] OverBudget),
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

/// `Ok` if every frame may update the manifest at `path`: the manifest and its lock file are
/// regular, writable files or new names (so a render finds out before its first frame).
pub fn check_replaceable(path: &Path) -> Result<(), PathError> {
    io::check_output(path)?;
    io::check_output(&lock_path(path))
}

/// Whether `file` lies in the folder `dir` (a manifest records only files beside it).
pub fn in_folder(file: &Path, dir: &Path) -> bool {
    io::same_file(&io::folder(file).join("x"), &dir.join("x"))
}

/// Whether `file` is one plain name, as [`Output::of`] records a file beside the manifest.
fn plain_name(file: &Path) -> bool {
    let mut parts = file.components();
    matches!(parts.next(), Some(std::path::Component::Normal(_))) && parts.next().is_none()
}

/// A name from a manifest (untrusted), for a message: control characters escaped.
pub fn shown(p: &Path) -> String {
    crate::io::escape_line(&p.display().to_string()).into_owned()
}

/// The digests of input files read so far (`None`: unreadable), so each is read once however
/// many recorded inputs name it.
type Digests<'m> = BTreeMap<&'m Path, Option<String>>;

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

    /// The files whose contents differ now from their digest, or that cannot be read; each
    /// file is digested once into `digests`.
    fn changed<'m>(&'m self, digests: &mut Digests<'m>) -> Vec<PathBuf> {
        self.files
            .iter()
            .filter(|(f, d)| {
                let now = digests
                    .entry(f.as_path())
                    .or_insert_with(|| sha256_file(f).ok().map(|(_, d)| d));
                now.as_ref() != Some(*d)
            })
            .map(|(f, _)| f.clone())
            .collect()
    }
}

impl Output {
    /// Records `path` as it is now, named as seen from the manifest's folder `dir`.
    pub fn of(path: &Path, dir: &Path) -> Result<Output, PathError> {
        let (bytes, sha256) = sha256_file(path)?;
        let file = match path.file_name() {
            Some(name) if in_folder(path, dir) => PathBuf::from(name),
            _ => std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf()),
        };
        Ok(Output {
            file,
            bytes,
            sha256,
        })
    }

    /// Whether the file is still exactly as recorded, and still a regular file: a symlink in
    /// its place (even to the same bytes) is not the file this process wrote.
    pub fn intact(&self, dir: &Path) -> bool {
        self.intact_in(dir, &mut BTreeMap::new())
    }

    /// [`Output::intact`], each file digested once into `digests` (many entries may name one).
    fn intact_in(&self, dir: &Path, digests: &mut BTreeMap<PathBuf, Option<String>>) -> bool {
        let path = dir.join(&self.file);
        let regular = std::fs::symlink_metadata(&path);
        if !regular.is_ok_and(|m| m.is_file() && m.len() == self.bytes) {
            return false;
        }
        let now = digests
            .entry(path)
            .or_insert_with_key(|p| sha256_file(p).ok().map(|(_, d)| d));
        now.as_deref() == Some(self.sha256.as_str())
    }

    /// Whether this records the file `path` (the same name from `dir`) intact.
    fn is(&self, path: &Path, dir: &Path) -> bool {
        io::same_file(&dir.join(&self.file), path) && self.intact(dir)
    }
}

impl Manifest {
    /// Reads and checks `path` (a regular file, never a symlink); a missing file is an empty
    /// record.
    pub fn load(path: &Path) -> Result<Manifest, ManifestError> {
        match io::check_regular(path) {
            Err(PathError::Missing { .. }) => return Ok(Manifest::default()),
            other => other?,
        }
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
        m.check_fields(path)?;
        Ok(m)
    }

    /// Refuses what no render writes: a sequence that is empty or never ends, a frame file
    /// other than a plain name beside the manifest, an input path not written canonically.
    fn check_fields(&self, path: &Path) -> Result<(), ManifestError> {
        let bad = |field: String, message: String| ManifestError::Field {
            path: path.to_path_buf(),
            field,
            message,
        };
        if let Some(s) = self.sequence.filter(|s| !s.is_valid()) {
            return Err(if s.step < 1 {
                bad("sequence.step".into(), format!("is {}, below 1", s.step))
            } else {
                let message = format!("{} is after `sequence.last` {}", s.first, s.last);
                bad("sequence.first".into(), message)
            });
        }
        for (frame, e) in &self.frames {
            for (kind, o) in [("png", &e.png), ("exr", &e.exr)] {
                if let Some(o) = o.as_ref().filter(|o| !plain_name(&o.file)) {
                    let message = format!(
                        "`{}` is not a file name in the manifest's folder",
                        shown(&o.file)
                    );
                    return Err(bad(format!("frames.{frame}.{kind}.file"), message));
                }
            }
        }
        for (key, inputs) in &self.inputs {
            if let Some(f) = inputs.files.keys().find(|f| !io::canonical_form(f)) {
                let message = format!("`{}` is not a canonical path", shown(f));
                return Err(bad(
                    format!("inputs.{}.files", crate::io::escape_line(key)),
                    message,
                ));
            }
        }
        Ok(())
    }

    /// Refuses an input file `policy` may not read, judged from its path as written before
    /// anything is looked at (so the answer is the same whatever the file holds), then with
    /// symlinks resolved. A missing or unreadable file is no refusal: it counts as changed.
    fn check_inputs(&self, path: &Path, policy: &Policy) -> Result<(), ManifestError> {
        for (key, inputs) in &self.inputs {
            for f in inputs.files.keys() {
                let refused = if !policy.names_within(f) {
                    Some(PathError::Outside {
                        path: f.clone(),
                        dir: io::folder(f),
                    })
                } else {
                    match policy.check(f) {
                        Ok(_) | Err(PathError::Missing { .. } | PathError::Read { .. }) => None,
                        Err(e) => Some(e),
                    }
                };
                if let Some(source) = refused {
                    return Err(ManifestError::Refused {
                        path: path.to_path_buf(),
                        field: format!("inputs.{}.files", crate::io::escape_line(key)),
                        source,
                    });
                }
            }
        }
        Ok(())
    }

    /// What `farm status` reports: where each frame of `seq` stands (the manifest at `path`
    /// read by [`Manifest::load`]), once `seq` fits the frame budget (`what` names where it
    /// came from) and every input file it names is one `policy` may read. Nothing is read
    /// before both checks pass.
    pub fn status(
        &self,
        path: &Path,
        seq: FrameRange,
        what: &str,
        policy: &Policy,
    ) -> Result<Vec<(i64, State<'_>)>, ManifestError> {
        budget::check(Limit::Frames, seq.count(), what)?;
        self.check_inputs(path, policy)?;
        Ok(self.states(seq.frames(0..seq.count()), &io::folder(path)))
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

    /// Where each of `frames` stands, each frame file and input file digested once.
    pub fn states(&self, frames: impl Iterator<Item = i64>, dir: &Path) -> Vec<(i64, State<'_>)> {
        let mut changed: BTreeMap<&str, Vec<PathBuf>> = BTreeMap::new();
        let mut digests = Digests::new();
        let mut files = BTreeMap::new();
        let mut out = Vec::new();
        for f in frames {
            let Some(e) = self.frames.get(&f) else {
                out.push((f, State::Missing("not rendered")));
                continue;
            };
            let outputs = [&e.png, &e.exr];
            if outputs
                .iter()
                .any(|o| o.as_ref().is_some_and(|o| !o.intact_in(dir, &mut files)))
            {
                out.push((f, State::Missing("a file of it is gone or changed")));
                continue;
            }
            let now =
                changed
                    .entry(&e.inputs)
                    .or_insert_with(|| match self.inputs.get(&e.inputs) {
                        Some(i) => i.changed(&mut digests),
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
    let _lock = io::lock(&lock_path(path))?;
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
    fn a_tampered_manifest_is_refused_at_its_field_before_anything_is_read() {
        let d = tempfile::tempdir().unwrap();
        let path = d.path().join("f.frames.json");
        let with = |seq: &str, inputs: &str, file: &str| {
            let text = format!(
                r#"{{"version": 1, "sequence": {seq}, "inputs": {inputs}, "frames": {{"2": {{
                    "inputs": "k", "seconds": 0, "samples": 1,
                    "png": {{"file": "{file}", "bytes": 0, "sha256": ""}}, "exr": null}}}}}}"#
            );
            std::fs::write(&path, text).unwrap();
            Manifest::load(&path).map_err(|e| e.to_string())
        };
        let seq = r#"{"first": 0, "last": 3, "step": 1}"#;
        let field = |e: Result<Manifest, String>| {
            let e = e.unwrap_err();
            e.split('`').nth(1).unwrap_or_default().to_string()
        };
        assert_eq!(
            field(with(r#"{"first": 0, "last": 3, "step": 0}"#, "{}", "f.png")),
            "sequence.step"
        );
        assert_eq!(
            field(with(r#"{"first": 4, "last": 3, "step": 1}"#, "{}", "f.png")),
            "sequence.first"
        );
        assert_eq!(field(with(seq, "{}", "../f.png")), "frames.2.png.file");
        assert_eq!(field(with(seq, "{}", "/f.png")), "frames.2.png.file");
        let rel = r#"{"k": {"settings": "", "files": {"a/b": ""}}}"#;
        assert_eq!(field(with(seq, rel, "f.png")), "inputs.k.files");
        // Outside the policy's roots: refused by name, however the file reads.
        let outside = r#"{"k": {"settings": "", "files": {"/etc/passwd": ""}}}"#;
        let m = with(seq, outside, "f.png").unwrap();
        let root = std::fs::canonicalize(d.path()).unwrap();
        let e = m
            .status(&path, FrameRange::new(0, 3), "x", &Policy::within([root]))
            .unwrap_err();
        assert!(
            matches!(e, ManifestError::Refused { ref field, .. } if field == "inputs.k.files"),
            "{e}"
        );
        let states = m
            .status(&path, FrameRange::new(0, 3), "x", &Policy::anywhere())
            .unwrap();
        assert!(matches!(states[2].1, State::Missing(_)), "{states:?}");
        let e = m.status(&path, FrameRange::new(0, 1 << 40), "x", &Policy::anywhere());
        assert!(matches!(e, Err(ManifestError::Budget(_))));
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
