//! Feature edges of a triangle soup, found the way Blender's Freestyle finds them: creases,
//! borders and material borders from the surface's own topology, silhouettes from the faces'
//! facing towards a viewer, and intersections where the triangles of two objects cross.
//!
//! [`Topology::new`] does everything that does not depend on the viewer once per frame;
//! [`Topology::edges`] adds the silhouettes for one viewer and is cheap to call again (the
//! renderer calls it for a mirrored eye too).
//!
//! Choices worth knowing:
//! - Triangles that have no normal (an index out of range, a non-finite corner, two corners on
//!   one welded point, zero area) are skipped: no edge, no adjacency.
//! - A face's normal is taken as wound (`(b - a) x (c - a)`); faces wound inconsistently are not
//!   reoriented, so their crease angle and facing are what the winding says.
//! - A face exactly edge-on to the viewer counts as back-facing.
//! - Edges with three or more faces (non-manifold) are never borders; they are silhouettes
//!   when some face is front-facing and some back-facing, creases when some pair among their
//!   first [`PAIR_FACES`] faces meets under the crease angle, material borders when their
//!   faces' materials differ.
//! - `object` and `material` entries missing for a triangle read as 0.

use super::{Kind, KindSet};
use glam::Vec3;
use rayon::prelude::*;
use std::collections::{BTreeMap, HashMap, HashSet};
use std::hash::{BuildHasherDefault, Hasher};

/// A multiply-rotate hasher (as rustc's Fx): the keys here are position bits, not attacker
/// chosen strings, and SipHash made welding the slowest step. Maps are only looked up, never
/// iterated, so the hash does not reach the output.
#[derive(Default)]
struct FastHasher(u64);

impl Hasher for FastHasher {
    fn write(&mut self, bytes: &[u8]) {
        for chunk in bytes.chunks(8) {
            let mut word = [0u8; 8];
            word[..chunk.len()].copy_from_slice(chunk);
            self.write_u64(u64::from_le_bytes(word));
        }
    }

    fn write_u32(&mut self, v: u32) {
        self.write_u64(u64::from(v));
    }

    fn write_u64(&mut self, v: u64) {
        self.0 = (self.0.rotate_left(5) ^ v).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }

    fn finish(&self) -> u64 {
        self.0
    }
}

type FastMap<K, V> = HashMap<K, V, BuildHasherDefault<FastHasher>>;
type FastSet<K> = HashSet<K, BuildHasherDefault<FastHasher>>;

/// Freestyle's default crease angle, in degrees.
pub const DEFAULT_CREASE_ANGLE: f32 = 134.43;

/// `Edge::faces` where there is no second face.
pub const NO_FACE: u32 = u32::MAX;

/// How many faces of a non-manifold edge are compared pairwise for a crease: the pairs grow
/// with the square of the faces, and a hostile fan could put every triangle on one edge.
pub const PAIR_FACES: usize = 16;

/// The triangles lines are drawn from, in world space.
#[derive(Clone, Copy, Debug)]
pub struct Mesh<'a> {
    pub positions: &'a [Vec3],
    pub triangles: &'a [[u32; 3]],
    /// Per triangle: the object it belongs to (faces of different objects never share an
    /// edge; intersections are between different objects).
    pub object: &'a [u32],
    /// Per triangle: its material (material borders are between faces of one object with
    /// different materials).
    pub material: &'a [u32],
}

/// Where the eye is, for silhouettes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Viewer {
    /// Perspective: the eye's position.
    Eye(Vec3),
    /// Orthographic: the unit direction the camera looks along.
    Direction(Vec3),
}

/// One line-worthy edge.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Edge {
    /// Its ends, as indices into [`Edges::points`].
    pub a: u32,
    pub b: u32,
    pub kind: Kind,
    /// The faces (indices into [`Mesh::triangles`]) that make it this kind: the two faces
    /// along it ([`NO_FACE`] second for a border); for a silhouette the front-facing one
    /// first; for an intersection the two crossing triangles.
    pub faces: [u32; 2],
}

/// The edges of one view.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Edges {
    /// Welded points: every distinct position of the mesh, then the ends of intersection
    /// segments.
    pub points: Vec<Vec3>,
    pub edges: Vec<Edge>,
}

/// An edge of the welded surface: two points of one object and the faces along it.
#[derive(Clone, Debug)]
struct SurfaceEdge {
    a: u32,
    b: u32,
    /// Range into `Topology::face_list`.
    first: u32,
    count: u32,
    crease: Option<[u32; 2]>,
    material: Option<[u32; 2]>,
}

/// The view-independent part of the edges: built once per frame.
#[derive(Clone, Debug)]
pub struct Topology {
    points: Vec<Vec3>,
    /// Per triangle: its unit normal and plane offset, `None` for a skipped triangle.
    planes: Vec<Option<(Vec3, f32)>>,
    surface: Vec<SurfaceEdge>,
    face_list: Vec<u32>,
    intersections: Vec<Edge>,
}

impl Topology {
    /// Welds the mesh, finds each edge's faces, creases (`crease_angle_degrees` is Freestyle's
    /// dihedral angle: 180 for a flat surface, 90 on a cube's edge), borders, material borders
    /// and, when `intersect`, intersections (the one costly part: a broad phase over every
    /// triangle).
    pub fn new(mesh: &Mesh, crease_angle_degrees: f32, intersect: bool) -> Topology {
        let (mut points, vertex_point) = weld(mesh.positions);
        let planes = face_planes(mesh, &vertex_point);
        let (surface, face_list) = surface_edges(mesh, &vertex_point, &planes);
        // Faces meet under the crease angle when their normals part by more than its supplement.
        let crease_cos = (180.0 - crease_angle_degrees).to_radians().cos();
        let surface = surface
            .into_par_iter()
            .map(|mut e| {
                let faces = &face_list[e.first as usize..(e.first + e.count) as usize];
                e.crease = crease_pair(faces, &planes, crease_cos);
                e.material = material_pair(faces, mesh.material);
                e
            })
            .collect();
        let intersections = if intersect {
            intersections(mesh, &vertex_point, &planes, &mut points)
        } else {
            Vec::new()
        };
        Topology {
            points,
            planes,
            surface,
            face_list,
            intersections,
        }
    }

