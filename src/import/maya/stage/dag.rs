//! Where the DAG puts a node: each transform's translate, rotate and scale (Maya's default
//! `xyz` rotate order, pivots at the origin), composed up its parents. A parent is always
//! created before its child, so the chain is walked with a bounded loop, never recursion.

use glam::{EulerRot, Mat4, Quat, Vec3};

use super::super::scene::{Node, Scene};

/// The numbers of a node's attribute, by its short or long name (files write either).
pub fn nums(node: &Node, short: &str, long: &str) -> Option<Vec<f32>> {
    node.attrs
        .get(short)
        .or_else(|| node.attrs.get(long))
        .map(|s| s.nums())
}

/// A number attribute, or `default`.
pub fn num(node: &Node, short: &str, long: &str, default: f32) -> f32 {
    nums(node, short, long)
        .and_then(|v| v.first().copied())
        .unwrap_or(default)
}

fn vec3(node: &Node, short: &str, long: &str, default: Vec3) -> Vec3 {
    match nums(node, short, long).as_deref() {
        Some([x, y, z, ..]) => Vec3::new(*x, *y, *z),
        _ => default,
    }
}

/// Maya's rotation of `r` degrees in `xyz` order: about X first, then Y, then Z.
pub fn rotation(r: Vec3) -> Quat {
    let r = r.to_array().map(f32::to_radians);
    Quat::from_euler(EulerRot::ZYX, r[2], r[1], r[0])
}

/// The local matrix of a transform node (the identity for any other node).
fn local(node: &Node) -> Mat4 {
    if node.ty != "transform" && node.ty != "joint" {
        return Mat4::IDENTITY;
    }
    let t = vec3(node, "t", "translate", Vec3::ZERO);
    let r = vec3(node, "r", "rotate", Vec3::ZERO);
    let s = vec3(node, "s", "scale", Vec3::ONE);
    Mat4::from_scale_rotation_translation(s, rotation(r), t)
}

/// The world matrix of `node`: its own and its ancestors' transforms.
pub fn world(scene: &Scene, node: usize) -> Mat4 {
    let mut m = local(&scene.nodes[node]);
    let mut at = scene.nodes[node].parent;
    // Parents are created first, so each step goes to a smaller index: at most n steps.
    while let Some(p) = at.filter(|&p| p < node) {
        m = local(&scene.nodes[p]) * m;
        at = scene.nodes[p].parent.filter(|&q| q < p);
    }
    m
}

/// The transform a shape hangs under (the shape itself when it has no parent).
pub fn holder(scene: &Scene, shape: usize) -> usize {
    scene.nodes[shape].parent.unwrap_or(shape)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn maya_rotates_about_x_then_y_then_z() {
        let q = rotation(Vec3::new(90.0, 90.0, 0.0));
        // +Y about X by 90 degrees is +Z, then about Y by 90 degrees +X.
        let v = q * Vec3::Y;
        assert!((v - Vec3::X).length() < 1e-6, "{v}");
    }
}
