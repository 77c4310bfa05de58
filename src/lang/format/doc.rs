//! A document of text and possible line breaks, laid out at a width: Wadler's "prettier
//! printer" as prettier and ruff use it. A [`Doc::Group`] is printed on one line when it fits
//! and with every one of its own [`Doc::Line`]s broken otherwise; a group holding a hard break
//! (a [`Doc::HardLine`], a line comment, a multi-line block comment) always breaks.
//!
//! Layout walks the document with an explicit stack, so its depth never drives recursion.

/// Columns a nesting level indents by.
pub const INDENT: usize = 4;

#[derive(Debug)]
pub enum Doc {
    /// Text without line breaks (a block comment may hold some: it then breaks its groups).
    Text(String),
    /// A space on one line, a line break in a broken group.
    Line,
    /// Nothing on one line, a line break in a broken group.
    SoftLine,
    /// Always a line break.
    HardLine,
    /// Text only in a broken group (a trailing comma).
    IfBreak(&'static str),
    /// Text held back until the next line break (a trailing line comment); breaks its groups.
    LineSuffix(String),
    /// Its line breaks indented one level more.
    Indent(Vec<Doc>),
    Group(Group),
    Concat(Vec<Doc>),
}

#[derive(Debug)]
pub struct Group {
    docs: Vec<Doc>,
    /// Holds a hard break: never laid out on one line.
    hard: bool,
}

impl Doc {
    pub fn text(s: impl Into<String>) -> Doc {
        Doc::Text(s.into())
    }

    pub fn group(docs: Vec<Doc>) -> Doc {
        let hard = has_hard_break(&docs);
        Doc::Group(Group { docs, hard })
    }
}

/// Whether `docs` hold a hard break (a nested group answers for its own contents).
fn has_hard_break(docs: &[Doc]) -> bool {
    let mut stack: Vec<&Doc> = docs.iter().collect();
    while let Some(d) = stack.pop() {
        match d {
            Doc::HardLine | Doc::LineSuffix(_) => return true,
            Doc::Text(s) if s.contains('\n') => return true,
            Doc::Group(g) if g.hard => return true,
            Doc::Indent(v) | Doc::Concat(v) => stack.extend(v.iter()),
            _ => {}
        }
    }
    false
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Mode {
    Flat,
    Break,
}

/// One step of the layout: a document at an indentation, in a mode.
type Step<'a> = (usize, Mode, &'a Doc);

/// Lays `doc` out at `width` columns. Lines carry no trailing blanks.
pub fn layout(doc: &Doc, width: usize) -> String {
    let mut out = Out::default();
    let mut stack: Vec<Step> = vec![(0, Mode::Break, doc)];
    while let Some((indent, mode, d)) = stack.pop() {
        match d {
            Doc::Text(s) => out.text(s),
            Doc::Line | Doc::SoftLine if mode == Mode::Flat => {
                if matches!(d, Doc::Line) {
                    out.text(" ");
                }
            }
            Doc::Line | Doc::SoftLine | Doc::HardLine => out.newline(indent),
            Doc::IfBreak(s) => {
                if mode == Mode::Break {
                    out.text(s)
                }
            }
            Doc::LineSuffix(s) => out.suffix.push_str(s),
            Doc::Indent(v) => push_all(&mut stack, indent + INDENT, mode, v),
            Doc::Concat(v) => push_all(&mut stack, indent, mode, v),
            Doc::Group(g) => {
                let flat = mode == Mode::Flat
                    || (!g.hard && fits(&g.docs, width.saturating_sub(out.col), &stack));
                let mode = if flat { Mode::Flat } else { Mode::Break };
                push_all(&mut stack, indent, mode, &g.docs);
            }
        }
    }
    out.finish()
}

fn push_all<'a>(stack: &mut Vec<Step<'a>>, indent: usize, mode: Mode, docs: &'a [Doc]) {
    stack.extend(docs.iter().rev().map(|d| (indent, mode, d)));
}

/// Whether `docs` on one line, and what follows them up to the next possible line break,
/// fit in `room` columns.
fn fits(docs: &[Doc], room: usize, rest: &[Step]) -> bool {
    let mut room = room as isize;
    let mut stack: Vec<(Mode, &Doc)> = docs.iter().rev().map(|d| (Mode::Flat, d)).collect();
    let mut rest = rest.iter().rev();
    loop {
        let Some((mode, d)) = stack.pop() else {
            match rest.next() {
                Some(&(_, mode, d)) => {
                    stack.push((mode, d));
                    continue;
                }
                None => return true,
            }
        };
        match d {
            Doc::Text(s) => room -= s.chars().count() as isize,
            Doc::Line | Doc::SoftLine if mode == Mode::Flat => {
                room -= isize::from(matches!(d, Doc::Line));
            }
            Doc::Line | Doc::SoftLine | Doc::HardLine => return true,
            Doc::IfBreak(s) if mode == Mode::Break => room -= s.len() as isize,
            Doc::IfBreak(_) | Doc::LineSuffix(_) => {}
            Doc::Indent(v) | Doc::Concat(v) => stack.extend(v.iter().rev().map(|d| (mode, d))),
            Doc::Group(g) => {
                let mode = if g.hard { Mode::Break } else { mode };
                stack.extend(g.docs.iter().rev().map(|d| (mode, d)));
            }
        }
        if room < 0 {
            return false;
        }
    }
}

