//! shadetree: art-directed non-photorealistic rendering.
//!
//! The data path runs one way (see `ARCHITECTURE.md`):
//! `.shade` text -> [`lang`] AST -> [`graph`] DAG -> [`eval`] program -> evaluated per hit by
//! the [`render`] loop over [`trace`]d [`scene`]s; [`texture`] and [`io`] read and write images.

pub mod budget;
pub mod cli;
pub mod eval;
pub mod graph;
pub mod import;
pub mod io;
pub mod job;
pub mod lang;
pub mod lines;
pub mod lsp;
pub mod math;
pub mod nodes;
pub mod render;
pub mod scene;
pub mod synth;
pub mod texture;
pub mod trace;
pub mod types;
