//! The traversal (each build preset, each instruction set) against the reference: a
//! brute-force loop over the original triangles through the same triangle test. Hit or miss
//! must match exactly, `t` within 1e-5 relative, and the triangle must be the reference's
//! unless both are hit at the same `t` (a shared edge or a duplicate).

use glam::Vec3;

use super::sampling::hash_rand;
use super::triangle::{PackRay, PreparedTriangle, TrianglePack};
use super::*;

struct Mesh {
    name: &'static str,
    p: Vec<Vec3>,
    t: Vec<[u32; 3]>,
}

fn rand(i: u32, k: u32, seed: u32) -> f32 {
    hash_rand(i, 0, k, seed)
}

/// A closed UV sphere: every triangle shares its edges.
fn sphere(rings: u32, segments: u32) -> Mesh {
    let mut p = Vec::new();
    for r in 0..=rings {
        let th = std::f32::consts::PI * r as f32 / rings as f32;
        for s in 0..segments {
            let ph = std::f32::consts::TAU * s as f32 / segments as f32;
            p.push(Vec3::new(
                th.sin() * ph.cos(),
                th.cos(),
                th.sin() * ph.sin(),
            ));
        }
    }
    let mut t = Vec::new();
    for r in 0..rings {
        for s in 0..segments {
            let a = r * segments + s;
            let b = r * segments + (s + 1) % segments;
            let (c, d) = (a + segments, b + segments);
            // The pole rows give zero-area triangles: degenerate input the build must skip.
            t.push([a, b, d]);
            t.push([a, d, c]);
        }
    }
    Mesh {
        name: "sphere",
        p,
        t,
    }
}

/// Random overlapping triangles of very different sizes, some repeated exactly, some
/// degenerate (collinear or with a repeated vertex).
fn soup(n: u32) -> Mesh {
    let mut p = Vec::new();
    let mut t = Vec::new();
    for i in 0..n {
        let c = Vec3::new(rand(i, 0, 7), rand(i, 1, 7), rand(i, 2, 7)) * 2.0 - 1.0;
        let size = 0.01 + 0.5 * rand(i, 3, 7).powi(3);
        let corner = |k: u32| {
            c + size * (Vec3::new(rand(i, k, 8), rand(i, k + 1, 8), rand(i, k + 2, 8)) - 0.5)
        };
        let base = p.len() as u32;
        p.extend([corner(10), corner(20), corner(30)]);
        t.push([base, base + 1, base + 2]);
        match i % 17 {
            0 => t.push([base, base + 1, base + 2]),
            1 => t.push([base, base, base + 2]),
            2 => {
                p.push((p[base as usize] + p[base as usize + 1]) * 0.5);
                t.push([base, base + 1, base + 3]);
            }
            _ => {}
        }
    }
    Mesh { name: "soup", p, t }
}

/// An axis-aligned grid of unit quads in several parallel planes: rays along the axes run
/// exactly along edges and box faces.
fn stack_of_grids(n: u32, layers: u32) -> Mesh {
    let mut p = Vec::new();
    let mut t = Vec::new();
    for z in 0..layers {
        let base = p.len() as u32;
        for j in 0..=n {
            for i in 0..=n {
                p.push(Vec3::new(i as f32, j as f32, z as f32 * 0.5));
            }
        }
        for j in 0..n {
            for i in 0..n {
                let a = base + j * (n + 1) + i;
                t.push([a, a + 1, a + n + 2]);
                t.push([a, a + n + 2, a + n + 1]);
            }
        }
    }
    Mesh {
        name: "grids",
        p,
        t,
    }
}

fn meshes() -> Vec<Mesh> {
    vec![sphere(24, 32), soup(1500), stack_of_grids(12, 4)]
}

