//! `shadetree eval FILE [--given NAME=VALUE]... [--set PARAM=VALUE]... [--json]`

use super::input::{fail, fail_load, load};
use super::GraphArgs;
use crate::eval::{context::GIVEN_KEYS, GivenContext};
use crate::types::{parse_literal, Value};
use std::path::Path;

pub fn run(path: &Path, given: &[String], args: &GraphArgs, json: bool) -> u8 {
    let mut ctx = GivenContext::default();
    for g in given {
        let Some((name, value)) = g.split_once('=') else {
            return fail(format!("--given `{g}`: write NAME=VALUE"));
        };
        let name = name.trim();
        let Some(&(_, ty, _)) = GIVEN_KEYS.iter().find(|k| k.0 == name) else {
            let names: Vec<&str> = GIVEN_KEYS.iter().map(|k| k.0).collect();
            let hint = crate::nodes::closest(name, names.iter().copied())
                .map(|s| format!("did you mean `{s}`?"))
                .unwrap_or_else(|| format!("context values are {}", names.join(", ")));
            return fail(format!("--given: `{name}` is not a context value; {hint}"));
        };
        let v = match parse_literal(value, Some(ty)) {
            Ok(v) => v,
            Err(e) => return fail(format!("--given {name}: {e}")),
        };
        if let Err(e) = ctx.set(name, &v) {
            return fail(format!("--given: {e}"));
        }
    }
    let loaded = match load(path, args) {
        Ok(l) => l,
        Err(code) => return code,
    };
    let program = match loaded.program() {
        Ok(p) => p,
        Err(e) => return fail_load(&e),
    };
    let mut m = program.machine();
    m.run(&ctx);
    let values: Vec<(String, Value)> = program
        .outputs
        .iter()
        .enumerate()
        .map(|(i, o)| {
            let v = Value::from_register(o.ty, m.output(i)).unwrap_or(Value::Float(m.output(i).x));
            (o.name.clone(), v)
        })
        .collect();
    if json {
        let obj: serde_json::Map<String, serde_json::Value> = values
            .iter()
            .map(|(n, v)| {
                // Shortest decimal of the f32 (0.2, not 0.20000000298023224).
                let c: Vec<f64> = v
                    .components()
                    .unwrap_or_default()
                    .iter()
                    .map(|x| x.to_string().parse().unwrap_or(f64::NAN))
                    .collect();
                let j = if c.len() == 1 {
                    serde_json::json!(c[0])
                } else {
                    serde_json::json!(c)
                };
                (n.clone(), j)
            })
            .collect();
        println!("{}", serde_json::Value::Object(obj));
    } else {
        for (n, v) in values {
            println!("{n} = {v}");
        }
    }
    0
}
