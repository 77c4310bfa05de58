//! Which parts of each edge are seen: every edge is sampled about once per pixel on screen and
//! a ray is cast at each sample (exact per sample, as Freestyle's ray-cast visibility is per
//! edge), then cut where visibility changes, the cut found by bisection.

use glam::{Vec2, Vec3};
use rayon::prelude::*;

use super::edges::{Edge, Edges, Mesh, Viewer};
use super::style::Sample;
use crate::trace::{Accel, Ray};

/// Pixels between samples along an edge on screen.
const STEP: f32 = 1.0;

/// Most samples along one edge (an edge longer than this many pixels is sampled more
/// coarsely).
const MAX_PER_EDGE: usize = 4096;

/// Most samples per frame: past this every edge is sampled more coarsely, so a huge mesh
/// costs a bounded number of rays.
pub const MAX_SAMPLES: usize = 1 << 24;

/// Bisection steps that place a change of visibility: 1/16 of a sample step.
const BISECT: u32 = 4;

/// How a set of lines is looked at: the camera, or the camera through a mirror.
pub trait Lens: Sync {
    /// Where silhouettes are seen from.
    fn viewer(&self) -> Viewer;
    /// Raster position and view depth of a world point; `None` behind the eye or the mirror.
    fn project(&self, p: Vec3) -> Option<(Vec2, f32)>;
    /// World size of one pixel at view depth `depth`.
    fn pixel(&self, depth: f32) -> f32;
    /// Whether world point `p` is seen; hits on the triangles in `own` (the faces the point
    /// lies on) do not count.
    fn sees(&self, accel: &Accel, p: Vec3, own: [u32; 2]) -> bool;
}

/// A stretch of one edge that is all visible or all hidden.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    pub edge: u32,
    pub visible: bool,
    /// The edge's welded end points where the run reaches them.
    pub ends: [Option<u32>; 2],
    pub samples: Vec<Sample>,
}

/// Whether the segment from `from` to `to` is clear, ignoring the triangles in `own`.
pub fn clear(accel: &Accel, from: Vec3, to: Vec3, own: [u32; 2]) -> bool {
    let d = to - from;
    let length = d.length();
    if length <= 0.0 || !length.is_finite() {
        return true;
    }
    let dir = d / length;
    let mut tmin = 0.0;
    // A ray can graze its own faces more than once near the point; a few skips suffice.
    for _ in 0..8 {
        let ray = Ray {
            origin: from,
            dir,
            tmin,
            tmax: length,
        };
        match accel.closest(&ray) {
            None => return true,
            Some(h) if own.contains(&h.triangle) => tmin = h.t + 1e-6 * length,
            Some(_) => return false,
        }
    }
    true
}

/// The runs of the edges `pick` selects, in edge order, for `lens`.
pub fn runs(
    mesh: &Mesh,
    edges: &Edges,
    pick: &[u32],
    lens: &dyn Lens,
    accel: &Accel,
    image: Vec2,
) -> Vec<Run> {
    let spans: Vec<Option<Span>> = pick
        .par_iter()
        .map(|&e| Span::of(edges, &edges.edges[e as usize], lens, image))
        .collect();
    let total: usize = spans.iter().flatten().map(|s| s.steps).sum();
    // Over budget, every edge takes proportionally fewer samples (at least one step).
    let scale = if total > MAX_SAMPLES {
        MAX_SAMPLES as f32 / total as f32
    } else {
        1.0
    };
    pick.par_iter()
        .zip(spans)
        .filter_map(|(&e, span)| Some((e, span?)))
        .flat_map_iter(|(e, span)| {
            let steps = ((span.steps as f32 * scale) as usize).max(1);
            edge_runs(mesh, edges, e, &span, steps, lens, accel)
        })
        .collect()
}

/// The part of an edge in front of the eye, and how many steps it takes on screen.
struct Span {
    t: (f32, f32),
    steps: usize,
}

impl Span {
    fn of(edges: &Edges, edge: &Edge, lens: &dyn Lens, image: Vec2) -> Option<Span> {
        let (a, b) = (edges.points[edge.a as usize], edges.points[edge.b as usize]);
        let at = |t: f32| lens.project(a.lerp(b, t));
        let (t0, t1) = match (at(0.0), at(1.0)) {
            (Some(_), Some(_)) => (0.0, 1.0),
            (Some(_), None) => (0.0, last_seen(&at, 0.0, 1.0)),
            (None, Some(_)) => (last_seen(&at, 1.0, 0.0), 1.0),
            (None, None) => return None,
        };
        let (p, q) = (at(t0)?.0, at(t1)?.0);
        // Off screen on one side: nothing of it can be drawn (wide lines are at most
        // MAX_WIDTH from their centre).
        let m = super::style::MAX_WIDTH;
        if (p.x < -m && q.x < -m)
            || (p.y < -m && q.y < -m)
            || (p.x > image.x + m && q.x > image.x + m)
            || (p.y > image.y + m && q.y > image.y + m)
        {
            return None;
        }
        let steps = ((p.distance(q) / STEP).ceil() as usize).clamp(1, MAX_PER_EDGE);
        Some(Span {
            t: (t0.min(t1), t0.max(t1)),
            steps,
        })
    }
}

