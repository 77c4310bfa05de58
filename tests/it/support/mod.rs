//! Helpers shared by the test modules.

pub mod exr;
pub mod gltf_builder;
pub mod golden;
pub mod limits;
pub mod plane;
pub mod preview;
pub mod skip;
pub mod style;
