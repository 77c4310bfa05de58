//! The one path policy every reader and writer goes through.
//!
//! Reading: a path named inside a file resolves against that file's folder, and (symlinks
//! resolved first) must lie under one of the allowed roots: the root of each file given on the
//! command line ([`root_of`]: its project's folder, else its own folder) and every
//! `--allow-path` folder. The working directory is not a root: run from a home folder, a scene
//! there still reads only below its own project. Only regular files are opened — never a device, a FIFO or a
//! folder — and every read stops at a size cap, so `/dev/zero` or a 100 GB file cannot eat the
//! memory.
//!
//! Writing: only a regular file or a new name is replaced (never a device node, a folder, a
//! symlink or a read-only file), and a path named by a file (a recipe's `output`) must stay under
//! that file's folder.
//!
//! The roots are process-wide: the CLI installs them once ([`install`]); library users that
//! install nothing read anywhere (still only regular files, still capped).

use std::collections::BTreeSet;
use std::fs::File;
use std::io::Read;
use std::path::{Component, Path, PathBuf};
use std::sync::{Arc, Mutex, RwLock, Weak};

/// Why a path may not be read or written.
#[derive(Debug, thiserror::Error)]
pub enum PathError {
    #[error("`{}` does not exist", path.display())]
    Missing { path: PathBuf },
    #[error(
        "`{}` is outside the folders this job may read; pass `--allow-path {}` to allow it",
        path.display(),
        dir.display()
    )]
    Outside { path: PathBuf, dir: PathBuf },
    #[error(
        "`{}` is outside `{}`, the folder of the file that names it; give the output with -o",
        path.display(),
        dir.display()
    )]
    OutputOutside { path: PathBuf, dir: PathBuf },
    #[error("`{}` is not a regular file (it is {kind})", path.display())]
    NotRegular { path: PathBuf, kind: &'static str },
    #[error("`{}` is read-only; it is not replaced", path.display())]
    ReadOnly { path: PathBuf },
    #[error(
        "`{}` has {size} bytes, over the limit of {cap} bytes for {what}; pass --no-limits if you mean it",
        path.display()
    )]
    TooLarge {
        path: PathBuf,
        size: u64,
        cap: u64,
        what: &'static str,
    },
    #[error(
        "`{}` is also an input of this command (`{}`); it is not replaced: write the output elsewhere",
        path.display(),
        input.display()
    )]
    ReplacesInput { path: PathBuf, input: PathBuf },
    #[error("cannot read `{}`: {source}", path.display())]
    Read {
        path: PathBuf,
        source: std::io::Error,
    },
}

/// Byte caps of the files read (each also bounded by the budget's `file_bytes`).
pub mod cap {
    /// `.shade` files, presets, JSON graphs, recipes.
    pub const TEXT: u64 = 16 << 20;
    /// PNG, JPEG and OpenEXR images.
    pub const IMAGE: u64 = 512 << 20;
    /// `.gltf` and `.glb` files (buffers are capped by their declared `byteLength`).
    pub const GLTF: u64 = 1 << 30;
}

/// The folders reads may come from: `None` reads anywhere (a library user that installed
/// nothing), `Some` only below those roots, so a command that names no file reads nothing.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Policy {
    roots: Option<Vec<PathBuf>>,
}

/// The file whose folder is a project's root: files below it may name each other.
pub const PROJECT_FILE: &str = "shadetree.toml";

static CURRENT: RwLock<Option<Policy>> = RwLock::new(None);

/// The recorders of the jobs in progress (a dropped [`Reads`] leaves a dead entry, cleared at
/// the next start).
static RECORDERS: Mutex<Vec<Weak<Mutex<Noted>>>> = Mutex::new(Vec::new());

#[derive(Debug, Default)]
struct Noted {
    /// Files a check let through, by canonical path.
    read: BTreeSet<PathBuf>,
    /// Files a check refused or could not find, as named: a fix to them (the file written,
    /// its folder made) is worth watching for.
    tried: BTreeSet<PathBuf>,
}

/// The files one job reads: started before the job loads anything, it notes every file the
/// policy checks from then on, on any thread, until it is dropped. A job's record digests
/// [`Reads::files`]; a live preview watches [`Reads::watched`]. Jobs that overlap in one
/// process (a gallery's swatches) each note the other's reads too: a superset, never less.
#[derive(Clone, Debug)]
pub struct Reads(Arc<Mutex<Noted>>);

