//! Joining the visible pieces of edges into long strokes, after Freestyle's chaining by
//! straightness: pieces join through the welded points they share, and where more than two
//! meet the chain goes on along the piece that turns least on screen.
//!
//! At a junction a chain goes on only through a mutual best: the piece it turns least onto
//! must itself turn least back onto the piece it came from, among the pieces still free. So a
//! T junction's bar is one chain whichever piece a chain starts from, and its stem stops there.

use glam::Vec2;

/// A visible part of an edge, as seen on screen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Piece {
    /// The welded point at each end (`Edges::points` index), `None` where the piece ends
    /// inside its edge (visibility changes there).
    pub ends: [Option<u32>; 2],
    /// The ends on screen (raster pixels), to choose the straightest way on at a junction.
    pub from: Vec2,
    pub to: Vec2,
}

/// One end of one piece at a shared point.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
struct Incidence {
    point: u32,
    piece: u32,
    /// 0 for `from`, 1 for `to`.
    end: u8,
}

/// Which pieces meet at each point: incidences sorted by point, so a point's are a run.
struct Junctions {
    incidences: Vec<Incidence>,
    /// Per piece end: the start and end of its point's run (empty for a `None` end).
    runs: Vec<[(u32, u32); 2]>,
}

impl Junctions {
    fn new(pieces: &[Piece]) -> Junctions {
        let mut incidences: Vec<Incidence> = pieces
            .iter()
            .enumerate()
            .flat_map(|(i, p)| {
                (0..2u8).filter_map(move |end| {
                    p.ends[end as usize].map(|point| Incidence {
                        point,
                        piece: i as u32,
                        end,
                    })
                })
            })
            .collect();
        incidences.sort_unstable();
        let mut runs = vec![[(0, 0); 2]; pieces.len()];
        let mut i = 0;
        while i < incidences.len() {
            let mut j = i + 1;
            while j < incidences.len() && incidences[j].point == incidences[i].point {
                j += 1;
            }
            for inc in &incidences[i..j] {
                runs[inc.piece as usize][inc.end as usize] = (i as u32, j as u32);
            }
            i = j;
        }
        Junctions { incidences, runs }
    }

    /// The incidences at the point of a piece's end.
    fn at(&self, piece: u32, end: u8) -> &[Incidence] {
        let (a, b) = self.runs[piece as usize][end as usize];
        &self.incidences[a as usize..b as usize]
    }

    /// How many piece ends meet at this end's point (0 for a `None` end).
    fn degree(&self, piece: u32, end: u8) -> usize {
        self.at(piece, end).len()
    }
}

/// The unit screen direction leaving a piece through `end`'s opposite end, i.e. walking the
/// piece starting at `end`.
fn leaving(p: &Piece, end: u8) -> Vec2 {
    let d = if end == 0 {
        p.to - p.from
    } else {
        p.from - p.to
    };
    d.normalize_or_zero()
}

/// Chains: each an ordered list of (piece index, reversed) whose consecutive pieces share an
/// end. A reversed piece is walked from `to` to `from`.
pub fn chain(pieces: &[Piece]) -> Vec<Vec<(u32, bool)>> {
    let junctions = Junctions::new(pieces);
    let mut used = vec![false; pieces.len()];
    let mut chains = Vec::new();
    // Free ends (no point, or a point of degree 1) first, then junctions, then what is left
    // (closed loops), so an open polyline starts at one of its ends.
    let end_rank = |piece: u32, end: u8| match junctions.degree(piece, end) {
        0 | 1 => 0,
        2 => 2,
        _ => 1,
    };
    let mut starts: Vec<(u8, u32, u8)> = (0..pieces.len() as u32)
        .map(|i| {
            let (r0, r1) = (end_rank(i, 0), end_rank(i, 1));
            if r1 < r0 {
                (r1, i, 1)
            } else {
                (r0, i, 0)
            }
        })
        .collect();
    starts.sort_unstable();
    for (_, piece, end) in starts {
        if used[piece as usize] {
            continue;
        }
        used[piece as usize] = true;
        let first = (piece, end == 1);
        let ahead = walk(pieces, &junctions, &mut used, first);
        let behind = walk(pieces, &junctions, &mut used, (piece, end == 0));
        let mut c: Vec<(u32, bool)> = behind.into_iter().rev().map(|(p, r)| (p, !r)).collect();
        c.push(first);
        c.extend(ahead);
        chains.push(c);
    }
    chains
}

