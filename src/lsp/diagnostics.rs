//! The checker's diagnostics as the editor shows them: the same messages, the same spans
//! (in UTF-16 positions), the hint and the labels. A mistake inside an imported file is shown
//! on the `import` line that leads to it, and points at its place in that file.

use super::documents::{Doc, Documents};
use super::position::LineIndex;
use super::uri::from_path;
use crate::graph::Library;
use crate::lang::{more_line, shorten, MAX_SHOWN};
use crate::lang::{Diagnostic, FileId, Severity, Span};
use lsp_types::{
    Diagnostic as LspDiagnostic, DiagnosticRelatedInformation, DiagnosticSeverity, Location,
    NumberOrString, Range,
};
use std::collections::HashMap;
use std::path::PathBuf;

/// Every diagnostic of `doc` (at most [`MAX_SHOWN`], then one saying how many more).
pub fn of(docs: &Documents, doc: &Doc) -> Vec<LspDiagnostic> {
    if let Some(d) = too_large(doc) {
        return vec![d];
    }
    let (lib, file, diags) = docs.check(doc);
    let mut conv = Converter {
        lib: &lib,
        doc,
        file,
        lines: HashMap::new(),
    };
    let mut out: Vec<LspDiagnostic> = diags
        .iter()
        .take(MAX_SHOWN)
        .map(|d| conv.diagnostic(d))
        .collect();
    if let Some(more) = more_line(diags.iter().count().saturating_sub(MAX_SHOWN)) {
        out.push(LspDiagnostic {
            severity: Some(DiagnosticSeverity::INFORMATION),
            source: Some("shadetree".into()),
            message: more.trim_end().to_string(),
            ..LspDiagnostic::default()
        });
    }
    out
}

/// A document over the loader's size cap is not checked (as a file that size is not read).
fn too_large(doc: &Doc) -> Option<LspDiagnostic> {
    let cap = super::documents::text_cap();
    let len = doc.text.len() as u64;
    (len > cap).then(|| LspDiagnostic {
        severity: Some(DiagnosticSeverity::ERROR),
        code: Some(NumberOrString::String("E0020".into())),
        source: Some("shadetree".into()),
        message: format!(
            "this document has {len} bytes, over the limit of {cap} bytes for a .shade file\nhelp: pass --no-limits to `shadetree lsp` if you mean it"
        ),
        ..LspDiagnostic::default()
    })
}

struct Converter<'a> {
    lib: &'a Library,
    doc: &'a Doc,
    /// The document's id in `lib`.
    file: Option<FileId>,
    lines: HashMap<FileId, LineIndex>,
}

impl Converter<'_> {
    fn diagnostic(&mut self, d: &Diagnostic) -> LspDiagnostic {
        let mut message = shorten(&d.message);
        let mut related = Vec::new();
        let range = match &d.primary {
            Some(l) if Some(l.span.file) == self.file => {
                if !l.text.is_empty() {
                    message += &format!("\n{}", shorten(&l.text));
                }
                self.doc.range(l.span.range())
            }
            Some(l) => {
                let (path, line, col) = self.place(l.span);
                message = format!("in {}:{line}:{col}: {message}", path.display());
                related.extend(self.related(l.span, &l.text));
                self.import_leading_to(l.span.file)
            }
            None => Range::default(),
        };
        if let Some(h) = &d.hint {
            message += &format!("\nhelp: {}", shorten(h));
        }
        for l in &d.secondary {
            related.extend(self.related(l.span, &l.text));
        }
        LspDiagnostic {
            range,
            severity: Some(match d.severity {
                Severity::Error => DiagnosticSeverity::ERROR,
                Severity::Warning => DiagnosticSeverity::WARNING,
            }),
            code: Some(NumberOrString::String(d.code.to_string())),
            source: Some("shadetree".into()),
            message,
            related_information: (!related.is_empty()).then_some(related),
            ..LspDiagnostic::default()
        }
    }

    /// The path, 1-based line and column the terminal would print for `span`.
    fn place(&self, span: Span) -> (PathBuf, usize, usize) {
        let f = self.lib.sources.get(span.file);
        let (line, col) = f.line_col(span.start as usize);
        (f.path.clone(), line, col)
    }

    fn location(&mut self, span: Span) -> Option<Location> {
        if Some(span.file) == self.file {
            return Some(Location::new(
                self.doc.uri.clone(),
                self.doc.range(span.range()),
            ));
        }
        let f = self.lib.sources.get(span.file);
        let lines = self
            .lines
            .entry(span.file)
            .or_insert_with(|| LineIndex::new(&f.text));
        Some(Location::new(
            from_path(&f.path)?,
            lines.range(&f.text, span.range()),
        ))
    }

    fn related(&mut self, span: Span, text: &str) -> Option<DiagnosticRelatedInformation> {
        Some(DiagnosticRelatedInformation {
            location: self.location(span)?,
            message: shorten(text),
        })
    }

    /// The string of the document's `import` through which `file` was loaded (directly or
    /// through further imports); the start of the document if none is found.
    fn import_leading_to(&self, file: FileId) -> Range {
        let folder = crate::io::folder(&self.doc.path);
        for imp in super::outline::imports(&self.doc.module) {
            let first = self.lib.file_of(&folder.join(&imp.path));
            if first.is_some_and(|f| self.reaches(f, file)) {
                return self.doc.range(imp.span.range());
            }
        }
        Range::default()
    }

    /// Whether `from` is `target` or imports it (through any chain).
    fn reaches(&self, from: FileId, target: FileId) -> bool {
        let mut seen = vec![from];
        let mut next = vec![from];
        while let Some(f) = next.pop() {
            if f == target {
                return true;
            }
            for &i in self.lib.imports(f) {
                if !seen.contains(&i) {
                    seen.push(i);
                    next.push(i);
                }
            }
        }
        false
    }
}
