//! pest pairs to AST nodes.
//!
//! Recursion follows bracket nesting only (bounded before pest runs); operator chains are folded
//! by an iterative precedence pass, and a chain deeper than [`MAX_EXPR_DEPTH`] is rejected so
//! later passes (and `Drop`) never recurse through a million-node spine.

use pest::iterators::Pair;

use super::Rule;
use crate::lang::ast::*;
use crate::lang::diag::Diagnostic;
use crate::lang::source::{FileId, Span};
use crate::lang::unescape;

/// The deepest expression tree accepted (operators, calls, members and parentheses all count).
pub const MAX_EXPR_DEPTH: usize = 1024;

/// Converts the pairs of one parsed piece. Mistakes the grammar cannot see (an `expect` without
/// `==`, a chain too deep) are collected in `diags`; the conversion functions then return `None`.
pub struct Convert {
    pub file: FileId,
    /// Offset of the parsed piece in the file.
    pub base: usize,
    pub diags: Vec<Diagnostic>,
    /// For a piece completed by recovery ([`super::recover`]): what follows file offset `from`
    /// was added, and its nodes are placed at offset `at` (the end of the statement), a name
    /// added there being an empty name and an expression an [`ExprKind::Error`].
    pub added: Option<Added>,
}

/// Where recovery's added text starts and where its nodes are placed (file offsets).
#[derive(Clone, Copy, Debug)]
pub struct Added {
    pub from: usize,
    pub at: usize,
}

/// An expression with the depth of its tree.
type Deep = (Expr, usize);

/// The operands and the operators between them, in source order.
type Flat = (Vec<Deep>, Vec<(BinaryOp, Span)>);

impl Convert {
    pub fn span(&self, p: &Pair<Rule>) -> Span {
        let s = p.as_span();
        Span::new(
            self.file,
            self.place(self.base + s.start()),
            self.place(self.base + s.end()),
        )
    }

    /// Where file offset `at` of the parsed text is in the tree (see [`Convert::added`]).
    fn place(&self, at: usize) -> usize {
        match self.added {
            Some(a) if at > a.from => a.at,
            _ => at,
        }
    }

    /// Whether `p` is text recovery added.
    fn is_added(&self, p: &Pair<Rule>) -> bool {
        self.added
            .is_some_and(|a| self.base + p.as_span().start() > a.from)
    }

    fn ident(&self, p: Pair<Rule>) -> Ident {
        Ident {
            name: if self.is_added(&p) {
                String::new()
            } else {
                p.as_str().to_string()
            },
            span: self.span(&p),
        }
    }

    pub fn item(&mut self, p: Pair<Rule>, doc: &[String]) -> Option<Item> {
        match p.as_rule() {
            Rule::import => {
                let s = p.into_inner().nth(1)?;
                Some(Item::Import(Import {
                    path: literal(s.as_str()),
                    span: self.span(&s),
                }))
            }
            Rule::shader => self.shader(p, doc).map(Item::Shader),
            Rule::test => self.test(p).map(Item::Test),
            _ => None,
        }
    }

    fn shader(&mut self, p: Pair<Rule>, doc: &[String]) -> Option<Shader> {
        let span = self.span(&p);
        let mut inner = p.into_inner();
        let (name, parens, params) = self.shader_head(inner.next()?)?;
        let mut body = Vec::new();
        let mut ok = true;
        for s in inner {
            match s.as_rule() {
                Rule::let_stmt | Rule::out_stmt => {
                    let span = self.span(&s);
                    match self.stmt(s) {
                        Some(s) => body.push(s),
                        // Recovery keeps the shader, with the statement an error.
                        None if self.added.is_some() => body.push(Stmt::Error { span }),
                        None => ok = false,
                    }
                }
                _ => {}
            }
        }
        ok.then(|| Shader {
            name,
            parens,
            params,
            body,
            span,
            doc: doc.to_vec(),
        })
    }

    pub fn shader_head(&mut self, p: Pair<Rule>) -> Option<(Ident, Span, Vec<Param>)> {
        let mut inner = p.into_inner();
        inner.next(); // `shader`
        let name = self.ident(inner.next()?);
        let mut params = Vec::new();
        let mut ok = true;
        let list = inner.next()?;
        let parens = self.span(&list);
        for param in list.into_inner().filter(|q| q.as_rule() == Rule::param) {
            let span = self.span(&param);
            let mut q = param.into_inner();
            let ty = self.ident(q.next()?);
            let name = self.ident(q.next()?);
            let default = match q.nth(1) {
                Some(e) => match self.expr(e) {
                    Some(e) => Some(e),
                    None => {
                        ok = false;
                        None
                    }
                },
                None => None,
            };
            params.push(Param {
                ty,
                name,
                default,
                span,
            });
        }
        ok.then_some((name, parens, params))
    }

