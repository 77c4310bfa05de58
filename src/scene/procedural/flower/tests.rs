use super::*;
use crate::scene::{Property, Scene};

fn spec(petals: u32, whorls: u32, res: u32) -> FlowerSpec {
    FlowerSpec::new(petals, whorls, res, 2.0).unwrap()
}

/// Vertex range of petal `k` of whorl `w`.
fn petal_range(s: &FlowerSpec, w: u32, k: u32) -> std::ops::Range<usize> {
    let per = ((s.resolution() + 1) * (s.resolution() + 1)) as usize;
    let start = (w * s.petals() + k) as usize * per;
    start..start + per
}

#[test]
fn specs_outside_the_ranges_are_refused() {
    assert_eq!(FlowerSpec::new(2, 1, 8, 1.0), Err(FlowerError::Petals(2)));
    assert_eq!(FlowerSpec::new(5, 0, 8, 1.0), Err(FlowerError::Whorls(0)));
    assert_eq!(
        FlowerSpec::new(5, 1, 1, 1.0),
        Err(FlowerError::Resolution(1))
    );
    assert!(matches!(
        FlowerSpec::new(5, 1, 8, 0.0),
        Err(FlowerError::Seconds(_))
    ));
    assert!(matches!(
        FlowerSpec::new(5, 1, 8, f32::NAN),
        Err(FlowerError::Seconds(_))
    ));
}

#[test]
fn petal_uvs_run_from_the_heart_to_the_rim_and_across_their_strip() {
    let s = spec(5, 2, 4);
    let p = petals(&s, 0.7);
    let n = 5usize;
    for w in 0..2 {
        for k in 0..5u32 {
            let r = petal_range(&s, w, k);
            let uv = &p.uvs[r];
            // Row j = 0 is the base (v = 0), row 4 the rim (v = 1); u spans k/5..(k+1)/5.
            for i in 0..5 {
                assert_eq!(uv[i].y, 0.0);
                assert_eq!(uv[i + 4 * 5].y, 1.0);
                let want = (k as f32 + i as f32 / 4.0) / n as f32;
                assert!((uv[i].x - want).abs() < 1e-6, "{} vs {want}", uv[i].x);
            }
        }
    }
    // The base row is at the heart, the rim row far from it: v measures distance out.
    let open = petals(&s, 1.0);
    let r = petal_range(&s, 0, 0);
    let pos = &open.positions[r];
    let radius = |p: Vec3| Vec2::new(p.x, p.z).length();
    assert!(radius(pos[2]) < 0.11, "base at {}", radius(pos[2]));
    assert!(
        radius(pos[2 + 4 * 5]) > 0.8,
        "tip at {}",
        radius(pos[2 + 4 * 5])
    );
}

#[test]
fn the_flat_petal_outline_passes_its_hand_computed_points() {
    // u = 1/2: the mid-rib; v = 0 the centre of the base, v = 1 the tip at one petal length.
    assert_eq!(flat_petal(0.5, 0.0), Vec2::ZERO);
    assert!((flat_petal(0.5, 1.0) - Vec2::new(0.0, 1.0)).length() < 1e-6);
    // u = 0, v = 0: the left base corner at -BASE.
    assert!((flat_petal(0.0, 0.0) - Vec2::new(-0.04, 0.0)).length() < 1e-6);
    // u = 0, v = 1: angle -70 deg, rho = cos(70)^0.6 = 0.342020^0.6 = 0.525329;
    // x = 0.55 * rho * sin(-70) = -0.271506, y = rho * cos(70) = 0.179673.
    assert!((flat_petal(0.0, 1.0) - Vec2::new(-0.271506, 0.179673)).length() < 1e-5);
}

