//! The interface every node implements to run inside a [`Program`](super::Program), and the
//! code it runs over: instructions, their argument table and lazy blocks ([`Code`]). A frame
//! runs a lazy input's block through [`Code`] alone, so this file needs nothing of the
//! program that owns the code.

use super::context::ShadingContext;
use glam::{Vec2, Vec3, Vec4};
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
    /// Range into the argument table ([`Code::args`]).
    pub args: Range<u32>,
    /// First output register; a node's outputs are consecutive.
    pub out: u32,
    /// The registry name of the node, for profiling and debugging.
    pub node: &'static str,
}

/// A view of compiled code: the instructions, the argument table they index, the
/// instruction ranges of the blocks (block 0 is the main body) and, per block, the register
/// that marks a *shared* block as done for this run ([`NO_BLOCK`] for a block that runs at
/// every request).
#[derive(Clone, Copy)]
pub struct Code<'a> {
    pub instrs: &'a [Instr],
    pub args: &'a [Arg],
    pub blocks: &'a [Range<u32>],
    pub done: &'a [u32],
}

impl Code<'_> {
    /// Code with no instructions (the frame of a single kernel run on its own).
    pub const EMPTY: Code<'static> = Code {
        instrs: &[],
        args: &[],
        blocks: &[],
        done: &[],
    };

    /// Runs a block on request: a shared block (one whose value several lazy blocks read)
    /// only the first time in a run, the others every time. Kept out of line, as
    /// `run_block` is, so [`Frame::get`] stays small enough to inline into every kernel.
    #[inline(never)]
    pub(crate) fn enter(self, block: u32, regs: &mut [Vec4], ctx: &dyn ShadingContext) {
        let flag = self.done[block as usize];
        if flag != NO_BLOCK {
            if regs[flag as usize].x != 0.0 {
                return;
            }
            regs[flag as usize].x = 1.0;
        }
        self.run_block(block, regs, ctx);
    }

    /// Runs one block's instructions in order.
    pub(crate) fn run_block(self, block: u32, regs: &mut [Vec4], ctx: &dyn ShadingContext) {
        let range = self.blocks[block as usize].clone();
        let mut frame = Frame {
            code: self,
            regs,
            ctx,
            args: &[],
            out: 0,
        };
        for instr in &self.instrs[range.start as usize..range.end as usize] {
            frame.args = &self.args[instr.args.start as usize..instr.args.end as usize];
            frame.out = instr.out as usize;
            instr.kernel.eval(&mut frame);
        }
    }
}

/// A node's compiled evaluation: built once per graph (with its constant inputs baked in),
/// run once per hit. Implementations must not allocate in `eval`.
pub trait Kernel: Send + Sync {
    fn eval(&self, f: &mut Frame<'_>);

    /// The line set a `strokes` kernel draws: the renderer draws every program's styles once
    /// per frame, before any hit asks for them.
    fn style(&self) -> Option<&super::context::Style> {
        None
    }
}

/// What one instruction sees while it runs: its inputs (in the order of the node's ports,
/// variadic entries flattened after the fixed ports), its outputs and the shading context.
pub struct Frame<'a> {
    pub(crate) code: Code<'a>,
    pub(crate) regs: &'a mut [Vec4],
    pub(crate) ctx: &'a dyn ShadingContext,
    pub(crate) args: &'a [Arg],
    pub(crate) out: usize,
}

