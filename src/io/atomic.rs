//! Replace a file atomically: readers see the old file or the complete new one, never a part.

use std::fs::{self, File, OpenOptions};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use super::IoError;

/// Distinguishes temporary files of concurrent writes within this process.
static SEQUENCE: AtomicU64 = AtomicU64::new(0);

/// Writes `path` through `write`: the bytes go to a uniquely named temporary file in the same
/// directory, which is flushed, fsynced and renamed over `path`.
///
/// On any error the temporary file is removed and an existing file at `path` is left untouched.
/// The directory must exist; a missing one is reported as [`IoError::MissingDir`].
pub fn write_atomic(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> Result<(), IoError> {
    let name = path.file_name().ok_or_else(|| IoError::NoFileName {
        path: path.to_path_buf(),
    })?;
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    super::policy::check_output(path)?;
    if !dir.is_dir() {
        return Err(IoError::MissingDir {
            dir: dir.to_path_buf(),
        });
    }
    let os = |step| {
        move |source| IoError::Os {
            path: path.to_path_buf(),
            step,
            source,
        }
    };
    let (tmp_path, file) = create_temp(dir, name).map_err(os("create a temporary file for"))?;
    let result = fill(file, write)
        .and_then(|()| fs::rename(&tmp_path, path).map_err(|e| ("rename into", e)));
    result.map_err(|(step, source)| {
        // Best effort: the original error matters more than a failed clean-up.
        let _ = fs::remove_file(&tmp_path);
        os(step)(source)
    })
}

/// Runs the caller's writer into the temporary file and makes the bytes durable.
fn fill(
    file: File,
    write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> Result<(), (&'static str, io::Error)> {
    let mut out = BufWriter::new(file);
    write(&mut out).map_err(|e| ("write", e))?;
    let file = out.into_inner().map_err(|e| ("write", e.into_error()))?;
    file.sync_all().map_err(|e| ("sync", e))
}

/// Creates `.<name>.<pid>-<n>.tmp` beside the target; `create_new` guarantees it is ours.
fn create_temp(dir: &Path, name: &std::ffi::OsStr) -> io::Result<(PathBuf, File)> {
    loop {
        let n = SEQUENCE.fetch_add(1, Ordering::Relaxed);
        let mut tmp_name = std::ffi::OsString::from(".");
        tmp_name.push(name);
        tmp_name.push(format!(".{}-{n}.tmp", std::process::id()));
        let tmp = dir.join(tmp_name);
        match OpenOptions::new().write(true).create_new(true).open(&tmp) {
            Ok(file) => return Ok((tmp, file)),
            // A stale file from a crashed run with a recycled pid: take the next number.
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(e),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entries(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn writes_and_replaces() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.txt");
        write_atomic(&path, |w| w.write_all(b"first")).unwrap();
        write_atomic(&path, |w| w.write_all(b"second")).unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"second");
        assert_eq!(entries(dir.path()), vec!["out.txt"]);
    }

    #[test]
    fn failed_write_keeps_the_old_file_and_removes_the_temp() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.txt");
        fs::write(&path, b"precious").unwrap();
        let err = write_atomic(&path, |w| {
            w.write_all(b"half a fi")?;
            Err(io::Error::other("encoder gave up"))
        })
        .unwrap_err();
        assert!(matches!(err, IoError::Os { step: "write", .. }), "{err}");
        let msg = err.to_string();
        assert!(
            msg.contains("out.txt") && msg.contains("encoder gave up"),
            "{msg}"
        );
        assert_eq!(fs::read(&path).unwrap(), b"precious");
        assert_eq!(entries(dir.path()), vec!["out.txt"]);
    }

    #[test]
    fn missing_directory_is_named() {
        let dir = tempfile::tempdir().unwrap();
        let missing = dir.path().join("no/such");
        let err = write_atomic(&missing.join("x.png"), |_| Ok(())).unwrap_err();
        match &err {
            IoError::MissingDir { dir } => assert_eq!(dir, &missing),
            other => panic!("unexpected {other}"),
        }
        assert!(err.to_string().contains("no/such"));
    }

    #[test]
    fn path_without_file_name_is_an_error() {
        let err = write_atomic(Path::new("/"), |_| Ok(())).unwrap_err();
        assert!(matches!(err, IoError::NoFileName { .. }));
    }
}
