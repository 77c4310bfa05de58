//! Diagnostics: errors and warnings that point at source text.
//!
//! Every stage (parse, build, check) reports through [`Diagnostic`]; rendering to the user
//! (file:line:col, the quoted line, a caret under the span, a hint) happens in one place.

use std::fmt;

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
    /// Adds a diagnostic unless the same one is already there (a shader used by several
    /// tests would otherwise report its own mistakes once per use).
    pub fn push(&mut self, d: Diagnostic) {
        if !self.0.contains(&d) {
            self.0.push(d);
        }
    }

    pub fn has_errors(&self) -> bool {
        self.0.iter().any(Diagnostic::is_error)
    }

    pub fn extend(&mut self, other: Diagnostics) {
        for d in other.0 {
            self.push(d);
        }
    }

    pub fn iter(&self) -> impl Iterator<Item = &Diagnostic> {
        self.0.iter()
    }

    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

/// Width the renderer wraps at: fixed, so output does not depend on the terminal.
const WIDTH: usize = 100;
/// Quoted lines longer than this (in bytes) are cut to a window around the caret.
const LONG_LINE: usize = 200;
/// How much of a long line is shown before and after the caret.
const WINDOW_BEFORE: usize = 60;
const WINDOW_AFTER: usize = 100;

/// Renders one diagnostic as plain text (no colour, ASCII only, fixed width), the same on every
/// terminal, so snapshot tests can compare it byte for byte:
///
/// ```text
/// error[E0011]: expected an expression
///  --> graphs/a.shade:3:12
///   ,-[graphs/a.shade:3:12]
/// 3 |     let x =
///   :            ^ found end of line
///   `----
///   help: write a value ...
/// ```
pub fn render(d: &Diagnostic, sources: &Sources) -> String {
    let severity = match d.severity {
        Severity::Error => "error",
        Severity::Warning => "warning",
    };
    let mut out = format!("{severity}[{}]: {}\n", d.code, shorten(&d.message));
    let hint = d.hint.as_deref().map(shorten);
    let Some(primary) = &d.primary else {
        if let Some(h) = &hint {
            out += &format!("  help: {h}\n");
        }
        return out;
    };
    let file = sources.get(primary.span.file);
    let (line, col) = file.line_col(primary.span.start as usize);
    let path = file.path.display().to_string();
    out += &format!(" --> {path}:{line}:{col}\n");

    // Labels in other files cannot be drawn on this snippet; they get a line of their own.
    let (here, elsewhere): (Vec<&Label>, Vec<&Label>) = std::iter::once(primary)
        .chain(&d.secondary)
        .partition(|l| l.span.file == primary.span.file);
    let spans: Vec<(usize, usize)> = here
        .iter()
        .map(|l| {
            let start = file.boundary(l.span.start as usize);
            (start, file.boundary(l.span.end as usize).max(start))
        })
        .collect();
    let (text, mapped) = windowed(&file.text, &spans);
    // Columns miette computes on a cut line are wrong: its location lines then keep the line only.
    let cut = text.len() != file.text.len() && !file.text.is_empty();
    let text = drawable(text, &mapped);
    let labels = here
        .iter()
        .zip(mapped)
        .filter_map(|(l, m)| {
            let (s, e) = m?;
            Some(miette::LabeledSpan::new(Some(shorten(&l.text)), s, e - s))
        })
        .collect();
    let report = Report {
        message: String::new(),
        source: miette::NamedSource::new(path, text),
        labels,
        help: hint,
    };
    let mut snippet = String::new();
    // ASCII without colour; `^` also under the column the label hangs from, so a one-character
    // span still gets a caret.
    let theme = miette::GraphicalTheme {
        characters: miette::ThemeCharacters {
            underbar: '^',
            ..miette::ThemeCharacters::ascii()
        },
        styles: miette::ThemeStyles::none(),
    };
    let handler = miette::GraphicalReportHandler::new_themed(theme)
        .with_width(WIDTH)
        .with_links(false)
        .tab_width(4)
        .with_context_lines(1);
    if handler.render_report(&mut snippet, &report).is_err() {
        snippet.clear();
    }
    // miette starts with the (empty) message line; our header replaces it.
    let body = snippet.split_once('\n').map_or("", |(_, rest)| rest);
    for line in body.lines() {
        let line = line.trim_end();
        match line
            .trim_start()
            .strip_prefix(",-[")
            .and_then(|l| l.strip_suffix(']'))
        {
            Some(loc) if cut => {
                let indent = &line[..line.len() - line.trim_start().len()];
                let loc = loc.rsplit_once(':').map_or(loc, |(l, _)| l);
                out += &format!("{indent},-[{loc}]");
            }
            _ => out += line,
        }
        out += "\n";
    }
    for l in elsewhere {
        let f = sources.get(l.span.file);
        let (line, col) = f.line_col(l.span.start as usize);
        out += &format!("  note: {}:{line}:{col}: {}\n", f.path.display(), l.text);
    }
    out
}

