//! Jobs: what runs frames of the render core ([`crate::render`]) for a command. A [`Job`] is
//! made once per process ([`Job::open`] from a recipe or a glTF, or [`Job::new`] from parts)
//! and runs the frames a [`Request`] asks for ([`Job::run`]): the sequence, its chunk and the
//! frames already finished (its manifest, `OUT.frames.json`), each frame whole or one band of
//! it (merged again by [`merge_png`] / [`merge_exr`]), over one BVH the frames share. Files the
//! job reads are noted by its [`Reads`](crate::io::Reads) recorder: its manifest digests them,
//! a live preview watches them. [`composite`] evaluates a graph over rendered layers.
//!
//! Children are private; this file is the module's door. `composite` is the one API
//! submodule: its names (`compile`, `check`, `Source`) read as `composite::...`.

pub mod composite;
mod error;
mod limits;
mod manifest;
mod merge;
mod open;
mod output;
mod recipe;
mod sequence;
mod shared_bvh;
mod split;

pub use error::JobError;
pub use limits::{budget, frame_names, outputs, recipe_outputs};
pub use manifest::{manifest_path, shown, Entry, Manifest, ManifestError, State};
pub use merge::{merge_exr, merge_png, MergeError};
pub use open::{Open, Source};
pub use output::{frame_path, layer_channels, write_exr, write_png};
pub use recipe::{height_image, Job, KeyedGraphs, Rendered};
pub use sequence::{FrameProgress, Report, Request};
pub use shared_bvh::{BvhUse, SharedBvh};
pub use split::{FrameRange, Slice, SplitError};
