//! `.shade` expression text: brief literals, parentheses only where needed, conversions
//! between the value types.

use super::attrs::Ty;

#[derive(Clone, Debug, PartialEq)]
pub struct Expr {
    pub text: String,
    pub ty: Ty,
    /// How loosely the text binds: 0 an atom, 1 a product, 2 a sum, 9 anything else.
    pub prec: u8,
}

impl Expr {
    pub fn new(text: impl Into<String>, ty: Ty) -> Expr {
        let text = text.into();
        let prec = if is_atom(&text) { 0 } else { 9 };
        Expr { text, ty, prec }
    }

    /// The text as an operand: wrapped in parentheses unless it is one call, name or number.
    pub fn p(&self) -> String {
        self.wrapped(0)
    }

    /// The text as an operand of an operator of precedence `prec`.
    fn wrapped(&self, prec: u8) -> String {
        if self.prec <= prec {
            self.text.clone()
        } else {
            format!("({})", self.text)
        }
    }

    /// Component `i` (0-based) as a float.
    pub fn component(&self, i: usize) -> Expr {
        let (f, names) = match self.ty {
            Ty::Float => return self.clone(),
            Ty::Color => ("split", ["r", "g", "b"]),
            Ty::Vec3 => ("splitVec3", ["x", "y", "z"]),
            Ty::Vec2 => ("splitVec2", ["x", "y", "y"]),
        };
        Expr::new(format!("{f}({}).{}", self.text, names[i.min(2)]), Ty::Float)
    }

    /// This value where a `to` is wanted: floats broadcast, colours and vec3 interchange,
    /// anything else goes through its components.
    pub fn to(&self, to: Ty) -> Expr {
        match (self.ty, to) {
            (a, b) if a == b => self.clone(),
            (Ty::Float, _) | (Ty::Color, Ty::Vec3) | (Ty::Vec3, Ty::Color) => {
                Expr::new(self.text.clone(), to)
            }
            (_, Ty::Float) => self.component(0),
            _ => {
                let c: Vec<Expr> = (0..to.width())
                    .map(|i| {
                        if i < self.ty.width() {
                            self.component(i)
                        } else {
                            Expr::new("0", Ty::Float)
                        }
                    })
                    .collect();
                compose(to, &c)
            }
        }
    }
}

/// No white space outside brackets: a number, a name, a call, a member.
fn is_atom(t: &str) -> bool {
    let mut depth = 0i32;
    for (i, c) in t.char_indices() {
        match c {
            '(' => depth += 1,
            ')' => depth -= 1,
            ' ' if depth == 0 => return false,
            '-' if depth == 0 && i > 0 => return false,
            _ => {}
        }
    }
    !t.is_empty()
}

/// A number to six significant digits, as briefly as that reads back; tiny noise (below
/// 1e-7, as Maya writes exact zeros of transformed values) is written as 0.
pub fn num(x: f32) -> String {
    if !x.is_finite() || x.abs() < 1e-7 {
        return "0".into();
    }
    let rounded: f32 = format!("{x:.5e}").parse().unwrap_or(x);
    // From 1e16 on, `{}` writes every digit and no point: an integer literal, which a float
    // of 3.4e38 overflows. The exponent form reads back as the same float.
    if rounded.abs() >= 1e16 {
        return format!("{rounded:e}");
    }
    format!("{rounded}")
}

