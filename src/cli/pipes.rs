//! A closed stdout or stderr pipe (`shadetree check bad.shade 2>&1 | head -1`) must not turn
//! into a panic ("failed printing to stderr") or a different exit code.
//!
//! When stdout or stderr is a pipe, the process writes into a pipe of its own instead, which a
//! thread forwards to the real one; once the reader is gone the thread keeps draining and drops
//! the bytes. Printing therefore never fails, and the command ends with the code it would have
//! had. Terminals and files are left alone.

use std::io::{Read, Write};
use std::os::fd::{FromRawFd, RawFd};
use std::thread::JoinHandle;

/// Forwarders of the guarded descriptors; dropping it flushes and waits for them.
pub struct Guard {
    forwarders: Vec<(RawFd, JoinHandle<()>)>,
}

fn is_pipe(fd: RawFd) -> bool {
    // SAFETY: fstat writes into the zeroed struct we own.
    unsafe {
        let mut st: libc::stat = std::mem::zeroed();
        libc::fstat(fd, &mut st) == 0 && (st.st_mode & libc::S_IFMT) == libc::S_IFIFO
    }
}

/// Puts a forwarder between `fd` and its pipe. `None` if any step fails (then nothing changed).
fn forward(fd: RawFd) -> Option<JoinHandle<()>> {
    let mut ends = [0 as RawFd; 2];
    // SAFETY: plain descriptor calls; every descriptor created here is owned below.
    unsafe {
        let original = libc::dup(fd);
        if original < 0 {
            return None;
        }
        if libc::pipe(ends.as_mut_ptr()) != 0 {
            libc::close(original);
            return None;
        }
        libc::fcntl(ends[0], libc::F_SETFD, libc::FD_CLOEXEC);
        libc::fcntl(original, libc::F_SETFD, libc::FD_CLOEXEC);
        if libc::dup2(ends[1], fd) < 0 {
            libc::close(original);
            libc::close(ends[0]);
            libc::close(ends[1]);
            return None;
        }
        libc::close(ends[1]);
        let mut from = std::fs::File::from_raw_fd(ends[0]);
        let mut to = std::fs::File::from_raw_fd(original);
        Some(std::thread::spawn(move || {
            let mut buf = [0u8; 8192];
            let mut open = true;
            while let Ok(n) = from.read(&mut buf) {
                if n == 0 {
                    break;
                }
                // Once the reader has gone, keep draining so writers never block or fail.
                open = open && to.write_all(&buf[..n]).is_ok();
            }
        }))
    }
}

/// Guards stdout and stderr where they are pipes.
pub fn guard() -> Guard {
    let forwarders = [1, 2]
        .into_iter()
        .filter(|&fd| is_pipe(fd))
        .filter_map(|fd| forward(fd).map(|h| (fd, h)))
        .collect();
    Guard { forwarders }
}

impl Drop for Guard {
    fn drop(&mut self) {
        let _ = std::io::stdout().flush();
        for (fd, handle) in self.forwarders.drain(..) {
            // Closing our end of the pipe (by pointing the descriptor at /dev/null) ends the
            // forwarder once it has passed on everything written.
            // SAFETY: descriptor calls on a path literal and descriptors we own.
            unsafe {
                let null = libc::open(c"/dev/null".as_ptr(), libc::O_WRONLY);
                if null >= 0 {
                    libc::dup2(null, fd);
                    libc::close(null);
                }
            }
            let _ = handle.join();
        }
    }
}
