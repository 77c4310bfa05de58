//! Tests that cannot run here (no `../shared/assets`, no Chromium): a visible skip locally, a
//! failure under CI.
//!
//! CI has everything such a test needs, so there a missing piece is a broken machine and the
//! test fails with the reason (`CI` set to anything but empty, `0` or `false`, as CI services
//! and `.ci/run` set it). Locally the test returns early and writes `SKIPPED name: reason`
//! straight to the process's stderr: libtest captures `print!`/`eprint!` of a passing test,
//! not writes to the stderr handle, so the line shows in `cargo test`'s output.

use std::io::Write;
use std::path::{Path, PathBuf};

/// Whether this run is CI's, where every test must run.
pub fn under_ci() -> bool {
    std::env::var("CI").is_ok_and(|v| !matches!(v.trim(), "" | "0" | "false"))
}

/// Reports that the current test cannot run for `reason`: panics under CI, else prints the
/// visible skip line. The caller returns after it.
pub fn cannot_run(reason: &str) {
    let thread = std::thread::current();
    let name = thread.name().unwrap_or("a test");
    if under_ci() {
        panic!("{name} cannot run under CI: {reason}");
    }
    let _ = writeln!(std::io::stderr(), "SKIPPED {name}: {reason}");
}

/// `../shared/assets` beside the repository (or beside the folder holding a worktree of it),
/// or `None` after [`cannot_run`].
pub fn shared_assets() -> Option<PathBuf> {
    let found = ["../shared/assets", "../../shared/assets"]
        .iter()
        .map(|p| Path::new(env!("CARGO_MANIFEST_DIR")).join(p))
        .find(|p| p.is_dir());
    if found.is_none() {
        cannot_run("../shared/assets is absent");
    }
    found
}

/// `../shared/assets/REL`, or `None` after [`cannot_run`] (naming `REL` when the folder is
/// there but the file is not).
pub fn shared_asset(rel: &str) -> Option<PathBuf> {
    let p = shared_assets()?.join(rel);
    if p.exists() {
        Some(p)
    } else {
        cannot_run(&format!("../shared/assets/{rel} is absent"));
        None
    }
}
