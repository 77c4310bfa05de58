//! Pass 1: the value of every parameter, its default unless an override names it.

use crate::graph::Graph;
use crate::lang::{Diagnostic, Diagnostics};
use crate::nodes;
use crate::types::Value;

/// Parameter values in [`Graph::params`] order; an override of a parameter the graph does not
/// have, or of the wrong type, is an error (all of them are reported).
pub(super) fn values(g: &Graph, overrides: &[(String, Value)]) -> Result<Vec<Value>, Diagnostics> {
    let mut diags = Diagnostics::default();
    let mut values: Vec<Value> = g.params.iter().map(|p| p.default.clone()).collect();
    for (name, v) in overrides {
        let Some(i) = g.param(name) else {
            diags.push(unknown(g, name));
            continue;
        };
        match v.coerce(g.params[i].ty) {
            Some(v) => values[i] = v,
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
        let v = values(&g, &[("a".into(), Value::Int(3))]).unwrap();
        assert_eq!(v[0], Value::Float(3.0));
        assert_eq!(v[1], Value::Color(glam::Vec3::new(1.0, 0.0, 0.0)));
        let e = values(
            &g,
            &[
                ("b".into(), Value::Float(1.0)),
                ("a".into(), Value::String("x".into())),
            ],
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
}
