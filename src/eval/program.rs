//! A compiled graph: a flat, topologically ordered instruction list over a register file.
//!
//! Laziness without graph walking: an input port marked lazy (a ramp entry, a chain term)
//! owns a *block*, the contiguous run of instructions whose results only that input needs.
//! The block runs when the consuming kernel asks for the input
//! ([`Frame::get`](super::Frame::get)). A node that several lazy blocks read lives in a
//! *shared* block of its own, which runs the first time one of them asks and is then marked
//! done until the next run, so a value two ramps share costs nothing when neither needs it
//! and is computed once when both do.

use super::context::{ServiceSet, ShadingContext, Style};
use super::kernel::{Arg, Code, Instr, NO_BLOCK};
use crate::types::Type;
use glam::Vec4;
use std::ops::Range;

/// A named output of the program (`out color Ci = ...`).
#[derive(Clone, Debug, PartialEq)]
pub struct ProgramOutput {
    pub name: String,
    pub ty: Type,
    pub reg: u32,
}

/// A parameter bound per evaluation (see `CompileOptions::inputs`): its value is written into
/// `regs` before each run ([`Machine::set_input`]), laid out as every register is (a float
/// broadcast to all lanes, a colour in xyz).
#[derive(Clone, Debug, PartialEq)]
pub struct ProgramInput {
    pub name: String,
    pub ty: Type,
    pub regs: Vec<u32>,
}

pub struct Program {
    pub instrs: Vec<Instr>,
    pub args: Vec<Arg>,
    /// Instruction ranges; block 0 is the main body.
    pub blocks: Vec<Range<u32>>,
    /// Per block, the register marking a shared block done in this run, or
    /// [`NO_BLOCK`] (see [`Code::done`]).
    pub done: Vec<u32>,
    /// The register file before evaluation: constants in place, everything else zero.
    pub init: Vec<Vec4>,
    pub outputs: Vec<ProgramOutput>,
    /// Parameters bound per evaluation; empty unless the compiler was asked for them.
    pub inputs: Vec<ProgramInput>,
    pub services: ServiceSet,
}

impl Program {
    /// The program's code, as kernels' frames see it.
    #[inline]
    pub fn code(&self) -> Code<'_> {
        Code {
            instrs: &self.instrs,
            args: &self.args,
            blocks: &self.blocks,
            done: &self.done,
        }
    }

    /// A register file for repeated evaluation on one thread.
    pub fn machine(&self) -> Machine<'_> {
        Machine {
            program: self,
            regs: self.init.clone(),
            flags: self
                .done
                .iter()
                .copied()
                .filter(|&f| f != NO_BLOCK)
                .collect(),
        }
    }

    /// Index of the output called `name`.
    pub fn output_index(&self, name: &str) -> Option<usize> {
        self.outputs.iter().position(|o| o.name == name)
    }

    /// The line styles of the program's `strokes` nodes.
    pub fn styles(&self) -> impl Iterator<Item = &Style> {
        self.instrs.iter().filter_map(|i| i.kernel.style())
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
    /// The shared blocks' done flags, cleared before each run.
    flags: Vec<u32>,
}

impl Machine<'_> {
    pub fn run(&mut self, ctx: &dyn ShadingContext) {
        for &flag in &self.flags {
            self.regs[flag as usize].x = 0.0;
        }
        self.program.code().run_block(0, &mut self.regs, ctx);
    }

    /// Sets input `i` ([`Program::inputs`]) for the following runs, as a raw register.
    #[inline]
    pub fn set_input(&mut self, i: usize, v: Vec4) {
        for &r in &self.program.inputs[i].regs {
            self.regs[r as usize] = v;
        }
    }

    /// Output `i` as a raw register (valid after [`Machine::run`]).
    pub fn output(&self, i: usize) -> Vec4 {
        self.regs[self.program.outputs[i].reg as usize]
    }

    pub fn program(&self) -> &Program {
        self.program
    }
}