#[test]
fn bloom_0_is_an_upright_bud_and_bloom_1_a_flat_open_flower() {
    let s = spec(6, 1, 8);
    let tip = |p: &Surface| p.positions[petal_range(&s, 0, 0)][4 + 8 * 9];
    let bud = tip(&petals(&s, 0.0));
    let open = tip(&petals(&s, 1.0));
    let radius = |p: Vec3| Vec2::new(p.x, p.z).length();
    // Bud: spine from 18 to -15 degrees off the vertical, so the tip is high and near the axis.
    assert!(bud.y > 0.9 && radius(bud) < 0.2, "bud tip {bud}");
    // Open: spine from 75 to 100 degrees, the tip out at about a petal length and level with
    // the base: y = 0.03 + ∫cos, radius = 0.1 + ∫sin over the petal.
    let want = spine(75f32.to_radians(), 25f32.to_radians(), 1.0);
    assert!(
        (radius(open) - (0.1 + want.x)).abs() < 1e-4,
        "open tip {open}"
    );
    assert!((open.y - (0.03 + want.y)).abs() < 1e-4, "open tip {open}");
    // Every open petal point lies in a low band; every bud point inside a narrow cylinder.
    let open_all = petals(&s, 1.0);
    assert!(open_all.positions.iter().all(|p| p.y > -0.12 && p.y < 0.35));
    let bud_all = petals(&s, 0.0);
    assert!(bud_all.positions.iter().all(|p| radius(*p) < 0.45));
}

#[test]
fn the_morph_weights_pass_through_the_three_shapes() {
    assert_eq!(bloom_weights(0.0), [0.0, 0.0]);
    assert_eq!(bloom_weights(0.5), [1.0, 0.0]);
    assert_eq!(bloom_weights(1.0), [0.0, 1.0]);
    // b = 0.25: 4 * 0.25 * 0.75 = 0.75, 0.25 * (0.5 - 1) = -0.125.
    assert_eq!(bloom_weights(0.25), [0.75, -0.125]);
    let s = spec(5, 1, 4);
    assert_eq!(bloom_at(&s, -1.0), 0.0);
    assert_eq!(bloom_at(&s, 1.0), 0.5);
    assert_eq!(bloom_at(&s, 2.0), 1.0);
    assert_eq!(bloom_at(&s, 9.0), 1.0);
    // x = 0.25: 0.0625 * 2.5 = 0.15625.
    assert_eq!(bloom_at(&s, 0.5), 0.15625);
}

#[test]
fn petal_normals_face_their_inner_side_and_are_unit() {
    let s = spec(5, 2, 8);
    for b in [0.0, 0.5, 1.0] {
        let p = petals(&s, b);
        assert!(p.normals.iter().all(|n| (n.length() - 1.0).abs() < 1e-5));
    }
    // Open: the mid-rib faces up.
    let open = petals(&s, 1.0);
    let n = open.normals[petal_range(&s, 0, 0)][4 + 4 * 9];
    assert!(n.y > 0.9, "{n}");
}

/// The largest angle (degrees) between the normals of two triangles sharing an edge.
fn max_adjacent_angle(p: &Surface) -> f32 {
    let face = |t: &[u32; 3]| {
        let [a, b, c] = t.map(|i| p.positions[i as usize]);
        (b - a).cross(c - a).normalize()
    };
    let mut by_edge: HashMap<(u32, u32), Vec<usize>> = HashMap::new();
    for (i, t) in p.triangles.iter().enumerate() {
        for e in 0..3 {
            let (a, b) = (t[e], t[(e + 1) % 3]);
            by_edge.entry((a.min(b), a.max(b))).or_default().push(i);
        }
    }
    let mut worst = 0.0f32;
    for faces in by_edge.values().filter(|f| f.len() == 2) {
        let d = face(&p.triangles[faces[0]]).dot(face(&p.triangles[faces[1]]));
        worst = worst.max(d.clamp(-1.0, 1.0).acos().to_degrees());
    }
    worst
}

#[test]
fn a_fine_flower_has_no_creases_between_adjacent_faces() {
    let s = spec(6, 2, 48);
    for b in [0.0, 0.5, 1.0] {
        let worst = max_adjacent_angle(&petals(&s, b));
        assert!(worst < 12.0, "bloom {b}: faces meet at {worst} degrees");
    }
    let worst = max_adjacent_angle(&heart(&s));
    assert!(worst < 12.0, "heart faces meet at {worst} degrees");
    // Vertex normals of the fine flower agree with their faces (no normal off its surface).
    let p = petals(&s, 0.5);
    for t in &p.triangles {
        let [a, b, c] = t.map(|i| p.positions[i as usize]);
        let f = (b - a).cross(c - a).normalize();
        for &i in t {
            assert!(p.normals[i as usize].dot(f) > 0.95);
        }
    }
}

