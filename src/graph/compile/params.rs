//! Pass 1: the value of every parameter, its default unless an override names it, or no value
//! at all for a parameter bound per evaluation (an *input*: `shadetree composite` binds one to
//! an image layer). An input is never folded: it stays a runtime node whose register the
//! caller writes before every run ([`crate::eval::ProgramInput`]).

use crate::graph::Graph;
use crate::lang::{Diagnostic, Diagnostics};
use crate::nodes;
use crate::types::Value;

/// Parameter values in [`Graph::params`] order, `None` for the parameters named in `inputs`.
/// An override or input naming a parameter the graph does not have, an override of the wrong
/// type, an input of a compile-time type (texture, string, enum) and a parameter given both
/// ways are errors (all of them are reported).
pub(super) fn values(
    g: &Graph,
    overrides: &[(String, Value)],
    inputs: &[String],
) -> Result<Vec<Option<Value>>, Diagnostics> {
    let mut diags = Diagnostics::default();
    let mut values: Vec<Option<Value>> = g.params.iter().map(|p| Some(p.default.clone())).collect();
    for (name, v) in overrides {
        let Some(i) = g.param(name) else {
            diags.push(unknown(g, name));
            continue;
        };
        match v.coerce(g.params[i].ty) {
            Some(v) => values[i] = Some(v),
            None => diags.push(Diagnostic::error(
                "E0260",
                format!(
                    "parameter `{name}` is a {}, not a {}",
                    g.params[i].ty,
                    v.ty()
                ),
            )),
        }
    }
    for name in inputs {
        match g.param(name) {
            None => diags.push(unknown(g, name)),
            Some(i) if g.params[i].ty.is_compile_time() => diags.push(Diagnostic::error(
                "E0262",
                format!(
                    "parameter `{name}` is a {}, known only when the graph is built; it cannot vary per evaluation",
                    g.params[i].ty
                ),
            )),
            Some(_) if overrides.iter().any(|(n, _)| n == name) => diags.push(
                Diagnostic::error(
                    "E0263",
                    format!("parameter `{name}` is given a value and bound per evaluation"),
                )
                .hint("give it one way: a value or a binding"),
            ),
            Some(i) => values[i] = None,
        }
    }
    if diags.has_errors() {
        Err(diags)
    } else {
        Ok(values)
    }
}

fn unknown(g: &Graph, name: &str) -> Diagnostic {
    let d = Diagnostic::error(
        "E0261",
        format!("shader `{}` has no parameter `{name}`", g.name),
    );
    let names = g.params.iter().map(|p| p.name.as_str());
    match nodes::closest(name, names.clone()) {
        Some(s) => d.hint(format!("did you mean `{s}`?")),
        None => d.hint(format!(
            "its parameters are {}",
            names.collect::<Vec<_>>().join(", ")
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph::compile::tests::graph_of;

    #[test]
    fn overrides_replace_defaults_and_unknown_names_are_errors() {
        let g = graph_of(
            "shader s(float a = 1.0, color c = rgb(1, 0, 0)) { out float o = a; out color k = c; }",
        );
        let v = values(&g, &[("a".into(), Value::Int(3))], &[]).unwrap();
        assert_eq!(v[0], Some(Value::Float(3.0)));
        assert_eq!(v[1], Some(Value::Color(glam::Vec3::new(1.0, 0.0, 0.0))));
        let e = values(
            &g,
            &[
                ("b".into(), Value::Float(1.0)),
                ("a".into(), Value::String("x".into())),
            ],
            &[],
        );
        let got: Vec<(&str, String)> = e
            .unwrap_err()
            .iter()
            .map(|d| (d.code, d.message.clone()))
            .collect();
        assert_eq!(
            got,
            vec![
                ("E0261", "shader `s` has no parameter `b`".to_string()),
                (
                    "E0260",
                    "parameter `a` is a float, not a string".to_string()
                ),
            ]
        );
    }

    #[test]
    fn an_input_has_no_value_and_bad_inputs_are_errors() {
        let g = graph_of(
            "shader s(float a = 1.0, color c = rgb(1, 0, 0), texture t = \"x.png\") { out float o = a; out color k = c; }",
        );
        let v = values(&g, &[], &["c".into()]).unwrap();
        assert_eq!(v[0], Some(Value::Float(1.0)));
        assert_eq!(v[1], None);
        let e = values(
            &g,
            &[("a".into(), Value::Float(2.0))],
            &["a".into(), "t".into(), "q".into()],
        );
        let got: Vec<(&str, String)> = e
            .unwrap_err()
            .iter()
            .map(|d| (d.code, d.message.clone()))
            .collect();
        assert_eq!(
            got,
            vec![
                (
                    "E0263",
                    "parameter `a` is given a value and bound per evaluation".to_string()
                ),
                (
                    "E0262",
                    "parameter `t` is a texture, known only when the graph is built; it cannot vary per evaluation".to_string()
                ),
                ("E0261", "shader `s` has no parameter `q`".to_string()),
            ]
        );
    }
}
