//! The comments of a file, handed to the printer in source order. The syntax tree has no
//! comments, so they are attached by position as gofmt and ruff do: the printer asks, before
//! each token it writes, for the comments that come before that token in the source, split
//! into those ending the line of the code before them (trailing) and those on lines of their
//! own (leading). Every comment is taken exactly once, in order.

use crate::lang::parse::scan::{Tok, Token};

#[derive(Clone, Debug)]
pub struct Comment {
    /// The comment as written, without trailing blanks.
    pub text: String,
    pub start: usize,
    /// A `//` comment (it ends its line).
    pub line: bool,
    /// Nothing but blanks before it on its line.
    pub own_line: bool,
    /// A blank line right above it.
    pub blank_above: bool,
}

pub struct Comments {
    list: Vec<Comment>,
    next: usize,
}

impl Comments {
    pub fn new(tokens: &[Token], text: &str) -> Comments {
        let list = tokens
            .iter()
            .filter(|t| {
                matches!(
                    t.kind,
                    Tok::LineComment | Tok::DocComment | Tok::BlockComment
                )
            })
            .map(|t| Comment {
                text: t.text(text).trim_end().replace("\r\n", "\n"),
                start: t.start,
                line: t.kind != Tok::BlockComment,
                own_line: t.line_head,
                blank_above: blank_line_above(text, t.start),
            })
            .collect();
        Comments { list, next: 0 }
    }

    /// Every comment's text, in order.
    pub fn texts(&self) -> Vec<String> {
        self.list.iter().map(|c| c.text.clone()).collect()
    }

    /// The comments before `pos` that end the line of the code before them.
    pub fn trailing(&mut self, pos: usize) -> Vec<Comment> {
        self.take(|c| c.start < pos && !c.own_line)
    }

    /// Every comment before `pos`.
    pub fn before(&mut self, pos: usize) -> Vec<Comment> {
        self.take(|c| c.start < pos)
    }

    fn take(&mut self, wanted: impl Fn(&Comment) -> bool) -> Vec<Comment> {
        let first = self.next;
        while self.list.get(self.next).is_some_and(&wanted) {
            self.next += 1;
        }
        self.list[first..self.next].to_vec()
    }
}

/// Whether `pos` starts its line and the line above is blank (only spaces, tabs or a CR).
pub fn blank_line_above(text: &str, pos: usize) -> bool {
    let line_start = text[..pos].rfind('\n').map_or(0, |i| i + 1);
    if line_start == 0 || !text[line_start..pos].trim().is_empty() {
        return false;
    }
    let above = &text[..line_start - 1];
    let above_start = above.rfind('\n').map_or(0, |i| i + 1);
    above[above_start..].trim().is_empty()
}
