//! The painting that runs by itself: with the clock on, the time shown follows the wall
//! clock. The scene's animation (the recipe's frame range) is one day, which lasts `day`
//! seconds of wall time (a real day by default): the harbour goes from noon to sunset, a
//! flower opens, and the keyed sun follows, all from the recipe's own animation time.

use std::time::Duration;

/// The length of a day when none is given: the wall clock's own.
pub const REAL_DAY: f64 = 86_400.0;
/// The smallest move of the time (in frames) worth a new render.
pub const STEP: f32 = 0.01;
/// How often the clock looks at the time.
pub const TICK: Duration = Duration::from_millis(40);

/// The animation the page may scrub: inclusive frame range and frames per second.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Timing {
    pub first: f32,
    pub last: f32,
    pub fps: f32,
}

/// The frame at `now` (seconds since the epoch, UTC): how far `now` is into its day of
/// `day` seconds, as that far into the frame range.
pub fn frame_at(now: f64, day: f64, t: Timing) -> f32 {
    let phase = now.rem_euclid(day) / day;
    t.first + (f64::from(t.last - t.first) * phase) as f32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_range_spans_one_day_from_midnight() {
        let t = Timing {
            first: 0.0,
            last: 48.0,
            fps: 24.0,
        };
        assert_eq!(frame_at(0.0, REAL_DAY, t), 0.0);
        assert_eq!(frame_at(REAL_DAY / 2.0, REAL_DAY, t), 24.0);
        assert_eq!(
            frame_at(10.0 * REAL_DAY + 0.75 * REAL_DAY, REAL_DAY, t),
            36.0
        );
        assert_eq!(frame_at(125.0, 60.0, t), 4.0);
    }
}
