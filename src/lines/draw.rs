//! A frame's lines, drawn once before shading: the union of what every `strokes(...)` node
//! asks for is extracted and ray cast once per lens, then each style chains, weights and
//! draws its own share.

use std::collections::BTreeMap;

use glam::{Vec2, Vec3};
use rayon::prelude::*;

use super::chain::{chain, Piece};
use super::edges::{Edges, Mesh, Topology};
use super::raster::{self, Brush, Coverage};
use super::style::{Sample, Scales, Style};
use super::visibility::{runs, Lens, Run};
use super::{Kind, KindSet, Stroke};
use crate::math::value2;
use crate::trace::Accel;

/// What the frame's styles drew: per style, its coverage and its strokes (for the SVG).
pub struct Drawing {
    pub coverage: Vec<Coverage>,
    pub strokes: Vec<Vec<Stroke>>,
}

/// The view-independent part of a frame's lines: one topology per crease angle asked for.
pub struct Lines<'m> {
    mesh: Mesh<'m>,
    styles: Vec<Style>,
    topologies: Vec<(f32, Topology)>,
}

/// Light at a world point with a surface normal, 0 dark .. 1 lit.
pub type LightFn<'a> = dyn Fn(Vec3, Vec3) -> f32 + Sync + 'a;

impl<'m> Lines<'m> {
    pub fn new(mesh: Mesh<'m>, styles: &[Style]) -> Lines<'m> {
        let mut angles: Vec<f32> = styles.iter().map(|s| s.crease_angle).collect();
        angles.sort_by(f32::total_cmp);
        angles.dedup();
        let topologies = angles
            .into_iter()
            .map(|a| {
                let intersect = styles
                    .iter()
                    .any(|s| s.crease_angle == a && s.kinds.contains(Kind::Intersection));
                (a, Topology::new(&mesh, a, intersect))
            })
            .collect();
        Lines {
            mesh,
            styles: styles.to_vec(),
            topologies,
        }
    }

    /// Every style's strokes as seen through `lens`, drawn into `width x height` coverage.
    pub fn draw(
        &self,
        lens: &dyn Lens,
        accel: &Accel,
        (width, height): (u32, u32),
        scales: Scales,
        light: &LightFn,
    ) -> Drawing {
        let image = Vec2::new(width as f32, height as f32);
        let seen: Vec<Seen> = self
            .topologies
            .iter()
            .map(|(angle, topology)| {
                let want = self
                    .styles
                    .iter()
                    .filter(|s| s.crease_angle == *angle)
                    .fold(KindSet::default(), |k, s| k.union(s.kinds));
                Seen::new(
                    &self.mesh,
                    topology.edges(&lens.viewer(), want),
                    lens,
                    accel,
                    image,
                )
            })
            .collect();
        let strokes: Vec<Vec<Stroke>> = self
            .styles
            .iter()
            .map(|style| {
                let at = self
                    .topologies
                    .iter()
                    .position(|(a, _)| *a == style.crease_angle)
                    .expect("a topology per crease angle");
                seen[at].strokes(style, scales, light)
            })
            .collect();
        let coverage = self
            .styles
            .iter()
            .zip(&strokes)
            .map(|(style, strokes)| {
                let mut cov = Coverage::new(width, height);
                raster::draw(&mut cov, strokes, &Grain::of(style));
                cov
            })
            .collect();
        Drawing { coverage, strokes }
    }
}

/// One extraction's edges, each once whatever kinds it has, cut into visible and hidden runs.
struct Seen {
    runs: Vec<Run>,
    /// Per run: the kinds of its edge.
    kinds: Vec<KindSet>,
}

impl Seen {
    fn new(mesh: &Mesh, edges: Edges, lens: &dyn Lens, accel: &Accel, image: Vec2) -> Seen {
        // An edge that is a crease and a silhouette is drawn once, by any style wanting either.
        let mut first: BTreeMap<(u32, u32), u32> = BTreeMap::new();
        let mut kind_of = vec![KindSet::default(); edges.edges.len()];
        for (i, e) in edges.edges.iter().enumerate() {
            let f = *first
                .entry((e.a.min(e.b), e.a.max(e.b)))
                .or_insert(i as u32);
            kind_of[f as usize].insert(e.kind);
        }
        let pick: Vec<u32> = first.into_values().collect();
        let runs = runs(mesh, &edges, &pick, lens, accel, image);
        let kinds = runs.iter().map(|r| kind_of[r.edge as usize]).collect();
        Seen { runs, kinds }
    }

    /// The strokes `style` draws from these runs: its kinds and visibility, chained.
    fn strokes(&self, style: &Style, scales: Scales, light: &LightFn) -> Vec<Stroke> {
        let mine: Vec<&Run> = self
            .runs
            .iter()
            .zip(&self.kinds)
            .filter(|(r, k)| r.visible != style.hidden && k.iter().any(|k| style.kinds.contains(k)))
            .map(|(r, _)| r)
            .filter(|r| !r.samples.is_empty())
            .collect();
        let pieces: Vec<Piece> = mine
            .iter()
            .map(|r| Piece {
                ends: r.ends,
                from: r.samples[0].screen,
                to: r.samples[r.samples.len() - 1].screen,
            })
            .collect();
        let chains = chain(&pieces);
        chains
            .par_iter()
            .flat_map_iter(|c| {
                let mut samples = joined(&mine, c);
                if style.by_light != 0.0 {
                    for s in &mut samples {
                        s.light = light(s.world, s.normal);
                    }
                }
                (0..style.passes.max(1))
                    .map(move |pass| style.stroke(&samples, pass, scales))
                    .collect::<Vec<_>>()
            })
            .collect()
    }
}

/// A chain's samples end to end, each joint once.
fn joined(runs: &[&Run], chain: &[(u32, bool)]) -> Vec<Sample> {
    let mut out: Vec<Sample> = Vec::new();
    for &(piece, reversed) in chain {
        let s = &runs[piece as usize].samples;
        for k in 0..s.len() {
            let sample = &s[if reversed { s.len() - 1 - k } else { k }];
            if out.last().is_some_and(|l| l.world == sample.world) {
                continue;
            }
            out.push(*sample);
        }
    }
    out
}

/// A dry brush: streaks along the stroke (slow along, quick across) that break the ink.
struct Grain {
    amount: f32,
    seed: u32,
}

impl Grain {
    fn of(style: &Style) -> Grain {
        Grain {
            amount: style.grain.clamp(0.0, 1.0),
            seed: style.seed,
        }
    }
}

impl Brush for Grain {
    fn ink(&self, s: f32, v: f32) -> f32 {
        if self.amount == 0.0 {
            return 1.0;
        }
        let streak = value2(Vec2::new(s / 24.0, (v + 1.0) * 3.0), self.seed);
        let bristle = ((streak - 0.5) * 4.0 + 0.5).clamp(0.0, 1.0);
        1.0 - self.amount * (1.0 - bristle)
    }
}
