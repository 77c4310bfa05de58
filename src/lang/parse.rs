//! pest grammar (`grammar/shade.pest`) to [`ast::Module`](super::ast::Module), reporting every
//! mistake of a file in one pass.
//!
//! How recovery works: the scanner ([`scan`]) cuts the file into items at lines that start with
//! `import`, `shader` or `test` (a shader's `///` lines go with it) and each item is parsed on
//! its own. When an item fails, its first error is reported as pest found it, and the statements
//! after the failure (lines starting with `let`/`out`, or `given`/`expect` in a test) are parsed
//! one by one to find the next mistakes. Lexical mistakes and too-deep nesting are found by the
//! scanner before pest runs (pest would overflow the stack on deep nesting).
//!
//! | code  | mistake                                                       |
//! |-------|---------------------------------------------------------------|
//! | E0001 | unexpected token (the general "expected ..., found ...")      |
//! | E0002 | unterminated string                                           |
//! | E0003 | unterminated block comment                                    |
//! | E0004 | brackets nested deeper than 256 levels                        |
//! | E0005 | expression tree deeper than 1024 levels (long operator chains)|
//! | E0006 | `#...` that is not a colour (`#rrggbb` or `#rgb`)             |
//! | E0007 | malformed number (`2.`, `1e`)                                 |
//! | E0008 | number out of range (`1e999`, `99999999999999999999`)         |
//! | E0009 | unknown escape in a string                                    |
//! | E0010 | a character that is not part of the language                 |
//! | E0011 | expected an expression                                        |
//! | E0012 | expected `)` to close a call, parameter list or parenthesis   |
//! | E0013 | expected `}` to close a body or stops block                   |
//! | E0014 | expected the end of the statement                             |
//! | E0015 | a keyword used as a name                                      |
//! | E0016 | `out` without a type                                          |
//! | E0017 | `expect` without a top-level `==`                             |
//! | E0018 | expected `=`                                                  |
//! | E0019 | something other than `import`/`shader`/`test` at top level    |
//! | E0020 | a file that cannot be read ([`load`](super::load))             |
//! | E0021 | a file that is not UTF-8 ([`load`](super::load))               |

mod convert;
mod recover;
pub(super) mod scan;

use pest::Parser as _;

use super::ast::{Item, Module};
use super::diag::{Diagnostic, Diagnostics};
use super::source::{FileId, Span};
use convert::Convert;
use scan::{Tok, Token};

pub use convert::MAX_EXPR_DEPTH;
pub use scan::{KEYWORDS, MAX_NESTING};

#[derive(pest_derive::Parser)]
#[grammar = "grammar/shade.pest"]
struct ShadeParser;

/// Parses one file into a tree of every item, plus every error found (never panics, never
/// overflows the stack, whatever the input). An item with a mistake is an
/// [`Item::Error`](super::ast::Item::Error) holding what could be read of it ([`recover`]).
pub fn parse(file: FileId, text: &str) -> (Module, Diagnostics) {
    let scan = scan::scan(file, text);
    let mut p = Parse {
        file,
        text,
        tokens: &scan.tokens,
        lex_errors: &scan.errors,
        module: Module::default(),
        diags: Vec::new(),
    };
    for chunk in split_items(&scan.tokens, text) {
        p.chunk(&chunk);
    }
    let mut diags = p.diags;
    diags.sort_by_key(|d| d.primary.as_ref().map(|l| (l.span.start, l.span.end)));
    diags.dedup();
    (p.module, Diagnostics(diags))
}

/// What a top-level chunk starts with.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum ChunkKind {
    /// Whatever comes before the first item (blank lines and comments, normally).
    Preamble,
    Import,
    Shader,
    Test,
}

/// A top-level item's text: tokens `toks` and bytes `start..end`.
struct Chunk {
    kind: ChunkKind,
    start: usize,
    end: usize,
    toks: std::ops::Range<usize>,
    /// Doc comment lines (for a shader).
    doc: Vec<String>,
}

