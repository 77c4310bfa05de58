//! Procedural meshes, assembled scenes, framing camera and default lights.

use std::collections::HashMap;

use glam::{Mat4, Vec2, Vec3, Vec4};
use shadetree::scene::procedural::{cuboid, height_field, lathe, plane, smooth_profile, uv_sphere};
use shadetree::scene::{
    Bounds, Camera, CameraSelect, LightKind, Material, Primitive, Projection, Scene, SceneError,
    DEFAULT_FILL_LUX, DEFAULT_KEY_LUX,
};

fn unit_normals(p: &Primitive) {
    for n in p.normals.as_ref().unwrap() {
        assert!((n.length() - 1.0).abs() < 1e-5, "{n}");
    }
}

/// Welds duplicated vertices (seams, poles) by position and checks that every directed edge
/// appears once and its reverse once: the surface is closed and consistently wound.
fn closed_and_consistent(p: &Primitive) {
    let key = |v: Vec3| ((v * 1e4).round().as_ivec3()).to_array();
    let mut id = HashMap::new();
    let weld: Vec<usize> = p
        .positions
        .iter()
        .map(|&v| {
            let n = id.len();
            *id.entry(key(v)).or_insert(n)
        })
        .collect();
    let mut edges: HashMap<(usize, usize), u32> = HashMap::new();
    for t in &p.triangles {
        for k in 0..3 {
            let (a, b) = (weld[t[k] as usize], weld[t[(k + 1) % 3] as usize]);
            *edges.entry((a, b)).or_default() += 1;
        }
    }
    for (&(a, b), &n) in &edges {
        assert_eq!(n, 1, "edge {a}->{b} used {n} times");
        assert_eq!(edges.get(&(b, a)), Some(&1), "edge {a}->{b} has no twin");
    }
}

/// Every triangle's geometric normal points away from the origin (convex, centred shapes).
fn outward(p: &Primitive) {
    for t in &p.triangles {
        let [a, b, c] = t.map(|i| p.positions[i as usize]);
        let n = (b - a).cross(c - a);
        assert!(n.dot((a + b + c) / 3.0) > 0.0, "{t:?}");
    }
}

#[test]
fn plane_counts_normals_and_uv() {
    let p = plane(2.0, 3);
    assert_eq!(p.positions.len(), 16);
    assert_eq!(p.triangles.len(), 18);
    assert!(p.normals.as_ref().unwrap().iter().all(|&n| n == Vec3::Y));
    assert_eq!(p.positions[0], Vec3::new(-1.0, 0.0, 1.0));
    assert_eq!(p.uv0.as_ref().unwrap()[15], Vec2::ONE);
    for t in &p.triangles {
        let [a, b, c] = t.map(|i| p.positions[i as usize]);
        assert!((b - a).cross(c - a).y > 0.0);
    }
}

#[test]
fn cuboid_is_closed_and_outward() {
    let b = cuboid(Vec3::new(2.0, 1.0, 4.0));
    assert_eq!(b.positions.len(), 24);
    assert_eq!(b.triangles.len(), 12);
    unit_normals(&b);
    closed_and_consistent(&b);
    outward(&b);
    let max = b.positions.iter().fold(Vec3::ZERO, |m, &p| m.max(p));
    assert_eq!(max, Vec3::new(1.0, 0.5, 2.0));
}

#[test]
fn uv_sphere_is_closed_with_radial_normals() {
    let s = uv_sphere(2.0, 12, 8);
    assert_eq!(s.positions.len(), 13 * 9);
    // Two triangles per quad, minus the collapsed one of each pole quad.
    assert_eq!(s.triangles.len(), 2 * 12 * 8 - 2 * 12);
    unit_normals(&s);
    closed_and_consistent(&s);
    outward(&s);
    for (p, n) in s.positions.iter().zip(s.normals.as_ref().unwrap()) {
        assert!((p.length() - 2.0).abs() < 1e-5);
        assert!((*p / 2.0 - *n).length() < 1e-5, "{p} {n}");
    }
}

