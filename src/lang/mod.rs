//! The front end: `.shade` source text to an AST, with diagnostics that point into the text.
//!
//! Invariant: nothing here knows about node definitions, graphs or scenes; the parser accepts
//! any well-formed call `foo(...)` and leaves "is `foo` a node?" to [`crate::graph`].

pub mod ast;
pub mod diag;
pub mod format;
mod literal;
pub mod load;
pub mod parse;
pub mod source;

pub use diag::{render, render_all, Diagnostic, Diagnostics, Severity};
pub use literal::unescape;
pub use source::{FileId, SourceFile, Sources, Span};