    /// Welded points: every distinct position, then the intersection ends.
    pub fn points(&self) -> &[Vec3] {
        &self.points
    }

    /// Whether triangle `t` takes part (it has a normal): skipped triangles add no edge.
    pub fn has_face(&self, t: u32) -> bool {
        self.planes.get(t as usize).is_some_and(|p| p.is_some())
    }

    /// The edges of the kinds in `want` for this viewer: each surface edge once per kind it
    /// is (in the order of [`Kind::ALL`]), surface edges in the order of (object, lower point,
    /// higher point), then the intersections.
    pub fn edges(&self, viewer: &Viewer, want: KindSet) -> Edges {
        let front: Vec<bool> = if want.contains(Kind::Silhouette) {
            self.planes
                .par_iter()
                .map(|p| p.is_some_and(|(n, d)| faces_viewer(n, d, viewer)))
                .collect()
        } else {
            Vec::new()
        };
        let mut edges: Vec<Edge> = self
            .surface
            .par_iter()
            .flat_map_iter(|e| self.kinds_of(e, &front, want))
            .collect();
        if want.contains(Kind::Intersection) {
            edges.extend_from_slice(&self.intersections);
        }
        Edges {
            points: self.points.clone(),
            edges,
        }
    }

    fn kinds_of(&self, e: &SurfaceEdge, front: &[bool], want: KindSet) -> Vec<Edge> {
        let faces = &self.face_list[e.first as usize..(e.first + e.count) as usize];
        let mut out = Vec::new();
        let mut push = |kind, pair: [u32; 2]| {
            if want.contains(kind) {
                out.push(Edge {
                    a: e.a,
                    b: e.b,
                    kind,
                    faces: pair,
                });
            }
        };
        if want.contains(Kind::Silhouette) && faces.len() >= 2 {
            let f = faces.iter().find(|&&t| front[t as usize]);
            let b = faces.iter().find(|&&t| !front[t as usize]);
            if let (Some(&f), Some(&b)) = (f, b) {
                push(Kind::Silhouette, [f, b]);
            }
        }
        if let Some(pair) = e.crease {
            push(Kind::Crease, pair);
        }
        if let [only] = faces {
            push(Kind::Border, [*only, NO_FACE]);
        }
        if let Some(pair) = e.material {
            push(Kind::Material, pair);
        }
        out
    }
}

fn faces_viewer(n: Vec3, d: f32, viewer: &Viewer) -> bool {
    match *viewer {
        // dot(n, eye - p) with p on the plane dot(n, p) = d.
        Viewer::Eye(eye) => n.dot(eye) - d > 0.0,
        Viewer::Direction(dir) => n.dot(-dir) > 0.0,
    }
}

/// Position bits, with -0 read as +0 so that the two zeros weld.
fn position_key(p: Vec3) -> [u32; 3] {
    [
        (p.x + 0.0).to_bits(),
        (p.y + 0.0).to_bits(),
        (p.z + 0.0).to_bits(),
    ]
}

/// Every distinct finite position in order of first use, and each vertex's point
/// (`u32::MAX` for a non-finite vertex).
fn weld(positions: &[Vec3]) -> (Vec<Vec3>, Vec<u32>) {
    let mut index: FastMap<[u32; 3], u32> =
        FastMap::with_capacity_and_hasher(positions.len(), Default::default());
    let mut points = Vec::new();
    let vertex_point = positions
        .iter()
        .map(|&p| {
            if !p.is_finite() {
                return u32::MAX;
            }
            *index.entry(position_key(p)).or_insert_with(|| {
                points.push(p);
                (points.len() - 1) as u32
            })
        })
        .collect();
    (points, vertex_point)
}

/// A triangle's welded corners, `None` where an index is out of range or not finite.
fn corners(tri: [u32; 3], vertex_point: &[u32]) -> Option<[u32; 3]> {
    let mut out = [0; 3];
    for (o, &v) in out.iter_mut().zip(&tri) {
        *o = *vertex_point.get(v as usize)?;
        if *o == u32::MAX {
            return None;
        }
    }
    Some(out)
}

fn face_planes(mesh: &Mesh, vertex_point: &[u32]) -> Vec<Option<(Vec3, f32)>> {
    mesh.triangles
        .par_iter()
        .map(|&tri| {
            let c = corners(tri, vertex_point)?;
            if c[0] == c[1] || c[1] == c[2] || c[0] == c[2] {
                return None;
            }
            let [a, b, cc] = tri.map(|v| mesh.positions[v as usize]);
            let n = (b - a).cross(cc - a);
            let len = n.length();
            if !(len.is_finite() && len > 0.0) {
                return None;
            }
            let n = n / len;
            let d = n.dot(a);
            (n.is_finite() && d.is_finite()).then_some((n, d))
        })
        .collect()
}

fn object_of(mesh: &Mesh, t: u32) -> u32 {
    mesh.object.get(t as usize).copied().unwrap_or(0)
}