#[test]
fn lathe_vase_has_exact_counts_smooth_normals_and_arc_length_v() {
    // A closed vase: bottom centre, flaring body, neck, top centre.
    let profile = [
        Vec2::new(0.0, 0.0),
        Vec2::new(1.0, 0.0),
        Vec2::new(1.0, 1.0),
        Vec2::new(0.5, 2.0),
        Vec2::new(0.0, 2.0),
    ];
    let v = lathe(&profile, 16);
    assert_eq!(v.positions.len(), 17 * 5);
    assert_eq!(v.triangles.len(), 2 * 16 * 4 - 2 * 16);
    unit_normals(&v);
    closed_and_consistent(&v);
    // Arc length: 1 + 1 + sqrt(1.25) + 0.5.
    let total = 2.5 + 1.25f32.sqrt();
    let uv = v.uv0.as_ref().unwrap();
    assert!((uv[17].y - 1.0 / total).abs() < 1e-6);
    assert!((uv[2 * 17].y - 2.0 / total).abs() < 1e-6);
    assert_eq!(uv[4 * 17].y, 1.0);
    assert_eq!(uv[16].x, 1.0);
    // On the axis the normal is the axis itself: down at the bottom centre, up at the top.
    assert_eq!(v.normals.as_ref().unwrap()[0], Vec3::NEG_Y);
    assert_eq!(v.normals.as_ref().unwrap()[4 * 17], Vec3::Y);

    // An open cylinder: normals are exactly radial, seam duplicated.
    let c = lathe(&[Vec2::new(1.0, 0.0), Vec2::new(1.0, 3.0)], 8);
    assert_eq!(c.positions.len(), 18);
    assert_eq!(c.triangles.len(), 16);
    for (p, n) in c.positions.iter().zip(c.normals.as_ref().unwrap()) {
        assert!((Vec3::new(p.x, 0.0, p.z) - *n).length() < 1e-5);
    }
    assert_eq!(lathe(&[Vec2::ONE], 8).positions.len(), 0);
}

#[test]
fn height_field_follows_the_image() {
    // 3 x 2 image, row 0 = top; the centre of the top row is raised.
    let heights = [0.0, 1.0, 0.0, 0.0, 0.0, 0.0];
    let h = height_field(&heights, 3, 2, Vec2::new(2.0, 1.0), 0.5).unwrap();
    assert_eq!(h.positions.len(), 6);
    assert_eq!(h.triangles.len(), 4);
    unit_normals(&h);
    // Vertex order is bottom row first (v = 0); the top-centre sample is vertex 4.
    assert_eq!(h.positions[4], Vec3::new(0.0, 0.5, -0.5));
    assert_eq!(h.uv0.as_ref().unwrap()[4], Vec2::new(0.5, 1.0));
    assert_eq!(h.positions[0], Vec3::new(-1.0, 0.0, 0.5));
    for t in &h.triangles {
        let [a, b, c] = t.map(|i| h.positions[i as usize]);
        assert!((b - a).cross(c - a).y > 0.0);
    }
    let flat = height_field(&[0.3; 4], 2, 2, Vec2::ONE, 1.0).unwrap();
    assert!(flat
        .normals
        .unwrap()
        .iter()
        .all(|&n| (n - Vec3::Y).length() < 1e-6));
    assert!(height_field(&heights, 2, 2, Vec2::ONE, 1.0).is_none());
    assert!(height_field(&[f32::NAN; 4], 2, 2, Vec2::ONE, 1.0).is_none());
}

#[test]
fn assembled_scene_frames_with_materials_and_mirroring() {
    let mut s = Scene::new();
    let red = s.add_material(Material::new("red", Vec4::new(1.0, 0.0, 0.0, 1.0)));
    s.add_object("floor", plane(10.0, 1), Mat4::IDENTITY, None)
        .unwrap();
    let mirror = Mat4::from_translation(Vec3::new(0.0, 1.0, 0.0))
        * Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0));
    s.add_object("ball", uv_sphere(1.0, 8, 4), mirror, Some("red"))
        .unwrap();
    let e = s
        .add_object("x", cuboid(Vec3::ONE), Mat4::IDENTITY, Some("blue"))
        .unwrap_err();
    assert!(matches!(e, SceneError::NoSuchMaterial { .. }) && e.to_string().contains("'red'"));
    let f = s.frame(0.0);
    assert_eq!(f.objects.len(), 2);
    assert_eq!(f.objects[1].material, Some(red));
    assert_eq!(f.objects[1].name, "ball");
    // The mirrored sphere is re-wound: geometric normals still point away from its centre.
    let centre = Vec3::new(0.0, 1.0, 0.0);
    for (t, &o) in f.triangles.iter().zip(&f.triangle_object) {
        if o == 1 {
            let [a, b, c] = t.map(|i| f.positions[i as usize]);
            assert!((b - a).cross(c - a).dot((a + b + c) / 3.0 - centre) > 0.0);
        }
    }
    assert_eq!(f.bounds.min, Vec3::new(-5.0, 0.0, -5.0));
    assert_eq!(f.bounds.max, Vec3::new(5.0, 2.0, 5.0));
    // No camera: the default selection frames the scene.
    assert_eq!(
        f.camera(&CameraSelect::Default, 1.0).unwrap().name,
        "framing"
    );
    assert!(f
        .camera(&CameraSelect::Index(0), 1.0)
        .unwrap_err()
        .to_string()
        .contains("none"));
}

