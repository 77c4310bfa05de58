//! The syntax tree of a `.shade` file, exactly as written (no name resolution, no types).
//!
//! Every node carries the [`Span`] it was parsed from, so errors found later still point at
//! `file.shade:12:9`.
//!
//! The tree has every item of the text, whole or not: an item with a syntax error is an
//! [`Item::Error`] holding what could be read of it, with [`Stmt::Error`] for a statement that
//! could not be read and [`ExprKind::Error`] where an expression is missing. The mistakes
//! themselves are the parser's diagnostics, beside the tree; only the editor reads broken items
//! (the graph builder sees whole ones: [`Module::items`] of the other kinds).

use super::source::Span;

/// An identifier with its location.
#[derive(Clone, Debug, PartialEq)]
pub struct Ident {
    pub name: String,
    pub span: Span,
}

/// One parsed file.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Module {
    pub items: Vec<Item>,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Item {
    Import(Import),
    Shader(Shader),
    Test(Test),
    /// An item with a syntax error, or text at the top level that starts no item.
    Error(ErrorItem),
}

/// A broken item: its extent (to the next item) and what could be read of it.
#[derive(Clone, Debug, PartialEq)]
pub struct ErrorItem {
    /// The item as far as it could be read (an import, shader or test, never an error), or
    /// `None` when nothing of it could be.
    pub partial: Option<Box<Item>>,
    pub span: Span,
}

/// `import "lib/paper.shade"` — the shaders of that file become usable as nodes here.
#[derive(Clone, Debug, PartialEq)]
pub struct Import {
    pub path: String,
    /// The span of the string literal.
    pub span: Span,
}

/// `shader NAME(params) { body }`.
#[derive(Clone, Debug, PartialEq)]
pub struct Shader {
    pub name: Ident,
    /// The `( ... )` of the parameter list.
    pub parens: Span,
    pub params: Vec<Param>,
    pub body: Vec<Stmt>,
    pub span: Span,
    /// Doc comment lines (`///`) directly above the shader, without the slashes.
    pub doc: Vec<String>,
}

/// `float scale = 3.0` — a typed parameter with an optional default.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    /// The type keyword as written (checked later, so a typo gets a "did you mean").
    pub ty: Ident,
    pub name: Ident,
    pub default: Option<Expr>,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Stmt {
    /// `let NAME = EXPR`
    Let {
        name: Ident,
        value: Expr,
        span: Span,
    },
    /// `out TYPE NAME = EXPR`
    Out {
        ty: Ident,
        name: Ident,
        value: Expr,
        span: Span,
    },
    /// A statement of a broken item that could not be read at all.
    Error { span: Span },
}

/// `test "name" { given k = v, ...; expect a == b within tol; ... }`
#[derive(Clone, Debug, PartialEq)]
pub struct Test {
    pub name: String,
    pub name_span: Span,
    pub givens: Vec<Given>,
    pub expects: Vec<Expect>,
    pub span: Span,
}

/// `given luminance = 0.3` — a context value (or a parameter) fixed for the test.
#[derive(Clone, Debug, PartialEq)]
pub struct Given {
    pub name: Ident,
    pub value: Expr,
    pub span: Span,
}

/// `expect LHS == RHS within TOL` (`within` optional: exact up to 1e-5).
#[derive(Clone, Debug, PartialEq)]
pub struct Expect {
    pub actual: Expr,
    pub expected: Expr,
    pub within: Option<Expr>,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Expr {
    pub kind: ExprKind,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum ExprKind {
    Float(f64),
    Int(i64),
    Bool(bool),
    Str(String),
    /// `#rrggbb` (or `#rgb`): sRGB-encoded bytes as written; decoded to linear by the builder.
    Hex([u8; 3]),
    /// A name: a `let` binding, a parameter, an enum value (`none`), or a shader/node used
    /// without arguments.
    Ident(Ident),
    /// `base.outAlpha`, `charcoal.Ci`
    Member {
        base: Box<Expr>,
        member: Ident,
    },
    /// `node(args) { stops }`; `rgb(..)`, `vec2(..)`, `vec3(..)` are calls too.
    Call {
        callee: Ident,
        /// The `( ... )` of the arguments (`None` for `ramp { ... }`); in a broken item an
        /// unclosed list runs to the end of its statement.
        parens: Option<Span>,
        args: Vec<Arg>,
        /// The trailing `{ position: value, ... }` block of a ramp-like node, if written.
        stops: Option<Vec<Stop>>,
    },
    Unary {
        op: UnaryOp,
        operand: Box<Expr>,
    },
    Binary {
        op: BinaryOp,
        lhs: Box<Expr>,
        rhs: Box<Expr>,
    },
    /// Where a broken item misses an expression (`let x = ramp(lit, |`); its span is empty.
    Error,
}

/// A call argument: positional (`name: None`) or named.
#[derive(Clone, Debug, PartialEq)]
pub struct Arg {
    pub name: Option<Ident>,
    pub value: Expr,
    pub span: Span,
}

/// `0.111: triplanar(...)` — one entry of a stops block.
#[derive(Clone, Debug, PartialEq)]
pub struct Stop {
    pub position: Expr,
    pub value: Expr,
    pub span: Span,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UnaryOp {
    Neg,
    Not,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BinaryOp {
    Add,
    Sub,
    Mul,
    Div,
    Lt,
    Le,
    Gt,
    Ge,
    Eq,
    Ne,
    And,
    Or,
}

impl BinaryOp {
    /// The registry node an operator becomes.
    pub fn node_name(self) -> &'static str {
        match self {
            BinaryOp::Add => "add",
            BinaryOp::Sub => "sub",
            BinaryOp::Mul => "mul",
            BinaryOp::Div => "div",
            BinaryOp::Lt => "lt",
            BinaryOp::Le => "le",
            BinaryOp::Gt => "gt",
            BinaryOp::Ge => "ge",
            BinaryOp::Eq => "eq",
            BinaryOp::Ne => "ne",
            BinaryOp::And => "and",
            BinaryOp::Or => "or",
        }
    }

    /// Binding strength: `* /` > `+ -` > `< <= > >=` > `== !=` > `&&` > `||`.
    pub fn precedence(self) -> u8 {
        match self {
            BinaryOp::Mul | BinaryOp::Div => 6,
            BinaryOp::Add | BinaryOp::Sub => 5,
            BinaryOp::Lt | BinaryOp::Le | BinaryOp::Gt | BinaryOp::Ge => 4,
            BinaryOp::Eq | BinaryOp::Ne => 3,
            BinaryOp::And => 2,
            BinaryOp::Or => 1,
        }
    }

    pub fn symbol(self) -> &'static str {
        match self {
            BinaryOp::Add => "+",
            BinaryOp::Sub => "-",
            BinaryOp::Mul => "*",
            BinaryOp::Div => "/",
            BinaryOp::Lt => "<",
            BinaryOp::Le => "<=",
            BinaryOp::Gt => ">",
            BinaryOp::Ge => ">=",
            BinaryOp::Eq => "==",
            BinaryOp::Ne => "!=",
            BinaryOp::And => "&&",
            BinaryOp::Or => "||",
        }
    }
}

impl UnaryOp {
    pub fn node_name(self) -> &'static str {
        match self {
            UnaryOp::Neg => "neg",
            UnaryOp::Not => "not",
        }
    }
}
