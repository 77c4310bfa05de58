//! The commands' exit codes, said once: 2 when the command line asks for something it cannot
//! have (a bad flag, a refused path, a budget exceeded), 1 when an input fails to load, 3 when
//! the render or its writes fail. Each prints its message to stderr as `error: ...`.

use std::fmt::Display;

use crate::job::JobError;
use crate::render::RenderError;

/// Why a command failed; [`CliError::exit`] prints it and gives its exit code.
#[derive(Debug)]
pub(crate) enum CliError {
    /// The command line asks for something it cannot have (exit 2).
    Usage(String),
    /// An input failed to load, or a test failed (exit 1).
    Input(String),
    /// A request over the resource budget (exit 2).
    Budget(String),
    /// The render or writing its outputs failed (exit 3).
    Render(String),
    /// An input failed to load and its diagnostics (with their source lines) are printed
    /// already, where they were found (exit 1).
    Diagnosed,
}

impl CliError {
    pub(crate) fn code(&self) -> u8 {
        match self {
            CliError::Input(_) | CliError::Diagnosed => 1,
            CliError::Usage(_) | CliError::Budget(_) => 2,
            CliError::Render(_) => 3,
        }
    }

    pub(crate) fn message(&self) -> &str {
        match self {
            CliError::Usage(m) | CliError::Input(m) | CliError::Budget(m) | CliError::Render(m) => {
                m
            }
            CliError::Diagnosed => "",
        }
    }

    /// Prints the error (unless printed already) and returns its exit code.
    pub(crate) fn exit(&self) -> u8 {
        if !matches!(self, CliError::Diagnosed) {
            super::colour::eprint_error(self.message());
        }
        self.code()
    }
}

/// The exit code of a command's result, its error printed.
pub(crate) fn code(result: Result<(), CliError>) -> u8 {
    result.map_or_else(|e| e.exit(), |()| 0)
}

impl From<RenderError> for CliError {
    fn from(e: RenderError) -> CliError {
        let m = e.to_string();
        match e {
            RenderError::Scene(_) | RenderError::Graph { .. } | RenderError::Recipe(_) => {
                CliError::Input(m)
            }
            RenderError::Settings(_) | RenderError::Io(_) | RenderError::Cancelled => {
                CliError::Render(m)
            }
            RenderError::Budget(_) => CliError::Budget(m),
        }
    }
}

impl From<JobError> for CliError {
    fn from(e: JobError) -> CliError {
        match e {
            JobError::Usage(m) => CliError::Usage(m),
            JobError::Budget(m) => CliError::Budget(m),
            JobError::Input(m) => CliError::Input(m),
            JobError::Failed(m) => CliError::Render(m),
            JobError::Render(e) => e.into(),
        }
    }
}

/// A usage error (exit 2).
pub(crate) fn bad_usage(msg: impl Display) -> CliError {
    CliError::Usage(msg.to_string())
}

/// An input that failed (exit 1).
pub(crate) fn bad_input(msg: impl Display) -> CliError {
    CliError::Input(msg.to_string())
}

/// A usage error: prints `msg` and returns exit code 2 (for commands that return codes).
pub(crate) fn usage(msg: impl Display) -> u8 {
    bad_usage(msg).exit()
}

/// An input that failed: prints `msg` and returns exit code 1.
pub(crate) fn input(msg: impl Display) -> u8 {
    bad_input(msg).exit()
}
