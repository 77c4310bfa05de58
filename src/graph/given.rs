//! `shadetree eval`'s two halves as values, for the CLI and the Python module alike: the
//! context read from `NAME=VALUE` pairs ([`context`]) and a program's outputs evaluated in it
//! ([`evaluate`]), each number as the shortest decimal of its f32 ([`decimal`]).

use crate::eval::{GivenContext, Program, GIVEN_KEYS};
use crate::types::{parse_literal, Value};

/// The context `--given NAME=VALUE` pairs describe; an error says which pair is wrong and why,
/// with the nearest context value's name.
pub fn context(pairs: &[(String, String)]) -> Result<GivenContext, String> {
    let mut ctx = GivenContext::default();
    for (name, value) in pairs {
        let name = name.trim();
        let Some(&(_, ty, _)) = GIVEN_KEYS.iter().find(|k| k.0 == name) else {
            let names: Vec<&str> = GIVEN_KEYS.iter().map(|k| k.0).collect();
            let hint = crate::nodes::closest(name, names.iter().copied())
                .map(|s| format!("did you mean `{s}`?"))
                .unwrap_or_else(|| format!("context values are {}", names.join(", ")));
            return Err(format!("--given: `{name}` is not a context value; {hint}"));
        };
        let v = parse_literal(value, Some(ty)).map_err(|e| format!("--given {name}: {e}"))?;
        ctx.set(name, &v).map_err(|e| format!("--given: {e}"))?;
    }
    Ok(ctx)
}

/// Every output of `program` evaluated once in `ctx`, in the program's order.
pub fn evaluate(program: &Program, ctx: &GivenContext) -> Vec<(String, Value)> {
    let mut m = program.machine();
    m.run(ctx);
    program
        .outputs
        .iter()
        .enumerate()
        .map(|(i, o)| {
            let v = Value::from_register(o.ty, m.output(i)).unwrap_or(Value::Float(m.output(i).x));
            (o.name.clone(), v)
        })
        .collect()
}

/// The components of `v` as the shortest decimals of their f32s (0.2, not
/// 0.20000000298023224), as `eval --json` prints them.
pub fn decimal(v: &Value) -> Vec<f64> {
    v.components()
        .unwrap_or_default()
        .iter()
        .map(|x| x.to_string().parse().unwrap_or(f64::NAN))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_wrong_name_is_refused_with_the_nearest() {
        let e = context(&[("facng".into(), "1".into())]).err().unwrap();
        assert_eq!(
            e,
            "--given: `facng` is not a context value; did you mean `facing`?"
        );
    }

    #[test]
    fn numbers_print_as_their_shortest_decimal() {
        assert_eq!(decimal(&Value::Float(0.2)), vec![0.2]);
    }
}
