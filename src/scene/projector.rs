//! Projector cameras: named cameras fixed in the scene that throw an image onto whatever they
//! see (the camera projection of the time-lapse paintings, seed 001), independent of the
//! render camera, and the proxy mesh a depth image seen through one of them makes.
//!
//! Conventions are the render camera's (`[camera]`): the projector looks down its -Z with +Y
//! up, `fov` is the vertical field of view, and uv has a bottom-left origin, so a projector
//! placed where the render camera is maps an image made from that view pixel for pixel.

use std::path::PathBuf;
use std::sync::Arc;

use glam::{Mat4, Vec2, Vec3};

use super::mesh::Primitive;

/// A projector: where it is, where it looks, and its frustum.
#[derive(Debug, Clone, PartialEq)]
pub struct Projector {
    pub name: String,
    /// World-space eye.
    pub position: Vec3,
    /// World to projector space (looking down -Z, +Y up).
    pub world_to_projector: Mat4,
    /// `tan(vertical fov / 2)`.
    pub tan_v: f32,
    /// Width over height; `None`: the aspect of the image projected.
    pub aspect: Option<f32>,
    /// What the projector saw when its paintings were made (`depth = "..."`): a hit the map
    /// disagrees with is not given the texel in front of it.
    pub depth: Option<Arc<DepthMap>>,
}

/// The projectors of a recipe and the file they come from (for errors naming it).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Projectors {
    pub recipe: PathBuf,
    pub list: Vec<Projector>,
}

impl Projectors {
    pub fn find(&self, name: &str) -> Option<&Projector> {
        self.list.iter().find(|p| p.name == name)
    }
}

impl Projector {
    /// A projector at `position` looking at `target`; `fov` vertical, in degrees. Errors say
    /// which value is wrong.
    pub fn look_at(
        name: &str,
        position: Vec3,
        target: Vec3,
        up: Vec3,
        fov: f32,
        aspect: Option<f32>,
    ) -> Result<Projector, String> {
        if !(fov > 0.0 && fov < 180.0) {
            return Err(format!(
                "`fov` is {fov}, but must be between 0 and 180 degrees"
            ));
        }
        if aspect.is_some_and(|a| !(a > 0.0 && a.is_finite())) {
            return Err("`aspect` must be a positive number (width / height)".into());
        }
        let z = position - target;
        if z.length_squared() == 0.0 || !z.is_finite() || !position.is_finite() {
            return Err("`look_at` must differ from `position`".into());
        }
        let z = z.normalize();
        let x = up.cross(z);
        if x.length_squared() < 1e-12 {
            return Err("`up` is parallel to the viewing direction".into());
        }
        let x = x.normalize();
        let y = z.cross(x);
        let world_from = Mat4::from_cols(
            x.extend(0.0),
            y.extend(0.0),
            z.extend(0.0),
            position.extend(1.0),
        );
        Ok(Projector {
            name: name.to_string(),
            position,
            world_to_projector: world_from.inverse(),
            tan_v: (fov.to_radians() * 0.5).tan(),
            aspect,
            depth: None,
        })
    }

    /// `(tan(hfov / 2), tan(vfov / 2))` for an image of aspect `image_aspect` (used when the
    /// projector has none of its own).
    pub fn tangents(&self, image_aspect: f32) -> (f32, f32) {
        (self.tan_v * self.aspect.unwrap_or(image_aspect), self.tan_v)
    }

    /// The world point the projector sees at `uv` (bottom-left origin, pixel centres inside
    /// [0, 1]) at `depth` along its viewing axis.
    pub fn unproject(&self, uv: Vec2, depth: f32, image_aspect: f32) -> Vec3 {
        let (tan_h, tan_v) = self.tangents(image_aspect);
        let local = Vec3::new(
            (2.0 * uv.x - 1.0) * tan_h * depth,
            (2.0 * uv.y - 1.0) * tan_v * depth,
            -depth,
        );
        self.world_to_projector.inverse().transform_point3(local)
    }
}

/// How a depth image becomes distances: grey 1 (white) is `near`, grey 0 is `far`, along the
/// projector's viewing axis; a triangle whose corners' greys differ by more than
/// `discontinuity` spans a depth jump (an object's edge) and is left out.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DepthRange {
    pub near: f32,
    pub far: f32,
    pub discontinuity: f32,
}

