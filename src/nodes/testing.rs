//! Helpers for node unit tests: evaluate a node by name on constant inputs.

use super::{evaluate, find, PortType};
use crate::eval::GivenContext;
use crate::types::{Type, Value};
use glam::{Vec3, Vec4};

/// Evaluates node `name` with `inputs` (flattened port order) in a default context.
pub fn eval(name: &str, inputs: &[Value]) -> Vec<Vec4> {
    eval_in(name, inputs, &GivenContext::default())
}

/// Evaluates node `name` in the given context. The number of variadic entries is derived
/// from the input count; the generic type is the widest generic input, as the checker does.
pub fn eval_in(name: &str, inputs: &[Value], ctx: &GivenContext) -> Vec<Vec4> {
    let def = find(name).unwrap_or_else(|| panic!("no node {name}"));
    let fixed = def.inputs.len();
    let entries = def
        .variadic
        .map_or(0, |v| (inputs.len() - fixed) / v.fields.len());
    let mut generic = Type::Float;
    let ports = def
        .inputs
        .iter()
        .chain((0..entries).flat_map(|_| def.variadic.unwrap().fields.iter()));
    for (p, v) in ports.zip(inputs) {
        if p.ty == PortType::Generic && rank(v.ty()) > rank(generic) {
            generic = v.ty();
        }
    }
    evaluate(def, inputs, entries, generic, ctx).unwrap_or_else(|e| panic!("{name}: {e:?}"))
}

fn rank(t: Type) -> u8 {
    match t {
        Type::Vec2 => 1,
        Type::Vec3 => 2,
        Type::Color => 3,
        _ => 0,
    }
}

pub fn f(x: f32) -> Value {
    Value::Float(x)
}

pub fn c(r: f32, g: f32, b: f32) -> Value {
    Value::Color(Vec3::new(r, g, b))
}

pub fn e(name: &str) -> Value {
    Value::Enum(name.to_string())
}

/// Asserts two floats agree within `tol`.
#[track_caller]
pub fn close(actual: f32, expected: f32, tol: f32) {
    assert!(
        (actual - expected).abs() <= tol || (actual.is_nan() && expected.is_nan()),
        "expected {expected}, got {actual}"
    );
}

/// Asserts a colour register agrees with `expected` within 1e-5.
#[track_caller]
pub fn close3(actual: Vec4, expected: Vec3) {
    assert!(
        (actual.truncate() - expected).abs().max_element() <= 1e-5,
        "expected {expected}, got {}",
        actual.truncate()
    );
}
