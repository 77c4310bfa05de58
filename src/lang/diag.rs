//! Diagnostics: errors and warnings that point at source text.
//!
//! Every stage (parse, build, check) reports through [`Diagnostic`]; rendering to the user
//! (file:line:col, the quoted line, a caret under the span, a hint) happens in one place.

use super::source::{Sources, Span};

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Severity {
    Warning,
    Error,
}

/// A labelled span: where, and a short remark shown under the caret.
#[derive(Clone, Debug, PartialEq)]
pub struct Label {
    pub span: Span,
    pub text: String,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Diagnostic {
    pub severity: Severity,
    /// A stable short code, e.g. `E0201`; listed in `docs` and used by tests.
    pub code: &'static str,
    pub message: String,
    /// The main location; `None` only for errors about a whole file that has no text (an
    /// unreadable file), which name the path in `message` instead.
    pub primary: Option<Label>,
    /// Related locations ("first defined here").
    pub secondary: Vec<Label>,
    pub hint: Option<String>,
}

impl Diagnostic {
    pub fn error(code: &'static str, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            severity: Severity::Error,
            code,
            message: message.into(),
            primary: None,
            secondary: Vec::new(),
            hint: None,
        }
    }

    pub fn warning(code: &'static str, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            severity: Severity::Warning,
            ..Diagnostic::error(code, message)
        }
    }

    pub fn at(mut self, span: Span, label: impl Into<String>) -> Diagnostic {
        self.primary = Some(Label {
            span,
            text: label.into(),
        });
        self
    }

    pub fn also(mut self, span: Span, label: impl Into<String>) -> Diagnostic {
        self.secondary.push(Label {
            span,
            text: label.into(),
        });
        self
    }

    pub fn hint(mut self, hint: impl Into<String>) -> Diagnostic {
        self.hint = Some(hint.into());
        self
    }

    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }
}

/// A list of diagnostics collected over a whole pass (we report every mistake at once).
#[derive(Clone, Debug, Default)]
pub struct Diagnostics(pub Vec<Diagnostic>);

impl Diagnostics {
    pub fn push(&mut self, d: Diagnostic) {
        self.0.push(d);
    }

    pub fn has_errors(&self) -> bool {
        self.0.iter().any(Diagnostic::is_error)
    }

    pub fn extend(&mut self, other: Diagnostics) {
        self.0.extend(other.0);
    }

    pub fn iter(&self) -> impl Iterator<Item = &Diagnostic> {
        self.0.iter()
    }

    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

/// Renders one diagnostic for a terminal without colour (stable text, used by snapshot tests).
/// Implemented in `render` (miette-based) by the front-end module.
pub fn render(d: &Diagnostic, sources: &Sources) -> String {
    let mut s = format!(
        "{}[{}]: {}\n",
        match d.severity {
            Severity::Error => "error",
            Severity::Warning => "warning",
        },
        d.code,
        d.message
    );
    if let Some(l) = &d.primary {
        let f = sources.get(l.span.file);
        let (line, col) = f.line_col(l.span.start as usize);
        s += &format!("  --> {}:{}:{}\n", f.path.display(), line, col);
        s += &format!("   | {}\n", f.line_text(line));
        s += &format!("   | {}^ {}\n", " ".repeat(col - 1), l.text);
    }
    if let Some(h) = &d.hint {
        s += &format!("   = hint: {h}\n");
    }
    s
}
