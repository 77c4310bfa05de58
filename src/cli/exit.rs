//! The commands' exit codes, said once: 2 when the command line asks for something it cannot
//! have (a bad flag, a refused path, a budget exceeded), 1 when an input fails to load or
//! render. Each prints its message to stderr as `error: ...`.

use std::fmt::Display;

/// A usage error: prints `msg` and returns exit code 2.
pub(crate) fn usage(msg: impl Display) -> u8 {
    eprintln!("error: {msg}");
    2
}

/// An input that failed: prints `msg` and returns exit code 1.
pub(crate) fn input(msg: impl Display) -> u8 {
    eprintln!("error: {msg}");
    1
}
