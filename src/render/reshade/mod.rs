//! Re-shading without re-tracing: a render can keep what it traced ([`TracedFrame`]) so the
//! next render of the same view evaluates the graphs again over it.
//!
//! Per camera sample the record holds the camera ray's hit and, per shaded hit (the camera
//! hit, a background sample's probe hit, each reflected hit), the ray-traced values its
//! graph asked for, keyed by service and arguments: the shadow fraction of each light (which
//! `luminance`, `shadow` and `specular` are arithmetic on), `ao`, `outline`, `border`,
//! `seen`, the reflected ray's hit and the probes of background samples. Everything else a
//! graph reads (the surface, textures, `lightdir`, strokes' coverage) is made again from the
//! hit, as a fresh render makes it, so the image is the same bit for bit. A value asked with
//! arguments the record lacks (an `ao` radius that is a parameter) is traced and added.
//!
//! Shadow fractions are the only light-dependent values: a change of the lights marks them
//! stale and they are traced again on their next ask. Geometry, camera, sampling and which
//! services the graphs use are compared with what the record was traced for; any difference
//! refills it.

mod frame;
mod hooks;
mod rays;
mod tape;

pub(crate) use frame::{give_back, take_tape};
pub use frame::{Stale, TracedFrame};
pub use rays::RayCounts;
pub(crate) use rays::{RayKind, RayTally, RayTotals};
pub(crate) use tape::{Found, Key, TileTape, NONE};