/// Quoted names (between backticks) longer than this many characters are shortened.
const LONG_NAME: usize = 64;

/// `text` with every backtick-quoted part over [`LONG_NAME`] characters cut to its start, so a
/// million-character identifier is echoed in one short line.
pub fn shorten(text: &str) -> String {
    let parts: Vec<&str> = text.split('`').collect();
    if parts.iter().all(|p| p.len() <= LONG_NAME) {
        return text.to_string();
    }
    let mut out = String::new();
    for (i, part) in parts.iter().enumerate() {
        let opened = i % 2 == 1;
        let closed = i + 1 < parts.len();
        let n = part.chars().count();
        match (opened, closed) {
            (true, true) if n > LONG_NAME => {
                let head: String = part.chars().take(LONG_NAME / 2).collect();
                out += &format!("`{head}...` ({n} characters)");
            }
            (true, true) => out += &format!("`{part}`"),
            (true, false) => out += &format!("`{part}"),
            (false, _) => out += part,
        }
    }
    out
}

#[cfg(test)]
#[test]
fn long_quoted_names_are_shortened() {
    let long = "q".repeat(100);
    assert_eq!(
        shorten(&format!("unknown name `{long}`; did you mean `x`?")),
        format!(
            "unknown name `{}...` (100 characters); did you mean `x`?",
            "q".repeat(32)
        )
    );
    assert_eq!(shorten("a `b` c"), "a `b` c");
    assert_eq!(shorten(&format!("odd ` {long}")), format!("odd ` {long}"));
}

/// The text miette draws: a bare CR becomes LF (same length, so spans stay put) so miette
/// numbers lines as [`SourceFile::line_col`] does, and a span at the very end gets a space to
/// sit on (else its caret is lost). An empty file is drawn as one empty line.
fn drawable(mut text: String, spans: &[Option<(usize, usize)>]) -> String {
    if text.contains('\r') {
        let mut bytes = text.into_bytes();
        for i in 0..bytes.len() {
            if bytes[i] == b'\r' && bytes.get(i + 1) != Some(&b'\n') {
                bytes[i] = b'\n';
            }
        }
        // Only ASCII bytes were replaced by ASCII bytes.
        text = String::from_utf8(bytes).unwrap_or_default();
    }
    // A quoted line is shown, never obeyed: a terminal escape or a bidi override in it becomes
    // `?`, one per byte, so every span still falls where it did.
    if text
        .chars()
        .any(|c| c != '\n' && c != '\t' && crate::io::is_unsafe(c))
    {
        text = text
            .chars()
            .map(|c| match c {
                '\n' | '\t' => c.to_string(),
                c if crate::io::is_unsafe(c) => "?".repeat(c.len_utf8()),
                c => c.to_string(),
            })
            .collect();
    }
    let at_end = spans.iter().flatten().any(|&(s, _)| s >= text.len());
    if text.is_empty() {
        text.push('\n');
    } else if at_end {
        text.push(' ');
    }
    text
}

