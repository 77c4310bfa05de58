//! What can be read of a broken item, so the tree holds every item of the text (the editor
//! answers from it while an item is being typed).
//!
//! Recovery completes a piece instead of giving up on it, as tree-sitter inserts its MISSING
//! nodes: the piece (the item's head, or the statements of one line) is parsed; at its first
//! mistake the rest of the piece is cut, and what the grammar wanted at the end is added (the
//! punctuation it names, `_` where a name or an expression was wanted) until the piece parses.
//! The added text becomes empty names and [`ExprKind::Error`] nodes placed at the end of the
//! piece, so an unclosed `ramp(lit, ` is a call whose argument list runs to the next
//! statement. A piece that cannot be completed (a lexical mistake, nesting too deep for pest)
//! is a [`Stmt::Error`]. No diagnostic is made here: they are the parser's, from the same
//! pieces.

use pest::iterators::Pairs;
use pest::Parser as _;

use super::convert::{Added, Convert};
use super::scan::{self, Tok};
use super::{Chunk, ChunkKind, Parse, Piece, Rule, ShadeParser, EXPRESSION};
use crate::lang::ast::*;

/// At most this many cuts and additions complete a piece (every bracket still open, a few
/// names and punctuation).
const MAX_STEPS: usize = 2 * scan::MAX_NESTING + 16;

impl Parse<'_> {
    /// Chunk `c`, which has a mistake, as a broken item.
    pub(super) fn broken(&self, c: &Chunk) -> ErrorItem {
        let span = self.span(self.first_code(c), self.item_end(c));
        let partial = match c.kind {
            ChunkKind::Preamble => None,
            _ => self.partial(c).map(|mut item| {
                match &mut item {
                    Item::Shader(s) => s.span = s.span.to(span),
                    Item::Test(t) => t.span = t.span.to(span),
                    _ => {}
                }
                Box::new(item)
            }),
        };
        ErrorItem { partial, span }
    }

    /// The start of the chunk's first token that is not a comment or a line break.
    fn first_code(&self, c: &Chunk) -> usize {
        self.tokens[c.toks.clone()]
            .iter()
            .find(|t| !is_blank(t.kind))
            .map_or(c.start, |t| t.start)
    }

    /// Where a broken item ends: after its closing `}` when its last token is one, else where
    /// the next item starts (an item being typed holds the lines below it).
    fn item_end(&self, c: &Chunk) -> usize {
        match self.tokens[c.toks.clone()]
            .iter()
            .rev()
            .find(|t| !is_blank(t.kind))
        {
            Some(t) if t.is(self.text, "}") => t.end,
            _ => c.end,
        }
    }

    /// The item of chunk `c` as far as it can be read: its head piece completed into a whole
    /// item, then the statements of each further piece.
    fn partial(&self, c: &Chunk) -> Option<Item> {
        let mut pieces = self.pieces(c);
        if pieces.is_empty() {
            pieces.push(Piece {
                start: c.start,
                end: c.end,
                toks: c.toks.clone(),
                head: true,
            });
        }
        let mut item = self.completed(Rule::chunk, &pieces[0], |conv, pairs| {
            let p = pairs
                .flatten()
                .find(|p| matches!(p.as_rule(), Rule::import | Rule::shader | Rule::test))?;
            conv.item(p, &c.doc)
        })?;
        for piece in &pieces[1..] {
            match &mut item {
                Item::Shader(s) => self.statements(piece, &mut s.body),
                Item::Test(t) => self.test_lines(piece, t),
                _ => {}
            }
        }
        Some(item)
    }

    /// The `let` and `out` statements of piece `p`, each a [`Stmt::Error`] when it cannot be
    /// read.
    fn statements(&self, p: &Piece, body: &mut Vec<Stmt>) {
        let read = self.completed(Rule::body_piece, p, |conv, pairs| {
            let stmts = pairs
                .flatten()
                .filter(|q| matches!(q.as_rule(), Rule::let_stmt | Rule::out_stmt))
                .map(|q| {
                    let span = conv.span(&q);
                    conv.stmt(q).unwrap_or(Stmt::Error { span })
                })
                .collect::<Vec<_>>();
            (!stmts.is_empty()).then_some(stmts)
        });
        match read {
            Some(stmts) => body.extend(stmts),
            None => body.push(Stmt::Error {
                span: self.span(p.start, p.end),
            }),
        }
    }

    /// The `given` and `expect` lines of piece `p` that can be read.
    fn test_lines(&self, p: &Piece, test: &mut Test) {
        self.completed(Rule::test_piece, p, |conv, pairs| {
            for q in pairs.flatten() {
                if matches!(q.as_rule(), Rule::given | Rule::expect) {
                    conv.test_line(q, test);
                }
            }
            Some(())
        });
    }

    /// Parses piece `p` with `rule`, completed as needed, and hands the pairs to `read` with a
    /// converter that places the added text at the end of the piece. `None` when the piece
    /// cannot be completed.
    fn completed<T>(
        &self,
        rule: Rule,
        p: &Piece,
        read: impl FnOnce(&mut Convert, Pairs<'_, Rule>) -> Option<T>,
    ) -> Option<T> {
        let toks = &self.tokens[p.toks.clone()];
        // pest recurses per bracket: too deep a piece is never handed to it.
        if scan::too_deep(toks, self.text).is_some() {
            return None;
        }
        // A trailing comment would swallow what is added: the piece ends at its last code.
        let end = toks
            .iter()
            .rev()
            .find(|t| !is_blank(t.kind))
            .map_or(p.start, |t| t.end)
            .clamp(p.start, p.end);
        let (text, own) = complete(rule, &self.text[p.start..end])?;
        let pairs = ShadeParser::parse(rule, &text).ok()?;
        let mut conv = self.converter(p.start);
        conv.added = Some(Added {
            from: p.start + own,
            at: p.end,
        });
        let out = read(&mut conv, pairs);
        // Mistakes the conversion finds (a chain too deep) are the parser's to report.
        conv.diags.clear();
        out
    }
}

