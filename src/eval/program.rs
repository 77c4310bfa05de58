//! A compiled graph: a flat, topologically ordered instruction list over a register file.
//!
//! Laziness without graph walking: an input port marked lazy (a ramp entry, a chain term)
//! owns a *block*, the contiguous run of instructions whose results only that input needs.
//! The block runs when the consuming kernel asks for the input ([`Frame::get`]); nodes shared
//! with other consumers are hoisted out of the block by the compiler, so a block never reads
//! a register that another block writes.

use super::context::{ServiceSet, ShadingContext};
use super::kernel::{Frame, Kernel};
use crate::types::Type;
use glam::Vec4;
use std::ops::Range;

/// Marks an input with no block to run (its value is computed before its consumer).
pub const NO_BLOCK: u32 = u32::MAX;

/// Where an instruction reads one input: a register, and the block to run first, if lazy.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Arg {
    pub reg: u32,
    pub block: u32,
}

pub struct Instr {
    pub kernel: Box<dyn Kernel>,
    /// Range into [`Program::args`].
    pub args: Range<u32>,
    /// First output register; a node's outputs are consecutive.
    pub out: u32,
    /// The registry name of the node, for profiling and debugging.
    pub node: &'static str,
}

/// A named output of the program (`out color Ci = ...`).
#[derive(Clone, Debug, PartialEq)]
pub struct ProgramOutput {
    pub name: String,
    pub ty: Type,
    pub reg: u32,
}

pub struct Program {
    pub instrs: Vec<Instr>,
    pub args: Vec<Arg>,
    /// Instruction ranges; block 0 is the main body.
    pub blocks: Vec<Range<u32>>,
    /// The register file before evaluation: constants in place, everything else zero.
    pub init: Vec<Vec4>,
    pub outputs: Vec<ProgramOutput>,
    pub services: ServiceSet,
}

impl Program {
    /// A program with no instructions (the frame of a single kernel run on its own).
    pub fn empty() -> Program {
        Program {
            instrs: Vec::new(),
            args: Vec::new(),
            blocks: Vec::new(),
            init: Vec::new(),
            outputs: Vec::new(),
            services: ServiceSet::default(),
        }
    }

    /// Runs one block's instructions in order.
    pub(crate) fn run_block(&self, block: u32, regs: &mut [Vec4], ctx: &dyn ShadingContext) {
        let range = self.blocks[block as usize].clone();
        for instr in &self.instrs[range.start as usize..range.end as usize] {
            let mut frame = Frame {
                program: self,
                regs: &mut *regs,
                ctx,
                args: &self.args[instr.args.start as usize..instr.args.end as usize],
                out: instr.out as usize,
            };
            instr.kernel.eval(&mut frame);
        }
    }

    /// A register file for repeated evaluation on one thread.
    pub fn machine(&self) -> Machine<'_> {
        Machine {
            program: self,
            regs: self.init.clone(),
        }
    }

    /// Index of the output called `name`.
    pub fn output_index(&self, name: &str) -> Option<usize> {
        self.outputs.iter().position(|o| o.name == name)
    }

    /// Number of instructions (nodes that run per hit, after folding).
    pub fn len(&self) -> usize {
        self.instrs.len()
    }

    pub fn is_empty(&self) -> bool {
        self.instrs.is_empty()
    }
}

/// A program with its own registers: evaluate, then read outputs. Allocates only on creation.
pub struct Machine<'p> {
    program: &'p Program,
    regs: Vec<Vec4>,
}

impl Machine<'_> {
    pub fn run(&mut self, ctx: &dyn ShadingContext) {
        self.program.run_block(0, &mut self.regs, ctx);
    }

    /// Output `i` as a raw register (valid after [`Machine::run`]).
    pub fn output(&self, i: usize) -> Vec4 {
        self.regs[self.program.outputs[i].reg as usize]
    }

    pub fn program(&self) -> &Program {
        self.program
    }
}
