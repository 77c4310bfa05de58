use super::*;
use crate::lang::ast::*;

const F: FileId = FileId(0);

fn sp(start: usize, end: usize) -> Span {
    Span::new(F, start, end)
}

fn ok(src: &str) -> Module {
    let (m, d) = parse(F, src);
    assert!(d.is_empty(), "{src}\n{d:#?}");
    m
}

/// The codes and 1-based line:col of every diagnostic.
fn errs(src: &str) -> Vec<(&'static str, usize, usize)> {
    let (_, d) = parse(F, src);
    let file = crate::lang::source::SourceFile::new("t".into(), src.into());
    d.iter()
        .map(|d| {
            let (l, c) = file.line_col(d.primary.as_ref().map_or(0, |p| p.span.start as usize));
            (d.code, l, c)
        })
        .collect()
}

/// The value of the single `let` in `shader s() { let x = EXPR }`.
fn expr(e: &str) -> Expr {
    let src = format!("shader s() {{ let x = {e} }}");
    match &ok(&src).items[..] {
        [Item::Shader(s)] => match &s.body[..] {
            [Stmt::Let { value, .. }] => value.clone(),
            b => panic!("{b:?}"),
        },
        m => panic!("{m:?}"),
    }
}

/// An expression as a compact string (spans dropped): `(a + (b * c))`, `-(x)`, `f(a, k: v){p: v}`.
fn show(e: &Expr) -> String {
    match &e.kind {
        ExprKind::Float(v) => format!("{v:?}"),
        ExprKind::Int(v) => format!("{v}i"),
        ExprKind::Bool(b) => b.to_string(),
        ExprKind::Str(s) => format!("{s:?}"),
        ExprKind::Hex(h) => format!("#{:02x}{:02x}{:02x}", h[0], h[1], h[2]),
        ExprKind::Ident(i) => i.name.clone(),
        ExprKind::Member { base, member } => format!("{}.{}", show(base), member.name),
        ExprKind::Unary { op, operand } => {
            format!(
                "{}({})",
                if *op == UnaryOp::Neg { "-" } else { "!" },
                show(operand)
            )
        }
        ExprKind::Binary { op, lhs, rhs } => {
            format!("({} {} {})", show(lhs), op.symbol(), show(rhs))
        }
        ExprKind::Call {
            callee,
            args,
            stops,
            ..
        } => {
            let args: Vec<String> = args
                .iter()
                .map(|a| match &a.name {
                    Some(n) => format!("{}: {}", n.name, show(&a.value)),
                    None => show(&a.value),
                })
                .collect();
            let mut s = format!("{}({})", callee.name, args.join(", "));
            if let Some(stops) = stops {
                let st: Vec<String> = stops
                    .iter()
                    .map(|s| format!("{}: {}", show(&s.position), show(&s.value)))
                    .collect();
                s += &format!("{{{}}}", st.join(", "));
            }
            s
        }
        ExprKind::Error => "?".into(),
    }
}