    /// A `let` or `out` statement (other rules: `None`).
    pub fn stmt(&mut self, p: Pair<Rule>) -> Option<Stmt> {
        let span = self.span(&p);
        let rule = p.as_rule();
        let mut inner = p.into_inner().skip(1);
        match rule {
            Rule::let_stmt => {
                let name = self.ident(inner.next()?);
                let value = self.expr(inner.nth(1)?)?;
                Some(Stmt::Let { name, value, span })
            }
            Rule::out_stmt => {
                let ty = self.ident(inner.next()?.into_inner().next()?);
                let name = self.ident(inner.next()?);
                let value = self.expr(inner.nth(1)?)?;
                Some(Stmt::Out {
                    ty,
                    name,
                    value,
                    span,
                })
            }
            _ => None,
        }
    }

    fn test(&mut self, p: Pair<Rule>) -> Option<Test> {
        let span = self.span(&p);
        let mut inner = p.into_inner();
        let (name, name_span) = self.test_head(inner.next()?)?;
        let mut test = Test {
            name,
            name_span,
            givens: Vec::new(),
            expects: Vec::new(),
            span,
        };
        let mut ok = true;
        for line in inner {
            ok &= self.test_line(line, &mut test).is_some();
        }
        // Recovery keeps the test with the lines that read.
        (ok || self.added.is_some()).then_some(test)
    }

    pub fn test_head(&mut self, p: Pair<Rule>) -> Option<(String, Span)> {
        let s = p.into_inner().nth(1)?;
        Some((literal(s.as_str()), self.span(&s)))
    }

    /// Adds a `given` or `expect` line to `test` (other rules are ignored).
    pub fn test_line(&mut self, p: Pair<Rule>, test: &mut Test) -> Option<()> {
        match p.as_rule() {
            Rule::given => {
                let mut ok = true;
                for a in p.into_inner().filter(|a| a.as_rule() == Rule::assign) {
                    let span = self.span(&a);
                    let mut q = a.into_inner();
                    let name = self.ident(q.next()?);
                    match self.expr(q.nth(1)?) {
                        Some(value) => test.givens.push(Given { name, value, span }),
                        None => ok = false,
                    }
                }
                ok.then_some(())
            }
            Rule::expect => {
                let span = self.span(&p);
                let mut inner = p.into_inner().skip(1);
                let e = inner.next()?;
                let whole = self.span(&e);
                let (operands, ops) = self.flat(e)?;
                let Some(split) = ops.iter().position(|(op, _)| *op == BinaryOp::Eq) else {
                    self.diags.push(
                        Diagnostic::error("E0017", "`expect` needs `==` between the actual and the expected value")
                            .at(whole, "no top-level `==` in this expression")
                            .hint("write `expect ACTUAL == EXPECTED` (optionally followed by `within TOLERANCE`)"),
                    );
                    return None;
                };
                let mut operands = operands;
                let mut ops = ops;
                let rhs_operands = operands.split_off(split + 1);
                let rhs_ops = ops.split_off(split + 1);
                ops.pop();
                let actual = self.climb(operands, ops)?.0;
                let expected = self.climb(rhs_operands, rhs_ops)?.0;
                let within = match inner.nth(1) {
                    Some(w) => Some(self.expr(w)?),
                    None => None,
                };
                test.expects.push(Expect {
                    actual,
                    expected,
                    within,
                    span,
                });
                Some(())
            }
            _ => Some(()),
        }
    }

    pub fn expr(&mut self, p: Pair<Rule>) -> Option<Expr> {
        Some(self.deep_expr(p)?.0)
    }

    fn deep_expr(&mut self, p: Pair<Rule>) -> Option<Deep> {
        let (operands, ops) = self.flat(p)?;
        self.climb(operands, ops)
    }

