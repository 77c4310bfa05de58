//! Behaviour tests of the ray-query core.

use glam::{Vec2, Vec3};

use super::sampling::{cosine_hemisphere, hash_rand};
use super::*;

/// Unit quad in z = 0 over [0,1]^2 as two triangles: (0,1,2) and (0,2,3).
fn quad() -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let p = vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y];
    (p, vec![[0, 1, 2], [0, 2, 3]])
}

/// Closed axis-aligned box [lo, hi] as 12 triangles.
fn cube(lo: Vec3, hi: Vec3) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let p = (0..8)
        .map(|i| {
            Vec3::new(
                if i & 1 == 0 { lo.x } else { hi.x },
                if i & 2 == 0 { lo.y } else { hi.y },
                if i & 4 == 0 { lo.z } else { hi.z },
            )
        })
        .collect();
    let faces = [
        [0, 1, 3, 2],
        [4, 6, 7, 5],
        [0, 4, 5, 1],
        [2, 3, 7, 6],
        [0, 2, 6, 4],
        [1, 5, 7, 3],
    ];
    let tris = faces
        .iter()
        .flat_map(|f| [[f[0], f[1], f[2]], [f[0], f[2], f[3]]])
        .collect();
    (p, tris)
}

fn down(x: f32, y: f32) -> Ray {
    Ray::new(Vec3::new(x, y, 2.0), -Vec3::Z)
}

#[test]
fn quad_hit_has_exact_t_triangle_and_barycentrics() {
    let (p, t) = quad();
    let accel = Accel::build(&p, &t);
    let hit = accel.closest(&down(0.75, 0.25)).expect("hit");
    // Triangle 0 = (0,0),(1,0),(1,1): (0.75,0.25) = u*(1,0) + v*(1,1) gives v = 0.25, u = 0.5.
    assert_eq!(hit.triangle, 0);
    assert!((hit.t - 2.0).abs() < 1e-6, "{hit:?}");
    assert!(
        (hit.u - 0.5).abs() < 1e-6 && (hit.v - 0.25).abs() < 1e-6,
        "{hit:?}"
    );

    let hit = accel.closest(&down(0.25, 0.5)).expect("hit");
    // Triangle 1 = (0,0),(1,1),(0,1): (0.25,0.5) = u*(1,1) + v*(0,1): u = 0.25, v = 0.25.
    assert_eq!(hit.triangle, 1);
    assert!(
        (hit.u - 0.25).abs() < 1e-6 && (hit.v - 0.25).abs() < 1e-6,
        "{hit:?}"
    );
    // Back face is hit too, with unnormalised direction: t in units of dir.
    let up = Ray::new(Vec3::new(0.25, 0.5, -1.0), Vec3::new(0.0, 0.0, 4.0));
    assert!((accel.closest(&up).expect("back face").t - 0.25).abs() < 1e-6);
}

#[test]
fn misses_report_nothing() {
    let (p, t) = quad();
    let accel = Accel::build(&p, &t);
    assert_eq!(accel.closest(&down(1.5, 0.5)), None);
    assert!(!accel.occluded(&down(1.5, 0.5)));
    assert_eq!(
        accel.closest(&Ray::new(Vec3::new(0.5, 0.5, 2.0), Vec3::Z)),
        None
    );
    // Parallel to the plane, in it.
    assert_eq!(
        accel
            .closest(&Ray::new(Vec3::new(-1.0, 0.5, 0.0), Vec3::X))
            .map(|h| h.t > 0.0),
        None
    );
}

