//! Feature lines drawn as strokes, after Blender's Freestyle: edges found on the frame's
//! triangles ([`edges`]), their visible parts found by casting rays ([`visibility`]), joined
//! into long strokes ([`chain`]), given a weight along their length ([`style`]), and drawn
//! anti-aliased into per-pixel coverage ([`raster`]) or written as vectors ([`svg`]).
//!
//! Everything here is once per frame, before shading; the renderer hands the coverage to the
//! graphs' `strokes(...)` nodes.

mod chain;
mod draw;
mod edges;
mod raster;
mod style;
// A file format, named at the call site (`svg::write`, `svg::read`, `svg::Group`).
pub mod svg;
mod visibility;

pub use draw::Lines;
pub use edges::{Mesh, Topology, Viewer, DEFAULT_CREASE_ANGLE};
pub use raster::{Brush, Coverage};
pub use style::{Scales, Style, MAX_PASSES, MAX_WIDTH};
pub use svg::SvgError;
pub use visibility::{clear, Lens};

use glam::Vec2;

/// What makes an edge a line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Kind {
    /// Between a face turned towards the eye and one turned away.
    Silhouette,
    /// Between faces meeting at a dihedral angle under the crease angle.
    Crease,
    /// An edge with one face: the rim of an open mesh.
    Border,
    /// Between faces of one object with different materials.
    Material,
    /// Where the faces of two objects cross.
    Intersection,
}

impl Kind {
    pub const ALL: [Kind; 5] = [
        Kind::Silhouette,
        Kind::Crease,
        Kind::Border,
        Kind::Material,
        Kind::Intersection,
    ];

    /// The name used by the `strokes` node's ports and the SVG groups.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Silhouette => "silhouette",
            Kind::Crease => "crease",
            Kind::Border => "border",
            Kind::Material => "material",
            Kind::Intersection => "intersection",
        }
    }
}

/// A set of [`Kind`]s, as a bit mask.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct KindSet(u8);

impl KindSet {
    pub fn insert(&mut self, k: Kind) {
        self.0 |= 1 << k as u8;
    }

    pub fn contains(self, k: Kind) -> bool {
        self.0 & (1 << k as u8) != 0
    }

    pub fn union(self, other: KindSet) -> KindSet {
        KindSet(self.0 | other.0)
    }

    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    pub fn iter(self) -> impl Iterator<Item = Kind> {
        Kind::ALL.into_iter().filter(move |k| self.contains(*k))
    }
}

impl FromIterator<Kind> for KindSet {
    fn from_iter<I: IntoIterator<Item = Kind>>(iter: I) -> KindSet {
        let mut s = KindSet::default();
        for k in iter {
            s.insert(k);
        }
        s
    }
}

/// One point of a drawn stroke, in raster pixels (y down, pixel centres at `+0.5`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StrokePoint {
    pub p: Vec2,
    /// Full line width at this point, in pixels (>= 0).
    pub width: f32,
}

/// A stroke as drawn: a polyline with a width at each point.
pub type Stroke = Vec<StrokePoint>;
