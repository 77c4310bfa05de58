//! The one harness for node unit tests: build a node's kernel from test inputs and run it once
//! inside a real [`Program`], in a given context.
//!
//! Every helper goes through [`execute`]: an input is a constant ([`Input::Value`]), a run-time
//! register ([`Input::Reg`], e.g. a vec2 with its footprint in zw), a constant with a chosen
//! register ([`Input::ValueReg`]) or a lazy input computed by its own block that counts its
//! runs ([`Input::Counted`], to prove laziness). Inputs follow the flattened port order: the
//! fixed ports, then each variadic entry's fields.

use super::{find, BuildArgs, BuildEnv, BuildError, NodeDef, Port, PortType};
use crate::eval::{
    Arg, Frame, Geom, GivenContext, Instr, Kernel, Program, ProgramOutput, ShadingContext, NO_BLOCK,
};
use crate::io::{write_png8, PngLayout};
use crate::types::{Type, Value};
use glam::{Vec3, Vec4};
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

/// One input of the node under test.
#[derive(Clone, Debug)]
pub enum Input {
    /// A constant (known when the kernel is built); its register is the value's.
    Value(Value),
    /// A run-time value given as a raw register.
    Reg(Vec4),
    /// A constant whose register the test chooses (a constant uv with a footprint).
    ValueReg(Value, Vec4),
    /// A lazy input produced by a block that counts how often it runs.
    Counted(Value),
}

impl From<Value> for Input {
    fn from(v: Value) -> Input {
        Input::Value(v)
    }
}

impl Input {
    fn constant(&self) -> Option<Value> {
        match self {
            Input::Value(v) | Input::ValueReg(v, _) => Some(v.clone()),
            Input::Reg(_) | Input::Counted(_) => None,
        }
    }

    fn register(&self) -> Vec4 {
        match self {
            Input::Value(v) | Input::Counted(v) => v.to_register().unwrap_or(Vec4::ZERO),
            Input::Reg(r) | Input::ValueReg(_, r) => *r,
        }
    }
}

/// What [`execute`] returns: the node's output registers and, for each [`Input::Counted`] in
/// order, how many times its block ran.
pub struct Outcome {
    pub outputs: Vec<Vec4>,
    pub runs: Vec<usize>,
}

/// Writes a fixed value and counts how often it ran.
struct Counting {
    runs: Arc<AtomicUsize>,
    value: Vec4,
}

impl Kernel for Counting {
    fn eval(&self, f: &mut Frame<'_>) {
        self.runs.fetch_add(1, Ordering::Relaxed);
        f.set(0, self.value);
    }
}

/// The ports in flattened order for `entries` variadic entries.
fn flat_ports(def: &NodeDef, entries: usize) -> Vec<&'static Port> {
    let fields = def.variadic.map_or(&[][..], |v| v.fields);
    def.inputs
        .iter()
        .chain((0..entries).flat_map(|_| fields.iter()))
        .collect()
}

/// Builds `def` on `inputs` with `entries` variadic entries and generic type `generic`, and
/// runs it once in `ctx`: the kernel is block 0 of a program, each counted input a block of
/// its own.
pub fn execute(
    def: &NodeDef,
    inputs: &[Input],
    entries: usize,
    generic: Type,
    ctx: &dyn ShadingContext,
) -> Result<Outcome, BuildError> {
    execute_in(def, inputs, entries, generic, ctx, BuildEnv::unrestricted())
}

