//! Evaluation: a compiled [`Program`] run against a [`ShadingContext`].
//!
//! Invariant: evaluating a program walks a flat instruction list and allocates nothing; the
//! register file is allocated once per thread ([`Machine`]) and reused for every hit.

pub mod context;
pub mod kernel;
pub mod program;

pub use context::{Geom, GivenContext, Service, ServiceSet, ShadingContext, SpecularModel};
pub use kernel::{Frame, Kernel};
pub use program::{Arg, Instr, Machine, Program, ProgramOutput, NO_BLOCK};