/// Cuts the file at item heads: a line whose first token is `import`, `shader` or `test`; a
/// shader takes the `///` lines directly above it.
fn split_items(tokens: &[Token], text: &str) -> Vec<Chunk> {
    let mut heads: Vec<(usize, ChunkKind)> = vec![(0, ChunkKind::Preamble)];
    for (k, t) in tokens.iter().enumerate() {
        if !(t.line_head && t.kind == Tok::Keyword) {
            continue;
        }
        let kind = match t.text(text) {
            "import" => ChunkKind::Import,
            "test" => ChunkKind::Test,
            "shader" => ChunkKind::Shader,
            _ => continue,
        };
        let mut first = k;
        if kind == ChunkKind::Shader {
            // Walk back over `///` lines on the lines right above (newline tokens between).
            let mut line = t.line;
            let mut j = k;
            while j >= 2
                && tokens[j - 1].kind == Tok::Newline
                && tokens[j - 2].kind == Tok::DocComment
                && tokens[j - 2].line_head
                && tokens[j - 2].line + 1 == line
                // The file's first token may be a doc line; a later item's head token is its own.
                && (heads.len() == 1 || j - 2 > heads.last().map_or(0, |h| h.0))
            {
                j -= 2;
                line -= 1;
                first = j;
            }
        }
        heads.push((first, kind));
    }
    let mut chunks = Vec::with_capacity(heads.len());
    for (n, &(first, kind)) in heads.iter().enumerate() {
        let last = heads.get(n + 1).map_or(tokens.len(), |h| h.0);
        let start = if n == 0 { 0 } else { tokens[first].start };
        let end = tokens.get(last).map_or(text.len(), |t| t.start);
        let doc = tokens[first..last]
            .iter()
            .take_while(|t| t.kind == Tok::DocComment || t.kind == Tok::Newline)
            .filter(|t| t.kind == Tok::DocComment && kind == ChunkKind::Shader)
            .map(|t| {
                let s = &t.text(text)[3..];
                s.strip_prefix(' ').unwrap_or(s).trim_end().to_string()
            })
            .collect();
        chunks.push(Chunk {
            kind,
            start,
            end,
            toks: first..last,
            doc,
        });
    }
    chunks
}

/// A statement-level piece of a failed item.
struct Piece {
    start: usize,
    end: usize,
    toks: std::ops::Range<usize>,
    /// The item's header (before the first statement).
    head: bool,
}

struct Parse<'a> {
    file: FileId,
    text: &'a str,
    tokens: &'a [Token],
    lex_errors: &'a [Diagnostic],
    module: Module,
    diags: Vec<Diagnostic>,
}

