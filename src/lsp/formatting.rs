//! Formatting: the document in the layout of `shadetree fmt` ([`crate::lang::format`]), as
//! one edit over the whole text. A text with syntax errors is not formatted (no edit), as
//! the command refuses such a file.

use super::documents::Doc;
use crate::lang::format;
use crate::lang::FileId;
use lsp_types::TextEdit;

/// The edits that format `doc`: none when it is formatted, `None` when it cannot be.
pub fn formatting(doc: &Doc) -> Option<Vec<TextEdit>> {
    let out = format(FileId(0), &doc.text).ok()?;
    if out == doc.text {
        return Some(Vec::new());
    }
    Some(vec![TextEdit::new(doc.range(0..doc.text.len()), out)])
}