/// [`execute`] with the kernel built in `env` (a scene's projectors, say).
pub fn execute_in(
    def: &NodeDef,
    inputs: &[Input],
    entries: usize,
    generic: Type,
    ctx: &dyn ShadingContext,
    env: &BuildEnv,
) -> Result<Outcome, BuildError> {
    let ports = flat_ports(def, entries);
    let consts: Vec<Option<Value>> = inputs.iter().map(Input::constant).collect();
    let types: Vec<Type> = inputs
        .iter()
        .enumerate()
        .map(|(i, input)| match (input, ports.get(i).map(|p| p.ty)) {
            (Input::Value(v) | Input::ValueReg(v, _) | Input::Counted(v), _) => v.ty(),
            (Input::Reg(_), Some(PortType::Fixed(t))) => t,
            (Input::Reg(_), _) => generic,
        })
        .collect();
    let kernel = (def.build)(&BuildArgs {
        consts: &consts,
        entries,
        types: &types,
        generic,
        env,
    })?;

    let n = inputs.len() as u32;
    let mut init: Vec<Vec4> = inputs.iter().map(Input::register).collect();
    init.resize(inputs.len() + def.outputs.len(), Vec4::ZERO);
    let mut instrs = vec![Instr {
        kernel,
        args: 0..n,
        out: n,
        node: def.name,
    }];
    // A list of instruction ranges, one per block; the node's own instruction is the first.
    #[allow(clippy::single_range_in_vec_init)]
    let mut blocks = vec![0..1];
    let mut args = Vec::new();
    let mut counters = Vec::new();
    for (reg, input) in (0..n).zip(inputs) {
        let mut block = NO_BLOCK;
        if let Input::Counted(v) = input {
            init[reg as usize] = Vec4::ZERO;
            let runs = Arc::new(AtomicUsize::new(0));
            counters.push(runs.clone());
            block = blocks.len() as u32;
            blocks.push(block..block + 1);
            instrs.push(Instr {
                kernel: Box::new(Counting {
                    runs,
                    value: v.to_register().unwrap_or(Vec4::ZERO),
                }),
                args: 0..0,
                out: reg,
                node: "counting",
            });
        }
        args.push(Arg { reg, block });
    }
    let program = Program {
        instrs,
        args,
        done: vec![NO_BLOCK; blocks.len()],
        blocks,
        init,
        outputs: (0..def.outputs.len() as u32)
            .map(|o| ProgramOutput {
                name: def.outputs[o as usize].name.to_string(),
                ty: Type::Color,
                reg: n + o,
            })
            .collect(),
        inputs: Vec::new(),
        services: Default::default(),
    };
    let mut m = program.machine();
    m.run(ctx);
    Ok(Outcome {
        outputs: (0..def.outputs.len()).map(|o| m.output(o)).collect(),
        runs: counters.iter().map(|c| c.load(Ordering::Relaxed)).collect(),
    })
}

fn node(name: &str) -> &'static NodeDef {
    find(name).unwrap_or_else(|| panic!("no node {name}"))
}

#[track_caller]
fn ok(name: &str, r: Result<Outcome, BuildError>) -> Outcome {
    r.unwrap_or_else(|e| panic!("{name}: {e:?}"))
}

/// Evaluates node `name` with constant `inputs` in a default context.
pub fn eval(name: &str, inputs: &[Value]) -> Vec<Vec4> {
    eval_in(name, inputs, &GivenContext::default())
}

/// Evaluates node `name` on constant inputs in `ctx`. The number of variadic entries is
/// derived from the input count; the generic type is the widest generic input, as the checker
/// does.
pub fn eval_in(name: &str, inputs: &[Value], ctx: &dyn ShadingContext) -> Vec<Vec4> {
    let def = node(name);
    let entries = def
        .variadic
        .map_or(0, |v| (inputs.len() - def.inputs.len()) / v.fields.len());
    let mut generic = Type::Float;
    for (p, v) in flat_ports(def, entries).into_iter().zip(inputs) {
        if p.ty == PortType::Generic && rank(v.ty()) > rank(generic) {
            generic = v.ty();
        }
    }
    let inputs: Vec<Input> = inputs.iter().cloned().map(Input::Value).collect();
    ok(name, execute(def, &inputs, entries, generic, ctx)).outputs
}

fn rank(t: Type) -> u8 {
    match t {
        Type::Vec2 => 1,
        Type::Vec3 => 2,
        Type::Color => 3,
        _ => 0,
    }
}

