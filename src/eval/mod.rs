//! Evaluation: a compiled [`Program`] run against a [`ShadingContext`].
//!
//! Invariant: evaluating a program walks a flat instruction list and allocates nothing; the
//! register file is allocated once per thread ([`Machine`]) and reused for every hit.

mod context;
mod kernel;
mod memo;
mod program;

#[cfg(test)]
pub use context::Probe;
pub use context::{
    Geom, GivenContext, Service, ServiceCache, ServiceSet, ShadingContext, SpecularModel, Style,
    Tracer, GIVEN_KEYS,
};
pub use kernel::{Arg, Code, Frame, Instr, Kernel, NO_BLOCK};
pub use memo::PixelMemo;
pub use program::{Machine, Program, ProgramInput, ProgramOutput};
