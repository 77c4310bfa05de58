//! Keyframe animation of node transforms and morph weights (glTF 2.0 §3.11).
//!
//! All animations of a scene play together on one clock; before the first key the first value
//! holds and after the last key the last value holds (no looping: the caller picks `t`).

use glam::Quat;

/// How values between two keys are found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interpolation {
    /// Hold the previous key's value.
    Step,
    /// Straight line between keys; spherical (slerp, shortest arc) for rotations.
    Linear,
    /// Cubic Hermite spline with per-key in/out tangents (values stored as
    /// `[in-tangent, value, out-tangent]` per key).
    CubicSpline,
}

/// Which node property a channel drives.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Property {
    /// Translation (3 floats).
    Translation,
    /// Rotation quaternion `x, y, z, w` (4 floats).
    Rotation,
    /// Scale (3 floats).
    Scale,
    /// Morph target weights (one float per target).
    Weights,
}

/// Key times and values of one channel.
#[derive(Debug, Clone, PartialEq)]
pub struct Sampler {
    /// Interpolation mode.
    pub interpolation: Interpolation,
    /// Strictly increasing key times in seconds.
    pub times: Vec<f32>,
    /// Flat values: `width` floats per key (three groups of `width` per key for CUBICSPLINE).
    pub values: Vec<f32>,
    /// Floats per element (3, 4, or the morph target count).
    pub width: usize,
}

/// One animated property of one node.
#[derive(Debug, Clone, PartialEq)]
pub struct Channel {
    /// Target node index.
    pub node: u32,
    /// Target property.
    pub property: Property,
    /// Keyframes.
    pub sampler: Sampler,
}

/// A named set of channels.
#[derive(Debug, Clone, PartialEq)]
pub struct Animation {
    /// Animation name (`animation_<index>` when the file gives none).
    pub name: String,
    /// The channels.
    pub channels: Vec<Channel>,
}

impl Animation {
    /// Time of the last key over all channels (0 for an empty animation).
    pub fn end_time(&self) -> f32 {
        self.channels
            .iter()
            .filter_map(|c| c.sampler.times.last().copied())
            .fold(0.0, f32::max)
    }
}

impl Sampler {
    /// The number of floats the sampler stores per key.
    fn stride(&self) -> usize {
        match self.interpolation {
            Interpolation::CubicSpline => 3 * self.width,
            _ => self.width,
        }
    }

    /// The key value (not a tangent) of key `k`.
    fn value(&self, k: usize) -> &[f32] {
        let start = k * self.stride()
            + match self.interpolation {
                Interpolation::CubicSpline => self.width,
                _ => 0,
            };
        &self.values[start..start + self.width]
    }

    /// Samples the channel at time `t` into `out` (`width` floats). `rotation` selects
    /// quaternion behaviour: slerp for LINEAR and renormalisation for CUBICSPLINE.
    /// Leaves `out` untouched when the sampler has no keys.
    pub fn sample(&self, t: f32, rotation: bool, out: &mut [f32]) {
        let n = self.times.len();
        let w = self.width;
        if n == 0 || out.len() < w || self.values.len() < n * self.stride() {
            return;
        }
        let out = &mut out[..w];
        if t <= self.times[0] || n == 1 {
            out.copy_from_slice(self.value(0));
            return;
        }
        if t >= self.times[n - 1] {
            out.copy_from_slice(self.value(n - 1));
            return;
        }
        // k is the last key at or before t; k + 1 exists because t < last time.
        let k = self.times.partition_point(|&x| x <= t) - 1;
        let (t0, t1) = (self.times[k], self.times[k + 1]);
        let dt = t1 - t0;
        let s = if dt > 0.0 { (t - t0) / dt } else { 0.0 };
        match self.interpolation {
            Interpolation::Step => out.copy_from_slice(self.value(k)),
            Interpolation::Linear => {
                let (a, b) = (self.value(k), self.value(k + 1));
                if rotation && w == 4 {
                    let q = slerp(quat(a), quat(b), s);
                    out.copy_from_slice(&q.to_array());
                } else {
                    for i in 0..w {
                        out[i] = a[i] + (b[i] - a[i]) * s;
                    }
                }
            }
            Interpolation::CubicSpline => {
                let stride = self.stride();
                let p0 = self.value(k);
                let out_tangent = &self.values[k * stride + 2 * w..k * stride + 3 * w];
                let p1 = self.value(k + 1);
                let in_tangent = &self.values[(k + 1) * stride..(k + 1) * stride + w];
                let (s2, s3) = (s * s, s * s * s);
                let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
                let h10 = s3 - 2.0 * s2 + s;
                let h01 = -2.0 * s3 + 3.0 * s2;
                let h11 = s3 - s2;
                for i in 0..w {
                    out[i] = h00 * p0[i]
                        + h10 * dt * out_tangent[i]
                        + h01 * p1[i]
                        + h11 * dt * in_tangent[i];
                }
                if rotation && w == 4 {
                    let q = quat(out).normalize();
                    out.copy_from_slice(&q.to_array());
                }
            }
        }
    }
}

fn quat(v: &[f32]) -> Quat {
    Quat::from_xyzw(v[0], v[1], v[2], v[3])
}

