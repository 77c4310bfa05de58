//! The image planes the renderer computes itself (`--aov`), next to the graphs' outputs.

use crate::eval::Service;
use crate::types::Type;

/// An extra image plane computed by the renderer itself (`--aov`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Aov {
    /// Distance from the eye along the ray (average over the pixel's hits; infinite on the
    /// background).
    Depth,
    /// World shading normal, face-forwarded (average over hits).
    Normal,
    /// Index of the object seen by the pixel's first sample that hits (-1 on the background).
    ObjectId,
    /// `luminance(shadows: true)` over every light, coverage-weighted.
    Luminance,
    /// `shadow()` over every light, coverage-weighted.
    Shadow,
    /// `ao(samples: 8, radius: 10% of the scene's bounding radius)`, coverage-weighted.
    Ao,
}

impl Aov {
    pub const ALL: [Aov; 6] = [
        Aov::Depth,
        Aov::Normal,
        Aov::ObjectId,
        Aov::Luminance,
        Aov::Shadow,
        Aov::Ao,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Aov::Depth => "depth",
            Aov::Normal => "normal",
            Aov::ObjectId => "objectid",
            Aov::Luminance | Aov::Shadow | Aov::Ao => self.service().map_or("", Service::name),
        }
    }

    /// The ray-traced service a layer reads (its name is the service's).
    pub fn service(self) -> Option<Service> {
        match self {
            Aov::Depth | Aov::Normal | Aov::ObjectId => None,
            Aov::Luminance => Some(Service::Luminance),
            Aov::Shadow => Some(Service::Shadow),
            Aov::Ao => Some(Service::Ao),
        }
    }

    pub fn from_name(name: &str) -> Option<Aov> {
        Aov::ALL.into_iter().find(|a| a.name() == name)
    }

    pub(super) fn ty(self) -> Type {
        match self {
            Aov::Normal => Type::Vec3,
            _ => Type::Float,
        }
    }
}