/// Rays of every awkward kind over the box `[lo, hi]`.
fn rays(lo: Vec3, hi: Vec3, n: u32) -> Vec<Ray> {
    let size = hi - lo;
    let inside =
        |i: u32, k: u32| lo + size * Vec3::new(rand(i, k, 1), rand(i, k + 1, 1), rand(i, k + 2, 1));
    let axes = [Vec3::X, Vec3::Y, Vec3::Z, -Vec3::X, -Vec3::Y, -Vec3::Z];
    (0..n)
        .map(|i| {
            let random_dir = Vec3::new(rand(i, 3, 2), rand(i, 4, 2), rand(i, 5, 2)) - 0.5;
            let scale = 10f32.powf(rand(i, 6, 2) * 6.0 - 3.0);
            match i % 6 {
                // From inside the mesh's box (inside many node boxes), any direction.
                0 => Ray::new(inside(i, 0), random_dir * scale),
                // From outside towards a point inside.
                1 => {
                    let o = lo - size
                        + 3.0 * size * Vec3::new(rand(i, 7, 2), rand(i, 8, 2), rand(i, 9, 2));
                    Ray::new(o, (inside(i, 10) - o) * scale)
                }
                // Axis-parallel, origins on the unit grid half the time (edges, box faces).
                2 => {
                    let mut o = inside(i, 0);
                    if i % 12 == 2 {
                        o = o.round();
                    }
                    Ray::new(o, axes[(i / 6 % 6) as usize] * scale)
                }
                // One or two zero components, including negative zero.
                3 => {
                    let mut d = random_dir;
                    d.x = if i % 4 == 3 { -0.0 } else { 0.0 };
                    if i % 5 == 0 {
                        d.y = 0.0;
                    }
                    Ray::new(inside(i, 0), d)
                }
                // A tmin/tmax window.
                4 => {
                    let tmin = rand(i, 11, 2) * 2.0;
                    Ray {
                        tmin,
                        tmax: tmin + rand(i, 12, 2) * 2.0,
                        ..Ray::new(inside(i, 0), random_dir.normalize_or(Vec3::X))
                    }
                }
                // Empty and inverted windows.
                _ => Ray {
                    tmin: 1.0,
                    tmax: if i % 12 == 5 { 1.0 } else { 0.5 },
                    ..Ray::new(inside(i, 0), random_dir)
                },
            }
        })
        .collect()
}

/// The reference: every valid triangle in input order through the same test.
struct Reference {
    tris: Vec<Option<TrianglePack>>,
}

impl Reference {
    fn new(m: &Mesh) -> Self {
        let tris =
            m.t.iter()
                .map(|tri| {
                    let [a, b, c] = tri.map(|i| m.p[i as usize]);
                    PreparedTriangle::new(a, b, c)
                        .map(|p| TrianglePack::new([Some(&p), None, None, None]))
                })
                .collect();
        Reference { tris }
    }

    /// `t` of triangle `i` along `ray`, if hit.
    fn t_of(&self, i: usize, ray: &Ray) -> Option<f32> {
        let pack = self.tris[i].as_ref()?;
        let r = PackRay::new(ray.origin.into(), ray.dir.into(), ray.tmin);
        let (mask, t, _, _) = pack.intersect(&r, ray.tmax);
        (mask & 1 != 0).then_some(t.x)
    }

    fn closest(&self, ray: &Ray) -> Option<(usize, f32)> {
        let mut best: Option<(usize, f32)> = None;
        for i in 0..self.tris.len() {
            if let Some(t) = self.t_of(i, ray) {
                if best.is_none_or(|(_, b)| t < b) {
                    best = Some((i, t));
                }
            }
        }
        best
    }
}

fn check(m: &Mesh, reference: &Reference, accel: &Accel, ray: &Ray, what: &str) {
    let want = reference.closest(ray);
    let got = accel.closest(ray);
    assert_eq!(
        got.is_some(),
        want.is_some(),
        "{} {what}: {ray:?} got {got:?} want {want:?}",
        m.name
    );
    assert_eq!(
        accel.occluded(ray),
        want.is_some(),
        "{} {what}: occluded {ray:?}",
        m.name
    );
    let (Some(g), Some((wi, wt))) = (got, want) else {
        return;
    };
    assert!(
        (g.t - wt).abs() <= 1e-5 * wt.abs(),
        "{} {what}: t {} vs {wt} {ray:?}",
        m.name,
        g.t
    );
    if g.triangle as usize != wi {
        assert_eq!(
            reference.t_of(g.triangle as usize, ray),
            Some(g.t),
            "{} {what}: triangle {} vs {wi} {ray:?}",
            m.name,
            g.triangle
        );
    }
}