/// Diagnostics shown per file; the rest are counted in one closing line.
pub const MAX_SHOWN: usize = 50;

/// The closing line for `hidden` diagnostics not shown, if any.
pub fn more_line(hidden: usize) -> Option<String> {
    (hidden > 0).then(|| {
        format!(
            "... and {hidden} more diagnostic{} (only the first {MAX_SHOWN} are shown)\n",
            if hidden == 1 { "" } else { "s" }
        )
    })
}

/// Renders the first [`MAX_SHOWN`] diagnostics, separated by blank lines, then how many more.
pub fn render_all(diags: &Diagnostics, sources: &Sources) -> String {
    let mut out = diags
        .iter()
        .take(MAX_SHOWN)
        .map(|d| render(d, sources))
        .collect::<Vec<_>>()
        .join("\n");
    if let Some(more) = more_line(diags.iter().count().saturating_sub(MAX_SHOWN)) {
        out += "\n";
        out += &more;
    }
    out
}

/// `text` with every line longer than [`LONG_LINE`] cut to a window (around the first span that
/// starts on it) marked with `...`, and `spans` moved to match (`None`: outside its window).
fn windowed(text: &str, spans: &[(usize, usize)]) -> (String, Vec<Option<(usize, usize)>>) {
    if !text.split('\n').any(|l| l.len() > LONG_LINE) {
        return (text.to_string(), spans.iter().map(|&s| Some(s)).collect());
    }
    let mut out = String::with_capacity(text.len().min(1 << 16));
    let mut mapped = vec![None; spans.len()];
    let mut line_start = 0;
    for line in text.split_inclusive('\n') {
        let body = line.strip_suffix('\n').unwrap_or(line);
        let line_end = line_start + body.len();
        let (from, to) = if body.len() <= LONG_LINE {
            (0, body.len())
        } else {
            let anchor = spans
                .iter()
                .map(|s| s.0)
                .find(|&s| (line_start..=line_end).contains(&s))
                .map_or(0, |s| s - line_start);
            let from = floor_char(body, anchor.saturating_sub(WINDOW_BEFORE));
            let to = floor_char(body, (anchor + WINDOW_AFTER).min(body.len()));
            (from, to)
        };
        let prefix = if from > 0 { "..." } else { "" };
        let new_start = out.len() + prefix.len();
        out += prefix;
        out += &body[from..to];
        for (m, &(s, e)) in mapped.iter_mut().zip(spans) {
            if (line_start + from..=line_start + to).contains(&s) {
                let e = e.min(line_start + to).max(s);
                *m = Some((
                    new_start + s - line_start - from,
                    new_start + e - line_start - from,
                ));
            }
        }
        if to < body.len() {
            out += "...";
        }
        if line.ends_with('\n') {
            out.push('\n');
        }
        line_start += line.len();
    }
    (out, mapped)
}

/// The largest char boundary of `s` at or below `i`.
fn floor_char(s: &str, mut i: usize) -> usize {
    while !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// Our diagnostic in the shape miette draws.
struct Report {
    message: String,
    source: miette::NamedSource<String>,
    labels: Vec<miette::LabeledSpan>,
    help: Option<String>,
}

impl fmt::Debug for Report {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl fmt::Display for Report {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Report {}

impl miette::Diagnostic for Report {
    fn source_code(&self) -> Option<&dyn miette::SourceCode> {
        Some(&self.source)
    }

    fn labels(&self) -> Option<Box<dyn Iterator<Item = miette::LabeledSpan> + '_>> {
        Some(Box::new(self.labels.iter().cloned()))
    }

    fn help<'a>(&'a self) -> Option<Box<dyn fmt::Display + 'a>> {
        self.help
            .as_ref()
            .map(|h| Box::new(h) as Box<dyn fmt::Display>)
    }
}