#[test]
fn tmin_and_tmax_are_respected() {
    let (p, t) = cube(Vec3::ZERO, Vec3::ONE);
    let accel = Accel::build(&p, &t);
    let ray = Ray {
        origin: Vec3::new(0.5, 0.5, 3.0),
        dir: -Vec3::Z,
        tmin: 0.0,
        tmax: f32::INFINITY,
    };
    assert!((accel.closest(&ray).expect("top").t - 2.0).abs() < 1e-6);
    let past_top = Ray { tmin: 2.5, ..ray };
    assert!((accel.closest(&past_top).expect("bottom").t - 3.0).abs() < 1e-6);
    let short = Ray { tmax: 1.9, ..ray };
    assert_eq!(accel.closest(&short), None);
    assert!(!accel.occluded(&short));
    let long = Ray { tmax: 2.1, ..ray };
    assert!(accel.occluded(&long));
    // tmax is exclusive: a light exactly on the surface does not shadow itself.
    assert!(!accel.occluded(&Ray { tmax: 2.0, ..ray }));
    assert!(!accel.occluded(&Ray { tmin: 3.5, ..ray }));
}

#[test]
fn box_faces_report_original_indices_in_every_direction() {
    let (p, t) = cube(Vec3::splat(-1.0), Vec3::splat(1.0));
    let accel = Accel::build(&p, &t);
    let c = Vec3::new(0.1, 0.2, 0.3);
    for (dir, face) in [
        (-Vec3::Z, 0),
        (Vec3::Z, 1),
        (-Vec3::Y, 2),
        (Vec3::Y, 3),
        (-Vec3::X, 4),
        (Vec3::X, 5),
    ] {
        let hit = accel
            .closest(&Ray::new(c, dir))
            .expect("inside the box every ray hits");
        assert_eq!(hit.triangle / 2, face, "{dir}");
        let expect = 1.0 - c.dot(dir);
        assert!((hit.t - expect).abs() < 1e-6, "{dir} {hit:?}");
        // Reconstruct the point from barycentrics of the reported original triangle.
        let [a, b, d] = t[hit.triangle as usize].map(|i| p[i as usize]);
        let q = a + hit.u * (b - a) + hit.v * (d - a);
        assert!((q - (c + dir * hit.t)).length() < 1e-5);
    }
}

/// A bumpy grid of `n x n` quads, big triangles mixed with tiny ones so split presets split.
fn terrain(n: u32) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let mut p = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            let (x, y) = (i as f32 / n as f32, j as f32 / n as f32);
            p.push(Vec3::new(x, y, 0.05 * (9.0 * x).sin() * (7.0 * y).cos()));
        }
    }
    let mut t = Vec::new();
    for j in 0..n {
        for i in 0..n {
            let a = j * (n + 1) + i;
            t.push([a, a + 1, a + n + 2]);
            t.push([a, a + n + 2, a + n + 1]);
        }
    }
    // A long diagonal sliver below the terrain: its box is mostly empty, the classic split
    // candidate.
    let base = p.len() as u32;
    p.extend([
        Vec3::new(-5.0, -5.0, -1.0),
        Vec3::new(6.0, 6.0, -1.0),
        Vec3::new(6.0, 7.0, -1.1),
    ]);
    t.push([base, base + 1, base + 2]);
    (p, t)
}

/// Brute-force closest hit through the same per-triangle test.
fn brute_force(p: &[Vec3], t: &[[u32; 3]], ray: &Ray) -> Option<Hit> {
    let mut best: Option<Hit> = None;
    for (i, tri) in t.iter().enumerate() {
        let one = Accel::build(
            &[p[tri[0] as usize], p[tri[1] as usize], p[tri[2] as usize]],
            &[[0, 1, 2]],
        );
        if let Some(h) = one.closest(ray) {
            if best.is_none_or(|b| h.t < b.t) {
                best = Some(Hit {
                    triangle: i as u32,
                    ..h
                });
            }
        }
    }
    best
}

