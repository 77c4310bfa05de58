//! `shadetree eval FILE [--given NAME=VALUE]... [--set PARAM=VALUE]... [--json]`

use super::input::{fail, fail_load, load};
use super::GraphArgs;
use crate::graph::given;
use std::path::Path;

pub fn run(path: &Path, given: &[String], args: &GraphArgs, json: bool) -> u8 {
    let mut pairs = Vec::new();
    for g in given {
        let Some((name, value)) = g.split_once('=') else {
            return fail(format!("--given `{g}`: write NAME=VALUE"));
        };
        pairs.push((name.to_string(), value.to_string()));
    }
    let ctx = match given::context(&pairs) {
        Ok(c) => c,
        Err(e) => return fail(e),
    };
    let loaded = match load(path, args) {
        Ok(l) => l,
        Err(e) => return e.exit(),
    };
    let program = match loaded.program() {
        Ok(p) => p,
        Err(e) => return fail_load(&e),
    };
    let values = given::evaluate(&program, &ctx);
    if json {
        let obj: serde_json::Map<String, serde_json::Value> = values
            .iter()
            .map(|(n, v)| {
                let c = given::decimal(v);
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
