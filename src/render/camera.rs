//! Camera rays with ray differentials (Igehy 1999): every ray carries how its origin and unit
//! direction change per pixel in x and y, so hits know their pixel footprint.

use glam::{Mat4, Vec2, Vec3};

use crate::scene::{Camera, Projection};
use crate::trace::Ray;

/// A ray and its per-pixel differentials. `dir` is unit length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RayDiff {
    pub origin: Vec3,
    pub dir: Vec3,
    pub dodx: Vec3,
    pub dody: Vec3,
    pub dddx: Vec3,
    pub dddy: Vec3,
}

impl RayDiff {
    /// The ray displaced by `(ox, oy)` pixels, to first order (outline probes).
    pub fn shifted(&self, ox: f32, oy: f32) -> (Vec3, Vec3) {
        let o = self.origin + self.dodx * ox + self.dody * oy;
        let d = (self.dir + self.dddx * ox + self.dddy * oy).normalize_or(self.dir);
        (o, d)
    }
}

/// A camera set up for one image size: raster `(x, y)` (y down, pixel centres at `+0.5`) to
/// world rays.
#[derive(Clone, Debug, PartialEq)]
pub struct RasterCamera {
    pub eye: Vec3,
    pub right: Vec3,
    pub up: Vec3,
    pub forward: Vec3,
    /// Half extents of the image plane: tangents of the half angles (perspective) or world
    /// half sizes (orthographic).
    pub half: (f32, f32),
    pub orthographic: bool,
    pub width: u32,
    pub height: u32,
    pub world_to_camera: Mat4,
    /// Near and far clipping distances along the view axis (`znear`, `zfar`; infinite far
    /// for a perspective camera without `zfar`).
    pub clip: (f32, f32),
}

impl RasterCamera {
    /// Sets `camera` up for a `width x height` image (square pixels; the image size is never
    /// changed by the camera). The frame the file's camera defines fits inside the image:
    /// without a file aspect ratio (`aspectRatio` absent), `yfov` / `ymag` spans the image
    /// height and the width follows the image; with one (`aspectRatio`, or `xmag` for an
    /// orthographic camera), the wider of the two fits: nothing the file frames is cut off,
    /// and an image of the file's own aspect shows exactly the file's frame.
    pub fn new(camera: &Camera, width: u32, height: u32) -> RasterCamera {
        let m = camera.world_from_camera;
        let image = width as f32 / height.max(1) as f32;
        // The file's frame (x, y) inside the image: the image's own width unless the file's
        // is wider (written so that an image of the file's aspect takes the first branch
        // exactly, with no rounding of x / image).
        let fit = |x: f32, y: f32| {
            if x > y * image {
                (x, x / image)
            } else {
                (y * image, y)
            }
        };
        let (half, orthographic, clip) = match camera.projection {
            Projection::Perspective {
                yfov,
                aspect,
                znear,
                zfar,
            } => {
                let t = (0.5 * yfov).tan();
                let half = match aspect {
                    Some(a) => fit(t * a, t),
                    None => (t * image, t),
                };
                (half, false, (znear, zfar.unwrap_or(f32::INFINITY)))
            }
            Projection::Orthographic {
                xmag,
                ymag,
                znear,
                zfar,
            } => (fit(xmag.abs(), ymag.abs()), true, (znear, zfar)),
        };
        RasterCamera {
            eye: m.w_axis.truncate(),
            right: m.x_axis.truncate().normalize_or(Vec3::X),
            up: m.y_axis.truncate().normalize_or(Vec3::Y),
            forward: camera.forward(),
            half,
            orthographic,
            width,
            height,
            world_to_camera: m.inverse(),
            clip,
        }
    }

    /// The traced segment of a camera ray: the part between the near and far planes.
    pub fn clipped(&self, origin: Vec3, dir: Vec3) -> Ray {
        // Distances are along the view axis; a ray's parameter is along its own direction.
        let cos = dir.dot(self.forward);
        let (near, far) = if self.orthographic || cos >= 1.0 {
            self.clip
        } else if cos > 0.0 {
            (self.clip.0 / cos, self.clip.1 / cos)
        } else {
            (f32::INFINITY, f32::INFINITY)
        };
        Ray {
            origin,
            dir,
            tmin: near,
            tmax: far,
        }
    }

    /// The ray through raster position `(x, y)`.
    pub fn ray(&self, x: f32, y: f32) -> RayDiff {
        let (w, h) = (self.width as f32, self.height as f32);
        let sx = 2.0 * x / w - 1.0;
        let sy = 1.0 - 2.0 * y / h;
        let dx = self.right * (2.0 * self.half.0 / w);
        let dy = -self.up * (2.0 * self.half.1 / h);
        if self.orthographic {
            RayDiff {
                origin: self.eye + self.right * (sx * self.half.0) + self.up * (sy * self.half.1),
                dir: self.forward,
                dodx: dx,
                dody: dy,
                dddx: Vec3::ZERO,
                dddy: Vec3::ZERO,
            }
        } else {
            let d = self.forward + self.right * (sx * self.half.0) + self.up * (sy * self.half.1);
            let len = d.length();
            let dir = d / len;
            // d(d/|d|) = (dd - dir (dir . dd)) / |d|
            let unit = |dd: Vec3| (dd - dir * dir.dot(dd)) / len;
            RayDiff {
                origin: self.eye,
                dir,
                dodx: Vec3::ZERO,
                dody: Vec3::ZERO,
                dddx: unit(dx),
                dddy: unit(dy),
            }
        }
    }
}

