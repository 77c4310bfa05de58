//! The front end: `.shade` source text to an AST, with diagnostics that point into the text.
//!
//! Invariant: nothing here knows about node definitions, graphs or scenes; the parser accepts
//! any well-formed call `foo(...)` and leaves "is `foo` a node?" to [`crate::graph`].

// The syntax tree's types read best qualified (`ast::Expr`, `ast::Item`), so `ast` is the
// one child other modules name.
pub mod ast;
mod diag;
mod format;
mod literal;
mod load;
mod parse;
mod source;

pub use diag::{
    more_line, render, render_all, shorten, Diagnostic, Diagnostics, Severity, MAX_SHOWN,
};
pub use format::{format, FormatError};
pub use literal::unescape;
pub use load::load;
pub use parse::{parse, KEYWORDS, MAX_EXPR_DEPTH};
pub use source::{FileId, SourceFile, Sources, Span};
