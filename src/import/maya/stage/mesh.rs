//! A `mesh` node's own geometry (`.vt` vertices with `.pt` tweaks, `.ed` edges, `.fc`
//! `polyFaces`, the first uv set's `.uvsp`) as OBJ text in world space. A face lists edges
//! (`-1 - e` for an edge walked backwards); its corners are the edges' start vertices. Counts
//! that do not add up are errors at their `setAttr`: a range whose values are not a whole
//! number of elements, a face naming an edge or uv that is not there, a face of fewer than 3
//! corners.

use glam::{Mat4, Vec2, Vec3};

use super::super::scene::{Geometry, Scene, Val};
use super::super::Error;

/// One mesh's geometry, gathered from its ranges.
#[derive(Default)]
pub struct MeshData {
    pub points: Vec<Vec3>,
    pub uvs: Vec<Vec2>,
    /// Each face's corners: (vertex, uv).
    pub faces: Vec<Vec<(u32, Option<u32>)>>,
    /// Whether an edge is hard (Maya's third edge value 0), which makes the mesh flat-shaded.
    pub hard: bool,
}

fn numbers(g: &Geometry, per: u64, what: &str) -> Result<Vec<f32>, Error> {
    let vals: Vec<f32> = g
        .vals
        .iter()
        .filter_map(|v| match v {
            Val::Num(x) => Some(*x as f32),
            Val::Str(_) => None,
        })
        .collect();
    if vals.len() as u64 != g.count * per || vals.len() != g.vals.len() {
        return Err(Error::new(
            g.at.0,
            g.at.1,
            format!(
                "{} values for the {} {what} of `.{}[{}:{}]`, which take {per} numbers each",
                g.vals.len(),
                g.count,
                g.attr,
                g.start,
                g.start + g.count - 1
            ),
        )
        .hint("the mesh data is damaged; save the scene again from Maya"));
    }
    Ok(vals)
}

/// Places `chunks` at `start..` in `out`, growing it (ranges may come in any order).
fn place<T: Copy + Default>(out: &mut Vec<T>, start: u64, items: impl Iterator<Item = T>) {
    for (k, x) in items.enumerate() {
        let i = start as usize + k;
        if out.len() <= i {
            out.resize(i + 1, T::default());
        }
        out[i] = x;
    }
}

/// The geometry of `node`, or `None` when it has no faces of its own.
pub fn gather(scene: &Scene, node: usize) -> Result<Option<MeshData>, Error> {
    let mut m = MeshData::default();
    let mut tweaks: Vec<Vec3> = Vec::new();
    let mut edges: Vec<[u32; 2]> = Vec::new();
    let mut faces: Vec<&Geometry> = Vec::new();
    for g in scene.geometry.iter().filter(|g| g.node == node) {
        match g.attr.as_str() {
            "vt" => {
                let v = numbers(g, 3, "vertices")?;
                place(&mut m.points, g.start, v.chunks(3).map(Vec3::from_slice));
            }
            "pt" => {
                let v = numbers(g, 3, "tweaks")?;
                place(&mut tweaks, g.start, v.chunks(3).map(Vec3::from_slice));
            }
            "uvsp" => {
                let v = numbers(g, 2, "uvs")?;
                place(&mut m.uvs, g.start, v.chunks(2).map(Vec2::from_slice));
            }
            "ed" => {
                let v = numbers(g, 3, "edges")?;
                m.hard |= v.chunks(3).any(|e| e[2] == 0.0);
                let e = v.chunks(3).map(|e| [e[0] as u32, e[1] as u32]);
                if let Some(bad) = v.chunks(3).find(|e| e[0] < 0.0 || e[1] < 0.0) {
                    let problem = format!("an edge joins vertices {} and {}", bad[0], bad[1]);
                    return Err(Error::new(g.at.0, g.at.1, problem));
                }
                place(&mut edges, g.start, e);
            }
            "fc" => faces.push(g),
            _ => {}
        }
    }
    if faces.is_empty() {
        return Ok(None);
    }
    for (p, t) in m.points.iter_mut().zip(&tweaks) {
        *p += *t;
    }
    for e in &edges {
        if e.iter().any(|&v| v as usize >= m.points.len()) {
            let g = scene
                .geometry
                .iter()
                .find(|g| g.node == node && g.attr == "ed");
            let at = g.map_or((0, 0), |g| g.at);
            return Err(Error::new(
                at.0,
                at.1,
                format!(
                    "an edge joins vertices {} and {}, but the mesh has {} vertices",
                    e[0],
                    e[1],
                    m.points.len()
                ),
            ));
        }
    }
    for g in faces {
        read_faces(g, &edges, m.uvs.len(), &mut m.faces)?;
    }
    Ok(Some(m))
}