/// What a projector saw when its paintings were made: the distance along its axis behind each
/// texel of a depth image (row 0 = the top row), so a lookup can tell a texel painted on this
/// surface from one painted on a neighbour the geometry has since moved off, or that the proxy
/// does not match (the ghosts of issue 39: a mast's strip left on the houses, the houses'
/// colours on the mast, contour fragments inside the hill).
#[derive(Debug, Clone, PartialEq)]
pub struct DepthMap {
    pub width: usize,
    pub height: usize,
    pub depths: Vec<f32>,
    /// The slack of a comparison, a fraction of the hit's distance.
    pub tolerance: f32,
    /// The slack every comparison has besides: half a grey step of an 8-bit image.
    pub quantum: f32,
}

/// How far (in texels of the depth map) a lookup looks for a texel that agrees with the hit.
pub const FALLBACK_RADIUS: i64 = 8;

impl DepthMap {
    /// The map of a grey depth image read as a depth mesh reads it (white `near`, black
    /// `far`). `None` when the sizes disagree, the image is empty or a grey is not finite.
    pub fn from_greys(
        greys: &[f32],
        width: usize,
        height: usize,
        range: DepthRange,
        tolerance: f32,
    ) -> Option<DepthMap> {
        if width == 0 || height == 0 || greys.len() != width * height {
            return None;
        }
        if !greys.iter().all(|g| g.is_finite()) {
            return None;
        }
        let depths = greys
            .iter()
            .map(|g| range.far + (range.near - range.far) * g)
            .collect();
        Some(DepthMap {
            width,
            height,
            depths,
            tolerance,
            quantum: (range.far - range.near).abs() / 510.0,
        })
    }

    fn at(&self, col: i64, row: i64) -> f32 {
        let c = col.clamp(0, self.width as i64 - 1) as usize;
        let r = row.clamp(0, self.height as i64 - 1) as usize;
        self.depths[r * self.width + c]
    }

    fn slack(&self, distance: f32) -> f32 {
        self.tolerance * distance + self.quantum
    }

    /// The uv a hit at projector uv `uv` (bottom-left origin), `distance` along the axis,
    /// should be painted from: `uv` itself when the texels around it (those of the 2 x 2 a
    /// bilinear lookup gives weight) span that distance within the slack; else the centre of the nearest
    /// texel within [`FALLBACK_RADIUS`] whose depth agrees (nearest by ring, then by
    /// distance, then row-major: deterministic); else `None`, and the caller falls back to
    /// the surface's own colour. A NaN distance or uv agrees with nothing.
    pub fn consistent(&self, uv: Vec2, distance: f32) -> Option<Vec2> {
        if !(uv.is_finite() && distance.is_finite()) {
            return None;
        }
        let x = uv.x * self.width as f32 - 0.5;
        let y = (1.0 - uv.y) * self.height as f32 - 0.5;
        let (c0, r0) = (x.floor() as i64, y.floor() as i64);
        let (fx, fy) = (x - c0 as f32, y - r0 as f32);
        // Only the texels the bilinear lookup gives weight (at a texel's centre, that one).
        let cols = [(c0, fx < 0.99), (c0 + 1, fx > 0.01)];
        let rows = [(r0, fy < 0.99), (r0 + 1, fy > 0.01)];
        let (mut lo, mut hi) = (f32::MAX, f32::MIN);
        for &(r, _) in rows.iter().filter(|r| r.1) {
            for &(c, _) in cols.iter().filter(|c| c.1) {
                let d = self.at(c, r);
                (lo, hi) = (lo.min(d), hi.max(d));
            }
        }
        let slack = self.slack(distance);
        if distance >= lo - slack && distance <= hi + slack {
            return Some(uv);
        }
        let (cx, cy) = (x.round() as i64, y.round() as i64);
        for ring in 1..=FALLBACK_RADIUS {
            let mut best: Option<(i64, i64, i64)> = None;
            for r in cy - ring..=cy + ring {
                for c in cx - ring..=cx + ring {
                    let on_ring = (r - cy).abs() == ring || (c - cx).abs() == ring;
                    let inside =
                        (0..self.width as i64).contains(&c) && (0..self.height as i64).contains(&r);
                    if !on_ring || !inside || (self.at(c, r) - distance).abs() > slack {
                        continue;
                    }
                    let d2 = (c - cx).pow(2) + (r - cy).pow(2);
                    if best.is_none_or(|b| d2 < b.0) {
                        best = Some((d2, c, r));
                    }
                }
            }
            if let Some((_, c, r)) = best {
                return Some(Vec2::new(
                    (c as f32 + 0.5) / self.width as f32,
                    1.0 - (r as f32 + 0.5) / self.height as f32,
                ));
            }
        }
        None
    }
}

