//! Tangents of normal-mapped primitives: the file's TANGENT, or MikkTSpace where it has none.

use glam::Vec4;

use super::{Loader, Problem};
use crate::scene::mesh::Primitive;
use crate::scene::tangent::mikktspace;

impl Loader<'_> {
    /// Tangents for a primitive whose material's normal texture reads uv set `set`; `None`
    /// (normal map ignored, warning) when the primitive has no such uv set.
    pub(super) fn tangents(
        &mut self,
        prim: &gltf::Primitive<'_>,
        out: &Primitive,
        set: u32,
        here: &str,
    ) -> Result<Option<Vec<Vec4>>, Problem> {
        let buffers = self.buffers;
        let reader = prim.reader(|b| buffers.get(b.index()).map(|v| v.as_slice()));
        let n = out.positions.len();
        if let Some(t) = reader.read_tangents() {
            let mut t: Vec<Vec4> = t.map(Vec4::from_array).collect();
            if t.len() != n {
                return Err((
                    here.to_string(),
                    format!("TANGENT has {} entries but POSITION has {n}", t.len()),
                ));
            }
            if !t.iter().all(|v| v.is_finite()) {
                return Err((here.to_string(), "TANGENT has non-finite values".into()));
            }
            for v in t.iter_mut() {
                let d = v.truncate().normalize_or(glam::Vec3::X);
                *v = d.extend(if v.w < 0.0 { -1.0 } else { 1.0 });
            }
            return Ok(Some(t));
        }
        let uv = if set == 1 { &out.uv1 } else { &out.uv0 };
        let Some(uv) = uv else {
            self.warnings.push(format!(
                "{here}: the normal texture reads TEXCOORD_{set}, which the primitive lacks; normal map ignored"
            ));
            return Ok(None);
        };
        let smooth;
        let normals = match &out.normals {
            Some(ns) => ns,
            None => {
                smooth = Primitive::smooth_normals(&out.positions, &out.triangles);
                &smooth
            }
        };
        Ok(Some(mikktspace(
            &out.positions,
            normals,
            uv,
            &out.triangles,
        )))
    }
}
