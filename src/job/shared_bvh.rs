//! The BVH the frames of one job share. It is built once, over the job's reference pose
//! (frame 0 at time 0), and each frame then takes it:
//!
//! - **as it is** when the frame's world-space triangles are bit for bit the reference's (a
//!   turntable orbiting the camera, a moving light, keyed colours or graph parameters);
//! - **refitted** when the same triangles moved (transforms, morphs, skins, water): the
//!   reference tree's boxes recomputed over the frame's vertices, linear in the triangles;
//! - **rebuilt** when the triangles differ, one became degenerate or hittable again, or the
//!   refit tree would cost more than [`REFIT_LIMIT`] times the reference's (vertices moved
//!   far from the reference pose).
//!
//! Which one is a function of the frame and the reference alone, never of the frames a
//! process rendered before, so a frame's tree — and its pixels — are the same in any split
//! of a sequence.

use std::sync::{Arc, Mutex};

use glam::Vec3;

use crate::scene::Frame;
use crate::trace::Accel;

use crate::render::RenderError;

/// A refit tree whose surface-area cost exceeds the reference's by more than this factor is
/// rebuilt instead: its rays would visit that many more boxes.
pub const REFIT_LIMIT: f64 = 1.5;

/// How a frame got its BVH.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BvhUse {
    /// The reference tree, unchanged: the frame's triangles are the reference's.
    Reused,
    /// The reference tree with its boxes recomputed over the frame's moved vertices.
    Refitted,
    /// A tree built for this frame alone.
    Rebuilt,
}

impl BvhUse {
    pub fn name(self) -> &'static str {
        match self {
            BvhUse::Reused => "reused",
            BvhUse::Refitted => "refitted",
            BvhUse::Rebuilt => "rebuilt",
        }
    }
}

struct Reference {
    positions: Vec<Vec3>,
    accel: Arc<Accel>,
    cost: f64,
}

/// The reference tree of a job, built on first use.
#[derive(Default)]
pub struct SharedBvh {
    reference: Mutex<Option<Arc<Reference>>>,
}

impl SharedBvh {
    /// The tree for `frame`; `reference` poses the job's reference frame when the tree has
    /// not been built yet.
    pub fn for_frame(
        &self,
        frame: &Frame,
        reference: impl FnOnce() -> Result<Frame, RenderError>,
    ) -> Result<(Arc<Accel>, BvhUse), RenderError> {
        let r = self.reference(reference)?;
        if same_bits(&frame.positions, &r.positions) && frame.triangles == r.accel.triangles() {
            return Ok((r.accel.clone(), BvhUse::Reused));
        }
        if let Some(a) = r.accel.refit(&frame.positions, &frame.triangles) {
            if a.cost() <= r.cost * REFIT_LIMIT {
                return Ok((Arc::new(a), BvhUse::Refitted));
            }
        }
        let built = Accel::build(&frame.positions, &frame.triangles);
        Ok((Arc::new(built), BvhUse::Rebuilt))
    }

    fn reference(
        &self,
        pose: impl FnOnce() -> Result<Frame, RenderError>,
    ) -> Result<Arc<Reference>, RenderError> {
        let mut slot = self.reference.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(r) = slot.as_ref() {
            return Ok(r.clone());
        }
        let f = pose()?;
        let accel = Accel::build(&f.positions, &f.triangles);
        let r = Arc::new(Reference {
            cost: accel.cost(),
            accel: Arc::new(accel),
            positions: f.positions,
        });
        *slot = Some(r.clone());
        Ok(r)
    }
}

/// Equal bit for bit (so -0.0 differs from 0.0 and a NaN equals itself): a tree built over
/// either is then the same tree.
fn same_bits(a: &[Vec3], b: &[Vec3]) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| x.to_array().map(f32::to_bits) == y.to_array().map(f32::to_bits))
}