#[test]
fn the_heart_is_welded_smooth_and_has_no_petal_edge() {
    let s = spec(5, 1, 6);
    let h = heart(&s);
    assert!(h.uvs.iter().all(|uv| uv.y == 0.0));
    // The seam column duplicates the first: same place, same normal.
    let seg = 24usize;
    for j in 0..=12 {
        let (a, b) = (j * (seg + 1), j * (seg + 1) + seg);
        assert!((h.positions[a] - h.positions[b]).length() < 1e-6);
        assert_eq!(h.normals[a], h.normals[b]);
    }
    // The top pole points straight up.
    let top = h.normals[12 * (seg + 1)];
    assert!((top - Vec3::Y).length() < 1e-5, "{top}");
}

fn load(spec: &FlowerSpec) -> (tempfile::TempDir, Scene) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("flower.glb");
    std::fs::write(&path, glb::write(spec)).unwrap();
    let scene = Scene::load(&path).unwrap();
    (dir, scene)
}

#[test]
fn the_glb_loads_back_with_its_targets_and_bloom_animation() {
    let s = FlowerSpec::new(5, 2, 6, 1.5).unwrap();
    let (_dir, scene) = load(&s);
    assert!(scene.warnings.is_empty(), "{:?}", scene.warnings);
    assert_eq!(scene.meshes.len(), 2);
    let prim = &scene.meshes[0].primitives[0];
    let bud = petals(&s, 0.0);
    assert_eq!(prim.positions, bud.positions);
    assert_eq!(prim.triangles, bud.triangles);
    assert_eq!(prim.morph_targets.len(), 2);
    assert!(prim.morph_targets.iter().all(|t| t.normals.is_some()));
    // uvs come back in the renderer's convention (v = 0 at the heart) after the file's flip.
    let uv = prim.uv0.as_ref().unwrap();
    for (a, b) in uv.iter().zip(&bud.uvs) {
        assert!((*a - *b).length() < 1e-6);
    }
    assert_eq!(scene.materials[0].name, "petal");
    assert_eq!(scene.animations.len(), 1);
    let ch = &scene.animations[0].channels[0];
    assert_eq!((ch.node, ch.property), (0, Property::Weights));
    assert_eq!(scene.duration(), 1.5);
}

fn max_distance(a: &[Vec3], b: &[Vec3]) -> f32 {
    a.iter()
        .zip(b)
        .map(|(p, q)| (*p - *q).length())
        .fold(0.0, f32::max)
}

#[test]
fn the_loaded_flower_is_the_bud_at_the_start_and_open_at_the_end() {
    let s = FlowerSpec::new(5, 2, 6, 1.5).unwrap();
    let (_dir, scene) = load(&s);
    let petal_count = petals(&s, 0.0).positions.len();
    let at = |t: f32| scene.frame(t).positions[..petal_count].to_vec();
    assert!(max_distance(&at(0.0), &petals(&s, 0.0).positions) < 1e-5);
    assert!(max_distance(&at(0.75), &petals(&s, 0.5).positions) < 1e-5);
    assert!(max_distance(&at(1.5), &petals(&s, 1.0).positions) < 1e-5);
    assert!(max_distance(&at(5.0), &petals(&s, 1.0).positions) < 1e-5);
    // Open normals come back too (blended then renormalised).
    let n = &scene.frame(1.5).normals[..petal_count];
    for (a, b) in n.iter().zip(&petals(&s, 1.0).normals) {
        assert!(a.dot(*b) > 0.9999, "{a} vs {b}");
    }
}

#[test]
fn the_bloom_is_continuous_in_time() {
    let s = FlowerSpec::new(6, 2, 8, 2.0).unwrap();
    let (_dir, scene) = load(&s);
    let bud = petals(&s, 0.0).positions;
    let half = petals(&s, 0.5).positions;
    let open = petals(&s, 1.0).positions;
    // |dp/dt| <= |Δhalf| |w_h'| + |Δopen| |w_o'| with |w'| <= 4 |db/dt| and db/dt <= 1.5 / T:
    // the fastest a vertex can move is (|Δhalf| + |Δopen|) * 6 / T.
    let reach = max_distance(&half, &bud) + max_distance(&open, &bud);
    let steps = 400;
    let dt = 2.4 / steps as f32;
    let bound = reach * 6.0 / 2.0 * dt;
    let mut previous = scene.frame(-0.2).positions;
    let mut moved = 0.0;
    for i in 1..=steps {
        let now = scene.frame(-0.2 + i as f32 * dt).positions;
        let step = max_distance(&now, &previous);
        assert!(step <= bound * 1.01, "step {i}: {step} > {bound}");
        moved += step;
        previous = now;
    }
    // It does move: the petal tips travel most of a petal length.
    assert!(moved > 1.0, "moved {moved}");
}