#[test]
fn every_preset_agrees_with_the_reference() {
    for m in meshes() {
        let reference = Reference::new(&m);
        let accel = Accel::build(&m.p, &m.t);
        let (lo, hi) = accel.bounds().expect("mesh has triangles");
        let rays = rays(lo, hi, 1800);
        let hits = rays
            .iter()
            .filter(|r| reference.closest(r).is_some())
            .count();
        assert!(
            hits > 300 && hits < 1700,
            "{}: {hits} hits make a weak test",
            m.name
        );
        for preset in [
            BuildPreset::Binned,
            #[cfg(feature = "compare")]
            BuildPreset::Fastest,
            #[cfg(feature = "compare")]
            BuildPreset::Medium,
            #[cfg(feature = "compare")]
            BuildPreset::VerySlow,
        ] {
            let mut accel = Accel::build_with(&m.p, &m.t, preset);
            for isa in Isa::available() {
                assert!(accel.set_isa(isa));
                for ray in &rays {
                    check(
                        &m,
                        &reference,
                        &accel,
                        ray,
                        &format!("{preset:?} {}", isa.name()),
                    );
                }
            }
        }
    }
}

/// Every instruction set answers every ray bit for bit the same, closest and occluded.
#[test]
fn every_instruction_set_answers_identically() {
    for m in meshes() {
        let mut accel = Accel::build(&m.p, &m.t);
        let (lo, hi) = accel.bounds().expect("mesh has triangles");
        let rays = rays(lo, hi, 3000);
        assert!(accel.set_isa(Isa::Baseline));
        let want: Vec<_> = rays
            .iter()
            .map(|r| (accel.closest(r), accel.occluded(r)))
            .collect();
        for isa in Isa::available() {
            assert!(accel.set_isa(isa));
            for (ray, want) in rays.iter().zip(&want) {
                let got = (accel.closest(ray), accel.occluded(ray));
                assert_eq!(&got, want, "{} {}: {ray:?}", m.name, isa.name());
            }
        }
    }
}

/// A ray with a zero direction component lying exactly in the plane of a box's far face
/// (here through the sphere's pole vertex, `y = 1` is the top of the root box): the slab of
/// that axis must read as "inside", not as an empty interval ending at 0.
#[test]
fn a_ray_in_the_plane_of_a_box_face_hits() {
    let m = sphere(24, 32);
    let accel = Accel::build(&m.p, &m.t);
    let ray = Ray::new(Vec3::new(-0.0, 1.0, -1.0), Vec3::new(0.0, 0.0, 2.25));
    let reference = Reference::new(&m);
    assert!(
        reference.closest(&ray).is_some(),
        "the reference hits the pole"
    );
    check(&m, &reference, &accel, &ray, "pole");
    let hit = accel.closest(&ray).expect("the pole is hit");
    assert!((hit.t - 1.0 / 2.25).abs() < 1e-6, "t {}", hit.t);
}

#[cfg(feature = "compare")]
/// Packets of `rays`: as they come (unrelated rays, each of a different awkward kind), a
/// stencil of near-parallel rays around each (a pixel's samples, outline probes), and rays
/// from one origin in scattered directions (ambient occlusion).
fn packets<const N: usize>(rays: &[Ray]) -> Vec<[Ray; N]> {
    let unrelated = rays.chunks_exact(N).map(|c| std::array::from_fn(|i| c[i]));
    let stencil = rays.iter().map(|r| {
        let side = r.dir.any_orthonormal_vector() * r.dir.length() * 1e-3;
        std::array::from_fn(|i| Ray {
            origin: r.origin + side * i as f32,
            dir: r.dir + side.cross(r.dir.normalize_or(Vec3::X)) * (i % 2) as f32,
            ..*r
        })
    });
    let fan = rays.chunks_exact(N).map(|c| {
        std::array::from_fn(|i| Ray {
            origin: c[0].origin,
            ..c[i]
        })
    });
    unrelated.chain(stencil).chain(fan).collect()
}

#[cfg(feature = "compare")]
/// Every packet of `N` rays answers each of its rays bit for bit as that ray alone, on
/// every set.
fn check_packets<const N: usize>() {
    for m in meshes() {
        let mut accel = Accel::build(&m.p, &m.t);
        let (lo, hi) = accel.bounds().expect("mesh has triangles");
        let packets = packets::<N>(&rays(lo, hi, 1200));
        let mut hits = 0;
        for isa in Isa::available() {
            assert!(accel.set_isa(isa));
            for packet in &packets {
                let closest = accel.closest_packet(packet);
                let occluded = accel.occluded_packet(packet);
                for (i, ray) in packet.iter().enumerate() {
                    let what = format!("{} {} ray {i} of {packet:?}", m.name, isa.name());
                    assert_eq!(closest[i], accel.closest(ray), "{what}");
                    assert_eq!(occluded[i], accel.occluded(ray), "occluded {what}");
                    hits += closest[i].is_some() as u32;
                }
            }
        }
        let rays = packets.len() * N * Isa::available().len();
        assert!(
            hits as usize > rays / 5 && (hits as usize) < rays * 4 / 5,
            "{}: {hits} hits of {rays} rays make a weak test",
            m.name
        );
    }
}

