//! What the cursor is on or after, from the document's syntax tree: the name under it and what
//! that name is there, and the call whose argument list it is in (which argument, by position
//! or by name). Broken items are in the tree as far as they read, an unclosed argument list
//! running to the end of its statement, so these answer while a call is being typed.

use super::outline;
use crate::lang::ast::{Arg, Expr, ExprKind, Ident, Module, Param, Shader};
use crate::lang::Span;

/// What a name is where it is written.
#[derive(Clone, Copy, Debug)]
pub enum Role<'m> {
    /// The called name of a call (`ramp` in `ramp(...)`), with the name of the call it is an
    /// argument of.
    Callee { outer: Option<&'m Ident> },
    /// A member after `.`: `outAlpha` in `base.outAlpha`.
    Member { base: &'m Expr },
    /// The port of a named argument (`interpolation` in `interpolation: none`).
    Port,
    /// A shader's name where it is defined.
    Shader,
    /// Any other name: a value, a `let`, `out` or parameter name, a type.
    Other,
}

/// A name of the tree and its role.
#[derive(Clone, Copy, Debug)]
pub struct NameAt<'m> {
    pub ident: &'m Ident,
    pub role: Role<'m>,
}

/// An expression with the call it is an argument of (inside its parentheses).
pub type Placed<'m> = (&'m Expr, Option<&'m Expr>);

/// Every expression of the shaders and tests, each with the call whose argument it is part
/// of. The walk keeps its own stack: no input size drives recursion.
pub fn expressions(m: &Module) -> Vec<Placed<'_>> {
    use crate::lang::ast::{Item, Stmt};
    let mut roots: Vec<&Expr> = Vec::new();
    for item in outline::items(m) {
        match item {
            Item::Shader(s) => {
                roots.extend(s.params.iter().filter_map(|p| p.default.as_ref()));
                roots.extend(s.body.iter().filter_map(|st| match st {
                    Stmt::Let { value, .. } | Stmt::Out { value, .. } => Some(value),
                    Stmt::Error { .. } => None,
                }));
            }
            Item::Test(t) => {
                roots.extend(t.givens.iter().map(|g| &g.value));
                for e in &t.expects {
                    roots.extend([&e.actual, &e.expected]);
                    roots.extend(&e.within);
                }
            }
            _ => {}
        }
    }
    let mut out = Vec::new();
    let mut stack: Vec<Placed> = roots.into_iter().map(|e| (e, None)).collect();
    while let Some((e, outer)) = stack.pop() {
        out.push((e, outer));
        match &e.kind {
            ExprKind::Member { base, .. } => stack.push((base, outer)),
            ExprKind::Call { args, stops, .. } => {
                stack.extend(args.iter().map(|a| (&a.value, Some(e))));
                // Inside a stops block no argument list is open.
                for s in stops.iter().flatten() {
                    stack.extend([(&s.position, None), (&s.value, None)]);
                }
            }
            ExprKind::Unary { operand, .. } => stack.push((operand, outer)),
            ExprKind::Binary { lhs, rhs, .. } => stack.extend([(&**lhs, outer), (&**rhs, outer)]),
            _ => {}
        }
    }
    out
}

fn callee(call: &Expr) -> Option<&Ident> {
    match &call.kind {
        ExprKind::Call { callee, .. } => Some(callee),
        _ => None,
    }
}

/// Every name of the tree with its role.
fn names(m: &Module) -> Vec<NameAt<'_>> {
    use crate::lang::ast::{Item, Stmt};
    let mut out: Vec<NameAt> = Vec::new();
    let other = |ident| NameAt {
        ident,
        role: Role::Other,
    };
    for item in outline::items(m) {
        match item {
            Item::Shader(s) => {
                out.push(NameAt {
                    ident: &s.name,
                    role: Role::Shader,
                });
                for p in &s.params {
                    out.extend([other(&p.ty), other(&p.name)]);
                }
                for st in &s.body {
                    match st {
                        Stmt::Let { name, .. } => out.push(other(name)),
                        Stmt::Out { ty, name, .. } => out.extend([other(ty), other(name)]),
                        Stmt::Error { .. } => {}
                    }
                }
            }
            Item::Test(t) => out.extend(t.givens.iter().map(|g| other(&g.name))),
            _ => {}
        }
    }
    for (e, outer) in expressions(m) {
        match &e.kind {
            ExprKind::Ident(id) => out.push(other(id)),
            ExprKind::Member { base, member } => out.push(NameAt {
                ident: member,
                role: Role::Member { base },
            }),
            ExprKind::Call {
                callee: c, args, ..
            } => {
                out.push(NameAt {
                    ident: c,
                    role: Role::Callee {
                        outer: outer.and_then(callee),
                    },
                });
                out.extend(args.iter().filter_map(|a| a.name.as_ref()).map(|n| NameAt {
                    ident: n,
                    role: Role::Port,
                }));
            }
            _ => {}
        }
    }
    out
}