    /// The operands and operators of an `expr`, in order.
    fn flat(&mut self, p: Pair<Rule>) -> Option<Flat> {
        let mut operands = Vec::new();
        let mut ops = Vec::new();
        for q in p.into_inner() {
            if q.as_rule() == Rule::operand {
                operands.push(self.operand(q)?);
            } else {
                ops.push((binary_op(q.as_rule())?, self.span(&q)));
            }
        }
        Some((operands, ops))
    }

    /// Folds `a op b op c ...` by precedence, left-associative, without recursion.
    fn climb(&mut self, operands: Vec<Deep>, ops: Vec<(BinaryOp, Span)>) -> Option<Deep> {
        let mut values: Vec<Deep> = Vec::with_capacity(operands.len());
        let mut pending: Vec<(BinaryOp, Span)> = Vec::new();
        let mut operands = operands.into_iter();
        values.push(operands.next()?);
        for (op, op_span) in ops {
            while pending
                .last()
                .is_some_and(|(top, _)| top.precedence() >= op.precedence())
            {
                self.reduce(&mut values, &mut pending)?;
            }
            pending.push((op, op_span));
            values.push(operands.next()?);
        }
        while !pending.is_empty() {
            self.reduce(&mut values, &mut pending)?;
        }
        values.pop()
    }

    fn reduce(
        &mut self,
        values: &mut Vec<Deep>,
        pending: &mut Vec<(BinaryOp, Span)>,
    ) -> Option<()> {
        let (op, op_span) = pending.pop()?;
        let (rhs, rd) = values.pop()?;
        let (lhs, ld) = values.pop()?;
        let depth = self.deeper(ld.max(rd), op_span)?;
        values.push((
            Expr {
                span: lhs.span.to(rhs.span),
                kind: ExprKind::Binary {
                    op,
                    lhs: Box::new(lhs),
                    rhs: Box::new(rhs),
                },
            },
            depth,
        ));
        Some(())
    }

    /// `depth + 1`, or a diagnostic at `at` when that is too deep.
    fn deeper(&mut self, depth: usize, at: Span) -> Option<usize> {
        if depth < MAX_EXPR_DEPTH {
            return Some(depth + 1);
        }
        self.diags.push(
            Diagnostic::error(
                "E0005",
                format!("expression nested deeper than {MAX_EXPR_DEPTH} levels"),
            )
            .at(at, "the limit is reached here")
            .hint("split it into smaller parts with `let` bindings"),
        );
        None
    }

    fn operand(&mut self, p: Pair<Rule>) -> Option<Deep> {
        let mut prefixes = Vec::new();
        let mut value = None;
        for q in p.into_inner() {
            match q.as_rule() {
                Rule::neg => prefixes.push((UnaryOp::Neg, self.span(&q))),
                Rule::not => prefixes.push((UnaryOp::Not, self.span(&q))),
                _ => value = Some(self.postfix(q)?),
            }
        }
        let (mut e, mut depth) = value?;
        for (op, span) in prefixes.into_iter().rev() {
            depth = self.deeper(depth, span)?;
            e = Expr {
                span: span.to(e.span),
                kind: ExprKind::Unary {
                    op,
                    operand: Box::new(e),
                },
            };
        }
        Some((e, depth))
    }

    fn postfix(&mut self, p: Pair<Rule>) -> Option<Deep> {
        let mut inner = p.into_inner();
        let (mut e, mut depth) = self.primary(inner.next()?)?;
        for m in inner {
            let member = self.ident(m.into_inner().next()?);
            depth = self.deeper(depth, member.span)?;
            e = Expr {
                span: e.span.to(member.span),
                kind: ExprKind::Member {
                    base: Box::new(e),
                    member,
                },
            };
        }
        Some((e, depth))
    }

    fn primary(&mut self, p: Pair<Rule>) -> Option<Deep> {
        let span = self.span(&p);
        let leaf = |kind| Some((Expr { kind, span }, 1));
        match p.as_rule() {
            Rule::number => self.number(p.as_str(), span).and_then(leaf),
            Rule::string => leaf(ExprKind::Str(literal(p.into_inner().next()?.as_str()))),
            Rule::hex => leaf(ExprKind::Hex(hex(&p.as_str()[1..])?)),
            Rule::boolean => leaf(ExprKind::Bool(p.as_str() == "true")),
            Rule::ident if self.is_added(&p) => leaf(ExprKind::Error),
            Rule::ident => leaf(ExprKind::Ident(self.ident(p))),
            Rule::paren => {
                let (inner, depth) = self.deep_expr(p.into_inner().nth(1)?)?;
                // The parentheses belong to the expression's extent.
                Some((
                    Expr {
                        kind: inner.kind,
                        span,
                    },
                    depth,
                ))
            }
            Rule::call => self.call(p, span),
            _ => None,
        }
    }

