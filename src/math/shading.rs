//! The lighting terms behind the ray-traced shading services: Maya's surface luminance
//! (NODES.md §11) and the specular terms (NODES.md §13). The renderer evaluates them per light
//! at a hit; the `luminance` and `specular` nodes document them and read the results through
//! the shading context.

use super::color::lum_maya;
use glam::Vec3;

/// Specular term used as a Barycentric parameter (NODES.md §13).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SpecularModel {
    Phong,
    BlinnPhong,
    /// Blinn (1977) Trowbridge-Reitz distribution; `exponent` is Maya's eccentricity.
    Blinn,
}

/// One light as seen from the shaded point, for [`surface_luminance`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IncidentLight {
    /// Colour × intensity × distance falloff, before shadowing (Maya `preShadowIntensity`).
    pub intensity: Vec3,
    /// Unit direction from the point to the light (ignored by purely ambient lights).
    pub to_light: Vec3,
    /// Fraction of the light blocked, in [0, 1] (Maya `lightShadowFraction`).
    pub shadow: f32,
    /// Contributes regardless of direction (Maya `lightAmbient`).
    pub ambient: bool,
    /// Contributes `max(0, N·L)` (Maya `lightDiffuse`).
    pub diffuse: bool,
}

/// NODES.md §11: `lumMaya(Σ [ambient]·I + [diffuse]·I·max(0, N·L))`, with `I` the intensity
/// times `1 − shadow` when `shadows` is true. `n` is the face-forwarded unit shading normal.
pub fn surface_luminance(
    lights: impl IntoIterator<Item = IncidentLight>,
    n: Vec3,
    shadows: bool,
) -> f32 {
    let e: Vec3 = lights
        .into_iter()
        .map(|l| {
            let i = if shadows {
                l.intensity * (1.0 - l.shadow)
            } else {
                l.intensity
            };
            let ambient = if l.ambient { 1.0 } else { 0.0 };
            let diffuse = if l.diffuse {
                n.dot(l.to_light).max(0.0)
            } else {
                0.0
            };
            i * (ambient + diffuse)
        })
        .sum();
    lum_maya(e)
}

/// Phong: `max(0, R·V)^n` with `R = 2(N·L)N − L`; 0 when `N·L <= 0`.
pub fn phong(n: Vec3, l: Vec3, v: Vec3, exponent: f32) -> f32 {
    let nl = n.dot(l);
    if nl <= 0.0 {
        return 0.0;
    }
    let r = 2.0 * nl * n - l;
    r.dot(v).max(0.0).powf(exponent)
}

/// The unit half vector, `None` when `L` and `V` are opposite.
fn half(l: Vec3, v: Vec3) -> Option<Vec3> {
    (l + v).try_normalize()
}

/// Blinn–Phong: `max(0, N·H)^n` with `H = normalize(L + V)`; 0 when `N·L <= 0`.
pub fn blinn_phong(n: Vec3, l: Vec3, v: Vec3, exponent: f32) -> f32 {
    match half(l, v) {
        Some(h) if n.dot(l) > 0.0 => n.dot(h).max(0.0).powf(exponent),
        _ => 0.0,
    }
}

/// Blinn (1977) Trowbridge–Reitz distribution `D(N·H) = (c² / ((N·H)²(c² − 1) + 1))²`.
pub fn blinn77(n_dot_h: f32, eccentricity: f32) -> f32 {
    let c2 = eccentricity * eccentricity;
    let d = c2 / (n_dot_h * n_dot_h * (c2 - 1.0) + 1.0);
    d * d
}

/// Maya Blinn as a parameter: [`blinn77`] at `N·H`; 0 when `N·L <= 0`.
pub fn blinn(n: Vec3, l: Vec3, v: Vec3, eccentricity: f32) -> f32 {
    match half(l, v) {
        Some(h) if n.dot(l) > 0.0 => blinn77(n.dot(h).max(0.0), eccentricity),
        _ => 0.0,
    }
}