impl Parse<'_> {
    fn span(&self, start: usize, end: usize) -> Span {
        Span::new(self.file, start, end)
    }

    /// Lexical mistakes (and too-deep nesting) in `start..end` / tokens `toks`.
    fn lexical(&self, start: usize, end: usize, toks: std::ops::Range<usize>) -> Vec<Diagnostic> {
        let mut found: Vec<Diagnostic> = self
            .lex_errors
            .iter()
            .filter(|d| {
                d.primary
                    .as_ref()
                    .is_some_and(|l| (start..end).contains(&(l.span.start as usize)))
            })
            .cloned()
            .collect();
        if let Some(t) = scan::too_deep(&self.tokens[toks], self.text) {
            found.push(
                Diagnostic::error("E0004", format!("nesting deeper than {MAX_NESTING} levels"))
                    .at(
                        self.span(t.start, t.end),
                        "this bracket is one level too deep",
                    )
                    .hint("split the expression into smaller parts with `let` bindings"),
            );
        }
        found
    }

    fn chunk(&mut self, c: &Chunk) {
        let lexical = self.lexical(c.start, c.end, c.toks.clone());
        let failed_at = if lexical.is_empty() {
            match self.parse_piece(Rule::chunk, c.start, c.end, c.toks.clone()) {
                Ok(pairs) => {
                    let mut conv = self.converter(c.start);
                    let item = pairs
                        .flatten()
                        .find(|p| matches!(p.as_rule(), Rule::import | Rule::shader | Rule::test))
                        .and_then(|p| conv.item(p, &c.doc));
                    let failed = !conv.diags.is_empty();
                    self.diags.extend(conv.diags);
                    match item {
                        Some(item) if !failed => self.module.items.push(item),
                        _ if failed => self.push_broken(c),
                        _ => {}
                    }
                    return;
                }
                Err(d) => {
                    let at = d.primary.as_ref().map_or(c.end, |l| l.span.start as usize);
                    self.diags.push(d);
                    Some(at)
                }
            }
        } else {
            None
        };
        let skip: Vec<usize> = lexical
            .iter()
            .filter_map(|d| d.primary.as_ref().map(|l| l.span.start as usize))
            .collect();
        self.diags.extend(lexical);
        for piece in self.pieces(c) {
            let inside = |at: usize| (piece.start..piece.end).contains(&at);
            if failed_at.is_some_and(inside) || skip.iter().any(|&s| inside(s)) {
                continue;
            }
            // Pieces before pest's failure did parse as part of the item: only what the
            // conversion finds there is new.
            let report_syntax = failed_at.is_none_or(|at| piece.start > at);
            self.piece(c.kind, &piece, report_syntax);
        }
        self.push_broken(c);
    }

    fn push_broken(&mut self, c: &Chunk) {
        let item = self.broken(c);
        self.module.items.push(Item::Error(item));
    }

    /// The header and statement pieces of a shader or test chunk (none for other chunks).
    fn pieces(&self, c: &Chunk) -> Vec<Piece> {
        let heads: &[&str] = match c.kind {
            ChunkKind::Shader => &["let", "out"],
            ChunkKind::Test => &["given", "expect"],
            _ => return Vec::new(),
        };
        let mut starts: Vec<usize> = vec![c.toks.start];
        starts.extend(c.toks.clone().filter(|&k| {
            let t = &self.tokens[k];
            t.line_head && t.kind == Tok::Keyword && heads.contains(&t.text(self.text))
        }));
        starts.dedup();
        (0..starts.len())
            .map(|n| {
                let first = starts[n];
                let last = starts.get(n + 1).copied().unwrap_or(c.toks.end);
                Piece {
                    start: if n == 0 {
                        c.start
                    } else {
                        self.tokens[first].start
                    },
                    end: self
                        .tokens
                        .get(last)
                        .map_or(self.text.len(), |t| t.start)
                        .min(c.end),
                    toks: first..last,
                    head: n == 0,
                }
            })
            .collect()
    }

    /// Parses one piece on its own, reporting its mistakes (results are dropped: the item as a
    /// whole has already failed).
    fn piece(&mut self, kind: ChunkKind, p: &Piece, report_syntax: bool) {
        let rules: &[Rule] = match (kind, p.head) {
            (ChunkKind::Shader, true) => &[Rule::shader_head_piece],
            (ChunkKind::Shader, false) => &[Rule::body_piece, Rule::body_tail],
            (ChunkKind::Test, true) => &[Rule::test_head_piece],
            (ChunkKind::Test, false) => &[Rule::test_piece, Rule::test_tail],
            _ => return,
        };
        let mut best: Option<Diagnostic> = None;
        for &rule in rules {
            match self.parse_piece(rule, p.start, p.end, p.toks.clone()) {
                Ok(pairs) => {
                    let mut conv = self.converter(p.start);
                    let mut scratch = super::ast::Test {
                        name: String::new(),
                        name_span: self.span(p.start, p.start),
                        givens: Vec::new(),
                        expects: Vec::new(),
                        span: self.span(p.start, p.start),
                    };
                    for pair in pairs.flatten() {
                        match pair.as_rule() {
                            Rule::let_stmt | Rule::out_stmt => {
                                conv.stmt(pair);
                            }
                            Rule::given | Rule::expect => {
                                conv.test_line(pair, &mut scratch);
                            }
                            Rule::shader_head => {
                                conv.shader_head(pair);
                            }
                            _ => {}
                        }
                    }
                    self.diags.extend(conv.diags);
                    return;
                }
                Err(d) => {
                    let pos = |d: &Diagnostic| d.primary.as_ref().map_or(0, |l| l.span.start);
                    if best.as_ref().is_none_or(|b| pos(&d) > pos(b)) {
                        best = Some(d);
                    }
                }
            }
        }
        if report_syntax {
            self.diags.extend(best);
        }
    }

    fn converter(&self, base: usize) -> Convert {
        Convert {
            file: self.file,
            base,
            diags: Vec::new(),
            added: None,
        }
    }

    /// Runs pest on `start..end` with `rule`; a failure becomes a diagnostic in the user's
    /// words.
    fn parse_piece(
        &self,
        rule: Rule,
        start: usize,
        end: usize,
        toks: std::ops::Range<usize>,
    ) -> Result<pest::iterators::Pairs<'_, Rule>, Diagnostic> {
        ShadeParser::parse(rule, &self.text[start..end]).map_err(|e| {
            let pos = start
                + match e.location {
                    pest::error::InputLocation::Pos(p) => p,
                    pest::error::InputLocation::Span((s, _)) => s,
                };
            let positives = match e.variant {
                pest::error::ErrorVariant::ParsingError { positives, .. } => positives,
                pest::error::ErrorVariant::CustomError { .. } => Vec::new(),
            };
            let d = self.explain(pos, &positives, toks.clone(), end);
            let tokens = &self.tokens[toks];
            let op_first = scan::token_at(tokens, pos).map(|k| tokens[k]).is_some_and(|t| {
                t.line_head && t.kind == Tok::Punct && "+-*/<><=>===!=&&||".contains(t.text(self.text))
            });
            if op_first {
                d.hint("a line break ends a statement: to continue an expression on the next line, end this line with the operator instead")
            } else {
                d
            }
        })
    }

    /// The diagnostic for "pest wanted one of `positives` at byte `pos`".
    fn explain(
        &self,
        pos: usize,
        positives: &[Rule],
        toks: std::ops::Range<usize>,
        end: usize,
    ) -> Diagnostic {
        let tokens = &self.tokens[toks.clone()];
        let text = self.text;
        let found_k = scan::token_at(tokens, pos);
        let found = found_k.map(|k| tokens[k]);
        let (span, what) = match found {
            None => {
                if end >= text.len() {
                    (self.span(text.len(), text.len()), "end of file".to_string())
                } else {
                    let at = pos.min(end);
                    (self.span(at, at), "the next item".to_string())
                }
            }
            Some(t) if t.kind == Tok::Newline => {
                (self.span(t.start, t.start), "end of line".into())
            }
            // A statement cut short: point at the end of its line, not at the next statement.
            Some(t)
                if t.line_head
                    && (t.kind == Tok::Keyword
                        || (matches!(t.text(text), ")" | "}")
                            && positives.iter().any(|r| EXPRESSION.contains(r))))
                    && !positives.iter().any(|r| STATEMENT.contains(r))
                    && found_k.is_some_and(|k| k > 0) =>
            {
                let before = tokens[..found_k.unwrap_or(0)].iter().rev().find(|p| {
                    !matches!(
                        p.kind,
                        Tok::Newline | Tok::LineComment | Tok::DocComment | Tok::BlockComment
                    )
                });
                match before {
                    Some(b) => (self.span(b.end, b.end), "end of line".into()),
                    None => (
                        self.span(t.start, t.end),
                        format!("keyword `{}`", t.text(text)),
                    ),
                }
            }
            Some(t) => {
                let s = t.text(text);
                let shown = if s.chars().count() > 24 {
                    format!("`{}...`", s.chars().take(20).collect::<String>())
                } else {
                    format!("`{s}`")
                };
                let shown = match t.kind {
                    Tok::Keyword => format!("keyword {shown}"),
                    _ => shown,
                };
                (self.span(t.start, t.end), shown)
            }
        };
        let label = format!("found {what}");
        let has = |r: Rule| positives.contains(&r);
        let prev = |n: usize| {
            let k = found_k.unwrap_or(tokens.len());
            tokens[..k]
                .iter()
                .rev()
                .filter(|t| {
                    !matches!(
                        t.kind,
                        Tok::LineComment | Tok::DocComment | Tok::BlockComment
                    )
                })
                .nth(n)
                .copied()
        };

        if has(Rule::ident) && found.is_some_and(|t| t.kind == Tok::Keyword) {
            let word = found.map_or("", |t| t.text(text));
            return Diagnostic::error(
                "E0015",
                format!("`{word}` is a keyword and cannot be used as a name"),
            )
            .at(span, "keyword")
            .hint(format!(
                "pick another name (e.g. `{word}_`); the keywords are {}",
                scan::KEYWORDS.join(" ")
            ));
        }
        if has(Rule::ident)
            && found.is_some_and(|t| t.is(text, "="))
            && prev(1).is_some_and(|t| t.is(text, "out"))
        {
            return Diagnostic::error("E0016", "`out` needs a type and a name")
                .at(span, "expected the output's name before `=`")
                .hint("write `out TYPE NAME = EXPR`, e.g. `out color Ci = base`");
        }
        if EXPRESSION.iter().any(|&r| has(r)) {
            let in_stops = self
                .opener(tokens, pos)
                .is_some_and(|(_, ctx)| ctx == "stops block");
            let hint = if in_stops && found.is_some_and(|t| t.is(text, ",")) {
                "each stop is `position: value`; remove the extra `,`"
            } else if found.is_some_and(|t| t.is(text, ",") || t.is(text, ")")) {
                "remove the extra `,` or write the missing value"
            } else {
                "write a value: a number, a name, a colour like #f4f1ea, or a call like image(\"t.png\")"
            };
            let message = if in_stops {
                "expected a stop `position: value`"
            } else {
                "expected an expression"
            };
            return Diagnostic::error("E0011", message)
                .at(span, label)
                .hint(hint);
        }
        // At the end of the item, a missing `}` says more than "expected a statement".
        let unclosed = found.is_none() && has(Rule::close_brace);
        if STATEMENT.iter().any(|&r| has(r)) && !unclosed {
            let (what_stmt, hint) = if has(Rule::kw_let) {
                (
                    "a statement (`let` or `out`)",
                    "a shader body holds `let NAME = EXPR` and `out TYPE NAME = EXPR` lines",
                )
            } else {
                (
                    "`given` or `expect`",
                    "a test holds `given NAME = VALUE, ...` and `expect ACTUAL == EXPECTED` lines",
                )
            };
            return Diagnostic::error(
                "E0001",
                format!("expected {what_stmt} or `}}`, found {what}"),
            )
            .at(span, label)
            .hint(hint);
        }
        if has(Rule::sep) {
            return Diagnostic::error(
                "E0014",
                format!("expected the end of the statement, found {what}"),
            )
            .at(span, "expected a new line or `;` before this")
            .hint("put each statement on its own line (or separate them with `;`)");
        }
        if has(Rule::close_paren) {
            if let Some((open, ctx)) = self.opener(tokens, pos).filter(|(t, _)| t.is(text, "(")) {
                let hint = if has(Rule::comma) {
                    "separate items with `,` and close the list with `)`"
                } else {
                    "add the missing `)`"
                };
                return Diagnostic::error(
                    "E0012",
                    format!("expected `)` to close the {ctx} opened here"),
                )
                .at(span, label)
                .also(
                    self.span(open.start, open.end),
                    format!("this {ctx} is never closed"),
                )
                .hint(hint);
            }
        }
        if has(Rule::close_brace) {
            if let Some((open, ctx)) = self.opener(tokens, pos).filter(|(t, _)| t.is(text, "{")) {
                let hint = if ctx == "stops block" {
                    "separate stops with `,` and close the block with `}`"
                } else {
                    "close it with `}`"
                };
                return Diagnostic::error(
                    "E0013",
                    format!("expected `}}` to close the {ctx} opened here"),
                )
                .at(span, label)
                .also(
                    self.span(open.start, open.end),
                    format!("this {ctx} is never closed"),
                )
                .hint(hint);
            }
        }
        let eq = [Rule::let_eq, Rule::out_eq, Rule::given_eq];
        if eq.iter().any(|&r| has(r)) {
            let hint = if has(Rule::let_eq) {
                "write `let NAME = EXPR`"
            } else if has(Rule::out_eq) {
                "write `out TYPE NAME = EXPR`"
            } else {
                "write `given NAME = VALUE, NAME = VALUE`"
            };
            return Diagnostic::error("E0018", format!("expected `=`, found {what}"))
                .at(span, label)
                .hint(hint);
        }
        if has(Rule::chunk) || (has(Rule::EOI) && !has(Rule::close_brace)) {
            return Diagnostic::error("E0019", format!("unexpected {what} outside of any item"))
                .at(span, "expected `import`, `shader` or `test`")
                .hint("statements go inside a shader's `{ }`; every item starts a new line");
        }
        let mut wanted: Vec<&str> = positives.iter().filter_map(|&r| describe(r)).collect();
        wanted.sort();
        wanted.dedup();
        let list = match wanted.split_last() {
            None => "something else".to_string(),
            Some((last, [])) => last.to_string(),
            Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
        };
        Diagnostic::error("E0001", format!("expected {list}, found {what}"))
            .at(span, label)
            .hint("see the language sketch: items are `import \"f.shade\"`, `shader NAME(params) { ... }` and `test \"name\" { ... }`")
    }

    /// The innermost bracket open at `pos` within `tokens`, with what it opens in the user's
    /// words ("call", "parameter list", "parenthesis", "shader body", "test", "stops block").
    fn opener(&self, tokens: &[Token], pos: usize) -> Option<(Token, &'static str)> {
        let text = self.text;
        let k = scan::open_bracket(tokens, text, pos)?;
        let open = tokens[k];
        let before = |k: usize| {
            tokens[..k]
                .iter()
                .rev()
                .find(|t| {
                    !matches!(
                        t.kind,
                        Tok::LineComment | Tok::DocComment | Tok::BlockComment | Tok::Newline
                    )
                })
                .copied()
        };
        let prev = before(k);
        let ctx = if open.is(text, "(") {
            match prev {
                Some(p) if p.kind == Tok::Ident => {
                    let k2 = tokens.iter().position(|t| t.start == p.start).unwrap_or(0);
                    if before(k2).is_some_and(|t| t.is(text, "shader")) {
                        "parameter list"
                    } else {
                        "call"
                    }
                }
                _ => "parenthesis",
            }
        } else {
            match prev {
                Some(p) if p.kind == Tok::Str => "test",
                Some(p) if p.is(text, ")") => {
                    // The body of a shader follows its parameter list; a stops block follows a
                    // call's arguments.
                    let close = tokens.iter().position(|t| t.start == p.start).unwrap_or(0);
                    let mut depth = 0usize;
                    let mut open_paren = 0;
                    for j in (0..=close).rev() {
                        match tokens[j].text(text) {
                            ")" => depth += 1,
                            "(" => {
                                depth -= 1;
                                if depth == 0 {
                                    open_paren = j;
                                    break;
                                }
                            }
                            _ => {}
                        }
                    }
                    let name = before(open_paren);
                    let kw = name.and_then(|n| {
                        let k3 = tokens.iter().position(|t| t.start == n.start)?;
                        before(k3)
                    });
                    if kw.is_some_and(|t| t.is(text, "shader")) {
                        "shader body"
                    } else {
                        "stops block"
                    }
                }
                _ => "stops block",
            }
        };
        Some((open, ctx))
    }
}

