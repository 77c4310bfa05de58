//! (temporary)
use super::Stroke;
pub struct Group<'a> {
    pub name: &'a str,
    pub strokes: &'a [Stroke],
}
pub fn write(_w: u32, _h: u32, _g: &[Group]) -> String {
    String::new()
}