/// The term of `model` for one light; `exponent` is the eccentricity for [`SpecularModel::Blinn`]
/// (as the shading context's `specular` service receives it).
pub fn specular_term(model: SpecularModel, n: Vec3, l: Vec3, v: Vec3, exponent: f32) -> f32 {
    match model {
        SpecularModel::Phong => phong(n, l, v, exponent),
        SpecularModel::BlinnPhong => blinn_phong(n, l, v, exponent),
        SpecularModel::Blinn => blinn(n, l, v, exponent),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[track_caller]
    fn close(actual: f32, expected: f32, tol: f32) {
        assert!(
            (actual - expected).abs() <= tol,
            "expected {expected}, got {actual}"
        );
    }

    /// A directional light at `N·L = cos` for `N = +Z`.
    fn directional(rgb: Vec3, cos: f32, shadow: f32) -> IncidentLight {
        IncidentLight {
            intensity: rgb,
            to_light: Vec3::new((1.0 - cos * cos).max(0.0).sqrt(), 0.0, cos),
            shadow,
            ambient: false,
            diffuse: true,
        }
    }

    const N: Vec3 = Vec3::Z;

    #[test]
    fn surface_luminance_vectors() {
        let lum = |ls: &[IncidentLight], s| surface_luminance(ls.iter().copied(), N, s);
        close(lum(&[directional(Vec3::ONE, 0.5, 0.0)], true), 0.5, 1e-6);
        close(lum(&[directional(Vec3::X, 0.5, 0.0)], true), 0.15, 1e-6);
        close(lum(&[directional(Vec3::ONE, -0.3, 0.0)], true), 0.0, 0.0);
        close(lum(&[directional(Vec3::ONE, 1.0, 0.5)], true), 0.5, 1e-6);
        close(lum(&[directional(Vec3::ONE, 1.0, 0.5)], false), 1.0, 1e-6);
        let two = [directional(Vec3::ONE, 0.8, 0.0); 2];
        close(lum(&two, true), 1.6, 1e-5);
        let ambient = IncidentLight {
            intensity: Vec3::splat(0.2),
            to_light: -Vec3::Z,
            shadow: 0.0,
            ambient: true,
            diffuse: false,
        };
        close(lum(&[ambient], true), 0.2, 1e-6);
        close(lum(&[], true), 0.0, 0.0);
    }

    const L: Vec3 = Vec3::new(0.0, 0.6, 0.8);
    const MIRROR: Vec3 = Vec3::new(0.0, -0.6, 0.8);

    #[test]
    fn phong_vectors() {
        close(phong(N, L, MIRROR, 20.0), 1.0, 1e-5);
        close(phong(N, L, Vec3::Z, 20.0), 0.011529, 1e-5);
        close(phong(N, L, Vec3::Z, 1.0), 0.8, 1e-6);
    }

    #[test]
    fn blinn_phong_vectors() {
        close(blinn_phong(N, L, MIRROR, 20.0), 1.0, 1e-5);
        close(blinn_phong(N, L, Vec3::Z, 20.0), 0.348678, 1e-5);
    }

    #[test]
    fn blinn77_vectors() {
        close(blinn77(1.0, 0.3), 1.0, 1e-6);
        close(blinn77(0.948683, 0.3), 0.247244, 1e-5);
        close(blinn77(0.5, 0.3), 0.013573, 1e-5);
        // through the vectors: N·H = 0.948683 for V = N
        close(blinn(N, L, Vec3::Z, 0.3), 0.247244, 1e-5);
        close(blinn(N, L, MIRROR, 0.3), 1.0, 1e-5);
    }

    #[test]
    fn light_below_the_horizon_gives_zero() {
        let below = Vec3::new(0.0, 0.6, -0.8);
        for m in [
            SpecularModel::Phong,
            SpecularModel::BlinnPhong,
            SpecularModel::Blinn,
        ] {
            close(specular_term(m, N, below, Vec3::Z, 0.3), 0.0, 0.0);
        }
        // L opposite V: no half vector
        close(blinn_phong(N, Vec3::Z, -Vec3::Z, 20.0), 0.0, 0.0);
    }
}
