//! Splitting work between processes: a frame range with a step (`A..B:STEP`), the I-th of N
//! equal contiguous slices of a list (`I/N`: a chunk of frames, a band of rows) and the pixel
//! window ([`Window`]) a band covers.
//!
//! Slices are computed from counts alone, so every process of a farm agrees on them without
//! talking to the others: slice `I` of `N` over `len` items is `[(I-1)*len/N, I*len/N)`.

use std::fmt;
use std::ops::Range;

use crate::render::Window;

/// Why a range or a slice was refused; the message says what to write instead.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum SplitError {
    #[error("`{0}`: write A..B or A..B:STEP with whole numbers")]
    RangeSyntax(String),
    #[error("`{0}`: write A..B with A <= B")]
    Backwards(String),
    #[error("`{0}`: the step must be at least 1")]
    ZeroStep(String),
    #[error("`{0}`: write I/N with whole numbers, 1 <= I <= N")]
    SliceSyntax(String),
    #[error("`{0}`: I counts from 1; write I/N with 1 <= I <= N")]
    SliceZero(String),
    #[error("`{text}`: {index} is past the last of {count}; write I/N with 1 <= I <= N")]
    SliceOver {
        text: String,
        index: u32,
        count: u32,
    },
}

/// Frames `first, first + step, ...` up to `last` inclusive. `first <= last`, `step >= 1`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct FrameRange {
    pub first: i64,
    pub last: i64,
    pub step: i64,
}

impl FrameRange {
    /// Every frame from `first` to `last`.
    pub fn new(first: i64, last: i64) -> FrameRange {
        FrameRange {
            first,
            last,
            step: 1,
        }
    }

    /// Reads `A..B` or `A..B:STEP`.
    pub fn parse(text: &str) -> Result<FrameRange, SplitError> {
        let syntax = || SplitError::RangeSyntax(text.to_string());
        let (range, step) = match text.split_once(':') {
            Some((r, s)) => (r, s.trim().parse::<i64>().map_err(|_| syntax())?),
            None => (text, 1),
        };
        let (a, b) = range.split_once("..").ok_or_else(syntax)?;
        let first = a.trim().parse::<i64>().map_err(|_| syntax())?;
        let last = b.trim().parse::<i64>().map_err(|_| syntax())?;
        if step < 1 {
            return Err(SplitError::ZeroStep(text.to_string()));
        }
        if first > last {
            return Err(SplitError::Backwards(text.to_string()));
        }
        Ok(FrameRange { first, last, step })
    }

    /// Whether the range is one [`FrameRange::parse`] would accept: `step >= 1`, `first <=
    /// last`. A range read from a file (a manifest's `sequence`) must be checked with it.
    pub fn is_valid(&self) -> bool {
        self.step >= 1 && self.first <= self.last
    }

    /// How many frames the range holds: at least 1 for a valid range, saturating at
    /// `u64::MAX` (all of `i64`), and 0 for an invalid one, so a range no check caught can
    /// neither divide by zero nor wrap to 2^64 frames.
    pub fn count(&self) -> u64 {
        if !self.is_valid() {
            return 0;
        }
        let span = (self.last as i128 - self.first as i128) / self.step as i128;
        u64::try_from(span + 1).unwrap_or(u64::MAX)
    }

    /// The `i`-th frame (`i < count()`).
    pub fn nth(&self, i: u64) -> i64 {
        (self.first as i128 + i as i128 * self.step as i128) as i64
    }

    /// The frames of `indices` (positions in the range).
    pub fn frames(&self, indices: Range<u64>) -> impl Iterator<Item = i64> + '_ {
        indices.map(|i| self.nth(i))
    }
}

impl fmt::Display for FrameRange {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}..{}", self.first, self.last)?;
        if self.step != 1 {
            write!(f, ":{}", self.step)?;
        }
        Ok(())
    }
}

/// The `index`-th (1-based) of `count` equal contiguous slices.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Slice {
    index: u32,
    count: u32,
}

impl Slice {
    /// Reads `I/N` with `1 <= I <= N`.
    pub fn parse(text: &str) -> Result<Slice, SplitError> {
        let syntax = || SplitError::SliceSyntax(text.to_string());
        let (i, n) = text.split_once('/').ok_or_else(syntax)?;
        let index = i.trim().parse::<u32>().map_err(|_| syntax())?;
        let count = n.trim().parse::<u32>().map_err(|_| syntax())?;
        if count == 0 {
            return Err(syntax());
        }
        if index == 0 {
            return Err(SplitError::SliceZero(text.to_string()));
        }
        if index > count {
            return Err(SplitError::SliceOver {
                text: text.to_string(),
                index,
                count,
            });
        }
        Ok(Slice { index, count })
    }

    pub fn index(&self) -> u32 {
        self.index
    }

    pub fn count(&self) -> u32 {
        self.count
    }

    /// The positions of this slice among `len` items.
    pub fn of(&self, len: u64) -> Range<u64> {
        let at = |k: u32| (k as u128 * len as u128 / self.count as u128) as u64;
        at(self.index - 1)..at(self.index)
    }