impl Reads {
    pub fn start() -> Reads {
        let noted = Arc::new(Mutex::new(Noted::default()));
        let mut all = RECORDERS.lock().unwrap_or_else(|e| e.into_inner());
        all.retain(|w| w.strong_count() > 0);
        all.push(Arc::downgrade(&noted));
        Reads(noted)
    }

    /// The canonical path of every file the job was allowed to read so far (its inputs:
    /// scene, graphs and their imports, presets, textures, buffers), sorted.
    pub fn files(&self) -> Vec<PathBuf> {
        let noted = self.0.lock().unwrap_or_else(|e| e.into_inner());
        noted.read.iter().cloned().collect()
    }

    /// The files read and the files the job tried to read but could not, sorted, once each.
    pub fn watched(&self) -> Vec<PathBuf> {
        let noted = self.0.lock().unwrap_or_else(|e| e.into_inner());
        let all: BTreeSet<&PathBuf> = noted.read.iter().chain(&noted.tried).collect();
        all.into_iter().cloned().collect()
    }
}

/// Notes a checked file in every recorder in progress: `Ok` its canonical path, `Err` the
/// path as named.
fn note(checked: Result<&Path, &Path>) {
    let all = RECORDERS.lock().unwrap_or_else(|e| e.into_inner());
    for noted in all.iter().filter_map(Weak::upgrade) {
        let mut n = noted.lock().unwrap_or_else(|e| e.into_inner());
        match checked {
            Ok(p) => n.read.insert(p.to_path_buf()),
            Err(p) => n.tried.insert(p.to_path_buf()),
        };
    }
}

/// Makes `policy` the one every reader of this process checks.
pub fn install(policy: Policy) {
    *CURRENT.write().unwrap_or_else(|e| e.into_inner()) = Some(policy);
}

/// The installed policy (anywhere, if none was installed).
pub fn current() -> Policy {
    CURRENT
        .read()
        .unwrap_or_else(|e| e.into_inner())
        .clone()
        .unwrap_or_default()
}

/// The root a file given on the command line opens: the nearest folder at or above the file's
/// own that holds a [`PROJECT_FILE`] (so a project's files may name each other, as typst's
/// `--root` allows), else the file's own folder. A folder given opens itself the same way.
pub fn root_of(file: &Path) -> PathBuf {
    let dir = canonical_or_absolute(&if file.is_dir() {
        file.to_path_buf()
    } else {
        folder(file)
    });
    dir.ancestors()
        .find(|d| d.join(PROJECT_FILE).is_file())
        .unwrap_or(&dir)
        .to_path_buf()
}

