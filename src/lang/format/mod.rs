//! The formatter (`shadetree fmt`, the language server's formatting): one canonical layout of
//! a `.shade` file that keeps every comment and never changes what the file compiles to.
//!
//! The syntax tree is printed ([`print`]) as a document of text and possible line breaks
//! ([`doc`]) laid out at [`WIDTH`] columns; comments, which the tree does not hold, are
//! attached by position ([`comments`]). A file with syntax errors is refused with the parser's
//! diagnostics, not reformatted. As black does, the result is checked before it is returned:
//! it must parse to the same tree (positions aside) with the same comments in the same order,
//! and format to itself; a layout that does not is refused rather than written.

mod comments;
mod doc;
mod print;
#[cfg(test)]
mod tests;

use super::ast::Module;
use super::diag::Diagnostics;
use super::parse::{parse, scan};
use super::source::FileId;

/// The width lines are broken at.
pub const WIDTH: usize = 100;

#[derive(Debug)]
pub enum FormatError {
    /// The file has syntax errors (the parser's diagnostics); it is left as it is.
    Syntax(Diagnostics),
    /// The layout would not read back as the same file (a bug of the formatter, said here
    /// rather than written over the file): what differed.
    Unsafe(&'static str),
}

impl std::fmt::Display for FormatError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            FormatError::Syntax(d) => write!(f, "{} syntax error(s)", d.0.len()),
            FormatError::Unsafe(why) => write!(
                f,
                "the formatter cannot lay this file out safely ({why}); it is left unchanged"
            ),
        }
    }
}

/// `text` in the canonical layout (`file` names it in diagnostics).
pub fn format(file: FileId, text: &str) -> Result<String, FormatError> {
    let (module, diags) = parse(file, text);
    if diags.has_errors() {
        return Err(FormatError::Syntax(diags));
    }
    let out = print_module(file, text, &module);
    verify(file, text, &module, &out)?;
    Ok(out)
}

fn print_module(file: FileId, text: &str, module: &Module) -> String {
    let scan = scan::scan(file, text);
    let doc = print::Printer::new(text, &scan.tokens).module(module);
    doc::layout(&doc, WIDTH)
}

/// That `out` reads as `module` with the comments of `text`, and is its own layout.
fn verify(file: FileId, text: &str, module: &Module, out: &str) -> Result<(), FormatError> {
    let (again, diags) = parse(file, out);
    if diags.has_errors() {
        return Err(FormatError::Unsafe("the layout does not parse"));
    }
    if shape(&again) != shape(module) {
        return Err(FormatError::Unsafe(
            "the layout reads as a different program",
        ));
    }
    if comment_texts(file, text) != comment_texts(file, out) {
        return Err(FormatError::Unsafe("the layout moves or changes a comment"));
    }
    if print_module(file, out, &again) != out {
        return Err(FormatError::Unsafe("the layout is not stable"));
    }
    Ok(())
}

/// The tree with every position left out: two texts with equal shapes compile alike (the
/// compiler reads the tree and the doc comments in it, and positions only for messages).
pub fn shape(module: &Module) -> String {
    let debug = format!("{module:?}");
    let mut out = String::with_capacity(debug.len());
    let mut rest = debug.as_str();
    while let Some(at) = rest.find("Span {") {
        out.push_str(&rest[..at]);
        out.push('_');
        rest = rest[at..].find('}').map_or("", |end| &rest[at + end + 1..]);
    }
    out.push_str(rest);
    out
}

fn comment_texts(file: FileId, text: &str) -> Vec<String> {
    let scan = scan::scan(file, text);
    comments::Comments::new(&scan.tokens, text).texts()
}