/// The other way: world points to raster positions, for the lines drawn before shading.
impl RasterCamera {
    /// Raster position (y down) and view depth of world point `p`; `None` in front of the
    /// near plane or behind the eye.
    pub fn project(&self, p: Vec3) -> Option<(Vec2, f32)> {
        let c = self.world_to_camera.transform_point3(p);
        let depth = -c.z;
        if !depth.is_finite() || depth <= self.clip.0 {
            return None;
        }
        let (x, y) = if self.orthographic {
            (c.x / self.half.0, c.y / self.half.1)
        } else {
            (c.x / (depth * self.half.0), c.y / (depth * self.half.1))
        };
        let (w, h) = (self.width as f32, self.height as f32);
        let raster = Vec2::new(0.5 * (x + 1.0) * w, 0.5 * (1.0 - y) * h);
        raster.is_finite().then_some((raster, depth))
    }

    /// View depth of world point `p` (along the view axis).
    pub fn depth(&self, p: Vec3) -> f32 {
        -self.world_to_camera.transform_point3(p).z
    }

    /// World size of one pixel at view depth `depth`.
    pub fn pixel(&self, depth: f32) -> f32 {
        let span = 2.0 * self.half.1 / self.height.max(1) as f32;
        if self.orthographic {
            span
        } else {
            span * depth
        }
    }

    /// Where the camera ray that ends at `p` starts: the eye, or for an orthographic camera
    /// the image plane.
    pub fn origin_towards(&self, p: Vec3) -> Vec3 {
        if self.orthographic {
            let behind = (p - self.eye).dot(self.forward);
            p - self.forward * behind
        } else {
            self.eye
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn camera(projection: Projection) -> Camera {
        Camera {
            name: "c".into(),
            node: String::new(),
            world_from_camera: Mat4::IDENTITY,
            projection,
        }
    }

    fn perspective(aspect: Option<f32>) -> Camera {
        camera(Projection::Perspective {
            yfov: std::f32::consts::FRAC_PI_2,
            aspect,
            znear: 0.5,
            zfar: None,
        })
    }

    #[test]
    fn the_files_frame_fits_inside_the_image() {
        // yfov 90°: tan(45°) = 1. No file aspect: height spans yfov, width follows the image.
        assert_eq!(
            RasterCamera::new(&perspective(None), 200, 100).half,
            (2.0, 1.0)
        );
        // File aspect 2 on a square image: the file's width (2) fits, the height grows to 2.
        assert_eq!(
            RasterCamera::new(&perspective(Some(2.0)), 100, 100).half,
            (2.0, 2.0)
        );
        // File aspect 2 on a 4:1 image: the height spans yfov, more is seen at the sides.
        assert_eq!(
            RasterCamera::new(&perspective(Some(2.0)), 400, 100).half,
            (4.0, 1.0)
        );
        // The file's own aspect: exactly the file's frame.
        assert_eq!(
            RasterCamera::new(&perspective(Some(2.0)), 200, 100).half,
            (2.0, 1.0)
        );
        // Orthographic xmag 3, ymag 1 on a square image: 3 x 3.
        let ortho = camera(Projection::Orthographic {
            xmag: 3.0,
            ymag: 1.0,
            znear: 0.0,
            zfar: 10.0,
        });
        assert_eq!(RasterCamera::new(&ortho, 64, 64).half, (3.0, 3.0));
    }

    #[test]
    fn projecting_a_point_on_a_camera_ray_gives_its_raster_position() {
        let turned = Mat4::from_rotation_translation(
            glam::Quat::from_rotation_y(0.4) * glam::Quat::from_rotation_x(-0.2),
            Vec3::new(1.0, 2.0, 3.0),
        );
        let ortho = Projection::Orthographic {
            xmag: 2.0,
            ymag: 1.5,
            znear: 0.0,
            zfar: 100.0,
        };
        for projection in [perspective(None).projection, ortho] {
            let c = RasterCamera::new(
                &Camera {
                    world_from_camera: turned,
                    ..camera(projection)
                },
                160,
                90,
            );
            for (x, y) in [(0.5, 0.5), (80.0, 45.0), (151.25, 12.75)] {
                let r = c.ray(x, y);
                let (p, depth) = c.project(r.origin + r.dir * 7.0).expect("in front");
                assert!((p - Vec2::new(x, y)).length() < 1e-3, "{p} for ({x}, {y})");
                assert!((depth - c.depth(r.origin + r.dir * 7.0)).abs() < 1e-6);
            }
        }
        // Behind the eye: no position.
        let c = RasterCamera::new(&perspective(None), 100, 100);
        assert_eq!(c.project(Vec3::new(0.0, 0.0, 1.0)), None);
        // One pixel at depth 2 of a 90-degree, 100-pixel-high view: 2 * 2 / 100.
        assert!((c.pixel(2.0) - 0.04).abs() < 1e-7);
    }

    #[test]
    fn camera_rays_start_at_the_near_plane_along_the_view_axis() {
        let c = RasterCamera::new(&perspective(None), 100, 100);
        assert_eq!(c.clip, (0.5, f32::INFINITY));
        // Straight ahead the ray parameter is the distance; at 60° off axis it is 0.5 / cos.
        let ahead = c.clipped(Vec3::ZERO, Vec3::NEG_Z);
        assert_eq!((ahead.tmin, ahead.tmax), (0.5, f32::INFINITY));
        let (s, co) = 60f32.to_radians().sin_cos();
        let side = c.clipped(Vec3::ZERO, Vec3::new(s, 0.0, -co));
        assert!((side.tmin - 1.0).abs() < 1e-5, "{}", side.tmin);
    }
}