/// The folder of `file` (`.` for a bare name).
pub fn folder(file: &Path) -> PathBuf {
    match file.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// `name` as named inside `file`: relative names start at `file`'s folder.
pub fn resolve(file: &Path, name: &Path) -> PathBuf {
    folder(file).join(name)
}

/// Whether `path` is written as a canonical path is: absolute, without `..` (a `.` inside is
/// no step, as `Path::components` reads it).
pub fn canonical_form(path: &Path) -> bool {
    path.is_absolute()
        && path
            .components()
            .all(|c| matches!(c, Component::RootDir | Component::Normal(_)))
}

/// A failed look-up of `path`: missing, or unreadable for the system's reason.
fn lookup_error(path: &Path, e: std::io::Error) -> PathError {
    match e.kind() {
        std::io::ErrorKind::NotFound => PathError::Missing {
            path: path.to_path_buf(),
        },
        _ => PathError::Read {
            path: path.to_path_buf(),
            source: e,
        },
    }
}

fn canonical_or_absolute(p: &Path) -> PathBuf {
    std::fs::canonicalize(p)
        .or_else(|_| std::path::absolute(p))
        .unwrap_or_else(|_| p.to_path_buf())
}

impl Policy {
    /// Reads anywhere (still only regular files, still capped).
    pub fn anywhere() -> Policy {
        Policy::default()
    }

    /// Reads only under `roots` (resolved to their canonical form); none at all for an empty
    /// list.
    pub fn within(roots: impl IntoIterator<Item = PathBuf>) -> Policy {
        let mut out = Policy {
            roots: Some(Vec::new()),
        };
        for r in roots {
            out.add_root(&r);
        }
        out
    }

    /// Allows `dir` too (a policy that reads anywhere stays so).
    pub fn add_root(&mut self, dir: &Path) {
        let r = canonical_or_absolute(dir);
        if let Some(roots) = self.roots.as_mut().filter(|roots| !roots.contains(&r)) {
            roots.push(r);
        }
    }

    /// The allowed roots (empty for a policy that reads anywhere).
    pub fn roots(&self) -> &[PathBuf] {
        self.roots.as_deref().unwrap_or_default()
    }

    /// The canonical path of `path` if it is a regular file inside the roots; noted, either
    /// way, by the [`Reads`] in progress.
    pub fn check(&self, path: &Path) -> Result<PathBuf, PathError> {
        let checked = self.check_unnoted(path);
        note(checked.as_deref().map_err(|_| path));
        checked
    }

    fn check_unnoted(&self, path: &Path) -> Result<PathBuf, PathError> {
        let full = std::fs::canonicalize(path).map_err(|e| lookup_error(path, e))?;
        if self
            .roots
            .as_ref()
            .is_some_and(|roots| !roots.iter().any(|r| full.starts_with(r)))
        {
            return Err(PathError::Outside {
                path: path.to_path_buf(),
                dir: folder(&full),
            });
        }
        let meta = std::fs::metadata(&full).map_err(|source| PathError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        if !meta.is_file() {
            return Err(PathError::NotRegular {
                path: path.to_path_buf(),
                kind: kind_of(&meta.file_type()),
            });
        }
        Ok(full)
    }

    /// Whether `path`, as written, lies under a root (or no root is set): absolute, no `..`,
    /// nothing resolved and nothing read. For paths an untrusted record names, refused
    /// before any look at the file, so the refusal says nothing about what is there.
    pub fn names_within(&self, path: &Path) -> bool {
        self.roots
            .as_ref()
            .is_none_or(|roots| canonical_form(path) && roots.iter().any(|r| path.starts_with(r)))
    }

    /// The bytes of `path` (checked as by [`Policy::check`]), refused above `cap` bytes.
    pub fn read(&self, path: &Path, cap: u64, what: &'static str) -> Result<Vec<u8>, PathError> {
        let full = self.check(path)?;
        // The per-kind caps belong to the budget: `--no-limits` lifts them with the rest.
        let budget = crate::budget::current().file_bytes;
        let cap = if budget == u64::MAX {
            budget
        } else {
            cap.min(budget)
        };
        read_capped(path, &full, cap, what)
    }

    /// The first `len` bytes of `path` (fewer if it is shorter): for glTF buffers, whose
    /// declared `byteLength` is the cap (itself bounded by the budget's file size).
    pub fn read_first(&self, path: &Path, len: u64) -> Result<Vec<u8>, PathError> {
        let full = self.check(path)?;
        let len = len.min(crate::budget::current().file_bytes);
        let err = |source| PathError::Read {
            path: path.to_path_buf(),
            source,
        };
        let file = File::open(&full).map_err(err)?;
        let mut bytes = Vec::new();
        file.take(len).read_to_end(&mut bytes).map_err(err)?;
        Ok(bytes)
    }

    /// [`Policy::read`] as UTF-8 text (a bad byte is an I/O error of kind `InvalidData`).
    pub fn read_text(&self, path: &Path, what: &'static str) -> Result<String, PathError> {
        let bytes = self.read(path, cap::TEXT, what)?;
        String::from_utf8(bytes).map_err(|e| PathError::Read {
            path: path.to_path_buf(),
            source: std::io::Error::new(std::io::ErrorKind::InvalidData, e.utf8_error()),
        })
    }
}

/// Reads `full` (already checked), refusing more than `cap` bytes even if it grows meanwhile.
fn read_capped(
    path: &Path,
    full: &Path,
    cap: u64,
    what: &'static str,
) -> Result<Vec<u8>, PathError> {
    let cap = cap.min(crate::budget::current().file_bytes);
    let err = |source| PathError::Read {
        path: path.to_path_buf(),
        source,
    };
    let file = File::open(full).map_err(err)?;
    let meta = file.metadata().map_err(err)?;
    if !meta.is_file() {
        return Err(PathError::NotRegular {
            path: path.to_path_buf(),
            kind: kind_of(&meta.file_type()),
        });
    }
    let too_large = |size| PathError::TooLarge {
        path: path.to_path_buf(),
        size,
        cap,
        what,
    };
    if meta.len() > cap {
        return Err(too_large(meta.len()));
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.take(cap.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(err)?;
    if bytes.len() as u64 > cap {
        return Err(too_large(bytes.len() as u64));
    }
    Ok(bytes)
}

fn kind_of(t: &std::fs::FileType) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    if t.is_dir() {
        "a folder"
    } else if t.is_char_device() || t.is_block_device() {
        "a device"
    } else if t.is_fifo() {
        "a pipe"
    } else if t.is_socket() {
        "a socket"
    } else {
        "not a file"
    }
}

/// `Ok` if `path` itself, not what a symlink points at, is a regular file: for the files of a
/// record this process wrote (never symlinks), so a link planted in their place is refused.
pub fn check_regular(path: &Path) -> Result<(), PathError> {
    let meta = std::fs::symlink_metadata(path).map_err(|e| lookup_error(path, e))?;
    regular(path, &meta.file_type())
}

/// `Ok` for a regular file; else what `path` is, a symlink named as such (for metadata read
/// without following links).
fn regular(path: &Path, t: &std::fs::FileType) -> Result<(), PathError> {
    if t.is_file() {
        return Ok(());
    }
    Err(PathError::NotRegular {
        path: path.to_path_buf(),
        kind: if t.is_symlink() {
            "a symbolic link"
        } else {
            kind_of(t)
        },
    })
}

/// `Ok` if writing `path` would replace only a regular, writable file or create a new name.
pub fn check_output(path: &Path) -> Result<(), PathError> {
    let meta = match std::fs::symlink_metadata(path) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(lookup_error(path, e)),
    };
    regular(path, &meta.file_type())?;
    if meta.permissions().readonly() {
        return Err(PathError::ReadOnly {
            path: path.to_path_buf(),
        });
    }
    Ok(())
}

/// `Ok` if writing `output` would replace only what [`check_output`] allows and none of
/// `inputs`: the same file by any name (a relative or `./` spelling, a hard link, a symlink to
/// it), compared by device and inode where the output exists and by canonical path otherwise.
pub fn check_output_apart<'a>(
    output: &Path,
    inputs: impl IntoIterator<Item = &'a Path>,
) -> Result<(), PathError> {
    check_output(output)?;
    use std::os::unix::fs::MetadataExt;
    let id = |p: &Path| std::fs::metadata(p).ok().map(|m| (m.dev(), m.ino()));
    let out_id = id(output);
    for input in inputs {
        let same = match (out_id, id(input)) {
            (Some(o), Some(i)) => o == i,
            _ => same_file(output, input),
        };
        if same {
            return Err(PathError::ReplacesInput {
                path: output.to_path_buf(),
                input: input.to_path_buf(),
            });
        }
    }
    Ok(())
}

/// `Ok` if `joined` (an output named inside `file`, already joined to its folder) stays under
/// `file`'s folder.
pub fn output_within(file: &Path, joined: &Path) -> Result<(), PathError> {
    let dir = folder(file);
    let lexical = |p: &Path| {
        let mut out = PathBuf::new();
        for c in std::path::absolute(p)
            .unwrap_or_else(|_| p.to_path_buf())
            .components()
        {
            match c {
                Component::ParentDir => {
                    out.pop();
                }
                Component::CurDir => {}
                other => out.push(other),
            }
        }
        out
    };
    let (base, target) = (lexical(&dir), lexical(joined));
    // A folder on the way that is a symlink may lead out: compare canonical parents too.
    let parent = target.parent().map(canonical_or_absolute);
    let base_real = canonical_or_absolute(&base);
    if !target.starts_with(&base) || parent.is_some_and(|p| !p.starts_with(&base_real)) {
        return Err(PathError::OutputOutside {
            path: joined.to_path_buf(),
            dir,
        });
    }
    Ok(())
}

/// Whether `a` and `b` name the same file (existing or not).
pub fn same_file(a: &Path, b: &Path) -> bool {
    let norm = |p: &Path| {
        let parent = canonical_or_absolute(&folder(p));
        parent.join(p.file_name().unwrap_or_default())
    };
    norm(a) == norm(b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_recorder_notes_the_checks_made_while_it_lives() {
        let dir = tempfile::tempdir().unwrap();
        let (inside, outside) = (dir.path().join("in"), dir.path().join("out"));
        std::fs::create_dir_all(&inside).unwrap();
        std::fs::create_dir_all(&outside).unwrap();
        for f in [
            inside.join("a.txt"),
            inside.join("b.txt"),
            outside.join("c.txt"),
        ] {
            std::fs::write(f, "x").unwrap();
        }
        let p = Policy::within([inside.clone()]);
        let early = Reads::start();
        p.check(&inside.join("a.txt")).unwrap();
        let late = Reads::start();
        p.check(&inside.join("b.txt")).unwrap();
        let _ = p.check(&outside.join("c.txt")).unwrap_err();
        let _ = p.check(&inside.join("missing.txt")).unwrap_err();
        drop(late.clone());
        let canonical = |f: &str| std::fs::canonicalize(inside.join(f)).unwrap();
        // Other tests' recorders and checks may run meanwhile: only this folder is asserted.
        let mine = |files: Vec<PathBuf>| -> Vec<PathBuf> {
            files
                .into_iter()
                .filter(|f| {
                    f.starts_with(dir.path())
                        || f.starts_with(std::fs::canonicalize(dir.path()).unwrap())
                })
                .collect()
        };
        assert_eq!(
            mine(early.files()),
            [canonical("a.txt"), canonical("b.txt")]
        );
        assert_eq!(mine(late.files()), [canonical("b.txt")]);
        // A recorder also keeps the files it could not read, as named: worth watching.
        let mut watched = vec![
            canonical("b.txt"),
            inside.join("missing.txt"),
            outside.join("c.txt"),
        ];
        watched.sort();
        assert_eq!(mine(late.watched()), watched);
        drop(late);
        p.check(&inside.join("a.txt")).unwrap();
        assert_eq!(
            mine(early.files()),
            [canonical("a.txt"), canonical("b.txt")]
        );
    }

    #[test]
    fn reads_inside_the_roots_and_refuses_outside() {
        let dir = tempfile::tempdir().unwrap();
        let (inside, outside) = (dir.path().join("in"), dir.path().join("out"));
        std::fs::create_dir_all(&inside).unwrap();
        std::fs::create_dir_all(&outside).unwrap();
        std::fs::write(inside.join("a.txt"), "abc").unwrap();
        std::fs::write(outside.join("b.txt"), "secret").unwrap();
        let p = Policy::within([inside.clone()]);
        assert_eq!(p.read(&inside.join("a.txt"), 10, "x").unwrap(), b"abc");
        let e = p.read(&inside.join("../out/b.txt"), 10, "x").unwrap_err();
        assert!(matches!(e, PathError::Outside { .. }), "{e}");
        // A symlink inside pointing out is resolved before the check.
        std::os::unix::fs::symlink(outside.join("b.txt"), inside.join("link.txt")).unwrap();
        let e = p.read(&inside.join("link.txt"), 10, "x").unwrap_err();
        assert!(matches!(e, PathError::Outside { .. }), "{e}");
    }

    #[test]
    fn refuses_devices_folders_and_files_over_the_cap() {
        let p = Policy::anywhere();
        let e = p.read(Path::new("/dev/zero"), 10, "x").unwrap_err();
        assert_eq!(
            e.to_string(),
            "`/dev/zero` is not a regular file (it is a device)"
        );
        let dir = tempfile::tempdir().unwrap();
        let e = p.read(dir.path(), 10, "x").unwrap_err();
        assert!(matches!(
            e,
            PathError::NotRegular {
                kind: "a folder",
                ..
            }
        ));
        let f = dir.path().join("big");
        std::fs::write(&f, [0u8; 11]).unwrap();
        let e = p.read(&f, 10, "a test").unwrap_err();
        assert!(
            e.to_string().ends_with(
                "has 11 bytes, over the limit of 10 bytes for a test; pass --no-limits if you mean it"
            ),
            "{e}"
        );
    }

    #[test]
    fn outputs_named_by_a_file_stay_in_its_folder() {
        let dir = tempfile::tempdir().unwrap();
        let recipe = dir.path().join("r.toml");
        let at = |name: &str| output_within(&recipe, &dir.path().join(name));
        assert!(at("a/../b.png").is_ok());
        assert!(at("b.png").is_ok());
        for bad in ["../x.png", "/tmp/x.png", "a/../../x.png"] {
            let e = at(bad).unwrap_err();
            assert!(matches!(e, PathError::OutputOutside { .. }), "{bad}: {e}");
        }
    }

    #[test]
    fn names_are_judged_as_written_and_links_are_not_regular() {
        let p = Policy::within([PathBuf::from("/")]);
        assert!(p.names_within(Path::new("/etc/x")));
        let dir = tempfile::tempdir().unwrap();
        let root = std::fs::canonicalize(dir.path()).unwrap();
        let p = Policy::within([root.clone()]);
        assert!(p.names_within(&root.join("a/b.png")));
        for bad in ["../x", "a/../../x", "a/.."] {
            assert!(!p.names_within(&root.join(bad)), "{bad}");
        }
        assert!(!p.names_within(Path::new("/etc/shadow")));
        assert!(!p.names_within(Path::new("b.png")));
        assert!(Policy::anywhere().names_within(Path::new("../x")));
        std::fs::write(root.join("f"), "x").unwrap();
        std::os::unix::fs::symlink(root.join("f"), root.join("l")).unwrap();
        assert!(check_regular(&root.join("f")).is_ok());
        let e = check_regular(&root.join("l")).unwrap_err().to_string();
        assert!(
            e.ends_with("is not a regular file (it is a symbolic link)"),
            "{e}"
        );
        assert!(matches!(
            check_regular(&root.join("none")),
            Err(PathError::Missing { .. })
        ));
        assert!(check_regular(&root).is_err());
    }

    #[test]
    fn only_regular_writable_files_are_replaced() {
        let dir = tempfile::tempdir().unwrap();
        assert!(check_output(&dir.path().join("new.png")).is_ok());
        assert!(check_output(Path::new("/dev/null")).is_err());
        let ro = dir.path().join("ro.png");
        std::fs::write(&ro, "x").unwrap();
        let mut perm = std::fs::metadata(&ro).unwrap().permissions();
        perm.set_readonly(true);
        std::fs::set_permissions(&ro, perm).unwrap();
        assert!(matches!(check_output(&ro), Err(PathError::ReadOnly { .. })));
        std::os::unix::fs::symlink(&ro, dir.path().join("l.png")).unwrap();
        assert!(check_output(&dir.path().join("l.png")).is_err());
        assert!(same_file(
            &dir.path().join("x.png"),
            &dir.path().join("./x.png")
        ));
    }

    #[test]
    fn an_output_never_names_an_input() {
        let dir = tempfile::tempdir().unwrap();
        let (a, b) = (dir.path().join("a.png"), dir.path().join("b.png"));
        std::fs::write(&a, "a").unwrap();
        std::fs::hard_link(&a, dir.path().join("hard.png")).unwrap();
        let dotted = dir.path().join("sub/../a.png");
        std::fs::create_dir(dir.path().join("sub")).unwrap();
        for out in [a.clone(), dotted, dir.path().join("hard.png")] {
            let e = check_output_apart(&out, [b.as_path(), a.as_path()]).unwrap_err();
            assert!(
                matches!(e, PathError::ReplacesInput { .. }),
                "{}",
                out.display()
            );
        }
        assert!(check_output_apart(&b, [a.as_path()]).is_ok());
        // A new name is compared by path: not yet a file, still not an input.
        assert!(check_output_apart(&dir.path().join("new.png"), [b.as_path()]).is_ok());
        let e = check_output_apart(&b, [b.as_path()]).unwrap_err();
        assert_eq!(
            e.to_string(),
            format!(
                "`{0}` is also an input of this command (`{0}`); it is not replaced: write the output elsewhere",
                b.display()
            )
        );
    }
}
