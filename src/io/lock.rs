//! An advisory lock on a file, held while a shared record is read, changed and replaced, so
//! processes updating it at once (the chunks of one farm job) never lose each other's writes.

use std::fs::{File, OpenOptions};
use std::os::unix::io::AsRawFd;
use std::path::Path;

use super::IoError;

/// Holds an exclusive `flock` on a lock file until dropped.
pub struct FileLock {
    _file: File,
}

/// Waits for the exclusive lock on `path` (created if missing, never removed: removing a lock
/// file while another process waits on it would let a third one lock a new file at once).
///
/// `flock` works between processes on one machine and, on Linux, over NFS (where the client
/// maps it onto POSIX byte-range locks).
pub fn lock(path: &Path) -> Result<FileLock, IoError> {
    super::policy::check_output(path)?;
    let os = |step| {
        move |source| IoError::Os {
            path: path.to_path_buf(),
            step,
            source,
        }
    };
    let file = OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(path)
        .map_err(os("open the lock file"))?;
    loop {
        // SAFETY: flock on a descriptor this function owns; it only changes lock state.
        let r = unsafe { libc::flock(file.as_raw_fd(), libc::LOCK_EX) };
        if r == 0 {
            return Ok(FileLock { _file: file });
        }
        let e = std::io::Error::last_os_error();
        if e.kind() != std::io::ErrorKind::Interrupted {
            return Err(os("lock")(e));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicU32, Ordering};
    use std::sync::Arc;

    #[test]
    fn the_lock_admits_one_holder_at_a_time() {
        let dir = tempfile::tempdir().unwrap();
        let path = Arc::new(dir.path().join("x.lock"));
        let inside = Arc::new(AtomicU32::new(0));
        let most = Arc::new(AtomicU32::new(0));
        let threads: Vec<_> = (0..4)
            .map(|_| {
                let (path, inside, most) = (path.clone(), inside.clone(), most.clone());
                std::thread::spawn(move || {
                    for _ in 0..20 {
                        // Each open is its own lock holder, as in separate processes.
                        let _l = lock(&path).unwrap();
                        let n = inside.fetch_add(1, Ordering::SeqCst) + 1;
                        most.fetch_max(n, Ordering::SeqCst);
                        std::thread::yield_now();
                        inside.fetch_sub(1, Ordering::SeqCst);
                    }
                })
            })
            .collect();
        for t in threads {
            t.join().unwrap();
        }
        assert_eq!(most.load(Ordering::SeqCst), 1);
    }
}
