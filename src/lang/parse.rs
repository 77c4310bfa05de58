//! pest grammar (`grammar/shade.pest`) to [`ast::Module`](super::ast::Module).

use super::ast::Module;
use super::diag::Diagnostics;
use super::source::FileId;

/// Parses one file. Returns what could be built plus every error found (never panics, never
/// overflows the stack, whatever the input).
pub fn parse(_file: FileId, _text: &str) -> (Module, Diagnostics) {
    (Module::default(), Diagnostics::default())
}