#[test]
fn literals() {
    assert_eq!(show(&expr("1")), "1i");
    assert_eq!(show(&expr("1.5")), "1.5");
    assert_eq!(show(&expr(".5")), "0.5");
    assert_eq!(show(&expr("1e-3")), "0.001");
    assert_eq!(show(&expr("2E2")), "200.0");
    assert_eq!(show(&expr("true")), "true");
    assert_eq!(show(&expr("false")), "false");
    assert_eq!(expr("#f4f1ea").kind, ExprKind::Hex([0xf4, 0xf1, 0xea]));
    assert_eq!(expr("#fff").kind, ExprKind::Hex([0xff, 0xff, 0xff]));
    assert_eq!(expr("#A0b").kind, ExprKind::Hex([0xaa, 0x00, 0xbb]));
    assert_eq!(
        expr(r#""a\"b\\c\nd\te""#).kind,
        ExprKind::Str("a\"b\\c\nd\te".into())
    );
    assert_eq!(expr(r#""""#).kind, ExprKind::Str(String::new()));
}

#[test]
fn precedence_and_associativity() {
    assert_eq!(show(&expr("a + b * c")), "(a + (b * c))");
    assert_eq!(show(&expr("a - b - c")), "((a - b) - c)");
    assert_eq!(show(&expr("a / b * c")), "((a / b) * c)");
    assert_eq!(show(&expr("-a.b")), "-(a.b)");
    assert_eq!(show(&expr("!-x")), "!(-(x))");
    assert_eq!(show(&expr("a < b == c")), "((a < b) == c)");
    assert_eq!(
        show(&expr("a || b && c != d >= e - f")),
        "(a || (b && (c != (d >= (e - f)))))"
    );
    assert_eq!(show(&expr("(a + b) * c")), "((a + b) * c)");
    assert_eq!(show(&expr("a <= b")), "(a <= b)");
    assert_eq!(show(&expr("a >\n b")), "(a > b)");
    assert_eq!(show(&expr("info.facingRatio.x")), "info.facingRatio.x");
    assert_eq!(show(&expr("f(x).r")), "f(x).r");
}

#[test]
fn spans_of_expressions() {
    // shader s() { let x = ...   the expression starts at byte 21
    let e = expr("-a.b + (c)");
    assert_eq!(e.span, sp(21, 31));
    let ExprKind::Binary { lhs, rhs, .. } = e.kind else {
        panic!()
    };
    assert_eq!(lhs.span, sp(21, 25));
    assert_eq!(rhs.span, sp(28, 31), "parentheses are part of the span");
}

#[test]
fn calls_args_and_stops() {
    assert_eq!(
        show(&expr("ramp(lum, interpolation: none)")),
        "ramp(lum, interpolation: none)"
    );
    assert_eq!(show(&expr("rgb(1, 0, 0,)")), "rgb(1i, 0i, 0i)");
    assert_eq!(show(&expr("vec2()")), "vec2()");
    assert_eq!(
        show(&expr(
            "ramp(lum) {\n 0.0: a,\n 0.111: image(\"t1.png\"),\n }"
        )),
        "ramp(lum){0.0: a, 0.111: image(\"t1.png\")}"
    );
    assert_eq!(
        show(&expr("ramp { 0: a, 1 - x: b }")),
        "ramp(){0i: a, (1i - x): b}"
    );
    assert_eq!(show(&expr("ramp {}")), "ramp(){}");
    assert_eq!(show(&expr("f(\n a,\n k:\n 2\n)")), "f(a, k: 2i)");
    let ExprKind::Call { args, .. } = expr("f(k: 2)").kind else {
        panic!()
    };
    assert_eq!(args[0].span, sp(23, 27));
    assert_eq!(args[0].name.as_ref().map(|n| n.span), Some(sp(23, 24)));
}

#[test]
fn whole_file() {
    let src = "import \"lib/paper.shade\"\n\n/// Charcoal tones.\n///   indented\nshader charcoal(float scale = 3.0, color chalk = #f4f1ea, texture tone = image(\"t.png\"),) {\n    let lum = luminance(); out color Ci = lum\n\n    out float a = 1 // trailing\n}\n";
    let m = ok(src);
    assert_eq!(m.items.len(), 2);
    let Item::Import(i) = &m.items[0] else {
        panic!()
    };
    assert_eq!(i.path, "lib/paper.shade");
    assert_eq!(i.span, sp(7, 24));
    let Item::Shader(s) = &m.items[1] else {
        panic!()
    };
    assert_eq!(
        s.doc,
        vec!["Charcoal tones.".to_string(), "  indented".to_string()]
    );
    assert_eq!(s.name.name, "charcoal");
    assert_eq!(&src[s.span.range()][..7], "shader ");
    assert!(src[s.span.range()].ends_with('}'));
    let params: Vec<(String, String, String)> = s
        .params
        .iter()
        .map(|p| {
            (
                p.ty.name.clone(),
                p.name.name.clone(),
                p.default.as_ref().map_or(String::new(), show),
            )
        })
        .collect();
    assert_eq!(
        params,
        [
            ("float".into(), "scale".into(), "3.0".into()),
            ("color".into(), "chalk".into(), "#f4f1ea".into()),
            ("texture".into(), "tone".into(), "image(\"t.png\")".into()),
        ]
    );
    assert_eq!(&src[s.params[0].span.range()], "float scale = 3.0");
    assert_eq!(s.body.len(), 3);
    let Stmt::Out {
        ty,
        name,
        value,
        span,
    } = &s.body[1]
    else {
        panic!()
    };
    assert_eq!(
        (ty.name.as_str(), name.name.as_str(), show(value).as_str()),
        ("color", "Ci", "lum")
    );
    assert_eq!(&src[span.range()], "out color Ci = lum");
}

#[test]
fn param_without_default_and_empty_shader() {
    let m = ok("shader s(float a, color b = #000) {}\nshader t() {\n}");
    let Item::Shader(s) = &m.items[0] else {
        panic!()
    };
    assert_eq!(s.params[0].default, None);
    assert!(s.body.is_empty());
    assert_eq!(m.items.len(), 2);
}

#[test]
fn a_doc_comment_may_start_the_file() {
    let m = ok("/// one\n/// two\nshader a() {}\n");
    let Item::Shader(s) = &m.items[0] else {
        panic!("a shader")
    };
    assert_eq!(s.doc, vec!["one".to_string(), "two".to_string()]);
}

#[test]
fn doc_comments_only_directly_above_a_shader() {
    let m = ok("/// not a doc: blank line below\n\n// plain\n/// one\nshader a() {}\n/// stray\n");
    let _ = m;
    let m =
        ok("/// lost\n\nshader a() {}\n//// four slashes\nshader b() {}\n/// x\nshader c() {}\n");
    let docs: Vec<Vec<String>> = m
        .items
        .iter()
        .map(|i| match i {
            Item::Shader(s) => s.doc.clone(),
            _ => panic!(),
        })
        .collect();
    assert_eq!(docs, vec![vec![], vec![], vec!["x".to_string()]]);
}

#[test]
fn tests_with_given_and_expect() {
    let src = "test \"dark \\\"side\\\"\" {\n  given luminance = 0.3, ao = 0\n  given x = -1\n  expect charcoal.Ci == tone(0) within 0.01\n  expect a + b == c == d\n  expect f(a == b) == true\n}\n";
    let m = ok(src);
    let Item::Test(t) = &m.items[0] else { panic!() };
    assert_eq!(t.name, "dark \"side\"");
    assert_eq!(t.name_span, sp(5, 20));
    let g: Vec<(String, String)> = t
        .givens
        .iter()
        .map(|g| (g.name.name.clone(), show(&g.value)))
        .collect();
    assert_eq!(
        g,
        [
            ("luminance".into(), "0.3".into()),
            ("ao".into(), "0i".into()),
            ("x".into(), "-(1i)".into())
        ]
    );
    assert_eq!(&src[t.givens[1].span.range()], "ao = 0");
    let e: Vec<(String, String, Option<String>)> = t
        .expects
        .iter()
        .map(|e| {
            (
                show(&e.actual),
                show(&e.expected),
                e.within.as_ref().map(show),
            )
        })
        .collect();
    assert_eq!(
        e,
        [
            ("charcoal.Ci".into(), "tone(0i)".into(), Some("0.01".into())),
            ("(a + b)".into(), "(c == d)".into(), None),
            ("f((a == b))".into(), "true".into(), None),
        ]
    );
    assert_eq!(
        &src[t.expects[0].span.range()],
        "expect charcoal.Ci == tone(0) within 0.01"
    );
}

#[test]
fn empty_and_comment_only_files() {
    assert!(ok("").items.is_empty());
    assert!(
        ok("// nothing\n/* still\nnothing */\n\n/// doc of nothing\n")
            .items
            .is_empty()
    );
}

#[test]
fn comments_anywhere() {
    let m = ok("shader /* a */ s(/* b */ float x /* c */) { // d\n let y = /* e */ x // f\n}\n");
    assert_eq!(m.items.len(), 1);
}

#[test]
fn newline_before_an_operator_ends_the_statement() {
    assert_eq!(errs("shader s() {\n let a = b\n - c\n}"), [("E0001", 3, 2)]);
}

#[test]
fn errors_at_exact_places() {
    let cases: &[(&str, &str, usize, usize)] = &[
        ("shader s() {\n  let x = f(1\n}\n", "E0012", 3, 1),
        ("shader s() {\n  let x 1\n}\n", "E0018", 2, 9),
        ("shader s() {\n  let c = #12g\n}\n", "E0006", 2, 11),
        ("shader s() {\n  let c = #12345\n}\n", "E0006", 2, 11),
        ("import \"a.shade\nshader s() {}\n", "E0002", 1, 8),
        ("shader s() {}\n/* open\n", "E0003", 2, 1),
        ("shader s() {\n let a = 1 )\n}", "E0014", 2, 12),
        ("shader s(float a {\n}\n", "E0012", 1, 18),
        ("shader s() {\n out Ci = 1\n}", "E0016", 2, 9),
        ("test \"t\" {\n expect a within 1\n}", "E0017", 2, 9),
        ("shader s() {\n let a = 1e999\n}", "E0008", 2, 10),
        (
            "shader s() {\n let a = 99999999999999999999\n}",
            "E0008",
            2,
            10,
        ),
        ("shader s() {\n let a = 2.\n}", "E0007", 2, 10),
        (
            "shader s() {\n let a = ramp(x) { 0: a, , 1: b }\n}",
            "E0011",
            2,
            26,
        ),
        ("shader s() {\n let shader = 1\n}", "E0015", 2, 6),
        ("shader s() {\n let a = \"\\q\"\n}", "E0009", 2, 11),
        ("shader s() {\n let a = b @ c\n}", "E0010", 2, 12),
        ("shader s() {\n let a =\n}", "E0011", 2, 9),
        ("shader s() {\n let a = 1\n", "E0013", 3, 1),
        ("let a = 1\n", "E0019", 1, 1),
        ("shader s() {\n given a = 1\n}", "E0001", 2, 2),
    ];
    for &(src, code, line, col) in cases {
        assert_eq!(errs(src), [(code, line, col)], "{src}");
    }
}

#[test]
fn three_mistakes_three_diagnostics() {
    let src = "shader a() {\n  let x =\n  let y = f(1 2)\n  out Ci = 3\n}\n\nshader b(float k = #12) {}\n\ntest \"t\" {\n  expect 1 within 2\n  given q = \n}\n";
    assert_eq!(
        errs(src),
        [
            ("E0011", 2, 10),
            ("E0012", 3, 15),
            ("E0016", 4, 10),
            ("E0006", 7, 20),
            ("E0017", 10, 10),
            ("E0011", 11, 12),
        ]
    );
    // The good items still come back whole, the bad one broken between them.
    let (m, _) = parse(F, "shader ok() {}\nshader bad( {}\nshader ok2() {}\n");
    assert!(matches!(
        &m.items[..],
        [Item::Shader(_), Item::Error(_), Item::Shader(_)]
    ));
}

#[test]
fn secondary_label_points_at_the_opening_bracket() {
    let (_, d) = parse(F, "shader s() {\n  let x = f(1\n}\n");
    let d = &d.0[0];
    assert_eq!(d.message, "expected `)` to close the call opened here");
    assert_eq!(d.secondary[0].span, sp(24, 25));
    assert_eq!(d.primary.as_ref().map(|p| p.span), Some(sp(27, 28)));
}

#[test]
fn nesting_is_bounded_before_pest() {
    let inside = |n: usize| {
        format!(
            "shader s() {{ let x = {}1{} }}",
            "(".repeat(n),
            ")".repeat(n)
        )
    };
    // 255 parentheses plus the body's brace: at the limit, parsed.
    assert_eq!(errs(&inside(MAX_NESTING - 1)), []);
    let src = inside(20_000);
    assert_eq!(errs(&src), [("E0004", 1, 22 + MAX_NESTING - 1)]);
    let (_, d) = parse(F, &src);
    assert_eq!(d.0[0].message, "nesting deeper than 256 levels");
}

#[test]
fn long_operator_chains_are_bounded() {
    let src = format!("shader s() {{ let x = 1{} }}", " + 1".repeat(5000));
    let (m, d) = parse(F, &src);
    // Broken, with its too-deep statement an error.
    let [Item::Error(ErrorItem {
        partial: Some(item),
        ..
    })] = &m.items[..]
    else {
        panic!("{:?}", m.items.len())
    };
    let Item::Shader(s) = &**item else { panic!() };
    assert!(matches!(&s.body[..], [Stmt::Error { .. }]));
    assert_eq!(d.0.len(), 1);
    assert_eq!(d.0[0].code, "E0005");
    let ok_src = format!(
        "shader s() {{ let x = 1{} }}",
        " + 1".repeat(MAX_EXPR_DEPTH - 1)
    );
    assert_eq!(errs(&ok_src), []);
}

#[test]
fn garbage_never_panics() {
    let bits = [
        "shader", "(", ")", "{", "}", "let", "=", "1", ".", "\"", "#", "//", "/*", "*/", "\n", ",",
        ":", "test", "expect", "==", "given", "out", "é", "\\", "-", "e", "x", "ramp",
    ];
    let mut seed = 12345u64;
    for _ in 0..2000 {
        let mut s = String::new();
        for _ in 0..12 {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            s += bits[(seed >> 33) as usize % bits.len()];
            s.push(' ');
        }
        let _ = parse(F, &s);
    }
}

/// The broken items of `src`, as far as they could be read.
fn partial(src: &str) -> Vec<Item> {
    let (m, d) = parse(F, src);
    assert!(d.has_errors(), "{src}");
    m.items
        .into_iter()
        .filter_map(|i| match i {
            Item::Error(e) => e.partial.map(|p| *p),
            _ => None,
        })
        .collect()
}

/// A statement as `let NAME = EXPR`, `out TYPE NAME = EXPR` or `error`.
fn stmt(s: &Stmt) -> String {
    match s {
        Stmt::Let { name, value, .. } => format!("let {} = {}", name.name, show(value)),
        Stmt::Out {
            ty, name, value, ..
        } => format!("out {} {} = {}", ty.name, name.name, show(value)),
        Stmt::Error { .. } => "error".into(),
    }
}

#[test]
fn a_broken_item_is_in_the_tree_as_far_as_it_reads() {
    let src = "shader ok() { out float f = 1 }\n/// Tones.\nshader toon(float scale = 3.0, color ink = #000) {\n    let lit = clamp(luminance())\n    let bad = ramp(lit, interpolation: \n    let x = \"open\n    let (\n    out color Ci = lerp(ink, #fff, lit)\n}\ntest \"t\" {\n    given a = 1, b = \n    expect a == 1 within\n}\n";
    let (m, _) = parse(F, src);
    assert!(matches!(m.items[0], Item::Shader(_)));
    let [Item::Shader(s), Item::Test(t)] = &partial(src)[..] else {
        panic!("{:#?}", m.items)
    };
    assert_eq!(s.name.name, "toon");
    assert_eq!(s.doc, ["Tones."]);
    let params: Vec<String> = s
        .params
        .iter()
        .map(|p| format!("{} {}", p.ty.name, p.name.name))
        .collect();
    assert_eq!(params, ["float scale", "color ink"]);
    let body: Vec<String> = s.body.iter().map(stmt).collect();
    assert_eq!(
        body,
        [
            "let lit = clamp(luminance())",
            "let bad = ramp(lit, interpolation: ?)",
            // The unterminated string is cut: what is left is a `let` without a value.
            "let x = ?",
            // A keyword-less `let (`: a `let` of no name and no value.
            "let  = ?",
            "out color Ci = lerp(ink, #ffffff, lit)"
        ]
    );
    // The unclosed call runs to the next statement; the missing value is an empty error there.
    let Stmt::Let { value, .. } = &s.body[1] else {
        panic!()
    };
    let next = src.find("let x = ").unwrap();
    let ExprKind::Call { parens, args, .. } = &value.kind else {
        panic!()
    };
    let open = src.find("ramp(").unwrap() + 4;
    assert_eq!(parens.map(|p| p.range()), Some(open..next));
    assert_eq!(args[1].value.span.range(), next..next);
    assert_eq!(
        &src[s.span.range()],
        &src[src.find("shader toon").unwrap()..src.find("\ntest").unwrap()]
    );
    assert_eq!(t.name, "t");
    let givens: Vec<&str> = t.givens.iter().map(|g| g.name.name.as_str()).collect();
    assert_eq!(givens, ["a", "b"]);
    assert_eq!(t.expects.len(), 1);
    assert_eq!(
        t.expects[0].within.as_ref().map(|w| &w.kind),
        Some(&ExprKind::Error)
    );
}

#[test]
fn a_head_being_typed_is_completed() {
    let names = |src: &str| -> Vec<String> {
        partial(src)
            .iter()
            .map(|i| match i {
                Item::Shader(s) => {
                    let p: Vec<String> = s
                        .params
                        .iter()
                        .map(|p| format!("{} {}", p.ty.name, p.name.name))
                        .collect();
                    format!("shader {}({})", s.name.name, p.join(", "))
                }
                Item::Test(t) => format!("test {}", t.name),
                Item::Import(i) => format!("import {}", i.path),
                Item::Error(_) => "error".into(),
            })
            .collect()
    };
    assert_eq!(names("shader"), ["shader ()"]);
    assert_eq!(names("shader toon(float a, "), ["shader toon(float a)"]);
    assert_eq!(
        names("shader toon(float a, fl"),
        ["shader toon(float a, fl )"]
    );
    assert_eq!(names("shader s() {\n  let x = 1\n"), ["shader s()"]);
    assert_eq!(names("import "), ["import "]);
    assert_eq!(names("test \"t\" {"), ["test t"]);
    // Text that starts no item is an error with nothing in it.
    let (m, _) = parse(F, "let x = 1\n");
    assert!(matches!(
        &m.items[..],
        [Item::Error(ErrorItem { partial: None, .. })]
    ));
}

/// Every shipped `.shade` file (graphs, examples, presets) with its text.
fn shipped() -> Vec<(std::path::PathBuf, String)> {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut out = Vec::new();
    let mut dirs = vec![
        root.join("graphs"),
        root.join("examples"),
        root.join("presets"),
    ];
    while let Some(d) = dirs.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in entries.flatten() {
            let p = e.path();
            if p.is_dir() {
                dirs.push(p);
            } else if p.extension().is_some_and(|x| x == "shade") {
                out.push((p.clone(), std::fs::read_to_string(&p).unwrap()));
            }
        }
    }
    out.sort();
    out
}

/// The start of an item.
fn item_start(i: &Item) -> usize {
    match i {
        Item::Import(i) => i.span.start as usize,
        Item::Shader(s) => s.span.start as usize,
        Item::Test(t) => t.span.start as usize,
        Item::Error(e) => e.span.start as usize,
    }
}

/// `text` parses to a tree, and when it has a mistake the tree holds its broken item.
fn parses_to_a_tree(text: &str, what: &str) {
    let (m, d) = parse(F, text);
    if d.has_errors() {
        assert!(
            m.items.iter().any(|i| matches!(i, Item::Error(_))),
            "{what}: {text:?}"
        );
    }
}

/// Prefixes of every shipped file, as the parser sees them: items are cut apart and parsed on
/// their own, so prefixes of every item (from its first line) ending at `cuts` points of it
/// (every byte when `cuts` is at least its length), and the whole file cut at every line end.
fn shipped_prefixes_parse_to_trees(cuts: usize) {
    let files = shipped();
    assert!(files.len() >= 20, "{}", files.len());
    for (path, text) in &files {
        let what = path.display().to_string();
        let (whole, d) = parse(F, text);
        assert!(d.is_empty(), "{what}: {d:?}");
        let starts: Vec<usize> = whole.items.iter().map(item_start).collect();
        for (n, &start) in starts.iter().enumerate() {
            let next = starts.get(n + 1).copied().unwrap_or(text.len());
            let step = (next - start).div_ceil(cuts).max(1);
            for end in (start..next).step_by(step) {
                let end = (end..=next)
                    .find(|&e| text.is_char_boundary(e))
                    .unwrap_or(next);
                parses_to_a_tree(&text[start..end], &what);
            }
        }
        for (end, _) in text.match_indices('\n') {
            parses_to_a_tree(&text[..end], &what);
        }
    }
}

#[test]
fn prefixes_of_every_shipped_file_parse_to_trees() {
    shipped_prefixes_parse_to_trees(200);
}

/// Every byte (about 25 s of one core): `cargo test --lib -- --ignored every_prefix`.
#[test]
#[ignore]
fn every_prefix_of_every_shipped_file_parses_to_a_tree() {
    shipped_prefixes_parse_to_trees(usize::MAX);
}
