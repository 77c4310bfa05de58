//! The documents the editor has open: their current text (which, unsaved, differs from the
//! file on disk), and the library they load with, in which every open document's text stands
//! in for its file.

use super::position::LineIndex;
use super::uri::doc_path;
use crate::graph::{check_path, Library};
use crate::lang::ast::Module;
use crate::lang::{parse, Diagnostics, FileId};
use lsp_types::Uri;
use std::collections::BTreeMap;
use std::path::PathBuf;

pub struct Doc {
    pub uri: Uri,
    /// The path it is checked under (see [`doc_path`]).
    pub path: PathBuf,
    pub text: String,
    pub lines: LineIndex,
    /// The syntax tree of the text, broken items included: what every feature asks.
    pub module: Module,
}

impl Doc {
    fn new(uri: Uri, text: String) -> Doc {
        Doc {
            path: doc_path(&uri),
            lines: LineIndex::new(&text),
            // A text over the size cap is not read (see `diagnostics`).
            module: if text.len() as u64 > text_cap() {
                Module::default()
            } else {
                parse(FileId(0), &text).0
            },
            uri,
            text,
        }
    }

    /// The byte offset of an editor position.
    pub fn offset(&self, pos: lsp_types::Position) -> usize {
        self.lines.offset(&self.text, pos)
    }

    pub fn range(&self, bytes: std::ops::Range<usize>) -> lsp_types::Range {
        self.lines.range(&self.text, bytes)
    }
}

/// The most bytes a document may have to be read, as a `.shade` file on disk.
pub fn text_cap() -> u64 {
    crate::io::cap::TEXT.min(crate::budget::current().file_bytes)
}

#[derive(Default)]
pub struct Documents {
    /// By URI text (ordered, so every pass over them is in one order).
    docs: BTreeMap<String, Doc>,
}

impl Documents {
    /// Opens a document, or replaces the text of an open one.
    pub fn set(&mut self, uri: Uri, text: String) {
        self.docs
            .insert(uri.as_str().to_string(), Doc::new(uri, text));
    }

    pub fn close(&mut self, uri: &Uri) -> Option<Doc> {
        self.docs.remove(uri.as_str())
    }

    pub fn get(&self, uri: &Uri) -> Option<&Doc> {
        self.docs.get(uri.as_str())
    }

    /// The open documents, in URI order.
    pub fn all(&self) -> impl Iterator<Item = &Doc> {
        self.docs.values()
    }

    pub fn uris(&self) -> Vec<Uri> {
        self.docs.values().map(|d| d.uri.clone()).collect()
    }

    fn library(&self) -> Library {
        let mut lib = Library::default();
        for d in self.docs.values() {
            lib.overlay(&d.path, d.text.clone());
        }
        lib
    }

    /// `doc` loaded with its imports (open ones as the editor has them).
    pub fn load(&self, doc: &Doc) -> (Library, Option<FileId>) {
        let mut lib = self.library();
        let (file, _) = lib.load(&doc.path);
        (lib, file)
    }

    /// Everything `shadetree check` reports about `doc` as the editor has it.
    pub fn check(&self, doc: &Doc) -> (Library, Option<FileId>, Diagnostics) {
        check_path(self.library(), &doc.path)
    }
}