/// The parameter nearest `gone` at which `at` still projects, walking from `seen`.
fn last_seen(at: &dyn Fn(f32) -> Option<(Vec2, f32)>, mut seen: f32, mut gone: f32) -> f32 {
    for _ in 0..16 {
        let mid = 0.5 * (seen + gone);
        if at(mid).is_some() {
            seen = mid;
        } else {
            gone = mid;
        }
    }
    seen
}

fn edge_runs(
    mesh: &Mesh,
    edges: &Edges,
    e: u32,
    span: &Span,
    steps: usize,
    lens: &dyn Lens,
    accel: &Accel,
) -> Vec<Run> {
    let edge = &edges.edges[e as usize];
    let (a, b) = (edges.points[edge.a as usize], edges.points[edge.b as usize]);
    let lift = lift_direction(mesh, edge);
    let probe = |t: f32| -> Option<(Sample, bool)> {
        let world = a.lerp(b, t);
        let (screen, depth) = lens.project(world)?;
        // Off the faces by a quarter pixel, outwards, so the ray to a point on a silhouette
        // does not graze the faces beside it.
        let lifted = world + lift * (0.25 * lens.pixel(depth));
        let seen = lens.sees(accel, lifted, edge.faces);
        let sample = Sample {
            world,
            screen,
            depth,
            normal: lift,
            light: 0.5,
        };
        Some((sample, seen))
    };
    let (t0, t1) = span.t;
    let mut runs: Vec<Run> = Vec::new();
    let mut prev: Option<(f32, bool)> = None;
    for i in 0..=steps {
        let t = t0 + (t1 - t0) * i as f32 / steps as f32;
        let Some((sample, seen)) = probe(t) else {
            continue;
        };
        match (prev, runs.last_mut()) {
            (Some((_, was)), Some(run)) if was == seen => run.samples.push(sample),
            (Some((pt, was)), Some(run)) => {
                // Visibility changed between pt and t: both runs end at the change.
                let cut = probe(bisect(&probe, pt, t, was)).map(|(s, _)| s);
                run.samples.extend(cut);
                runs.push(Run {
                    edge: e,
                    visible: seen,
                    ends: [None, None],
                    samples: cut.into_iter().chain([sample]).collect(),
                });
            }
            _ => runs.push(Run {
                edge: e,
                visible: seen,
                ends: [(t == 0.0).then_some(edge.a), None],
                samples: vec![sample],
            }),
        }
        prev = Some((t, seen));
    }
    if let (Some(run), Some((t, _))) = (runs.last_mut(), prev) {
        if t == 1.0 {
            run.ends[1] = Some(edge.b);
        }
    }
    runs
}

/// The parameter between `lo` (visibility `was`) and `hi` where visibility changes.
fn bisect(
    probe: &dyn Fn(f32) -> Option<(Sample, bool)>,
    mut lo: f32,
    mut hi: f32,
    was: bool,
) -> f32 {
    for _ in 0..BISECT {
        let mid = 0.5 * (lo + hi);
        match probe(mid) {
            Some((_, seen)) if seen == was => lo = mid,
            _ => hi = mid,
        }
    }
    0.5 * (lo + hi)
}