    /// The band of rows this slice picks from a `width x height` frame, or `None` when the
    /// frame has fewer rows than slices (a band would be empty).
    pub fn band(&self, width: u32, height: u32) -> Option<Window> {
        if self.count > height {
            return None;
        }
        let rows = self.of(height.into());
        Some(Window {
            x: 0,
            y: rows.start as u32,
            width,
            height: (rows.end - rows.start) as u32,
        })
    }
}

impl fmt::Display for Slice {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_with_and_without_a_step() {
        let r = FrameRange::parse("0..3").unwrap();
        assert_eq!(
            (r.count(), r.frames(0..4).collect::<Vec<_>>()),
            (4, vec![0, 1, 2, 3])
        );
        let r = FrameRange::parse("1..10:3").unwrap();
        assert_eq!(
            r.frames(0..r.count()).collect::<Vec<_>>(),
            vec![1, 4, 7, 10]
        );
        let r = FrameRange::parse("1..9:3").unwrap();
        assert_eq!(r.frames(0..r.count()).collect::<Vec<_>>(), vec![1, 4, 7]);
        assert_eq!(r.to_string(), "1..9:3");
        let r = FrameRange::parse("-2..-2").unwrap();
        assert_eq!((r.count(), r.nth(0)), (1, -2));
        assert_eq!(
            FrameRange::parse("0..9223372036854775807").unwrap().count(),
            1 << 63
        );
        let all = FrameRange::new(i64::MIN, i64::MAX);
        assert_eq!(all.count(), u64::MAX);
    }

    #[test]
    fn a_range_no_parse_checked_counts_no_frame() {
        let r = |first, last, step| FrameRange { first, last, step };
        for bad in [
            r(0, 10, 0),
            r(0, 10, -2),
            r(5, 1, 1),
            r(i64::MAX, i64::MIN, 1),
        ] {
            assert!(!bad.is_valid(), "{bad:?}");
            assert_eq!(bad.count(), 0, "{bad:?}");
        }
        assert!(r(3, 3, 7).is_valid() && r(3, 3, 7).count() == 1);
    }

    #[test]
    fn bad_ranges_say_what_to_write() {
        let e = |t: &str| FrameRange::parse(t).unwrap_err().to_string();
        assert_eq!(e("0..10:0"), "`0..10:0`: the step must be at least 1");
        assert_eq!(e("0..10:-2"), "`0..10:-2`: the step must be at least 1");
        assert_eq!(e("5..1"), "`5..1`: write A..B with A <= B");
        assert_eq!(e("5"), "`5`: write A..B or A..B:STEP with whole numbers");
        assert_eq!(
            e("a..b"),
            "`a..b`: write A..B or A..B:STEP with whole numbers"
        );
    }

    #[test]
    fn slices_cover_the_list_once_in_order() {
        let s = |t: &str| Slice::parse(t).unwrap();
        assert_eq!(s("1/2").of(4), 0..2);
        assert_eq!(s("2/2").of(4), 2..4);
        // 10 items in 4 slices: 2, 3, 2, 3.
        let parts: Vec<_> = (1..=4).map(|i| s(&format!("{i}/4")).of(10)).collect();
        assert_eq!(parts, vec![0..2, 2..5, 5..7, 7..10]);
        // More slices than items: some are empty.
        assert_eq!(s("1/3").of(2), 0..0);
        assert_eq!(s("3/3").of(2), 1..2);
        assert_eq!(s("3/4").to_string(), "3/4");
    }

    #[test]
    fn bad_slices_say_what_to_write() {
        let e = |t: &str| Slice::parse(t).unwrap_err().to_string();
        assert_eq!(
            e("0/4"),
            "`0/4`: I counts from 1; write I/N with 1 <= I <= N"
        );
        assert_eq!(
            e("5/4"),
            "`5/4`: 5 is past the last of 4; write I/N with 1 <= I <= N"
        );
        assert_eq!(e("1/0"), "`1/0`: write I/N with whole numbers, 1 <= I <= N");
        assert_eq!(e("x"), "`x`: write I/N with whole numbers, 1 <= I <= N");
    }

    #[test]
    fn bands_split_rows_and_overlaps_are_found() {
        let b = |i: u32| {
            Slice::parse(&format!("{i}/3"))
                .unwrap()
                .band(8, 10)
                .unwrap()
        };
        assert_eq!((b(1).y, b(1).height), (0, 3));
        assert_eq!((b(2).y, b(2).height), (3, 3));
        assert_eq!((b(3).y, b(3).height), (6, 4));
        assert_eq!(b(1).overlap(&b(2)), None);
        let wide = Window {
            x: 0,
            y: 2,
            width: 8,
            height: 2,
        };
        assert_eq!(
            b(1).overlap(&wide),
            Some(Window {
                x: 0,
                y: 2,
                width: 8,
                height: 1
            })
        );
        assert!(Slice::parse("3/3").unwrap().band(8, 2).is_none());
        assert!(b(3).inside(8, 10) && !b(3).inside(8, 9));
    }
}
