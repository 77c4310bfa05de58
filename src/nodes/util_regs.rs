//! Test helper: runs a node on raw input registers (so vec2 footprints in zw can be set),
//! with constant ports given as values.

use super::{find, BuildArgs};
use crate::eval::{Arg, Frame, GivenContext, Program, ServiceSet, NO_BLOCK};
use crate::types::{Type, Value};
use glam::Vec4;

/// Evaluates node `name` on registers `regs` (one per input, flattened order); `consts[i]` is
/// `Some` for constant ports. `generic` is the node's resolved generic type.
pub fn run_regs(name: &str, regs: &[Vec4], consts: &[Option<Value>], generic: Type) -> Vec<Vec4> {
    let def = find(name).unwrap_or_else(|| panic!("no node {name}"));
    let types: Vec<Type> = consts
        .iter()
        .map(|c| c.as_ref().map_or(generic, Value::ty))
        .collect();
    let kernel = (def.build)(&BuildArgs {
        consts,
        entries: 0,
        types: &types,
        generic,
    })
    .unwrap_or_else(|e| panic!("{name}: {e:?}"));
    let mut file = regs.to_vec();
    let out = file.len();
    file.resize(out + def.outputs.len(), Vec4::ZERO);
    let args: Vec<Arg> = (0..regs.len() as u32)
        .map(|reg| Arg {
            reg,
            block: NO_BLOCK,
        })
        .collect();
    let program = Program {
        instrs: Vec::new(),
        args: Vec::new(),
        blocks: Vec::new(),
        init: Vec::new(),
        outputs: Vec::new(),
        services: ServiceSet::default(),
    };
    let ctx = GivenContext::default();
    kernel.eval(&mut Frame::new(&program, &mut file, &ctx, &args, out));
    file[out..].to_vec()
}