fn is_blank(kind: Tok) -> bool {
    matches!(
        kind,
        Tok::Newline | Tok::LineComment | Tok::DocComment | Tok::BlockComment
    )
}

/// `text` cut at its first mistake and completed until `rule` accepts it: the text, and the
/// length of its start that is the user's.
fn complete(rule: Rule, text: &str) -> Option<(String, usize)> {
    let mut s = text.to_string();
    let mut own = s.len();
    for _ in 0..MAX_STEPS {
        let e = match ShadeParser::parse(rule, &s) {
            Ok(_) => return Some((s, own)),
            Err(e) => e,
        };
        let at = match e.location {
            pest::error::InputLocation::Pos(p) => p,
            pest::error::InputLocation::Span((p, _)) => p,
        };
        if at < own {
            // The rest of the piece is the mistake.
            s.truncate(at);
            own = at;
            continue;
        }
        if at < s.len() {
            // What was added does not fit.
            return None;
        }
        let wanted = match e.variant {
            pest::error::ErrorVariant::ParsingError { positives, .. } => positives,
            pest::error::ErrorVariant::CustomError { .. } => Vec::new(),
        };
        s.push_str(addition(&wanted)?);
    }
    None
}

/// What to add where the grammar wanted one of `wanted`: the shortest way on (closing a list
/// before filling it in). A space first, so nothing added joins the word before it.
fn addition(wanted: &[Rule]) -> Option<&'static str> {
    let has = |r: Rule| wanted.contains(&r);
    let any = |rs: &[Rule]| rs.iter().any(|&r| has(r));
    Some(if has(Rule::close_paren) {
        " )"
    } else if has(Rule::close_brace) {
        " }"
    } else if any(&[Rule::let_eq, Rule::out_eq, Rule::given_eq, Rule::param_eq]) {
        " ="
    } else if has(Rule::colon) {
        " :"
    } else if any(&[Rule::ident, Rule::out_type, Rule::param, Rule::assign]) || any(&EXPRESSION) {
        " _"
    } else if has(Rule::string) {
        " \"\""
    } else if has(Rule::open_brace) {
        " {"
    } else if has(Rule::open_paren) {
        " ("
    } else {
        return None;
    })
}