/// The pieces after `start` (already used), walking on from its far end until no piece
/// joins; marks them used.
fn walk(
    pieces: &[Piece],
    junctions: &Junctions,
    used: &mut [bool],
    start: (u32, bool),
) -> Vec<(u32, bool)> {
    let mut out = Vec::new();
    let (mut piece, mut reversed) = start;
    loop {
        let exit = if reversed { 0 } else { 1 };
        let Some(next) = next_piece(pieces, junctions, used, piece, exit) else {
            break;
        };
        used[next.piece as usize] = true;
        piece = next.piece;
        reversed = next.end == 1;
        out.push((piece, reversed));
    }
    out
}

/// The piece to go on with from `piece` leaving through `exit`: the only other one at a point
/// of degree 2, the mutual straightest at a junction.
fn next_piece(
    pieces: &[Piece],
    junctions: &Junctions,
    used: &[bool],
    piece: u32,
    exit: u8,
) -> Option<Incidence> {
    let here = junctions.at(piece, exit);
    let arriving = Incidence {
        point: here.first()?.point,
        piece,
        end: exit,
    };
    let free = |inc: &&Incidence| **inc != arriving && !used[inc.piece as usize];
    let best = straightest(pieces, here, arriving, free)?;
    if here.len() <= 2 {
        return Some(best);
    }
    // From `best`, turning back: the candidates are the free pieces and the one we came by.
    let back = straightest(pieces, here, best, |inc: &&Incidence| {
        **inc != best && (**inc == arriving || !used[inc.piece as usize])
    })?;
    (back == arriving).then_some(best)
}

