//! Data-level faults that still render faithfully: the file is wrong, the picture is not, so
//! they become warnings naming the fault (a strict validator would refuse the file).

use glam::{Mat4, Vec3};

/// A warning if the POSITION accessor's declared `min`/`max` differ from the positions read
/// (shadetree computes its bounds from the positions, so the render is unaffected).
pub(super) fn declared_bounds(
    prim: &gltf::Primitive<'_>,
    positions: &[Vec3],
    here: &str,
) -> Option<String> {
    let accessor = prim.get(&gltf::Semantic::Positions)?;
    let read = |v: Option<gltf::json::Value>| -> Option<Vec3> {
        let a = v?;
        let a = a.as_array()?;
        let f = |i: usize| a.get(i).and_then(|x| x.as_f64()).map(|x| x as f32);
        Some(Vec3::new(f(0)?, f(1)?, f(2)?))
    };
    let (min, max) = (read(accessor.min())?, read(accessor.max())?);
    let lo = positions.iter().copied().reduce(Vec3::min)?;
    let hi = positions.iter().copied().reduce(Vec3::max)?;
    let tol = 1e-4 * (1.0 + (hi - lo).abs().max_element());
    let off = |a: Vec3, b: Vec3| (a - b).abs().max_element() > tol;
    (off(min, lo) || off(max, hi)).then(|| {
        format!(
            "{here}: POSITION declares min {min} / max {max} but the positions span {lo} .. {hi}; \
             the positions are used"
        )
    })
}

/// Whether any node under `roots` carries a mesh: a file without one renders an empty frame,
/// which is worth a word. Walked with a stack, since a file's depth is its author's choice.
pub(super) fn places_a_mesh(nodes: &[crate::scene::node::Node], roots: &[u32]) -> bool {
    let mut seen = vec![false; nodes.len()];
    let mut stack: Vec<u32> = roots.to_vec();
    while let Some(i) = stack.pop() {
        let Some(node) = nodes.get(i as usize).filter(|_| !seen[i as usize]) else {
            continue;
        };
        seen[i as usize] = true;
        if node.mesh.is_some() {
            return true;
        }
        stack.extend(&node.children);
    }
    false
}

/// What is wrong with a node matrix: `Err` if it cannot render (projective, singular), a
/// warning if it has shear (rendered as given, but not expressible as translation, rotation
/// and scale, so TRS animation of the node would lose it).
pub(super) fn matrix(m: &Mat4, here: &str) -> Result<Option<String>, String> {
    if m.row(3).abs_diff_eq(glam::Vec4::W, 1e-6) {
        // affine: fine so far
    } else {
        return Err(format!(
            "matrix is projective (its last row is {}, not 0 0 0 1)",
            m.row(3)
        ));
    }
    if m.determinant().abs() < 1e-12 {
        return Err("matrix is singular (it flattens the node to nothing)".into());
    }
    let (s, r, t) = m.to_scale_rotation_translation();
    let back = Mat4::from_scale_rotation_translation(s, r, t);
    let scale = m
        .abs()
        .to_cols_array()
        .iter()
        .fold(1.0f32, |a, &b| a.max(b));
    let sheared = !back.abs_diff_eq(*m, 1e-4 * scale);
    Ok(sheared.then(|| {
        format!("{here}: matrix has shear (it is not translation, rotation and scale); rendered as given")
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shear_warns_singular_and_projective_refuse() {
        let trs = Mat4::from_scale_rotation_translation(
            Vec3::new(1.0, 2.0, 3.0),
            glam::Quat::from_rotation_y(0.3),
            Vec3::X,
        );
        assert_eq!(matrix(&trs, "n"), Ok(None));
        let mut shear = Mat4::IDENTITY;
        shear.y_axis.x = 0.5;
        assert_eq!(
            matrix(&shear, "node 0 'a'"),
            Ok(Some("node 0 'a': matrix has shear (it is not translation, rotation and scale); rendered as given".into()))
        );
        assert!(matrix(&Mat4::from_scale(Vec3::new(1.0, 0.0, 1.0)), "n").is_err());
        let mut proj = Mat4::IDENTITY;
        proj.x_axis.w = 1.0;
        assert!(matrix(&proj, "n")
            .unwrap_err()
            .starts_with("matrix is projective"));
    }
}