/// The name under `offset` (a cursor just after a name is on it).
pub fn name_at(m: &Module, offset: usize) -> Option<NameAt<'_>> {
    names(m).into_iter().find(|n| {
        !n.ident.name.is_empty()
            && n.ident.span.start as usize <= offset
            && offset <= n.ident.span.end as usize
    })
}

/// The call argument list the cursor is in.
#[derive(Clone, Debug, PartialEq)]
pub struct CallSite {
    /// The called name (`ramp` in `ramp(lit, |`; the shader's, in its parameter list).
    pub callee: String,
    /// The name of the call this call is an argument of (`layeredTexture` for `layer(|`).
    pub outer: Option<String>,
    /// A shader's parameter list (`shader toon(|`), not a call.
    pub header: bool,
    /// The cursor starts an argument: only blanks (or the name being typed) since `(`/`,`.
    pub at_start: bool,
    /// The port named by the argument the cursor is in (`interpolation` in
    /// `ramp(t, interpolation: |`).
    pub named: Option<String>,
    /// The cursor is right after that argument's `:` (or on the value's name being typed).
    pub value_start: bool,
    /// How many positional arguments come before the cursor's.
    pub positional: usize,
    /// The ports already given by name.
    pub given: Vec<String>,
}

/// Whether `offset` is inside the brackets `parens` (after the opening one, up to the closing
/// one; an unclosed list holds the rest of its statement).
fn inside(text: &str, parens: Span, offset: usize) -> bool {
    let (open, end) = (parens.start as usize, parens.end as usize);
    let close = if end > open + 1 && text.get(end - 1..end) == Some(")") {
        end - 1
    } else {
        end
    };
    open < offset && offset <= close
}

/// Whether a `,` stands between `from` and `offset`: the item before it is finished.
fn comma_between(text: &str, from: Span, offset: usize) -> bool {
    text.get(from.end as usize..offset)
        .is_some_and(|s| s.contains(','))
}

/// Whether `offset` is on the name `e` (being typed, or not started: an error).
fn typing(e: &Expr, offset: usize) -> bool {
    match &e.kind {
        ExprKind::Error => true,
        ExprKind::Ident(_) => e.span.start as usize <= offset && offset <= e.span.end as usize,
        _ => false,
    }
}

/// The call whose argument list holds `offset`, if any.
pub fn call_at(m: &Module, text: &str, offset: usize) -> Option<CallSite> {
    if let Some(s) = outline::shaders(m).find(|s| inside(text, s.parens, offset)) {
        return Some(header(s, text, offset));
    }
    // The innermost call: the one whose parentheses start last.
    let (call, outer) = expressions(m)
        .into_iter()
        .filter_map(|(e, outer)| match &e.kind {
            ExprKind::Call {
                parens: Some(p), ..
            } if inside(text, *p, offset) => Some((e, *p, outer)),
            _ => None,
        })
        .max_by_key(|(_, p, _)| p.start)
        .map(|(e, _, outer)| (e, outer))?;
    let ExprKind::Call { callee, args, .. } = &call.kind else {
        return None;
    };
    let started: Vec<&Arg> = args
        .iter()
        .filter(|a| a.span.start as usize <= offset)
        .collect();
    let split = started
        .iter()
        .rposition(|a| comma_between(text, a.span, offset))
        .map_or(0, |k| k + 1);
    let (done, current) = (&started[..split], started.get(split).copied());
    // Inside a string or a number: no argument starts here.
    if let Some(a) = current {
        let v = &a.value;
        let literal = matches!(
            v.kind,
            ExprKind::Str(_) | ExprKind::Float(_) | ExprKind::Int(_) | ExprKind::Hex(_)
        );
        if literal && (v.span.start as usize) < offset && offset < v.span.end as usize {
            return None;
        }
    }
    // A name typed before its `:` is not yet a port name.
    let named = current.and_then(|a| {
        let n = a.name.as_ref()?;
        (offset > n.span.end as usize).then_some((n, a))
    });
    Some(CallSite {
        callee: callee.name.clone(),
        outer: outer.and_then(self::callee).map(|c| c.name.clone()),
        header: false,
        at_start: match current {
            None => true,
            Some(a) => match &a.name {
                Some(_) => named.is_none(),
                None => typing(&a.value, offset),
            },
        },
        named: named.map(|(n, _)| n.name.clone()),
        value_start: named.is_some_and(|(_, a)| typing(&a.value, offset)),
        positional: done.iter().filter(|a| a.name.is_none()).count(),
        given: done
            .iter()
            .filter_map(|a| a.name.as_ref().map(|n| n.name.clone()))
            .collect(),
    })
}