/// The proxy mesh of a `width` x `height` grey depth image `greys` (row 0 = the top row)
/// seen through `projector`: one vertex per pixel centre, unprojected to its depth, with the
/// pixel's projector uv as its uv (so the image a projector throws and the mesh's own uv
/// agree), triangles facing the projector, smooth normals. `None` when the sizes disagree, a
/// side has fewer than 2 pixels or a grey is not finite.
pub fn depth_mesh(
    greys: &[f32],
    width: usize,
    height: usize,
    projector: &Projector,
    range: DepthRange,
) -> Option<Primitive> {
    if width < 2 || height < 2 || greys.len() != width * height {
        return None;
    }
    if !greys.iter().all(|g| g.is_finite()) {
        return None;
    }
    let aspect = width as f32 / height as f32;
    let mut positions = Vec::with_capacity(greys.len());
    let mut uv = Vec::with_capacity(greys.len());
    for row in 0..height {
        for col in 0..width {
            let at = Vec2::new(
                (col as f32 + 0.5) / width as f32,
                1.0 - (row as f32 + 0.5) / height as f32,
            );
            let g = greys[row * width + col];
            let depth = range.far + (range.near - range.far) * g;
            positions.push(projector.unproject(at, depth, aspect));
            uv.push(at);
        }
    }
    let mut triangles = Vec::with_capacity((width - 1) * (height - 1) * 2);
    let w = width as u32;
    for row in 0..height as u32 - 1 {
        for col in 0..w - 1 {
            // a b on the upper row, c d below it: counter-clockwise seen from the projector.
            let (a, b) = (row * w + col, row * w + col + 1);
            let (c, d) = (a + w, b + w);
            for t in [[a, c, d], [a, d, b]] {
                let g = t.map(|i| greys[i as usize]);
                let spread = g[0].max(g[1]).max(g[2]) - g[0].min(g[1]).min(g[2]);
                if spread <= range.discontinuity {
                    triangles.push(t);
                }
            }
        }
    }
    let normals = Primitive::smooth_normals(&positions, &triangles);
    Some(Primitive {
        positions,
        normals: Some(normals),
        uv0: Some(uv),
        triangles,
        ..Default::default()
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn straight_down_z() -> Projector {
        // At (0, 0, 5) looking at the origin: projector space is world shifted by -5 in z.
        Projector::look_at(
            "p",
            Vec3::new(0.0, 0.0, 5.0),
            Vec3::ZERO,
            Vec3::Y,
            90.0,
            None,
        )
        .unwrap()
    }

    #[test]
    fn a_projector_looks_down_its_minus_z() {
        let p = straight_down_z();
        let local = p
            .world_to_projector
            .transform_point3(Vec3::new(1.0, 2.0, 0.0));
        assert!(
            (local - Vec3::new(1.0, 2.0, -5.0)).length() < 1e-6,
            "{local}"
        );
        // fov 90: tan(45) = 1; with aspect 2 the horizontal tangent is 2.
        assert!((p.tangents(2.0).0 - 2.0).abs() < 1e-6);
        assert!((p.tangents(2.0).1 - 1.0).abs() < 1e-6);
    }

    #[test]
    fn unproject_inverts_the_view() {
        let p = straight_down_z();
        // uv (0.75, 0.25) is ndc (0.5, -0.5); at depth 4 with tangents (1, 1):
        // local (2, -2, -4) -> world (2, -2, 1).
        let w = p.unproject(Vec2::new(0.75, 0.25), 4.0, 1.0);
        assert!((w - Vec3::new(2.0, -2.0, 1.0)).length() < 1e-5, "{w}");
    }

    #[test]
    fn bad_projectors_say_what_is_wrong() {
        let bad = |fov, aspect, at: Vec3| {
            Projector::look_at("p", Vec3::Z, at, Vec3::Y, fov, aspect).unwrap_err()
        };
        assert!(bad(0.0, None, Vec3::ZERO).contains("fov"));
        assert!(bad(40.0, Some(-1.0), Vec3::ZERO).contains("aspect"));
        assert!(bad(40.0, None, Vec3::Z).contains("look_at"));
        assert!(bad(40.0, None, Vec3::new(0.0, 5.0, 1.0)).contains("up"));
    }

    #[test]
    fn a_depth_image_becomes_a_mesh_through_the_projector() {
        let p = straight_down_z();
        // 2 x 2 image; rows from the top: [1, 1], [0.5, 0] (white near = 1, black far = 3).
        let greys = [1.0, 1.0, 0.5, 0.0];
        let range = DepthRange {
            near: 1.0,
            far: 3.0,
            discontinuity: 1.0,
        };
        let m = depth_mesh(&greys, 2, 2, &p, range).unwrap();
        // Pixel centres: uv (0.25, 0.75), (0.75, 0.75), (0.25, 0.25), (0.75, 0.25) -> ndc
        // (+-0.5, +-0.5); square image, tangents (1, 1). Depths 1, 1, 2, 3.
        // local = (ndc.x * d, ndc.y * d, -d), world z = 5 - d.
        let want = [
            Vec3::new(-0.5, 0.5, 4.0),
            Vec3::new(0.5, 0.5, 4.0),
            Vec3::new(-1.0, -1.0, 3.0),
            Vec3::new(1.5, -1.5, 2.0),
        ];
        for (got, want) in m.positions.iter().zip(want) {
            assert!((*got - want).length() < 1e-5, "{got} vs {want}");
        }
        assert_eq!(m.triangles, vec![[0, 2, 3], [0, 3, 1]]);
        assert_eq!(m.uv0.as_ref().unwrap()[3], Vec2::new(0.75, 0.25));
        // Both triangles face the projector (+Z here).
        for t in &m.triangles {
            let [a, b, c] = t.map(|i| m.positions[i as usize]);
            assert!((b - a).cross(c - a).z > 0.0, "{t:?}");
        }
    }

    #[test]
    fn triangles_across_a_depth_jump_are_left_out() {
        let p = straight_down_z();
        let greys = [1.0, 1.0, 0.5, 0.0];
        let range = DepthRange {
            near: 1.0,
            far: 3.0,
            discontinuity: 0.6,
        };
        // [0, 2, 3] spans greys 1 .. 0 (1.0 > 0.6): out; [0, 3, 1] spans 1 .. 0 as well.
        let m = depth_mesh(&greys, 2, 2, &p, range).unwrap();
        assert!(m.triangles.is_empty(), "{:?}", m.triangles);
        let flat = depth_mesh(&[0.5, 0.5, 0.4, 0.5], 2, 2, &p, range).unwrap();
        assert_eq!(flat.triangles.len(), 2);
        assert!(depth_mesh(&[0.5; 3], 3, 1, &p, range).is_none());
    }

    /// A 4 x 1 map: a mast at distance 2 in column 1, houses at 10 elsewhere.
    fn mast() -> DepthMap {
        let range = DepthRange {
            near: 2.0,
            far: 10.0,
            discontinuity: 0.0,
        };
        DepthMap::from_greys(&[0.0, 1.0, 0.0, 0.0], 4, 1, range, 0.05).unwrap()
    }

    #[test]
    fn a_hit_the_depth_map_agrees_with_keeps_its_uv() {
        let m = mast();
        assert_eq!(m.depths, vec![10.0, 2.0, 10.0, 10.0]);
        // Column 3's centre, at the houses' distance: its own texel.
        let uv = Vec2::new(0.875, 0.5);
        assert_eq!(m.consistent(uv, 10.0), Some(uv));
        // Within the slack: 5 % of 10.5 plus half an 8-bit step of 8 (0.0157) = 0.54.
        assert_eq!(m.consistent(uv, 10.5), Some(uv));
        // Between the mast's and a house's texel both distances are the painting's.
        let edge = Vec2::new(0.5, 0.5);
        assert_eq!(m.consistent(edge, 2.0), Some(edge));
        assert_eq!(m.consistent(edge, 10.0), Some(edge));
    }

    #[test]
    fn a_hit_the_map_disagrees_with_takes_the_nearest_texel_that_agrees() {
        let m = mast();
        // The mast moved over column 3: its own texel shows a house; column 1 (two away) is
        // the nearest texel painted at distance 2, at uv 0.375.
        assert_eq!(
            m.consistent(Vec2::new(0.875, 0.5), 2.0),
            Some(Vec2::new(0.375, 0.5))
        );
        // A house where the mast was painted: the nearest house texel, column 0 (a tie with
        // column 2 goes to the first in row-major order).
        assert_eq!(
            m.consistent(Vec2::new(0.375, 0.5), 10.0),
            Some(Vec2::new(0.125, 0.5))
        );
        // Nothing at distance 5 anywhere: the caller falls back to its own colour.
        assert_eq!(m.consistent(Vec2::new(0.375, 0.5), 5.0), None);
        assert_eq!(m.consistent(Vec2::NAN, 2.0), None);
        assert!(DepthMap::from_greys(
            &[f32::NAN],
            1,
            1,
            DepthRange {
                near: 1.0,
                far: 2.0,
                discontinuity: 0.0,
            },
            0.05
        )
        .is_none());
    }
}