/// The words of a `polyFaces` value: `f N e...`, `mu SET N uv...`, and others skipped.
fn read_faces(
    g: &Geometry,
    edges: &[[u32; 2]],
    uvs: usize,
    out: &mut Vec<Vec<(u32, Option<u32>)>>,
) -> Result<(), Error> {
    let bad = |m: String| Error::new(g.at.0, g.at.1, m);
    let mut words = g.vals.iter().peekable();
    let int = |v: Option<&Val>, what: &str| -> Result<i64, Error> {
        match v {
            Some(Val::Num(x)) if x.fract() == 0.0 && x.abs() < 1e12 => Ok(*x as i64),
            _ => Err(Error::new(
                g.at.0,
                g.at.1,
                format!("`polyFaces`: {what} is missing or not a whole number"),
            )),
        }
    };
    let mut read = 0u64;
    while let Some(w) = words.next() {
        let tag = match w {
            Val::Str(s) => s.as_str(),
            Val::Num(x) => {
                return Err(bad(format!(
                    "`polyFaces`: `{x}` where `f`, `h` or `mu` belongs"
                )))
            }
        };
        match tag {
            "f" => {
                let n = int(words.next(), "a face's edge count")?;
                if !(3..=1 << 20).contains(&n) {
                    return Err(bad(format!(
                        "`polyFaces`: a face of {n} edges (3 or more, and at most 2^20)"
                    )));
                }
                let mut corners = Vec::with_capacity(n as usize);
                for _ in 0..n {
                    let e = int(words.next(), "an edge index")?;
                    let (edge, back) = if e < 0 { (-1 - e, true) } else { (e, false) };
                    let Some(ed) = edges.get(edge as usize) else {
                        return Err(bad(format!(
                            "`polyFaces`: edge {edge} is out of range (the mesh has {} edges)",
                            edges.len()
                        )));
                    };
                    corners.push((if back { ed[1] } else { ed[0] }, None));
                }
                out.push(corners);
                read += 1;
            }
            "mu" => {
                let set = int(words.next(), "a uv set")?;
                let n = int(words.next(), "a uv count")?;
                let face = out
                    .last_mut()
                    .ok_or_else(|| bad("`polyFaces`: `mu` before any `f`".into()))?;
                if n as usize != face.len() {
                    return Err(bad(format!(
                        "`polyFaces`: {n} uvs for a face of {} corners",
                        face.len()
                    )));
                }
                for c in face.iter_mut() {
                    let i = int(words.next(), "a uv index")?;
                    if set == 0 {
                        if i < 0 || i as usize >= uvs {
                            return Err(bad(format!(
                                "`polyFaces`: uv {i} is out of range (the mesh has {uvs} uvs)"
                            )));
                        }
                        c.1 = Some(i as u32);
                    }
                }
            }
            // Holes, colours and other per-face data: their count, then the values.
            "h" | "mf" | "mc" | "fc" => {
                let n = int(words.next(), "a count")?;
                if tag == "mc" {
                    words.next();
                }
                for _ in 0..n.clamp(0, 1 << 20) {
                    words.next();
                }
            }
            other => {
                return Err(bad(format!(
                    "`polyFaces`: `{other}` is not a face statement"
                )))
            }
        }
    }
    if read != g.count {
        return Err(bad(format!(
            "`.fc[{}:{}]` declares {} faces and holds {read}",
            g.start,
            g.start + g.count - 1,
            g.count
        )));
    }
    Ok(())
}

/// How many vertices, uvs and normals the OBJ holds before a mesh (its indices are global).
#[derive(Clone, Copy, Default)]
pub struct Base {
    pub v: usize,
    pub vt: usize,
    pub vn: usize,
}

/// The mesh as an OBJ group `name`, its points moved by `world`, after `base`; a mesh with a
/// hard edge gets one normal per face (flat), others are smoothed by the renderer. Returns
/// the text, the triangles it adds, and the base after it.
pub fn obj(m: &MeshData, name: &str, world: Mat4, base: Base) -> (String, u64, Base) {
    use std::fmt::Write;
    let mut s = String::new();
    let _ = writeln!(s, "o {name}");
    let points: Vec<Vec3> = m
        .points
        .iter()
        .map(|p| world.transform_point3(*p))
        .collect();
    for w in &points {
        let _ = writeln!(s, "v {} {} {}", w.x, w.y, w.z);
    }
    for t in &m.uvs {
        let _ = writeln!(s, "vt {} {}", t.x, t.y);
    }
    let mut next = Base {
        v: base.v + points.len(),
        vt: base.vt + m.uvs.len(),
        vn: base.vn,
    };
    let mut tris = 0;
    for f in &m.faces {
        let normal = m.hard.then(|| {
            let n = newell(f.iter().map(|c| points[c.0 as usize]));
            let _ = writeln!(s, "vn {} {} {}", n.x, n.y, n.z);
            next.vn += 1;
            next.vn
        });
        s.push('f');
        for (v, t) in f {
            let v = base.v + *v as usize + 1;
            let t = t.map(|t| base.vt + t as usize + 1);
            let _ = match (t, normal) {
                (Some(t), Some(n)) => write!(s, " {v}/{t}/{n}"),
                (Some(t), None) => write!(s, " {v}/{t}"),
                (None, Some(n)) => write!(s, " {v}//{n}"),
                (None, None) => write!(s, " {v}"),
            };
        }
        s.push('\n');
        tris += f.len() as u64 - 2;
    }
    (s, tris, next)
}

/// A polygon's unit normal by Newell's method (any planar or nearly planar polygon), +Y for
/// a degenerate one.
fn newell(points: impl Iterator<Item = Vec3> + Clone) -> Vec3 {
    let next = points.clone().cycle().skip(1);
    let n = points.zip(next).fold(Vec3::ZERO, |n, (a, b)| {
        n + Vec3::new(
            (a.y - b.y) * (a.z + b.z),
            (a.z - b.z) * (a.x + b.x),
            (a.x - b.x) * (a.y + b.y),
        )
    });
    n.try_normalize().unwrap_or(Vec3::Y)
}