    fn call(&mut self, p: Pair<Rule>, span: Span) -> Option<Deep> {
        let mut inner = p.into_inner();
        let callee = self.ident(inner.next()?);
        let mut args = Vec::new();
        let mut stops = None;
        let mut parens = None;
        let mut depth = 0;
        for part in inner {
            match part.as_rule() {
                Rule::args => {
                    parens = Some(self.span(&part));
                    for a in part.into_inner().filter(|a| a.as_rule() == Rule::arg) {
                        let a = a.into_inner().next()?;
                        let span = self.span(&a);
                        let (name, value) = if a.as_rule() == Rule::named {
                            let mut q = a.into_inner();
                            let name = self.ident(q.next()?);
                            (Some(name), self.deep_expr(q.nth(1)?)?)
                        } else {
                            (None, self.deep_expr(a)?)
                        };
                        depth = depth.max(value.1);
                        args.push(Arg {
                            name,
                            value: value.0,
                            span,
                        });
                    }
                }
                Rule::stops => {
                    let mut list = Vec::new();
                    for s in part.into_inner().filter(|s| s.as_rule() == Rule::stop) {
                        let span = self.span(&s);
                        let mut q = s.into_inner();
                        let position = self.deep_expr(q.next()?)?;
                        let value = self.deep_expr(q.nth(1)?)?;
                        depth = depth.max(position.1).max(value.1);
                        list.push(Stop {
                            position: position.0,
                            value: value.0,
                            span,
                        });
                    }
                    stops = Some(list);
                }
                _ => {}
            }
        }
        let depth = self.deeper(depth, callee.span)?;
        Some((
            Expr {
                kind: ExprKind::Call {
                    callee,
                    parens,
                    args,
                    stops,
                },
                span,
            },
            depth,
        ))
    }

    fn number(&mut self, s: &str, span: Span) -> Option<ExprKind> {
        // The scanner has already rejected numbers out of range; this is the same check for
        // safety, not a second source of messages in practice.
        let kind = if s.contains(['.', 'e', 'E']) {
            s.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .map(ExprKind::Float)
        } else {
            s.parse::<i64>().ok().map(ExprKind::Int)
        };
        if kind.is_none() {
            self.diags.push(
                Diagnostic::error("E0008", format!("`{s}` is out of range"))
                    .at(span, "out of range")
                    .hint("floats must stay below about 1.8e308, integers must fit in 64 bits"),
            );
        }
        kind
    }
}

fn binary_op(rule: Rule) -> Option<BinaryOp> {
    Some(match rule {
        Rule::or => BinaryOp::Or,
        Rule::and => BinaryOp::And,
        Rule::eq => BinaryOp::Eq,
        Rule::ne => BinaryOp::Ne,
        Rule::lt => BinaryOp::Lt,
        Rule::le => BinaryOp::Le,
        Rule::gt => BinaryOp::Gt,
        Rule::ge => BinaryOp::Ge,
        Rule::add => BinaryOp::Add,
        Rule::sub => BinaryOp::Sub,
        Rule::mul => BinaryOp::Mul,
        Rule::div => BinaryOp::Div,
        _ => return None,
    })
}

/// The bytes of `rrggbb` or `rgb` (each digit doubled).
fn hex(digits: &str) -> Option<[u8; 3]> {
    let d: Vec<u8> = digits
        .chars()
        .map(|c| c.to_digit(16).map(|v| v as u8))
        .collect::<Option<_>>()?;
    match d[..] {
        [r, g, b] => Some([r * 17, g * 17, b * 17]),
        [r1, r0, g1, g0, b1, b0] => Some([r1 * 16 + r0, g1 * 16 + g0, b1 * 16 + b0]),
        _ => None,
    }
}

/// The value of a string literal, quoted or its inside (the grammar has validated its escapes;
/// quotes are stripped only as a pair, so an inside ending in `\"` keeps its quote).
fn literal(s: &str) -> String {
    unescape(
        s.strip_prefix('"')
            .and_then(|s| s.strip_suffix('"'))
            .unwrap_or(s),
    )
}
