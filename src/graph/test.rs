//! `test` blocks: build each expectation into a small graph, evaluate it with the given
//! context, compare within the tolerance.

use super::build::Builder;
use super::compile::{compile, CompileOptions};
use super::library::Library;
use super::GraphOutput;
use crate::eval::{GivenContext, GIVEN_KEYS};
use crate::lang::ast::Test;
use crate::lang::{Diagnostic, Diagnostics, FileId, Span};
use crate::nodes;
use crate::types::{Type, Value};

/// The tolerance of an `expect` without `within`.
pub const DEFAULT_TOLERANCE: f32 = 1e-5;

/// One failed expectation, with what was expected and what came out.
#[derive(Clone, Debug, PartialEq)]
pub struct Failure {
    pub span: Span,
    pub actual: Value,
    pub expected: Value,
    pub tolerance: f32,
}

#[derive(Clone, Debug)]
pub struct Outcome {
    pub name: String,
    pub span: Span,
    pub failures: Vec<Failure>,
}

/// Runs every test of `file`. A test that does not build gives its diagnostics instead.
pub fn run_file(lib: &Library, file: FileId) -> Vec<Result<Outcome, Diagnostics>> {
    lib.tests(file).map(|t| run_test(lib, file, t)).collect()
}

/// Builds and runs one test.
pub fn run_test(lib: &Library, file: FileId, t: &Test) -> Result<Outcome, Diagnostics> {
    let mut b = Builder::new(lib);
    let mut ctx = GivenContext::default();
    for g in &t.givens {
        let Some(&(_, ty, _)) = GIVEN_KEYS.iter().find(|k| k.0 == g.name.name) else {
            let names = GIVEN_KEYS.iter().map(|k| k.0);
            let hint = match nodes::closest(&g.name.name, names.clone()) {
                Some(s) => format!("did you mean `{s}`?"),
                None => format!(
                    "context values are {}",
                    names.collect::<Vec<_>>().join(", ")
                ),
            };
            b.diags.push(
                Diagnostic::error("E0270", format!("`{}` is not a context value", g.name.name))
                    .at(g.name.span, "unknown context value")
                    .hint(hint),
            );
            continue;
        };
        if let Some(v) = b.constant(file, &g.value, ty) {
            if let Err(m) = ctx.set(&g.name.name, &v) {
                b.diags
                    .push(Diagnostic::error("E0271", m).at(g.value.span, "here"));
            }
        }
    }
    let mut tolerances = Vec::new();
    for (i, e) in t.expects.iter().enumerate() {
        let actual = b.free_expr(file, &e.actual);
        let expected = b.free_expr(file, &e.expected);
        let tol = match &e.within {
            Some(w) => b.constant(file, w, Type::Float),
            None => Some(Value::Float(DEFAULT_TOLERANCE)),
        };
        let (Some((a, at)), Some((x, xt)), Some(Value::Float(tol))) = (actual, expected, tol)
        else {
            continue;
        };
        let ty = if xt.coerces_to(at) {
            at
        } else if at.coerces_to(xt) {
            xt
        } else {
            b.diags.push(
                Diagnostic::error("E0272", format!("cannot compare a {at} with a {xt}"))
                    .at(e.expected.span, format!("this is a {xt}"))
                    .hint(format!("expect a {at} here")),
            );
            continue;
        };
        for (name, src) in [("actual", a), ("expected", x)] {
            b.graph.outputs.push(GraphOutput {
                name: format!("{name}{i}"),
                ty,
                source: src,
                span: Some(e.span),
            });
        }
        tolerances.push((i, tol));
    }
    if b.diags.has_errors() {
        return Err(b.diags);
    }
    super::validate(&b.graph)?;
    let program = compile(&b.graph, &CompileOptions::default())?;
    let mut m = program.machine();
    m.run(&ctx);
    let mut failures = Vec::new();
    for (k, (i, tol)) in tolerances.into_iter().enumerate() {
        let ty = b.graph.outputs[2 * k].ty;
        let read =
            |j: usize| Value::from_register(ty, m.output(j)).unwrap_or(Value::Float(f32::NAN));
        let (actual, expected) = (read(2 * k), read(2 * k + 1));
        if !within(&actual, &expected, tol) {
            failures.push(Failure {
                span: t.expects[i].span,
                actual,
                expected,
                tolerance: tol,
            });
        }
    }
    Ok(Outcome {
        name: t.name.clone(),
        span: t.span,
        failures,
    })
}

/// Every component within `tol`; NaN equals only NaN (so a NaN result never passes silently).
pub fn within(a: &Value, b: &Value, tol: f32) -> bool {
    match (a.components(), b.components()) {
        (Some(x), Some(y)) if x.len() == y.len() => x
            .iter()
            .zip(&y)
            .all(|(p, q)| (p - q).abs() <= tol || (p.is_nan() && q.is_nan())),
        _ => a == b,
    }
}
