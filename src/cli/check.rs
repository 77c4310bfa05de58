//! `shadetree check FILE...`

use super::input::report;
use crate::graph::{check::check_path, Library};
use std::path::PathBuf;

pub fn run(files: &[PathBuf]) -> u8 {
    let (mut errors, mut warnings) = (0, 0);
    for path in files {
        let (lib, _, diags) = check_path(Library::default(), path);
        report(&diags, &lib.sources);
        errors += diags.iter().filter(|d| d.is_error()).count();
        warnings += diags.iter().filter(|d| !d.is_error()).count();
    }
    eprintln!(
        "checked {} file{}: {errors} error{}, {warnings} warning{}",
        files.len(),
        if files.len() == 1 { "" } else { "s" },
        if errors == 1 { "" } else { "s" },
        if warnings == 1 { "" } else { "s" },
    );
    u8::from(errors > 0)
}
