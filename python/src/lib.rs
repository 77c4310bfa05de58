//! `shadetree._native`: the library's commands as Python values. Each function here reads its
//! arguments, runs the library under the command's path policy and budget (process-wide, so
//! one call at a time), and turns what comes back into Python objects; a Rust panic becomes a
//! `shadetree.InternalError`, never an abort. `shadetree/__init__.py` is the public face.

mod arrays;
mod errors;
mod guard;
mod lint;
mod registry;
mod render;
mod values;

use pyo3::prelude::*;

#[pymodule]
#[pyo3(name = "_native")]
fn native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::add(m)?;
    m.add_function(wrap_pyfunction!(lint::check, m)?)?;
    m.add_function(wrap_pyfunction!(lint::run_tests, m)?)?;
    m.add_function(wrap_pyfunction!(values::eval, m)?)?;
    m.add_function(wrap_pyfunction!(registry::registry, m)?)?;
    m.add_function(wrap_pyfunction!(render::render, m)?)?;
    m.add_function(wrap_pyfunction!(render::read_exr, m)?)?;
    m.add_function(wrap_pyfunction!(render::last_render_seconds, m)?)?;
    m.add_function(wrap_pyfunction!(guard::panic_for_test, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
