//! A rectangle of a frame's pixels: what one render call fills (the whole frame, or one band
//! of it when the work is split between processes).

use std::fmt;

/// A rectangle of pixels of a frame, `(x, y)` its top-left corner, row 0 at the top.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Window {
    pub x: u32,
    pub y: u32,
    pub width: u32,
    pub height: u32,
}

impl Window {
    /// The whole of a `width x height` frame.
    pub fn full(width: u32, height: u32) -> Window {
        Window {
            x: 0,
            y: 0,
            width,
            height,
        }
    }

    pub fn area(&self) -> u64 {
        u64::from(self.width) * u64::from(self.height)
    }

    /// The rectangle both windows cover, if any.
    pub fn overlap(&self, o: &Window) -> Option<Window> {
        let x = self.x.max(o.x);
        let y = self.y.max(o.y);
        let x1 = (self.x + self.width).min(o.x + o.width);
        let y1 = (self.y + self.height).min(o.y + o.height);
        (x < x1 && y < y1).then(|| Window {
            x,
            y,
            width: x1 - x,
            height: y1 - y,
        })
    }

    /// Whether the window lies inside a `width x height` frame.
    pub fn inside(&self, width: u32, height: u32) -> bool {
        u64::from(self.x) + u64::from(self.width) <= u64::from(width)
            && u64::from(self.y) + u64::from(self.height) <= u64::from(height)
    }
}

impl fmt::Display for Window {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "columns {}..{}, rows {}..{}",
            self.x,
            self.x + self.width,
            self.y,
            self.y + self.height
        )
    }
}