#[cfg(feature = "compare")]
#[test]
fn packets_of_every_size_answer_as_single_rays() {
    check_packets::<1>();
    check_packets::<4>();
    check_packets::<8>();
    check_packets::<16>();
}

/// The AVX test of two packs at once against the portable pair of 4-wide tests.
#[cfg(target_arch = "x86_64")]
mod pairs {
    use glam::{Vec3, Vec3A, Vec4};

    use super::super::sampling::hash_rand;
    use super::super::traverse::{NodeTest, Portable};
    use super::super::triangle::{avx, PackRay, PreparedTriangle, TriangleHit, TrianglePack};

    /// Packs of triangles in a unit cube around the origin, some lanes empty and some triangles
    /// repeated (equally near hits), and rays through the cube from all sides, some lying in a
    /// triangle's plane.
    fn pair_cases() -> (Vec<TrianglePack>, Vec<(Vec3A, Vec3A)>) {
        let r = |i: u32, k: u32| hash_rand(i, 0, k, 7) * 2.0 - 1.0;
        let point = |i: u32, k: u32| Vec3::new(r(i, k), r(i, k + 1), r(i, k + 2));
        let triangles: Vec<_> = (0..64)
            .filter_map(|i| PreparedTriangle::new(point(i, 0), point(i, 3), point(i, 6)))
            .collect();
        let packs = (0..triangles.len() as u32 - 4)
            .map(|i| {
                let lane = |l: u32| match (i + l) % 7 {
                    0 => None,
                    1 => Some(&triangles[i as usize]),
                    _ => Some(&triangles[(i + l) as usize]),
                };
                TrianglePack::new([lane(0), lane(1), lane(2), lane(3)])
            })
            .collect();
        let mut rays: Vec<_> = (0..400)
            .map(|i| {
                let origin = Vec3A::from(point(1000 + i, 0)) * 3.0;
                (origin, Vec3A::from(point(2000 + i, 0)) - origin)
            })
            .collect();
        // Along a triangle's plane: the determinant is zero or nearly.
        let [v0, v1, v2] = triangles[0].vertices();
        rays.push((v0 - (v1 - v0), v1 - v0));
        rays.push((v0 - (v2 - v0) * 0.5, v2 - v0));
        (packs, rays)
    }

    #[test]
    fn the_pair_test_answers_as_two_pack_tests_bit_for_bit() {
        if !std::arch::is_x86_feature_detected!("avx") {
            eprintln!("skipped: this CPU has no AVX");
            return;
        }
        let (packs, rays) = pair_cases();
        let bits = |h: Option<(usize, TriangleHit)>| {
            h.map(|(l, h)| (l, [h.t, h.u, h.v].map(f32::to_bits)))
        };
        let (mut hits, mut ties) = (0, 0);
        for (origin, dir) in rays {
            for tmax in [f32::INFINITY, 2.0] {
                let ray = PackRay::new(origin, dir, 0.0);
                for pair in packs.windows(2) {
                    let (a, b) = (&pair[0], &pair[1]);
                    // SAFETY: the portable set runs anywhere, and AVX was detected above.
                    let (want, got, hit) = unsafe {
                        (
                            Portable::nearest_pair(a, b, &ray, tmax),
                            avx::nearest(a, b, &ray, tmax),
                            avx::hit(a, b, &ray, tmax),
                        )
                    };
                    assert_eq!(bits(got), bits(want), "{origin} {dir} {tmax}");
                    assert_eq!(hit, a.hit(&ray, tmax) || b.hit(&ray, tmax));
                    hits += want.is_some() as u32;
                    let (_, ta, _, _) = a.intersect(&ray, tmax);
                    let (_, tb, _, _) = b.intersect(&ray, tmax);
                    let nearest = ta.min_element().min(tb.min_element());
                    let equal = |t: Vec4| t.cmpeq(Vec4::splat(nearest)).bitmask().count_ones();
                    ties += (nearest.is_finite() && equal(ta) + equal(tb) > 1) as u32;
                }
            }
        }
        // The cases must reach what they are for.
        assert!(hits > 1000, "{hits} hits");
        assert!(ties > 50, "{ties} equally near hits");
    }
}