#[cfg(feature = "compare")]
#[test]
fn every_preset_agrees_with_brute_force_and_reports_original_indices() {
    let (p, t) = terrain(12);
    let rays: Vec<Ray> = (0..200)
        .map(|i| {
            let o = Vec3::new(
                hash_rand(i, 0, 0, 1) * 1.4 - 0.2,
                hash_rand(i, 0, 1, 1) * 1.4 - 0.2,
                1.0,
            );
            let d = Vec3::new(
                hash_rand(i, 0, 2, 1) - 0.5,
                hash_rand(i, 0, 3, 1) - 0.5,
                -1.0,
            );
            Ray::new(o, d)
        })
        .collect();
    let expected: Vec<Option<Hit>> = rays.iter().map(|r| brute_force(&p, &t, r)).collect();
    let sliver = t.len() as u32 - 1;
    assert!(expected
        .iter()
        .any(|h| h.is_some_and(|h| h.triangle == sliver)));
    for preset in BuildPreset::ALL {
        let accel = Accel::build_with(&p, &t, preset);
        for (ray, want) in rays.iter().zip(&expected) {
            let got = accel.closest(ray);
            assert_eq!(
                got.map(|h| h.triangle),
                want.map(|h| h.triangle),
                "{preset:?} {ray:?}"
            );
            if let (Some(g), Some(w)) = (got, want) {
                assert!(
                    (g.t - w.t).abs() < 1e-6
                        && (g.u - w.u).abs() < 1e-6
                        && (g.v - w.v).abs() < 1e-6
                );
            }
            assert_eq!(accel.occluded(ray), want.is_some(), "{preset:?}");
        }
    }
}

#[cfg(feature = "compare")]
#[test]
fn split_builds_duplicate_triangles_but_report_original_indices() {
    let (p, t) = terrain(12);
    let accel = Accel::build_with(&p, &t, BuildPreset::VerySlow);
    // More leaf references than triangles proves splits happened (else this test is moot).
    assert!(
        accel.leaf_references() > t.len(),
        "{}",
        accel.leaf_references()
    );
    let hit = accel
        .closest(&Ray::new(Vec3::new(2.0, 2.3, 0.0), -Vec3::Z))
        .expect("sliver");
    assert_eq!(hit.triangle, t.len() as u32 - 1);
    assert!((hit.t - 1.0).abs() < 0.25);
}

#[test]
fn degenerate_and_invalid_triangles_are_skipped() {
    let p = vec![
        Vec3::ZERO,
        Vec3::X,
        Vec3::Y,
        Vec3::new(2.0, 0.0, 0.0),
        Vec3::NAN,
        Vec3::new(f32::INFINITY, 0.0, 0.0),
    ];
    let t = vec![
        [0, 1, 3],  // collinear
        [0, 0, 2],  // repeated vertex
        [0, 1, 4],  // NaN
        [0, 5, 2],  // infinite
        [0, 1, 99], // out of range
        [0, 1, 2],  // the only real one
    ];
    let accel = Accel::build(&p, &t);
    assert_eq!(accel.skipped_triangles(), 5);
    let hit = accel
        .closest(&Ray::new(Vec3::new(0.2, 0.2, 1.0), -Vec3::Z))
        .expect("hit");
    assert_eq!(hit.triangle, 5);
    assert_eq!(
        accel.closest(&Ray::new(Vec3::new(1.5, 0.0, 1.0), -Vec3::Z)),
        None
    );
    assert_eq!(accel.bounds(), Some((Vec3::ZERO, Vec3::new(1.0, 1.0, 0.0))));

    let nothing = Accel::build(&p, &t[..5]);
    assert_eq!(
        nothing.closest(&Ray::new(Vec3::new(0.2, 0.2, 1.0), -Vec3::Z)),
        None
    );
    assert!(!nothing.occluded(&Ray::new(Vec3::new(0.2, 0.2, 1.0), -Vec3::Z)));
    assert_eq!(nothing.bounds(), None);
    assert_eq!(Accel::build(&[], &[]).closest(&down(0.0, 0.0)), None);
}

