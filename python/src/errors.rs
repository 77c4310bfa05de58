//! The exceptions: one base class, `ShadetreeError`, and a subclass per kind of failure the
//! CLI gives an exit code to. Each carries the message the CLI prints (diagnostics rendered
//! with file:line:col, the quoted line and a hint) as its text and as `diagnostics`.

use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;

use shadetree::graph::LoadError;
use shadetree::job::JobError;
use shadetree::render::RenderError;

create_exception!(
    shadetree,
    ShadetreeError,
    PyException,
    "Every error of shadetree; `diagnostics` holds the rendered report."
);
create_exception!(
    shadetree,
    InputError,
    ShadetreeError,
    "A file that does not load: a scene, a graph, an override (the CLI's exit 1)."
);
create_exception!(
    shadetree,
    UsageError,
    ShadetreeError,
    "Arguments that cannot be run as asked (the CLI's exit 2)."
);
create_exception!(
    shadetree,
    BudgetError,
    ShadetreeError,
    "A request over the resource budget; pass no_limits=True if you mean it (exit 2)."
);
create_exception!(
    shadetree,
    RenderError_,
    ShadetreeError,
    "Rendering failed (the CLI's exit 3)."
);
create_exception!(
    shadetree,
    InternalError,
    ShadetreeError,
    "A bug in shadetree (a Rust panic), caught at the binding."
);

pub fn add(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("ShadetreeError", py.get_type::<ShadetreeError>())?;
    m.add("InputError", py.get_type::<InputError>())?;
    m.add("UsageError", py.get_type::<UsageError>())?;
    m.add("BudgetError", py.get_type::<BudgetError>())?;
    m.add("RenderError", py.get_type::<RenderError_>())?;
    m.add("InternalError", py.get_type::<InternalError>())?;
    Ok(())
}

/// What went wrong, by the CLI's kinds.
#[derive(Debug)]
pub enum Failure {
    Input(String),
    Usage(String),
    Budget(String),
    Render(String),
    Internal(String),
    /// Ctrl-C: the pending `KeyboardInterrupt` is raised again.
    Interrupted(PyErr),
}

impl Failure {
    pub fn into_py_err(self) -> PyErr {
        let (ty, text): (fn(String) -> PyErr, String) = match self {
            Failure::Input(t) => (|t| InputError::new_err(t), t),
            Failure::Usage(t) => (|t| UsageError::new_err(t), t),
            Failure::Budget(t) => (|t| BudgetError::new_err(t), t),
            Failure::Render(t) => (|t| RenderError_::new_err(t), t),
            Failure::Internal(t) => (|t| InternalError::new_err(t), t),
            Failure::Interrupted(e) => return e,
        };
        let text = text.trim_end().to_string();
        let err = ty(text.clone());
        Python::with_gil(|py| {
            let _ = err.value(py).setattr("diagnostics", text);
        });
        err
    }
}

impl From<Failure> for PyErr {
    fn from(f: Failure) -> PyErr {
        f.into_py_err()
    }
}

impl From<JobError> for Failure {
    fn from(e: JobError) -> Failure {
        match e {
            JobError::Usage(m) => Failure::Usage(m),
            JobError::Budget(m) => Failure::Budget(m),
            JobError::Input(m) => Failure::Input(m),
            JobError::Failed(m) => Failure::Render(m),
            JobError::Render(e) => e.into(),
        }
    }
}

impl From<RenderError> for Failure {
    fn from(e: RenderError) -> Failure {
        let m = e.to_string();
        match e {
            RenderError::Scene(_) | RenderError::Graph { .. } | RenderError::Recipe(_) => {
                Failure::Input(m)
            }
            RenderError::Budget(_) => Failure::Budget(m),
            _ => Failure::Render(m),
        }
    }
}

/// A load error as `shadetree eval` and `check` print it (the exception's text has no
/// `error: ` before a plain message, as Python's own exceptions have none).
impl From<LoadError> for Failure {
    fn from(e: LoadError) -> Failure {
        let text = printed(&e);
        Failure::Input(text.strip_prefix("error: ").unwrap_or(&text).to_string())
    }
}

/// What the CLI prints for a load error, to the byte.
pub fn printed(e: &LoadError) -> String {
    match e {
        LoadError::Diagnostics(text) => text.clone(),
        LoadError::NoShader { path, diagnostics } => {
            format!(
                "{diagnostics}error: `{}` defines no shader\n",
                path.display()
            )
        }
        LoadError::Set { name, message, .. } => format!("error: --set {name}: {message}\n"),
        LoadError::Read(message) => format!("error: {message}\n"),
    }
}