/// Rules whose failure means "an expression was wanted here".
const EXPRESSION: [Rule; 6] = [
    Rule::expr,
    Rule::operand,
    Rule::postfix,
    Rule::arg,
    Rule::stop,
    Rule::named,
];

/// Rules whose failure means "a statement was wanted here".
const STATEMENT: [Rule; 4] = [Rule::kw_let, Rule::kw_out, Rule::kw_given, Rule::kw_expect];

/// A grammar rule in the user's words, for "expected ..." lists (`None`: not worth naming).
fn describe(rule: Rule) -> Option<&'static str> {
    Some(match rule {
        Rule::ident | Rule::out_type => "a name",
        Rule::string => "a string",
        Rule::number => "a number",
        Rule::open_paren => "`(`",
        Rule::close_paren => "`)`",
        Rule::open_brace => "`{`",
        Rule::close_brace => "`}`",
        Rule::comma => "`,`",
        Rule::colon => "`:`",
        Rule::param_eq => "`=`",
        Rule::param => "a parameter `TYPE NAME`",
        Rule::kw_within => "`within`",
        Rule::kw_shader | Rule::kw_import | Rule::kw_test => "an item",
        Rule::kw_let | Rule::kw_out => "a statement (`let` or `out`)",
        Rule::kw_given | Rule::kw_expect => "`given` or `expect`",
        Rule::EOI => "the end of the file",
        _ => return None,
    })
}

#[cfg(test)]
mod tests;