/// The cursor in the parameter list of `s`: only whether it starts a parameter matters (a
/// type is wanted there).
fn header(s: &Shader, text: &str, offset: usize) -> CallSite {
    let started: Vec<&Param> = s
        .params
        .iter()
        .filter(|p| p.span.start as usize <= offset)
        .collect();
    let current = started
        .last()
        .filter(|p| !comma_between(text, p.span, offset));
    CallSite {
        callee: s.name.name.clone(),
        outer: None,
        header: true,
        // Blank, or the type being typed.
        at_start: current.is_none_or(|p| offset <= p.ty.span.end as usize),
        named: None,
        value_start: false,
        positional: 0,
        given: Vec::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lang::{parse, FileId};

    fn site(text_with_cursor: &str) -> Option<CallSite> {
        let offset = text_with_cursor.find('|').unwrap();
        let text = text_with_cursor.replacen('|', "", 1);
        let (m, _) = parse(FileId(0), &text);
        call_at(&m, &text, offset)
    }

    #[test]
    fn finds_the_call_and_the_argument() {
        let s = site("shader a() {\n  let x = ramp(|").unwrap();
        assert_eq!(s.callee, "ramp");
        assert!(s.at_start && s.named.is_none() && s.positional == 0 && !s.header);
        let s = site("shader a() {\n  let x = ramp(lit, interp|").unwrap();
        assert!(s.at_start);
        assert_eq!(s.positional, 1);
        let s = site("shader a() {\n  let x = ramp(t: lit, interpolation: |)").unwrap();
        assert_eq!(s.named.as_deref(), Some("interpolation"));
        assert!(s.value_start && !s.at_start);
        assert_eq!(s.given, ["t"]);
        let s = site("shader a() { let x = ramp(clamp(a, b), rgb(1, 0, 0),\n |").unwrap();
        assert_eq!(s.callee, "ramp");
        assert_eq!(s.positional, 2);
        let s = site("shader a() {\n  let y = layered(layer(|").unwrap();
        assert_eq!(s.callee, "layer");
        assert_eq!(s.outer.as_deref(), Some("layered"));
        let s = site("shader toon(float a, |").unwrap();
        assert_eq!(s.callee, "toon");
        assert!(s.header && s.at_start);
        assert!(!site("shader toon(float a, float |").unwrap().at_start);
        // The statement being typed is broken; the one after it is whole, and no call.
        let s = site("shader a() {\n  let x = ramp(lit, |\n  let y = 1\n}").unwrap();
        assert_eq!((s.callee.as_str(), s.positional), ("ramp", 1));
        assert_eq!(
            site("shader a() {\n  let x = ramp(lit,\n  let y = |1\n}"),
            None
        );
    }

    #[test]
    fn no_call_outside_argument_lists() {
        assert_eq!(site("shader a() {\n  let x = |"), None);
        assert_eq!(site("shader a() {\n  let x = ramp(t) { 0: |"), None);
        assert_eq!(site("shader a() {\n  let x = f(a)\n  let y = |"), None);
        assert_eq!(site("shader a() {\n  let x = f(\"a|b\")"), None);
        assert_eq!(site("shader a() {\n  let x = f(a)|\n}"), None);
    }

    #[test]
    fn the_name_under_the_cursor() {
        let text = "shader s() {\n  let x = ramp(lit, interpolation: none).outAlpha\n}";
        let (m, _) = parse(FileId(0), text);
        let at = |w: &str, d: usize| {
            let n = name_at(&m, text.find(w).unwrap() + d).unwrap();
            (
                n.ident.name.clone(),
                format!("{:?}", n.role)
                    .split([' ', '{'])
                    .next()
                    .unwrap()
                    .to_string(),
            )
        };
        assert_eq!(at("ramp", 0), ("ramp".into(), "Callee".into()));
        assert_eq!(at("ramp", 4), ("ramp".into(), "Callee".into()));
        assert_eq!(at("lit", 0), ("lit".into(), "Other".into()));
        assert_eq!(at("lit", 3), ("lit".into(), "Other".into()));
        assert_eq!(
            at("interpolation", 2),
            ("interpolation".into(), "Port".into())
        );
        assert_eq!(at("outAlpha", 1), ("outAlpha".into(), "Member".into()));
        assert_eq!(at("shader s", 7), ("s".into(), "Shader".into()));
        assert!(name_at(&m, text.find("= ramp").unwrap()).is_none());
    }
}
