//! The syntax tree to a [`Doc`], in the one canonical layout: four-space indentation; one
//! statement a line; one blank line between items (consecutive imports keep theirs only if
//! written) and at most one between statements; spaces around binary operators and after
//! commas and colons; a list (parameters, arguments, stops) on one line when it fits, else one
//! entry a line with a trailing comma; an operator chain broken after its operators.
//!
//! Tokens are written in source order, so a comment taken before a token (see [`Comments`])
//! lands in the same gap between tokens it was written in, where the grammar allowed its line
//! break. Literals are written as they were (`1.50` stays `1.50`); parentheses as written
//! (the tree drops them, so they are read back from the spans), several around one
//! expression becoming one pair.

use super::comments::{blank_line_above, Comment, Comments};
use super::doc::Doc;
use crate::lang::ast::*;
use crate::lang::parse::scan::{Tok, Token};

pub struct Printer<'a> {
    text: &'a str,
    tokens: &'a [Token],
    comments: Comments,
}

/// A line of a shader or test body.
enum Entry<'t> {
    Stmt(&'t Stmt),
    /// One `given` line: its assignments.
    Given(Vec<&'t Given>),
    Expect(&'t Expect),
}

fn start(span: crate::lang::Span) -> usize {
    span.start as usize
}

impl<'a> Printer<'a> {
    pub fn new(text: &'a str, tokens: &'a [Token]) -> Printer<'a> {
        Printer {
            text,
            tokens,
            comments: Comments::new(tokens, text),
        }
    }

    pub fn module(&mut self, m: &Module) -> Doc {
        let mut docs = Vec::new();
        for (i, item) in m.items.iter().enumerate() {
            let at = self.item_start(item);
            docs.extend(self.trailing(at));
            let lead = self.comments.before(at);
            if i > 0 {
                docs.push(Doc::HardLine);
                let both_imports =
                    matches!(item, Item::Import(_)) && matches!(m.items[i - 1], Item::Import(_));
                if !both_imports || self.first_blank(&lead, at) {
                    docs.push(Doc::HardLine);
                }
            }
            docs.extend(self.own_lines(&lead, at));
            docs.push(self.item(item));
        }
        docs.extend(self.trailing(usize::MAX));
        for (k, c) in self.comments.before(usize::MAX).iter().enumerate() {
            if k > 0 || !m.items.is_empty() {
                docs.push(Doc::HardLine);
                if c.blank_above {
                    docs.push(Doc::HardLine);
                }
            }
            docs.push(Doc::text(&c.text));
        }
        if !docs.is_empty() {
            docs.push(Doc::HardLine);
        }
        Doc::Concat(docs)
    }

    /// Whether a blank line was written above the first of `lead` (or above `at`).
    fn first_blank(&self, lead: &[Comment], at: usize) -> bool {
        lead.first()
            .map_or_else(|| blank_line_above(self.text, at), |c| c.blank_above)
    }

    /// Comments on lines of their own above the code at `at`, each ended by a line break,
    /// with a blank line kept between them and above the code where one was written.
    fn own_lines(&self, lead: &[Comment], at: usize) -> Vec<Doc> {
        let mut docs = Vec::new();
        for (k, c) in lead.iter().enumerate() {
            if k > 0 && c.blank_above {
                docs.push(Doc::HardLine);
            }
            docs.push(Doc::text(&c.text));
            docs.push(Doc::HardLine);
        }
        if !lead.is_empty() && blank_line_above(self.text, at) {
            docs.push(Doc::HardLine);
        }
        docs
    }

    /// The comments before `pos` that end the line of the code before them.
    fn trailing(&mut self, pos: usize) -> Vec<Doc> {
        self.comments
            .trailing(pos)
            .into_iter()
            .map(|c| {
                if c.line {
                    Doc::LineSuffix(format!(" {}", c.text))
                } else {
                    Doc::text(format!(" {}", c.text))
                }
            })
            .collect()
    }

    /// The comments before `pos` inside an expression, where they were: a block comment
    /// followed by a space, a line comment by a line break.
    fn before(&mut self, pos: usize) -> Doc {
        let mut docs = Vec::new();
        for c in self.comments.before(pos) {
            docs.push(Doc::text(c.text));
            docs.push(if c.line {
                Doc::HardLine
            } else {
                Doc::text(" ")
            });
        }
        Doc::Concat(docs)
    }

    /// A token at `pos` with the comments before it.
    fn word(&mut self, pos: usize, text: &str) -> Doc {
        Doc::Concat(vec![self.before(pos), Doc::text(text)])
    }

    fn ident(&mut self, id: &Ident) -> Doc {
        self.word(start(id.span), &id.name)
    }

    /// The last code token starting before `pos`.
    fn token_before(&self, pos: usize) -> Option<&Token> {
        let k = self.tokens.partition_point(|t| t.start < pos);
        self.tokens[..k].iter().rev().find(|t| is_code(t))
    }

    fn item_start(&self, item: &Item) -> usize {
        match item {
            // The import's span is its string; the keyword is the token before it.
            Item::Import(i) => self
                .token_before(start(i.span))
                .map_or(start(i.span), |t| t.start),
            Item::Shader(s) => start(s.span),
            Item::Test(t) => start(t.span),
            Item::Error(e) => start(e.span),
        }
    }

    fn item(&mut self, item: &Item) -> Doc {
        match item {
            Item::Import(i) => {
                let path = self.leaf(i.span);
                Doc::Concat(vec![Doc::text("import "), path])
            }
            Item::Shader(s) => self.shader(s),
            Item::Test(t) => self.test(t),
            // Files with syntax errors are refused before printing.
            Item::Error(e) => Doc::text(&self.text[e.span.range()]),
        }
    }

    fn shader(&mut self, s: &Shader) -> Doc {
        let name = self.ident(&s.name);
        let params = self.list(
            ("(", ")"),
            &s.params,
            |p| start(p.span),
            Self::param,
            s.parens.end as usize - 1,
            false,
        );
        let head = Doc::group(vec![Doc::text("shader "), name, params, Doc::text(" {")]);
        let entries = s.body.iter().map(Entry::Stmt).collect();
        let body = self.block(entries, s.span.end as usize - 1);
        Doc::Concat(vec![head, body])
    }

    fn param(&mut self, p: &Param) -> Doc {
        let mut docs = vec![self.ident(&p.ty), Doc::text(" "), self.ident(&p.name)];
        if let Some(d) = &p.default {
            docs.push(Doc::text(" = "));
            docs.push(self.expr(d));
        }
        Doc::Concat(docs)
    }

    fn test(&mut self, t: &Test) -> Doc {
        let name = self.leaf(t.name_span);
        let mut entries: Vec<(usize, Entry)> = Vec::new();
        for g in &t.givens {
            // An assignment after a comma continues the `given` line before it.
            let continues = self
                .token_before(start(g.span))
                .is_some_and(|b| b.is(self.text, ","));
            match entries.last_mut() {
                Some((_, Entry::Given(line))) if continues => line.push(g),
                _ => {
                    let kw = self
                        .token_before(start(g.span))
                        .map_or(start(g.span), |t| t.start);
                    entries.push((kw, Entry::Given(vec![g])));
                }
            }
        }
        entries.extend(t.expects.iter().map(|e| (start(e.span), Entry::Expect(e))));
        entries.sort_by_key(|(at, _)| *at);
        let body = self.block(
            entries.into_iter().map(|(_, e)| e).collect(),
            t.span.end as usize - 1,
        );
        Doc::Concat(vec![Doc::text("test "), name, Doc::text(" {"), body])
    }

    fn entry_start(&self, e: &Entry) -> usize {
        match e {
            Entry::Stmt(Stmt::Let { span, .. } | Stmt::Out { span, .. } | Stmt::Error { span }) => {
                start(*span)
            }
            Entry::Given(line) => line.first().map_or(0, |g| {
                self.token_before(start(g.span))
                    .map_or(start(g.span), |t| t.start)
            }),
            Entry::Expect(x) => start(x.span),
        }
    }

    /// The lines of a body, indented, and its closing brace at `close`.
    fn block(&mut self, entries: Vec<Entry>, close: usize) -> Doc {
        let mut inner = Vec::new();
        for (i, e) in entries.iter().enumerate() {
            let at = self.entry_start(e);
            inner.extend(self.trailing(at));
            let lead = self.comments.before(at);
            inner.push(Doc::HardLine);
            if i > 0 && self.first_blank(&lead, at) {
                inner.push(Doc::HardLine);
            }
            inner.extend(self.own_lines(&lead, at));
            inner.push(self.entry(e));
        }
        inner.extend(self.trailing(close));
        let dangling = self.comments.before(close);
        if inner.is_empty() && dangling.is_empty() {
            return Doc::text("}");
        }
        for (k, c) in dangling.iter().enumerate() {
            inner.push(Doc::HardLine);
            if (k > 0 || !entries.is_empty()) && c.blank_above {
                inner.push(Doc::HardLine);
            }
            inner.push(Doc::text(&c.text));
        }
        Doc::Concat(vec![Doc::Indent(inner), Doc::HardLine, Doc::text("}")])
    }

    fn entry(&mut self, e: &Entry) -> Doc {
        match e {
            Entry::Stmt(Stmt::Let { name, value, .. }) => {
                let name = self.ident(name);
                let value = self.expr(value);
                Doc::Concat(vec![Doc::text("let "), name, Doc::text(" = "), value])
            }
            Entry::Stmt(Stmt::Out {
                ty, name, value, ..
            }) => {
                let ty = self.ident(ty);
                let name = self.ident(name);
                let value = self.expr(value);
                Doc::Concat(vec![
                    Doc::text("out "),
                    ty,
                    Doc::text(" "),
                    name,
                    Doc::text(" = "),
                    value,
                ])
            }
            Entry::Stmt(Stmt::Error { span }) => Doc::text(&self.text[span.range()]),
            Entry::Given(line) => {
                let mut rest = Vec::new();
                let mut first = None;
                for g in line {
                    let name = self.ident(&g.name);
                    let value = self.expr(&g.value);
                    let assign = Doc::Concat(vec![name, Doc::text(" = "), value]);
                    if first.is_none() {
                        first = Some(assign);
                    } else {
                        rest.extend([Doc::text(","), Doc::Line, assign]);
                    }
                }
                Doc::group(vec![
                    Doc::text("given "),
                    first.unwrap_or_else(|| Doc::text("")),
                    Doc::Indent(rest),
                ])
            }
            Entry::Expect(x) => {
                let mut docs = vec![
                    Doc::text("expect "),
                    self.expr(&x.actual),
                    Doc::text(" == "),
                    self.expr(&x.expected),
                ];
                if let Some(w) = &x.within {
                    docs.push(Doc::text(" within "));
                    docs.push(self.expr(w));
                }
                Doc::Concat(docs)
            }
        }
    }

    /// A bracketed list: on one line when it fits (`spaced`: `{ a, b }`), else one entry a
    /// line with a trailing comma. `close` is the closing bracket's offset.
    fn list<T>(
        &mut self,
        brackets: (&'static str, &'static str),
        items: &[T],
        start_of: impl Fn(&T) -> usize,
        print: impl Fn(&mut Self, &T) -> Doc,
        close: usize,
        spaced: bool,
    ) -> Doc {
        let line = || if spaced { Doc::Line } else { Doc::SoftLine };
        let mut inner = Vec::new();
        for (i, item) in items.iter().enumerate() {
            let at = start_of(item);
            if i > 0 {
                inner.push(Doc::text(","));
            }
            inner.extend(self.trailing(at));
            inner.push(if i > 0 { Doc::Line } else { line() });
            for c in self.comments.before(at) {
                inner.push(Doc::text(c.text));
                inner.push(Doc::HardLine);
            }
            inner.push(print(self, item));
        }
        if !items.is_empty() {
            inner.push(Doc::IfBreak(","));
        }
        inner.extend(self.trailing(close));
        let dangling = self.comments.before(close);
        if inner.is_empty() && dangling.is_empty() {
            return Doc::text(format!("{}{}", brackets.0, brackets.1));
        }
        for c in dangling {
            inner.push(Doc::HardLine);
            inner.push(Doc::text(c.text));
        }
        Doc::group(vec![
            Doc::text(brackets.0),
            Doc::Indent(inner),
            line(),
            Doc::text(brackets.1),
        ])
    }

    /// A literal token as written, with the comments before it.
    fn leaf(&mut self, span: crate::lang::Span) -> Doc {
        let k = self.tokens.partition_point(|t| t.start < start(span));
        let tok = self.tokens[k..]
            .iter()
            .find(|t| matches!(t.kind, Tok::Number | Tok::Str | Tok::Hex | Tok::Keyword));
        let text = tok.map_or("", |t| t.text(self.text));
        let pos = tok.map_or(start(span), |t| t.start);
        self.word(pos, text)
    }

    /// Whether the source wrote parentheses around `e` (the tree keeps only their extent).
    fn parenthesized(&self, e: &Expr) -> bool {
        let at = start(e.span);
        match &e.kind {
            ExprKind::Binary { lhs, .. } => at < start(lhs.span),
            ExprKind::Member { base, .. } => at < start(base.span),
            _ => self.text.as_bytes().get(at) == Some(&b'('),
        }
    }

    fn expr(&mut self, e: &Expr) -> Doc {
        if !self.parenthesized(e) {
            return self.bare(e);
        }
        let open = self.word(start(e.span), "(");
        let inner = self.bare(e);
        Doc::Concat(vec![open, inner, Doc::text(")")])
    }

    /// An expression without the parentheses around it.
    fn bare(&mut self, e: &Expr) -> Doc {
        match &e.kind {
            ExprKind::Float(_)
            | ExprKind::Int(_)
            | ExprKind::Bool(_)
            | ExprKind::Str(_)
            | ExprKind::Hex(_) => self.leaf(e.span),
            ExprKind::Ident(id) => self.ident(id),
            ExprKind::Member { base, member } => {
                let base = self.expr(base);
                let member = self.word(start(member.span), &member.name);
                Doc::Concat(vec![base, Doc::text("."), member])
            }
            ExprKind::Call {
                callee,
                parens,
                args,
                stops,
            } => self.call(callee, *parens, args, stops.as_deref()),
            ExprKind::Unary { op, operand } => {
                let symbol = match op {
                    UnaryOp::Neg => "-",
                    UnaryOp::Not => "!",
                };
                let operand = self.expr(operand);
                Doc::Concat(vec![Doc::text(symbol), operand])
            }
            ExprKind::Binary { .. } => self.chain(e),
            ExprKind::Error => Doc::text(""),
        }
    }

    fn call(
        &mut self,
        callee: &Ident,
        parens: Option<crate::lang::Span>,
        args: &[Arg],
        stops: Option<&[Stop]>,
    ) -> Doc {
        let mut docs = vec![self.ident(callee)];
        let mut end = callee.span.end as usize;
        if let Some(p) = parens {
            docs.push(self.list(
                ("(", ")"),
                args,
                |a| start(a.span),
                Self::arg,
                p.end as usize - 1,
                false,
            ));
            end = p.end as usize;
        }
        if let Some(stops) = stops {
            let from = stops.last().map_or(end, |s| s.span.end as usize);
            let close = self.tokens[self.tokens.partition_point(|t| t.start < from)..]
                .iter()
                .find(|t| t.is(self.text, "}"))
                .map_or(from, |t| t.start);
            docs.push(Doc::text(" "));
            docs.push(self.list(
                ("{", "}"),
                stops,
                |s| start(s.span),
                Self::stop,
                close,
                true,
            ));
        }
        Doc::Concat(docs)
    }

    fn arg(&mut self, a: &Arg) -> Doc {
        match &a.name {
            Some(name) => {
                let name = self.ident(name);
                let value = self.expr(&a.value);
                Doc::Concat(vec![name, Doc::text(": "), value])
            }
            None => self.expr(&a.value),
        }
    }

    fn stop(&mut self, s: &Stop) -> Doc {
        let position = self.expr(&s.position);
        let value = self.expr(&s.value);
        Doc::Concat(vec![position, Doc::text(": "), value])
    }

    /// `a + b - c`: the operands of one precedence level, left to right, broken after the
    /// operators. The left spine is walked in a loop, so a long chain does not recurse.
    fn chain(&mut self, e: &Expr) -> Doc {
        let ExprKind::Binary { op: top, .. } = &e.kind else {
            return self.bare(e);
        };
        let level = top.precedence();
        let mut spine = Vec::new();
        let mut first = e;
        while let ExprKind::Binary { op, lhs, rhs } = &first.kind {
            if op.precedence() != level || (!std::ptr::eq(first, e) && self.parenthesized(first)) {
                break;
            }
            spine.push((*op, rhs.as_ref()));
            first = lhs;
        }
        let first = self.expr(first);
        let mut rest = Vec::new();
        for (op, rhs) in spine.into_iter().rev() {
            rest.push(Doc::text(format!(" {}", op.symbol())));
            rest.push(Doc::Line);
            rest.push(self.expr(rhs));
        }
        Doc::group(vec![first, Doc::Indent(rest)])
    }
}

fn is_code(t: &Token) -> bool {
    !matches!(
        t.kind,
        Tok::Newline | Tok::LineComment | Tok::DocComment | Tok::BlockComment
    )
}