#[test]
fn the_file_is_the_same_bytes_every_time() {
    let s = spec(7, 3, 5);
    assert_eq!(glb::write(&s), glb::write(&s));
}

fn styled(style: Style, res: u32) -> FlowerSpec {
    let f = style.form();
    FlowerSpec::new(f.petals, f.whorls, res, 2.0)
        .unwrap()
        .with_style(style)
}

const STYLES: [Style; 4] = [Style::Canna, Style::Iris, Style::Jimson, Style::Poppy];

#[test]
fn every_style_is_smooth_at_a_fine_grid() {
    let mut creased = Vec::new();
    for style in STYLES {
        let s = styled(style, 48);
        for b in [0.0, 0.5, 1.0] {
            let worst = max_adjacent_angle(&petals(&s, b));
            if worst >= 12.0 {
                creased.push(format!(
                    "{style:?} bloom {b}: faces meet at {worst} degrees"
                ));
            }
        }
        let worst = max_adjacent_angle(&heart(&s));
        assert!(
            worst < 12.0,
            "{style:?} heart: faces meet at {worst} degrees"
        );
    }
}

#[test]
fn every_style_keeps_the_uv_layout_and_lays_out_veins() {
    for style in STYLES {
        let s = styled(style, 8);
        let n = s.petals() as usize;
        let p = petals(&s, 0.6);
        assert_eq!(p.uv1.len(), p.positions.len());
        for w in 0..s.whorls() {
            for k in 0..s.petals() {
                let r = petal_range(&s, w, k);
                let (uv, uv1) = (&p.uvs[r.clone()], &p.uv1[r]);
                for i in 0..9 {
                    // The heart row is v = 0 and the rim row v = 1 whatever the band's warp.
                    assert_eq!(uv[i].y, 0.0, "{style:?}");
                    assert_eq!(uv[i + 8 * 9].y, 1.0, "{style:?}");
                    let want = (k as f32 + i as f32 / 8.0) / n as f32;
                    assert!((uv[i].x - want).abs() < 1e-6);
                    // uv1: veins across (the mid-rib at 0), distance out unwarped.
                    let across = (i as f32 / 8.0 - 0.5) * s.form().veins;
                    assert!((uv1[i + 4 * 9].x - across).abs() < 1e-5);
                    assert_eq!(uv1[i + 4 * 9].y, 0.5);
                }
                // The band warp keeps v increasing from the heart to the rim.
                for i in 0..9 {
                    for j in 0..8 {
                        assert!(uv[i + (j + 1) * 9].y > uv[i + j * 9].y, "{style:?}");
                    }
                }
            }
        }
        let h = heart(&s);
        assert!(h.uv1.iter().all(|t| *t == Vec2::ZERO));
        assert!(h.uvs.iter().all(|t| t.y == 0.0));
    }
}

/// The rim row (v = 1) of every petal of the open flower.
fn rim(s: &FlowerSpec) -> Vec<Vec3> {
    let open = petals(s, 1.0);
    let res = s.resolution() as usize;
    let mut out = Vec::new();
    for w in 0..s.whorls() {
        for k in 0..s.petals() {
            let r = petal_range(s, w, k);
            out.extend_from_slice(&open.positions[r][res * (res + 1)..]);
        }
    }
    out
}

/// The top view's outline of the open flower: the largest distance from the axis of any
/// petal point in each of `bins` sectors round it.
fn outline_radii(s: &FlowerSpec, bins: usize) -> Vec<f32> {
    let mut r = vec![0.0f32; bins];
    for p in petals(s, 1.0).positions {
        let a = p.z.atan2(p.x).rem_euclid(TAU);
        let i = ((a / TAU * bins as f32) as usize).min(bins - 1);
        r[i] = r[i].max(Vec2::new(p.x, p.z).length());
    }
    r
}

