//! `shadetree fmt PATH...`: `.shade` files rewritten in the canonical layout
//! ([`crate::lang::format`]), each atomically; a folder means every `.shade` file below it,
//! and `-` formats stdin to stdout. `--check` writes nothing: it lists the files that are not
//! in the layout and exits 1 if there are any. A file with syntax errors is reported with its
//! diagnostics and left as it is (exit 1).

use super::input::{report, shade_files};
use crate::lang::{format, FormatError};
use crate::lang::{load, FileId, Sources};
use std::io::Read;
use std::path::{Path, PathBuf};

/// What became of one file.
enum Outcome {
    Unchanged,
    /// Not in the layout: rewritten, or (with `--check`) listed.
    Changed,
    Failed,
}

pub fn run(paths: &[PathBuf], check: bool) -> u8 {
    if paths.len() == 1 && paths[0] == Path::new("-") {
        return stdin(check);
    }
    let files = match shade_files(paths) {
        Ok(f) => f,
        Err(e) => {
            eprintln!("error: {e}");
            return 1;
        }
    };
    let (mut changed, mut failed) = (0, 0);
    for path in &files {
        match one(path, check) {
            Outcome::Unchanged => {}
            Outcome::Changed => changed += 1,
            Outcome::Failed => failed += 1,
        }
    }
    let n = files.len();
    eprintln!(
        "{n} file{}: {changed} {}, {} already formatted{}",
        if n == 1 { "" } else { "s" },
        if check { "not formatted" } else { "formatted" },
        n - changed - failed,
        if failed > 0 {
            format!(", {failed} not readable or with syntax errors")
        } else {
            String::new()
        }
    );
    u8::from(failed > 0 || (check && changed > 0))
}

fn one(path: &Path, check: bool) -> Outcome {
    let mut sources = Sources::default();
    let id = match load(&mut sources, path) {
        Ok(id) => id,
        Err(d) => {
            report(&crate::lang::Diagnostics(vec![d]), &sources);
            return Outcome::Failed;
        }
    };
    let text = &sources.get(id).text;
    let out = match formatted(id, text, &sources, path) {
        Some(out) => out,
        None => return Outcome::Failed,
    };
    if out == *text {
        return Outcome::Unchanged;
    }
    if check {
        println!("{}", path.display());
        return Outcome::Changed;
    }
    match crate::io::write_atomic(path, |w| w.write_all(out.as_bytes())) {
        Ok(()) => {
            println!("formatted {}", path.display());
            Outcome::Changed
        }
        Err(e) => {
            eprintln!("error: {e}");
            Outcome::Failed
        }
    }
}

/// The layout of `text`, or `None` with the reason printed.
fn formatted(id: FileId, text: &str, sources: &Sources, path: &Path) -> Option<String> {
    match format(id, text) {
        Ok(out) => Some(out),
        Err(FormatError::Syntax(d)) => {
            report(&d, sources);
            eprintln!(
                "error: `{}` has syntax errors; it is not formatted",
                path.display()
            );
            None
        }
        Err(e) => {
            eprintln!("error: `{}`: {e}", path.display());
            None
        }
    }
}

/// `fmt -`: stdin in the layout on stdout (with `--check`, nothing written: exit 1 if it
/// differs).
fn stdin(check: bool) -> u8 {
    let mut text = String::new();
    if let Err(e) = std::io::stdin().read_to_string(&mut text) {
        eprintln!("error: cannot read stdin as UTF-8 text: {e}");
        return 1;
    }
    let mut sources = Sources::default();
    let path = Path::new("<stdin>");
    let id = sources.add(path.to_path_buf(), text.clone());
    let Some(out) = formatted(id, &text, &sources, path) else {
        return 1;
    };
    if check {
        return u8::from(out != text);
    }
    print!("{out}");
    0
}
