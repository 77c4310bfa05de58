//! `shadetree test [PATH...]`: runs `test` blocks, ends with `N passed, N failed`.

use super::input::{report, shade_files};
use crate::graph::{self, test};
use std::path::PathBuf;

/// Runs every test of the `.shade` files under `paths`; `verbose` lists the passing ones too.
pub fn run(paths: &[PathBuf], verbose: bool) -> u8 {
    let files = match shade_files(paths) {
        Ok(f) => f,
        Err(e) => {
            super::colour::eprint_error(&e);
            return 1;
        }
    };
    let (mut passed, mut failed) = (0usize, 0usize);
    for path in &files {
        let (lib, file, diags) = graph::open(path);
        let Some(file) = file else {
            report(&diags, &lib.sources);
            failed += 1;
            continue;
        };
        if report(&diags, &lib.sources) {
            failed += lib.tests(file).count().max(1);
            continue;
        }
        for (t, result) in lib.tests(file).zip(test::run_file(&lib, file)) {
            match result {
                Ok(o) if o.failures.is_empty() => {
                    passed += 1;
                    if verbose {
                        let src = lib.sources.get(file);
                        let (line, col) = src.line_col(t.span.start as usize);
                        println!(
                            "ok   {}:{line}:{col} test \"{}\"",
                            src.path.display(),
                            t.name
                        );
                    }
                }
                Ok(o) => {
                    failed += 1;
                    for f in &o.failures {
                        let src = lib.sources.get(f.span.file);
                        let (line, col) = src.line_col(f.span.start as usize);
                        eprintln!(
                            "FAIL {}:{line}:{col} test \"{}\"\n     {}\n     expected {}\n       actual {}\n       within {}",
                            src.path.display(),
                            o.name,
                            src.line_text(line).trim(),
                            f.expected,
                            f.actual,
                            f.tolerance
                        );
                    }
                }
                Err(d) => {
                    eprintln!("FAIL test \"{}\" does not build:", t.name);
                    report(&d, &lib.sources);
                    failed += 1;
                }
            }
        }
    }
    println!("{passed} passed, {failed} failed");
    u8::from(failed > 0)
}