#[test]
fn offset_origins_never_self_intersect_far_from_origin() {
    let base = Vec3::new(1.0e4, -2.0e4, 1.5e4);
    let p = vec![
        base,
        base + Vec3::new(3000.0, 100.0, 50.0),
        base + Vec3::new(-200.0, 2500.0, 900.0),
    ];
    let t = vec![[0, 1, 2]];
    let accel = Accel::build(&p, &t);
    let ng = (p[1] - p[0]).cross(p[2] - p[0]).normalize();
    let mut hits = 0;
    for i in 0..2000 {
        let u = Vec2::new(hash_rand(i, 0, 0, 3), hash_rand(i, 0, 1, 3));
        let (a, b) = if u.x + u.y > 1.0 {
            (1.0 - u.x, 1.0 - u.y)
        } else {
            (u.x, u.y)
        };
        let target = p[0] + a * (p[1] - p[0]) + b * (p[2] - p[0]);
        // Primary ray from either side, then a bounce back to that side.
        let side = if i % 2 == 0 { ng } else { -ng };
        let primary = Ray::new(
            target + side * 500.0 + Vec3::new(3.0, -1.0, 2.0),
            -side * 500.0,
        );
        let Some(hit) = accel.closest(&primary) else {
            continue;
        };
        hits += 1;
        let q = primary.at(hit.t);
        let n = if ng.dot(primary.dir) < 0.0 { ng } else { -ng };
        let origin = offset_origin(q, n);
        let dir = cosine_hemisphere(n, Vec2::new(hash_rand(i, 0, 2, 3), hash_rand(i, 0, 3, 3)));
        let bounce = Ray::new(origin, dir);
        assert!(
            accel.closest(&bounce).is_none(),
            "self-hit at ray {i}: {:?}",
            accel.closest(&bounce)
        );
        assert!(!accel.occluded(&bounce));
        // Grazing: almost tangent to the surface.
        let (tx, _) = super::sampling::orthonormal_basis(n);
        assert!(
            !accel.occluded(&Ray::new(origin, (tx + n * 1e-4).normalize())),
            "grazing {i}"
        );
    }
    assert!(hits > 1900, "{hits}");
}

#[test]
fn offset_origin_moves_along_normal_and_handles_zero() {
    assert_eq!(offset_origin(Vec3::ONE, Vec3::ZERO), Vec3::ONE);
    let o = offset_origin(Vec3::new(0.0, 1e4, -1e4), Vec3::new(0.0, 1.0, 1.0));
    assert!(o.y > 1e4 && o.z > -1e4, "{o}");
    assert!(o.x == 0.0);
    let near_zero = offset_origin(Vec3::ZERO, Vec3::Z);
    assert!(near_zero.z > 0.0 && near_zero.z < 1e-4);
}

/// 200 rays falling on the unit square from above, fanned out.
fn fan() -> Vec<Ray> {
    (0..200)
        .map(|i| {
            let o = Vec3::new(
                hash_rand(i, 0, 0, 7) * 1.4 - 0.2,
                hash_rand(i, 0, 1, 7) * 1.4 - 0.2,
                1.0,
            );
            let d = Vec3::new(
                hash_rand(i, 0, 2, 7) - 0.5,
                hash_rand(i, 0, 3, 7) - 0.5,
                -1.0,
            );
            Ray::new(o, d)
        })
        .collect()
}

/// `p` displaced along z by a wave, every vertex moved.
fn waved(p: &[Vec3], amp: f32) -> Vec<Vec3> {
    p.iter()
        .map(|v| *v + Vec3::Z * amp * (5.0 * v.x + 3.0 * v.y).cos())
        .collect()
}

#[test]
fn a_refit_tree_answers_every_ray_as_the_moved_triangles_do() {
    let (p, t) = terrain(12);
    let moved = waved(&p, 0.2);
    let refit = Accel::build(&p, &t)
        .refit(&moved, &t)
        .expect("same triangles");
    let fresh = Accel::build(&moved, &t);
    assert_eq!(refit.bounds(), fresh.bounds());
    let mut hits = 0;
    for ray in fan() {
        let want = brute_force(&moved, &t, &ray);
        let got = refit.closest(&ray);
        assert_eq!(got.map(|h| h.triangle), want.map(|h| h.triangle), "{ray:?}");
        if let (Some(g), Some(w)) = (got, want) {
            assert!((g.t - w.t).abs() < 1e-6 && (g.u - w.u).abs() < 1e-6);
            hits += 1;
        }
        assert_eq!(refit.occluded(&ray), want.is_some());
    }
    assert!(
        hits > 100,
        "{hits} of 200 rays hit: the test would prove little"
    );
    // The terrain moved back: the refit is the tree as built, box for box.
    let back = refit.refit(&p, &t).unwrap();
    assert_eq!(back.cost(), Accel::build(&p, &t).cost());
}

