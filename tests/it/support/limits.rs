//! Running the real binary as a hostile file would make it run: under an address-space cap
//! (so a memory bomb fails the test instead of the machine) and a time limit.

#![allow(dead_code)]

use std::os::unix::process::CommandExt;
use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// Address space the child may map: far below what any refused job would need.
pub const MEMORY_CAP: u64 = 1 << 30;

/// `shadetree ARGS` in `dir`, capped at [`MEMORY_CAP`] bytes of address space and 60 s.
pub fn run_capped(dir: &Path, args: &[&str]) -> Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_shadetree"));
    cmd.args(args).current_dir(dir);
    spawn_capped(cmd)
}

/// `shadetree ARGS` in `dir` under an address-space cap of `cap` bytes (a test of how much
/// memory a job takes) and 60 s.
pub fn run_capped_at(dir: &Path, args: &[&str], cap: u64) -> Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_shadetree"));
    cmd.args(args).current_dir(dir);
    spawn_capped_at(cmd, cap)
}

/// Runs `cmd` (stdout and stderr captured unless set) under the caps.
pub fn spawn_capped(cmd: Command) -> Output {
    spawn_capped_at(cmd, MEMORY_CAP)
}

/// [`spawn_capped`] with an address-space cap of `cap` bytes.
pub fn spawn_capped_at(mut cmd: Command, cap: u64) -> Output {
    cmd.stdin(Stdio::null());
    // SAFETY: setrlimit is async-signal-safe; nothing else runs between fork and exec.
    unsafe {
        cmd.pre_exec(move || {
            let lim = libc::rlimit {
                rlim_cur: cap,
                rlim_max: cap,
            };
            if libc::setrlimit(libc::RLIMIT_AS, &lim) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            Ok(())
        });
    }
    let mut child = cmd
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run shadetree");
    let start = Instant::now();
    // Drain the pipes on threads so a chatty child cannot block on a full pipe.
    let mut out = child.stdout.take().unwrap();
    let mut err = child.stderr.take().unwrap();
    let o = std::thread::spawn(move || {
        let mut v = Vec::new();
        std::io::Read::read_to_end(&mut out, &mut v).ok();
        v
    });
    let e = std::thread::spawn(move || {
        let mut v = Vec::new();
        std::io::Read::read_to_end(&mut err, &mut v).ok();
        v
    });
    let status = loop {
        if let Some(s) = child.try_wait().expect("wait") {
            break s;
        }
        if start.elapsed() > Duration::from_secs(60) {
            child.kill().ok();
            panic!("shadetree ran for more than 60 s");
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    Output {
        status,
        stdout: o.join().unwrap(),
        stderr: e.join().unwrap(),
    }
}

/// Every file under `dir` (recursively), as sorted relative paths with their bytes.
pub fn snapshot(dir: &Path) -> Vec<(String, Vec<u8>)> {
    fn walk(root: &Path, dir: &Path, out: &mut Vec<(String, Vec<u8>)>) {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return;
        };
        for e in entries.flatten() {
            let p = e.path();
            let meta = std::fs::symlink_metadata(&p).unwrap();
            let rel = p.strip_prefix(root).unwrap().display().to_string();
            if meta.is_dir() {
                walk(root, &p, out);
            } else if meta.is_file() {
                out.push((rel, std::fs::read(&p).unwrap()));
            } else {
                out.push((rel, Vec::new()));
            }
        }
    }
    let mut v = Vec::new();
    walk(dir, dir, &mut v);
    v.sort();
    v
}