/// Among the incidences passing `keep`, the one turning least from arriving through `from`
/// (ties to the first in point order).
fn straightest(
    pieces: &[Piece],
    here: &[Incidence],
    from: Incidence,
    keep: impl Fn(&&Incidence) -> bool,
) -> Option<Incidence> {
    // Arriving through `from`'s end is leaving `from` from its other end, turned around.
    let heading = -leaving(&pieces[from.piece as usize], from.end);
    let mut best: Option<(f32, Incidence)> = None;
    for inc in here.iter().filter(keep) {
        let straightness = heading.dot(leaving(&pieces[inc.piece as usize], inc.end));
        if best.is_none_or(|(s, _)| straightness > s) {
            best = Some((straightness, *inc));
        }
    }
    best.map(|(_, inc)| inc)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn piece(a: Option<u32>, b: Option<u32>, from: (f32, f32), to: (f32, f32)) -> Piece {
        Piece {
            ends: [a, b],
            from: Vec2::new(from.0, from.1),
            to: Vec2::new(to.0, to.1),
        }
    }

    /// Points on screen by index, for pieces between welded points.
    fn between(at: &[(f32, f32)], a: u32, b: u32) -> Piece {
        piece(Some(a), Some(b), at[a as usize], at[b as usize])
    }

    /// Consecutive pieces of a chain share their ends.
    fn assert_joined(pieces: &[Piece], c: &[(u32, bool)]) {
        let end = |(i, r): (u32, bool), last: bool| pieces[i as usize].ends[usize::from(r != last)];
        for w in c.windows(2) {
            assert_eq!(end(w[0], true), end(w[1], false), "{c:?}");
            assert!(end(w[0], true).is_some());
        }
    }

    #[test]
    fn closed_square_is_one_chain() {
        let at = [(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0)];
        let pieces: Vec<Piece> = (0..4).map(|i| between(&at, i, (i + 1) % 4)).collect();
        let chains = chain(&pieces);
        assert_eq!(
            chains,
            vec![vec![(0, false), (1, false), (2, false), (3, false)]]
        );
    }

    #[test]
    fn shuffled_polyline_is_one_chain_in_order() {
        // The polyline 0-1-2-3-4 as pieces given out of order, some backwards.
        let at = [
            (0.0, 0.0),
            (5.0, 1.0),
            (10.0, 0.0),
            (15.0, 2.0),
            (20.0, 0.0),
        ];
        let pieces = vec![
            between(&at, 3, 2),
            between(&at, 0, 1),
            between(&at, 4, 3),
            between(&at, 1, 2),
        ];
        let chains = chain(&pieces);
        assert_eq!(chains.len(), 1);
        let c = &chains[0];
        assert_joined(&pieces, c);
        // It starts at a free end: either 0 -> 4 or 4 -> 0.
        let forward = vec![(1, false), (3, false), (0, true), (2, true)];
        let backward = vec![(2, false), (0, false), (3, true), (1, true)];
        assert!(*c == forward || *c == backward, "{c:?}");
        assert_eq!(*c, forward, "the lowest free end starts it");
    }

    #[test]
    fn t_junction_keeps_the_bar_straight() {
        // Bar L(0) - J(1) - R(2), stem J - S(3); every start order gives the same chains.
        let at = [(0.0, 0.0), (10.0, 0.0), (20.0, 0.0), (10.0, 10.0)];
        let bar_left = between(&at, 0, 1);
        let bar_right = between(&at, 1, 2);
        let stem = between(&at, 3, 1);
        let orders = [
            [bar_left, bar_right, stem],
            [stem, bar_left, bar_right],
            [bar_right, stem, bar_left],
        ];
        for pieces in orders {
            let chains = chain(&pieces);
            assert_eq!(chains.len(), 2, "{chains:?}");
            let bar: Vec<&Vec<(u32, bool)>> = chains.iter().filter(|c| c.len() == 2).collect();
            assert_eq!(bar.len(), 1, "{chains:?}");
            assert_joined(&pieces, bar[0]);
            let stem_index = pieces.iter().position(|p| *p == stem).unwrap_or(0) as u32;
            assert!(bar[0].iter().all(|&(i, _)| i != stem_index));
        }
    }

    #[test]
    fn cross_junction_gives_two_straight_chains() {
        let at = [
            (0.0, 0.0),
            (10.0, 0.0),
            (20.0, 0.0),
            (10.0, -10.0),
            (10.0, 10.0),
        ];
        let pieces = vec![
            between(&at, 3, 1),
            between(&at, 0, 1),
            between(&at, 1, 4),
            between(&at, 1, 2),
        ];
        let chains = chain(&pieces);
        assert_eq!(
            chains,
            vec![vec![(0, false), (2, false)], vec![(1, false), (3, false)]]
        );
    }

    #[test]
    fn pieces_without_points_stand_alone() {
        let pieces = vec![
            piece(None, None, (0.0, 0.0), (1.0, 0.0)),
            piece(None, Some(7), (2.0, 0.0), (3.0, 0.0)),
            piece(Some(7), None, (3.0, 0.0), (4.0, 0.0)),
            piece(Some(9), None, (5.0, 0.0), (6.0, 0.0)),
        ];
        let chains = chain(&pieces);
        assert_eq!(
            chains,
            vec![
                vec![(0, false)],
                vec![(1, false), (2, false)],
                vec![(3, false)]
            ]
        );
        assert!(chain(&[]).is_empty());
    }

    #[test]
    fn long_loop_does_not_overflow() {
        let n = 100_000u32;
        let at = |i: u32| {
            let a = std::f32::consts::TAU * i as f32 / n as f32;
            (1000.0 * a.cos(), 1000.0 * a.sin())
        };
        // Every other piece backwards, and huge point ids, to be sure nothing is sized by them.
        let pieces: Vec<Piece> = (0..n)
            .map(|i| {
                let (a, b) = (u32::MAX - i, u32::MAX - (i + 1) % n);
                let (pa, pb) = (at(i), at((i + 1) % n));
                if i % 2 == 0 {
                    piece(Some(a), Some(b), pa, pb)
                } else {
                    piece(Some(b), Some(a), pb, pa)
                }
            })
            .collect();
        let chains = chain(&pieces);
        assert_eq!(chains.len(), 1);
        assert_eq!(chains[0].len(), n as usize);
        assert_joined(&pieces, &chains[0]);
        assert_eq!(chain(&pieces), chains, "deterministic");
    }
}
