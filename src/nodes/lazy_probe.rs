//! Test harness that proves laziness: runs one node inside a hand-built [`Program`] where
//! chosen inputs come from their own blocks, each holding a kernel that counts its runs.

use super::{BuildArgs, NodeDef};
use crate::eval::{Arg, Frame, GivenContext, Instr, Kernel, Program, ProgramOutput, NO_BLOCK};
use crate::types::{Type, Value};
use glam::Vec4;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

/// One input of the node under test.
pub enum Input {
    /// A constant (also the register value an eager port reads).
    Value(Value),
    /// A lazy input whose value is produced by a counting block.
    Counted(Value),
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

/// Runs `def` once on `inputs` (flattened port order) with `entries` variadic entries and the
/// given generic type. Returns the node's output registers and, for each `Counted` input in
/// order, how many times its block ran.
pub fn run(
    def: &NodeDef,
    inputs: &[Input],
    entries: usize,
    generic: Type,
) -> (Vec<Vec4>, Vec<usize>) {
    let values: Vec<&Value> = inputs
        .iter()
        .map(|i| match i {
            Input::Value(v) | Input::Counted(v) => v,
        })
        .collect();
    let consts: Vec<Option<Value>> = inputs
        .iter()
        .map(|i| match i {
            Input::Value(v) => Some(v.clone()),
            Input::Counted(_) => None,
        })
        .collect();
    let types: Vec<Type> = values.iter().map(|v| v.ty()).collect();
    let kernel = (def.build)(&BuildArgs {
        consts: &consts,
        entries,
        types: &types,
        generic,
        env: crate::nodes::BuildEnv::unrestricted(),
    })
    .unwrap_or_else(|e| panic!("{}: {e:?}", def.name));

    let n = inputs.len();
    let mut init: Vec<Vec4> = Vec::new();
    let mut args = Vec::new();
    let mut instrs = vec![];
    // Block 0 is the node under test; each counted input adds one.
    let mut blocks: Vec<std::ops::Range<u32>> = Vec::new();
    blocks.push(0..1);
    let mut counters = Vec::new();
    for (i, input) in inputs.iter().enumerate() {
        match input {
            Input::Value(v) => {
                init.push(v.to_register().unwrap_or(Vec4::ZERO));
                args.push(Arg {
                    reg: i as u32,
                    block: NO_BLOCK,
                });
            }
            Input::Counted(v) => {
                init.push(Vec4::ZERO);
                let runs = Arc::new(AtomicUsize::new(0));
                counters.push(runs.clone());
                let b = blocks.len() as u32;
                blocks.push(b..b + 1);
                instrs.push(Instr {
                    kernel: Box::new(Counting {
                        runs,
                        value: v.to_register().unwrap_or(Vec4::ZERO),
                    }),
                    args: 0..0,
                    out: i as u32,
                    node: "counting",
                });
                args.push(Arg {
                    reg: i as u32,
                    block: b,
                });
            }
        }
    }
    init.resize(n + def.outputs.len(), Vec4::ZERO);
    instrs.insert(
        0,
        Instr {
            kernel,
            args: 0..n as u32,
            out: n as u32,
            node: def.name,
        },
    );
    let program = Program {
        instrs,
        args,
        blocks,
        init,
        outputs: (0..def.outputs.len())
            .map(|o| ProgramOutput {
                name: def.outputs[o].name.to_string(),
                ty: Type::Color,
                reg: (n + o) as u32,
            })
            .collect(),
        services: Default::default(),
    };
    let mut m = program.machine();
    m.run(&GivenContext::default());
    let outs = (0..def.outputs.len()).map(|o| m.output(o)).collect();
    let runs = counters.iter().map(|c| c.load(Ordering::Relaxed)).collect();
    (outs, runs)
}