/// The surface edges, sorted by (object, lower point, higher point), and the faces along
/// each (in triangle order).
fn surface_edges(
    mesh: &Mesh,
    vertex_point: &[u32],
    planes: &[Option<(Vec3, f32)>],
) -> (Vec<SurfaceEdge>, Vec<u32>) {
    // (object, lower point, higher point, triangle) packed high to low: sorting integers is
    // much faster than sorting tuples.
    let mut sides: Vec<u128> = Vec::with_capacity(planes.len() * 3);
    for (t, tri) in mesh.triangles.iter().enumerate() {
        if planes[t].is_none() {
            continue;
        }
        let Some(c) = corners(*tri, vertex_point) else {
            continue;
        };
        let obj = object_of(mesh, t as u32);
        for (p, q) in [(c[0], c[1]), (c[1], c[2]), (c[2], c[0])] {
            let key = [obj, p.min(q), p.max(q), t as u32];
            sides.push(key.iter().fold(0u128, |k, &x| (k << 32) | u128::from(x)));
        }
    }
    // Keys are unique (a triangle has each edge once), so the unstable sort is deterministic.
    sides.par_sort_unstable();
    let mut surface = Vec::new();
    let face_list: Vec<u32> = sides.iter().map(|&s| s as u32).collect();
    let mut i = 0;
    while i < sides.len() {
        let edge = sides[i] >> 32;
        let (a, b) = ((edge >> 32) as u32, edge as u32);
        let mut j = i + 1;
        while j < sides.len() && sides[j] >> 32 == edge {
            j += 1;
        }
        surface.push(SurfaceEdge {
            a,
            b,
            first: i as u32,
            count: (j - i) as u32,
            crease: None,
            material: None,
        });
        i = j;
    }
    (surface, face_list)
}

fn normal(planes: &[Option<(Vec3, f32)>], t: u32) -> Vec3 {
    planes[t as usize].map_or(Vec3::ZERO, |p| p.0)
}

fn crease_pair(faces: &[u32], planes: &[Option<(Vec3, f32)>], crease_cos: f32) -> Option<[u32; 2]> {
    let faces = &faces[..faces.len().min(PAIR_FACES)];
    for (i, &f) in faces.iter().enumerate() {
        for &g in &faces[i + 1..] {
            if normal(planes, f).dot(normal(planes, g)) < crease_cos {
                return Some([f, g]);
            }
        }
    }
    None
}

fn material_pair(faces: &[u32], material: &[u32]) -> Option<[u32; 2]> {
    let mat = |t: u32| material.get(t as usize).copied().unwrap_or(0);
    let (&first, rest) = faces.split_first()?;
    rest.iter()
        .find(|&&g| mat(g) != mat(first))
        .map(|&g| [first, g])
}

// ---------------------------------------------------------------------------------------------
// Intersections

/// A triangle's corners and its axis-aligned box, for the broad phase.
#[derive(Clone, Copy)]
struct Solid {
    t: u32,
    object: u32,
    corners: [Vec3; 3],
    normal: Vec3,
    lo: Vec3,
    hi: Vec3,
}

/// Segments where triangles of different objects cross, welded into `points` (appended).
fn intersections(
    mesh: &Mesh,
    vertex_point: &[u32],
    planes: &[Option<(Vec3, f32)>],
    points: &mut Vec<Vec3>,
) -> Vec<Edge> {
    let solids: Vec<Solid> = planes
        .iter()
        .enumerate()
        .filter_map(|(t, p)| {
            let (n, _) = (*p)?;
            corners(mesh.triangles[t], vertex_point)?;
            let c = mesh.triangles[t].map(|v| mesh.positions[v as usize]);
            Some(Solid {
                t: t as u32,
                object: object_of(mesh, t as u32),
                corners: c,
                normal: n,
                lo: c[0].min(c[1]).min(c[2]),
                hi: c[0].max(c[1]).max(c[2]),
            })
        })
        .collect();
    let Some(first) = solids.first() else {
        return Vec::new();
    };
    if solids.iter().all(|s| s.object == first.object) {
        return Vec::new();
    }
    let (lo, hi) = solids.iter().fold((first.lo, first.hi), |(lo, hi), s| {
        (lo.min(s.lo), hi.max(s.hi))
    });
    let diag = (hi - lo).length();
    if !(diag.is_finite() && diag > 0.0) {
        return Vec::new();
    }
    let solids = near_other_objects(solids);
    if solids.is_empty() {
        return Vec::new();
    }
    let grid = Grid::new(&solids, lo, hi);
    let segments = grid.crossings(&solids, diag * 1e-6);
    weld_segments(&segments, diag * 1e-5, points)
}

/// Objects at most for [`near_other_objects`]'s filter: it tests each triangle against every
/// other object's box.
const FILTER_OBJECTS: usize = 64;

/// The triangles whose box meets the box of another object: a few objects touching at a
/// small region is the common case, and the grid then holds only that region's triangles.
/// With many objects, all triangles.
fn near_other_objects(solids: Vec<Solid>) -> Vec<Solid> {
    let mut boxes: BTreeMap<u32, (Vec3, Vec3)> = BTreeMap::new();
    for s in &solids {
        let b = boxes.entry(s.object).or_insert((s.lo, s.hi));
        *b = (b.0.min(s.lo), b.1.max(s.hi));
        if boxes.len() > FILTER_OBJECTS {
            return solids;
        }
    }
    let boxes: Vec<(u32, Vec3, Vec3)> = boxes.into_iter().map(|(o, (l, h))| (o, l, h)).collect();
    solids
        .into_par_iter()
        .filter(|s| {
            boxes.iter().any(|&(o, lo, hi)| {
                o != s.object && !(s.lo.cmpgt(hi).any() || lo.cmpgt(s.hi).any())
            })
        })
        .collect()
}

/// One crossing found: its two ends and the two triangles.
struct Segment {
    ends: [Vec3; 2],
    faces: [u32; 2],
}

/// A sparse uniform grid over the triangles' boxes: (cell, triangle) pairs sorted by cell.
struct Grid {
    lo: Vec3,
    cell: f32,
    dims: [u64; 3],
    entries: Vec<(u64, u32)>,
}

/// Cells per axis at most, so a cell index fits in a u64.
const MAX_DIM: u64 = 1 << 20;