/// Unit direction off the faces of an edge: the mean of their normals (outwards for
/// consistently wound meshes), zero where they cancel.
fn lift_direction(mesh: &Mesh, edge: &Edge) -> Vec3 {
    edge.faces
        .iter()
        .filter_map(|&f| mesh.triangles.get(f as usize))
        .map(|t| {
            let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
            (b - a).cross(c - a).normalize_or_zero()
        })
        .sum::<Vec3>()
        .normalize_or_zero()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lines::edges::Edge;
    use crate::lines::Kind;

    const EYE: Vec3 = Vec3::new(0.0, 0.0, 10.0);
    /// Focal length in pixels of the test pinhole, and its image centre.
    const FOCAL: f32 = 1000.0;
    const CENTRE: Vec2 = Vec2::new(320.0, 240.0);

    /// A pinhole at `EYE` looking down -Z.
    struct Pinhole;

    impl Lens for Pinhole {
        fn viewer(&self) -> Viewer {
            Viewer::Eye(EYE)
        }
        fn project(&self, p: Vec3) -> Option<(Vec2, f32)> {
            let depth = EYE.z - p.z;
            (depth > 0.0).then(|| (CENTRE + Vec2::new(p.x, -p.y) * (FOCAL / depth), depth))
        }
        fn pixel(&self, depth: f32) -> f32 {
            depth / FOCAL
        }
        fn sees(&self, accel: &Accel, p: Vec3, own: [u32; 2]) -> bool {
            clear(accel, EYE, p, own)
        }
    }

    /// A 4-unit edge along x at z = 0 (400 px on screen), and a quad at z = 5 whose shadow
    /// from the eye covers x in [-1, 1] of it: from x = -2 to -1 and 1 to 2 it is seen.
    fn edge() -> Edges {
        Edges {
            points: vec![Vec3::new(-2.0, 0.0, 0.0), Vec3::new(2.0, 0.0, 0.0)],
            edges: vec![Edge {
                a: 0,
                b: 1,
                kind: Kind::Border,
                faces: [u32::MAX; 2],
            }],
        }
    }

    /// The runs of `edges` seen by the pinhole past the occluding quad.
    fn seen(edges: &Edges) -> Vec<Run> {
        let positions =
            [(-0.5, -1.0), (0.5, -1.0), (0.5, 1.0), (-0.5, 1.0)].map(|(x, y)| Vec3::new(x, y, 5.0));
        let triangles = [[0, 1, 2], [0, 2, 3]];
        let accel = Accel::build(&positions, &triangles);
        let mesh = Mesh {
            positions: &positions,
            triangles: &triangles,
            object: &[0; 2],
            material: &[0; 2],
        };
        runs(
            &mesh,
            edges,
            &[0],
            &Pinhole,
            &accel,
            Vec2::new(640.0, 480.0),
        )
    }

    #[test]
    fn an_occluder_hides_what_it_covers_and_no_more() {
        let runs = seen(&edge());
        let seen: Vec<bool> = runs.iter().map(|r| r.visible).collect();
        assert_eq!(seen, vec![true, false, true]);
        assert_eq!(runs[0].ends, [Some(0), None]);
        assert_eq!(runs[1].ends, [None, None]);
        assert_eq!(runs[2].ends, [None, Some(1)]);
        // The cuts fall at x = -1 and 1 (screen 220 and 420, 100 px a unit) to within a
        // sixteenth of a step.
        let first_cut = runs[0].samples.last().expect("samples").screen.x;
        let second_cut = runs[2].samples[0].screen.x;
        assert!(
            (first_cut - 220.0).abs() <= 1.0 / 16.0 + 1e-3,
            "{first_cut}"
        );
        assert!(
            (second_cut - 420.0).abs() <= 1.0 / 16.0 + 1e-3,
            "{second_cut}"
        );
        // About one sample per pixel: 100 px seen on each side, 200 hidden.
        assert!(
            (100..=103).contains(&runs[0].samples.len()),
            "{}",
            runs[0].samples.len()
        );
        assert!(
            (200..=203).contains(&runs[1].samples.len()),
            "{}",
            runs[1].samples.len()
        );
    }

    #[test]
    fn a_point_on_its_own_faces_is_seen() {
        // A ray ending on a triangle it lies on is not blocked by that triangle.
        let positions = vec![
            Vec3::new(-1.0, -1.0, 0.0),
            Vec3::new(1.0, -1.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
        ];
        let accel = Accel::build(&positions, &[[0, 1, 2]]);
        let p = Vec3::new(0.0, 0.0, 0.0);
        assert!(clear(&accel, Vec3::new(0.3, 0.2, 10.0), p, [0, u32::MAX]));
        assert!(!clear(
            &accel,
            Vec3::new(0.0, 0.0, 10.0),
            Vec3::new(0.0, 0.0, -1.0),
            [u32::MAX; 2]
        ));
    }

    #[test]
    fn an_edge_behind_the_eye_is_not_drawn_and_one_through_it_is_cut() {
        let mut edges = edge();
        edges.points = vec![Vec3::new(0.0, 3.0, 20.0), Vec3::new(0.0, 3.0, 30.0)];
        assert!(seen(&edges).is_empty());
        // From in front of the eye to behind it: only the front part, ending inside the edge.
        edges.points = vec![Vec3::new(0.0, 3.0, 0.0), Vec3::new(0.0, 3.0, 20.0)];
        let r = seen(&edges);
        assert!(!r.is_empty() && r.iter().all(|r| r.visible));
        assert_eq!(r[0].ends[0], Some(0));
        assert_eq!(r.last().expect("a run").ends[1], None);
        assert!(r.iter().flat_map(|r| &r.samples).all(|s| s.depth > 0.0));
    }
}