#[test]
fn framing_camera_sees_the_whole_bounding_sphere() {
    for aspect in [0.5f32, 1.0, 16.0 / 9.0] {
        let bounds = Bounds {
            min: Vec3::new(-1.0, 2.0, -3.0),
            max: Vec3::new(3.0, 4.0, 1.0),
        };
        let cam = Camera::framing(&bounds, aspect);
        let Projection::Perspective {
            yfov, znear, zfar, ..
        } = cam.projection
        else {
            panic!()
        };
        let (c, r) = bounds.sphere();
        let view = cam.world_from_camera.inverse();
        let ty = (yfov / 2.0).tan();
        let tx = ty * aspect;
        // Sample the sphere densely; every point must project inside the frame and the planes.
        for i in 0..40 {
            for j in 0..80 {
                let th = std::f32::consts::PI * i as f32 / 39.0;
                let ph = std::f32::consts::TAU * j as f32 / 80.0;
                let p = c + r * Vec3::new(th.sin() * ph.cos(), th.cos(), th.sin() * ph.sin());
                let q = view.transform_point3(p);
                let depth = -q.z;
                assert!(depth > znear && depth < zfar.unwrap());
                assert!(
                    (q.x / depth).abs() <= tx && (q.y / depth).abs() <= ty,
                    "{aspect} {p}"
                );
            }
        }
        // 3/4 view from the front right, above.
        let eye = cam.position() - c;
        assert!(eye.x > 0.0 && eye.y > 0.0 && eye.z > 0.0);
        assert!((cam.forward() - (c - cam.position()).normalize()).length() < 1e-5);
    }
}

#[test]
fn default_lights_give_the_stated_illuminance_at_the_centre() {
    let bounds = Bounds {
        min: Vec3::splat(-2.0),
        max: Vec3::splat(2.0),
    };
    let lights = shadetree::scene::default_lights(&bounds);
    assert_eq!(lights.len(), 2);
    for (l, lux) in lights.iter().zip([DEFAULT_KEY_LUX, DEFAULT_FILL_LUX]) {
        let LightKind::Point { pos } = l.kind else {
            panic!()
        };
        let e = l.intensity / pos.length_squared();
        assert!((e - lux).abs() < 1e-4, "{e}");
    }
    let mut s = Scene::new();
    s.add_object("box", cuboid(Vec3::ONE), Mat4::IDENTITY, None)
        .unwrap();
    assert_eq!(s.frame(0.0).lights_or_default().len(), 2);
}

/// The largest angle, in degrees, between the face normals of two triangles stacked along the
/// profile (same angular column, consecutive rows) of a lathe with `segments` columns.
fn max_bend_degrees(m: &shadetree::scene::Primitive, segments: usize) -> f32 {
    let face = |t: &[u32; 3]| {
        let p = |i: u32| m.positions[i as usize];
        (p(t[1]) - p(t[0])).cross(p(t[2]) - p(t[0])).normalize()
    };
    // Rows of the grid are `segments + 1` vertices apart; key each quad by its lowest corner.
    let mut by_corner = std::collections::HashMap::new();
    for t in &m.triangles {
        let corner = *t.iter().min().unwrap() as usize;
        by_corner.entry(corner).or_insert_with(|| face(t));
    }
    let row = segments + 1;
    by_corner
        .iter()
        .filter_map(|(&c, n)| by_corner.get(&(c + row)).map(|m| n.angle_between(*m)))
        .fold(0.0f32, f32::max)
        .to_degrees()
}

#[test]
fn a_smooth_profile_passes_through_its_points_and_bends_gently() {
    // The apple of examples/vase.
    let apple: Vec<Vec2> = [
        [0.0, 0.02],
        [0.2, 0.0],
        [0.32, 0.15],
        [0.33, 0.35],
        [0.22, 0.5],
        [0.05, 0.46],
        [0.0, 0.42],
    ]
    .iter()
    .map(|&[r, y]| Vec2::new(r, y))
    .collect();
    let smooth = smooth_profile(&apple, 16);
    assert_eq!(smooth.len(), 6 * 16 + 1);
    for (i, p) in apple.iter().enumerate() {
        assert!(
            smooth[i * 16].distance(*p) < 1e-6,
            "point {i}: {}",
            smooth[i * 16]
        );
    }
    assert!(smooth.iter().all(|p| p.x >= 0.0));
    // The polyline turns by up to ~60 degrees at a profile point; the spline (at the recipe's
    // default of 16 points per span) by under 10, even in the stem's dimple.
    let coarse = max_bend_degrees(&lathe(&apple, 64), 64);
    let fine = max_bend_degrees(&lathe(&smooth, 64), 64);
    assert!(coarse > 40.0, "polyline {coarse}");
    assert!(fine < 10.0, "spline {fine}");
    // One point per span is the polyline itself.
    assert_eq!(smooth_profile(&apple, 1), apple);
}
