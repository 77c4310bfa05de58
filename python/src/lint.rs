//! `check` and `test` as Python values: a diagnostic is a dict (severity, file, line, column,
//! code, message, hint and the CLI's rendered text); a test result a dict with its failures.

use std::path::{Path, PathBuf};

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use shadetree::graph::{self, folder_of, test, Library};
use shadetree::graph::{check_graph_file, check_path};
use shadetree::lang::{render, render_all, Diagnostic, Diagnostics, Severity, Sources};
use shadetree::nodes::BuildEnv;

use crate::errors::printed;
use crate::guard::{run, Scope};

/// One diagnostic, with its place read from the sources it points into.
struct Found {
    severity: &'static str,
    file: String,
    line: Option<usize>,
    column: Option<usize>,
    code: Option<&'static str>,
    message: String,
    hint: Option<String>,
    rendered: String,
}

impl Found {
    fn of(d: &Diagnostic, sources: &Sources, fallback: &Path) -> Found {
        let place = d.primary.as_ref().map(|l| {
            let src = sources.get(l.span.file);
            let (line, col) = src.line_col(l.span.start as usize);
            (src.path.display().to_string(), line, col)
        });
        let (file, line, column) = match place {
            Some((f, l, c)) => (f, Some(l), Some(c)),
            None => (fallback.display().to_string(), None, None),
        };
        Found {
            severity: severity(d.severity),
            file,
            line,
            column,
            code: Some(d.code),
            message: d.message.clone(),
            hint: d.hint.clone(),
            rendered: render(d, sources),
        }
    }

    /// A preset's or JSON graph's report, which the loader gives already rendered.
    fn rendered(severity: &'static str, path: &Path, text: String) -> Found {
        Found {
            severity,
            file: path.display().to_string(),
            line: None,
            column: None,
            code: None,
            message: text.trim_end().to_string(),
            hint: None,
            rendered: text,
        }
    }

    fn to_py<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("severity", self.severity)?;
        d.set_item("file", &self.file)?;
        d.set_item("line", self.line)?;
        d.set_item("column", self.column)?;
        d.set_item("code", self.code)?;
        d.set_item("message", &self.message)?;
        d.set_item("hint", &self.hint)?;
        d.set_item("rendered", &self.rendered)?;
        Ok(d)
    }
}

fn severity(s: Severity) -> &'static str {
    match s {
        Severity::Error => "error",
        Severity::Warning => "warning",
    }
}

fn all(diags: &Diagnostics, sources: &Sources, path: &Path) -> Vec<Found> {
    diags.iter().map(|d| Found::of(d, sources, path)).collect()
}

/// What `shadetree check` reports about one file, as values.
fn check_one(path: &Path, allow_paths: &[PathBuf]) -> Vec<Found> {
    match path.extension().and_then(|e| e.to_str()) {
        Some("toml" | "json") => {
            let env = BuildEnv::allowing(
                std::iter::once(folder_of(path)).chain(allow_paths.iter().cloned()),
            );
            match check_graph_file(path, &env) {
                Ok(w) if w.is_empty() => Vec::new(),
                Ok(w) => vec![Found::rendered("warning", path, w)],
                Err(e) => vec![Found::rendered("error", path, printed(&e))],
            }
        }
        _ => {
            let (lib, _, diags) = check_path(Library::default(), path);
            all(&diags, &lib.sources, path)
        }
    }
}

/// `check(paths)`: every diagnostic of the files, in order (the wrapper expands folders).
#[pyfunction]
#[pyo3(signature = (paths, allow_paths = Vec::new()))]
pub fn check<'py>(
    py: Python<'py>,
    paths: Vec<PathBuf>,
    allow_paths: Vec<PathBuf>,
) -> PyResult<Bound<'py, PyList>> {
    let scope = Scope {
        files: paths.iter().map(PathBuf::as_path).collect(),
        allow_paths: &allow_paths,
        no_limits: false,
    };
    let found = run(py, &scope, || {
        Ok(paths
            .iter()
            .flat_map(|p| check_one(p, &allow_paths))
            .collect::<Vec<_>>())
    })?;
    let list = PyList::empty(py);
    for f in &found {
        list.append(f.to_py(py)?)?;
    }
    Ok(list)
}

/// One `test` block's result.
struct Ran {
    file: String,
    line: Option<usize>,
    name: String,
    /// Each failed expectation: line, the line's text, expected, actual, tolerance.
    failures: Vec<(usize, String, String, String, f32)>,
    /// A file or test that does not build: its diagnostics, rendered.
    error: Option<String>,
}

fn test_file(path: &Path) -> Vec<Ran> {
    let (lib, file, diags) = graph::open(path);
    let shown = path.display().to_string();
    let broken = |name: String| Ran {
        file: shown.clone(),
        line: None,
        name,
        failures: Vec::new(),
        error: Some(render_all(&diags, &lib.sources)),
    };
    let Some(file) = file else {
        return vec![broken(String::new())];
    };
    if diags.has_errors() {
        let names: Vec<Ran> = lib.tests(file).map(|t| broken(t.name.clone())).collect();
        return if names.is_empty() {
            vec![broken(String::new())]
        } else {
            names
        };
    }
    let src = lib.sources.get(file);
    lib.tests(file)
        .zip(test::run_file(&lib, file))
        .map(|(t, result)| {
            let (line, _) = src.line_col(t.span.start as usize);
            let mut ran = Ran {
                file: shown.clone(),
                line: Some(line),
                name: t.name.clone(),
                failures: Vec::new(),
                error: None,
            };
            match result {
                Ok(o) => {
                    for f in &o.failures {
                        let s = lib.sources.get(f.span.file);
                        let (l, _) = s.line_col(f.span.start as usize);
                        let text = s.line_text(l).trim().to_string();
                        ran.failures.push((
                            l,
                            text,
                            f.expected.to_string(),
                            f.actual.to_string(),
                            f.tolerance,
                        ));
                    }
                }
                Err(d) => ran.error = Some(render_all(&d, &lib.sources)),
            }
            ran
        })
        .collect()
}

/// `test(paths)`: every `test` block of the files, passed or not.
#[pyfunction]
#[pyo3(name = "test", signature = (paths, allow_paths = Vec::new()))]
pub fn run_tests<'py>(
    py: Python<'py>,
    paths: Vec<PathBuf>,
    allow_paths: Vec<PathBuf>,
) -> PyResult<Bound<'py, PyList>> {
    let scope = Scope {
        files: paths.iter().map(PathBuf::as_path).collect(),
        allow_paths: &allow_paths,
        no_limits: false,
    };
    let ran = run(py, &scope, || {
        Ok(paths.iter().flat_map(|p| test_file(p)).collect::<Vec<_>>())
    })?;
    let list = PyList::empty(py);
    for r in &ran {
        let d = PyDict::new(py);
        d.set_item("file", &r.file)?;
        d.set_item("line", r.line)?;
        d.set_item("name", &r.name)?;
        d.set_item("passed", r.failures.is_empty() && r.error.is_none())?;
        let failures = PyList::empty(py);
        for (line, text, expected, actual, within) in &r.failures {
            let f = PyDict::new(py);
            f.set_item("line", line)?;
            f.set_item("source", text)?;
            f.set_item("expected", expected)?;
            f.set_item("actual", actual)?;
            f.set_item("within", within)?;
            failures.append(f)?;
        }
        d.set_item("failures", failures)?;
        d.set_item("error", &r.error)?;
        list.append(d)?;
    }
    Ok(list)
}
