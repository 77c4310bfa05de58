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

/// A view of compiled code: the instructions, the argument table they index and the
/// instruction ranges of the blocks (block 0 is the main body).
#[derive(Clone, Copy)]
pub struct Code<'a> {
    pub instrs: &'a [Instr],
    pub args: &'a [Arg],
    pub blocks: &'a [Range<u32>],
}

impl Code<'_> {
    /// Code with no instructions (the frame of a single kernel run on its own).
    pub const EMPTY: Code<'static> = Code {
        instrs: &[],
        args: &[],
        blocks: &[],
    };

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
            self.code.run_block(a.block, self.regs, self.ctx);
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