/// Spherical linear interpolation along the shorter arc (glTF requires the shortest path).
pub fn slerp(a: Quat, b: Quat, s: f32) -> Quat {
    let mut d = a.dot(b);
    let b = if d < 0.0 {
        d = -d;
        -b
    } else {
        b
    };
    if d > 0.9995 {
        // Nearly parallel: the sine below would lose precision; nlerp is exact enough.
        return (a + (b - a) * s).normalize();
    }
    let theta = d.acos();
    let sin = theta.sin();
    let wa = ((1.0 - s) * theta).sin() / sin;
    let wb = (s * theta).sin() / sin;
    (a * wa + b * wb).normalize()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sampler(
        interpolation: Interpolation,
        times: &[f32],
        values: &[f32],
        width: usize,
    ) -> Sampler {
        Sampler {
            interpolation,
            times: times.to_vec(),
            values: values.to_vec(),
            width,
        }
    }

    fn at(s: &Sampler, t: f32, rotation: bool) -> Vec<f32> {
        let mut out = vec![f32::NAN; s.width];
        s.sample(t, rotation, &mut out);
        out
    }

    fn close(a: &[f32], b: &[f32]) {
        assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(b) {
            assert!((x - y).abs() < 1e-5, "{a:?} != {b:?}");
        }
    }

    #[test]
    fn step_holds_previous_key() {
        let s = sampler(Interpolation::Step, &[0.0, 1.0, 2.0], &[1.0, 5.0, 9.0], 1);
        close(&at(&s, -1.0, false), &[1.0]);
        close(&at(&s, 0.99, false), &[1.0]);
        close(&at(&s, 1.0, false), &[5.0]);
        close(&at(&s, 1.5, false), &[5.0]);
        close(&at(&s, 7.0, false), &[9.0]);
    }

    #[test]
    fn linear_interpolates_and_clamps() {
        let s = sampler(
            Interpolation::Linear,
            &[1.0, 3.0],
            &[0.0, 0.0, 0.0, 4.0, -2.0, 8.0],
            3,
        );
        close(&at(&s, 0.0, false), &[0.0, 0.0, 0.0]);
        close(&at(&s, 1.5, false), &[1.0, -0.5, 2.0]);
        close(&at(&s, 2.0, false), &[2.0, -1.0, 4.0]);
        close(&at(&s, 9.0, false), &[4.0, -2.0, 8.0]);
    }

    #[test]
    fn linear_rotation_slerps_the_short_way() {
        // Identity -> 90 degrees about Z; halfway is 45 degrees: (0, 0, sin 22.5, cos 22.5).
        let h = std::f32::consts::FRAC_1_SQRT_2;
        let s = sampler(
            Interpolation::Linear,
            &[0.0, 1.0],
            &[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, h, h],
            4,
        );
        let half = 22.5f32.to_radians();
        close(&at(&s, 0.5, true), &[0.0, 0.0, half.sin(), half.cos()]);
        // A quarter of the way: 22.5 degrees about Z.
        let q = 11.25f32.to_radians();
        close(&at(&s, 0.25, true), &[0.0, 0.0, q.sin(), q.cos()]);
        // The second key given as -q must give the same rotations (shortest arc).
        let neg = sampler(
            Interpolation::Linear,
            &[0.0, 1.0],
            &[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, -h, -h],
            4,
        );
        close(&at(&neg, 0.5, true), &[0.0, 0.0, half.sin(), half.cos()]);
    }

    #[test]
    fn cubic_spline_hermite_values() {
        // Keys at t=0 (value 0, out-tangent 1) and t=2 (value 1, in-tangent 0), dt = 2.
        // At s = 0.5: h00=0.5, h10=0.125, h01=0.5, h11=-0.125
        // -> 0.5*0 + 0.125*2*1 + 0.5*1 + (-0.125)*2*0 = 0.75.
        let s = sampler(
            Interpolation::CubicSpline,
            &[0.0, 2.0],
            &[9.0, 0.0, 1.0, 0.0, 1.0, 9.0],
            1,
        );
        close(&at(&s, 1.0, false), &[0.75]);
        // s = 0.25: h00=0.84375, h10=0.140625, h01=0.15625, h11=-0.046875
        // -> 0.140625*2 + 0.15625 = 0.4375.
        close(&at(&s, 0.5, false), &[0.4375]);
        // Keys themselves and clamping read the value, never the tangents.
        close(&at(&s, 0.0, false), &[0.0]);
        close(&at(&s, 5.0, false), &[1.0]);
    }

    #[test]
    fn cubic_spline_rotation_is_normalised() {
        let s = sampler(
            Interpolation::CubicSpline,
            &[0.0, 1.0],
            &[
                0.0, 0.0, 0.0, 0.0, /* v0 */ 0.0, 0.0, 0.0, 1.0, /* out */ 0.0, 0.0, 0.0,
                0.0, /* in */ 0.0, 0.0, 0.0, 0.0, /* v1 */ 0.0, 0.0, 1.0, 0.0, 0.0, 0.0,
                0.0, 0.0,
            ],
            4,
        );
        // Zero tangents: halfway is (0,0,0.5,0.5) normalised = (0,0,h,h).
        let h = std::f32::consts::FRAC_1_SQRT_2;
        close(&at(&s, 0.5, true), &[0.0, 0.0, h, h]);
    }

    #[test]
    fn end_time_is_the_latest_key() {
        let a = Animation {
            name: "a".into(),
            channels: vec![
                Channel {
                    node: 0,
                    property: Property::Scale,
                    sampler: sampler(Interpolation::Step, &[0.0, 2.5], &[0.0; 6], 3),
                },
                Channel {
                    node: 0,
                    property: Property::Translation,
                    sampler: sampler(Interpolation::Step, &[1.0, 4.0], &[0.0; 6], 3),
                },
            ],
        };
        assert_eq!(a.end_time(), 4.0);
    }
}
