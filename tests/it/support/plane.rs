//! Box means of a grey plane in constant time per box: a summed-area table.

/// Sums of a `w` x `h` plane (row-major) over every box, from a table with a zero first row
/// and column.
pub struct SummedArea {
    w: usize,
    sat: Vec<f64>,
}

impl SummedArea {
    pub fn new(plane: &[f32], w: usize, h: usize) -> SummedArea {
        let mut sat = vec![0f64; (w + 1) * (h + 1)];
        for y in 0..h {
            let mut row = 0f64;
            for x in 0..w {
                row += f64::from(plane[y * w + x]);
                sat[(y + 1) * (w + 1) + x + 1] = sat[y * (w + 1) + x + 1] + row;
            }
        }
        SummedArea { w, sat }
    }

    /// The mean over columns `x0..x1` and rows `y0..y1` (0 for an empty box).
    pub fn mean(&self, x0: usize, y0: usize, x1: usize, y1: usize) -> f64 {
        let at = |x: usize, y: usize| self.sat[y * (self.w + 1) + x];
        let sum = at(x1, y1) - at(x0, y1) - at(x1, y0) + at(x0, y0);
        sum / ((x1 - x0) * (y1 - y0)).max(1) as f64
    }
}