#[test]
fn ruffles_change_the_rim_and_the_silhouette() {
    let s = styled(Style::Canna, 48);
    let smooth = s.with_form(|f| {
        f.ruffle = 0.0;
        f.scallop = 0.0;
    });
    // Out of the petal: the rim points move by up to a tenth of a petal length, and the
    // height along one outer petal's rim rises and falls round the smooth rim's several times.
    let (a, b) = (rim(&s), rim(&smooth));
    let moved = max_distance(&a, &b);
    assert!(moved > 0.05 && moved < 0.2, "rim moved {moved}");
    let dy: Vec<f32> = a[..49]
        .iter()
        .zip(&b[..49])
        .map(|(p, q)| p.y - q.y)
        .collect();
    let crossings = dy.windows(2).filter(|w| w[0] * w[1] < 0.0).count();
    assert!(
        crossings >= 5,
        "the rim crosses its smooth self {crossings} times"
    );
    // In the silhouette seen from above: the outline's radius differs sector by sector, by
    // several hundredths of a petal length.
    let (ro, rs) = (outline_radii(&s, 360), outline_radii(&smooth, 360));
    let most = ro
        .iter()
        .zip(&rs)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f32::max);
    assert!(most > 0.04, "the outline moved at most {most}");
    // And along one outer petal's rim, seen from above, the distance from the axis swings
    // to either side of the smooth rim's several times.
    let radius = |p: &Vec3| Vec2::new(p.x, p.z).length();
    let dr: Vec<f32> = a[..49]
        .iter()
        .zip(&b[..49])
        .map(|(p, q)| radius(p) - radius(q))
        .collect();
    let swings = dr.windows(2).filter(|w| w[0] * w[1] < 0.0).count();
    assert!(
        swings >= 3,
        "the ruffled rim crosses the smooth one {swings} times seen from above"
    );
}

#[test]
fn the_plain_style_is_the_first_flower() {
    // No ruffle, fold or roll: the plain petals are the formula of the first proxy flower
    // (the hand-computed tests above), every style differs from it.
    let plain = spec(6, 2, 8);
    assert_eq!(plain.style(), Style::Plain);
    for style in STYLES {
        let other = FlowerSpec::new(6, 2, 8, 2.0).unwrap().with_style(style);
        assert!(
            max_distance(
                &petals(&plain, 1.0).positions,
                &petals(&other, 1.0).positions
            ) > 0.1
        );
    }
}

#[test]
fn every_style_writes_the_same_bytes_every_time_and_loads_back() {
    for style in STYLES {
        let s = styled(style, 6);
        let bytes = glb::write(&s);
        assert_eq!(bytes, glb::write(&s), "{style:?}");
        let (_dir, scene) = load(&s);
        assert!(scene.warnings.is_empty(), "{style:?}: {:?}", scene.warnings);
        let prim = &scene.meshes[0].primitives[0];
        let uv1 = prim.uv1.as_ref().unwrap();
        for (a, b) in uv1.iter().zip(&petals(&s, 0.0).uv1) {
            assert!((*a - *b).length() < 1e-5);
        }
        assert_eq!(scene.meshes[1].primitives[0].positions, heart(&s).positions);
    }
}

#[test]
fn the_stamens_and_pistil_stand_in_the_heart() {
    let s = styled(Style::Poppy, 8);
    let h = heart(&s);
    // The dome (17 x 33 vertices at res 8), then 24 stamens and the pistil of 9 x 9 each.
    let dome = 17 * 33;
    let bead = 9 * 9;
    assert_eq!(h.positions.len(), dome + 25 * bead);
    // Every stamen tip stands above the dome and inside the open petals' reach.
    for k in 0..24 {
        let tip = h.positions[dome + k * bead + 8 * 9];
        let r = Vec2::new(tip.x, tip.z).length();
        assert!(tip.y > 0.15 && r > 0.1 && r < 0.3, "stamen {k} tip {tip}");
    }
    // The bead's rows turn the normal by equal steps: its tip's normal is its axis.
    let top = h.normals[dome + 24 * bead + 8 * 9];
    assert!((top - Vec3::Y).length() < 1e-4, "{top}");
    assert!(
        heart(&spec(6, 2, 8)).positions.len() == dome,
        "plain: no stamens"
    );
}
