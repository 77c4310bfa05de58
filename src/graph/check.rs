//! Everything `shadetree check` reports about one loaded file: the file-level rules, every
//! shader built and compiled, every test run. The language server reports the same list.

use super::{build_shader, compile, load, test, CompileOptions, Library, LoadError, Sets};
use crate::lang::{Diagnostics, FileId};
use crate::nodes::BuildEnv;
use std::path::Path;

/// A preset `.toml` or a graph `.json` checked as a render would use it: its chain, its graph
/// and its overrides loaded and compiled in `env`. The rendered warnings, or the first error
/// (a load stops at it).
pub fn check_graph_file(path: &Path, env: &BuildEnv) -> Result<String, LoadError> {
    let loaded = load(path, None, Sets::default(), env)?;
    loaded.program()?;
    Ok(loaded.warnings)
}

/// Reads `path` (or the text [`Library::overlay`] gave it) with its imports and checks it:
/// the library, the file's id (if it could be read) and every diagnostic.
pub fn check_path(mut lib: Library, path: &Path) -> (Library, Option<FileId>, Diagnostics) {
    let (file, mut diags) = lib.load(path);
    if let Some(f) = file {
        diags.extend(lib.validate(f));
        diags.extend(check_file(&lib, f));
    }
    (lib, file, diags)
}

/// Builds and compiles every shader of `file` and runs its tests.
pub fn check_file(lib: &Library, file: FileId) -> Diagnostics {
    let mut diags = Diagnostics::default();
    let names: Vec<String> = lib.shaders(file).map(|s| s.name.name.clone()).collect();
    for name in names {
        let (g, d) = build_shader(lib, file, &name);
        let built = !d.has_errors();
        diags.extend(d);
        if built {
            if let Err(d) = compile(&g, &CompileOptions::default()) {
                diags.extend(d);
            }
        }
    }
    for t in lib.tests(file) {
        if let Err(d) = test::run_test(lib, file, t) {
            diags.extend(d);
        }
    }
    diags
}
