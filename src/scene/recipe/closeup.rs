//! `[camera] frame = "closeup"`: the camera of a flower painting. The scene's last pose (the
//! open flower at the end of its animation) fills the frame and is cropped by it.
//!
//! The eye keeps its direction from `look_at` and moves along it to the distance where the
//! last pose, seen from the recipe's `position`, spans `fill` times the frame across its
//! narrower side (`fill = 1.3`: 30 % of it falls outside the frame). Every key of a
//! `camera.position` track moves to the same distance from `look_at`, so an orbit stays an
//! orbit, only closer. The distance is found by bisection on the projected extent, which
//! shrinks as the eye backs away.

use glam::Vec3;

use crate::scene::{CameraChoice, Scene};

use super::target::{CameraProperty, Target, Track};

/// The default overflow: the flower spans 1.3 frames across its narrower side.
pub const DEFAULT_FILL: f32 = 1.3;

/// The range of `fill` a recipe may give.
pub const FILL_RANGE: std::ops::RangeInclusive<f32> = 0.2..=10.0;

/// Moves the look-at `camera` and the `camera.position` keys of `tracks` to the close-up
/// distance of the scene's last pose, for a frame `aspect` (width / height) wide. A camera
/// that is not a look-at camera, or a scene without geometry, is left as it is.
pub fn apply(
    scene: &Scene,
    camera: &mut CameraChoice,
    tracks: &mut [Track],
    fill: f32,
    aspect: f32,
) {
    let CameraChoice::LookAt {
        position,
        look_at,
        up,
        fov,
    } = camera
    else {
        return;
    };
    let points = scene.frame(scene.duration()).positions;
    let Some(d) = distance(&points, *position, *look_at, *up, *fov, fill, aspect) else {
        return;
    };
    let target = *look_at;
    let place = |p: Vec3| target + (p - target).normalize_or(Vec3::Z) * d;
    *position = place(*position);
    for t in tracks
        .iter_mut()
        .filter(|t| t.target == Target::Camera(CameraProperty::Position))
    {
        let width = t.sampler.width;
        for key in t.sampler.values.chunks_exact_mut(width.max(1)) {
            if key.len() == 3 {
                let p = place(Vec3::new(key[0], key[1], key[2]));
                key.copy_from_slice(&p.to_array());
            }
        }
    }
}

/// The eye distance from `look_at` at which `points` span `fill` frames across the frame's
/// narrower side, seen from `position`'s direction; `None` without points.
pub fn distance(
    points: &[Vec3],
    position: Vec3,
    look_at: Vec3,
    up: Vec3,
    fov: f32,
    fill: f32,
    aspect: f32,
) -> Option<f32> {
    if points.is_empty() {
        return None;
    }
    let z = (position - look_at).normalize_or(Vec3::Z);
    let x = up.cross(z).normalize_or(Vec3::X);
    let y = z.cross(x);
    let tan = (0.5 * fov.to_radians()).tan();
    let reach = points
        .iter()
        .map(|p| (*p - look_at).length())
        .fold(0.0f32, f32::max)
        .max(1e-3);
    // The span in frames at eye distance `d`; a point at or behind the eye spans everything.
    let span = |d: f32| -> f32 {
        let (mut lo, mut hi) = (glam::Vec2::splat(f32::MAX), glam::Vec2::splat(f32::MIN));
        for p in points {
            let q = *p - look_at;
            let depth = d - q.dot(z);
            if depth <= 1e-4 * reach {
                return f32::INFINITY;
            }
            let s = glam::Vec2::new(q.dot(x), q.dot(y)) / (depth * tan);
            lo = lo.min(s);
            hi = hi.max(s);
        }
        let extent = hi - lo;
        (extent.x / (2.0 * aspect)).min(extent.y / 2.0)
    };
    // Close enough to the points the span is unbounded, far enough it is tiny.
    let (mut near, mut far) = (0.0f32, reach * (2.0 + 4.0 / (fill * tan)));
    for _ in 0..48 {
        let mid = 0.5 * (near + far);
        if span(mid) > fill {
            near = mid;
        } else {
            far = mid;
        }
    }
    Some(far)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The square `[-1, 1]²` across the view at `look_at`, seen straight on through a 90
    /// degree lens (`tan = 1`): at distance `d` it spans `1 / d` frames, so `fill` frames at
    /// `d = 1 / fill`.
    #[test]
    fn the_distance_makes_the_points_span_fill_frames() {
        let square = [
            Vec3::new(-1.0, -1.0, 0.0),
            Vec3::new(1.0, -1.0, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::new(-1.0, 1.0, 0.0),
        ];
        let at = |fill: f32, aspect: f32| {
            distance(
                &square,
                Vec3::Z * 7.0,
                Vec3::ZERO,
                Vec3::Y,
                90.0,
                fill,
                aspect,
            )
            .unwrap()
        };
        assert!((at(1.0, 1.0) - 1.0).abs() < 1e-4, "{}", at(1.0, 1.0));
        assert!((at(2.0, 1.0) - 0.5).abs() < 1e-4);
        assert!((at(0.5, 1.0) - 2.0).abs() < 1e-4);
        // A frame twice as wide as high: the narrower side is the width / 2 = the height, so
        // the square spans 1 frame across the height at d = 1, but only half of the wide frame;
        // the narrower fit (the width) decides: d = 1/2.
        assert!((at(1.0, 2.0) - 0.5).abs() < 1e-4, "{}", at(1.0, 2.0));
        assert_eq!(
            distance(&[], Vec3::Z, Vec3::ZERO, Vec3::Y, 40.0, 1.3, 1.0),
            None
        );
    }
}
