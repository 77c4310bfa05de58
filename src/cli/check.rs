//! `shadetree check FILE...`

use super::input::report;
use crate::graph::{self, test, CompileOptions};
use std::path::PathBuf;

pub fn run(files: &[PathBuf]) -> u8 {
    let (mut errors, mut warnings) = (0, 0);
    for path in files {
        let (lib, file, mut diags) = graph::load::open(path);
        if let Some(file) = file {
            let names: Vec<String> = lib.shaders(file).map(|s| s.name.name.clone()).collect();
            for name in names {
                let (g, d) = graph::build_shader(&lib, file, &name);
                let built = !d.has_errors();
                diags.extend(d);
                if built {
                    if let Err(d) = graph::compile(&g, &CompileOptions::default()) {
                        diags.extend(d);
                    }
                }
            }
            for t in lib.tests(file) {
                if let Err(d) = test::run_test(&lib, file, t) {
                    diags.extend(d);
                }
            }
        }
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
