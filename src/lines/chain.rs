//! (temporary)
use glam::Vec2;
pub struct Piece {
    pub ends: [Option<u32>; 2],
    pub from: Vec2,
    pub to: Vec2,
}
pub fn chain(pieces: &[Piece]) -> Vec<Vec<(u32, bool)>> {
    (0..pieces.len() as u32).map(|i| vec![(i, false)]).collect()
}