impl Grid {
    fn new(solids: &[Solid], lo: Vec3, hi: Vec3) -> Grid {
        // Cells about the size of a triangle keep each cell's list short; the mean is over
        // the largest extent of each triangle's box.
        let mean = solids
            .iter()
            .map(|s| f64::from((s.hi - s.lo).max_element()))
            .sum::<f64>()
            / solids.len() as f64;
        let extent = (hi - lo).max_element();
        let mut cell = (mean as f32 * 1.5).max(extent / MAX_DIM as f32 * 2.0);
        // Big triangles sit in many cells; coarsen until the entries stay a small multiple of
        // the triangles, so memory is bounded by the mesh.
        let cap = solids.len() as u64 * 16 + 1024;
        let mut grid = loop {
            let g = Grid {
                lo,
                cell,
                dims: [0, 1, 2].map(|i| (((hi[i] - lo[i]) / cell) as u64 + 1).min(MAX_DIM)),
                entries: Vec::new(),
            };
            // Saturating: a fine grid could count 2^60 cells for one huge triangle.
            let count = solids
                .iter()
                .fold(0u64, |n, s| n.saturating_add(g.cells_of(s).2));
            if count <= cap || g.dims == [1, 1, 1] {
                break g;
            }
            cell *= 2.0;
        };
        let mut entries = Vec::new();
        for (i, s) in solids.iter().enumerate() {
            let (a, b, _) = grid.cells_of(s);
            for z in a[2]..=b[2] {
                for y in a[1]..=b[1] {
                    for x in a[0]..=b[0] {
                        entries.push((grid.index([x, y, z]), i as u32));
                    }
                }
            }
        }
        // Unique (cell, triangle) pairs: deterministic.
        entries.par_sort_unstable();
        grid.entries = entries;
        grid
    }

    fn coord(&self, p: Vec3) -> [u64; 3] {
        // `as` saturates: NaN and negatives go to 0.
        [0, 1, 2].map(|i| (((p[i] - self.lo[i]) / self.cell) as u64).min(self.dims[i] - 1))
    }

    fn index(&self, c: [u64; 3]) -> u64 {
        c[0] + self.dims[0] * (c[1] + self.dims[1] * c[2])
    }

    /// The first and last cell of a box, and how many cells it covers.
    fn cells_of(&self, s: &Solid) -> ([u64; 3], [u64; 3], u64) {
        let (a, b) = (self.coord(s.lo), self.coord(s.hi));
        let n = (0..3).map(|i| b[i] - a[i] + 1).product();
        (a, b, n)
    }

    /// Every crossing, each pair tested in one cell only: the cell holding the low corner of
    /// the two boxes' overlap.
    fn crossings(&self, solids: &[Solid], eps: f32) -> Vec<Segment> {
        let mut runs = Vec::new();
        let mut i = 0;
        while i < self.entries.len() {
            let mut j = i + 1;
            while j < self.entries.len() && self.entries[j].0 == self.entries[i].0 {
                j += 1;
            }
            if j - i > 1 {
                runs.push(i..j);
            }
            i = j;
        }
        runs.into_par_iter()
            .flat_map_iter(|run| {
                let cell = self.entries[run.start].0;
                let list: Vec<&Solid> = self.entries[run]
                    .iter()
                    .map(|&(_, s)| &solids[s as usize])
                    .collect();
                let mut out = Vec::new();
                for (k, a) in list.iter().enumerate() {
                    for b in &list[k + 1..] {
                        if a.object == b.object {
                            continue;
                        }
                        let low = a.lo.max(b.lo);
                        if low.cmpgt(a.hi.min(b.hi)).any() {
                            continue;
                        }
                        if self.index(self.coord(low)) != cell {
                            continue;
                        }
                        if let Some(ends) = crossing(a, b, eps) {
                            out.push(Segment {
                                ends,
                                faces: [a.t.min(b.t), a.t.max(b.t)],
                            });
                        }
                    }
                }
                out
            })
            .collect()
    }
}

/// Signed distances of a triangle's corners to a plane, snapped to 0 within `eps`.
fn distances(c: &[Vec3; 3], n: Vec3, d: f32, eps: f32) -> [f32; 3] {
    c.map(|p| {
        let s = n.dot(p) - d;
        if s.abs() <= eps {
            0.0
        } else {
            s
        }
    })
}

/// Whether a triangle misses a plane (all corners strictly on one side) or lies in it.
fn misses(d: &[f32; 3]) -> bool {
    d.iter().all(|&x| x > 0.0) || d.iter().all(|&x| x < 0.0) || d.iter().all(|&x| x == 0.0)
}

/// Where a triangle meets a plane (given its corners' distances): the two ends of that chord.
fn chord(c: &[Vec3; 3], d: &[f32; 3]) -> Option<[Vec3; 2]> {
    let mut found = [Vec3::ZERO; 2];
    let mut n = 0;
    let mut add = |p: Vec3| {
        if n < 2 {
            found[n] = p;
        }
        n += 1;
    };
    for i in 0..3 {
        let j = (i + 1) % 3;
        if d[i] == 0.0 {
            add(c[i]);
        }
        if d[i] * d[j] < 0.0 {
            add(c[i] + (c[j] - c[i]) * (d[i] / (d[i] - d[j])));
        }
    }
    match n {
        1 => Some([found[0]; 2]),
        2 => Some(found),
        _ => None,
    }
}

