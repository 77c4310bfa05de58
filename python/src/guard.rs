//! Every call runs under the command's path policy and budget, which are process-wide in the
//! library: [`run`] holds one lock while it installs them and runs the work, with the GIL
//! released, and turns a panic into [`Failure::Internal`].

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use pyo3::prelude::*;

use shadetree::budget::{self, Limits};
use shadetree::io::Policy;
use shadetree::io::{self, root_of};

use crate::errors::Failure;

pub static ONE_CALL: Mutex<()> = Mutex::new(());

/// What a call may read and how much it may ask for (`allow_paths=`, `no_limits=`).
pub struct Scope<'a> {
    /// The files the call names: each one's project root may be read (as on the CLI).
    pub files: Vec<&'a Path>,
    pub allow_paths: &'a [PathBuf],
    pub no_limits: bool,
}

impl Scope<'_> {
    pub fn install(&self) {
        budget::install(if self.no_limits {
            Limits::NONE
        } else {
            Limits::DEFAULT
        });
        let mut p = Policy::within(self.allow_paths.iter().cloned());
        for f in &self.files {
            p.add_root(&root_of(f));
        }
        io::install(p);
    }
}

/// Runs `work` in `scope` with the GIL released, one call at a time.
pub fn run<T: Send>(
    py: Python<'_>,
    scope: &Scope<'_>,
    work: impl FnOnce() -> Result<T, Failure> + Send,
) -> Result<T, Failure> {
    py.allow_threads(|| {
        let _one = ONE_CALL.lock().unwrap_or_else(|e| e.into_inner());
        scope.install();
        caught(work)
    })
}

/// `work`, with a panic turned into [`Failure::Internal`].
pub fn caught<T>(work: impl FnOnce() -> Result<T, Failure>) -> Result<T, Failure> {
    catch_unwind(AssertUnwindSafe(work)).unwrap_or_else(|p| {
        let what = p
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| p.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "a panic".into());
        Err(Failure::Internal(format!(
            "internal error (a bug in shadetree, please report it): {what}"
        )))
    })
}

/// Panics inside the binding's guard, so the tests can see a panic arrive as an exception.
#[pyfunction]
pub fn panic_for_test(py: Python<'_>) -> PyResult<()> {
    let scope = Scope {
        files: Vec::new(),
        allow_paths: &[],
        no_limits: false,
    };
    Ok(run(py, &scope, || -> Result<(), Failure> {
        panic!("the test asked for a panic")
    })?)
}