/// Evaluates node `name` on registers `regs` (one per input); `consts[i]` is `Some` for the
/// inputs known when the kernel is built. `generic` is the node's resolved generic type.
pub fn run_regs(name: &str, regs: &[Vec4], consts: &[Option<Value>], generic: Type) -> Vec<Vec4> {
    let inputs: Vec<Input> = regs
        .iter()
        .zip(consts)
        .map(|(&r, c)| match c {
            Some(v) => Input::ValueReg(v.clone(), r),
            None => Input::Reg(r),
        })
        .collect();
    ok(
        name,
        execute(node(name), &inputs, 0, generic, &GivenContext::default()),
    )
    .outputs
}

/// Builds node `name` (no variadic entries) on `inputs` and runs it once in `ctx`.
pub fn try_run(
    name: &str,
    inputs: Vec<Input>,
    ctx: &dyn ShadingContext,
) -> Result<Vec<Vec4>, BuildError> {
    execute(node(name), &inputs, 0, Type::Float, ctx).map(|o| o.outputs)
}

/// [`try_run`] that panics on a build error.
#[track_caller]
pub fn run(name: &str, inputs: Vec<Input>, ctx: &dyn ShadingContext) -> Vec<Vec4> {
    try_run(name, inputs, ctx).unwrap_or_else(|e| panic!("{name}: {e:?}"))
}

/// Runs `def` on `inputs` with `entries` variadic entries in a default context; returns the
/// outputs and the run counts of the [`Input::Counted`] inputs.
pub fn counted(
    def: &NodeDef,
    inputs: &[Input],
    entries: usize,
    generic: Type,
) -> (Vec<Vec4>, Vec<usize>) {
    let o = ok(
        def.name,
        execute(def, inputs, entries, generic, &GivenContext::default()),
    );
    (o.outputs, o.runs)
}

/// A context whose services echo their parameters (generated from the `services!` table).
pub use crate::eval::Probe;

/// Evaluates node `name` on constant `inputs` in the [`Probe`] context.
pub fn eval_probe(name: &str, inputs: &[Value]) -> Vec<Vec4> {
    let inputs: Vec<Input> = inputs.iter().cloned().map(Input::Value).collect();
    run(name, inputs, &Probe(Geom::default()))
}

/// The build error of node `name` on constant `inputs`.
pub fn build_error(name: &str, inputs: &[Value]) -> BuildError {
    let values: Vec<Input> = inputs.iter().cloned().map(Input::Value).collect();
    match try_run(name, values, &GivenContext::default()) {
        Ok(_) => panic!("{name} accepted {inputs:?}"),
        Err(e) => e,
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

/// Asserts two registers agree within `tol` in every lane.
#[track_caller]
pub fn close4(got: Vec4, want: Vec4, tol: f32) {
    assert!(
        (got - want).abs().max_element() <= tol,
        "expected {want}, got {got}"
    );
}

/// Writes an RGBA PNG (row 0 at the top) and returns it as a texture value.
pub fn png(dir: &Path, name: &str, w: u32, h: u32, rgba: &[[u8; 4]]) -> Value {
    let path = dir.join(name);
    let bytes: Vec<u8> = rgba.iter().flatten().copied().collect();
    write_png8(&path, w, h, PngLayout::Rgba, &bytes).expect("test png");
    Value::Texture(path.to_string_lossy().into_owned())
}

/// NODES.md §10's 2x2 image, rows top -> bottom `[A red, B green]`, `[C blue, D white]`;
/// read it with `colorspace: linear` so the bytes 0/255 are exactly 0/1.
pub fn abcd(dir: &Path) -> Value {
    png(
        dir,
        "abcd.png",
        2,
        2,
        &[
            [255, 0, 0, 255],
            [0, 255, 0, 255],
            [0, 0, 255, 255],
            [255, 255, 255, 255],
        ],
    )
}
