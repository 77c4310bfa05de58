//! Jobs: what runs frames of the render core (`crate::render`) for a command. A recipe's job
//! (scene, graphs, tracks; `recipe`), the BVH its frames share (`shared_bvh`), a frame's
//! files (`output`), a sequence's manifest (`manifest`), tiles written apart and merged again
//! (`merge`), and compositing over rendered layers (`composite`).

pub mod composite;
pub mod manifest;
pub mod merge;
pub mod output;
pub mod recipe;
pub mod shared_bvh;