/// The segment where two triangles cross (Möller's interval overlap on the planes' common
/// line); `None` where they miss, touch at a point or are coplanar.
fn crossing(a: &Solid, b: &Solid, eps: f32) -> Option<[Vec3; 2]> {
    let da = distances(&a.corners, b.normal, b.normal.dot(b.corners[0]), eps);
    if misses(&da) {
        return None;
    }
    let db = distances(&b.corners, a.normal, a.normal.dot(a.corners[0]), eps);
    if misses(&db) {
        return None;
    }
    let line = a.normal.cross(b.normal);
    if line.length_squared() < 1e-12 {
        return None;
    }
    let sorted = |ends: [Vec3; 2]| {
        let t = ends.map(|p| line.dot(p));
        if t[0] <= t[1] {
            (ends, t)
        } else {
            ([ends[1], ends[0]], [t[1], t[0]])
        }
    };
    let (pa, ta) = sorted(chord(&a.corners, &da)?);
    let (pb, tb) = sorted(chord(&b.corners, &db)?);
    let (start, ts) = if ta[0] >= tb[0] {
        (pa[0], ta[0])
    } else {
        (pb[0], tb[0])
    };
    let (end, te) = if ta[1] <= tb[1] {
        (pa[1], ta[1])
    } else {
        (pb[1], tb[1])
    };
    // `line` is not unit: compare the overlap against eps scaled by its length.
    (te - ts > eps * line.length()).then_some([start, end])
}

/// Welds segment ends closer than `tol` (neighbouring triangle pairs compute one crossing
/// point twice, slightly differently), appending new points; drops segments that collapse
/// and repeats.
fn weld_segments(segments: &[Segment], tol: f32, points: &mut Vec<Vec3>) -> Vec<Edge> {
    let mut cells: FastMap<[i64; 3], Vec<u32>> = FastMap::default();
    let mut seen: FastSet<(u32, u32)> = FastSet::default();
    let key = |p: Vec3| [p.x, p.y, p.z].map(|v| (v / tol).floor() as i64);
    let mut out = Vec::new();
    for s in segments {
        let ends = s.ends.map(|p| {
            let k = key(p);
            if let Some(found) = near(&cells, k, p, tol, points) {
                return found;
            }
            points.push(p);
            let id = (points.len() - 1) as u32;
            cells.entry(k).or_default().push(id);
            id
        });
        let pair = (ends[0].min(ends[1]), ends[0].max(ends[1]));
        if ends[0] != ends[1] && seen.insert(pair) {
            out.push(Edge {
                a: ends[0],
                b: ends[1],
                kind: Kind::Intersection,
                faces: s.faces,
            });
        }
    }
    out
}