/// `s` as a `.shade` string literal. The language's escapes are `\"`, `\\`, `\n` and `\t`;
/// any other character that changes how text is shown (a control character, a bidirectional
/// override) has no escape and becomes U+FFFD, so no written line reads other than it runs.
pub fn quote(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            c if crate::io::is_unsafe(c) => out.push('\u{fffd}'),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

pub fn literal(ty: Ty, v: &[f32]) -> Expr {
    let at = |i: usize| num(v.get(i).copied().unwrap_or(0.0));
    let text = match ty {
        Ty::Float => at(0),
        Ty::Color => format!("rgb({}, {}, {})", at(0), at(1), at(2)),
        Ty::Vec3 => format!("vec3({}, {}, {})", at(0), at(1), at(2)),
        Ty::Vec2 => format!("vec2({}, {})", at(0), at(1)),
    };
    Expr::new(text, ty)
}

/// A compound from float components.
pub fn compose(ty: Ty, c: &[Expr]) -> Expr {
    let f = match ty {
        Ty::Float => return c[0].clone(),
        Ty::Color => "rgb",
        Ty::Vec3 => "vec3",
        Ty::Vec2 => "vec2",
    };
    let args: Vec<&str> = c.iter().map(|e| e.text.as_str()).collect();
    Expr::new(format!("{f}({})", args.join(", ")), ty)
}

/// `a OP b` with operands parenthesised as needed; the type is the wider one.
pub fn bin(a: &Expr, op: &str, b: &Expr) -> Expr {
    let ty = if a.ty == Ty::Float { b.ty } else { a.ty };
    let prec = match op {
        "*" | "/" => 1,
        "+" | "-" => 2,
        _ => 3,
    };
    // Left-associative: the right operand of `-` and `/` binds tighter than the operator.
    let right = if matches!(op, "-" | "/") {
        prec - 1
    } else {
        prec
    };
    let text = format!("{} {op} {}", a.wrapped(prec), b.wrapped(right));
    Expr { text, ty, prec }
}

/// The literal's value if `e` is a literal of all-equal components (`rgb(1, 1, 1)` is 1).
pub fn constant(e: &Expr) -> Option<f32> {
    let t = e.text.as_str();
    let inner = ["rgb(", "vec3(", "vec2("]
        .iter()
        .find_map(|f| t.strip_prefix(f).and_then(|r| r.strip_suffix(')')))
        .unwrap_or(t);
    let vals: Option<Vec<f32>> = inner.split(", ").map(|x| x.parse().ok()).collect();
    let vals = vals?;
    (vals.iter().all(|&v| v == vals[0])).then_some(vals[0])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn literals_and_conversions() {
        assert_eq!(
            literal(Ty::Color, &[1.0, 0.5, 0.3]).text,
            "rgb(1, 0.5, 0.3)"
        );
        assert_eq!(num(0.735_483_9), "0.735484");
        assert_eq!(num(3.5527137e-15), "0");
        assert_eq!(num(-141.63112), "-141.631");
        assert_eq!(num(3.4e38), "3.4e38");
        assert_eq!(num(-1.234567e20), "-1.23457e20");
        assert_eq!(num(1e15), "1000000000000000");
        assert_eq!(
            quote("a\"b\\c\nd\te\u{202e}f\u{1b}"),
            "\"a\\\"b\\\\c\\nd\\te\u{fffd}f\u{fffd}\""
        );
        let c = Expr::new("file1.outColor", Ty::Color);
        assert_eq!(c.to(Ty::Float).text, "split(file1.outColor).r");
        assert_eq!(
            c.to(Ty::Vec2).text,
            "vec2(split(file1.outColor).r, split(file1.outColor).g)"
        );
        assert_eq!(
            bin(&Expr::new("a + b", Ty::Float), "*", &c).text,
            "(a + b) * file1.outColor"
        );
        assert_eq!(constant(&literal(Ty::Color, &[1.0, 1.0, 1.0])), Some(1.0));
        assert_eq!(constant(&c), None);
        assert_eq!(Expr::new("-0.5", Ty::Float).p(), "-0.5");
        let (x, y) = (Expr::new("x", Ty::Float), Expr::new("y", Ty::Float));
        let sum = bin(&x, "+", &y);
        assert_eq!(
            bin(&bin(&sum, "+", &x), "-", &sum).text,
            "x + y + x - (x + y)"
        );
        assert_eq!(
            bin(&bin(&x, "*", &y), "+", &bin(&x, "*", &y)).text,
            "x * y + x * y"
        );
    }
}