#[test]
fn a_refit_tree_is_hit_where_its_triangles_moved_beyond_the_old_bounds() {
    // Rays that miss the tree's root box are answered before traversal: the refit must
    // move that box with the triangles.
    let (p, t) = terrain(4);
    let moved: Vec<Vec3> = p.iter().map(|v| *v + Vec3::new(20.0, 0.0, 0.0)).collect();
    let refit = Accel::build(&p, &t)
        .refit(&moved, &t)
        .expect("same triangles");
    let ray = down(20.5, 0.25);
    let want = brute_force(&moved, &t, &ray).expect("the moved terrain is under the ray");
    let got = refit
        .closest(&ray)
        .expect("the refit tree is hit where it moved");
    assert_eq!(got.triangle, want.triangle);
    assert!((got.t - want.t).abs() < 1e-6, "{got:?} {want:?}");
    assert_eq!(
        refit.closest(&down(0.5, 0.25)),
        None,
        "where the terrain was"
    );
}

#[test]
fn a_refit_is_refused_for_other_triangles_or_a_triangle_that_changes_hittability() {
    let (mut p, t) = terrain(4);
    let accel = Accel::build(&p, &t);
    assert!(accel.refit(&p, &t[1..]).is_none(), "other triangles");
    let mut flipped = t.clone();
    flipped[0] = [t[0][0], t[0][2], t[0][1]];
    assert!(accel.refit(&p, &flipped).is_none(), "other triangles");
    let first = t[0];
    p[first[1] as usize] = p[first[0] as usize];
    p[first[2] as usize] = p[first[0] as usize];
    assert!(
        accel.refit(&p, &t).is_none(),
        "triangle 0 collapsed to a point"
    );
    // Built over the collapsed one, it skips triangle 0 and cannot bring it back.
    let collapsed = Accel::build(&p, &t);
    let (q, _) = terrain(4);
    assert!(
        collapsed.refit(&q, &t).is_none(),
        "triangle 0 hittable again"
    );
    assert!(collapsed.refit(&p, &t).is_some());
}

/// `n` small separate triangles in a row along x, each with its own three vertices.
fn soup(n: u32) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let mut p = Vec::new();
    for i in 0..n {
        let o = Vec3::new(i as f32 * 0.1, 0.0, 0.0);
        p.extend([
            o,
            o + Vec3::new(0.05, 0.0, 0.0),
            o + Vec3::new(0.0, 0.05, 0.0),
        ]);
    }
    (p, (0..n).map(|i| [3 * i, 3 * i + 1, 3 * i + 2]).collect())
}

#[test]
fn a_refit_costs_more_as_the_triangles_scatter() {
    let (p, t) = soup(64);
    let accel = Accel::build(&p, &t);
    let base = accel.cost();
    assert!(base > 1.0, "{base}");
    let nudged: Vec<Vec3> = p.iter().map(|v| *v + Vec3::Y * 0.01 * v.x).collect();
    let small = accel.refit(&nudged, &t).unwrap().cost();
    assert!(small < base * 1.1, "{small} vs {base}");
    // An explosion: each triangle thrown its own way, so neighbours in the tree fly apart.
    let thrown: Vec<Vec3> = p
        .iter()
        .enumerate()
        .map(|(i, v)| {
            let k = i as u32 / 3;
            let away = Vec3::new(
                hash_rand(k, 0, 0, 3),
                hash_rand(k, 0, 1, 3),
                hash_rand(k, 0, 2, 3),
            );
            *v + (away - 0.5) * 20.0
        })
        .collect();
    let far = accel.refit(&thrown, &t).unwrap().cost();
    let rebuilt = Accel::build(&thrown, &t).cost();
    assert!(far > rebuilt * 1.5, "{far} vs a fresh build's {rebuilt}");
}
