//! Cameras: definitions from the file, world-space cameras at a time, and a framing camera.

use glam::{Mat4, Vec3, Vec4};

use super::bounds::Bounds;

/// The projection of a camera (glTF 2.0 §3.10); angles in radians, distances in scene units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Projection {
    /// Pinhole camera.
    Perspective {
        /// Vertical field of view.
        yfov: f32,
        /// Width / height; `None` means "use the image's aspect ratio".
        aspect: Option<f32>,
        /// Near plane distance (> 0).
        znear: f32,
        /// Far plane distance (> znear); `None` means infinite.
        zfar: Option<f32>,
    },
    /// Parallel projection.
    Orthographic {
        /// Half the view width.
        xmag: f32,
        /// Half the view height.
        ymag: f32,
        /// Near plane distance (>= 0).
        znear: f32,
        /// Far plane distance (> znear).
        zfar: f32,
    },
}

/// A camera as the file defines it (placed in the world by the nodes that reference it).
#[derive(Debug, Clone, PartialEq)]
pub struct CameraDef {
    /// Camera name (`camera_<index>` when the file gives none).
    pub name: String,
    /// Its projection.
    pub projection: Projection,
}

/// A camera placed in the world at one time.
#[derive(Debug, Clone, PartialEq)]
pub struct Camera {
    /// The camera's name; a node-attached camera is also selectable by its node's name.
    pub name: String,
    /// The name of the node carrying the camera (empty for the framing camera).
    pub node: String,
    /// Rigid camera-to-world transform (scale removed): the camera looks down its local -Z
    /// with +Y up.
    pub world_from_camera: Mat4,
    /// Its projection.
    pub projection: Projection,
}

/// Which camera to render through.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum CameraSelect {
    /// The scene's first camera, or the framing camera when it has none.
    #[default]
    Default,
    /// The n-th camera instance in scene order.
    Index(usize),
    /// A camera by camera name or by the name of its node.
    Name(String),
}

/// Which camera a render goes through: one of the scene's, or a look-at camera of its own.
#[derive(Clone, Debug, PartialEq)]
pub enum CameraChoice {
    /// A camera of the scene (or the framing camera).
    Scene(CameraSelect),
    /// A look-at camera; `fov` is vertical, in degrees.
    LookAt {
        /// Eye position.
        position: Vec3,
        /// The point looked at.
        look_at: Vec3,
        /// Up direction.
        up: Vec3,
        /// Vertical field of view in degrees.
        fov: f32,
    },
}

/// Vertical field of view of the framing camera (40 degrees, a short tele: little distortion).
const FRAMING_YFOV: f32 = 0.698_131_7;

impl Camera {
    /// A perspective camera looking at the bounding sphere of `bounds` from a 3/4 view
    /// (35 degrees to the right of the front (+Z) and 25 degrees above), at a distance where the
    /// whole sphere fits in the frame for the given `aspect` (width / height) with a 5% margin.
    /// Empty bounds frame the unit sphere at the origin.
    pub fn framing(bounds: &Bounds, aspect: f32) -> Camera {
        let (center, radius) = bounds.sphere();
        let aspect = if aspect.is_finite() && aspect > 0.0 {
            aspect
        } else {
            1.0
        };
        let tan_half_y = (FRAMING_YFOV * 0.5).tan();
        // The narrower of the two half-angles limits the fit.
        let half = (tan_half_y.min(tan_half_y * aspect)).atan();
        let distance = 1.05 * radius / half.sin();
        let (az, el) = (35f32.to_radians(), 25f32.to_radians());
        let dir = Vec3::new(az.sin() * el.cos(), el.sin(), az.cos() * el.cos());
        let eye = center + distance * dir;
        // Camera frame: -Z towards the centre, +Y as close to world up as possible.
        let z = dir;
        let x = Vec3::Y.cross(z).normalize();
        let y = z.cross(x);
        let world_from_camera =
            Mat4::from_cols(x.extend(0.0), y.extend(0.0), z.extend(0.0), eye.extend(1.0));
        Camera {
            name: "framing".into(),
            node: String::new(),
            world_from_camera,
            projection: Projection::Perspective {
                yfov: FRAMING_YFOV,
                aspect: Some(aspect),
                znear: (distance - radius).max(radius * 1e-3) * 0.5,
                zfar: Some(distance + 2.0 * radius),
            },
        }
    }

    /// A perspective camera at `position` looking at `target`, vertical field of view in
    /// degrees.
    pub fn look_at(position: Vec3, target: Vec3, up: Vec3, fov: f32) -> Camera {
        let z = (position - target).normalize_or(Vec3::Z);
        let x = up.cross(z).normalize_or(Vec3::X);
        let y = z.cross(x);
        Camera {
            name: "recipe".into(),
            node: String::new(),
            world_from_camera: Mat4::from_cols(
                x.extend(0.0),
                y.extend(0.0),
                z.extend(0.0),
                position.extend(1.0),
            ),
            projection: Projection::Perspective {
                yfov: fov.to_radians(),
                aspect: None,
                znear: 0.01,
                zfar: None,
            },
        }
    }

    /// The world-space eye position.
    pub fn position(&self) -> Vec3 {
        self.world_from_camera.w_axis.truncate()
    }

    /// The world-space viewing direction (the camera's -Z), unit length.
    pub fn forward(&self) -> Vec3 {
        (-self.world_from_camera.z_axis.truncate()).normalize()
    }
}

/// Removes scale and shear from a node's world matrix so the camera frame is orthonormal
/// (glTF says camera nodes should be rigid; scaled ones still get a usable camera).
pub(crate) fn rigid(m: Mat4) -> Mat4 {
    let x = m.x_axis.truncate();
    let y = m.y_axis.truncate();
    let z = x.cross(y).normalize_or(Vec3::Z);
    let y = z.cross(x).normalize_or(Vec3::Y);
    let x = y.cross(z);
    Mat4::from_cols(
        x.extend(0.0),
        y.extend(0.0),
        z.extend(0.0),
        Vec4::new(m.w_axis.x, m.w_axis.y, m.w_axis.z, 1.0),
    )
}