impl<'a> Frame<'a> {
    /// Builds a frame over a caller-owned register file (used by constant folding and tests).
    pub fn new(
        code: Code<'a>,
        regs: &'a mut [Vec4],
        ctx: &'a dyn ShadingContext,
        args: &'a [Arg],
        out: usize,
    ) -> Frame<'a> {
        Frame {
            code,
            regs,
            ctx,
            args,
            out,
        }
    }

    /// Number of inputs (fixed ports plus flattened variadic entries).
    #[inline]
    pub fn len(&self) -> usize {
        self.args.len()
    }

    #[inline]
    pub fn is_empty(&self) -> bool {
        self.args.is_empty()
    }

    /// Input `i` as a raw register. A lazy input's code runs now, on first need.
    #[inline]
    pub fn get(&mut self, i: usize) -> Vec4 {
        let a = self.args[i];
        if a.block != NO_BLOCK {
            self.code.enter(a.block, self.regs, self.ctx);
        }
        self.regs[a.reg as usize]
    }

    /// Input `i` as a float (a colour input gives its red channel; the checker prevents that).
    #[inline]
    pub fn float(&mut self, i: usize) -> f32 {
        self.get(i).x
    }

    #[inline]
    pub fn color(&mut self, i: usize) -> Vec3 {
        self.get(i).truncate()
    }

    #[inline]
    pub fn vec2(&mut self, i: usize) -> Vec2 {
        let r = self.get(i);
        Vec2::new(r.x, r.y)
    }

    #[inline]
    pub fn bool(&mut self, i: usize) -> bool {
        self.get(i).x != 0.0
    }

    /// Writes output `o` as a raw register.
    #[inline]
    pub fn set(&mut self, o: usize, v: Vec4) {
        self.regs[self.out + o] = v;
    }

    /// Writes a float output, broadcast to all lanes so it reads correctly as a colour.
    #[inline]
    pub fn set_float(&mut self, o: usize, x: f32) {
        self.set(o, Vec4::splat(x));
    }

    #[inline]
    pub fn set_color(&mut self, o: usize, c: Vec3) {
        self.set(o, c.extend(0.0));
    }

    /// Writes a vec2 with its screen-space footprint (see [`crate::types`]).
    #[inline]
    pub fn set_vec2(&mut self, o: usize, v: Vec2, footprint: Vec2) {
        self.set(o, Vec4::new(v.x, v.y, footprint.x, footprint.y));
    }

    #[inline]
    pub fn set_bool(&mut self, o: usize, b: bool) {
        self.set_float(o, if b { 1.0 } else { 0.0 });
    }

    #[inline]
    pub fn ctx(&self) -> &'a dyn ShadingContext {
        self.ctx
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eval::GivenContext;

    /// Adds one to its output register each time it runs.
    struct Tally;

    impl Kernel for Tally {
        fn eval(&self, f: &mut Frame<'_>) {
            let n = f.regs[f.out].x;
            f.set_float(0, n + 1.0);
        }
    }

    /// Reads its one input.
    struct Read;

    impl Kernel for Read {
        fn eval(&self, f: &mut Frame<'_>) {
            let v = f.get(0);
            f.set(0, v);
        }
    }

    fn instr(kernel: Box<dyn Kernel>, args: Range<u32>, out: u32) -> Instr {
        Instr {
            kernel,
            args,
            out,
            node: "test",
        }
    }

    #[test]
    fn a_shared_block_runs_once_per_run_and_a_plain_block_at_every_request() {
        // Block 0 reads register 0 twice, through block 1 (the tally), then reads register 3
        // twice through block 2 (another tally). Block 1 is shared (flag in register 5),
        // block 2 is not: the first tally ends at 1, the second at 2.
        let instrs = [
            instr(Box::new(Read), 0..1, 1),
            instr(Box::new(Read), 1..2, 2),
            instr(Box::new(Read), 2..3, 4),
            instr(Box::new(Read), 3..4, 4),
            instr(Box::new(Tally), 4..4, 0),
            instr(Box::new(Tally), 4..4, 3),
        ];
        let args = [
            Arg { reg: 0, block: 1 },
            Arg { reg: 0, block: 1 },
            Arg { reg: 3, block: 2 },
            Arg { reg: 3, block: 2 },
        ];
        let code = Code {
            instrs: &instrs,
            args: &args,
            blocks: &[0..4, 4..5, 5..6],
            done: &[NO_BLOCK, 5, NO_BLOCK],
        };
        let mut regs = [Vec4::ZERO; 6];
        code.run_block(0, &mut regs, &GivenContext::default());
        assert_eq!([regs[0].x, regs[3].x, regs[5].x], [1.0, 2.0, 1.0]);
    }
}