/// The text laid out so far.
#[derive(Default)]
struct Out {
    text: String,
    /// Column of the end of `text`.
    col: usize,
    /// Line breaks written so far.
    line: usize,
    /// Indentation owed to the current line, written with its first text.
    owed: Option<usize>,
    /// Trailing comments held back to the end of the line.
    suffix: String,
    /// The trailing comments of the lines written, placed by [`Out::finish`].
    trails: Vec<Trail>,
}

/// A trailing comment: it follows the code ending at byte `at` of the text (column `col`) on
/// line `line`.
struct Trail {
    at: usize,
    col: usize,
    line: usize,
    text: String,
}

impl Out {
    fn text(&mut self, s: &str) {
        if s.is_empty() {
            return;
        }
        if let Some(n) = self.owed.take() {
            self.text.push_str(&" ".repeat(n));
            self.col = n;
        }
        self.text.push_str(s);
        self.line += s.matches('\n').count();
        self.col = match s.rfind('\n') {
            Some(i) => s[i + 1..].chars().count(),
            None => self.col + s.chars().count(),
        };
    }

    /// Ends the line's code, noting its trailing comments.
    fn end_code(&mut self) {
        let kept = self.text.trim_end_matches([' ', '\t']).len();
        self.col -= self.text.len() - kept;
        self.text.truncate(kept);
        let suffix = std::mem::take(&mut self.suffix);
        if suffix.is_empty() {
            return;
        }
        if self.owed.is_some() {
            // No code on the line: nothing to align with.
            self.text(&suffix);
            return;
        }
        self.trails.push(Trail {
            at: self.text.len(),
            col: self.col,
            line: self.line,
            text: suffix,
        });
    }

    fn newline(&mut self, indent: usize) {
        self.end_code();
        self.text.push('\n');
        self.line += 1;
        self.col = 0;
        self.owed = Some(indent);
    }

    /// The text with its trailing comments, those of consecutive lines aligned one column
    /// apart from the longest code among them (as gofmt aligns them).
    fn finish(mut self) -> String {
        self.end_code();
        let mut out = String::with_capacity(self.text.len());
        let mut copied = 0;
        let mut run_start = 0;
        while run_start < self.trails.len() {
            let mut run_end = run_start + 1;
            while run_end < self.trails.len()
                && self.trails[run_end].line == self.trails[run_end - 1].line + 1
            {
                run_end += 1;
            }
            let run = &self.trails[run_start..run_end];
            let column = run.iter().map(|t| t.col).max().unwrap_or(0);
            for t in run {
                out.push_str(&self.text[copied..t.at]);
                out.push_str(&" ".repeat(column - t.col));
                out.push_str(&t.text);
                copied = t.at;
            }
            run_start = run_end;
        }
        out.push_str(&self.text[copied..]);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn call(args: &[&str]) -> Doc {
        let mut inner = vec![Doc::SoftLine];
        for (i, a) in args.iter().enumerate() {
            if i > 0 {
                inner.push(Doc::text(","));
                inner.push(Doc::Line);
            }
            inner.push(Doc::text(*a));
        }
        inner.push(Doc::IfBreak(","));
        Doc::group(vec![
            Doc::text("f("),
            Doc::Indent(inner),
            Doc::SoftLine,
            Doc::text(")"),
        ])
    }

    #[test]
    fn a_group_that_fits_stays_on_one_line() {
        assert_eq!(layout(&call(&["a", "b"]), 10), "f(a, b)");
    }

    #[test]
    fn a_group_too_wide_breaks_every_line_with_a_trailing_comma() {
        assert_eq!(
            layout(&call(&["aaaa", "bbbb"]), 10),
            "f(\n    aaaa,\n    bbbb,\n)"
        );
    }

    #[test]
    fn a_line_suffix_waits_for_the_line_break_and_breaks_its_group() {
        let doc = Doc::group(vec![
            Doc::text("a"),
            Doc::LineSuffix(" // c".into()),
            Doc::text(","),
            Doc::Line,
            Doc::text("b"),
        ]);
        assert_eq!(layout(&doc, 80), "a, // c\nb");
    }

    #[test]
    fn blank_lines_carry_no_indentation() {
        let doc = Doc::Indent(vec![Doc::HardLine, Doc::HardLine, Doc::text("x")]);
        assert_eq!(layout(&doc, 80), "\n\n    x");
    }

    #[test]
    fn trailing_comments_of_consecutive_lines_line_up() {
        let line = |code: &str, c: &str| {
            vec![
                Doc::text(code),
                Doc::LineSuffix(format!(" // {c}")),
                Doc::HardLine,
            ]
        };
        let mut docs = Vec::new();
        docs.extend(line("a = 1", "one"));
        docs.extend(line("bbb = 22", "two"));
        docs.push(Doc::HardLine);
        docs.extend(line("c = 3", "three"));
        assert_eq!(
            layout(&Doc::Concat(docs), 80),
            "a = 1    // one\nbbb = 22 // two\n\nc = 3 // three\n"
        );
    }
}