/// The first point within `tol` of `p` in its cell or the neighbouring ones.
fn near(
    cells: &FastMap<[i64; 3], Vec<u32>>,
    k: [i64; 3],
    p: Vec3,
    tol: f32,
    points: &[Vec3],
) -> Option<u32> {
    let mut best: Option<u32> = None;
    for dz in -1..=1i64 {
        for dy in -1..=1i64 {
            for dx in -1..=1i64 {
                let c = [
                    k[0].saturating_add(dx),
                    k[1].saturating_add(dy),
                    k[2].saturating_add(dz),
                ];
                for &id in cells.get(&c).into_iter().flatten() {
                    // The lowest id wins, so the neighbour visiting order does not matter.
                    if points[id as usize].distance(p) <= tol && best.is_none_or(|b| id < b) {
                        best = Some(id);
                    }
                }
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{Mat3, Quat};

    /// The 8 corners of the box [lo, hi] and its 12 triangles, wound outwards.
    fn cube_shared(lo: Vec3, hi: Vec3) -> (Vec<Vec3>, Vec<[u32; 3]>) {
        let p = (0..8)
            .map(|i| {
                Vec3::new(
                    if i & 1 == 0 { lo.x } else { hi.x },
                    if i & 2 == 0 { lo.y } else { hi.y },
                    if i & 4 == 0 { lo.z } else { hi.z },
                )
            })
            .collect();
        // Each face as a quad wound outwards (counter-clockwise seen from outside).
        let quads = [
            [0, 2, 3, 1], // -z
            [4, 5, 7, 6], // +z
            [0, 1, 5, 4], // -y
            [2, 6, 7, 3], // +y
            [0, 4, 6, 2], // -x
            [1, 3, 7, 5], // +x
        ];
        let t = quads
            .iter()
            .flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
            .collect();
        (p, t)
    }

    /// The glTF way: each face has its own 4 vertices (24 in all).
    fn cube_split(lo: Vec3, hi: Vec3) -> (Vec<Vec3>, Vec<[u32; 3]>) {
        let (p, t) = cube_shared(lo, hi);
        let mut pos = Vec::new();
        let mut tris = Vec::new();
        for face in t.chunks(2) {
            let quad = [face[0][0], face[0][1], face[0][2], face[1][2]];
            let base = pos.len() as u32;
            pos.extend(quad.iter().map(|&v| p[v as usize]));
            tris.push([base, base + 1, base + 2]);
            tris.push([base, base + 2, base + 3]);
        }
        (pos, tris)
    }

    fn all() -> KindSet {
        Kind::ALL.into_iter().collect()
    }

    fn count(e: &Edges, k: Kind) -> usize {
        e.edges.iter().filter(|x| x.kind == k).count()
    }

    fn topo(p: &[Vec3], t: &[[u32; 3]], object: &[u32], material: &[u32]) -> Topology {
        let mesh = Mesh {
            positions: p,
            triangles: t,
            object,
            material,
        };
        Topology::new(&mesh, DEFAULT_CREASE_ANGLE, true)
    }

    const CUBE: (Vec3, Vec3) = (Vec3::splat(-1.0), Vec3::splat(1.0));

    #[test]
    fn cube_has_twelve_creases_either_way() {
        for (p, t) in [cube_shared(CUBE.0, CUBE.1), cube_split(CUBE.0, CUBE.1)] {
            let top = topo(&p, &t, &[], &[]);
            assert_eq!(top.points().len(), 8);
            let e = top.edges(&Viewer::Eye(Vec3::new(3.0, 2.0, 5.0)), all());
            assert_eq!(count(&e, Kind::Crease), 12);
            assert_eq!(count(&e, Kind::Border), 0);
            assert_eq!(count(&e, Kind::Material), 0);
            assert_eq!(count(&e, Kind::Intersection), 0);
            // 18 welded edges: 12 along the cube, 6 face diagonals, each with 2 faces.
            assert_eq!(top.surface.len(), 18);
            assert!(top.surface.iter().all(|s| s.count == 2));
        }
    }

    #[test]
    fn cube_silhouette_is_the_hexagon() {
        for (p, t) in [cube_shared(CUBE.0, CUBE.1), cube_split(CUBE.0, CUBE.1)] {
            let top = topo(&p, &t, &[], &[]);
            let want = [Kind::Silhouette].into_iter().collect();
            let e = top.edges(&Viewer::Eye(Vec3::new(3.0, 2.0, 5.0)), want);
            assert_eq!(e.edges.len(), 6);
            // The hexagon avoids the corner nearest the eye and the one farthest from it.
            let mut degree = vec![0; e.points.len()];
            for x in &e.edges {
                degree[x.a as usize] += 1;
                degree[x.b as usize] += 1;
                let (f, b) = (x.faces[0] as usize, x.faces[1] as usize);
                assert!(top.planes[f].is_some_and(|(n, d)| n.dot(Vec3::new(3.0, 2.0, 5.0)) > d));
                assert!(top.planes[b].is_some_and(|(n, d)| n.dot(Vec3::new(3.0, 2.0, 5.0)) <= d));
            }
            let near = e.points.iter().position(|&q| q == Vec3::ONE);
            let far = e.points.iter().position(|&q| q == -Vec3::ONE);
            for (i, &d) in degree.iter().enumerate() {
                let expected = if Some(i) == near || Some(i) == far {
                    0
                } else {
                    2
                };
                assert_eq!(d, expected, "point {:?}", e.points[i]);
            }
            // Orthographic, looking from the same side.
            let dir = -Vec3::new(3.0, 2.0, 5.0).normalize();
            assert_eq!(top.edges(&Viewer::Direction(dir), want).edges.len(), 6);
        }
    }

    fn quad() -> Vec<Vec3> {
        vec![
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
        ]
    }

    #[test]
    fn open_quad_has_four_borders() {
        let t = [[0, 1, 2], [0, 2, 3]];
        let e = topo(&quad(), &t, &[], &[]).edges(&Viewer::Eye(Vec3::new(0.3, 0.2, 4.0)), all());
        assert_eq!(count(&e, Kind::Border), 4);
        assert_eq!(count(&e, Kind::Crease), 0);
        assert_eq!(count(&e, Kind::Silhouette), 0);
        assert!(e
            .edges
            .iter()
            .all(|x| x.faces[1] == NO_FACE && x.kind == Kind::Border));
    }

    /// Two triangles sharing the edge x = 0 on the y axis, meeting at `dihedral` degrees.
    fn folded(dihedral: f32) -> (Vec<Vec3>, Vec<[u32; 3]>) {
        let a = dihedral.to_radians();
        let p = vec![
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
            Vec3::new(1.0, 0.5, 0.0),
            Vec3::new(a.cos(), 0.5, a.sin()),
        ];
        (p, vec![[0, 2, 1], [0, 1, 3]])
    }

    #[test]
    fn fold_is_a_crease_under_the_crease_angle() {
        let creases = |dihedral: f32| {
            let (p, t) = folded(dihedral);
            let e = topo(&p, &t, &[], &[]).edges(&Viewer::Direction(Vec3::NEG_Z), all());
            count(&e, Kind::Crease)
        };
        assert_eq!(creases(100.0), 1);
        assert_eq!(creases(150.0), 0);
        assert_eq!(creases(180.0), 0);
        assert_eq!(creases(90.0), 1);
    }

    #[test]
    fn materials_on_a_quads_halves_give_the_diagonal() {
        let t = [[0, 1, 2], [0, 2, 3]];
        let e = topo(&quad(), &t, &[0, 0], &[0, 1]).edges(&Viewer::Direction(Vec3::NEG_Z), all());
        let m: Vec<_> = e
            .edges
            .iter()
            .filter(|x| x.kind == Kind::Material)
            .collect();
        assert_eq!(m.len(), 1);
        let ends = [e.points[m[0].a as usize], e.points[m[0].b as usize]];
        assert!(ends.contains(&Vec3::ZERO) && ends.contains(&Vec3::ONE.with_z(0.0)));
        assert_eq!(m[0].faces, [0, 1]);
    }

    #[test]
    fn different_objects_do_not_share_edges() {
        // Two coincident quads of two objects: each is open (8 borders), no intersection.
        let t = [[0, 1, 2], [0, 2, 3], [0, 1, 2], [0, 2, 3]];
        let top = topo(&quad(), &t, &[0, 0, 1, 1], &[]);
        let e = top.edges(&Viewer::Direction(Vec3::NEG_Z), all());
        assert_eq!(count(&e, Kind::Border), 8);
        assert_eq!(count(&e, Kind::Intersection), 0);
    }

    /// A unit cube [-1,1]^3 and a half-size cube rotated and centred on its top face.
    fn two_boxes() -> (Vec<Vec3>, Vec<[u32; 3]>, Vec<u32>, Mat3) {
        let (mut p, mut t) = cube_split(CUBE.0, CUBE.1);
        let rot = Mat3::from_quat(Quat::from_euler(glam::EulerRot::XYZ, 0.4, 0.7, 0.2));
        let (q, u) = cube_shared(Vec3::splat(-0.5), Vec3::splat(0.5));
        let base = p.len() as u32;
        p.extend(q.iter().map(|&v| rot * v + Vec3::Z));
        t.extend(u.iter().map(|tri| tri.map(|v| v + base)));
        let object = (0..t.len()).map(|i| u32::from(i >= 12)).collect();
        (p, t, object, rot)
    }

    #[test]
    fn intersecting_boxes_give_one_closed_loop() {
        let (p, t, object, rot) = two_boxes();
        let top = topo(&p, &t, &object, &[]);
        let want = [Kind::Intersection].into_iter().collect();
        let e = top.edges(&Viewer::Direction(Vec3::NEG_Z), want);
        assert!(e.edges.len() >= 4, "{} segments", e.edges.len());
        let mut degree = vec![0; e.points.len()];
        for x in &e.edges {
            degree[x.a as usize] += 1;
            degree[x.b as usize] += 1;
            assert_eq!(object[x.faces[0] as usize], 0);
            assert_eq!(object[x.faces[1] as usize], 1);
        }
        let ends: Vec<usize> = (0..degree.len()).filter(|&i| degree[i] > 0).collect();
        assert!(ends.iter().all(|&i| degree[i] == 2), "{degree:?}");
        assert!(
            ends.iter().all(|&i| i >= 16),
            "ends come after the mesh's points"
        );
        // One loop: walking from an edge visits every edge.
        let mut seen = vec![false; e.edges.len()];
        let (mut at, mut edge) = (e.edges[0].b, 0);
        for _ in 0..e.edges.len() {
            seen[edge] = true;
            let next = (0..e.edges.len())
                .find(|&j| !seen[j] && (e.edges[j].a == at || e.edges[j].b == at));
            let Some(j) = next else { break };
            at = if e.edges[j].a == at {
                e.edges[j].b
            } else {
                e.edges[j].a
            };
            edge = j;
        }
        assert!(seen.iter().all(|&s| s), "more than one loop");
        assert_eq!(at, e.edges[0].a, "the walk closes");
        for &i in &ends {
            let q = e.points[i];
            assert!(
                (q.z - 1.0).abs() < 1e-5 && q.x.abs() < 1.0 && q.y.abs() < 1.0,
                "{q}"
            );
            let local = rot.transpose() * (q - Vec3::Z);
            assert!((local.abs().max_element() - 0.5).abs() < 1e-5, "{local}");
        }
    }

    /// The box [-h, h]^3 with each face split into `k` x `k` quads, wound outwards.
    fn tessellated_box(h: f32, k: u32) -> (Vec<Vec3>, Vec<[u32; 3]>) {
        let (mut p, mut t) = (Vec::new(), Vec::new());
        for axis in 0..3 {
            for side in [-1.0f32, 1.0] {
                let base = p.len() as u32;
                for i in 0..=k {
                    for j in 0..=k {
                        let (u, v) = (
                            h * (2.0 * i as f32 / k as f32 - 1.0),
                            h * (2.0 * j as f32 / k as f32 - 1.0),
                        );
                        let mut q = [0.0; 3];
                        q[axis] = side * h;
                        q[(axis + 1) % 3] = u;
                        q[(axis + 2) % 3] = v;
                        p.push(Vec3::from_array(q));
                    }
                }
                for i in 0..k {
                    for j in 0..k {
                        let v = base + i * (k + 1) + j;
                        let quad = [v, v + k + 1, v + k + 2, v + 1];
                        let [a, b, c, d] = if side > 0.0 {
                            quad
                        } else {
                            [quad[3], quad[2], quad[1], quad[0]]
                        };
                        t.push([a, b, c]);
                        t.push([a, c, d]);
                    }
                }
            }
        }
        (p, t)
    }

    #[test]
    fn tessellated_boxes_weld_into_one_loop_quickly() {
        let (mut p, mut t) = tessellated_box(1.0, 9);
        let half = t.len();
        let rot = Mat3::from_quat(Quat::from_euler(glam::EulerRot::XYZ, 0.4, 0.7, 0.2));
        let (q, u) = tessellated_box(0.5, 9);
        let base = p.len() as u32;
        p.extend(q.iter().map(|&v| rot * v + Vec3::Z));
        t.extend(u.iter().map(|tri| tri.map(|v| v + base)));
        let object: Vec<u32> = (0..t.len()).map(|i| u32::from(i >= half)).collect();
        let start = std::time::Instant::now();
        let top = topo(&p, &t, &object, &[]);
        let e = top.edges(&Viewer::Eye(Vec3::new(3.0, 2.0, 5.0)), all());
        eprintln!("{} triangles: {:?}", t.len(), start.elapsed());
        // Each box: 12 creases along its edges, none inside its flat faces.
        assert_eq!(count(&e, Kind::Crease), 2 * 12 * 9);
        let cut: Vec<&Edge> = e
            .edges
            .iter()
            .filter(|x| x.kind == Kind::Intersection)
            .collect();
        assert!(cut.len() > 20, "{}", cut.len());
        let mut degree = vec![0; e.points.len()];
        for x in &cut {
            degree[x.a as usize] += 1;
            degree[x.b as usize] += 1;
        }
        assert!(degree.iter().all(|&d| d == 0 || d == 2), "{degree:?}");
    }

    #[test]
    fn a_huge_triangle_through_small_ones_stays_bounded() {
        // Tiny triangles make a fine grid; the huge one would fill it without coarsening.
        // (Not much further apart: distances under 1e-6 of the scene read as 0 and ends
        // closer than 1e-5 of it weld.)
        let (mut p, mut t) = tessellated_box(0.01, 30);
        let half = t.len();
        let base = p.len() as u32;
        p.extend([
            Vec3::new(-1.0, -1.0, 0.001),
            Vec3::new(1.0, -1.0, 0.002),
            Vec3::new(0.0, 1.0, 0.0015),
        ]);
        t.push([base, base + 1, base + 2]);
        let object: Vec<u32> = (0..t.len()).map(|i| u32::from(i >= half)).collect();
        let top = topo(&p, &t, &object, &[]);
        let e = top.edges(&Viewer::Direction(Vec3::NEG_Z), all());
        let cut = count(&e, Kind::Intersection);
        assert!(cut >= 4 * 30, "{cut}");
        let mut degree = vec![0; e.points.len()];
        for x in e.edges.iter().filter(|x| x.kind == Kind::Intersection) {
            degree[x.a as usize] += 1;
            degree[x.b as usize] += 1;
        }
        assert!(degree.iter().all(|&d| d == 0 || d == 2));
    }

    #[test]
    fn coplanar_triangles_do_not_intersect() {
        let t = [[0, 1, 2], [0, 2, 3], [0, 1, 2]];
        let e = topo(&quad(), &t, &[0, 0, 1], &[]).edges(&Viewer::Direction(Vec3::NEG_Z), all());
        assert_eq!(count(&e, Kind::Intersection), 0);
    }

    #[test]
    fn degenerate_triangles_are_skipped() {
        let mut p = quad();
        p.push(Vec3::new(2.0, 0.0, 0.0)); // collinear with 0 and 1
        p.push(Vec3::NAN);
        p.push(Vec3::new(0.0, 0.0, 0.0)); // a second vertex at point 0
        let t = [
            [0, 1, 2],
            [0, 2, 3],
            [0, 1, 4],  // zero area
            [1, 1, 2],  // repeated index
            [0, 6, 2],  // repeated point through welding
            [0, 5, 2],  // NaN corner
            [0, 99, 2], // out of range
        ];
        let top = topo(&p, &t, &[], &[]);
        let e = top.edges(&Viewer::Direction(Vec3::NEG_Z), all());
        assert_eq!(count(&e, Kind::Border), 4);
        assert_eq!(e.edges.len(), 4);
        assert!((2..7).all(|f| !top.has_face(f)));
        // Zero-area meshes give nothing.
        let flat = [[0, 1, 4], [1, 1, 1]];
        let e = topo(&p, &flat, &[], &[]).edges(&Viewer::Eye(Vec3::ONE), all());
        assert!(e.edges.is_empty());
        let e = topo(&[], &[[0, 1, 2]], &[], &[]).edges(&Viewer::Eye(Vec3::ONE), all());
        assert!(e.edges.is_empty());
    }

    #[test]
    fn non_manifold_fan_is_never_a_border() {
        // Three fins on the edge (0,0,0)-(0,1,0): flat pair in z = 0 plus one fin upwards.
        let p = vec![
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
            Vec3::new(1.0, 0.5, 0.0),
            Vec3::new(-1.0, 0.5, 0.0),
            Vec3::new(0.0, 0.5, 1.0),
        ];
        let t = [[0, 2, 1], [0, 1, 3], [0, 1, 4]];
        let top = topo(&p, &t, &[], &[]);
        let e = top.edges(&Viewer::Eye(Vec3::new(-0.5, 0.5, 3.0)), all());
        let spine: Vec<_> = e
            .edges
            .iter()
            .filter(|x| {
                let ends = [e.points[x.a as usize], e.points[x.b as usize]];
                ends.contains(&p[0]) && ends.contains(&p[1])
            })
            .map(|x| (x.kind, x.faces))
            .collect();
        // The flat faces (wound +z) face the eye, the fin (wound +x) faces away from it, and
        // the fin meets them at 90 degrees.
        assert_eq!(
            spine,
            vec![(Kind::Silhouette, [0, 2]), (Kind::Crease, [0, 2])]
        );
        // The other 6 edges are the fins' rims.
        assert_eq!(count(&e, Kind::Border), 6);
    }

    #[test]
    fn output_is_deterministic() {
        let (p, t, object, _) = two_boxes();
        let material: Vec<u32> = (0..t.len() as u32).map(|i| i % 3).collect();
        let eye = Viewer::Eye(Vec3::new(3.0, 2.0, 5.0));
        let first = topo(&p, &t, &object, &material).edges(&eye, all());
        let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build();
        for _ in 0..3 {
            assert_eq!(topo(&p, &t, &object, &material).edges(&eye, all()), first);
        }
        if let Ok(pool) = pool {
            let single = pool.install(|| topo(&p, &t, &object, &material).edges(&eye, all()));
            assert_eq!(single, first);
        }
    }

    /// A noise-displaced sphere of `n` x `n` quads.
    fn sphere(n: u32, centre: Vec3) -> (Vec<Vec3>, Vec<[u32; 3]>) {
        let mut p = Vec::new();
        for i in 0..=n {
            for j in 0..=n {
                let (th, ph) = (
                    std::f32::consts::PI * i as f32 / n as f32,
                    std::f32::consts::TAU * j as f32 / n as f32,
                );
                let r = 1.0 + 0.05 * (7.0 * th).sin() * (5.0 * ph).cos();
                p.push(centre + r * Vec3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos()));
            }
        }
        let mut t = Vec::new();
        for i in 0..n {
            for j in 0..n {
                let v = i * (n + 1) + j;
                t.push([v, v + n + 1, v + 1]);
                t.push([v + 1, v + n + 1, v + n + 2]);
            }
        }
        (p, t)
    }

    #[test]
    #[ignore = "timing: cargo test --release --lib lines::edges::tests::timing -- --ignored --nocapture"]
    fn timing() {
        // Two overlapping displaced spheres, 2 x 200k triangles.
        let (mut p, mut t) = sphere(316, Vec3::ZERO);
        let (q, u) = sphere(316, Vec3::new(1.2, 0.3, 0.1));
        let base = p.len() as u32;
        let half = t.len();
        p.extend(q);
        t.extend(u.iter().map(|tri| tri.map(|v| v + base)));
        let object: Vec<u32> = (0..t.len()).map(|i| u32::from(i >= half)).collect();
        let start = std::time::Instant::now();
        let top = topo(&p, &t, &object, &[]);
        let built = start.elapsed();
        let start = std::time::Instant::now();
        let e = top.edges(&Viewer::Eye(Vec3::new(3.0, 2.0, 5.0)), all());
        let viewed = start.elapsed();
        eprintln!(
            "{} triangles: Topology::new {built:?}, edges() {viewed:?}; {} edges, {} intersections",
            t.len(),
            e.edges.len(),
            count(&e, Kind::Intersection)
        );
    }
}
