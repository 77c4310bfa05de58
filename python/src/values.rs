//! `eval` as Python values: the graph's outputs at one shading point, each a float or a tuple,
//! the very numbers `shadetree eval --json` prints.

use std::path::PathBuf;

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use shadetree::graph::{self, folder_of, given, Sets};
use shadetree::nodes::BuildEnv;

use crate::errors::Failure;
use crate::guard::{run, Scope};

/// `eval(path, given, set, shader)`: `given` and `set` are `(NAME, VALUE)` pairs with the
/// values written as on the command line (the wrapper writes Python values so).
#[pyfunction]
#[pyo3(signature = (path, given = Vec::new(), set = Vec::new(), shader = None, allow_paths = Vec::new(), no_limits = false))]
pub fn eval<'py>(
    py: Python<'py>,
    path: PathBuf,
    given: Vec<(String, String)>,
    set: Vec<(String, String)>,
    shader: Option<String>,
    allow_paths: Vec<PathBuf>,
    no_limits: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let scope = Scope {
        files: vec![&path],
        allow_paths: &allow_paths,
        no_limits,
    };
    let values = run(py, &scope, || {
        let ctx = given::context(&given).map_err(Failure::Input)?;
        let env = BuildEnv::allowing(
            std::iter::once(folder_of(&path)).chain(allow_paths.iter().cloned()),
        );
        let sets = Sets {
            values: &set,
            base: None,
        };
        let loaded = graph::load(&path, shader.as_deref(), sets, &env)?;
        let program = loaded.program()?;
        Ok(given::evaluate(&program, &ctx)
            .iter()
            .map(|(n, v)| (n.clone(), given::decimal(v)))
            .collect::<Vec<_>>())
    })?;
    let out = PyDict::new(py);
    for (name, c) in values {
        if c.len() == 1 {
            out.set_item(name, c[0])?;
        } else {
            out.set_item(name, PyTuple::new(py, c)?)?;
        }
    }
    Ok(out)
}
